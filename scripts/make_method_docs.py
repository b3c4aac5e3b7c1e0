"""Regenerates the generated parts of docs/method.md and the whole of docs/validation.md from
shared/validation/ (the same code as the app's /validation page).

`make docs` runs it; tests/method/test_docs.py fails when the committed text is stale.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from safespeed.validation.compare import errata_markdown, markdown_report, markdown_tables, numbers_markdown

REPO = Path(__file__).resolve().parents[1]
METHOD_DOC = REPO / "docs" / "method.md"
VALIDATION_DOC = REPO / "docs" / "validation.md"


def validation_dir() -> Path:
    return Path(os.environ.get("SAFESPEED_SHARED_DIR", REPO.parent / "shared")) / "validation"


def replace_section(text: str, name: str, body: str) -> str:
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{begin}\n{body}{end}{tail}"


def method_doc(text: str, data: Path) -> str:
    text = replace_section(text, "numbers", numbers_markdown())
    text = replace_section(text, "errata", errata_markdown())
    return replace_section(text, "validation", markdown_tables(data))


def main() -> int:
    data = validation_dir()
    METHOD_DOC.write_text(method_doc(METHOD_DOC.read_text(encoding="utf-8"), data), encoding="utf-8")
    VALIDATION_DOC.write_text(markdown_report(data), encoding="utf-8")
    print(f"wrote {METHOD_DOC.relative_to(REPO)} and {VALIDATION_DOC.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
