import filecmp
import sys

from safespeed.validation.compare import BUNDLED_DIR, compare_charts, markdown_report, validation_report

from tests.validation_data import REPO_ROOT, VALIDATION_DIR

sys.path.insert(0, str(REPO_ROOT / "scripts"))
import make_method_docs  # noqa: E402


def test_docs_are_current():
    """`make docs` regenerates them; a stale committed copy would mislead a reviewer."""
    method = (REPO_ROOT / "docs" / "method.md").read_text(encoding="utf-8")
    assert make_method_docs.method_doc(method, VALIDATION_DIR) == method
    assert (REPO_ROOT / "docs" / "validation.md").read_text(encoding="utf-8") == markdown_report(VALIDATION_DIR)


def test_bundled_validation_data_equals_shared():
    for path in VALIDATION_DIR.glob("*.csv"):
        assert filecmp.cmp(path, BUNDLED_DIR / path.name, shallow=False), path.name


def test_validation_summary_numbers():
    cells = compare_charts(VALIDATION_DIR)
    assert len(cells) == 144
    assert sum(c.jci2014_matches_digit for c in cells) == 143
    assert all(c.exact_edge_within_tolerance for c in cells)
    report = validation_report()
    assert report["summary"] == {"chart_cells": 144, "jci2014_matches": 143, "exact_tolerance_kn": 0.25,
                                 "exact_within_tolerance": 144, "band_worst_differs": 17, "case_values": 57}
    differing = [c for c in report["charts"] if c["band_worst_lower_by_kn"] is not None]
    assert all(c["band_worst_lower_by_kn"] >= 0.005 and c["exact_kn"] < c["exact_edge_kn"] for c in differing)
    case_2 = next(c for c in differing if (c["vessel"], c["seat_row"], c["band_m"]) == ("exship5", "2", 2.0))
    assert (case_2["exact_edge"], case_2["exact"]) == ("5.2", "LE5")
    assert all(c["relative_error"] < 5e-7 for c in report["cases"] if c["computed"] is not None)
    assert len(report["impact"]) == 14 and len(report["errata"]) >= 10


def test_the_numbers_in_method_md_are_the_codes(monkeypatch):
    """R8: change a constant and the generated page changes, so a stale page fails test_docs_are_current."""
    from safespeed.method import chart, inverse

    method = (REPO_ROOT / "docs" / "method.md").read_text(encoding="utf-8")
    for needle in (f"{inverse.SPEED_SCAN_STEP_KN:g} kn", f"{inverse.SPEED_REL_TOLERANCE:g}",
                   f"{inverse.HS_SCAN_STEP_M:g} m steps", f"{chart.BAND_TOLERANCE_KN:g} kn lower"):
        assert needle in method, needle
    monkeypatch.setattr(inverse, "SPEED_SCAN_STEP_KN", 0.5)
    assert make_method_docs.method_doc(method, VALIDATION_DIR) != method


def test_method_md_states_no_number_the_code_does_not_use_and_no_outside_authority():
    method = (REPO_ROOT / "docs" / "method.md").read_text(encoding="utf-8")
    prose = method.split("<!-- numbers:begin -->")[0]
    # Issue 11 item 8: the page said 0.5 kn scans, |f| ≤ 1e-12 and 0.05 m where the code uses other numbers.
    for stale in ("≤ 0.5 kn", "|f| ≤ 1e-12", "0.05 m", "shared/"):
        assert stale not in prose, stale
    assert "shared/" not in method
