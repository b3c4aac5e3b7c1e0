"""Vectorised root finding shared by the inverse problems and the seat-impact model."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

ILLINOIS_STEPS = 16
BISECTION_STEPS = 50
ROOT_TOLERANCE = 1e-12
X_TOLERANCE = 1e-12


def first_crossing_bracket(values: np.ndarray, threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """Index of the first grid point at or above the threshold (last axis), and whether there is one."""
    reached = values >= threshold
    return np.argmax(reached, axis=-1), np.any(reached, axis=-1)


def _unconverged(
    a: np.ndarray, b: np.ndarray, fb: np.ndarray, active: np.ndarray, f_tol: float, x_tol: float
) -> np.ndarray:
    """Converged: the residual is negligible, or the bracket is (where rounding keeps the residual of
    a function with large terms from getting smaller)."""
    tiny_bracket = np.abs(b - a) <= x_tol * np.maximum(1.0, np.abs(b))
    return active & (np.abs(fb) > f_tol) & ~tiny_bracket


def refine_root(
    excess: Callable[[np.ndarray], np.ndarray],
    low: np.ndarray,
    high: np.ndarray,
    f_low: np.ndarray,
    f_high: np.ndarray,
    active: np.ndarray,
    f_tol: float = ROOT_TOLERANCE,
    x_tol: float = X_TOLERANCE,
) -> np.ndarray:
    """Vectorised Illinois false position for excess(low) < 0 <= excess(high); superlinear, so a
    dozen evaluations reach machine precision where bisection needs forty. Elements that have not
    converged by then finish by bisection on their (already tiny) bracket. Only `active` elements need converge."""
    a, b = low.astype(float).copy(), high.astype(float).copy()
    fa, fb = f_low.astype(float).copy(), f_high.astype(float).copy()
    for _ in range(ILLINOIS_STEPS):
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(fb != fa, (a * fb - b * fa) / (fb - fa), 0.5 * (a + b))
        c = np.where((c > np.minimum(a, b)) & (c < np.maximum(a, b)), c, 0.5 * (a + b))
        fc = excess(c)
        crossed = np.sign(fc) != np.sign(fb)
        a, fa = np.where(crossed, b, a), np.where(crossed, fb, fa * 0.5)
        b, fb = c, fc
        if not np.any(_unconverged(a, b, fb, active, f_tol, x_tol)):
            break
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    unconverged = _unconverged(a, b, fb, active, f_tol, x_tol)
    if np.any(unconverged):
        f_lo = excess(lo)
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            f_mid = excess(mid)
            go_low = np.sign(f_mid) != np.sign(f_lo)
            hi = np.where(go_low, mid, hi)
            lo, f_lo = np.where(go_low, lo, mid), np.where(go_low, f_lo, f_mid)
        b = np.where(unconverged, 0.5 * (lo + hi), b)
    return b
