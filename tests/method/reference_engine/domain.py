"""The method's domain (rule R5): the inputs for which its mean amplitude is positive and finite.

The Lpp/B interpolation and the deadrise correction are linear extrapolations of four tank hulls; far
enough out they cross zero and the method would print a negative (or zero) G, which is not a cautious
number but no number at all. Such inputs are refused, naming the parameter that took the method there.

Deadrise is checked once per hull: DEADRISE_DOMAIN_DEG is the range of β for which the correction
factor 1 + (A'_C − A'_LI)/A'_LI·(β − 18)/6 stays positive for every speed and sea of the envelope
(Fn up to 45 kn on the shortest envelope hull, λ/Lpp up to the longest envelope wave over it), in both
directions. The API's bound on deadrise_deg is this range. Everything else (long waves, Lpp/B far
outside 3–6, speeds past where the fits stay positive) is checked where the method is evaluated.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np

from . import constants as k
from .coefficients import HULLS, SpeedRange, coefficients
from .errors import InvalidInput

DOMAIN_FN_MAX: Final = k.ENVELOPE_SPEED_MAX_KN * k.KN_TO_MPS / math.sqrt(k.G_MPS2 * k.ENVELOPE_LPP_MIN_M)
DOMAIN_X_MAX: Final = k.ENVELOPE_WAVELENGTH_MAX_M / k.ENVELOPE_LPP_MIN_M
_GRID_POINTS = 241
# exp(−C·x) underflows for C·x past ~745; below this the amplitude is still a normal float.
_UNDERFLOW_CX = 700.0


def _reference_amplitudes(direction: str, fn: np.ndarray, x: np.ndarray, speed_range: SpeedRange) -> np.ndarray:
    bc = coefficients(direction, fn, speed_range)
    x = np.asarray(x, dtype=float)[..., None]
    return bc[..., 0::2] * x * np.exp(-bc[..., 1::2] * x)


def _deadrise_zero_deg(amplitudes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """β at which the deadrise factor reaches 0: an upper bound where A'_C < A'_LI, a lower one where
    A'_C > A'_LI (±inf where there is none)."""
    a_c, a_li = amplitudes[..., HULLS.index("C")], amplitudes[..., HULLS.index("LI")]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (a_c - a_li) / a_li
        zero = k.BETA_REF_DEG - (k.BETA_HULL_C_DEG - k.BETA_REF_DEG) / r
    return np.where(r < 0, zero, np.inf), np.where(r > 0, zero, -np.inf)


def _deadrise_domain_deg() -> tuple[float, float]:
    fn = np.linspace(0.0, DOMAIN_FN_MAX, _GRID_POINTS)[:, None]
    x = np.linspace(DOMAIN_X_MAX / _GRID_POINTS / 100.0, DOMAIN_X_MAX, _GRID_POINTS)[None, :]
    low, high = -np.inf, np.inf
    for direction in ("down", "up"):
        upper, lower = _deadrise_zero_deg(_reference_amplitudes(direction, fn, x, "extended"))
        high, low = min(high, float(upper.min())), max(low, float(lower.max()))
    # Inward to 0.1°: a margin for the grid, and a number a user can read.
    return math.ceil(max(low, 0.0) * 10.0) / 10.0, math.floor(high * 10.0) / 10.0


DEADRISE_DOMAIN_DEG: Final[tuple[float, float]] = _deadrise_domain_deg()


def _positive_fn_max(direction: str, speed_range: SpeedRange) -> float:
    """Largest Fn below which every reference hull's B stays positive and finite."""
    fn = np.linspace(0.0, 20.0, 20001)
    b = coefficients(direction, fn, speed_range)[..., 0::2]
    bad = ~np.all(np.isfinite(b) & (b > 0), axis=-1)
    return float(fn[np.argmax(bad) - 1]) if np.any(bad) else float(fn[-1])


