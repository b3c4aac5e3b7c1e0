"""The inverse problems' inner loop: a criterion's peak [G] (criteria.py) by the forward method
(forward.py), with what does not change between evaluations taken once.

A search varies one of speed and wave height and keeps the other: the hull's constants, the stations'
ratios, the speed's Froude polynomials (a wave-height search) and the sea's λ/Lpp (a speed search) are
computed once, and each evaluation is a couple of dozen numpy operations over all the cells at once.
The arithmetic is forward.py's, in its order; tests/method/test_engine_vs_reference.py holds the two to
the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import constants as k
from .coefficients import _IS_C, _MATRIX, _SECANTS, SpeedRange
from .criteria import Criterion
from .domain import out_of_domain
from .exposure import expected_max_over_significant
from .forward import station_ratio
from .hull import Hull, Hulls


def _leading(a: np.ndarray, ndim: int) -> np.ndarray:
    return a.reshape(a.shape + (1,) * ndim)


_ROWS: dict[tuple[str, int], tuple[np.ndarray, ...]] = {}


def _rows(direction: str, ndim: int) -> tuple[np.ndarray, ...]:
    """The quartics' five rows, the secants' two and which columns are C, shaped for `ndim` cell axes."""
    key = (direction, ndim)
    if key not in _ROWS:
        arrays = (*_MATRIX[direction], *_SECANTS[direction], _IS_C)
        _ROWS[key] = tuple(_leading(a, ndim) for a in arrays)
    return _ROWS[key]


def coefficients_first(direction: str, fn: np.ndarray, speed_range: SpeedRange) -> np.ndarray:
    """coefficients.coefficients with the eight coefficients on the first axis, not the last: shape
    (8,) + fn.shape. The same arithmetic; numpy's inner loops then run along the cells, not along
    eight (a broadcast with a short last axis costs several times more)."""
    d, e, f, g, h, at_max, slope, is_c = _rows(direction, fn.ndim)
    values = (((d * fn + e) * fn + f) * fn + g) * fn + h
    if speed_range == "raw":
        return values
    beyond_range = fn > k.FN_DATA_MAX
    if not beyond_range.any():
        return values
    beyond = at_max + slope * (fn - k.FN_DATA_MAX)
    beyond = np.where(is_c, np.maximum(beyond, k.C_FLOOR), beyond)
    return np.where(beyond_range, beyond, values)


@dataclass(frozen=True, slots=True)
class SpeedPart:
    speed_kn: np.ndarray
    fn: np.ndarray
    terms: tuple[tuple[np.ndarray, ...], ...]
    """Per direction of the criterion, the speed's side of the hull's amplitude at the FP (see peak)."""


@dataclass(frozen=True, slots=True)
class SeaPart:
    hs_m: np.ndarray
    t1_s: np.ndarray | None
    x: np.ndarray
    """λ/Lpp."""
    scale: np.ndarray
    """Mean amplitude per nondimensional amplitude: H/Lpp (or the report's rule without mitigation)."""


class Peaks:
    """Peaks of `criterion` for `hull` (a Hull, or Hulls shaped to broadcast with the cells)."""

    def __init__(self, hull: Hull | Hulls, criterion: Criterion, mitigation: bool, speed_range: SpeedRange) -> None:
        self.hull = hull
        self.criterion = criterion
        self.mitigation = mitigation
        self.speed_range = speed_range
        self.lpp = np.asarray(hull.lpp_m, dtype=float)
        self.root_g_lpp = np.sqrt(k.G_MPS2 * self.lpp)
        self.lb = (hull.lpp_over_b - k.LB_HULL_B) / (k.LB_HULL_A - k.LB_HULL_B)
        self.beta = (hull.deadrise_deg - k.BETA_REF_DEG) / (k.BETA_HULL_C_DEG - k.BETA_REF_DEG)
        self.one_minus_beta = 1.0 - self.beta
        self.voyage = criterion.kind == "downward" and criterion.route_length_km is not None
        if criterion.kind == "downward":
            per_mean = k.DOWN_SIGNIFICANT_PER_MEAN if self.voyage else k.DOWN_MAX1000_PER_MEAN
            self.directions: tuple[tuple[str, float], ...] = (("down", per_mean),)
        elif criterion.kind == "upward":
            self.directions = (("up", k.UP_MAX1000_PER_MEAN),)
        else:
            self.directions = (("down", k.DOWN_MAX1000_PER_MEAN), ("up", k.UP_MAX1000_PER_MEAN))

    def ratios(self, seat_ss: np.ndarray) -> tuple[np.ndarray, ...]:
        """Station ratio per direction for the criterion's station, times the mitigation factor and the
        criterion's statistic per mean amplitude (STEP 8)."""
        ss = self.criterion.station(np.asarray(seat_ss, dtype=float))
        factor = k.IMPACT_MITIGATION_FACTOR if self.mitigation else 1.0
        return tuple(station_ratio(d, ss) * (factor * per_mean) for d, per_mean in self.directions)  # type: ignore[arg-type]  # 'down' or 'up'

    def speed(self, speed_kn: np.ndarray) -> SpeedPart:
        speed = np.asarray(speed_kn, dtype=float)
        fn = speed * k.KN_TO_MPS / self.root_g_lpp
        return SpeedPart(
            speed, fn, tuple(self._terms(coefficients_first(d, fn, self.speed_range)) for d, _ in self.directions)
        )

    def _terms(self, bc: np.ndarray) -> tuple[np.ndarray, ...]:
        """STEP 3–4 regrouped by exponential: with A'_k = B_k·x·exp(−C_k·x),
        A'(LB) = x·[(1 − lb)·B_B·exp(−C_B·x) + lb·B_A·exp(−C_A·x)] and
        1 + (A'_C − A'_LI)/A'_LI·β' = (1 − β') + β'·(B_C/B_LI)·exp(−(C_C − C_LI)·x),
        so an evaluation takes three exponentials of the cells rather than four of hulls × cells."""
        b_a, c_a, b_b, c_b, b_c, c_c, b_li, c_li = bc
        with np.errstate(divide="ignore", invalid="ignore"):
            deadrise = self.beta * (b_c / b_li)
        return (1.0 - self.lb) * b_b, -c_b, self.lb * b_a, -c_a, deadrise, c_li - c_c

    def sea(self, hs_m: np.ndarray, t1_s: np.ndarray | None) -> SeaPart:
        hs = np.asarray(hs_m, dtype=float)
        tied = t1_s is None
        period = k.TIED_SEA_T1_PER_SQRT_H * np.sqrt(hs) if t1_s is None else t1_s
        x = k.WAVELENGTH_PER_T1_SQ * period**2 / self.lpp
        if tied:
            scale = x / k.K0  # tied sea: H = x·Lpp/K0
        elif self.mitigation:
            scale = hs / self.lpp
        else:
            # Independent sea, no mitigation: the report's rule, discontinuous at H = 0.9·H_tied.
            h_tied = (period / k.TIED_SEA_T1_PER_SQRT_H) ** 2
            scale = np.where(hs < k.IMPACT_MITIGATION_FACTOR * h_tied, hs / self.lpp, hs**2 / (self.lpp * h_tied))
        return SeaPart(hs, t1_s, x, scale)

    def peak(self, speed: SpeedPart, sea: SeaPart, ratios: tuple[np.ndarray, ...]) -> np.ndarray:
        """The criterion's peak [G]; a mean amplitude ≤ 0 or not finite raises the domain error (R5)."""
        result = None
        for (direction, _), (p_b, m_cb, p_a, m_ca, deadrise, m_dc), ratio in zip(self.directions, speed.terms, ratios):
            x = sea.x
            a_lb = x * (p_b * np.exp(m_cb * x) + p_a * np.exp(m_ca * x))
            # Without the stations (which only scale it by a positive ratio): the domain check runs on
            # the smaller array, and a chart's rows multiply in once.
            mean = a_lb * (self.one_minus_beta + deadrise * np.exp(m_dc * x)) * sea.scale
            if mean.size and not (mean.min() > 0.0 and mean.max() < np.inf):
                error = out_of_domain(
                    self.hull,
                    direction,
                    speed.fn,
                    sea.x,
                    mean,
                    self.speed_range,
                    "hs_m" if sea.t1_s is None else "t1_s",
                )
                if error is not None:
                    raise error
            mean = mean * ratio
            result = mean if result is None else np.maximum(result, mean)
        assert result is not None
        if self.voyage:
            encounters = self.criterion.encounters(speed.speed_kn, sea.hs_m, sea.t1_s)
            result = result * expected_max_over_significant(encounters)
        return result
