"""The arguments of ``del-check``: the parser, the steps in command-line order, and the
value types of the limits (shared with ``del-plan``)."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from enum import Enum

from del_core._version import __version__
from del_core.budget import MAX_INPUT_SIZE, MAX_VOCABULARY, Budget
from del_core.messages import quoted, size_text

__all__ = ["PROGRAM", "Step", "StepKind", "build_parser", "input_size", "world_count"]

PROGRAM = "del-check"


class StepKind(Enum):
    """What a step of the command line does to the model."""

    ANNOUNCE = "announce"
    UPDATE = "update"


@dataclass(frozen=True)
class Step:
    """One announcement or update, in command-line order."""

    kind: StepKind
    text: str


class _OrderedStep(argparse.Action):
    """Append (kind, value) to one shared list, keeping the command line's order."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> None:
        steps = list(getattr(namespace, "steps", None) or [])
        steps.append(Step(self.const, str(values)))
        namespace.steps = steps


_SIZE_UNITS = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


def input_size(text: str) -> int:
    """The value of --max-input-size: bytes, or a number with K, M, G or T (powers of 1024,
    ``KiB`` or ``KB`` written out allowed), so a limit reads as people write sizes."""
    number = text.strip().upper().removesuffix("B").removesuffix("I")
    unit = number[-1:] if number[-1:] in _SIZE_UNITS else ""
    digits = number[:len(number) - len(unit)].strip().replace("_", "")
    if not digits.isdigit() or int(digits) == 0:
        raise argparse.ArgumentTypeError(f"expected a size in bytes, such as 300M or 2G, not "
                                         f"{quoted(text)}")
    return int(digits) * _SIZE_UNITS[unit]


def _positive(text: str, what: str) -> int:
    """A positive whole number of ``what`` (``10_000_000`` and ``10,000,000`` allowed)."""
    digits = text.strip().replace("_", "").replace(",", "")
    if not digits.isdigit() or int(digits) == 0:
        raise argparse.ArgumentTypeError(f"expected a positive whole number of {what}, not "
                                         f"{quoted(text)}")
    return int(digits)


def world_count(text: str) -> int:
    """The value of --max-worlds: a positive whole number (``10_000_000`` allowed), so large
    budgets can be written readably."""
    return _positive(text, "worlds")


def atom_count(text: str) -> int:
    """The value of --max-vocabulary: a positive whole number of atoms."""
    return _positive(text, "atoms")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``del-check`` (see docs/cli.md)."""
    parser = argparse.ArgumentParser(
        prog=PROGRAM,
        usage="%(prog)s MODEL [FORMULA ...] [options]",
        description="Evaluate epistemic formulas on a Kripke model file (JSON). Prints one "
                    "line per formula: true or false. Exit status 0: all hold; 1: some do not; "
                    "2: error.",
        epilog="Formulas stand in single quotes in the shell: del-check muddy3.json 'K_c0 m0'.",
    )
    # Optional for argparse, required by main(): argparse would otherwise also call the
    # optional FORMULA list "required" in its message.
    parser.add_argument("model", metavar="MODEL", nargs="?",
                        help="model file (JSON), or - for stdin")
    parser.add_argument("formulas", metavar="FORMULA", nargs="*", help="formulas to check")
    parser.add_argument("--world", metavar="W", help="evaluate at world W instead of the "
                        "designated worlds")
    parser.add_argument("--worlds", action="store_true", help="print, per formula, every "
                        "world where it holds")
    parser.add_argument("--announce", metavar="F", action=_OrderedStep, const=StepKind.ANNOUNCE,
                        dest="steps", help="publicly announce F before checking (repeatable)")
    parser.add_argument("--update", metavar="FILE[:EVENT]", action=_OrderedStep,
                        const=StepKind.UPDATE, dest="steps",
                        help="product-update with the event model in FILE (repeatable)")
    parser.add_argument("--events", metavar="NAME=FILE", action="append", default=[],
                        help="make an event model available to formulas as [NAME:e]")
    parser.add_argument("--minimize", action="store_true", help="replace the model by its "
                        "bisimulation contraction after each announcement or update")
    parser.add_argument("--json", action="store_true", help="print one JSON array")
    parser.add_argument("--explain", action="store_true", help="print a witness for each "
                        "false formula")
    parser.add_argument("--version", action="version", version=f"{PROGRAM} {__version__}")
    parser.add_argument("--save-model", metavar="OUT.json", help="write the final model")
    parser.add_argument("--render", metavar="OUT", help="draw the final model (.dot, .svg, "
                        ".png)")
    parser.add_argument("--backend", choices=("explicit", "symbolic", "auto"), default="auto",
                        help="world by world, or a knowledge structure on BDDs (auto: the "
                        "file's own form)")
    parser.add_argument("--max-input-size", metavar="SIZE", type=input_size,
                        default=MAX_INPUT_SIZE,
                        help="read no input (MODEL, --update, --events, standard input) larger "
                        f"than SIZE bytes; K, M, G allowed (default {size_text(MAX_INPUT_SIZE)})")
    parser.add_argument("--max-worlds", metavar="N", type=world_count,
                        default=Budget().max_worlds,
                        help="load or build no model with more than N worlds, 20 N relation "
                        f"entries or 100 N valuation entries (default {Budget().max_worlds:,})")
    parser.add_argument("--max-vocabulary", metavar="N", type=atom_count,
                        default=MAX_VOCABULARY,
                        help="read no structure file or SMCDEL input of more than N atoms "
                        f"(default {MAX_VOCABULARY:,}; each atom is two BDD variables)")
    parser.set_defaults(steps=[])
    return parser
