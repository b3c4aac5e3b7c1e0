"""Reading a recording: a phyphox export (one CSV, or the zip of CSVs it writes), a Sensor Logger export
(the zip of `TotalAcceleration.csv`, or `Accelerometer.csv` + `Gravity.csv`, and `Location.csv`; or one
of those CSVs), an AndroSensor log, the Physics Toolbox style (`time,gFx,gFy,gFz` in G) and a generic CSV
(`t` in s, `az` in m/s² or G, optional `ax`, `ay`, `speed_kn`). What was found (format, columns, units,
sampling rate, time base) is reported with the data; anything the analysis cannot trust is refused with
the column, row and value at fault."""

from __future__ import annotations

import array
import codecs
import io
import re
import zipfile
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from datetime import date
from typing import Literal, get_args

import numpy as np

STANDARD_G_MPS2 = 9.80665  # phones report m/s² from standard gravity
KN_PER_MPS = 3600.0 / 1852.0

MAX_FILE_BYTES = 64 * 1024 * 1024
# A zip may not unpack to more CSV than a CSV upload may be, nor hold more members than a phyphox export
# (a few CSVs and meta/): both read from its directory, before anything is inflated. A 637 KB zip of
# 250 MiB took 15 s and 2 GB; one of 200,000 members 11 s to list.
MAX_UNCOMPRESSED_BYTES = MAX_FILE_BYTES
MAX_ZIP_MEMBERS = 100
_ZIP_DIRECTORY_ENTRY_BYTES = 1024
"""What one member's entry in the zip's central directory may take (46 bytes, its name, extra and comment)."""
MAX_SAMPLES = 3_000_000  # 8.3 h at 100 Hz, 4.2 h at 200 Hz: within recordings/worker.LIMITS at any file size
MIN_RATE_HZ = 20.0
# A hole of up to MAX_FILLED_GAP_S is bridged by the straight line of the resampling (the wave-scale
# filter passes nothing shorter than 0.2 s); at a longer one the recording is analysed as separate
# stretches. A step longer than GAP_STEPS median steps is a hole (one or more samples missing).
MAX_FILLED_GAP_S = 0.1
GAP_STEPS = 1.5
MIN_DURATION_S = 60.0
# Gravity, the mean of the specific force over 20 s blocks (median over the blocks, so that a phone
# turned over mid-crossing does not cancel it), must be about 1 G: phone accelerometers are within a few
# per cent of scale and a craft's own mean accelerations (speeding up, turning) move it by a few per cent
# more; data with gravity removed give about 0, a wrong unit 9.8 or 0.1.
GRAVITY_BLOCK_S = 20.0
GRAVITY_MIN_G = 0.8
GRAVITY_MAX_G = 1.2


RecordingErrorCode = Literal[
    "file_empty",
    "file_too_large",
    "file_zip_unreadable",
    "file_zip_too_large",
    "file_zip_no_accelerometer",
    "file_zip_too_many_members",
    "file_too_costly",
    "file_quota_exceeded",
    "file_no_table",
    "file_no_rows",
    "file_unreadable",
    "file_not_a_number",
    "file_missing_column",
    "file_value_missing",
    "file_not_a_time",
    "file_time_not_increasing",
    "file_rate_too_low",
    "file_gap",
    "file_too_short",
    "file_too_few_samples",
    "file_too_many_samples",
    "file_no_axis",
    "file_linear_acceleration",
    "file_no_gravity",
    "file_unit_unknown",
    "file_mixed_units",
    "file_speed_out_of_range",
]
"""What is wrong with a file, stable for clients to say in their own language; `params` carry the
column, row and value (docs/contract.md lists each code's params)."""
RECORDING_ERROR_CODES: tuple[str, ...] = get_args(RecordingErrorCode)

TimeBase = Literal["experiment_time_s", "time_of_day", "date_time", "epoch_ns", "elapsed_ms", "seconds"]
"""phyphox's experiment clock [s]; Physics Toolbox's time of day (HH:MM:SS:mmm, Android) or date and time
(YYYY-MM-DD HH:MM:SS.ffff, iOS); Sensor Logger's UNIX time [ns]; AndroSensor's time since the start [ms];
plain seconds."""


class RecordingError(ValueError):
    """A file the analysis cannot use. `field` is the request field at fault (`file` for the file's
    contents); the message names the column, row and value in English, `code` and `params` say the
    same for translation."""

    def __init__(
        self, message: str, allowed: str | None = None, field: str = "file", *, code: str, params: dict | None = None
    ) -> None:
        if code not in RECORDING_ERROR_CODES:
            raise ValueError(f"unknown recording error code {code!r}")
        self.field = field
        self.message = message
        self.allowed = allowed
        self.code = code
        self.params = dict(params or {})
        super().__init__(message if allowed is None else f"{message} (allowed: {allowed})")


@dataclass(frozen=True)
class Gap:
    after_s: float
    gap_s: float


