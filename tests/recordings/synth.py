"""Recordings generated for the tests (and the benchmark): a seat's vertical acceleration made of one
cycle per wave encounter with known amplitudes and periods, seen by a phone in a known orientation,
with noise and engine vibration on top, written out in the formats the service reads."""

from __future__ import annotations

import io
import zipfile
from dataclasses import dataclass

import numpy as np

G = 9.80665
UP_PER_DOWN = 1.4  # upward amplitudes this much larger than downward ones, as in slamming craft


@dataclass
class Synthetic:
    t_s: np.ndarray
    vertical_g: np.ndarray
    """the seat's true vertical acceleration, up positive [G]"""
    accel_g: np.ndarray
    """(n, 3) what the phone measures: specific force on its own axes [G]"""
    down_g: np.ndarray
    """the downward amplitude of each complete cycle"""
    up_g: np.ndarray
    period_s: np.ndarray
    cycle_start_s: np.ndarray
    speed_t_s: np.ndarray | None = None
    speed_kn: np.ndarray | None = None
    slam_t_s: np.ndarray | None = None
    """when each slam starts"""
    slam_peak_g: np.ndarray | None = None
    """the true largest vertical acceleration during each slam (wave and pulse) [G]"""
    up_axis: np.ndarray | None = None
    """(n, 3) the upward unit vector on the phone's axes (gravity as the phone sees it, in G)"""


def rayleigh(rng: np.random.Generator, sigma: float, n: int, floor: float = 0.06, avoid=(1.0, 0.03)) -> np.ndarray:
    """Rayleigh amplitudes; the few below `floor` lifted to it (a cycle too small to cross the ±0.02 G
    hysteresis is not an encounter), and none within avoid[1] of avoid[0] (1 G), so that counts of
    excursions beyond 1 G are exact rather than a matter of rounding."""
    x = np.maximum(rng.rayleigh(sigma, n), floor)
    near = np.abs(x - avoid[0]) < avoid[1]
    x[near] = avoid[0] + np.where(x[near] >= avoid[0], 1, -1) * avoid[1] * 1.5
    return x


