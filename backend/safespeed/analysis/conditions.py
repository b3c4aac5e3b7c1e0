"""What the file cannot say about a recording: the hull, the seat's station, and the sea."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..method.errors import require
from ..method.hull import Hull


@dataclass(frozen=True)
class Conditions:
    """What the file cannot say. speed_kn is used only when the file has no speed data."""

    hull: Hull | None
    ss: float
    speed_kn: float | None = None
    hs_m: float | None = None
    t1_s: float | None = None
    heading_deg: float | None = None

    def __post_init__(self) -> None:
        require("ss", self.ss, ge=0.0, le=10.0)
        if self.speed_kn is not None:
            require("speed_kn", self.speed_kn, ge=0.0, le=100.0)
        if self.hs_m is not None:
            require("hs_m", self.hs_m, gt=0.0, le=20.0)
        if self.t1_s is not None:
            require("t1_s", self.t1_s, gt=0.0, le=30.0)
        if self.heading_deg is not None:
            require("heading_deg", self.heading_deg, ge=0.0, le=360.0)


PredictionMissing = Literal["no_hull", "no_speed", "no_hs", "too_few_encounters"]
"""Why a leg has no prediction: no hull particulars; no speed (none in the file, none given); no observed
H1/3 given; fewer than two encounters."""