@dataclass(frozen=True)
class Repairs:
    """What was done to the time stamps before the analysis."""

    duplicate_times_removed: int
    gaps_filled: int
    """holes of up to MAX_FILLED_GAP_S, bridged by interpolation"""
    longest_gap_filled_s: float | None
    gaps_split: list[Gap]
    """longer gaps: the recording is analysed as separate stretches either side"""
    stretches_s: list[tuple[float, float]]
    """[start, end] of each stretch analysed"""
    left_out_s: list[tuple[float, float]]
    """stretches between long gaps shorter than MIN_DURATION_S, not analysed"""

    def describe(self) -> dict:
        return {
            "duplicate_times_removed": self.duplicate_times_removed,
            "gaps_filled": self.gaps_filled,
            "longest_gap_filled_s": self.longest_gap_filled_s,
            "gaps_split": [{"after_s": g.after_s, "gap_s": g.gap_s} for g in self.gaps_split],
            "stretches_s": [list(s) for s in self.stretches_s],
            "left_out_s": [list(s) for s in self.left_out_s],
        }


@dataclass(frozen=True)
class Recording:
    format: str
    """phyphox-zip, phyphox-csv, sensor-logger-zip, sensor-logger-csv, androsensor, physics-toolbox or generic"""
    t_s: np.ndarray
    """sample times [s] from the first sample"""
    accel_g: np.ndarray
    """(n, 3) specific force per phone axis, or (n, 1) the vertical only [G]"""
    accel_unit: str
    """the unit in the file: m/s^2 or G"""
    time_base: TimeBase
    sample_rate_hz: float
    columns: dict[str, str]
    """role (t, x, y, z, speed) → the column name as in the file"""
    gravity_g: float
    """the mean specific force's magnitude (GRAVITY_BLOCK_S blocks, their median) [G]"""
    repairs: Repairs
    speed_t_s: np.ndarray | None = None
    speed_kn: np.ndarray | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1] - self.t_s[0])

    def describe(self) -> dict:
        return {
            "format": self.format,
            "accel_unit": self.accel_unit,
            "axes": "xyz" if self.accel_g.shape[1] == 3 else "vertical",
            "time_base": self.time_base,
            "sample_rate_hz": round(self.sample_rate_hz, 3),
            "samples": int(self.t_s.size),
            "duration_s": round(self.duration_s, 3),
            "columns": dict(self.columns),
            "speed_samples": 0 if self.speed_kn is None else int(self.speed_kn.size),
            "gravity_g": round(self.gravity_g, 4),
            "repairs": self.repairs.describe(),
            "notes": list(self.notes),
        }


# --- CSV tables ----------------------------------------------------------------------------------


@dataclass
class _Table:
    name: str
    data: bytes
    text: str
    """`data` decoded"""
    header: list[str]
    separator: str
    decimal_comma: bool
    body_start: int
    """index in `text` where the data begin"""
    body_offset: int
    """the same in `data`"""
    header_line: int
    """1-based line number of the header in the file"""

    def index(self, pattern: str) -> int | None:
        regex = re.compile(pattern, re.IGNORECASE)
        return next((i for i, name in enumerate(self.header) if regex.fullmatch(name)), None)

    def columns(self, indices: list[int]) -> np.ndarray:
        """The numeric columns, (rows, len(indices)); refused naming the first bad row and value."""
        # The file's own bytes, read where they are: each copy of the body (a slice, a replace, an
        # encode) costs the file's size again (recordings/worker.LIMITS).
        body, start = self.data, self.body_offset
        if self.decimal_comma:
            body = body.replace(b",", b".")  # the same length: the body starts where it did
        if body.find(b'"', start) >= 0:
            start -= body.count(b'"', 0, start)
            body = body.replace(b'"', b"")
        stream = io.BytesIO(body)
        stream.seek(start)
        try:
            values = np.loadtxt(stream, delimiter=self.separator, usecols=indices, ndmin=2, dtype=float, comments=None)
        except (ValueError, IndexError):
            self._refuse_bad_row(indices)
            raise RecordingError(
                f"{self.name}: the data cannot be read as numbers", code="file_unreadable", params={"file": self.name}
            ) from None
        if values.shape[0] == 0:
            raise RecordingError(
                f"{self.name}: no data rows under the header", code="file_no_rows", params={"file": self.name}
            )
        return values

    def _refuse_bad_row(self, indices: list[int]) -> None:
        body = self.text[self.body_start :]
        if self.decimal_comma:
            body = body.replace(",", ".")
        for offset, line in enumerate(body.replace('"', "").splitlines()):
            if not line.strip():
                continue
            cells = line.split(self.separator)
            row = self.header_line + 1 + offset
            for i in indices:
                if i >= len(cells):
                    raise RecordingError(
                        f"{self.name}: row {row} has {len(cells)} columns; column '{self.header[i]}' is missing",
                        code="file_missing_column",
                        params={"file": self.name, "column": self.header[i], "row": row, "columns": len(cells)},
                    )
                try:
                    float(cells[i])
                except ValueError:
                    value = cells[i].strip()[:40]
                    raise RecordingError(
                        f"{self.name}: column '{self.header[i]}', row {row}: {value!r} is not a number",
                        "decimal numbers" + (" with a decimal comma" if self.decimal_comma else ""),
                        code="file_not_a_number",
                        params={
                            "file": self.name,
                            "column": self.header[i],
                            "row": row,
                            "value": value,
                            "decimal_comma": self.decimal_comma,
                        },
                    ) from None


