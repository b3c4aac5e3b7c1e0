"""Routes a vessel sails (length, typical sea periods) and what they mean: voyage exposure charts and
the morning briefing (docs/method.md, "Voyage exposure and seat impact")."""
