import sys

from tests.validation_data import REPO_ROOT, VALIDATION_DIR

sys.path.insert(0, str(REPO_ROOT / "scripts"))
import make_method_docs  # noqa: E402


def test_docs_method_validation_section_is_current():
    """`make docs` regenerates it; a stale committed copy would mislead a reviewer."""
    doc = (REPO_ROOT / "docs" / "method.md").read_text(encoding="utf-8")
    from safespeed.validation.compare import markdown_tables

    assert make_method_docs.render(doc, markdown_tables(VALIDATION_DIR)) == doc


def test_validation_summary_numbers():
    from safespeed.validation.compare import compare_charts

    cells = compare_charts(VALIDATION_DIR)
    assert len(cells) == 144
    assert sum(c.jci2014_matches_digit for c in cells) == 143
    assert all(c.exact_within_half_knot for c in cells)