def _decode(data: bytes) -> tuple[str, str]:
    """The text and the encoding it was read in."""
    try:
        return data.decode("utf-8-sig"), "utf-8-sig"
    except UnicodeDecodeError:
        return data.decode("latin-1"), "latin-1"


def _table(name: str, data: bytes) -> _Table:
    text, encoding = _decode(data)
    start, line_no = 0, 1
    # The header is the first non-empty line.
    while start < len(text) and text[start] in "\r\n":
        line_no += text[start] == "\n"
        start += 1
    end = text.find("\n", start)
    if end < 0:
        raise RecordingError(
            f"{name}: a header line and data rows are needed", code="file_no_table", params={"file": name}
        )
    header_line = text[start:end].rstrip("\r")
    separator = ";" if ";" in header_line else "\t" if "\t" in header_line else ","
    header = [h.strip().strip('"').strip() for h in header_line.split(separator)]
    first_row_end = text.find("\n", end + 1)
    first_row = text[end + 1 : first_row_end if first_row_end >= 0 else len(text)]
    # phyphox in a decimal-comma locale writes "1,23" and separates with ";" or a tab.
    decimal_comma = separator != "," and "," in first_row
    bom = len(codecs.BOM_UTF8) if encoding == "utf-8-sig" and data.startswith(codecs.BOM_UTF8) else 0
    body_offset = bom + len(text[: end + 1].encode("latin-1" if encoding == "latin-1" else "utf-8"))
    return _Table(name, data, text, header, separator, decimal_comma, end + 1, body_offset, line_no)


# --- the formats -----------------------------------------------------------------------------------

_PHYPHOX_TIME = r"time \(s\)"
_PHYPHOX_AXIS = r"(?:acceleration )?{axis} \(m/s(?:\^2|²)\)"
_PHYPHOX_LINEAR = r"linear acceleration [xyz] \(m/s(?:\^2|²)\)"
_PHYPHOX_VELOCITY = r"velocity \(m/s\)"
_GENERIC_TIME = r"t|t_s|time|time_s|time \(s\)"
_UNIT_SUFFIX = {
    "g": "G",
    "_g": "G",
    " (g)": "G",
    " [g]": "G",
    "_mps2": "m/s^2",
    " (m/s^2)": "m/s^2",
    " [m/s^2]": "m/s^2",
    " (m/s²)": "m/s^2",
}


def _phyphox_accel(table: _Table) -> tuple[np.ndarray, dict[str, str]] | None:
    t = table.index(_PHYPHOX_TIME)
    axes = [table.index(_PHYPHOX_AXIS.format(axis=a)) for a in "xyz"]
    if t is None or any(a is None for a in axes):
        return None
    values = table.columns([t, *axes])  # type: ignore[list-item]
    names = {"t": table.header[t], **{a: table.header[i] for a, i in zip("xyz", axes)}}  # type: ignore[index]
    return values, names


def _phyphox_speed(table: _Table) -> tuple[np.ndarray, dict[str, str]] | None:
    t, v = table.index(_PHYPHOX_TIME), table.index(_PHYPHOX_VELOCITY)
    if t is None or v is None:
        return None
    return table.columns([t, v]), {"speed": f"{table.name}: {table.header[v]}"}


def _refuse_linear(table: _Table) -> None:
    if table.index(_PHYPHOX_LINEAR) is not None:
        raise RecordingError(
            f"{table.name}: 'Linear Acceleration' has gravity removed by the phone, so the vertical cannot be found",
            "phyphox 'Acceleration with g' (the accelerometer with gravity)",
            code="file_linear_acceleration",
            params={"file": table.name},
        )


def _too_many_members() -> RecordingError:
    return RecordingError(
        f"the zip has more members than a phyphox export (at most {MAX_ZIP_MEMBERS})",
        f"at most {MAX_ZIP_MEMBERS} files in the zip",
        code="file_zip_too_many_members",
        params={"max_members": MAX_ZIP_MEMBERS},
    )


def _check_zip_directory(data: bytes) -> None:
    """The member count and directory size the zip's end record states, before zipfile lists the directory
    (it reads every entry within the stated size, whatever count is stated). No end record: zipfile says
    the zip cannot be opened."""
    end = data.rfind(b"PK\x05\x06", max(0, len(data) - 22 - 0xFFFF))
    if end < 0 or len(data) < end + 22:
        return
    members = int.from_bytes(data[end + 10 : end + 12], "little")
    directory_bytes = int.from_bytes(data[end + 12 : end + 16], "little")
    if members > MAX_ZIP_MEMBERS or directory_bytes > MAX_ZIP_MEMBERS * _ZIP_DIRECTORY_ENTRY_BYTES:
        raise _too_many_members()