def rotation(axis: np.ndarray, angle_rad: np.ndarray) -> np.ndarray:
    """Rotation matrices (Rodrigues), shape angle.shape + (3, 3)."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    angle = np.asarray(angle_rad, dtype=float)[..., None, None]
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def crossing(fs_hz: float, duration_s: float, *, sigma_g: float = 0.35, period_s: float = 1.2, jitter: float = 0.15,
             seed: int = 1, noise_g: float = 0.0, vibration: tuple[tuple[float, float], ...] = (),
             tilt_deg: float = 0.0, turn_deg: float = 0.0, time_jitter_s: float = 0.0,
             speed_steps: tuple[tuple[float, float], ...] = (), max_down_g: float | None = None,
             slams: tuple[int, float, float] | None = None, slam_phase: float = 1.0,
             ringing: tuple[float, float, float] | None = None) -> Synthetic:
    """`tilt_deg`: a fixed orientation (rotated this much about an oblique axis); `turn_deg`: turned
    this much more, evenly, over the recording. speed_steps: (until_s, speed_kn) pieces, with a 30 s ramp
    between them, as a location track at 1 Hz. max_down_g: no downward amplitude above it.
    slams: (count, height_g, duration_s): a half-sine pulse that high and long in that many evenly spread
    cycles of at least 0.3 G downwards, starting at slam_phase of the downward half (1: as it turns upwards; 0.6: just past the
    trough, the bow meeting the water while still falling); ringing: (hz, amplitude_g, decay_s) after each."""
    rng = np.random.default_rng(seed)
    n_cycles = int(duration_s / period_s * 1.3) + 10
    periods = period_s * (1.0 + jitter * rng.uniform(-1, 1, n_cycles))
    down = rayleigh(rng, sigma_g, n_cycles)
    if max_down_g is not None:
        down = np.minimum(down, max_down_g)
    up = UP_PER_DOWN * down
    starts = np.concatenate([[0.0], np.cumsum(periods)])
    # The record ends in the trough of a cycle, so that the crossing before it is unambiguous; that
    # last cycle is incomplete, and so is the first (no crossing before t = 0).
    last = int(np.searchsorted(starts, duration_s)) - 1
    down[last] = max(down[last], 0.3)
    up[last] = UP_PER_DOWN * down[last]
    end = starts[last] + 0.5 * periods[last] * up[last] / (up[last] + down[last])
    t = np.arange(int(end * fs_hz)) / fs_hz
    if time_jitter_s:
        t = t + rng.uniform(-time_jitter_s, time_jitter_s, t.size)
        t[0] = 0.0

    def wave(times: np.ndarray) -> np.ndarray:
        k = np.searchsorted(starts, times, side="right") - 1
        tau = times - starts[k]
        # Down then up, each half a sine; the halves last in inverse proportion to their amplitudes, so
        # that every cycle has zero mean acceleration, as the motion of a craft that stays afloat does.
        t_down = periods[k] * up[k] / (up[k] + down[k])
        t_up = periods[k] - t_down
        return np.where(tau < t_down, -down[k] * np.sin(np.pi * tau / t_down),
                        up[k] * np.sin(np.pi * (tau - t_down) / t_up))

    a = wave(t)
    complete = np.arange(1, last)
    slam_t = slam_peak = None
    if slams is not None:
        count, height, width = slams
        # slams come with the larger waves: cycles of at least 0.3 G downwards
        big = np.flatnonzero(down[:last] >= 0.3)
        chosen = big[np.linspace(1, big.size - 2, count).astype(int)]
        slam_t = starts[chosen] + slam_phase * periods[chosen] * up[chosen] / (up[chosen] + down[chosen])
        fine = np.linspace(0.0, width, 2001)
        slam_peak = np.array([float((wave(t0 + fine) + height * np.sin(np.pi * fine / width)).max()) for t0 in slam_t])
        for t0 in slam_t:
            here = (t >= t0) & (t < t0 + width)
            a[here] += height * np.sin(np.pi * (t[here] - t0) / width)
            if ringing is not None:
                hz, amplitude, decay = ringing
                after = t >= t0 + width
                tau = t[after] - t0 - width
                a[after] += amplitude * np.exp(-tau / decay) * np.sin(2 * np.pi * hz * tau)
    measured = a.copy()
    if noise_g:
        measured = measured + rng.normal(0.0, noise_g, t.size)
    for hz, amplitude in vibration:
        measured = measured + amplitude * np.sin(2 * np.pi * hz * t + rng.uniform(0, 2 * np.pi))
    world = np.column_stack([np.zeros_like(t), np.zeros_like(t), 1.0 + measured])
    fixed = rotation([1.0, 2.0, 0.5], np.radians(tilt_deg))
    turning = rotation([0.3, -1.0, 0.2], np.radians(turn_deg) * t / t[-1])
    # phone axes = Rᵀ·world for the phone's rotation R
    phone = np.einsum("ji,nj->ni", fixed, world)
    phone = np.einsum("nji,nj->ni", turning, phone)
    up_axis = np.einsum("nji,nj->ni", turning, np.einsum("ji,nj->ni", fixed, np.tile([0.0, 0.0, 1.0], (t.size, 1))))
    speed_t = speed_kn = None
    if speed_steps:
        speed_t = np.arange(0.0, duration_s, 1.0)
        speed_kn = np.empty_like(speed_t)
        previous, begin = speed_steps[0][1], 0.0
        for until, value in speed_steps:
            ramp = np.clip((speed_t - begin) / 30.0, 0.0, 1.0) if begin > 0 else 1.0
            here = (speed_t >= begin) & (speed_t < until)
            speed_kn[here] = (previous + (value - previous) * ramp)[here] if begin > 0 else value
            previous, begin = value, until
        speed_kn = speed_kn + rng.normal(0.0, 0.3, speed_kn.size)
    return Synthetic(t, a, phone, down[complete], up[complete], periods[complete], starts[complete], speed_t, speed_kn,
                     slam_t, slam_peak, up_axis)


def _num(values: np.ndarray, decimal_comma: bool, digits: int = 6) -> list[str]:
    text = [f"{v:.{digits}f}" for v in values]
    return [s.replace(".", ",") for s in text] if decimal_comma else text


def without_gravity(s: Synthetic) -> Synthetic:
    """What a phone's gravity-removed accelerometer records of the same crossing."""
    return Synthetic(**{**s.__dict__, "accel_g": s.accel_g - s.up_axis})


