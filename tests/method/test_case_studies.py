"""JCI 2014 §4.2.4.8.3 worked cases 1–3, every STEP value, with the SPEC's errata."""

import math

import numpy as np
import pytest

from safespeed.method import Hull, vertical_acceleration
from safespeed.method.envelope import froude_number
from safespeed.method.forward import coefficients, hull_amplitude_at_fp, reference_amplitudes, station_ratio

from tests.validation_data import VALIDATION_DIR, read_csv

LPP_M, LB, BETA_DEG, SS = 18.1, 4.11, 24.0, 8.0
HULL = Hull(LPP_M, LPP_M / LB, BETA_DEG)

# SPEC §3 errata: the inputs the printed numbers were really computed with.
CASES = {
    "1": {"speed_kn": 25.0, "t1_s": 5.5, "hs_m": (5.5 / 3.86) ** 2, "tied": True, "mitigation": False},
    "2": {"speed_kn": 20.0, "t1_s": 6.7, "hs_m": (6.7 / 3.86) ** 2, "tied": True, "mitigation": True},
    "3": {"speed_kn": 25.0, "t1_s": 6.7, "hs_m": 1.0, "tied": False, "mitigation": False},
}
MISPRINTS = {
    ("1", "LI_B"): 16.660419,  # printed 16.66872; case 3 prints the right value
    ("1", "sig_ge3"): 1.2959038,  # printed 1.295038, a digit dropped
    ("3", "Ap_LB_beta"): 6.484209208,  # printed 6.484208208; its own STEP 5 value needs ...209...
}
# The "ss ≤ 3.0" lines are not Eq. 4-2-23 and do not apply at ss = 8 (SPEC §3).
NOT_APPLICABLE = {"Ap_ss_le3", "step6_le3", "A_mean_le3", "sig_le3", "max1000_le3"}
INPUTS = {"U_kt", "T1_printed", "H_printed", "reduce"}
REL_TOL = 5e-7  # the report prints 7–10 significant digits


def published():
    rows = [r for r in read_csv(VALIDATION_DIR / "case_studies.csv") if r["case"] in CASES]
    return [(r["case"], r["quantity"], MISPRINTS.get((r["case"], r["quantity"]), float(r["published"]))) for r in rows]


def applicable():
    return [p for p in published() if p[1] not in INPUTS | NOT_APPLICABLE]


def computed(case: str) -> dict[str, float]:
    c = CASES[case]
    fn = froude_number(c["speed_kn"], LPP_M)
    x = 1.56 * c["t1_s"] ** 2 / LPP_M
    bc = coefficients("down", fn, "extended")
    values = {}
    for i, hull in enumerate(("A", "B", "C", "LI")):
        values[f"{hull}_B"], values[f"{hull}_C"] = float(bc[2 * i]), float(bc[2 * i + 1])
    amps = reference_amplitudes("down", fn, x)
    for hull, a in amps.items():
        values[f"Ap_{hull}"] = float(a)
    a_lb, a_lb_beta = hull_amplitude_at_fp(HULL, np.stack([amps[h] for h in ("A", "B", "C", "LI")], axis=-1))
    values["Ap_LB"], values["Ap_LB_beta"] = float(a_lb), float(a_lb_beta)
    values["Ap_ss_ge3"] = float(a_lb_beta * station_ratio("down", np.asarray(SS)))
    values["step6_ge3"] = values["Ap_ss_ge3"] * (0.9 if c["mitigation"] else 1.0)
    result = vertical_acceleration(
        HULL, SS, c["speed_kn"], c["hs_m"], None if c["tied"] else c["t1_s"], mitigation=c["mitigation"]
    )
    values["A_mean_ge3"] = float(result.down.mean_g)
    values["sig_ge3"] = float(result.down.significant_g)
    values["max1000_ge3"] = float(result.down.max_1000_g)
    return values


@pytest.mark.parametrize(("case", "quantity", "value"), applicable())
def test_every_step_value(case, quantity, value):
    assert computed(case)[quantity] == pytest.approx(value, rel=REL_TOL)


def test_all_applicable_step_values_are_covered():
    assert len(applicable()) == 3 * 19
    assert {q for _, q, _ in applicable()} <= set(computed("1"))


@pytest.mark.parametrize("case", sorted(CASES))
def test_printed_ss_le_3_lines_are_not_eq_4_2_23(case):
    """They are −0.8 × the ss ≥ 3 lines, whereas Eq. 4-2-23 at ss 8 would give −1.0 × (SPEC §3)."""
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