# What zipfile and zlib raise for a damaged archive or member (a bad length, a stored block cut short, a
# negative seek, an unknown compression method): the file's fault, never the service's.
_ZIP_DAMAGE = (zipfile.BadZipFile, zlib.error, OSError, EOFError, ValueError, RuntimeError, NotImplementedError)


def _zip(data: bytes) -> Recording:
    _check_zip_directory(data)
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
        listed = archive.infolist()
        members = [m for m in listed if m.filename.lower().endswith(".csv") and not m.is_dir()]
    except _ZIP_DAMAGE:
        raise RecordingError("the zip archive cannot be opened", code="file_zip_unreadable") from None
    if len(listed) > MAX_ZIP_MEMBERS:
        raise _too_many_members()
    if sum(m.file_size for m in members) > MAX_UNCOMPRESSED_BYTES:
        raise RecordingError(
            f"the zip unpacks to more than {MAX_UNCOMPRESSED_BYTES // 2**20} MiB of CSV",
            f"at most {MAX_UNCOMPRESSED_BYTES // 2**20} MiB of CSV",
            code="file_zip_too_large",
            params={"max_bytes": MAX_UNCOMPRESSED_BYTES},
        )
    tables = []
    for member in members:
        if member.filename.lower().startswith("meta/"):
            continue
        try:
            content = archive.read(member)
        except _ZIP_DAMAGE:
            raise RecordingError(
                f"{member.filename}: cannot be unpacked", code="file_zip_unreadable", params={"file": member.filename}
            ) from None
        try:
            tables.append(_table(member.filename, content))
        except RecordingError:
            continue
    if any(_is_sensor_logger(table) for table in tables):
        return _sensor_logger_zip(tables)
    accel = speed = linear = None
    for table in tables:
        if accel is None and (found := _phyphox_accel(table)) is not None:
            accel = found
            continue
        if speed is None and (found := _phyphox_speed(table)) is not None:
            speed = found
            continue
        linear = linear or table
    if accel is None and linear is not None:
        _refuse_linear(linear)
    if accel is None:
        raise RecordingError(
            "no accelerometer CSV in the zip (columns 'Time (s)', 'Acceleration x/y/z (m/s^2)')",
            "a phyphox 'Acceleration with g' export, or Sensor Logger's with TotalAcceleration or Accelerometer and Gravity",
            code="file_zip_no_accelerometer",
            params={"files": [m.filename for m in members][:8]},
        )
    return _recording(
        "phyphox-zip", accel[0][:, 0], accel[0][:, 1:] / STANDARD_G_MPS2, "m/s^2", "experiment_time_s", accel[1], speed
    )


def _phyphox_csv(table: _Table) -> Recording | None:
    accel = _phyphox_accel(table)
    if accel is None:
        _refuse_linear(table)
        return None
    values, names = accel
    speed = _phyphox_speed(table)
    return _recording(
        "phyphox-csv", values[:, 0], values[:, 1:] / STANDARD_G_MPS2, "m/s^2", "experiment_time_s", names, speed
    )


# Sensor Logger (docs: github.com/tszheichoi/awesome-sensor-logger, UNITS.md): `time` in ns since 1970
# shared by every sensor's CSV, axes in m/s². Accelerometer.csv has gravity removed (user acceleration),
# TotalAcceleration.csv (Android) has it; iOS writes Accelerometer.csv and Gravity.csv, whose sum is the
# accelerometer with gravity (iOS flips the sign of every axis, which the vertical does not depend on).
# Older versions name the axes `ACCELEROMETER X (m/s²)`, `GRAVITY X (m/s²)`.
_SENSOR_LOGGER_AXIS = r"(?:[a-z ]+ )?{axis}(?: \(m/s(?:\^2|²)\))?"
NS_PER_S = 1e9


def _is_sensor_logger(table: _Table) -> bool:
    return table.index("time") is not None and table.index("seconds_elapsed") is not None


def _sensor_logger_axes(table: _Table) -> tuple[np.ndarray, dict[str, str]] | None:
    """(time [ns], x, y, z [m/s²]) rows and the columns' names, or None if the table is not a sensor's."""
    t, elapsed = table.index("time"), table.index("seconds_elapsed")
    found = [table.index(_SENSOR_LOGGER_AXIS.format(axis=a)) for a in "xyz"]
    axes = [i for i in found if i is not None]
    if t is None or elapsed is None or len(axes) != 3:
        return None
    values = _sensor_rows(table, [t, *axes])
    if values is None:
        return None
    names = {"t": f"{table.name}: {table.header[t]}"}
    names.update({a: f"{table.name}: {table.header[i]}" for a, i in zip("xyz", axes)})
    return values, names


def _sensor_rows(table: _Table, indices: list[int]) -> np.ndarray | None:
    """The columns, or None for a sensor Sensor Logger wrote its header only for (no GPS fix indoors, a
    sensor the phone lacks)."""
    try:
        return table.columns(indices)
    except RecordingError as error:
        if error.code == "file_no_rows":
            return None
        raise


