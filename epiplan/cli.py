"""The ``epiplan`` command line: simulate missions, run sweeps, show a demo."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from epiplan import __version__

__all__ = ["main", "build_parser"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``epiplan`` (its sub-commands arrive with the planner)."""
    parser = argparse.ArgumentParser(
        prog="epiplan",
        description="Epistemic multi-robot planning: simulate missions and compare methods.",
    )
    parser.add_argument("--version", action="version", version=f"epiplan {__version__}")
    parser.add_subparsers(dest="command", metavar="COMMAND")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    return 0
