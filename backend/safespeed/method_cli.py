"""Engine sub-commands: accel, chart, limit-wave, impact, briefing. Other tools call these: keep them stable."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from .cli_args import add_hull, finite, float_list, hull_of
from .method import Criterion, SeatRow, build_chart, limit_wave_table, vertical_acceleration
from .method.briefing import build_briefing
from .method.chart import (
    DEFAULT_BANDS_M,
    DEFAULT_MIN_SPEED_KN,
    DEFAULT_YELLOW_RULE,
    YELLOW_RULES,
    Chart,
    shown_speed_kn,
)
from .method.constants import G_MPS2, KN_TO_MPS
from .method.errors import InvalidInput
from .method.impact import seat_impact
from .method.inverse import MODES, Mode


def _print_json(obj: Any) -> None:
    print(json.dumps(obj, ensure_ascii=False))


def _stats(stats) -> dict:
    return {
        "mean_g": float(stats.mean_g),
        "significant_g": float(stats.significant_g),
        "max_1000_g": float(stats.max_1000_g),
    }


def _accel(args: argparse.Namespace) -> int:
    result = vertical_acceleration(
        hull_of(args), args.ss, args.speed, args.hs, args.t1, mitigation=not args.no_mitigation
    )
    out: dict[str, Any] = {
        "down": _stats(result.down),
        "up": _stats(result.up),
        "froude": float(result.froude),
        "flags": result.flags(),
    }
    if args.json:
        _print_json(out)
    else:
        print(f"Fn {out['froude']:.4f}  (impact mitigation {'off' if args.no_mitigation else 'on'})")
        for direction in ("down", "up"):
            s = out[direction]
            print(
                f"{direction:>4}: mean {s['mean_g']:.4f} G  significant {s['significant_g']:.4f} G  "
                f"1/1000 max {s['max_1000_g']:.4f} G"
            )
        if out["flags"]:
            print("outside the envelope: " + ", ".join(out["flags"]))
    return 0


def _cell_text(cell: dict, min_speed_kn: float) -> str:
    mark = "*" if cell["flags"] else ""
    if cell["status"] == "service":
        return "service" + mark
    if cell["status"] == "below_min":
        return f"<={min_speed_kn:g}kn" + mark
    return f"{cell['speed_kn']:.1f}" + mark


def format_chart_table(chart: dict) -> str:
    """The published chart's layout: one line per seat row, one column per band."""
    bands = chart["bands_m"]
    header = ["row", "ss"] + [f"H<={b:g}m" for b in bands] + [f"H>{bands[-1]:g}m"]
    lines = []
    over = "suspend" if chart["over_top_band"]["advice"] == "suspend" else f"<={chart['min_speed_kn']:g}kn"
    for i, row in enumerate(chart["rows"], start=1):
        label = row["label"] or str(i)
        lines.append(
            [label, f"{row['ss']:.1f}"] + [_cell_text(c, chart["min_speed_kn"]) for c in row["cells"]] + [over]
        )
    widths = [max(len(r[j]) for r in [header] + lines) for j in range(len(header))]
    fmt = lambda r: "  ".join(v.rjust(w) for v, w in zip(r, widths))  # noqa: E731
    crit = chart["criterion"]
    title = (
        f"Limit speed [kn] where the {crit['kind']} 1/1000 maximum reaches {crit['threshold_g']:g} G "
        f"(mode {chart['mode']}, impact mitigation {'on' if chart['mitigation'] else 'off'}, "
        f"service {chart['service_speed_kn']:g} kn)"
    )
    out = [title, fmt(header)] + [fmt(r) for r in lines]
    if chart["flags"]:
        out.append("* outside the method's envelope: " + ", ".join(chart["flags"]))
    return "\n".join(out)


def _chart(args: argparse.Namespace) -> int:
    criterion = Criterion(args.criterion, args.threshold, args.lcg_ss)
    chart: Chart = build_chart(
        hull_of(args),
        [SeatRow(ss, str(i)) for i, ss in enumerate(args.seat_ss, start=1)],
        args.service_speed,
        min_speed_kn=args.min_speed,
        bands_m=args.bands,
        mode=args.mode,
        criterion=criterion,
        mitigation=not args.no_mitigation,
    )
    data = chart.as_dict()
    if args.json:
        _print_json(data)
    else:
        print(format_chart_table(data))
    return 0


def _limit_wave(args: argparse.Namespace) -> int:
    table = limit_wave_table(hull_of(args), args.ss, args.speeds, mode=args.mode, mitigation=not args.no_mitigation)
    data = table.as_dict()
    if args.json:
        _print_json(data)
    else:
        print("H1/3 [m] at which the downward 1/1000 maximum reaches 1 G")
        print("speed  " + "  ".join(f"ss {s:>4g}" for s in data["ss"]))
        for speed, row, flags in zip(data["speeds_kn"], data["limit_hs_m"], data["flags"]):
            cells = ["   -  " if h is None else f"{h:5.2f}{'*' if f else ' '}" for h, f in zip(row, flags)]
            print(f"{speed:4g}kn " + "  ".join(c.rjust(7) for c in cells))
    return 0