def phyphox_csv(s: Synthetic, *, locale: str = "en", plain_axes: bool = False) -> bytes:
    """phyphox 'Acceleration with g' export: comma-separated with decimal point, or (locale 'de')
    semicolon-separated with decimal comma; header quoted. plain_axes: the headers "X (m/s^2)" … of
    phyphox's accelerometer export."""
    comma = locale != "en"
    sep = ";" if comma else ","
    axes = ("X (m/s^2)", "Y (m/s^2)", "Z (m/s^2)") if plain_axes else (
        "Acceleration x (m/s^2)", "Acceleration y (m/s^2)", "Acceleration z (m/s^2)")
    header = sep.join(f'"{h}"' for h in ("Time (s)", *axes, "Absolute acceleration (m/s^2)"))
    ms2 = s.accel_g * G
    columns = [_num(s.t_s, comma, 9)] + [_num(ms2[:, j], comma) for j in range(3)] + [_num(np.linalg.norm(ms2, axis=1), comma)]
    rows = (sep.join(cells) for cells in zip(*columns))
    return (header + "\n" + "\n".join(rows) + "\n").encode()


def phyphox_location_csv(s: Synthetic, *, locale: str = "en") -> bytes:
    comma = locale != "en"
    sep = ";" if comma else ","
    names = ("Time (s)", "Latitude (°)", "Longitude (°)", "Height (m)", "Velocity (m/s)", "Direction (°)",
             "Horizontal Accuracy (m)", "Vertical Accuracy (m)")
    n = s.speed_t_s.size
    mps = s.speed_kn * 1852.0 / 3600.0
    columns = [_num(s.speed_t_s, comma, 3), _num(np.full(n, 24.34), comma), _num(np.full(n, 124.15), comma),
               _num(np.zeros(n), comma, 1), _num(mps, comma, 3), _num(np.full(n, 210.0), comma, 1),
               _num(np.full(n, 4.0), comma, 1), _num(np.full(n, 6.0), comma, 1)]
    header = sep.join(f'"{h}"' for h in names)
    return (header + "\n" + "\n".join(sep.join(c) for c in zip(*columns)) + "\n").encode("utf-8")


def phyphox_zip(s: Synthetic, *, locale: str = "en") -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("Accelerometer.csv", phyphox_csv(s, locale=locale))
        if s.speed_kn is not None:
            archive.writestr("Location.csv", phyphox_location_csv(s, locale=locale))
        archive.writestr("meta/device.csv", '"property","value"\n"deviceModel","test"\n')
    return buffer.getvalue()


def physics_toolbox_csv(s: Synthetic, *, clock: bool = False) -> bytes:
    if clock:
        start = 9 * 3600 + 30 * 60
        times = []
        for v in s.t_s:
            ms = int(round((start + v) * 1000))
            times.append(f"{ms // 3600000:02d}:{ms // 60000 % 60:02d}:{ms // 1000 % 60:02d}:{ms % 1000:03d}")
    else:
        times = [f"{v:.4f}" for v in s.t_s]
    rows = (f"{t},{x:.5f},{y:.5f},{z:.5f},{np.sqrt(x * x + y * y + z * z):.5f}"
            for t, (x, y, z) in zip(times, s.accel_g))
    return ("time,gFx,gFy,gFz,TgF\n" + "\n".join(rows) + "\n").encode()


