"""The three hull parameters the method needs (docs/method.md, "Notation and the reference hulls")."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .domain import require_deadrise_in_domain
from .errors import InvalidInput, require

LPP_OVER_B_SANE = (0.25, 30.0)


@dataclass(frozen=True, slots=True)
class Hull:
    lpp_m: float
    beam_m: float
    deadrise_deg: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "lpp_m", float(require("lpp_m", self.lpp_m, gt=0)))
        object.__setattr__(self, "beam_m", float(require("beam_m", self.beam_m, gt=0)))
        object.__setattr__(self, "deadrise_deg", float(require("deadrise_deg", self.deadrise_deg, ge=0, lt=90)))
        require_deadrise_in_domain(self.deadrise_deg)
        # The envelope (3–6) is flagged, not refused; outside these no craft exists, and a beam of
        # 1e-308 m would overflow Lpp/B to infinity.
        low, high = LPP_OVER_B_SANE
        if not low <= self.lpp_m / self.beam_m <= high:
            raise InvalidInput(
                "beam_m",
                self.beam_m,
                f"Lpp/B {low:g}–{high:g}: beam {self.lpp_m / high:.3g}–{self.lpp_m / low:.3g} m for Lpp {self.lpp_m:g} m",
            )

    @property
    def lpp_over_b(self) -> float:
        return self.lpp_m / self.beam_m


@dataclass(frozen=True, slots=True)
class Hulls:
    """Many hulls at once, element by element (the batch path: re-issuing a fleet's charts).

    Duck-types Hull for the forward method and the inverse problems: its fields are arrays that
    broadcast against the stations, speeds and seas they are evaluated with."""

    lpp_m: np.ndarray
    beam_m: np.ndarray
    deadrise_deg: np.ndarray

    @classmethod
    def of(cls, hulls: list[Hull]) -> Hulls:
        return cls(
            np.array([h.lpp_m for h in hulls]),
            np.array([h.beam_m for h in hulls]),
            np.array([h.deadrise_deg for h in hulls]),
        )

    @property
    def lpp_over_b(self) -> np.ndarray:
        return self.lpp_m / self.beam_m

    def __getitem__(self, index) -> Hulls:
        return Hulls(self.lpp_m[index], self.beam_m[index], self.deadrise_deg[index])

    @property
    def shape(self) -> tuple[int, ...]:
        return self.lpp_m.shape


def index_hull(hull: Hull | Hulls, index) -> Hull | Hulls:
    """The hull(s) matching `index` of the cell arrays: a single hull applies to every cell."""
    return hull[index] if isinstance(hull, Hulls) else hull


def hull_shape(hull: Hull | Hulls) -> tuple[int, ...]:
    return hull.shape if isinstance(hull, Hulls) else ()
