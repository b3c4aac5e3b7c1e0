"""JCI 2014 §4.2.4.8.3 worked cases 1–3, every STEP value, with the errata of docs/method.md."""

import math

import pytest

from safespeed.method.envelope import froude_number
from safespeed.validation.compare import (
    CASE_HULL,
    CASE_INPUTS,
    CASE_MISPRINTS,
    CASE_NOT_APPLICABLE,
    CASE_SS,
    CASES,
    case_study_values,
)

from tests.validation_data import VALIDATION_DIR, read_csv

REL_TOL = 5e-7  # the report prints 7–10 significant digits
LPP_M, SS = CASE_HULL.lpp_m, CASE_SS
INPUTS, NOT_APPLICABLE, MISPRINTS = CASE_INPUTS, CASE_NOT_APPLICABLE, CASE_MISPRINTS


def published():
    rows = [r for r in read_csv(VALIDATION_DIR / "case_studies.csv") if r["case"] in CASES]
    return [(r["case"], r["quantity"], MISPRINTS.get((r["case"], r["quantity"]), float(r["published"]))) for r in rows]


def applicable():
    return [p for p in published() if p[1] not in INPUTS | NOT_APPLICABLE]


def computed(case: str) -> dict[str, float]:
    return case_study_values(case)


@pytest.mark.parametrize(("case", "quantity", "value"), applicable())
def test_every_step_value(case, quantity, value):
    assert computed(case)[quantity] == pytest.approx(value, rel=REL_TOL)


def test_all_applicable_step_values_are_covered():
    assert len(applicable()) == 3 * 19
    assert {q for _, q, _ in applicable()} <= set(computed("1"))


@pytest.mark.parametrize("case", sorted(CASES))
def test_printed_ss_le_3_lines_are_not_eq_4_2_23(case):
    """They are −0.8 × the ss ≥ 3 lines, whereas Eq. 4-2-23 at ss 8 would give −1.0 × (docs/method.md, "Errata")."""
    values = {q: v for c, q, v in published() if c == case}
    for low, high in (("Ap_ss_le3", "Ap_ss_ge3"), ("A_mean_le3", "A_mean_ge3"), ("max1000_le3", "max1000_ge3")):
        assert values[low] / values[high] == pytest.approx(-0.8, rel=1e-5)
    assert (14 - 3 * SS) / (2 + SS) == -1.0


def test_case_3_uses_the_independent_sea_branch():
    # H = 1.0 m < 0.9·(6.7/3.86)² = 2.71 m: A = A'·H/Lpp, not the H² branch.
    c = CASES["3"]
    assert c["hs_m"] < 0.9 * (c["t1_s"] / 3.86) ** 2
    assert computed("3")["A_mean_ge3"] == pytest.approx(computed("3")["step6_ge3"] * 1.0 / LPP_M, rel=1e-12)


def test_case_1_froude_number():
    assert float(froude_number(25.0, LPP_M)) == pytest.approx(25 * 1852 / 3600 / math.sqrt(9.807 * 18.1), rel=1e-12)
