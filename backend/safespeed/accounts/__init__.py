"""Organisations, users and roles, browser sessions with CSRF protection, API tokens, login rate limits."""
