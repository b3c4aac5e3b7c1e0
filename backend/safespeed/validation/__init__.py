"""Published numbers against what the engine computes (docs/method.md, the /validation page)."""
