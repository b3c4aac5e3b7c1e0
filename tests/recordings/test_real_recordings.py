"""Real phone recordings from public repositories (issue 25; tests/data/real/recordings/PROVENANCE.md
says where each comes from and what was cut): what a user gets from each, read right or refused with
the code that says why. The truth is taken from the file itself with the standard library (its rows,
its time column, its mean acceleration), not from the parser under test."""

from __future__ import annotations

import csv
import io
import math
import zipfile
from datetime import datetime
from pathlib import Path

import pytest

from safespeed.analysis import Conditions, RecordingError, parse, parse_recording
from safespeed.analysis.analyse import analyse
from safespeed.method import Hull

DATA = Path(__file__).resolve().parents[1] / "data" / "real" / "recordings"
HULL = Hull(20.0, 4.0, 12.5)
G = 9.80665


def _bytes(name: str) -> bytes:
    return (DATA / name).read_bytes()


def _rows(text: str, delimiter: str = ",") -> tuple[list[str], list[list[str]]]:
    header, *rows = list(csv.reader(io.StringIO(text), delimiter=delimiter))
    return header, [r for r in rows if r]


def _member(zip_name: str, member: str) -> tuple[list[str], list[list[str]]]:
    with zipfile.ZipFile(DATA / zip_name) as z:
        return _rows(z.read(member).decode("utf-8-sig"))


