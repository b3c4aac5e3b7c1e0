"""Regenerates the validation section of docs/method.md from ../shared/validation/.

`make docs` runs it; tests/method/test_docs.py fails when the committed text is stale.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from safespeed.validation.compare import markdown_tables

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "method.md"
BEGIN, END = "<!-- validation:begin -->", "<!-- validation:end -->"


def validation_dir() -> Path:
    return Path(os.environ.get("SAFESPEED_SHARED_DIR", REPO.parent / "shared")) / "validation"


def render(text: str, tables: str) -> str:
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{BEGIN}\n{tables}{END}{tail}"


def main() -> int:
    DOC.write_text(render(DOC.read_text(encoding="utf-8"), markdown_tables(validation_dir())), encoding="utf-8")
    print(f"wrote {DOC.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
