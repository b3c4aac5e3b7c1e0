"""Forward method 1 ("その1"; docs/method.md, "Forward method 1"): vertical acceleration at a station for a speed and a sea.

Everything broadcasts: pass arrays of stations, speeds, wave heights (and periods) of compatible shapes
and get arrays back. Units: knots and metres at the call, G out; SI inside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from . import constants as k
from .coefficients import HULLS, SpeedRange, coefficients
from .domain import out_of_domain
from .envelope import condition_masks, flags_at, froude_number, hull_flags
from .errors import InvalidInput, require
from .hull import Hull

Direction = Literal["down", "up"]
__all__ = ["SpeedRange", "coefficients"]  # re-exported: callers of the forward method use them


def _reference_amplitudes(direction: Direction, fn: np.ndarray, x: np.ndarray, speed_range: SpeedRange) -> np.ndarray:
    bc = coefficients(direction, fn, speed_range)
    x = np.asarray(x, dtype=float)[..., None]
    return bc[..., 0::2] * x * np.exp(-bc[..., 1::2] * x)


def reference_amplitudes(
    direction: Direction, fn: np.ndarray, x: np.ndarray, speed_range: SpeedRange = "extended"
) -> dict[str, np.ndarray]:
    """A'_k = B_k·x·exp(−C_k·x) for the reference hulls A, B, C and LI (STEP 1–2)."""
    amplitudes = _reference_amplitudes(direction, fn, x, speed_range)
    return {name: amplitudes[..., i] for i, name in enumerate(HULLS)}


