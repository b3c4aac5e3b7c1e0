"""The applicability envelope (docs/method.md, "Envelope"): inputs outside it are computed but flagged, element by element."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np

from .constants import (
    ENVELOPE_LPP_MIN_M,
    ENVELOPE_SPEED_MAX_KN,
    ENVELOPE_WAVELENGTH_MAX_M,
    FN_DATA_MAX,
    G_MPS2,
    KN_TO_MPS,
    TIED_SEA_STEEPNESS,
    TIED_SEA_T1_PER_SQRT_H,
    WAVELENGTH_PER_T1_SQ,
)
from .hull import Hull


@dataclass(frozen=True, slots=True)
class Limit:
    code: str
    low: float | None
    high: float | None
    unit: str
    en: str
    ja: str


# Codes are stable API: the service, the PDF footnotes and the browser app key on them.
LIMITS: Final[dict[str, Limit]] = {
    limit.code: limit
    for limit in (
        Limit("lpp_m", ENVELOPE_LPP_MIN_M, 25.0, "m", "Lpp outside 13–25 m", "Lppが13〜25 mの範囲外"),
        Limit("lpp_over_b", 3.0, 6.0, "", "Lpp/B outside 3–6", "Lpp/Bが3〜6の範囲外"),
        Limit("deadrise_deg", 10.0, 30.0, "deg", "deadrise outside 10–30°", "デッドライズ角が10〜30°の範囲外"),
        Limit("speed_kn", 0.0, ENVELOPE_SPEED_MAX_KN, "kn", "speed above 45 kn", "速力が45ノット超"),
        Limit("hs_m", None, 3.0, "m", "wave height above 3.0 m", "有義波高が3.0 m超"),
        Limit("t1_s", None, 7.22, "s", "mean wave period above 7.22 s", "平均波周期が7.22秒超"),
        Limit("wavelength_m", None, ENVELOPE_WAVELENGTH_MAX_M, "m", "wavelength above 81 m", "波長が81 m超"),
        Limit(
            "froude_extrapolated",
            None,
            FN_DATA_MAX,
            "",
            "Froude number above 1.36: coefficients extrapolated beyond the tank data",
            "フルード数が1.36超：水槽試験データ範囲外の外挿",
        ),
        Limit("limit_hs_above_3m", None, 3.0, "m", "limit wave height above 3.0 m", "限界波高が3.0 m超"),
        # H/λ with λ = g·T1²/2π above the tank's tied sea (T1 < 3.86·√H): waves steeper than any tested.
        Limit(
            "steep_sea",
            None,
            TIED_SEA_STEEPNESS,
            "",
            "sea steeper than the tank data (T1 below 3.86·√H1/3)",
            "波形勾配が水槽試験データより急（T1が3.86·√H1/3未満）",
        ),
        # Not an input limit: the seat-impact model's own range (impact.py), shown the same way.
        Limit(
            "impact_model_range",
            None,
            None,
            "",
            "seat impact beyond the lift-off model's range: treated as dangerous, no impact velocity given",
            "着座衝撃が浮き上がりモデルの適用範囲外：危険として扱い、衝突速度は示さない",
        ),
    )
}


def _outside(code: str, value: np.ndarray) -> np.ndarray:
    limit = LIMITS[code]
    out = np.zeros(np.shape(value), dtype=bool)
    if limit.low is not None:
        out |= value < limit.low
    if limit.high is not None:
        out |= value > limit.high
    return out


def _outside_scalar(code: str, value: float) -> bool:
    limit = LIMITS[code]
    return (limit.low is not None and value < limit.low) or (limit.high is not None and value > limit.high)


# Relative: a tied sea computed as T1 = 3.86·√H must not flag itself by a rounding of the last digit.
_STEEP_TOLERANCE = 1e-9


def steep_sea(hs_m, t1_s):
    """Where the sea is steeper than the tank data's tied sea. Both sides use the same λ (g·T1²/2π), so
    this is T1 < 3.86·√H whichever constant λ/T1² is taken as."""
    return np.asarray(t1_s) < TIED_SEA_T1_PER_SQRT_H * np.sqrt(hs_m) * (1.0 - _STEEP_TOLERANCE)


def hull_flags(hull: Hull) -> list[str]:
    # Plain floats: this runs once per chart, ten thousand times when a fleet is re-issued.
    values = {"lpp_m": hull.lpp_m, "lpp_over_b": hull.lpp_over_b, "deadrise_deg": hull.deadrise_deg}
    return [code for code, value in values.items() if _outside_scalar(code, value)]


def froude_number(speed_kn: np.ndarray | float, lpp_m: float) -> np.ndarray:
    return np.asarray(speed_kn, dtype=float) * KN_TO_MPS / np.sqrt(G_MPS2 * lpp_m)


def condition_masks(hull: Hull, speed_kn: np.ndarray, hs_m: np.ndarray, t1_s: np.ndarray) -> dict[str, np.ndarray]:
    """Boolean arrays (broadcast shape) saying where each speed/sea limit is exceeded."""
    wavelength_m = WAVELENGTH_PER_T1_SQ * t1_s**2
    shape = np.broadcast_shapes(np.shape(speed_kn), np.shape(hs_m), np.shape(t1_s))
    masks = {
        "speed_kn": _outside("speed_kn", speed_kn),
        "hs_m": _outside("hs_m", hs_m),
        "t1_s": _outside("t1_s", t1_s),
        "wavelength_m": _outside("wavelength_m", wavelength_m),
        "steep_sea": steep_sea(hs_m, t1_s),
        "froude_extrapolated": _outside("froude_extrapolated", froude_number(speed_kn, hull.lpp_m)),
    }
    return {code: np.broadcast_to(mask, shape) for code, mask in masks.items()}


def flags_at(hull_codes: list[str], masks: dict[str, np.ndarray], index: tuple[int, ...] = ()) -> list[str]:
    return hull_codes + [code for code, mask in masks.items() if bool(mask[index])]


def describe(code: str, lang: str = "en") -> str:
    limit = LIMITS[code]
    return limit.ja if lang == "ja" else limit.en