def _sensor_logger_recording(fmt: str, values: np.ndarray, names: dict[str, str], location: _Table | None) -> Recording:
    start_ns = values[0, 0]
    speed = None
    if location is not None:
        t, v = location.index("time"), location.index("speed")
        fixes = None if t is None or v is None else _sensor_rows(location, [t, v])
        if fixes is not None and v is not None:
            fixes[:, 0] = (fixes[:, 0] - start_ns) / NS_PER_S
            speed = fixes, {"speed": f"{location.name}: {location.header[v]}"}
    t_s = (values[:, 0] - start_ns) / NS_PER_S
    return _recording(fmt, t_s, values[:, 1:] / STANDARD_G_MPS2, "m/s^2", "epoch_ns", names, speed)


def _sensor_logger_zip(tables: list[_Table]) -> Recording:
    by_name = {table.name.rsplit("/", 1)[-1].lower(): table for table in tables}
    location = by_name.get("location.csv")
    total = by_name.get("totalacceleration.csv")
    if total is not None and (found := _sensor_logger_axes(total)) is not None:
        return _sensor_logger_recording("sensor-logger-zip", *found, location)
    accel = by_name.get("accelerometer.csv")
    found = None if accel is None else _sensor_logger_axes(accel)
    if found is None:
        raise RecordingError(
            "no accelerometer CSV in the Sensor Logger zip (TotalAcceleration.csv, or Accelerometer.csv and Gravity.csv)",
            "a Sensor Logger export with TotalAcceleration, or Accelerometer and Gravity",
            code="file_zip_no_accelerometer",
            params={"files": [table.name for table in tables][:8]},
        )
    values, names = found
    gravity_table = by_name.get("gravity.csv")
    gravity = None if gravity_table is None else _sensor_logger_axes(gravity_table)
    if gravity is not None:
        # The sum at the accelerometer's times; gravity moves slowly, so between its own samples it is
        # interpolated. Accelerometer samples outside gravity's time span are left out.
        g_values = gravity[0]
        if g_values.shape == values.shape and np.array_equal(g_values[:, 0], values[:, 0]):
            values = np.column_stack([values[:, 0], values[:, 1:] + g_values[:, 1:]])
        else:
            inside = (values[:, 0] >= g_values[0, 0]) & (values[:, 0] <= g_values[-1, 0])
            values = values[inside]
            summed = [values[:, 1 + j] + np.interp(values[:, 0], g_values[:, 0], g_values[:, 1 + j]) for j in range(3)]
            values = np.column_stack([values[:, 0], *summed])
        names = {role: f"{name} + {gravity[1][role]}" if role != "t" else name for role, name in names.items()}
    if values.shape[0] < 2:
        raise RecordingError(
            "fewer than two samples",
            code="file_too_few_samples",
            params={"samples": int(values.shape[0]), "min_samples": 2},
        )
    # Without Gravity.csv, Accelerometer.csv alone has no gravity: the gravity check refuses it.
    return _sensor_logger_recording("sensor-logger-zip", values, names, location)


def _sensor_logger_csv(table: _Table) -> Recording | None:
    found = _sensor_logger_axes(table)
    if found is None:
        return None
    return _sensor_logger_recording("sensor-logger-csv", *found, None)


# AndroSensor (Android data logger): `;`-separated, every sensor in one row, `ACCELEROMETER X (m/s²)` with
# gravity beside `LINEAR ACCELERATION X (m/s²)`, `LOCATION Speed ( Kmh)`, `Time since start in ms`.
KN_PER_KMH = 1.0 / 1.852


def _androsensor(table: _Table) -> Recording | None:
    t = table.index(r"time since start in ms")
    found = [table.index(rf"accelerometer {a} \(m/s(?:\^2|²)\)") for a in "xyz"]
    axes = [i for i in found if i is not None]
    if t is None or len(axes) != 3:
        return None
    speed = table.index(r"location speed \( ?km/?h\)")
    values = table.columns([t, *axes] + ([speed] if speed is not None else []))
    t_s = values[:, 0] / 1000.0
    names = {"t": table.header[t], **{a: table.header[i] for a, i in zip("xyz", axes)}}
    speed_series = None
    if speed is not None:
        speed_series = np.column_stack([t_s, values[:, -1]]), {"speed": table.header[speed]}
    return _recording(
        "androsensor", t_s, values[:, 1:4] / STANDARD_G_MPS2, "m/s^2", "elapsed_ms", names, speed_series, KN_PER_KMH
    )


_CLOCK = re.compile(r"(?:(\d{4})-(\d{2})-(\d{2})[ T])?(\d{1,2}):(\d{2}):(\d{2})(?:[:.,](\d{1,6}))?")


def _lines(text: str, start: int) -> Iterator[str]:
    """The lines of `text` from `start`, one at a time."""
    end = len(text)
    while start < end:
        stop = text.find("\n", start)
        stop = end if stop < 0 else stop
        yield text[start:stop].rstrip("\r")
        start = stop + 1


