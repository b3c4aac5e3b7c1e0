"""Passenger lift-off and seat impact (SPEC §9; JTSB Nankyu-10 report, NMRI analysis).

The seat moves z = Z·sin(ω_e·t) with acceleration amplitude a·g. For a > 1 the passenger leaves the
seat when the seat's downward acceleration reaches 1 g (sin θ₀ = 1/a), then falls freely until the seat
meets them again. In θ = ω_e·t and φ = θ − θ₀ the separation, in units of g/ω_e², is
    D(φ) = a·(sin θ₀ + φ·cos θ₀ − sin(θ₀ + φ)) − φ²/2,
and the relative velocity at re-contact, in units of g/ω_e, is a·(cos θ₀ − cos(θ₀ + φ)) − φ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .constants import G_MPS2
from .errors import require
from .exposure import encounter_frequency_rad_s

DANGER_IMPACT_MPS = 2.0  # JTSB: above this the impact is dangerous (red)

# The free fall always ends within one period of the seat's motion plus the fall time; the scan only
# brackets the first re-contact.
_SCAN_POINTS = 4000


@dataclass(frozen=True, slots=True)
class SeatImpact:
    lift_off: bool
    impact_velocity_mps: float | None
    max_separation_m: float | None

    @property
    def risk(self) -> str:
        """JTSB's colours: danger (> 2.0 m/s), caution (lift-off below that), none (no lift-off)."""
        if not self.lift_off:
            return "none"
        return "danger" if self.impact_velocity_mps > DANGER_IMPACT_MPS else "caution"

    def as_dict(self) -> dict:
        return {
            "lift_off": self.lift_off,
            "impact_velocity_mps": self.impact_velocity_mps,
            "max_separation_m": self.max_separation_m,
            "risk": self.risk,
        }


def _separation(phi: np.ndarray | float, a: float, theta0: float) -> np.ndarray:
    return a * (np.sin(theta0) + phi * np.cos(theta0) - np.sin(theta0 + phi)) - 0.5 * np.square(phi)


def seat_impact_at_frequency(accel_g: float, omega_e_rad_s: float) -> SeatImpact:
    a = float(require("accel_g", accel_g, ge=0.0))
    omega = float(require("encounter_frequency_rad_s", omega_e_rad_s, gt=0.0))
    if a <= 1.0:
        return SeatImpact(False, None, None)
    theta0 = float(np.arcsin(1.0 / a))
    # D > 0 just after lift-off and D → −∞; the fall cannot outlast 2a + 2π in θ (D < 0 beyond it).
    phi_end = 2.0 * a + 2.0 * np.pi
    phi = np.linspace(0.0, phi_end, _SCAN_POINTS)[1:]
    d = _separation(phi, a, theta0)
    i = int(np.nonzero(d <= 0.0)[0][0])
    if i == 0:
        # a so close to 1 that the flight is shorter than the scan step (and D drowns in rounding):
        # the passenger barely leaves the seat and lands with no speed to speak of.
        return SeatImpact(True, 0.0, 0.0)
    contact = brentq(_separation, phi[i - 1], phi[i], args=(a, theta0), xtol=1e-14)
    relative = a * (np.cos(theta0) - np.cos(theta0 + contact)) - contact
    peak = minimize_scalar(lambda p: -_separation(p, a, theta0), bounds=(0.0, contact), method="bounded",
                           options={"xatol": 1e-12})
    scale_m = G_MPS2 / omega**2
    return SeatImpact(True, float(abs(relative) * G_MPS2 / omega), float(-peak.fun * scale_m))


def seat_impact(accel_g: float, wave_period_s: float, speed_kn: float, heading_deg: float = 180.0) -> SeatImpact:
    """Lift-off and impact for a seat whose downward acceleration amplitude is accel_g [G] in regular
    waves of period wave_period_s met at speed_kn and heading_deg (180 = head seas)."""
    period = require("wave_period_s", wave_period_s, gt=0.0)
    omega_e = float(encounter_frequency_rad_s(period, speed_kn, heading_deg))
    return seat_impact_at_frequency(accel_g, omega_e)
