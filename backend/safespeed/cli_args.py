"""Argument types and hull options shared by the command-line modules (method_cli and each domain's cli)."""

from __future__ import annotations

import argparse
import math

from .method import Hull


def float_list(parameter: str):
    def parse(text: str) -> list[float]:
        try:
            values = [float(v) for v in text.split(",") if v.strip()]
        except ValueError:
            raise argparse.ArgumentTypeError(f"{parameter}: comma-separated numbers expected, got {text!r}") from None
        if not values:
            raise argparse.ArgumentTypeError(f"{parameter}: at least one number expected")
        return values

    return parse


def finite(parameter: str):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{parameter}: a number expected, got {text!r}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{parameter}: a finite number expected, got {text!r}")
        return value

    return parse


def add_hull(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--lpp", type=finite("--lpp"), required=True, help="length between perpendiculars [m]")
    parser.add_argument("--beam", type=finite("--beam"), required=True, help="breadth B [m]")
    parser.add_argument("--deadrise", type=finite("--deadrise"), required=True, help="midship deadrise β [deg]")


def hull_of(args: argparse.Namespace) -> Hull:
    return Hull(args.lpp, args.beam, args.deadrise)
