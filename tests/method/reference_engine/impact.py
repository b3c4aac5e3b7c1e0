"""Passenger lift-off and seat impact (docs/method.md, "Voyage exposure and seat impact"; JTSB Nankyu-10 report, NMRI analysis).

The seat moves z = Z·sin(ω_e·t) with acceleration amplitude a·g. For a > 1 the passenger leaves the
seat when the seat's downward acceleration reaches 1 g (sin θ₀ = 1/a), then falls freely until the seat
meets them again. In θ = ω_e·t and φ = θ − θ₀ the separation, in units of g/ω_e², is
    D(φ) = a·(sin θ₀ + φ·cos θ₀ − sin(θ₀ + φ)) − φ²/2,
and the relative velocity, in units of g/ω_e, is D'(φ) = a·(cos θ₀ − cos(θ₀ + φ)) − φ. Re-contact is
the first root of D, the largest separation is where D' = 0 before it. Vectorised over seats and seas.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .constants import G_MPS2
from .errors import require
from .exposure import encounter_frequency_rad_s
from .roots import first_crossing_bracket, refine_root

DANGER_IMPACT_MPS = 2.0  # JTSB: above this the impact is dangerous (red)
# The model's range (R3): as far as the JTSB/NMRI tables go. Accelerations: the tables span 0.72–2.32 G
# (Table 15's highest, printed to 0.01 G), so up to 2.325 G; the flight stays a clean first root far beyond
# (a grazing re-contact first appears near 4.6 G). Separations: the largest the tables' span reaches, 2.325 G
# at Table 13's encounter (T 4 s, 11.6 kn), where the model separates 4.05 m (and 2.32 G gives 15.47 m/s,
# Table 15's printed 15.5).
# Beyond either bound the passenger is taken as in danger and no velocity is given.
IMPACT_ACCEL_MAX_G = 2.325
IMPACT_SEPARATION_MAX_M = 4.1
MODEL_RANGE_FLAG = "impact_model_range"
_SCAN_POINTS = 64
# Metres and metres per second to well below the model's own accuracy; tighter costs iterations
# for seats at several G, whose long flights make the residual large in absolute terms.
_TOLERANCE = 1e-9


def risk_level(
    lift_off: np.ndarray, impact_velocity_mps: np.ndarray, in_model_range: np.ndarray | bool = True
) -> np.ndarray:
    """JTSB's colours: danger (> 2.0 m/s, or beyond the model's range), caution (lift-off below that),
    none (no lift-off)."""
    danger = (impact_velocity_mps > DANGER_IMPACT_MPS) | ~np.asarray(in_model_range, dtype=bool)
    return np.where(~lift_off, "none", np.where(danger, "danger", "caution"))


@dataclass(frozen=True, slots=True)
class SeatImpacts:
    lift_off: np.ndarray
    impact_velocity_mps: np.ndarray
    """NaN where there is no lift-off, or beyond the model's range."""
    max_separation_m: np.ndarray
    in_model_range: np.ndarray
    """False where a lift-off is beyond the model's range (IMPACT_ACCEL_MAX_G, IMPACT_SEPARATION_MAX_M)."""

    @property
    def risk(self) -> np.ndarray:
        return risk_level(self.lift_off, self.impact_velocity_mps, self.in_model_range)


@dataclass(frozen=True, slots=True)
class SeatImpact:
    lift_off: bool
    impact_velocity_mps: float | None
    max_separation_m: float | None
    in_model_range: bool = True

    @property
    def risk(self) -> str:
        velocity = np.asarray(np.nan if self.impact_velocity_mps is None else self.impact_velocity_mps)
        return str(risk_level(np.asarray(self.lift_off), velocity, self.in_model_range))

    @property
    def flags(self) -> list[str]:
        return [] if self.in_model_range else [MODEL_RANGE_FLAG]

    def as_dict(self) -> dict:
        return {
            "lift_off": self.lift_off,
            "impact_velocity_mps": self.impact_velocity_mps,
            "max_separation_m": self.max_separation_m,
            "risk": self.risk,
            "flags": self.flags,
        }


