"""The departure planner: for each departure, every sea state the passage meets, each briefed, and per
seat row the most restrictive of them.

The briefing is not computed here: the caller hands in the very function that answers the vessel's
briefing (the API's, with the approved chart as its ceiling; the CLI's). A sea state is one place at one
time at one end of the forecast period's T1 range (periods.py); a departure's row is the row of the
briefing, among them all, that allows the least, and an option (front rows closed, a slower speed) is
offered only if every sea met on its passage allows it, at the lowest of their speeds."""

from __future__ import annotations

import dataclasses
import datetime as dt
import functools
import math
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from typing import Any
from zoneinfo import ZoneInfo

from ..method.forward import tied_sea_period_s
from ..reports.briefing import briefing_messages, recommended_option
from ..vessels.engine import DEPARTURE_FLAG_FIELDS, warnings_for
from .periods import PERIOD_KINDS, TIED_TEXT, Reading
from .series import NotCovered, RouteForecast, SeaState, passage_seas

KN_TO_KMH = 1.852
HS_FLOOR_M = 0.1
"""A forecast calmer than this is briefed at this height: the briefing needs H1/3 > 0, and a higher
sea is the safe side."""
MAX_PASSAGE_ROUNDS = 5
"""Slowing down lengthens the passage, which may meet a worse sea: the sea is re-sought over every
passage time the briefing's options give, until no new one appears (or after this many rounds)."""
MAX_HOURS = 72
DEFAULT_HOURS = 48


class NoBasis(Exception):
    """The briefing refuses this sea (the method has no basis for it): detail and the field errors."""

    def __init__(self, detail: str, errors: list[dict[str, Any]]) -> None:
        super().__init__(detail)
        self.detail = detail
        self.errors = errors


Brief = Callable[[float, float | None], dict[str, Any]]
"""(hs_m, t1_s or None for the tied sea) → the briefing as the API answers it; raises NoBasis."""


def heading_name(relative_deg: float | None) -> str | None:
    """Head (within 45° of the bow), beam (45–135°), following (beyond 135°)."""
    if relative_deg is None:
        return None
    off = min(relative_deg, 360.0 - relative_deg)
    return "head" if off <= 45.0 else ("beam" if off <= 135.0 else "following")


def departure_times(start: dt.datetime, hours: float, timetable: Sequence[str], timezone: str) -> list[dt.datetime]:
    """The route's timetable ("HH:MM" in its time zone) in [start, start + hours), or every whole hour."""
    end = start + dt.timedelta(hours=hours)
    if not timetable:
        first = start.replace(minute=0, second=0, microsecond=0)
        if first < start:
            first += dt.timedelta(hours=1)
        return [
            first + dt.timedelta(hours=k)
            for k in range(math.ceil((end - first) / dt.timedelta(hours=1)))
            if first + dt.timedelta(hours=k) < end
        ]
    zone = ZoneInfo(timezone)
    local_day = start.astimezone(zone).date() - dt.timedelta(days=1)
    out = []
    while dt.datetime.combine(local_day, dt.time(0), zone) < end:
        for text in timetable:
            hh, mm = (int(x) for x in text.split(":"))
            moment = dt.datetime.combine(local_day, dt.time(hh, mm), zone).astimezone(dt.timezone.utc)
            if start <= moment < end:
                out.append(moment)
        local_day += dt.timedelta(days=1)
    return sorted(set(out))


@dataclass(frozen=True, slots=True)
class Briefed:
    """One sea state as briefed: the forecast's sea, the T1 reading taken, and the briefing for it."""

    sea: SeaState
    reading: Reading | None
    """None: the forecast gives no period there, the tied sea is briefed."""
    hs_m: float
    t1_s: float | None
    briefing: dict[str, Any]


@dataclass(slots=True)
class Departure:
    departure_at: dt.datetime
    passage_min: float
    """The longest passage the options give (the window in which the seas were sought)."""
    seas: list[Briefed]
    """Every sea state met, briefed (empty for no_basis)."""
    answer: dict[str, Any] | None
    """The most restrictive of their briefings, row by row (combine); None for no_basis."""
    headline: Briefed
    """The sea whose own briefing is the most severe; for no_basis, the sea the briefing refused."""
    problem: NoBasis | None = None
    passages_min: list[float] = field(default_factory=list)


def _passage_min(length_km: float, speed_kn: float) -> float:
    return length_km / (speed_kn * KN_TO_KMH) * 60.0