def generic_csv(s: Synthetic, *, unit: str = "G", header_unit: bool = False, with_speed: bool = False,
                gravity: bool = True) -> bytes:
    """t, az (the vertical specific force: 1 G at rest; 0 with gravity removed) and optionally speed_kn
    per sample."""
    az = (float(gravity) + s.vertical_g) * (G if unit == "m/s^2" else 1.0)
    name = "az" if not header_unit else ("az_g" if unit == "G" else "az_mps2")
    lines = [f"t,{name}" + (",speed_kn" if with_speed else "")]
    speed = np.interp(s.t_s, s.speed_t_s, s.speed_kn) if with_speed else None
    for i, (t, a) in enumerate(zip(s.t_s, az)):
        lines.append(f"{t:.5f},{a:.6f}" + (f",{speed[i]:.2f}" if with_speed else ""))
    return ("\n".join(lines) + "\n").encode()


def long_phyphox_csv(min_bytes: int) -> bytes:
    """A phyphox CSV of 200 Hz three-axis data of at least `min_bytes` (50 MB: ~75 min), a 10-minute
    crossing repeated with the times running on: for the upload tests and benchmark."""
    block = crossing(200, 600, tilt_deg=30, seed=50)
    ms2 = block.accel_g * G
    rows = [f"{x:.6f},{y:.6f},{z:.6f},{(x * x + y * y + z * z) ** 0.5:.6f}" for x, y, z in ms2]
    lines = ['"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)","Acceleration z (m/s^2)","Absolute acceleration (m/s^2)"']
    step, n, size = 1 / 200, 0, len(lines[0])
    while size < min_bytes:
        more = [f"{(n + i) * step:.5f},{row}" for i, row in enumerate(rows)]
        lines.extend(more)
        size += sum(map(len, more)) + len(more)
        n += len(rows)
    return ("\n".join(lines) + "\n").encode()


DENSE_SHAPES = ("generic_xyz", "generic_xyz_speed", "physics_toolbox_android", "phyphox_zip")


def densest(shape: str, samples: int, max_bytes: int) -> tuple[bytes, str]:
    """A file of `shape` with as many samples as `samples` and `max_bytes` allow: short numbers at
    100 Hz, the most samples per byte a real logger writes (a seat's 0.3 G waves on 1 G). For the
    worker's memory limit: each sample costs the analysis its arrays, each byte only its text."""
    t = np.arange(samples) / 100.0
    up_g = 1.0 + 0.3 * np.sin(2 * np.pi * 0.9 * t)
    side_g = 0.05 * np.random.default_rng(3).standard_normal(samples)
    if shape == "generic_xyz":
        header, rows = "t,ax,ay,az", (f"{a:.2f},{x:.2f},0,{z:.2f}" for a, x, z in zip(t, side_g, up_g))
    elif shape == "generic_xyz_speed":
        header, rows = "t,ax,ay,az,speed_kn", (f"{a:.2f},{x:.2f},0,{z:.2f},20" for a, x, z in zip(t, side_g, up_g))
    elif shape == "physics_toolbox_android":
        header = "time;gFx;gFy;gFz;TgF"
        rows = (
            f"{int(a // 3600):02d}:{int(a // 60 % 60):02d}:{int(a % 60):02d}:{round(a % 1 * 1000):03d};"
            f"{x:.2f};0;{z:.2f};1".replace(".", ",")
            for a, x, z in zip(t, side_g, up_g)
        )
    elif shape == "phyphox_zip":
        header = '"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)","Acceleration z (m/s^2)"'
        rows = (f"{a:.2f},{x * G:.1f},0,{z * G:.2f}" for a, x, z in zip(t, side_g, up_g))
    else:
        raise ValueError(shape)
    text = (header + "\n" + "\n".join(rows) + "\n").encode()
    if len(text) > max_bytes:
        text = text[: text.rfind(b"\n", 0, max_bytes) + 1]
    if shape != "phyphox_zip":
        return text, f"{shape}.csv"
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("Raw Data.csv", text)
    return buffer.getvalue(), f"{shape}.zip"