def _separation(phi: np.ndarray, a: np.ndarray, theta0: np.ndarray) -> np.ndarray:
    return a * (np.sin(theta0) + phi * np.cos(theta0) - np.sin(theta0 + phi)) - 0.5 * np.square(phi)


def _relative_velocity(phi: np.ndarray, a: np.ndarray, theta0: np.ndarray) -> np.ndarray:
    return a * (np.cos(theta0) - np.cos(theta0 + phi)) - phi


def _first_root_after_lift_off(func, a: np.ndarray, theta0: np.ndarray, phi_end: np.ndarray, active: np.ndarray):
    """First φ in (0, phi_end] where func(φ) (positive just after lift-off) reaches ≤ 0."""
    # Quadratic spacing: fine near lift-off, where short flights (a just above 1) end.
    phi = phi_end[..., None] * np.square(np.linspace(0.0, 1.0, _SCAN_POINTS + 1)[1:])
    values = -func(phi, a[..., None], theta0[..., None])
    idx, found = first_crossing_bracket(values, 0.0)
    usable = active & found & (idx > 0)
    prev = np.maximum(idx - 1, 0)
    pick = lambda arr, i: np.take_along_axis(arr, i[..., None], -1)[..., 0]  # noqa: E731
    root = refine_root(
        lambda p: -func(p, a, theta0),
        pick(phi, prev),
        pick(phi, idx),
        pick(values, prev),
        pick(values, idx),
        usable,
        f_tol=_TOLERANCE,
        x_tol=_TOLERANCE,
    )
    return root, usable


def seat_impacts(accel_g: np.ndarray | float, omega_e_rad_s: np.ndarray | float) -> SeatImpacts:
    """Lift-off, impact velocity and largest separation for downward acceleration amplitudes accel_g [G]
    at encounter frequencies omega_e_rad_s (broadcast)."""
    a_in = require("accel_g", accel_g, ge=0.0)
    omega = require("encounter_frequency_rad_s", omega_e_rad_s, gt=0.0)
    a_in, omega = np.broadcast_arrays(a_in, omega)
    lift = a_in > 1.0
    velocity = np.full(a_in.shape, np.nan)
    separation = np.full(a_in.shape, np.nan)
    # Only the seats that lift off within the model's accelerations need the flight solved.
    solve = lift & (a_in <= IMPACT_ACCEL_MAX_G)
    a, w = a_in[solve], omega[solve]
    theta0 = np.arcsin(1.0 / a)
    everyone = np.ones(a.shape, dtype=bool)
    # D → −∞ like −φ²/2: the flight cannot outlast φ = 2a + 2π.
    contact, landed = _first_root_after_lift_off(_separation, a, theta0, 2.0 * a + 2.0 * np.pi, everyone)
    peak, peaked = _first_root_after_lift_off(_relative_velocity, a, theta0, np.where(landed, contact, 1.0), landed)
    # Lift-offs with no bracket are a so close to 1 that the flight is shorter than the scan step and
    # D drowns in rounding: the passenger barely leaves the seat and lands with no speed to speak of.
    velocity[solve] = np.where(landed, np.abs(_relative_velocity(contact, a, theta0)) * G_MPS2 / w, 0.0)
    separation[solve] = np.where(peaked, _separation(peak, a, theta0) * G_MPS2 / w**2, 0.0)
    in_range = ~lift | (solve & (separation <= IMPACT_SEPARATION_MAX_M))
    velocity[~in_range], separation[~in_range] = np.nan, np.nan
    return SeatImpacts(lift, velocity, separation, in_range)


def seat_impact(accel_g: float, wave_period_s: float, speed_kn: float, heading_deg: float = 180.0) -> SeatImpact:
    """Lift-off and impact for a seat whose downward acceleration amplitude is accel_g [G] in regular
    waves of period wave_period_s met at speed_kn and heading_deg (180 = head seas)."""
    period = require("wave_period_s", wave_period_s, gt=0.0)
    result = seat_impacts(accel_g, encounter_frequency_rad_s(period, speed_kn, heading_deg))
    if not bool(result.lift_off):
        return SeatImpact(False, None, None)
    if not bool(result.in_model_range):
        return SeatImpact(True, None, None, in_model_range=False)
    return SeatImpact(True, float(result.impact_velocity_mps), float(result.max_separation_m))
