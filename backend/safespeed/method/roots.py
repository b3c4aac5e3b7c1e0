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
    return np.argmax(reached, axis=-1), np.asarray(reached.any(axis=-1))


def pick_last(a: np.ndarray, i: np.ndarray) -> np.ndarray:
    """a[..., i] element by element along the last axis (np.take_along_axis, without its index building);
    a's leading axes broadcast to i's."""
    n = a.shape[-1]
    full = np.broadcast_to(a, i.shape + (n,)) if a.shape[:-1] != i.shape else a
    flat = full.reshape(-1)  # a copy only where `a` was broadcast
    return flat[np.arange(0, flat.size, n).reshape(i.shape) + i]


def _unconverged(
    a: np.ndarray, b: np.ndarray, fb: np.ndarray, active: np.ndarray, f_tol: float, x_tol: float | np.ndarray
) -> np.ndarray:
    """Converged: the residual is negligible, or the bracket is (where rounding keeps the residual of
    a function with large terms from getting smaller)."""
    return active & (np.abs(fb) > f_tol) & (np.abs(b - a) > x_tol * np.maximum(1.0, np.abs(b)))


def refine_root(
    excess: Callable[[np.ndarray], np.ndarray],
    low: np.ndarray,
    high: np.ndarray,
    f_low: np.ndarray,
    f_high: np.ndarray,
    active: np.ndarray,
    f_tol: float = ROOT_TOLERANCE,
    x_tol: float | np.ndarray = X_TOLERANCE,
) -> np.ndarray:
    """Vectorised Illinois false position for excess(low) < 0 <= excess(high); superlinear, so a
    dozen evaluations reach machine precision where bisection needs forty. Elements that have not
    converged by then finish by bisection on their (already tiny) bracket. Only `active` elements need
    converge; x_tol may differ per element."""
    shape = np.broadcast_shapes(np.shape(low), np.shape(high), np.shape(f_low), np.shape(f_high), np.shape(active))

    def full(v: np.ndarray) -> np.ndarray:
        return np.array(v if np.shape(v) == shape else np.broadcast_to(v, shape), dtype=float)

    a, b, fa, fb = full(low), full(high), full(f_low), full(f_high)
    # An element stops where it has converged: iterating on, a residual of rounding size can push the
    # next point out of its bracket (to the midpoint) and undo the convergence, as bisection would finish.
    going = _unconverged(
        a, b, fb, active if np.shape(active) == shape else np.broadcast_to(active, shape), f_tol, x_tol
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(ILLINOIS_STEPS):
            if not going.any():
                break
            c = (a * fb - b * fa) / (fb - fa)
            # Outside the bracket (by rounding) or undefined (fa = fb): the midpoint. A converged
            # element is evaluated at its own b again, so that nothing of it changes but a halved fa.
            c = np.where((c - a) * (c - b) < 0.0, c, 0.5 * (a + b))
            c = np.where(going, c, b)
            fc = excess(c)
            crossed = np.sign(fc) != np.sign(fb)
            # Anderson–Björck: on the same side again, fa shrinks by 1 − fc/fb (Illinois' ½ where that is
            # not positive): superlinear of order ~1.7 rather than Illinois' ~1.44.
            shrink = 1.0 - fc / fb
            a = np.where(crossed, b, a)
            fa = np.where(crossed, fb, fa * np.where(shrink > 0.0, shrink, 0.5))
            b, fb = c, np.where(going, fc, fb)
            going = _unconverged(a, b, fb, going, f_tol, x_tol)
    if going.any():
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        f_lo = excess(lo)
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            f_mid = excess(mid)
            go_low = np.sign(f_mid) != np.sign(f_lo)
            hi = np.where(go_low, mid, hi)
            lo, f_lo = np.where(go_low, lo, mid), np.where(go_low, f_lo, f_mid)
        b = np.where(going, 0.5 * (lo + hi), b)
    return b