def _clock_seconds(table: _Table, column: int) -> tuple[np.ndarray, bool]:
    """Physics Toolbox writes the time of day as HH:MM:SS:mmm (or HH:MM:SS.fff) on Android and the date
    and time, YYYY-MM-DD HH:MM:SS.ffff, on iOS. The seconds, and whether the stamps carry the date."""
    seconds = array.array("d")  # 8 bytes a row; a list of floats takes 32, a list of the lines ~70 more
    first_day = None
    for offset, line in enumerate(_lines(table.text, table.body_start)):
        if not line.strip():
            continue
        cell = line.split(table.separator)[column].strip().strip('"')
        match = _CLOCK.fullmatch(cell)
        day = 0
        if match is not None and match.group(1) is not None:
            try:
                day = date(*(int(g) for g in match.groups()[:3])).toordinal()
            except ValueError:
                match = None
        if match is None:
            row = table.header_line + 1 + offset
            raise RecordingError(
                f"column '{table.header[column]}', row {row}: {cell[:40]!r} is not a time",
                "seconds, HH:MM:SS:mmm, or YYYY-MM-DD HH:MM:SS.ffff",
                code="file_not_a_time",
                params={"column": table.header[column], "row": row, "value": cell[:40]},
            )
        first_day = day if first_day is None else first_day
        h, m, s, frac = match.groups()[3:]
        fraction = float(f"0.{frac}") if frac else 0.0
        seconds.append((day - first_day) * 86400 + int(h) * 3600 + int(m) * 60 + int(s) + fraction)
    t = np.array(seconds, dtype=float)
    del seconds
    dated = bool(first_day)
    if not dated:
        # A crossing past midnight: the clock restarts at 0.
        t += 86400.0 * np.concatenate([[0], np.cumsum(np.diff(t) < -43200.0)])
    return t, dated


def _physics_toolbox(table: _Table) -> Recording | None:
    t = table.index(r"time|time \(s\)")
    axes = [table.index(f"gF{a}") for a in "xyz"]
    if t is None or any(a is None for a in axes):
        return None
    first = table.text[table.body_start :].lstrip("\r\n").split("\n", 1)[0].split(table.separator)
    clock = t < len(first) and ":" in first[t]
    values = table.columns(axes)  # type: ignore[arg-type]
    time_base: TimeBase = "seconds"
    if clock:
        times, dated = _clock_seconds(table, t)
        time_base = "date_time" if dated else "time_of_day"
    else:
        times = table.columns([t])[:, 0]
    names = {"t": table.header[t], **{a: table.header[i] for a, i in zip("xyz", axes)}}  # type: ignore[index]
    return _recording("physics-toolbox", times, values, "G", time_base, names, None)


def _unit_column(table: _Table, base: str) -> tuple[int, str | None] | None:
    for i, name in enumerate(table.header):
        low = name.lower()
        if low == base:
            return i, None
        for suffix, unit in _UNIT_SUFFIX.items():
            if low == base + suffix:
                return i, unit
    return None


def _generic(table: _Table) -> Recording | None:
    t = table.index(_GENERIC_TIME)
    z = _unit_column(table, "az")
    if t is None or z is None:
        return None
    x, y = _unit_column(table, "ax"), _unit_column(table, "ay")
    axis_columns = [x, y, z] if x is not None and y is not None else [z]
    speed = table.index(r"speed_kn|speed \(kn\)")
    indices = [t, *(c[0] for c in axis_columns)] + ([speed] if speed is not None else [])
    values = table.columns(indices)
    accel = values[:, 1 : 1 + len(axis_columns)]
    names = {
        "t": table.header[t],
        **{role: table.header[c[0]] for role, c in zip("xyz" if len(axis_columns) == 3 else "z", axis_columns)},
    }
    units = {c[1] for c in axis_columns if c[1] is not None}
    if len(units) > 1:
        raise RecordingError(
            "the acceleration columns are in different units",
            "one unit for ax, ay, az",
            code="file_mixed_units",
            params={"columns": [table.header[c[0]] for c in axis_columns]},
        )
    unit = units.pop() if units else _guess_unit(accel, table.header[z[0]])
    if unit == "m/s^2":
        accel = accel / STANDARD_G_MPS2
    speed_series = None
    if speed is not None:
        speed_series = (values[:, [0, -1]], {"speed": table.header[speed]})
    return _recording("generic", values[:, 0], accel, unit, "seconds", names, speed_series, speed_factor=1.0)


def _guess_unit(accel: np.ndarray, column: str) -> str:
    """Told by gravity. A mean under 0.7 in either unit has none: read as G, the gravity check
    (file_no_gravity) refuses it as it refuses any gravity-free file."""
    level = float(np.linalg.norm(np.nanmean(accel, axis=0)))
    if level <= 1.3:
        return "G"
    if 0.7 * STANDARD_G_MPS2 <= level <= 1.3 * STANDARD_G_MPS2:
        return "m/s^2"
    raise RecordingError(
        f"column '{column}': the unit cannot be told from the values (mean {level:.3g})",
        "a signal with gravity (about 1 G or 9.8 m/s^2), or the unit in the name: az_g or az_mps2",
        code="file_unit_unknown",
        params={"column": column, "mean": float(f"{level:.3g}")},
    )