def hull_amplitude_at_fp(hull: Hull, amplitudes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A'(LB) and A'(LB, β) at the FP (STEP 3–4, with erratum 1 of docs/method.md: A'(LB) is the base).
    `amplitudes` has the hulls A, B, C, LI on its last axis."""
    a_hull_a, a_hull_b, a_hull_c, a_li = (amplitudes[..., i] for i in range(4))
    a_lb = a_hull_b + (a_hull_a - a_hull_b) * (hull.lpp_over_b - k.LB_HULL_B) / (k.LB_HULL_A - k.LB_HULL_B)
    # Waves hundreds of hull lengths long underflow every A'_k to 0: no acceleration, and no deadrise
    # effect to speak of (rather than 0/0 = NaN, which would read as "criterion never reached").
    deadrise_effect = np.divide(
        a_hull_c - a_li, a_li, out=np.zeros(np.broadcast(a_hull_c, a_li).shape), where=a_li != 0
    )
    beta_fraction = (hull.deadrise_deg - k.BETA_REF_DEG) / (k.BETA_HULL_C_DEG - k.BETA_REF_DEG)
    return a_lb, a_lb * (1.0 + deadrise_effect * beta_fraction)


def station_ratio(direction: Direction, ss: np.ndarray) -> np.ndarray:
    """Mean amplitude at station ss relative to the FP (Eq. 4-2-22/23)."""
    if direction == "down":
        return np.where(ss >= 3.0, (2.0 + ss) / 12.0, (14.0 - 3.0 * ss) / 12.0)
    return np.where(ss >= 3.0, (3.0 * ss - 2.0) / 28.0, (10.0 - ss) / 28.0)


def tied_sea_period_s(hs_m: np.ndarray | float) -> np.ndarray:
    return k.TIED_SEA_T1_PER_SQRT_H * np.sqrt(np.asarray(hs_m, dtype=float))


def breaking_period_s(hs_m: np.ndarray | float) -> np.ndarray:
    """Shortest mean period at which a sea of H1/3 hs_m does not break: H/λ = 1/7, λ = g·T1²/2π."""
    return np.sqrt(np.asarray(hs_m, dtype=float) / (k.BREAKING_STEEPNESS * k.DEEP_WATER_WAVELENGTH_PER_T1_SQ))


def require_unbroken_sea(hs_m: np.ndarray, t1_s: np.ndarray, parameter: str = "t1_s") -> None:
    """R4: an independent H1/3 and T1 steeper than H/λ = 1/7 is no sea (it breaks): refused, naming the
    period and the shortest allowed for that height."""
    hs, t1 = np.broadcast_arrays(np.asarray(hs_m, dtype=float), np.asarray(t1_s, dtype=float))
    minimum = breaking_period_s(hs)
    broken = t1 < minimum * (1.0 - 1e-12)  # a sea exactly at the limit, rounded, is not broken
    if np.any(broken):
        i = np.unravel_index(np.argmax(broken), broken.shape) if broken.ndim else ()
        shortest_s = math.ceil(float(minimum[i]) * 100.0) / 100.0
        raise InvalidInput(
            parameter,
            float(t1[i]),
            f">= {shortest_s:g} s for H1/3 {float(hs[i]):g} m (H/λ <= 1/7 with λ = g·T1²/2π; a steeper sea breaks)",
            {"ge": shortest_s},
        )


def _mean_amplitude_g(
    hull: Hull,
    direction: Direction,
    ss: np.ndarray,
    fn: np.ndarray,
    hs_m: np.ndarray,
    t1_s: np.ndarray | None,
    mitigation: bool,
    speed_range: SpeedRange,
) -> np.ndarray:
    tied = t1_s is None
    period = tied_sea_period_s(hs_m) if t1_s is None else t1_s
    x = k.WAVELENGTH_PER_T1_SQ * period**2 / hull.lpp_m
    _, at_fp = hull_amplitude_at_fp(hull, _reference_amplitudes(direction, fn, x, speed_range))
    nondimensional = at_fp * station_ratio(direction, ss)
    if mitigation:
        nondimensional = nondimensional * k.IMPACT_MITIGATION_FACTOR
    if tied or mitigation:
        # Tied sea: H = x·Lpp/K0, so both branches are A'·H/Lpp.
        mean = nondimensional * (x / k.K0 if tied else hs_m / hull.lpp_m)
    else:
        # Independent sea, no mitigation: the report's rule, discontinuous at H = 0.9·H_tied.
        h_tied = (period / k.TIED_SEA_T1_PER_SQRT_H) ** 2
        mean = np.where(
            hs_m < k.IMPACT_MITIGATION_FACTOR * h_tied,
            nondimensional * hs_m / hull.lpp_m,
            nondimensional * hs_m**2 / (hull.lpp_m * h_tied),
        )
    # R5: a mean amplitude ≤ 0 (or not finite) is outside the method's domain, never a number.
    error = out_of_domain(hull, direction, fn, x, mean, speed_range, "hs_m" if tied else "t1_s")
    if error is not None:
        raise error
    return mean


def mean_amplitude_g(
    hull: Hull,
    direction: Direction,
    ss: np.ndarray | float,
    speed_kn: np.ndarray | float,
    hs_m: np.ndarray | float,
    t1_s: np.ndarray | float | None = None,
    *,
    mitigation: bool = True,
    speed_range: SpeedRange = "extended",
) -> np.ndarray:
    """Mean amplitude [G] without input checks: for inner loops whose inputs are already validated."""
    return _mean_amplitude_g(
        hull,
        direction,
        np.asarray(ss, dtype=float),
        froude_number(speed_kn, hull.lpp_m),
        np.asarray(hs_m, dtype=float),
        None if t1_s is None else np.asarray(t1_s, dtype=float),
        mitigation,
        speed_range,
    )


@dataclass(frozen=True, slots=True)
class Statistics:
    mean_g: np.ndarray
    significant_g: np.ndarray
    max_1000_g: np.ndarray


@dataclass(frozen=True, slots=True)
class Acceleration:
    down: Statistics
    up: Statistics
    froude: np.ndarray
    hull_flags: list[str]
    masks: dict[str, np.ndarray] = field(repr=False)

    def flags(self, index: tuple[int, ...] = ()) -> list[str]:
        """Envelope limits that the number at `index` is outside of."""
        return flags_at(self.hull_flags, self.masks, index)


def validate_station(ss: np.ndarray | float, parameter: str = "ss") -> np.ndarray:
    return require(parameter, ss, ge=0.0, le=10.0)


def vertical_acceleration(
    hull: Hull,
    ss: np.ndarray | float,
    speed_kn: np.ndarray | float,
    hs_m: np.ndarray | float,
    t1_s: np.ndarray | float | None = None,
    *,
    mitigation: bool = True,
    speed_range: SpeedRange = "extended",
) -> Acceleration:
    """Mean, significant and 1/1000 expected maximum, downward and upward, with envelope flags.

    t1_s=None means the tied sea T1 = 3.86·√H; otherwise T1 and H are independent.
    """
    ss_a = validate_station(ss)
    speed = require("speed_kn", speed_kn, ge=0.0)
    hs = require("hs_m", hs_m, gt=0.0)
    t1 = None if t1_s is None else require("t1_s", t1_s, gt=0.0)
    if t1 is not None:
        require_unbroken_sea(hs, t1)
    fn = froude_number(speed, hull.lpp_m)
    stats = {}
    for direction, sig, peak in (
        ("down", k.DOWN_SIGNIFICANT_PER_MEAN, k.DOWN_MAX1000_PER_MEAN),
        ("up", k.UP_SIGNIFICANT_PER_MEAN, k.UP_MAX1000_PER_MEAN),
    ):
        mean = _mean_amplitude_g(hull, direction, ss_a, fn, hs, t1, mitigation, speed_range)  # type: ignore[arg-type]  # the loop's directions are 'down' and 'up'
        mean = np.broadcast_to(mean, np.broadcast_shapes(mean.shape, ss_a.shape, speed.shape, hs.shape))
        stats[direction] = Statistics(mean, sig * mean, peak * mean)
    period = tied_sea_period_s(hs) if t1 is None else t1
    masks = condition_masks(hull, speed, hs, period)
    shape = stats["down"].mean_g.shape
    masks = {code: np.broadcast_to(mask, shape) for code, mask in masks.items()}
    return Acceleration(stats["down"], stats["up"], np.broadcast_to(fn, shape), hull_flags(hull), masks)
