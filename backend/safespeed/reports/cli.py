"""`safespeed pdf`: the one-page bridge chart PDF from the particulars on the command line."""

from __future__ import annotations

import argparse
import datetime as dt
import os
import sys
from pathlib import Path

from ..cli_args import add_hull, finite, float_list
from ..method import Hull, SeatRow, build_chart
from ..method.chart import DEFAULT_MIN_SPEED_KN
from ..method.inverse import MODES
from .texts import LANGS


def _generated_at() -> dt.datetime:
    """SOURCE_DATE_EPOCH when set (reproducible builds), else now: the CLI's data has no date of its own."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is None:
        return dt.datetime.now(dt.timezone.utc)
    try:
        return dt.datetime.fromtimestamp(int(epoch), dt.timezone.utc)
    except ValueError:
        raise SystemExit(
            f"safespeed: error: SOURCE_DATE_EPOCH={epoch!r} is invalid; allowed: integer seconds"
        ) from None


def _pdf(args: argparse.Namespace) -> int:
    from .render import render_chart_pdf, sheet_from_chart

    chart = build_chart(
        Hull(args.lpp, args.beam, args.deadrise),
        [SeatRow(ss, str(i)) for i, ss in enumerate(args.seat_ss, start=1)],
        args.service_speed,
        min_speed_kn=args.min_speed,
        mode=args.mode,
    ).as_dict()
    sheet = sheet_from_chart(chart, name=args.name, registration=args.registration, generated_at=_generated_at())
    pdf = render_chart_pdf(sheet, args.lang)
    if args.out == "-":
        sys.stdout.buffer.write(pdf)
    else:
        Path(args.out).write_bytes(pdf)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("pdf", help="the one-page bridge chart PDF (draft: not approved)")
    add_hull(p)
    p.add_argument("--service-speed", type=finite("--service-speed"), required=True, help="service speed [kn]")
    p.add_argument("--seat-ss", type=float_list("--seat-ss"), required=True, help="seat-row stations, front first")
    p.add_argument("--name", required=True, help="vessel name as printed")
    p.add_argument("--registration", default=None, help="registration number as printed")
    p.add_argument("--min-speed", type=finite("--min-speed"), default=DEFAULT_MIN_SPEED_KN, help="minimum speed [kn]")
    p.add_argument("--mode", choices=MODES, default="exact")
    p.add_argument("--lang", choices=LANGS, default="ja")
    p.add_argument("--out", required=True, help="output file; - for standard output")
    p.set_defaults(func=_pdf)