def _check_speed(speed_kn: np.ndarray, column: str) -> None:
    bad = np.flatnonzero((speed_kn < 0) | (speed_kn > 100))
    if bad.size:
        value = float(f"{speed_kn[bad[0]]:g}")
        raise RecordingError(
            f"column '{column}': speed {value:g} kn is out of range",
            "0 to 100 kn",
            code="file_speed_out_of_range",
            params={"column": column, "value": value, "min": 0, "max": 100},
        )


def _recording(
    fmt: str,
    t: np.ndarray,
    accel: np.ndarray,
    unit: str,
    time_base: TimeBase,
    names: dict[str, str],
    speed: tuple[np.ndarray, dict[str, str]] | None,
    speed_factor: float = KN_PER_MPS,
) -> Recording:
    bad = np.flatnonzero(~np.isfinite(accel).all(axis=1) | ~np.isfinite(t))
    if bad.size:
        raise RecordingError(
            f"row {int(bad[0]) + 2}: a time or acceleration value is missing or not a number",
            code="file_value_missing",
            params={"row": int(bad[0]) + 2},
        )
    t, accel, rate, repairs = _repair_time(t, accel, names["t"])
    gravity = _gravity_g(t, accel)
    if not GRAVITY_MIN_G <= gravity <= GRAVITY_MAX_G:
        columns = [names[a] for a in "xyz" if a in names]
        raise RecordingError(
            f"the acceleration's gravity is {gravity:.3f} G, not about 1 G: gravity was removed from the data, "
            "or the unit is not the one the file says",
            f"the accelerometer with gravity: {GRAVITY_MIN_G:g} to {GRAVITY_MAX_G:g} G",
            code="file_no_gravity",
            params={
                "columns": columns,
                "gravity_g": round(gravity, 3),
                "min_g": GRAVITY_MIN_G,
                "max_g": GRAVITY_MAX_G,
            },
        )
    notes = []
    speed_t = speed_kn = None
    if speed is not None:
        values, speed_names = speed
        ok = np.isfinite(values).all(axis=1) & (values[:, 1] >= 0)
        if (~ok).any():
            notes.append(f"{int((~ok).sum())} location rows without a speed fix were left out")
        speed_t, speed_kn = values[ok, 0] - t[0], values[ok, 1] * speed_factor
        names = {**names, **speed_names}
        _check_speed(speed_kn, speed_names["speed"])
    return Recording(
        fmt,
        t - t[0],
        np.ascontiguousarray(accel),
        unit,
        time_base,
        rate,
        names,
        gravity,
        repairs,
        speed_t,
        speed_kn,
        notes,
    )


def _gravity_g(t: np.ndarray, accel: np.ndarray) -> float:
    block = np.floor((t - t[0]) / GRAVITY_BLOCK_S).astype(np.int64)
    counts = np.bincount(block)
    used = counts > 0
    means = np.column_stack([np.bincount(block, weights=accel[:, j])[used] for j in range(accel.shape[1])])
    return float(np.median(np.linalg.norm(means / counts[used, None], axis=1)))


def _first_row(i: int) -> int:
    """The file's row of sample i (the header is row 1)."""
    return i + 2


