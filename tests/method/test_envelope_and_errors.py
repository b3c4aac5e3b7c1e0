import math

import numpy as np
import pytest

from safespeed.method import Criterion, Hull, InvalidInput, SeatRow, build_chart, limit_speed, vertical_acceleration
from safespeed.method.envelope import LIMITS, describe


@pytest.mark.parametrize(
    ("kwargs", "parameter"),
    [
        ({"lpp_m": 0.0, "beam_m": 4.0, "deadrise_deg": 12.0}, "lpp_m"),
        ({"lpp_m": -3.0, "beam_m": 4.0, "deadrise_deg": 12.0}, "lpp_m"),
        ({"lpp_m": math.nan, "beam_m": 4.0, "deadrise_deg": 12.0}, "lpp_m"),
        ({"lpp_m": math.inf, "beam_m": 4.0, "deadrise_deg": 12.0}, "lpp_m"),
        ({"lpp_m": 20.0, "beam_m": 0.0, "deadrise_deg": 12.0}, "beam_m"),
        ({"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 90.0}, "deadrise_deg"),
        ({"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": -1.0}, "deadrise_deg"),
        ({"lpp_m": "abc", "beam_m": 4.0, "deadrise_deg": 12.0}, "lpp_m"),
    ],
)
def test_invalid_hull_names_the_parameter_and_range(kwargs, parameter):
    with pytest.raises(InvalidInput) as err:
        Hull(**kwargs)
    assert err.value.parameter == parameter
    assert err.value.allowed


def test_invalid_sea_and_station():
    hull = Hull(20, 4, 12.5)
    for kwargs, parameter, allowed in (
        ({"ss": 10.5, "speed_kn": 20, "hs_m": 1}, "ss", ">= 0 and <= 10"),
        ({"ss": 8, "speed_kn": -1, "hs_m": 1}, "speed_kn", ">= 0"),
        ({"ss": 8, "speed_kn": 20, "hs_m": 0}, "hs_m", "> 0"),
        ({"ss": 8, "speed_kn": 20, "hs_m": 1, "t1_s": 0}, "t1_s", "> 0"),
    ):
        with pytest.raises(InvalidInput) as err:
            vertical_acceleration(hull, **kwargs)
        assert (err.value.parameter, err.value.allowed) == (parameter, allowed)


def test_out_of_envelope_is_computed_and_flagged_element_by_element():
    hull = Hull(30.0, 4.0, 35.0)  # Lpp and β outside, Lpp/B 7.5 outside
    r = vertical_acceleration(hull, 8, np.array([20.0, 50.0]), np.array([[1.0], [3.5]]))
    assert np.all(np.isfinite(r.down.max_1000_g))
    assert r.flags((0, 0)) == ["lpp_m", "lpp_over_b", "deadrise_deg"]
    assert r.flags((0, 1)) == ["lpp_m", "lpp_over_b", "deadrise_deg", "speed_kn", "froude_extrapolated"]
    assert "hs_m" in r.flags((1, 0)) and "speed_kn" not in r.flags((1, 0))


def test_inside_the_envelope_no_flags():
    assert vertical_acceleration(Hull(20, 4, 18), 8, 25, 1.0).flags() == []


def test_chart_flags_cell_by_cell():
    chart = build_chart(Hull(12.0, 4.0, 18.0), [SeatRow(7.0)], 30.0, bands_m=(1.0, 3.5))
    low, high = chart.rows[0].cells
    assert "lpp_m" in low.flags and "hs_m" not in low.flags
    assert "hs_m" in high.flags
    assert set(chart.flags) >= {"lpp_m", "hs_m"}


def test_every_flag_has_both_languages():
    for code, limit in LIMITS.items():
        assert describe(code, "en") and describe(code, "ja") and limit.en != limit.ja


def test_chart_input_errors():
    hull = Hull(20, 4, 12.5)
    with pytest.raises(InvalidInput, match="seat_rows"):
        build_chart(hull, [], 30.0)
    with pytest.raises(InvalidInput) as err:
        build_chart(hull, [SeatRow(7.0)], 30.0, bands_m=(1.0, 0.5))
    assert err.value.parameter == "bands_m"
    with pytest.raises(InvalidInput) as err:
        build_chart(hull, [SeatRow(7.0)], 30.0, min_speed_kn=35.0)
    assert err.value.parameter == "min_speed_kn"
    with pytest.raises(InvalidInput) as err:
        build_chart(hull, [SeatRow(7.0)], 30.0, mode="fast")
    assert err.value.parameter == "mode"
    with pytest.raises(InvalidInput) as err:
        Criterion("hsc")
    assert err.value.parameter == "lcg_ss"


def test_hsc_criterion_uses_the_lcg_station_for_every_row():
    hull = Hull(20, 4, 12.5)
    chart = build_chart(hull, [SeatRow(7.6), SeatRow(5.6)], 34.5, criterion=Criterion("hsc", lcg_ss=4.5))
    assert [c.speed_kn for c in chart.rows[0].cells] == [c.speed_kn for c in chart.rows[1].cells]
    assert chart.as_dict()["criterion"]["station"] == "lcg"


def test_limit_speed_zero_when_already_exceeded_at_rest():
    # At the FP of a 13 m hull a 1 m tied sea gives 1.01 G at rest.
    assert float(vertical_acceleration(Hull(13, 4, 18), 10.0, 0.0, 1.0).down.max_1000_g) > 1.0
    u = limit_speed(Hull(13, 4, 18), 10.0, 1.0, 30.0).speed_kn
    assert float(u) == 0.0


def test_minimum_speed_and_over_band_options():
    hull = Hull(20, 4, 12.5)
    seats = [SeatRow(7.6), SeatRow(5.6)]
    strict = build_chart(hull, seats, 34.5, min_speed_kn=10.0, over_top_band="min_speed").as_dict()
    assert strict["rows"][1]["cells"][2]["status"] == "below_min"  # 7.1 kn < 10 kn
    assert strict["over_top_band"] == {"above_m": 2.0, "status": "below_min", "color": "yellow", "advice": "min_speed"}


@pytest.mark.parametrize("beam_m", [5e-324, 1e-300, 0.5, 100.0])
def test_lpp_over_b_that_describes_no_craft_is_an_error(beam_m):
    with pytest.raises(InvalidInput) as err:
        Hull(20.0, beam_m, 12.5)
    assert err.value.parameter == "beam_m"
    assert err.value.allowed.startswith("Lpp/B 0.25–30")


def test_lpp_over_b_outside_the_envelope_but_sane_is_flagged():
    assert vertical_acceleration(Hull(20.0, 2.0, 12.5), 8, 20, 1.0).flags() == ["lpp_over_b"]


def test_extremely_long_waves_are_refused_not_zero():
    # λ/Lpp in the thousands: exp(−C·x) underflows for every reference hull, so the method's mean
    # amplitude is 0 G: outside its domain (R5), not a calm sea.
    with pytest.raises(InvalidInput) as err:
        vertical_acceleration(Hull(13.0, 4.0, 12.5), 8.0, 20.0, 2.0, t1_s=400.0)
    assert err.value.parameter == "t1_s" and err.value.value == pytest.approx(400.0)
    assert err.value.allowed.startswith("<= 97.9 s")


def test_the_browser_words_every_flag_as_the_engine_does():
    """The chart table and impact tooltips show flags by code through i18n.ts: same texts as LIMITS."""
    from tests.validation_data import REPO_ROOT

    source = (REPO_ROOT / "frontend" / "src" / "i18n.ts").read_text(encoding="utf-8")
    for code, limit in LIMITS.items():
        assert f'flag_{code}: {{ ja: "{limit.ja}", en: "{limit.en}" }},' in source, code
