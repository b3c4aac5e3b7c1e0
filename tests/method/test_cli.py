"""The engine's command line as other tools call it: the installed console script, real processes."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

SAFESPEED = str(Path(sys.executable).with_name("safespeed"))
EXSHIP1 = ["--lpp", "20", "--beam", "4", "--deadrise", "12.5"]


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([SAFESPEED, *args], capture_output=True, text=True, timeout=60)


def test_accel_json_case_1():
    out = run("accel", "--lpp", "18.1", "--beam", str(18.1 / 4.11), "--deadrise", "24", "--ss", "8",
              "--speed", "25", "--hs", str((5.5 / 3.86) ** 2), "--no-mitigation", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["down"]["mean_g"] == pytest.approx(0.8099399, rel=5e-7)
    assert data["down"]["max_1000_g"] == pytest.approx(2.5075739, rel=5e-7)
    assert data["down"]["significant_g"] == pytest.approx(1.2959038, rel=5e-7)
    assert set(data["up"]) == {"mean_g", "significant_g", "max_1000_g"}
    assert data["froude"] == pytest.approx(0.96532, rel=1e-5)
    assert data["flags"] == []


def test_chart_json_reproduces_exship1_in_jci_mode():
    out = run("chart", *EXSHIP1, "--service-speed", "34.5", "--seat-ss", "7.6,7.2,6.8,6.4,6.0,5.6",
              "--mode", "jci2014", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["mode"] == "jci2014" and data["criterion"]["kind"] == "downward"
    speeds = [[c["speed_kn"] if c["status"] == "limit" else c["status"] for c in r["cells"]] for r in data["rows"]]
    assert speeds[0] == ["service", 10.6, "below_min", "below_min"]
    assert speeds[5] == ["service", 21.0, 7.1, 5.1]
    assert [c["color"] for c in data["rows"][5]["cells"]] == ["green", "orange", "orange", "orange"]
    assert data["rows"][0]["ss"] == 7.6


def test_chart_table_is_laid_out_like_the_published_chart():
    out = run("chart", *EXSHIP1, "--service-speed", "34.5", "--seat-ss", "7.6,5.6", "--mode", "jci2014")
    assert out.returncode == 0
    lines = out.stdout.splitlines()
    assert "H<=0.5m" in lines[1] and "H>2m" in lines[1]
    assert lines[2].split() == ["1", "7.6", "service", "10.6", "<=5kn", "<=5kn", "suspend"]
    assert lines[3].split() == ["2", "5.6", "service", "21.0", "7.1", "5.1", "suspend"]


def test_limit_wave_json():
    out = run("limit-wave", *EXSHIP1, "--ss", "8,7,6,5", "--speeds", "10,15,20,25", "--json")
    data = json.loads(out.stdout)
    assert data["speeds_kn"] == [10, 15, 20, 25] and data["ss"] == [8, 7, 6, 5]
    assert len(data["limit_hs_m"]) == 4 and len(data["limit_hs_m"][0]) == 4
    # Further aft and slower, a bigger sea is needed for −1 G.
    assert data["limit_hs_m"][0][3] > data["limit_hs_m"][0][0] > data["limit_hs_m"][3][0]


def test_limit_wave_null_where_no_root_and_flag_above_3m():
    out = run("limit-wave", *EXSHIP1, "--ss", "0.5,2", "--speeds", "2", "--json")
    data = json.loads(out.stdout)
    for h, flags in zip(data["limit_hs_m"][0], data["flags"][0]):
        assert h is None or h > 0
        if h is not None and h > 3.0:
            assert "limit_hs_above_3m" in flags


def test_impact_json():
    out = run("impact", "--accel-g", "1.41", "--wave-period", "4", "--speed", "11.6", "--json")
    data = json.loads(out.stdout)
    assert data["lift_off"] is True
    assert data["impact_velocity_mps"] == pytest.approx(4.65, abs=0.07)
    assert data["max_separation_m"] == pytest.approx(0.60, abs=0.01)
    none = json.loads(run("impact", "--accel-g", "0.9", "--wave-period", "4", "--speed", "11.6", "--json").stdout)
    assert none == {"lift_off": False, "impact_velocity_mps": None, "max_separation_m": None, "flags": []}
    beyond = run("impact", "--accel-g", "3.3", "--wave-period", "4", "--speed", "11.6", "--json")
    assert json.loads(beyond.stdout) == {"lift_off": True, "impact_velocity_mps": None, "max_separation_m": None,
                                         "flags": ["impact_model_range"]}
    text = run("impact", "--accel-g", "3.3", "--wave-period", "4", "--speed", "11.6").stdout
    assert "impact_model_range" in text and "danger" in text


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["accel", "--lpp", "0", "--beam", "4", "--deadrise", "12", "--ss", "8", "--speed", "20", "--hs", "1"], "lpp_m"),
        (["accel", *EXSHIP1, "--ss", "11", "--speed", "20", "--hs", "1"], "ss"),
        (["accel", *EXSHIP1, "--ss", "8", "--speed", "nan", "--hs", "1"], "--speed"),
        (["accel", "--lpp", "abc", "--beam", "4", "--deadrise", "12", "--ss", "8", "--speed", "1", "--hs", "1"], "--lpp"),
        (["chart", *EXSHIP1, "--service-speed", "30", "--seat-ss", "7,x"], "--seat-ss"),
        (["chart", *EXSHIP1, "--service-speed", "30", "--seat-ss", "7", "--bands", "1,0.5"], "bands_m"),
        (["impact", "--accel-g", "1.2", "--wave-period", "0", "--speed", "10"], "wave_period_s"),
        (["chart", *EXSHIP1], "--service-speed"),
    ],
)
def test_bad_input_exits_2_with_one_line_naming_the_parameter(args, needle):
    out = run(*args)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    assert needle in out.stderr


def test_impact_in_following_seas_the_vessel_outruns_names_the_heading():
    # 4 s waves at 25 kn from astern: the vessel overtakes them (ω_e < 0); refused naming --heading and
    # the headings that do meet the vessel, cos χ < g/(ωU): 61.0° to 299.0°.
    refused = run("impact", "--accel-g", "1.41", "--wave-period", "4", "--speed", "25", "--heading", "0")
    assert refused.returncode == 2
    assert "--heading=0.0 is invalid" in refused.stderr and "more than 61.0 and less than 299.0 degrees" in refused.stderr
    assert "encounter_frequency" not in refused.stderr
    assert run("impact", "--accel-g", "1.41", "--wave-period", "4", "--speed", "25", "--heading", "90").returncode == 0
