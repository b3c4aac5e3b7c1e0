"""`safespeed departures`: the departure planner for a forecast file, without a server. Each departure's
rows come from the same briefing as `safespeed briefing` (build_briefing + briefing_answer), bounded by
the chart of the same inputs."""

from __future__ import annotations

import argparse
import datetime as dt
import glob
import json
import sys
from pathlib import Path

from ..cli_args import add_hull, finite, float_list, hull_of
from ..method import SeatRow
from ..method.briefing import build_briefing, computed_ceiling
from ..method.chart import DEFAULT_MIN_SPEED_KN
from ..method.errors import InvalidInput
from ..method_cli import BRIEFING_OPTIONS
from . import planner
from .formats import detect_format, issued_from_csv, joined_files, parse_forecast
from .geo import polyline_length_km, sample_route
from .periods import PERIOD_KINDS
from .series import ForecastError, check_fresh

DEFAULT_MAX_AGE_H = 12.0


def _waypoints(text: str) -> list[tuple[float, float]]:
    try:
        points = [tuple(float(v) for v in pair.split(",")) for pair in text.split(";") if pair.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--waypoints: 'lat,lon;lat,lon;…' expected, got {text!r}") from None
    if not 2 <= len(points) <= 200 or any(len(p) != 2 for p in points):
        raise argparse.ArgumentTypeError("--waypoints: 2 to 200 'lat,lon' pairs separated by ';'")
    for lat, lon in points:
        if not (-90 <= lat <= 90 and -180 <= lon <= 180):
            raise argparse.ArgumentTypeError(f"--waypoints: {lat},{lon} outside latitude −90..90, longitude −180..180")
    return points  # type: ignore[return-value]


def _moment(parameter: str):
    def parse(text: str) -> dt.datetime:
        try:
            moment = dt.datetime.fromisoformat(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{parameter}: ISO 8601 date and time expected, got {text!r}") from None
        if moment.tzinfo is None:
            raise argparse.ArgumentTypeError(f"{parameter}: a UTC offset is needed (Z or ±hh:mm), got {text!r}")
        return moment.astimezone(dt.timezone.utc)

    return parse


def _forecast_paths(given: list[str]) -> list[Path] | str:
    """Each --forecast a file or a glob (`'gfswave.t00z.*.f0??.grib2'`), its matches in name order; the
    message for one that names nothing."""
    paths: list[Path] = []
    for text in given:
        matches = sorted(glob.glob(text)) if glob.has_magic(text) else [text]
        if not matches or not all(Path(m).is_file() for m in matches):
            return f"--forecast: no file {text!r}"
        paths += [Path(m) for m in matches if Path(m) not in paths]
    return paths


def _fail(message: str) -> int:
    print(f"safespeed: error: {message}", file=sys.stderr)
    return 2


def _departures(args: argparse.Namespace) -> int:
    from ..reports.briefing import briefing_answer

    paths = _forecast_paths(args.forecast)
    if isinstance(paths, str):
        return _fail(paths)
    points = sample_route(args.waypoints) if args.waypoints else []
    length_km = (
        args.route_km if args.route_km is not None else (polyline_length_km(args.waypoints) if args.waypoints else None)
    )
    if length_km is None:
        return _fail("--route-km or --waypoints is needed (the passage time)")
    issued = args.issued_at
    try:
        data = joined_files([(p.name, p.read_bytes()) for p in paths])
        if issued is None and detect_format(data) == "csv":
            issued = issued_from_csv(data)
        forecast = parse_forecast(
            data, "file:" + ",".join(p.name for p in paths), points, issued_at=issued, time_zone=args.timezone
        )
    except ForecastError as exc:
        option = {"issued_at": "--issued-at", "waypoints": "--waypoints"}.get(exc.field, "--forecast")
        return _fail(f"{option}: {exc.message}" + (f"; allowed: {exc.allowed}" if exc.allowed else ""))
    now = dt.datetime.now(dt.timezone.utc)
    age_h = (now - forecast.issued_at).total_seconds() / 3600
    try:
        check_fresh(forecast.issued_at, now, args.max_age_h)
    except ForecastError as exc:
        return _fail(f"--forecast: {exc.message}; allowed: {exc.allowed} (--max-age-h {args.max_age_h:g})")
    seats = [SeatRow(ss, str(i)) for i, ss in enumerate(args.seat_ss, start=1)]
    try:
        hull = hull_of(args)
        ceiling = computed_ceiling(hull, seats, args.service_speed, min_speed_kn=args.min_speed)
    except InvalidInput as exc:
        raise InvalidInput(BRIEFING_OPTIONS.get(exc.parameter, exc.parameter), exc.value, exc.allowed) from None

    def brief(hs: float, t1: float | None) -> dict:
        try:
            result = build_briefing(
                hull,
                seats,
                args.service_speed,
                hs,
                t1_s=t1,
                crossing_speed_kn=args.speed,
                route_length_km=length_km,
                min_speed_kn=args.min_speed,
                ceilings=[ceiling],
            ).as_dict()
        except InvalidInput as exc:
            name = BRIEFING_OPTIONS.get(exc.parameter, exc.parameter)
            if name in ("--hs", "--t1"):  # the forecast's sea, not an option: the method has no basis for it
                raise planner.NoBasis(
                    f"{name}={exc.value!r} is invalid", [{"field": name, "allowed": exc.allowed}]
                ) from None
            raise InvalidInput(name, exc.value, exc.allowed) from None
        return briefing_answer(result, service_speed_kn=args.service_speed, min_speed_kn=args.min_speed)

    start = args.start or now
    times = planner.departure_times(start, args.hours, args.timetable or [], args.timezone)
    planned, uncovered = planner.plan(forecast, times, length_km, args.speed or args.service_speed, brief)
    answer = {
        "forecast": {
            "format": forecast.format,
            "source": forecast.source,
            "issued_at": forecast.issued_at.isoformat(),
            "age_h": round(age_h, 2),
            "max_age_h": args.max_age_h,
            "valid_from": forecast.valid_from.isoformat(),
            "valid_until": forecast.valid_until.isoformat(),
            "flags": sorted({f for p in forecast.points for f in p.flags} | {f for *_, f in forecast.uncovered_km()}),
            "periods": [
                {"key": k, "field": PERIOD_KINDS[k].field} for k in sorted({p.period for p in forecast.points})
            ],
            "local_time_zone": forecast.local_time_zone,
        },
        "from": start.isoformat(),
        "hours": args.hours,
        "route_length_km": length_km,
        "departures": [planner.departure_dict(d) for d in planned],
        "uncovered_departures": [t.isoformat() for t in uncovered],
    }
    if args.json:
        print(json.dumps(answer, ensure_ascii=False))
        return 0
    f = answer["forecast"]
    print(
        f"forecast {f['source']} ({f['format']}), issued {f['issued_at']}, {f['age_h']:.1f} h old; "
        f"valid {f['valid_from']} to {f['valid_until']}"
    )
    print("departure (UTC)    H1/3   T1    heading    verdict     rows (max speed kn); T1 from")
    for d in answer["departures"]:
        sea = d["sea"]
        rows = " ".join(
            "—" if r["max_speed_kn"] is None else ("svc" if r["status"] == "service" else f"{r['max_speed_kn']:.1f}")
            for r in d["rows"]
        )
        print(
            f"{d['departure_at'][:16]}  {sea['hs_m']:5.2f}  {sea['t1_s']:4.1f}  {sea['heading'] or '—':9}  "
            f"{d['verdict']:10}  {rows}; {sea['t1_from']['text']['en']}"
        )
    if uncovered:
        print(f"not covered by the forecast: {len(uncovered)} departure(s) from {answer['uncovered_departures'][0]}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "departures", help="departures × seat rows from a wave forecast (GRIB2, Open-Meteo JSON, CSV)"
    )
    p.add_argument(
        "--forecast",
        required=True,
        action="append",
        help="the forecast file (format detected); repeated, or a quoted glob, for a run's GRIB2 steps",
    )
    add_hull(p)
    p.add_argument("--service-speed", type=finite("--service-speed"), required=True, help="service speed [kn]")
    p.add_argument("--seat-ss", type=float_list("--seat-ss"), required=True, help="seat-row stations, front first")
    p.add_argument(
        "--route-km", type=finite("--route-km"), default=None, help="route length [km]; default the waypoints' length"
    )
    p.add_argument("--waypoints", type=_waypoints, default=None, help="'lat,lon;lat,lon;…' from the departure port")
    p.add_argument(
        "--issued-at", type=_moment("--issued-at"), default=None, help="the forecast's issue time (JSON, CSV)"
    )
    p.add_argument(
        "--from", dest="start", type=_moment("--from"), default=None, help="first departure considered; default now"
    )
    p.add_argument(
        "--hours", type=finite("--hours"), default=planner.DEFAULT_HOURS, help="hours of departures (default 48)"
    )
    p.add_argument(
        "--timetable",
        type=lambda t: [v.strip() for v in t.split(",") if v.strip()],
        default=None,
        help="departure times HH:MM,HH:MM in --timezone; default every hour",
    )
    p.add_argument(
        "--timezone",
        default="Asia/Tokyo",
        help="the route's time zone: the timetable's, and a CSV's times without an offset",
    )
    p.add_argument("--speed", type=finite("--speed"), default=None, help="crossing speed [kn]; default service")
    p.add_argument("--min-speed", type=finite("--min-speed"), default=DEFAULT_MIN_SPEED_KN, help="minimum speed [kn]")
    p.add_argument(
        "--max-age-h", type=finite("--max-age-h"), default=DEFAULT_MAX_AGE_H, help="refuse forecasts older than this"
    )
    p.add_argument("--json", action="store_true", help="the API's departures JSON")
    p.set_defaults(func=_departures)
