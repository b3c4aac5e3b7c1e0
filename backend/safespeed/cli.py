"""`safespeed` command line. Each domain registers its own sub-commands; bad input exits 2 with one
line naming the parameter and the allowed range, never a traceback."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from .method.errors import InvalidInput

# Each entry: a module path whose `register(subparsers)` adds sub-commands. A sub-command sets
# `func(args) -> int` with set_defaults.
COMMAND_MODULES: tuple[str, ...] = (
    "safespeed.method_cli",
    "safespeed.service_cli",
    "safespeed.reports.cli",
    "safespeed.forecasts.cli",
    "safespeed.recordings.cli",
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # argparse prints usage + message and exits 2; keep one line
        self.exit(2, f"safespeed: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    import importlib

    parser = _Parser(prog="safespeed", description=__doc__)
    subparsers = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for module in COMMAND_MODULES:
        importlib.import_module(module).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except InvalidInput as exc:
        print(f"safespeed: error: {exc.parameter}={exc.value!r} is invalid; allowed: {exc.allowed}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