def _impact(args: argparse.Namespace) -> int:
    try:
        result = seat_impact(args.accel_g, args.wave_period, args.speed, args.heading)
    except InvalidInput as exc:
        if exc.parameter != "encounter_frequency_rad_s":
            raise
        # Following seas the vessel outruns: no encounter frequency, so no lift-off model. Name the heading
        # and the headings at which the waves do meet the vessel: cos χ < g/(ωU).
        omega = 2.0 * math.pi / args.wave_period
        bound = math.degrees(math.acos(min(1.0, G_MPS2 / (omega * args.speed * KN_TO_MPS))))
        raise InvalidInput(
            "--heading",
            args.heading,
            f"headings the waves meet the vessel from at --speed {args.speed:g} kn and --wave-period "
            f"{args.wave_period:g} s: more than {bound:.1f} and less than {360.0 - bound:.1f} degrees (180 = head seas)",
        ) from None
    data = {k: v for k, v in result.as_dict().items() if k != "risk"}
    if args.json:
        _print_json(data)
    elif not result.lift_off:
        print("no lift-off: the seat's downward acceleration stays below 1 G")
    elif not result.in_model_range:
        print("lift-off beyond the seat-impact model's range (impact_model_range): danger, no impact velocity")
    else:
        print(
            f"lift-off; seat impact {result.impact_velocity_mps:.2f} m/s, largest separation "
            f"{result.max_separation_m:.2f} m ({result.risk})"
        )
    return 0


# Engine parameter → the briefing command's option, so that an error names what the user typed.
BRIEFING_OPTIONS = {
    "lpp_m": "--lpp",
    "beam_m": "--beam",
    "deadrise_deg": "--deadrise",
    "lpp_over_b": "--lpp/--beam",
    "service_speed_kn": "--service-speed",
    "seat_ss": "--seat-ss",
    "seat_rows": "--seat-ss",
    "hs_m": "--hs",
    "t1_s": "--t1",
    "crossing_speed_kn": "--speed",
    "route_length_km": "--route-km",
    "min_speed_kn": "--min-speed",
    "mode": "--mode",
}


def _briefing_row_text(row: dict, answer: dict) -> str:
    if row["status"] == "suspend":
        return "SUSPEND"
    if row["status"] == "service":
        return f"service {answer['service_speed_kn']:g}"
    text = f"{row['max_speed_kn']:.1f}"
    return text + (f" (<{answer['min_speed_kn']:g} min)" if row["status"] == "below_min" else "")


def format_briefing(answer: dict, mode: Mode) -> str:
    """The briefing as text: the verdict, what bounds it, a line per seat row, the options."""
    en = answer["messages"]["en"]
    sea = answer["sea"]
    lines = [
        f"H1/3 {sea['hs_m']:g} m, T1 {sea['t1_s']:.2f} s{' (tied sea)' if sea['tied'] else ''}, "
        f"crossing speed {answer['crossing_speed_kn']:g} kn",
        en["verdict"],
        *en["bounding_chart"],
    ]
    table = [["row", "ss", "today", "chart cell", "max speed [kn]", "at crossing"]]
    for row in answer["rows"]:
        cell = row["chart_cell"]
        table.append(
            [
                row["label"],
                f"{row['ss']:.1f}",
                "service"
                if row["computed_speed_kn"] is None
                else f"{shown_speed_kn(row['computed_speed_kn'], mode):.1f}",
                "over top band"
                if cell is None
                else (cell["status"] if cell["speed_kn"] is None else f"{cell['speed_kn']:.1f} {cell['status']}"),
                _briefing_row_text(row, answer) + ("*" if row["flags"] else ""),
                "CLOSE" if row["close_at_crossing"] else "open",
            ]
        )
    widths = [max(len(r[j]) for r in table) for j in range(len(table[0]))]
    lines += ["  ".join(v.rjust(w) for v, w in zip(r, widths)) for r in table]
    for option in answer["options"]:
        closed = ", ".join(option["closed_rows"]) or "none"
        passage = (
            ""
            if option["passage_min"] is None
            else (f", passage {option['passage_min']:.0f} min (+{option['delay_min']:.0f} min)")
        )
        other = ""
        if option["opens_yellow_rows"]:
            other = " or less, yellow rows open" + (" (the other rule)" if answer["yellow_rule"] == "close" else "")
        lines.append(f"option: close rows {closed}; sail at {option['speed_kn']:.1f} kn{other}{passage}")
    if answer["flags"]:
        lines.append("* outside the method's envelope: " + ", ".join(answer["flags"]))
    return "\n".join(lines)


