"""The route's polyline on the sphere: lengths, bearings, and points every few kilometres."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

EARTH_RADIUS_KM = 6371.0088
"""The mean Earth radius (IUGG); a ferry route's length is good to ~0.5 % on the sphere."""
SAMPLE_SPACING_KM = 2.0
"""Route points are sampled at most this far apart: finer than any wave model's grid (JMA's coastal
model is ~1.8 km at its finest), so no grid cell along the way is skipped."""


@dataclass(frozen=True, slots=True)
class RoutePoint:
    lat: float
    lon: float
    along_km: float
    """Distance from the route's first waypoint along the polyline."""
    course_deg: float
    """The course over ground here (true, 0 = north, clockwise), the direction the vessel travels."""


def distance_km(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    p1, p2 = math.radians(lat1), math.radians(lat2)
    dp, dl = p2 - p1, math.radians(lon2 - lon1)
    a = math.sin(dp / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
    return 2 * EARTH_RADIUS_KM * math.asin(min(1.0, math.sqrt(a)))


def bearing_deg(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    p1, p2 = math.radians(lat1), math.radians(lat2)
    dl = math.radians(lon2 - lon1)
    y = math.sin(dl) * math.cos(p2)
    x = math.cos(p1) * math.sin(p2) - math.sin(p1) * math.cos(p2) * math.cos(dl)
    return math.degrees(math.atan2(y, x)) % 360.0


def polyline_length_km(waypoints: Sequence[tuple[float, float]]) -> float:
    return sum(distance_km(*a, *b) for a, b in zip(waypoints, waypoints[1:]))


def sample_route(waypoints: Sequence[tuple[float, float]], spacing_km: float = SAMPLE_SPACING_KM) -> list[RoutePoint]:
    """Every waypoint, and points between them no more than spacing_km apart (linear in lat/lon within
    a leg: over a few kilometres the difference from the great circle is metres)."""
    points: list[RoutePoint] = []
    along = 0.0
    for (lat1, lon1), (lat2, lon2) in zip(waypoints, waypoints[1:]):
        leg = distance_km(lat1, lon1, lat2, lon2)
        course = bearing_deg(lat1, lon1, lat2, lon2) if leg > 0 else (points[-1].course_deg if points else 0.0)
        steps = max(1, math.ceil(leg / spacing_km))
        start = 0 if not points else 1
        for i in range(start, steps + 1):
            f = i / steps
            points.append(RoutePoint(lat1 + f * (lat2 - lat1), lon1 + f * (lon2 - lon1), along + f * leg, course))
        along += leg
    return points


def relative_heading_deg(course_deg: float, waves_from_deg: float) -> float:
    """The waves' direction relative to the bow: 0 = head seas (waves coming from ahead), 90 = beam
    seas from starboard, 180 = following seas. Wave directions are where the waves come from."""
    return (waves_from_deg - course_deg) % 360.0
