"""Vessels with their revisions and seat rows, charts of a revision, and the stateless estimates."""