def _readings(sea: SeaState) -> list[tuple[Reading | None, float, float | None]]:
    """(reading, briefed H1/3, T1) for each end of the sea's T1 range."""
    hs = max(sea.hs_m, HS_FLOOR_M)
    if sea.period_s is None:
        return [(None, hs, None)]
    return [(r, hs, r.factor * sea.period_s) for r in PERIOD_KINDS[sea.period].readings]


ROW_SEVERITY = {"service": 0, "limit": 1, "below_min": 2, "suspend": 3}
VERDICT_SEVERITY = {"sail": 0, "close_rows": 1, "suspend": 2}


def _row_key(row: dict[str, Any]) -> tuple[int, float, float]:
    """The more restrictive row is the greater: status, then the lower speed, then today's sea's own limit."""
    speed, computed = row["max_speed_exact_kn"], row["computed_speed_kn"]
    return (
        ROW_SEVERITY.get(row["status"], len(ROW_SEVERITY)),
        -(math.inf if speed is None else speed),
        -(math.inf if computed is None else computed),
    )


def _lowest(values: Sequence[float | None]) -> float | None:
    """The lowest speed; None (suspended, or no limit for computed_speed_kn) when `values` say so."""
    known = [v for v in values if v is not None]
    return min(known) if known else None


def binding_dict(b: Briefed) -> dict[str, Any]:
    """Where and in which sea a row (or an option, or the verdict) binds."""
    sea = b.sea
    return {
        "at": sea.at.isoformat(),
        "along_km": sea.along_km,
        "lat": sea.lat,
        "lon": sea.lon,
        "hs_m": b.hs_m,
        "t1_s": b.briefing["sea"]["t1_s"],
        "forecast_hs_m": sea.hs_m,
        "t1_from": period_dict(b),
        "heading": heading_name(sea.heading_deg),
        "flags": sea.flags,
    }


def period_dict(b: Briefed) -> dict[str, Any]:
    """Which period the forecast gave and how T1 came from it, in the sheet's words."""
    r, kind = b.reading, PERIOD_KINDS[b.sea.period]
    if r is None:
        return {
            "field": kind.field,
            "quantity": "tied",
            "forecast_period_s": None,
            "factor": None,
            "gamma": None,
            "text": dict(TIED_TEXT),
        }
    return {
        "field": kind.field,
        "quantity": r.quantity,
        "forecast_period_s": b.sea.period_s,
        "factor": r.factor,
        "gamma": r.gamma,
        "text": {"ja": r.text("ja"), "en": r.text("en")},
    }


def _severity(b: Briefed) -> tuple[float, ...]:
    rows = b.briefing["rows"]
    keys = [_row_key(r) for r in rows]
    return (
        VERDICT_SEVERITY[b.briefing["verdict"]],
        sum(r["close_at_crossing"] for r in rows),
        *(sum(k[i] for k in keys) for i in range(3)),
    )


def _best_closing(briefing: dict[str, Any], k: int, rule: str) -> dict[str, Any] | None:
    """A briefing's fastest option under `rule` that closes at most the k front rows. Under "close" an
    option that opens yellow rows is the other rule's; under "min_speed" every option is the rule's own."""
    fitting = [
        o
        for o in briefing["options"]
        if len(o["closed_rows"]) <= k and (rule == "min_speed" or not o.get("opens_yellow_rows"))
    ]
    return max(fitting, key=lambda o: o["speed_kn"], default=None)


def _each_sea_offers(
    seas: Sequence[Briefed], pick: Callable[[dict[str, Any]], dict[str, Any] | None]
) -> list[tuple[dict[str, Any], Briefed]] | None:
    """The option `pick` finds in each sea's briefing, with its sea; None if some sea offers none."""
    found = []
    for b in seas:
        option = pick(b.briefing)
        if option is None:
            return None
        found.append((option, b))
    return found


def _other_rule_option(seas: Sequence[Briefed]) -> tuple[dict[str, Any], Briefed, int] | None:
    """Under "close", the "min_speed" option shown last: the seas with yellow rows offer it in their
    briefings; a sea without yellow rows offers its best option closing no more front rows (under it both
    rules are one). As many front rows closed as any sea's needs, at the lowest of their speeds; the
    option, its sea and how many rows it closes, or None if some sea offers none."""
    opening = [o for b in seas for o in b.briefing["options"] if o.get("opens_yellow_rows")]
    if not opening:
        return None
    closed = max(len(o["closed_rows"]) for o in opening)

    def offer(briefing: dict[str, Any]) -> dict[str, Any] | None:
        if any(r["status"] == "below_min" for r in briefing["rows"]):
            return next((o for o in briefing["options"] if o.get("opens_yellow_rows")), None)
        return _best_closing(briefing, closed, "close")

    offered = _each_sea_offers(seas, offer)
    if offered is None:
        return None
    option, binding = min(offered, key=lambda ob: ob[0]["speed_kn"])
    return {**option, "opens_yellow_rows": True}, binding, closed