def _briefing(args: argparse.Namespace) -> int:
    from .reports.briefing import briefing_answer  # WeasyPrint loads with it: only for this command

    seats = [SeatRow(ss, str(i)) for i, ss in enumerate(args.seat_ss, start=1)]
    try:
        # No stored, approved chart here: the ceiling is the chart of these same inputs (the answer
        # says so: bounding_chart.source "computed", approval_number null).
        result = build_briefing(
            hull_of(args),
            seats,
            args.service_speed,
            args.hs,
            t1_s=args.t1,
            crossing_speed_kn=args.speed,
            route_length_km=args.route_km,
            min_speed_kn=args.min_speed,
            mode=args.mode,
            yellow_rule=args.yellow_rule,
        ).as_dict()
    except InvalidInput as exc:
        raise InvalidInput(BRIEFING_OPTIONS.get(exc.parameter, exc.parameter), exc.value, exc.allowed) from None
    answer = briefing_answer(result, service_speed_kn=args.service_speed, min_speed_kn=args.min_speed)
    if args.json:
        _print_json(answer)
    else:
        print(format_briefing(answer, args.mode))
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("accel", help="vertical acceleration at a station (forward method 1)")
    add_hull(p)
    p.add_argument("--ss", type=finite("--ss"), required=True, help="station, 0 = AP, 10 = FP")
    p.add_argument("--speed", type=finite("--speed"), required=True, help="speed [kn]")
    p.add_argument("--hs", type=finite("--hs"), required=True, help="significant wave height H1/3 [m]")
    p.add_argument("--t1", type=finite("--t1"), default=None, help="mean wave period [s]; default tied sea 3.86·√H")
    p.add_argument("--no-mitigation", action="store_true", help="without the 0.9 impact mitigation")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_accel)

    p = subparsers.add_parser("chart", help="the bridge chart: limit speed per seat row and wave band")
    add_hull(p)
    p.add_argument("--service-speed", type=finite("--service-speed"), required=True, help="service speed [kn]")
    p.add_argument("--seat-ss", type=float_list("--seat-ss"), required=True, help="seat-row stations, front first")
    p.add_argument("--bands", type=float_list("--bands"), default=list(DEFAULT_BANDS_M), help="band upper edges [m]")
    p.add_argument("--min-speed", type=finite("--min-speed"), default=DEFAULT_MIN_SPEED_KN, help="minimum speed [kn]")
    p.add_argument("--mode", choices=MODES, default="exact")
    p.add_argument("--criterion", choices=("downward", "upward", "hsc"), default="downward")
    p.add_argument("--threshold", type=finite("--threshold"), default=None, help="criterion threshold [G]")
    p.add_argument("--lcg-ss", type=finite("--lcg-ss"), default=None, help="LCG station (HSC criterion)")
    p.add_argument("--no-mitigation", action="store_true")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_chart)

    p = subparsers.add_parser("limit-wave", help="wave height at which −1 G occurs per station and speed")
    add_hull(p)
    p.add_argument("--ss", type=float_list("--ss"), default=[8.0, 7.0, 6.0, 5.0])
    p.add_argument("--speeds", type=float_list("--speeds"), default=[10.0, 15.0, 20.0, 25.0])
    p.add_argument("--mode", choices=MODES, default="exact")
    p.add_argument("--no-mitigation", action="store_true")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_limit_wave)

    p = subparsers.add_parser("briefing", help="the morning briefing for today's sea, bounded by the chart")
    add_hull(p)
    p.add_argument("--service-speed", type=finite("--service-speed"), required=True, help="service speed [kn]")
    p.add_argument("--seat-ss", type=float_list("--seat-ss"), required=True, help="seat-row stations, front first")
    p.add_argument("--hs", type=finite("--hs"), required=True, help="forecast H1/3 [m]")
    p.add_argument("--t1", type=finite("--t1"), default=None, help="forecast mean period [s]; default tied sea")
    p.add_argument("--speed", type=finite("--speed"), default=None, help="crossing speed [kn]; default service")
    p.add_argument("--route-km", type=finite("--route-km"), default=None, help="route length [km] (passage times)")
    p.add_argument("--min-speed", type=finite("--min-speed"), default=DEFAULT_MIN_SPEED_KN, help="minimum speed [kn]")
    p.add_argument("--mode", choices=MODES, default="exact")
    p.add_argument(
        "--yellow-rule",
        choices=YELLOW_RULES,
        default=DEFAULT_YELLOW_RULE,
        help="a yellow row: close (closed) or min_speed (sailed at the minimum speed or less)",
    )
    p.add_argument("--json", action="store_true", help="the API's briefing JSON")
    p.set_defaults(func=_briefing)

    p = subparsers.add_parser("impact", help="seat lift-off and impact velocity (regular head waves)")
    p.add_argument("--accel-g", type=finite("--accel-g"), required=True, help="downward acceleration amplitude [G]")
    p.add_argument("--wave-period", type=finite("--wave-period"), required=True, help="wave period [s]")
    p.add_argument("--speed", type=finite("--speed"), required=True, help="speed [kn]")
    p.add_argument("--heading", type=finite("--heading"), default=180.0, help="wave heading [deg], 180 = head seas")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_impact)
