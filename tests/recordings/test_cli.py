"""`safespeed recording analyse`: the same results as the API's, text or JSON; bad input exits 2 with one line."""

from __future__ import annotations

import json

import pytest

from safespeed.analysis import Conditions
from safespeed.analysis.analyse import analyse_file
from safespeed.cli import main
from safespeed.method import Hull

from . import synth

HULL_ARGS = ["--lpp", "20", "--beam", "4", "--deadrise", "12.5"]


@pytest.fixture(scope="module")
def crossing(tmp_path_factory):
    path = tmp_path_factory.mktemp("cli") / "crossing.zip"
    path.write_bytes(synth.phyphox_zip(synth.crossing(100, 480, seed=9, speed_steps=((240.0, 20.0), (480.0, 28.0)))))
    return path


def test_json_is_the_analysis(crossing, capsys):
    assert main(["recording", "analyse", str(crossing), *HULL_ARGS, "--ss", "7.6", "--hs", "1.0", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    expected = analyse_file(crossing.read_bytes(), crossing.name, Conditions(Hull(20, 4, 12.5), 7.6, hs_m=1.0))
    assert printed == json.loads(json.dumps(expected))
    leg = printed["legs"][0]
    assert {"significant_g", "max_1000_g", "max_1000_interval_g"} <= leg["down"].keys()
    assert {"count", "per_minute"} == leg["beyond_1g"].keys() and leg["prediction"]["down"]["max_1000_g"] > 0


def test_text(crossing, capsys):
    assert main(["recording", "analyse", str(crossing), *HULL_ARGS, "--ss", "7.6", "--hs", "1.0"]) == 0
    out = capsys.readouterr().out
    assert "phyphox-zip" in out and "leg 2:" in out and "1/1000 downward measured" in out and "beyond 1 G:" in out
    assert "slams: 0 (0.00/min)" in out and "0 dangerous" in out


@pytest.mark.parametrize("args,words", [
    (["--ss", "11"], "ss=11.0 is invalid"),
    (["--ss", "7", "--hs", "-1"], "hs_m=-1.0 is invalid"),
])
def test_bad_arguments_exit_2_with_one_line(crossing, capsys, args, words):
    assert main(["recording", "analyse", str(crossing), *HULL_ARGS, *args]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1


def test_bad_file_exits_2_naming_the_problem(tmp_path, capsys):
    bad = tmp_path / "slow.csv"
    bad.write_text("t,az\n" + "".join(f"{i / 10:.1f},1.0\n" for i in range(1000)))
    assert main(["recording", "analyse", str(bad), *HULL_ARGS, "--ss", "7"]) == 2
    err = capsys.readouterr().err
    assert "under 20 Hz" in err and err.count("\n") == 1
    assert main(["recording", "analyse", str(tmp_path / "missing.csv"), *HULL_ARGS, "--ss", "7"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_gravity_free_file_exits_2_with_its_code(tmp_path, capsys):
    free = tmp_path / "Accelerometer.csv"
    free.write_bytes(synth.phyphox_csv(synth.without_gravity(synth.crossing(100, 90, tilt_deg=30, seed=2)), plain_axes=True))
    assert main(["recording", "analyse", str(free), *HULL_ARGS, "--ss", "7"]) == 2
    err = capsys.readouterr().err
    assert "not about 1 G" in err and err.count("\n") == 1