def combine(seas: Sequence[Briefed], beyond: Collection[float] = ()) -> tuple[dict[str, Any], Briefed]:
    """The departure's answer from the briefings of every sea met: per row the most severe status and the
    lowest speeds, with the sea that binds it; the options every sea allows, at the lowest of their speeds
    (none whose passage is within half a minute of one in `beyond`, passages the forecast does not reach);
    the verdict at least as severe as the most severe briefing's. Returns the answer and that sea."""
    within = [dataclasses.replace(b, briefing=_within(b.briefing, beyond)) if beyond else b for b in seas]
    dropped = any(len(a.briefing["options"]) != len(b.briefing["options"]) for a, b in zip(seas, within))
    seas = within
    worst = max(seas, key=_severity)
    base = worst.briefing
    labels = [r["label"] for r in base["rows"]]
    rows = []
    for i in range(len(labels)):
        per_sea = [(b.briefing["rows"][i], b) for b in seas]
        row, binding = max(per_sea, key=lambda rb: _row_key(rb[0]))
        flags = sorted({f for r, _ in per_sea for f in r["flags"]})
        rows.append(
            {
                **row,
                "max_speed_kn": _lowest([r["max_speed_kn"] for r, _ in per_sea])
                if row["max_speed_kn"] is not None
                else None,
                "max_speed_exact_kn": _lowest([r["max_speed_exact_kn"] for r, _ in per_sea])
                if row["max_speed_exact_kn"] is not None
                else None,
                "computed_speed_kn": _lowest([r["computed_speed_kn"] for r, _ in per_sea]),
                "close_at_crossing": any(r["close_at_crossing"] for r, _ in per_sea),
                "flags": flags,
                "binding": binding_dict(binding),
            }
        )
    options: list[dict[str, Any]] = []
    for k in range(len(labels)):
        # With the k front rows closed a sea allows its best option closing at most k (closing more never
        # lowers a speed); the departure, the lowest of those over every sea met, if every sea has one.
        offered = _each_sea_offers(seas, functools.partial(_best_closing, k=k, rule=base["yellow_rule"]))
        if offered is None:
            continue
        option, binding = min(offered, key=lambda ob: ob[0]["speed_kn"])
        if options and option["speed_kn"] <= options[-1]["speed_kn"]:
            continue  # closing another row buys no speed: no option, as in the briefing
        options.append({**option, "closed_rows": labels[:k], "binding": binding_dict(binding)})
        if option["speed_kn"] >= base["crossing_speed_kn"]:
            break
    own_rule_options = len(options)
    other = _other_rule_option(seas) if base["yellow_rule"] == "close" else None
    if other is not None:
        option, binding, closed = other
        options.append({**option, "closed_rows": labels[:closed], "binding": binding_dict(binding)})
    verdict, reason = base["verdict"], base["suspend_reason"]
    if verdict != "suspend" and not own_rule_options:
        verdict, reason = "suspend", "no_open_row"
    elif verdict == "sail" and any(r["close_at_crossing"] for r in rows):
        verdict = "close_rows"
    flags = sorted({f for b in seas for f in b.briefing["flags"]})
    answer = {
        **base,
        "rows": rows,
        "options": options,
        "verdict": verdict,
        "suspend_reason": reason,
        "flags": flags,
        "warnings": warnings_for(flags, DEPARTURE_FLAG_FIELDS),
        "options_beyond_forecast": dropped,
    }
    # The departure's own options: the one it leads with is of these, not of the worst sea's briefing.
    answer["recommended_option"] = recommended_option(answer)
    answer["messages"] = briefing_messages(answer)
    return answer, worst


def _within(briefing: dict[str, Any], beyond: Collection[float]) -> dict[str, Any]:
    """The briefing less its options whose passage the forecast does not reach."""
    kept = [
        o
        for o in briefing["options"]
        if o.get("passage_min") is None or all(abs(o["passage_min"] - p) > 0.5 for p in beyond)
    ]
    return {**briefing, "options": kept}


