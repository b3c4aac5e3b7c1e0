"""R5, the method's domain: an input for which the mean amplitude would be ≤ 0 or not finite is refused,
naming the parameter; never a negative G."""

from types import SimpleNamespace

import numpy as np
import pytest

from safespeed.method import Hull, InvalidInput, SeatRow, build_chart, limit_speed, vertical_acceleration
from safespeed.method.domain import DEADRISE_DOMAIN_DEG, DOMAIN_FN_MAX, DOMAIN_X_MAX
from safespeed.method.forward import hull_amplitude_at_fp, reference_amplitudes


def unchecked_fp_amplitude(lpp_over_b: float, deadrise_deg: float, direction: str, fn, x) -> np.ndarray:
    """The method's formula without the domain check (a stand-in hull: Hull itself refuses)."""
    hull = SimpleNamespace(lpp_over_b=lpp_over_b, deadrise_deg=deadrise_deg)
    amps = reference_amplitudes(direction, fn, x)
    return hull_amplitude_at_fp(hull, np.stack([amps[h] for h in ("A", "B", "C", "LI")], axis=-1))[1]


def envelope_grid():
    return np.linspace(0.0, DOMAIN_FN_MAX, 200)[:, None], np.linspace(1e-3, DOMAIN_X_MAX, 300)[None, :]


def test_case_5_deadrise_50_is_refused_not_a_chart():
    """Issue case 5: β 50° gave a chart allowing 20.6 kn in 2.0 m at ss 8 from a negative G."""
    with pytest.raises(InvalidInput) as err:
        build_chart(Hull(20.0, 4.0, 50.0), [SeatRow(8.0)], 34.5)
    assert err.value.parameter == "deadrise_deg"
    assert err.value.allowed.startswith(f">= {DEADRISE_DOMAIN_DEG[0]:g} and <= {DEADRISE_DOMAIN_DEG[1]:g}")


def test_the_deadrise_bound_is_where_the_amplitude_turns_negative():
    low, high = DEADRISE_DOMAIN_DEG
    assert (low, high) == (1.1, 35.2)
    fn, x = envelope_grid()
    for direction in ("down", "up"):
        for beta in (low, 10.0, 18.0, 30.0, high):
            assert np.all(unchecked_fp_amplitude(4.5, beta, direction, fn, x) > 0), (direction, beta)
    # Just outside, some speed and sea of the envelope gives a negative amplitude: the bound is needed.
    assert np.any(unchecked_fp_amplitude(4.5, high + 0.1, "down", fn, x) < 0)
    assert np.any(unchecked_fp_amplitude(4.5, low - 0.2, "up", fn, x) < 0)


@pytest.mark.parametrize("beta", [0.0, 1.0, 35.3, 50.0, 89.0])
def test_hull_outside_the_deadrise_domain_is_refused(beta):
    with pytest.raises(InvalidInput) as err:
        Hull(20.0, 4.0, beta)
    assert err.value.parameter == "deadrise_deg"


def test_long_waves_that_turn_the_deadrise_correction_negative_name_deadrise():
    # β 30° is inside the domain for every sea of the envelope; a 12 s sea (λ/Lpp 17) is not.
    hull = Hull(13.0, 13.0 / 4.5, 30.0)
    assert float(vertical_acceleration(hull, 8.0, 30.0, 1.0, t1_s=7.0).down.mean_g) > 0
    with pytest.raises(InvalidInput) as err:
        vertical_acceleration(hull, 8.0, 0.0, 1.0, t1_s=12.0)
    assert err.value.parameter == "deadrise_deg" and err.value.allowed.startswith("< ")


def test_jci2014_mode_past_its_quartics_names_the_service_speed():
    hull = Hull(13.0, 13.0 / 4.5, 10.8)
    with pytest.raises(InvalidInput) as err:
        limit_speed(hull, 7.0, [0.5, 1.0, 2.0], 40.0, mode="jci2014")
    assert err.value.parameter == "service_speed_kn" and err.value.allowed.startswith("<= 29.8 kn")
    assert not np.any(limit_speed(hull, 7.0, [0.5, 1.0, 2.0], 40.0).speed_kn < 0)  # exact mode extends the fits


def test_an_extreme_lpp_over_b_in_long_waves_names_the_beam():
    with pytest.raises(InvalidInput) as err:
        vertical_acceleration(Hull(20.0, 2.0, 18.0), 8.0, 0.0, 1.0, t1_s=12.0)  # Lpp/B 10
    assert err.value.parameter == "beam_m" and err.value.allowed.startswith("Lpp/B < 5.85")


def test_api_refuses_deadrise_outside_the_domain(factory):
    from tests.service.test_estimate import _exship1_particulars

    client = factory.operator()
    body = {"particulars": _exship1_particulars() | {"deadrise_deg": 50.0}, "ss": [8.0], "speed_kn": 20.0, "hs_m": 2.0}
    response = client.post("/api/v1/estimate/acceleration", json=body)
    assert response.status_code == 422, response.text
    (error,) = response.json()["errors"]
    assert error["field"] == "particulars.deadrise_deg" and "35.2" in error["allowed"]