def _gravity_g(vectors: list[tuple[float, ...]], t: list[float], unit: float = G) -> float:
    """The mean specific force's magnitude over 20 s blocks, their median (parse.GRAVITY_BLOCK_S's
    definition, so that a phone turned over mid-recording does not cancel it)."""
    blocks: dict[int, list[tuple[float, ...]]] = {}
    for v, ti in zip(vectors, t):
        blocks.setdefault(int((ti - t[0]) // 20.0), []).append(v)
    means = sorted(
        math.dist((0, 0, 0), [sum(v[j] for v in b) / len(b) for j in range(3)]) / unit for b in blocks.values()
    )
    mid = len(means) // 2
    return means[mid] if len(means) % 2 else (means[mid - 1] + means[mid]) / 2


def _refused(name: str) -> RecordingError:
    with pytest.raises(RecordingError) as info:
        parse_recording(_bytes(name), name)
    return info.value


# --- phyphox -----------------------------------------------------------------------------------------


def test_phyphox_csv_of_a_walk_at_50_hz_is_read():
    header, rows = _rows(_bytes("phyphox_walk_50hz.csv").decode())
    assert header[1] == "X (m/s^2)"  # phyphox's plain-axis header, not "Acceleration x (m/s^2)"
    t = [float(r[0]) for r in rows]
    recording = parse_recording(_bytes("phyphox_walk_50hz.csv"), "Accelerometer.csv")
    assert recording.format == "phyphox-csv" and recording.accel_unit == "m/s^2"
    assert recording.t_s.size == len(rows)
    assert recording.duration_s == pytest.approx(t[-1] - t[0], abs=1e-6)
    assert recording.sample_rate_hz == pytest.approx((len(t) - 1) / (t[-1] - t[0]), rel=1e-3)
    assert recording.gravity_g == pytest.approx(_gravity_g([tuple(map(float, r[1:4])) for r in rows], t), abs=1e-3)


def test_phyphox_zip_of_acceleration_without_g_from_an_iphone_is_refused_as_linear():
    with zipfile.ZipFile(DATA / "phyphox_ios_without_g.zip") as z:
        assert "meta/device.csv" in z.namelist()
        assert b"Linear Acceleration x" in z.read("Raw Data.csv").splitlines()[0]
    error = _refused("phyphox_ios_without_g.zip")
    assert error.code == "file_linear_acceleration" and error.params == {"file": "Raw Data.csv"}


def test_phyphox_csv_with_gravity_removed_under_plain_axis_names_is_refused_no_gravity():
    """Issue 17: phyphox's 'Linear Accelerometer' export names its columns X (m/s^2) as the accelerometer
    with gravity does; only the values tell."""
    header, rows = _rows(_bytes("phyphox_linear_plain_header.csv").decode())
    assert header[1:] == ["X (m/s^2)", "Y (m/s^2)", "Z (m/s^2)"]
    error = _refused("phyphox_linear_plain_header.csv")
    assert error.code == "file_no_gravity"
    truth = _gravity_g([tuple(map(float, r[1:4])) for r in rows], [float(r[0]) for r in rows])
    assert truth < 0.05 and error.params["gravity_g"] == pytest.approx(truth, abs=1e-3)


def test_phyphox_semicolon_export_is_read_and_refused_for_its_35_s():
    header, rows = _rows(_bytes("phyphox_semicolon.csv").decode(), delimiter=";")
    assert header[0] == "Time (s)" and "." in rows[0][1]  # ';' between columns, a decimal point
    duration = float(rows[-1][0]) - float(rows[0][0])
    error = _refused("phyphox_semicolon.csv")
    assert error.code == "file_too_short"
    assert error.params == {"duration_s": float(f"{duration:.3g}"), "min_s": 60.0}


# --- Physics Toolbox ---------------------------------------------------------------------------------


def _clock_s(cell: str) -> float:
    h, m, s, frac = cell.split(":")
    return int(h) * 3600 + int(m) * 60 + int(s) + float(f"0.{frac}")


def test_physics_toolbox_android_in_a_decimal_comma_locale_at_jittering_200_hz_is_read():
    """French Android: ';' and decimal commas, HH:MM:SS:mmmm; the phone stamps to 1 ms with 1-10 ms
    between samples, so the rate is the samples' (about 199 Hz), not the short steps' (276 Hz)."""
    header, rows = _rows(_bytes("physics_toolbox_android_fr.csv").decode(), delimiter=";")
    assert header == ["time", "gFx", "gFy", "gFz", "TgF"] and "," in rows[0][1]
    t = [_clock_s(r[0]) for r in rows]
    recording = parse_recording(_bytes("physics_toolbox_android_fr.csv"), "toolbox.csv")
    assert recording.format == "physics-toolbox" and recording.accel_unit == "G"
    assert recording.time_base == "time_of_day"
    assert recording.duration_s == pytest.approx(t[-1] - t[0], abs=1e-6)
    steps = [b - a for a, b in zip(t, t[1:]) if b - a <= parse.MAX_FILLED_GAP_S]
    assert recording.sample_rate_hz == pytest.approx(len(steps) / sum(steps), rel=1e-6)
    assert 195 < recording.sample_rate_hz < 203
    vectors = [tuple(float(c.replace(",", ".")) for c in r[1:4]) for r in rows]
    assert recording.gravity_g == pytest.approx(_gravity_g(vectors, t, unit=1.0), abs=1e-3)


def test_physics_toolbox_ios_date_time_stamps_and_repeated_stamps_are_read(monkeypatch):
    """iOS writes `2019-07-15 10:18:10.1010` and the same stamp up to three times in a row. The file
    is one second of a recording: refused as too short, with its duration; read with the minimum
    lowered, it shows the stamps taken as dated times and the repeats left out."""
    header, rows = _rows(_bytes("physics_toolbox_ios_datetime.csv").decode())
    assert header == ["time", "gFx", "gFy", "gFz", "gFTotal"]
    stamps = [datetime.strptime(r[0], "%Y-%m-%d %H:%M:%S.%f") for r in rows]
    duration = (stamps[-1] - stamps[0]).total_seconds()
    repeats = sum(b == a for a, b in zip(stamps, stamps[1:]))
    assert repeats > 0
    error = _refused("physics_toolbox_ios_datetime.csv")
    assert error.code == "file_too_short" and error.params["duration_s"] == pytest.approx(duration, abs=0.01)
    monkeypatch.setattr(parse, "MIN_DURATION_S", 1.0)
    recording = parse_recording(_bytes("physics_toolbox_ios_datetime.csv"), "sensor.csv")
    assert recording.format == "physics-toolbox" and recording.time_base == "date_time"
    assert recording.repairs.duplicate_times_removed == repeats
    assert recording.t_s.size == len(rows) - repeats
    assert recording.duration_s == pytest.approx(duration, abs=1e-6)
    # of the rows with one stamp the last, the new reading: 10:18:10.1020 is written 3 times, the
    # reading of the first two being 10:18:10.1010's
    latest = {stamp: tuple(float(c) for c in r[1:4]) for stamp, r in zip(stamps, rows)}
    kept = [latest[stamp] for stamp in sorted(latest)]
    assert recording.accel_g.ravel().tolist() == pytest.approx([c for v in kept for c in v], abs=1e-12)
    assert kept[1] == (0.316, -0.523, -0.838)


def test_physics_toolbox_ios_rows_over_a_minute_give_a_leg():
    """No public iOS file of a minute without a pause was found (PROVENANCE.md): the real second of rows,
    written again and again with its stamps running on (its own text, repeats and all), is what a 70 s
    iOS recording looks like to the reader. It gives one leg at the given speed."""
    text = _bytes("physics_toolbox_ios_datetime.csv").decode()
    header, body = text.split("\n", 1)
    lines = [line for line in body.splitlines() if line]
    stamps = [datetime.strptime(line.split(",", 1)[0], "%Y-%m-%d %H:%M:%S.%f") for line in lines]
    span = stamps[-1] - stamps[0] + (stamps[1] - stamps[0] if stamps[1] > stamps[0] else stamps[2] - stamps[0])
    copies = math.ceil(70.0 / span.total_seconds())
    out = [header]
    for k in range(copies):
        for stamp, line in zip(stamps, lines):
            moved = (stamp + k * span).strftime("%Y-%m-%d %H:%M:%S.%f")[:-2]  # four digits, as iOS writes
            out.append(moved + "," + line.split(",", 1)[1])
    recording = parse_recording(("\n".join(out) + "\n").encode(), "sensor.csv")
    assert recording.format == "physics-toolbox" and recording.time_base == "date_time"
    assert recording.duration_s >= 70.0 and recording.repairs.gaps_split == []
    (leg,) = analyse(recording, Conditions(HULL, 7.6, speed_kn=18.0))["legs"]
    assert leg["speed_kn"] == 18.0 and leg["speed_source"] == "given" and leg["encounters"] > 0


def test_physics_toolbox_ios_stamps_across_midnight_follow_the_date():
    text = (
        "time,gFx,gFy,gFz,gFTotal\n"
        + "".join(f"2019-07-15 23:59:{s:07.4f},0.0,-1.0,0.0,1.0\n" for s in [59.98, 59.99])
        + "2019-07-16 00:00:00.0000,0.0,-1.0,0.0,1.0\n"
    )
    table = parse._table("sensor.csv", text.encode())
    t, dated = parse._clock_seconds(table, 0)
    assert dated and t[-1] - t[0] == pytest.approx(0.02, abs=1e-9)


# --- Sensor Logger -----------------------------------------------------------------------------------


def _ns_to_s(rows: list[list[str]]) -> list[float]:
    t0 = int(rows[0][0])
    return [(int(r[0]) - t0) / 1e9 for r in rows]


def test_sensor_logger_android_zip_of_a_walk_gives_a_leg_at_the_location_speed():
    header, rows = _member("sensorlogger_android_walk.zip", "TotalAcceleration.csv")
    assert header == ["time", "seconds_elapsed", "z", "y", "x"]
    t = _ns_to_s(rows)
    _, fixes = _member("sensorlogger_android_walk.zip", "Location.csv")
    recording = parse_recording(_bytes("sensorlogger_android_walk.zip"), "walk.zip")
    assert recording.format == "sensor-logger-zip" and recording.time_base == "epoch_ns"
    assert recording.columns["z"] == "TotalAcceleration.csv: z" and recording.columns["speed"] == "Location.csv: speed"
    assert recording.duration_s == pytest.approx(t[-1], abs=1e-6)
    assert recording.sample_rate_hz == pytest.approx((len(t) - 1) / t[-1], rel=1e-3)
    # z, y, x in the file: the gravity is the same whatever the order
    assert recording.gravity_g == pytest.approx(_gravity_g([tuple(map(float, r[2:5])) for r in rows], t), abs=1e-3)
    assert recording.speed_kn is not None and recording.speed_kn.size == len(fixes)
    result = analyse(recording, Conditions(HULL, 7.6))
    (leg,) = result["legs"]
    assert leg["speed_source"] == "file" and leg["end_s"] - leg["start_s"] >= 120.0
    walked = [float(r[3]) * 3600 / 1852 for r, s in zip(fixes, _ns_to_s(fixes)) if leg["start_s"] <= s <= leg["end_s"]]
    assert leg["speed_kn"] == pytest.approx(sum(walked) / len(walked), abs=0.3)


def test_sensor_logger_total_acceleration_csv_alone_is_read_as_in_its_zip():
    with zipfile.ZipFile(DATA / "sensorlogger_android_walk.zip") as z:
        csv_bytes = z.read("TotalAcceleration.csv")
    alone = parse_recording(csv_bytes, "TotalAcceleration.csv")
    zipped = parse_recording(_bytes("sensorlogger_android_walk.zip"), "walk.zip")
    assert alone.format == "sensor-logger-csv" and alone.speed_kn is None
    assert alone.columns["z"] == "TotalAcceleration.csv: z"
    assert alone.t_s.tolist() == zipped.t_s.tolist() and alone.accel_g.tolist() == zipped.accel_g.tolist()


def test_sensor_logger_android_zip_of_a_drive_reads_the_total_acceleration_and_the_speed():
    """TotalAcceleration at 60 Hz beside Accelerometer and Gravity at 100 Hz: the total is read, and the
    speed (0.5 to 20 kn) has no steady two minutes."""
    _, rows = _member("sensorlogger_android_drive.zip", "TotalAcceleration.csv")
    _, fixes = _member("sensorlogger_android_drive.zip", "Location.csv")
    t = _ns_to_s(rows)
    recording = parse_recording(_bytes("sensorlogger_android_drive.zip"), "drive.zip")
    assert recording.format == "sensor-logger-zip" and recording.t_s.size == len(rows)
    assert recording.sample_rate_hz == pytest.approx((len(t) - 1) / t[-1], rel=1e-3)
    assert recording.speed_kn is not None
    assert recording.speed_kn.max() == pytest.approx(max(float(r[6]) for r in fixes) * 3600 / 1852, rel=1e-6)
    result = analyse(recording, Conditions(HULL, 7.6))
    assert result["legs"] == [] and "no steady-speed leg of at least 2 minutes in the speed data" in result["notes"]


def test_sensor_logger_zip_as_exported_is_read_and_refused_for_its_7_s():
    with zipfile.ZipFile(DATA / "sensorlogger_android_short.zip") as z:
        assert "TotalAcceleration.csv" in z.namelist() and z.getinfo("Annotation.csv").file_size == 0
    _, rows = _member("sensorlogger_android_short.zip", "TotalAcceleration.csv")
    error = _refused("sensorlogger_android_short.zip")
    assert error.code == "file_too_short"
    assert error.params["duration_s"] == pytest.approx(_ns_to_s(rows)[-1], abs=0.01)


def test_sensor_logger_zip_with_only_the_gravity_free_accelerometer_is_refused_no_gravity():
    with zipfile.ZipFile(DATA / "sensorlogger_android_no_total.zip") as z:
        assert sorted(z.namelist()) == ["Accelerometer.csv", "Metadata.csv"]
    error = _refused("sensorlogger_android_no_total.zip")
    assert error.code == "file_no_gravity" and error.params["gravity_g"] < 0.05
    assert error.params["columns"] == [f"Accelerometer.csv: {a}" for a in "xyz"]


def test_sensor_logger_ios_zip_sums_accelerometer_and_gravity():
    """iPhone, an older Sensor Logger: `ACCELEROMETER Z (m/s²)` and `GRAVITY Z (m/s²)`, no
    TotalAcceleration; gravity points along -z (iOS's sign)."""
    header, acc = _member("sensorlogger_ios_squats.zip", "Accelerometer.csv")
    assert header[2] == "ACCELEROMETER Z (m/s²)"
    _, grav = _member("sensorlogger_ios_squats.zip", "Gravity.csv")
    assert [r[0] for r in acc] == [r[0] for r in grav]
    total = [tuple(float(a[j]) + float(g[j]) for j in (2, 3, 4)) for a, g in zip(acc, grav)]
    t = _ns_to_s(acc)
    recording = parse_recording(_bytes("sensorlogger_ios_squats.zip"), "squats.zip")
    assert recording.format == "sensor-logger-zip" and recording.t_s.size == len(acc)
    assert recording.columns["z"] == "Accelerometer.csv: ACCELEROMETER Z (m/s²) + Gravity.csv: GRAVITY Z (m/s²)"
    assert recording.sample_rate_hz == pytest.approx((len(t) - 1) / t[-1], rel=1e-3)
    assert recording.gravity_g == pytest.approx(_gravity_g(total, t), abs=1e-3)
    # x, y, z per sample: the file's z, y, x of the accelerometer plus gravity
    assert recording.accel_g[:, ::-1].ravel().tolist() == pytest.approx([c / G for v in total for c in v], abs=1e-9)


def test_sensor_logger_zip_without_a_gps_fix_is_read_with_the_speed_given():
    """Indoors Sensor Logger writes Location.csv's header only: the recording is read, the speed is the
    one given. (The real walk with its Location.csv cut to the header.)"""
    buf = io.BytesIO()
    with zipfile.ZipFile(DATA / "sensorlogger_android_walk.zip") as source, zipfile.ZipFile(buf, "w") as z:
        for name in source.namelist():
            content = source.read(name)
            z.writestr(name, content.split(b"\n", 1)[0] + b"\n" if name == "Location.csv" else content)
    recording = parse_recording(buf.getvalue(), "walk.zip")
    assert recording.speed_kn is None and recording.format == "sensor-logger-zip"
    (leg,) = analyse(recording, Conditions(HULL, 7.6, speed_kn=20.0))["legs"]
    assert leg["speed_source"] == "given" and leg["speed_kn"] == 20.0


def test_sensor_logger_gravity_at_another_rate_is_interpolated_onto_the_accelerometer():
    """Android writes Gravity.csv on its own clock: here the iPhone file with every second gravity row,
    so gravity comes at 50 Hz beside a 100 Hz accelerometer. The sum at the accelerometer's times within
    gravity's span: gravity moves slowly, so the result is the full-rate file's within 0.01 G."""
    with zipfile.ZipFile(DATA / "sensorlogger_ios_squats.zip") as z:
        acc, grav = z.read("Accelerometer.csv").decode(), z.read("Gravity.csv").decode()
    header, *lines = grav.splitlines()
    half = "\n".join([header, *lines[::2]]) + "\n"
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        z.writestr("Accelerometer.csv", acc)
        z.writestr("Gravity.csv", half)
    full = parse_recording(_bytes("sensorlogger_ios_squats.zip"), "squats.zip")
    thinned = parse_recording(buf.getvalue(), "squats.zip")
    last = int(lines[::2][-1].split(",")[0])
    inside = [int(r.split(",")[0]) <= last for r in acc.splitlines()[1:]]
    assert thinned.t_s.size == sum(inside) < full.t_s.size
    assert abs(thinned.accel_g - full.accel_g[: thinned.t_s.size]).max() < 0.01
    assert thinned.gravity_g == pytest.approx(full.gravity_g, abs=0.005)


# --- a data logger -----------------------------------------------------------------------------------


def test_androsensor_log_at_2_hz_is_read_and_refused_for_its_rate():
    """AndroSensor writes every sensor in one `;` row, the accelerometer with gravity beside the linear
    one: it is the accelerometer's, read, and too slow for waves (2 Hz), not a gravity-free file."""
    header, rows = _rows(_bytes("androsensor_2hz.csv").decode(), delimiter=";")
    assert header[:3] == [f"ACCELEROMETER {a} (m/s²)" for a in "XYZ"] and "LINEAR ACCELERATION X (m/s²)" in header
    column = header.index("Time since start in ms ")
    t = [float(r[column]) / 1000 for r in rows]
    error = _refused("androsensor_2hz.csv")
    assert error.code == "file_rate_too_low"
    rate = (len(t) - 1) / (t[-1] - t[0])
    assert error.params == {"column": "Time since start in ms", "rate_hz": float(f"{rate:.3g}"), "min_hz": 20.0}


# --- the corpus ----------------------------------------------------------------------------------------


def test_every_real_recording_is_listed_in_the_provenance_and_none_is_missing():
    rows = [
        line for line in (DATA / "PROVENANCE.md").read_text(encoding="utf-8").splitlines() if line.startswith("| `")
    ]
    files = sorted(p.name for p in DATA.iterdir() if p.name != "PROVENANCE.md")
    assert files == sorted(row.split("`")[1] for row in rows) and len(files) == 12


# --- through the API ---------------------------------------------------------------------------------


def test_a_sensor_logger_zip_uploaded_gives_its_leg(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = operator.post(
        f"/api/v1/vessels/{vessel['id']}/recordings",
        files={"file": ("2023-03-17_15-50-47.zip", _bytes("sensorlogger_android_walk.zip"), "application/zip")},
        data={"seat_row": "row 1", "hs_m": "1.0"},
    )
    assert response.status_code == 201, response.text
    body = response.json()
    assert body["format"] == "sensor-logger-zip"
    recording = parse_recording(_bytes("sensorlogger_android_walk.zip"), "walk.zip")
    assert body["sample_rate_hz"] == pytest.approx(recording.sample_rate_hz, rel=1e-3)
    assert body["results"]["recording"]["time_base"] == "epoch_ns"
    (leg,) = body["results"]["legs"]
    assert leg["speed_source"] == "file" and leg["prediction"] is not None
    assert [round(stored["speed_kn"], 2) for stored in body["legs"]] == [round(leg["speed_kn"], 2)]
