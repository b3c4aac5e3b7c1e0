"""The three hull parameters the method needs (SPEC §1)."""

from __future__ import annotations

from dataclasses import dataclass

from .errors import require


@dataclass(frozen=True, slots=True)
class Hull:
    lpp_m: float
    beam_m: float
    deadrise_deg: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "lpp_m", float(require("lpp_m", self.lpp_m, gt=0)))
        object.__setattr__(self, "beam_m", float(require("beam_m", self.beam_m, gt=0)))
        object.__setattr__(self, "deadrise_deg", float(require("deadrise_deg", self.deadrise_deg, ge=0, lt=90)))

    @property
    def lpp_over_b(self) -> float:
        return self.lpp_m / self.beam_m
