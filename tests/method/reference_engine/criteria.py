"""Acceleration criteria for lumbar injury (docs/method.md, "Criteria")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from . import constants as k
from .errors import InvalidInput, require
from .exposure import encounter_count, expected_max_over_significant
from .forward import Direction, SpeedRange, mean_amplitude_g, tied_sea_period_s
from .hull import Hull

# N = passage time / encounter period grows without bound as U → 0; below this speed the count is
# taken at it (a craft drifting in a seaway is not what the chart is for).
VOYAGE_MIN_SPEED_KN = 0.5

CriterionKind = Literal["downward", "upward", "hsc"]

DEFAULT_THRESHOLD_G: dict[str, float] = {"downward": 1.0, "upward": 5.0, "hsc": 1.0}


@dataclass(frozen=True, slots=True)
class Criterion:
    """downward: seat's downward 1/1000 max reaches the threshold (the body floats at 1 G; default).
    upward: seat's upward 1/1000 max reaches it (5, 4 or 3 G).
    hsc: up or down 1/1000 max at the LCG station reaches it (HSC Code 4.3.1, 1 G).
    With route_length_km (downward only) the statistic is the expected maximum over the N waves met on
    that route (docs/method.md, "Voyage exposure and seat impact") instead of the fixed 1/1000."""

    kind: CriterionKind = "downward"
    threshold_g: float | None = None
    lcg_ss: float | None = None
    route_length_km: float | None = None

    def __post_init__(self) -> None:
        if self.kind not in DEFAULT_THRESHOLD_G:
            raise InvalidInput("criterion", self.kind, "one of downward, upward, hsc")
        threshold = DEFAULT_THRESHOLD_G[self.kind] if self.threshold_g is None else self.threshold_g
        object.__setattr__(self, "threshold_g", float(require("threshold_g", threshold, gt=0.0)))
        if self.kind == "hsc":
            if self.lcg_ss is None:
                raise InvalidInput("lcg_ss", None, "a station 0–10 (needed by the HSC criterion)")
            object.__setattr__(self, "lcg_ss", float(require("lcg_ss", self.lcg_ss, ge=0.0, le=10.0)))
        if self.route_length_km is not None:
            if self.kind != "downward":
                raise InvalidInput("route_length_km", self.route_length_km, "only with the downward criterion")
            object.__setattr__(self, "route_length_km", float(require("route_length_km", self.route_length_km, gt=0.0)))

    def encounters(self, speed_kn: np.ndarray, hs_m: np.ndarray, t1_s: np.ndarray | None) -> np.ndarray:
        """Waves met on the route at speed_kn (tied sea unless t1_s)."""
        period = tied_sea_period_s(hs_m) if t1_s is None else t1_s
        return encounter_count(self.route_length_km, np.maximum(speed_kn, VOYAGE_MIN_SPEED_KN), period)  # type: ignore[arg-type]  # a voyage criterion has its route length

    def station(self, seat_ss: np.ndarray) -> np.ndarray:
        return np.full_like(seat_ss, self.lcg_ss) if self.kind == "hsc" else seat_ss

    def peak_g(
        self,
        hull: Hull,
        seat_ss: np.ndarray,
        speed_kn: np.ndarray,
        hs_m: np.ndarray,
        t1_s: np.ndarray | None,
        mitigation: bool,
        speed_range: SpeedRange,
    ) -> np.ndarray:
        """The expected maximum [G] this criterion compares with its threshold: the 1/1000 one, or the
        one over the route's encounters."""
        ss = self.station(np.asarray(seat_ss, dtype=float))

        def peak(direction: Direction, factor: float) -> np.ndarray:
            return factor * mean_amplitude_g(
                hull, direction, ss, speed_kn, hs_m, t1_s, mitigation=mitigation, speed_range=speed_range
            )

        if self.kind == "downward" and self.route_length_km is not None:
            factor = expected_max_over_significant(self.encounters(np.asarray(speed_kn), np.asarray(hs_m), t1_s))
            return peak("down", k.DOWN_SIGNIFICANT_PER_MEAN) * factor
        if self.kind == "downward":
            return peak("down", k.DOWN_MAX1000_PER_MEAN)
        if self.kind == "upward":
            return peak("up", k.UP_MAX1000_PER_MEAN)
        return np.maximum(peak("down", k.DOWN_MAX1000_PER_MEAN), peak("up", k.UP_MAX1000_PER_MEAN))

    def as_dict(self) -> dict:
        return {
            "kind": self.kind,
            "threshold_g": self.threshold_g,
            "statistic": "max_1000" if self.route_length_km is None else "voyage_max",
            "route_length_km": self.route_length_km,
            "station": "lcg" if self.kind == "hsc" else "seat",
            "lcg_ss": self.lcg_ss,
        }
