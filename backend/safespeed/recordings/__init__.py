"""Recordings per vessel: the raw file (compressed), the analysis as rows, attached to submissions as
evidence for the reviewer (issue 15)."""