def _repair_time(t: np.ndarray, accel: np.ndarray, column: str) -> tuple[np.ndarray, np.ndarray, float, Repairs]:
    """The samples with repeated time stamps left out; the rate; the gaps and the stretches between
    the long ones. Refused: fewer than two samples, too many, times that go back, too low a rate, and
    no stretch of MIN_DURATION_S without a long gap."""
    if t.size > MAX_SAMPLES:
        raise RecordingError(
            f"{t.size} samples are more than the analysis takes",
            f"at most {MAX_SAMPLES} samples",
            code="file_too_many_samples",
            params={"samples": int(t.size), "max_samples": MAX_SAMPLES},
        )
    if t.size < 2:
        raise RecordingError(
            "fewer than two samples", code="file_too_few_samples", params={"samples": int(t.size), "min_samples": 2}
        )
    dt = np.diff(t)
    back = np.flatnonzero(dt < 0)
    if back.size:
        i = int(back[0])
        raise RecordingError(
            f"column '{column}', row {_first_row(i + 1)}: time {t[i + 1]:.6g} s does not follow {t[i]:.6g} s",
            "times that do not go back",
            code="file_time_not_increasing",
            params={
                "column": column,
                "row": _first_row(i + 1),
                "value": float(f"{t[i + 1]:.6g}"),
                "previous": float(f"{t[i]:.6g}"),
            },
        )
    # Of the rows with one time stamp the last is kept: a phone logging one reading twice says nothing new,
    # and Physics Toolbox on iOS writes a stamp up to three times with the new reading last.
    keep = np.concatenate([dt > 0, [True]])
    del dt
    duplicates = int(t.size - keep.sum())
    if duplicates:  # a copy of every column otherwise for nothing (recordings/worker.LIMITS)
        t, accel = t[keep], accel[keep]
    if t.size < 2:
        raise RecordingError(
            "fewer than two samples", code="file_too_few_samples", params={"samples": int(t.size), "min_samples": 2}
        )
    dt = np.diff(t)
    step = float(np.median(dt))
    hole = dt > GAP_STEPS * step
    # The rate the samples came at within the stretches (holes bridged count, gaps split off do not): the
    # median step of jittering stamps is biased, and a phone that stamps at 1 ms with 2-7 ms between
    # samples (Physics Toolbox, Android) would otherwise be said to sample at the rate of its short steps.
    within = dt <= MAX_FILLED_GAP_S
    rate = 1.0 / float((dt if within.all() or not within.any() else dt[within]).mean())
    del within
    if rate < MIN_RATE_HZ:
        raise RecordingError(
            f"column '{column}': sampling rate {rate:.3g} Hz is under {MIN_RATE_HZ:g} Hz",
            f"at least {MIN_RATE_HZ:g} Hz",
            code="file_rate_too_low",
            params={"column": column, "rate_hz": float(f"{rate:.3g}"), "min_hz": MIN_RATE_HZ},
        )
    long = np.flatnonzero(dt > MAX_FILLED_GAP_S)
    filled = hole & (dt <= MAX_FILLED_GAP_S)
    bounds = np.concatenate([[0], long + 1, [t.size]])
    stretches = [(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:])]
    kept = [(a, b) for a, b in stretches if t[b - 1] - t[a] >= MIN_DURATION_S]
    if not kept:
        if long.size:
            i = int(long[0])
            rows = np.flatnonzero(keep)
            raise RecordingError(
                f"column '{column}': no stretch of {MIN_DURATION_S:g} s without a gap longer than "
                f"{MAX_FILLED_GAP_S:g} s (the first: {dt[i]:.3g} s after time {t[i]:.6g} s, row {_first_row(rows[i + 1])})",
                f"at least {MIN_DURATION_S:g} s between gaps longer than {MAX_FILLED_GAP_S:g} s",
                code="file_gap",
                params={
                    "column": column,
                    "row": _first_row(int(rows[i + 1])),
                    "gap_s": float(f"{dt[i]:.3g}"),
                    "after": float(f"{t[i]:.6g}"),
                    "max_gap_s": MAX_FILLED_GAP_S,
                    "min_s": MIN_DURATION_S,
                },
            )
        raise RecordingError(
            f"the recording lasts {t[-1] - t[0]:.3g} s",
            f"at least {MIN_DURATION_S:g} s",
            code="file_too_short",
            params={"duration_s": float(f"{t[-1] - t[0]:.3g}"), "min_s": MIN_DURATION_S},
        )
    t0 = t[0]
    repairs = Repairs(
        duplicate_times_removed=duplicates,
        gaps_filled=int(filled.sum()),
        longest_gap_filled_s=round(float(dt[filled].max()), 4) if filled.any() else None,
        gaps_split=[Gap(round(float(t[i] - t0), 3), round(float(dt[i]), 3)) for i in long],
        stretches_s=[(round(float(t[a] - t0), 3), round(float(t[b - 1] - t0), 3)) for a, b in kept],
        left_out_s=[
            (round(float(t[a] - t0), 3), round(float(t[b - 1] - t0), 3)) for a, b in stretches if (a, b) not in kept
        ],
    )
    return t, accel, rate, repairs


def too_large(size_bytes: int) -> RecordingError:
    return RecordingError(
        f"the file has {size_bytes} bytes",
        f"at most {MAX_FILE_BYTES // 2**20} MiB",
        code="file_too_large",
        params={"size_bytes": size_bytes, "max_bytes": MAX_FILE_BYTES},
    )


def parse_recording(data: bytes, filename: str = "") -> Recording:
    """The recording in `data` (the file's bytes; `filename` only names it in messages)."""
    if len(data) > MAX_FILE_BYTES:
        raise too_large(len(data))
    if not data.strip():
        raise RecordingError("the file is empty", code="file_empty")
    if data[:4] == b"PK\x03\x04":
        return _zip(data)
    table = _table(filename or "file", data)
    for reader in (_androsensor, _phyphox_csv, _sensor_logger_csv, _physics_toolbox, _generic):
        recording = reader(table)
        if recording is not None:
            return recording
    shown = ", ".join(repr(h) for h in table.header[:8])
    raise RecordingError(
        f"no usable acceleration columns (header: {shown})",
        "phyphox 'Time (s)' + 'Acceleration x/y/z (m/s^2)'; Sensor Logger time,seconds_elapsed,z,y,x; "
        "Physics Toolbox time,gFx,gFy,gFz; or t and az",
        code="file_no_axis",
        params={"header": [h[:40] for h in table.header[:8]]},
    )
