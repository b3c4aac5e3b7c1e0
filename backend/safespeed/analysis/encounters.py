"""One extreme per wave encounter, and their statistics (JCI 2014 §3.4.2, §4.2).

Cycles run from one zero-down-crossing of the heavier-smoothed signal to the next (each located
on the wave signal, see _refine); a crossing is counted only once the signal has gone past
±HYSTERESIS_G, so that ripple around zero does not split one encounter into several. Each cycle gives
one downward amplitude, minus its minimum (Vertical.troughs_g: at wave scale, so lift-offs are counted
at wave scale too), and one upward amplitude, its maximum, slams included (Vertical.extremes_g).

Statistics of n amplitudes x: mean, significant (mean of the highest third), 1/10 (mean of the
highest tenth), maximum, and a Rayleigh fit p(x) = x/σ²·exp(−x²/2σ²) by maximum likelihood
(σ̂² = Σx²/2n, the report's Eq. 4-2-17). For Rayleigh amplitudes Σx²/σ² follows χ² with 2n degrees of
freedom, which gives the exact confidence interval of σ and of everything proportional to it. The
1/1000 value is the method's own: DOWN_MAX1000_PER_MEAN (3.096) times the fitted mean σ·√(π/2), the
expected largest of 1000 Rayleigh amplitudes, so that measured and predicted mean the same thing.
The highest third and tenth are the cycles with the highest double amplitudes (down + up), and their
downward and upward amplitudes are averaged, as JCI 2014 §4.2 ranks them ("加速度両振幅を基準に 1/n
最大振幅を決定し、これらに対応する極大値と極小値を用いた"): the method's significant values come from
data ranked that way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special

from ..method.constants import DOWN_MAX1000_PER_MEAN
from .vertical import Vertical

HYSTERESIS_G = 0.02
CONFIDENCE = 0.95
MAX1000_PER_SIGMA = DOWN_MAX1000_PER_MEAN * float(np.sqrt(np.pi / 2.0))
STABLE_ENCOUNTERS = 200  # §4.2.4.2: mean amplitudes settle to about ±4 % from 200 encounters


@dataclass(frozen=True)
class Cycles:
    start: np.ndarray
    """sample index of each cycle's zero-down-crossing"""
    end: np.ndarray
    down_g: np.ndarray
    """downward amplitude (positive) per cycle [G]"""
    up_g: np.ndarray
    period_s: np.ndarray


def zero_down_crossings(c: np.ndarray, hysteresis: float = HYSTERESIS_G) -> np.ndarray:
    """Indices k with c[k−1] ≥ 0 > c[k] at which the signal, last above +h, next goes below −h."""
    state = np.where(c > hysteresis, 1, np.where(c < -hysteresis, -1, 0))
    marked = np.flatnonzero(state)
    if marked.size < 2:
        return np.empty(0, dtype=np.int64)
    s = state[marked]
    into_low = marked[1:][(s[:-1] == 1) & (s[1:] == -1)]
    zeros = np.flatnonzero((c[:-1] >= 0) & (c[1:] < 0)) + 1
    # the last plain zero-down-crossing at or before the sample where the signal passed −h
    return zeros[np.searchsorted(zeros, into_low, side="right") - 1]


def _refine(d: np.ndarray, light: np.ndarray, reach: int) -> np.ndarray:
    """Each crossing moved to the nearest zero-down-crossing of the lightly smoothed signal within
    `reach` samples. The moving average decides which crossings count, but it shifts them towards the
    smaller of the two half-cycles either side; the light signal says where they are."""
    zeros = np.flatnonzero((light[:-1] >= 0) & (light[1:] < 0)) + 1
    if zeros.size == 0:
        return d
    right = np.clip(np.searchsorted(zeros, d), 0, zeros.size - 1)
    left = np.clip(right - 1, 0, zeros.size - 1)
    nearest = np.where(np.abs(zeros[left] - d) <= np.abs(zeros[right] - d), zeros[left], zeros[right])
    refined = np.where(np.abs(nearest - d) <= reach, nearest, d)
    return np.unique(refined)