def out_of_domain(
    hull,
    direction: str,
    fn: np.ndarray,
    x: np.ndarray,
    mean: np.ndarray,
    speed_range: SpeedRange,
    sea_parameter: str,
) -> InvalidInput | None:
    """None when every mean amplitude is positive and finite; otherwise the error naming the cause."""
    good = np.isfinite(mean) & (mean > 0)
    if np.all(good):
        return None
    shape = mean.shape
    fn_b, x_b = np.broadcast_to(fn, shape)[~good], np.broadcast_to(x, shape)[~good]

    def hull_values(name: str) -> np.ndarray:
        return np.broadcast_to(np.asarray(getattr(hull, name), dtype=float), shape)[~good]

    lpp, lb, beta = hull_values("lpp_m"), hull_values("lpp_over_b"), hull_values("deadrise_deg")
    bc = coefficients(direction, fn_b, speed_range)
    if speed_range == "raw" and np.any(fn_b > k.FN_DATA_MAX):
        u_max = k.FN_DATA_MAX * math.sqrt(k.G_MPS2 * float(lpp.min())) / k.KN_TO_MPS
        return InvalidInput(
            "speed_kn",
            float(np.max(fn_b * np.sqrt(k.G_MPS2 * lpp) / k.KN_TO_MPS)),
            f"<= {u_max:.3g} kn for Lpp {float(lpp.min()):g} m (Fn {k.FN_DATA_MAX:g}) in JCI-2014 mode: its raw "
            "quartics past the tank data make the acceleration ≤ 0 here (exact mode extends them)",
        )
    if not (np.all(np.isfinite(bc)) and np.all(bc[..., 0::2] > 0)):
        fn_max = _positive_fn_max(direction, speed_range)
        u_max = fn_max * math.sqrt(k.G_MPS2 * float(lpp.min())) / k.KN_TO_MPS
        return InvalidInput(
            "speed_kn",
            float(np.max(fn_b * np.sqrt(k.G_MPS2 * lpp) / k.KN_TO_MPS)),
            f"<= {u_max:.3g} kn for Lpp {float(lpp.min()):g} m (Fn {fn_max:.3g}: beyond it the method's "
            f"{speed_range} coefficients are not positive)",
        )
    amplitudes = _reference_amplitudes(direction, fn_b, x_b, speed_range)
    if not np.all(amplitudes > 0):
        # Long waves underflow exp(−C·x); absurdly low seas underflow x itself.
        x_ok = _UNDERFLOW_CX / float(np.max(bc[..., 1::2]))
        if float(np.max(x_b)) > 1.0:
            worst = int(np.argmax(x_b))
            if sea_parameter == "t1_s":
                limit = math.sqrt(x_ok * float(lpp.min()) / k.WAVELENGTH_PER_T1_SQ)
                value = math.sqrt(float(x_b[worst] * lpp[worst]) / k.WAVELENGTH_PER_T1_SQ)
                return InvalidInput("t1_s", value, f"<= {limit:.3g} s (longer waves underflow the method to 0 G)")
            return InvalidInput(
                "hs_m",
                float(x_b[worst] * lpp[worst]) / k.K0,
                f"<= {x_ok * float(lpp.min()) / k.K0:.3g} m (a tied sea this high underflows the method to 0 G)",
            )
        return InvalidInput("hs_m", float(np.min(x_b * lpp)) / k.K0, "> 1e-100 m")
    a_a, a_b = amplitudes[..., HULLS.index("A")], amplitudes[..., HULLS.index("B")]
    a_lb = a_b + (a_a - a_b) * (lb - k.LB_HULL_B) / (k.LB_HULL_A - k.LB_HULL_B)
    if not np.all(a_lb > 0):
        with np.errstate(divide="ignore", invalid="ignore"):
            zero = k.LB_HULL_B - (k.LB_HULL_A - k.LB_HULL_B) * a_b / (a_a - a_b)
        high = float(np.min(np.where(a_a < a_b, zero, np.inf)))
        low = float(np.max(np.where(a_a > a_b, zero, -np.inf)))
        bounds = " and ".join(([f"> {low:.3g}"] if low > 0 else []) + ([f"< {high:.3g}"] if np.isfinite(high) else []))
        return InvalidInput(
            "beam_m",
            float(np.min(lpp / lb)),
            f"Lpp/B {bounds} at these speeds and seas (beyond, the method's Lpp/B interpolation makes the "
            "acceleration ≤ 0)",
        )
    upper, lower = _deadrise_zero_deg(amplitudes)
    allowed = []
    if np.any(beta >= upper):
        allowed.append(f"< {float(np.min(upper)):.1f}°")
    if np.any(beta <= lower):
        allowed.append(f"> {float(np.max(lower)):.1f}°")
    return InvalidInput(
        "deadrise_deg",
        float(beta[0]),
        " and ".join(allowed or ["a deadrise"]) + " at these speeds and seas (beyond, the method's deadrise "
        "correction makes the acceleration ≤ 0)",
    )


def require_deadrise_in_domain(deadrise_deg: float) -> None:
    low, high = DEADRISE_DOMAIN_DEG
    if not low <= deadrise_deg <= high:
        raise InvalidInput(
            "deadrise_deg",
            deadrise_deg,
            f">= {low:g} and <= {high:g} (outside, the method's deadrise correction makes the acceleration "
            "≤ 0 for some speed and sea of its envelope)",
        )
