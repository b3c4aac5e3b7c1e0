"""R4, sea physics: an independent H1/3 and T1 steeper than H/λ = 1/7 (λ = g·T1²/2π) breaks and is
refused naming t1_s and the shortest period allowed; steeper than the tank's tied sea is flagged."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from safespeed.method import Hull, InvalidInput, SeatRow, build_chart, limit_speed, vertical_acceleration
from safespeed.method.forward import breaking_period_s

SAFESPEED = str(Path(sys.executable).with_name("safespeed"))
HULL = Hull(20.0, 4.0, 12.5)
CASE_4 = ["accel", "--lpp", "20", "--beam", "4", "--deadrise", "12.5", "--ss", "8", "--speed", "25", "--hs", "2",
          "--t1", "1"]


def test_breaking_period_by_hand():
    # H/λ = 1/7 with λ = g·T²/2π: T = √(7·2π·H/g); for 2 m, 2.995 s.
    assert float(breaking_period_s(2.0)) == pytest.approx(math.sqrt(7 * 2 * math.pi * 2.0 / 9.807), rel=1e-12)
    assert float(breaking_period_s(2.0)) == pytest.approx(2.995, abs=5e-4)


@pytest.mark.parametrize("mitigation", ["", "--no-mitigation"])
def test_case_4_cli_refuses_a_breaking_sea(mitigation):
    """Issue case 4: H 2 m, T1 1 s (H/λ = 1.28) gave 12.2 G (0.37 G with mitigation) and no flag."""
    out = subprocess.run([SAFESPEED, *CASE_4, *([mitigation] if mitigation else [])], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.strip() == ("safespeed: error: t1_s=1.0 is invalid; allowed: >= 3 s for H1/3 2 m "
                                  "(H/λ <= 1/7 with λ = g·T1²/2π; a steeper sea breaks)")


def test_case_4_api_refuses_a_breaking_sea(factory):
    client = factory.operator()
    body = {"particulars": {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5}, "ss": [8.0], "speed_kn": 25.0,
            "hs_m": 2.0, "t1_s": 1.0, "mitigation": False}
    response = client.post("/api/v1/estimate/acceleration", json=body)
    assert response.status_code == 422, response.text
    (error,) = response.json()["errors"]
    assert error["field"] == "t1_s" and error["allowed"].startswith(">= 3 s for H1/3 2 m")
    ok = client.post("/api/v1/estimate/acceleration", json=body | {"t1_s": 3.0})
    assert ok.status_code == 200 and ok.json()["flags"] == [["steep_sea"]]


def test_the_limit_itself_is_allowed_and_just_below_refused():
    t_min = float(breaking_period_s(1.5))
    assert "steep_sea" in vertical_acceleration(HULL, 8, 20, 1.5, t_min).flags()
    with pytest.raises(InvalidInput) as err:
        vertical_acceleration(HULL, 8, 20, 1.5, t_min * 0.999)
    assert err.value.parameter == "t1_s"
    with pytest.raises(InvalidInput) as err:
        limit_speed(HULL, 8, 1.5, 30.0, t1_s=t_min * 0.999)
    assert err.value.parameter == "t1_s"
    with pytest.raises(InvalidInput) as err:
        build_chart(HULL, [SeatRow(8.0)], 30.0, band_t1_s=[3.0, 3.0, 3.0, 1.0])
    assert err.value.parameter == "band_t1_s" and err.value.value == 1.0


def test_steep_sea_flag_is_exactly_steeper_than_the_tied_sea():
    hs = np.array([0.5, 1.0, 2.0, 3.0])
    tied = 3.86 * np.sqrt(hs)
    assert all(vertical_acceleration(HULL, 8, 20, h, t).flags() == [] for h, t in zip(hs, tied))
    assert all(vertical_acceleration(HULL, 8, 20, h).flags() == [] for h in hs)
    assert all("steep_sea" in vertical_acceleration(HULL, 8, 20, h, t * 0.99).flags() for h, t in zip(hs, tied))
    assert all("steep_sea" not in vertical_acceleration(HULL, 8, 20, h, t * 1.01).flags() for h, t in zip(hs, tied))


def test_chart_bands_with_steep_periods_are_flagged_cell_by_cell():
    chart = build_chart(HULL, [SeatRow(7.0)], 34.5, band_t1_s=[3.0, 3.0, 6.0, 6.0]).as_dict()
    flags = [("steep_sea" in cell["flags"]) for cell in chart["rows"][0]["cells"]]
    assert flags == [False, True, False, False]  # 3.86·√1.0 = 3.86 s > 3 s; 3.86·√2 = 5.46 s < 6 s
    assert "steep_sea" in chart["flags"]


def test_cli_json_flags_a_steep_sea():
    out = subprocess.run([SAFESPEED, *CASE_4[:-1], "4", "--json"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["flags"] == ["steep_sea"]