def cycles(v: Vertical, reach_s: float = 0.2) -> Cycles:
    d = _refine(zero_down_crossings(v.crossings_g), v.wave_g, round(reach_s * v.fs_hz))
    if d.size < 2:
        empty = np.empty(0)
        return Cycles(d[:0], d[:0], empty, empty, empty)
    lows = np.minimum.reduceat(v.troughs_g, d)[:-1]
    highs = np.maximum.reduceat(v.extremes_g, d)[:-1]
    # A slam's crest between samples (Vertical.slams.peak_g) raises its cycle's upward amplitude.
    inside = np.searchsorted(d, v.slams.peak_index, side="right") - 1
    ok = (inside >= 0) & (inside < d.size - 1)
    np.maximum.at(highs, inside[ok], v.slams.peak_g[ok])
    return Cycles(d[:-1], d[1:], np.maximum(-lows, 0.0), np.maximum(highs, 0.0), np.diff(d) / v.fs_hz)


def _top_mean(sorted_desc: np.ndarray, fraction: float) -> float | None:
    k = int(sorted_desc.size * fraction)
    return float(sorted_desc[:k].mean()) if k >= 1 else None


def amplitude_statistics(x: np.ndarray, rank_by: np.ndarray | None = None) -> dict:
    """The statistics above; None values where there are too few amplitudes for them. `rank_by` (the
    double amplitudes) orders the cycles for the highest third and tenth; by default x itself."""
    n = int(x.size)
    if n < 2:
        return {
            "n": n,
            "mean_g": None,
            "significant_g": None,
            "tenth_g": None,
            "max_g": None,
            "rayleigh_sigma_g": None,
            "rayleigh_sigma_interval_g": None,
            "max_1000_g": None,
            "max_1000_interval_g": None,
            "significant_over_rayleigh": None,
        }
    ordered = x[np.argsort(-(x if rank_by is None else rank_by), kind="stable")]
    sum_sq = float(np.dot(x, x))
    sigma = np.sqrt(sum_sq / (2 * n))
    alpha = 1.0 - CONFIDENCE
    # χ² quantile with 2n degrees of freedom: 2·P⁻¹(n, q) (scipy.special, lighter than scipy.stats)
    lo, hi = (np.sqrt(sum_sq / (2.0 * special.gammaincinv(n, q))) for q in (1 - alpha / 2, alpha / 2))
    return {
        "n": n,
        "mean_g": float(x.mean()),
        "significant_g": _top_mean(ordered, 1 / 3),
        "tenth_g": _top_mean(ordered, 1 / 10),
        "max_g": float(x.max()),
        "rayleigh_sigma_g": float(sigma),
        "rayleigh_sigma_interval_g": [float(lo), float(hi)],
        "max_1000_g": float(MAX1000_PER_SIGMA * sigma),
        "max_1000_interval_g": [float(MAX1000_PER_SIGMA * lo), float(MAX1000_PER_SIGMA * hi)],
        # How well Rayleigh describes them: the significant value measured over the fitted one (1 = Rayleigh).
        "significant_over_rayleigh": None
        if _top_mean(ordered, 1 / 3) is None
        else float(_top_mean(ordered, 1 / 3) / (_RAYLEIGH_SIGNIFICANT_PER_SIGMA * sigma)),
    }


# Mean of the highest third of Rayleigh amplitudes per σ: 2.0027 (H1/3 = 4.0σ of wave heights, halved).
_RAYLEIGH_SIGNIFICANT_PER_SIGMA = float(
    3.0 * (np.sqrt(2 * np.log(3.0)) / 3.0 + np.sqrt(np.pi / 2) * special.erfc(np.sqrt(np.log(3.0))))
)


def histogram(x: np.ndarray, sigma: float | None, bins: int = 24) -> dict | None:
    """Counts of the amplitudes and the counts the fitted Rayleigh distribution expects per bin."""
    if x.size < 2 or sigma is None:
        return None
    top = max(float(x.max()), 4.0 * sigma) * 1.02
    edges = np.linspace(0.0, top, bins + 1)
    counts, _ = np.histogram(x, edges)
    cdf = 1.0 - np.exp(-np.square(edges) / (2.0 * sigma**2))
    return {
        "edges_g": [round(float(e), 5) for e in edges],
        "counts": counts.tolist(),
        "rayleigh_counts": [round(float(c), 4) for c in x.size * np.diff(cdf)],
    }
