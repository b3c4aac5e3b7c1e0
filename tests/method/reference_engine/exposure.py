"""Voyage exposure (docs/method.md, "Voyage exposure and seat impact"): the expected maximum over N encounters instead of the fixed 1/1000."""

from __future__ import annotations

import numpy as np

from .constants import EULER_GAMMA, G_MPS2, KN_TO_MPS
from .errors import require

RAYLEIGH_SIGNIFICANT_TO_RMS_PEAK = 0.706  # ζ_max/ζ_1/3 = 0.706·(√ln N + γ/(2√ln N))


def encounter_frequency_rad_s(
    t1_s: np.ndarray | float, speed_kn: np.ndarray | float, heading_deg: float = 180.0
) -> np.ndarray:
    """Deep-water encounter frequency ω_e = ω − ω²·U·cos χ/g; χ = 180° is head seas (ω + ω²U/g)."""
    t1 = require("t1_s", t1_s, gt=0.0)
    speed = require("speed_kn", speed_kn, ge=0.0)
    omega = 2.0 * np.pi / t1
    return omega - omega**2 * speed * KN_TO_MPS * np.cos(np.radians(heading_deg)) / G_MPS2


def encounter_count(
    route_length_km: np.ndarray | float,
    speed_kn: np.ndarray | float,
    t1_s: np.ndarray | float,
    heading_deg: float = 180.0,
) -> np.ndarray:
    """Waves met on a passage: N = (route length / U) / (2π/ω_e)."""
    length_m = require("route_length_km", route_length_km, gt=0.0) * 1000.0
    speed = require("speed_kn", speed_kn, gt=0.0)
    passage_s = length_m / (speed * KN_TO_MPS)
    return passage_s * encounter_frequency_rad_s(t1_s, speed, heading_deg) / (2.0 * np.pi)


def expected_max_over_significant(n_encounters: np.ndarray | float) -> np.ndarray:
    """Rayleigh expected maximum of N amplitudes relative to the significant amplitude."""
    n = require("n_encounters", n_encounters, gt=1.0)
    root = np.sqrt(np.log(n))
    return RAYLEIGH_SIGNIFICANT_TO_RMS_PEAK * (root + EULER_GAMMA / (2.0 * root))
