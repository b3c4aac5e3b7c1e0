"""`safespeed recording analyse FILE …`: the analysis the upload runs, on a file at hand, printed as
text or as the same results JSON the API keeps (GET /api/v1/vessels/{id}/recordings/{id} → results)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..analysis import MAX_FILE_BYTES, Conditions, RecordingError, too_large
from ..cli_args import add_hull, finite
from ..method import Hull

WHY_NO_PREDICTION = {
    "no_hull": "no hull particulars",
    "no_speed": "no speed: none in the file and none given",
    "no_hs": "no observed H1/3 given",
    "too_few_encounters": "fewer than two encounters",
}
TIME_BASES = {
    "experiment_time_s": "phyphox experiment time [s]",
    "time_of_day": "time of day (HH:MM:SS:mmm)",
    "date_time": "date and time (YYYY-MM-DD HH:MM:SS.ffff)",
    "epoch_ns": "Sensor Logger UNIX time [ns]",
    "elapsed_ms": "time since the start [ms]",
    "seconds": "seconds",
}


def _g(value) -> str:
    return "—" if value is None else f"{value:.2f}"


def format_results(results: dict) -> str:
    rec = results["recording"]
    lines = [
        f"{rec['format']}: {rec['samples']} samples at {rec['sample_rate_hz']:g} Hz over {rec['duration_s']:.0f} s "
        f"({rec['accel_unit']}, {rec['axes']}, time base: {TIME_BASES[rec['time_base']]}); gravity moved up to "
        f"{results['orientation_change_deg']:.1f}°; {results['encounters']} encounters, {results['slams_total']} slams",
    ]
    repairs = rec["repairs"]
    if repairs["duplicate_times_removed"] or repairs["gaps_filled"] or repairs["gaps_split"]:
        lines.append(
            f"repaired: {repairs['duplicate_times_removed']} repeated time stamps left out, {repairs['gaps_filled']} "
            f"holes interpolated (longest {_g(repairs['longest_gap_filled_s'])} s), "
            + (
                ", ".join(f"gap of {g['gap_s']:g} s after {g['after_s']:g} s" for g in repairs["gaps_split"])
                or "no long gap"
            )
            + "".join(f"; {a:.0f}–{b:.0f} s under 60 s, not analysed" for a, b in repairs["left_out_s"])
        )
    for leg in results["legs"]:
        down, beyond = leg["down"], leg["beyond_1g"]
        speed = "speed unknown" if leg["speed_kn"] is None else f"{leg['speed_kn']:.1f} kn ({leg['speed_source']})"
        interval = down["max_1000_interval_g"]
        lines.append(
            f"leg {leg['index'] + 1}: {leg['start_s']:.0f}–{leg['end_s']:.0f} s, {speed}, {leg['encounters']} encounters, "
            f"period {_g(leg['encounter_period_s'])} s"
        )
        lines.append(
            f"  down: mean {_g(down['mean_g'])}  significant {_g(down['significant_g'])}  1/10 {_g(down['tenth_g'])}  "
            f"max {_g(down['max_g'])}  1/1000 {_g(down['max_1000_g'])} G"
            + ("" if interval is None else f" (95 % {interval[0]:.2f}–{interval[1]:.2f})")
        )
        lines.append(f"  up:   significant {_g(leg['up']['significant_g'])}  max {_g(leg['up']['max_g'])} G")
        impact, slams = leg["seat_impact"], leg["slams"]
        lines.append(
            f"  beyond 1 G: {beyond['count']} ({beyond['per_minute']:.2f}/min); seat impacts: "
            f"{impact['lift_offs']} lift-offs, {impact['dangerous']} dangerous, max "
            f"{_g(impact['max_impact_velocity_mps'])} m/s"
            + (
                f", {impact['beyond_model_range']} beyond the impact model's range (dangerous, no velocity)"
                if impact["beyond_model_range"]
                else ""
            )
        )
        lines.append(
            f"  slams: {slams['count']} ({slams['per_minute']:.2f}/min), highest {_g(slams['max_peak_g'])} G, "
            f"mean {_g(slams['mean_peak_g'])} G"
        )
        prediction = leg["prediction"]
        if prediction is None:
            lines.append(f"  prediction: none ({WHY_NO_PREDICTION[leg['prediction_missing']]})")
        else:
            ratio = prediction["measured_over_predicted"]
            flags = f" [outside the envelope: {', '.join(prediction['flags'])}]" if prediction["flags"] else ""
            lines.append(
                f"  predicted down: significant {_g(prediction['down']['significant_g'])}  1/1000 "
                f"{_g(prediction['down']['max_1000_g'])} G; measured/predicted 1/1000 "
                + (
                    "—"
                    if ratio is None
                    else f"{ratio['max_1000']:.2f} ({ratio['max_1000_interval'][0]:.2f}–"
                    f"{ratio['max_1000_interval'][1]:.2f})"
                )
                + flags
            )
        for warning in leg["warnings"]:
            lines.append(f"  warning: {warning}")
        if leg["verdict"]:
            lines.append(f"  {leg['verdict']}")
    lines.extend(f"note: {note}" for note in results["notes"])
    return "\n".join(lines)


def _analyse(args: argparse.Namespace) -> int:
    from ..analysis.analyse import analyse_file  # scipy's modules: only for this command

    path = Path(args.file)
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise too_large(path.stat().st_size)
        data = path.read_bytes()
    except OSError as exc:
        print(f"safespeed: error: {args.file}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except RecordingError as exc:
        print(f"safespeed: error: {args.file}: {exc}", file=sys.stderr)
        return 2
    conditions = Conditions(
        Hull(args.lpp, args.beam, args.deadrise), args.ss, args.speed, args.hs, args.t1, args.heading
    )
    try:
        results = analyse_file(data, path.name, conditions)
    except RecordingError as exc:
        print(f"safespeed: error: {args.file}: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(results, ensure_ascii=False) if args.json else format_results(results))
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    group = subparsers.add_parser("recording", help="recordings of crossings as evidence")
    commands = group.add_subparsers(dest="recording_command", required=True, parser_class=type(group))
    p = commands.add_parser("analyse", help="analyse a phyphox / Physics Toolbox / generic CSV recording")
    p.add_argument("file", help="the recording (CSV or phyphox zip)")
    add_hull(p)
    p.add_argument("--ss", type=finite("--ss"), required=True, help="station of the seat, 0 = AP, 10 = FP")
    p.add_argument("--speed", type=finite("--speed"), default=None, help="speed [kn] if the file has no speed data")
    p.add_argument("--hs", type=finite("--hs"), default=None, help="observed H1/3 [m] (for the prediction)")
    p.add_argument("--t1", type=finite("--t1"), default=None, help="observed mean wave period [s]; default tied sea")
    p.add_argument("--heading", type=finite("--heading"), default=None, help="wave heading [deg], 180 = head seas")
    p.add_argument("--json", action="store_true", help="the results JSON, as the API keeps them")
    p.set_defaults(func=_analyse)