def plan_departure(
    forecast: RouteForecast,
    departure: dt.datetime,
    length_km: float,
    crossing_speed_kn: float,
    brief: Brief,
) -> Departure:
    """One departure: every sea met over the passage at the crossing speed and at every slower speed the
    briefing then offers, each briefed, combined row by row. NotCovered if the forecast does not reach."""
    passages = [_passage_min(length_km, crossing_speed_kn)]
    beyond: set[float] = set()
    for _ in range(MAX_PASSAGE_ROUNDS):
        briefed = []
        for sea in passage_seas(forecast, departure, passages):
            for reading, hs, t1 in _readings(sea):
                try:
                    briefed.append(Briefed(sea, reading, hs, t1, brief(hs, t1)))
                except NoBasis as refused:
                    sea_briefed = {
                        "hs_m": hs,
                        "t1_s": float(tied_sea_period_s(hs)) if t1 is None else t1,
                        "tied": t1 is None,
                    }
                    headline = Briefed(sea, reading, hs, t1, {"sea": sea_briefed})
                    return Departure(departure, max(passages), [], None, headline, refused, sorted(passages))
        answer, worst = combine(briefed, beyond)
        slower = [o["passage_min"] for o in answer["options"] if o.get("passage_min") is not None]
        new = [p for p in slower if all(abs(p - q) > 0.5 for q in passages)]
        # A slower option's longer passage the forecast does not reach is not offered (its seas are
        # unknown); the departure itself stands on the passages the forecast covers.
        reached = [p for p in new if _covered(forecast, departure, p)]
        beyond.update(p for p in new if p not in reached)
        if not reached:
            if new:
                answer, worst = combine(briefed, beyond)
            break
        passages += reached
    return Departure(departure, max(passages), briefed, answer, worst, None, sorted(passages))


def _covered(forecast: RouteForecast, departure: dt.datetime, passage_min: float) -> bool:
    try:
        passage_seas(forecast, departure, [passage_min])
    except NotCovered:
        return False
    return True


def plan(
    forecast: RouteForecast, departures: Sequence[dt.datetime], length_km: float, crossing_speed_kn: float, brief: Brief
) -> tuple[list[Departure], list[dt.datetime]]:
    """Every departure the forecast covers, and those it does not (listed, never guessed)."""
    planned, uncovered = [], []
    memo: dict[tuple[float, float | None], dict[str, Any]] = {}

    def cached(hs: float, t1: float | None) -> dict[str, Any]:
        key = (hs, t1)
        if key not in memo:
            memo[key] = brief(hs, t1)
        return memo[key]

    for departure in departures:
        try:
            planned.append(plan_departure(forecast, departure, length_km, crossing_speed_kn, cached))
        except NotCovered:
            uncovered.append(departure)
    return planned, uncovered


def sea_dict(departure: Departure) -> dict[str, Any]:
    """The departure's headline sea: the one whose own briefing is the most severe (or the refused one)."""
    headline = departure.headline
    sea, briefed = headline.sea, headline.briefing["sea"]
    return {
        "hs_m": briefed["hs_m"],
        "t1_s": briefed["t1_s"],
        "tied": briefed["tied"],
        "forecast_hs_m": sea.hs_m,
        "forecast_period_s": sea.period_s,
        "t1_from": period_dict(headline),
        "direction_deg": sea.dir_deg,
        "heading_deg": sea.heading_deg,
        "heading": heading_name(sea.heading_deg),
        "at": sea.at.isoformat(),
        "along_km": sea.along_km,
        "lat": sea.lat,
        "lon": sea.lon,
        "flags": sea.flags,
    }


BRIEFING_SHARED_KEYS = ("vessel", "route", "model_note", "service_speed_kn", "min_speed_kn")
"""Briefing keys the same for every departure: printed once on the answer, not per departure."""


def departure_dict(departure: Departure) -> dict[str, Any]:
    out: dict[str, Any] = {
        "departure_at": departure.departure_at.isoformat(),
        "passage_window_min": departure.passage_min,
        "seas_briefed": len(departure.seas),
        "sea": sea_dict(departure),
    }
    if departure.problem is not None:
        return {
            **out,
            "verdict": "no_basis",
            "rows": [],
            "options": [],
            "flags": [],
            "problem": {"detail": departure.problem.detail, "errors": departure.problem.errors},
        }
    body = {k: v for k, v in (departure.answer or {}).items() if k not in BRIEFING_SHARED_KEYS and k != "sea"}
    return {**out, **body, "problem": None}
