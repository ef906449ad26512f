"""``del-check``: check formulas on a model file, after announcements and updates.

Everything is loaded, parsed, validated and evaluated before anything is printed, so an error
never leaves partial results: the output is all the answers or one message on standard error
(exit status 2). Exit status 0 means every formula holds, 1 that at least one does not.
"""

from __future__ import annotations

import argparse
import io
import os
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING, TextIO

from del_core._version import __version__
from del_core.budget import MAX_INPUT_SIZE, Budget
from del_core.errors import BudgetError, DelError, FormulaSyntaxError, InputTooLargeError
from del_core.messages import quoted, quoted_list, shortened, size_text
from del_core.syntax.formula import Formula, is_name

if TYPE_CHECKING:  # the models (and numpy with them) load when a model file is read
    from del_core.models.events import EventModel
    from del_core.models.kripke import KripkeModel

__all__ = ["main", "build_parser"]

PROGRAM = "del-check"


class UsageError(DelError):
    """A command-line argument is wrong (unknown world, malformed option value, ...)."""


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


def _input_size(text: str) -> int:
    """The value of --max-input-size: bytes, or a number with K, M, G or T (powers of 1024,
    ``KiB`` or ``KB`` written out allowed)."""
    number = text.strip().upper().removesuffix("B").removesuffix("I")
    unit = number[-1:] if number[-1:] in _SIZE_UNITS else ""
    digits = number[:len(number) - len(unit)].strip().replace("_", "")
    if not digits.isdigit() or int(digits) == 0:
        raise argparse.ArgumentTypeError(f"expected a size in bytes, such as 300M or 2G, not "
                                         f"{quoted(text)}")
    return int(digits) * _SIZE_UNITS[unit]


def _world_count(text: str) -> int:
    """The value of --max-worlds: a positive whole number (``10_000_000`` allowed)."""
    digits = text.strip().replace("_", "").replace(",", "")
    if not digits.isdigit() or int(digits) == 0:
        raise argparse.ArgumentTypeError(f"expected a positive whole number of worlds, not "
                                         f"{quoted(text)}")
    return int(digits)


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
    parser.add_argument("--max-input-size", metavar="SIZE", type=_input_size,
                        default=MAX_INPUT_SIZE,
                        help="read no input (MODEL, --update, --events, standard input) larger "
                        f"than SIZE bytes; K, M, G allowed (default {size_text(MAX_INPUT_SIZE)})")
    parser.add_argument("--max-worlds", metavar="N", type=_world_count,
                        default=Budget().max_worlds,
                        help="load or build no model with more than N worlds, 20 N relation "
                        f"entries or 100 N valuation entries (default {Budget().max_worlds:,})")
    parser.set_defaults(steps=[])
    return parser


# -- loading ----------------------------------------------------------------------------------


def _parse_formula(text: str, label: str) -> Formula:
    """The formula; a syntax error names it by ``label``, whose ``{}`` stands for the text,
    quoted shortened around the error."""
    from del_core.syntax.parser import parse

    try:
        return parse(text)
    except FormulaSyntaxError as error:
        raise UsageError(f"{label.format(quoted(text, at=error.offset))}: {error}") from None


def _split_update(text: str, label: str) -> tuple[str, str | None]:
    """FILE or FILE:EVENT; split at the last ':' only when the whole text is not a file."""
    if os.path.exists(text) or ":" not in text:
        return text, None
    path, _, event = text.rpartition(":")
    if not event:
        raise UsageError(f"{label}: event name missing after ':' (write FILE or FILE:EVENT)")
    return path, event


#: How many characters of a file name messages show (a longer text is no file name anyway).
_PATH_WIDTH = 240


def _shown_path(path: str) -> str:
    """A file name as messages show it: whole, unless it is longer than any file name."""
    return shortened(path, width=_PATH_WIDTH)


def _load_event_file(path: str, max_input_size: int) -> EventModel:
    from del_core.io import load_event_model

    return load_event_model(path, name=_shown_path(path), max_input_size=max_input_size)


@dataclass(frozen=True)
class Plan:
    """Everything the command line asks for, loaded and parsed."""

    model: KripkeModel
    event_models: Mapping[str, EventModel]
    steps: tuple[tuple[str, StepKind, object], ...]  # (label, kind, payload)
    formulas: tuple[Formula, ...]
    texts: tuple[str, ...]
    budget: Budget
    queries: tuple[object, ...] = ()  # of SMCDEL input (del_core.cli_symbolic)

    def formula_label(self, index: int) -> str:
        """How error messages name formula ``index`` (0-based): its number and its text
        (shortened when long)."""
        return f"formula {index + 1} ({quoted(self.texts[index])})"


def _load_plan(args: argparse.Namespace) -> Plan:
    from del_core.cli_symbolic import load_input

    budget = Budget(max_worlds=args.max_worlds)
    loaded = load_input(args.model, args.backend, name=None if args.model == "-" else
                        _shown_path(args.model), max_input_size=args.max_input_size,
                        budget=budget)
    event_models: dict[str, EventModel] = dict(loaded.event_models)
    for entry in args.events:
        name, separator, path = entry.partition("=")
        if not separator or not name or not path:
            raise UsageError(f"--events {quoted(entry)}: expected NAME=FILE")
        if not is_name(name):
            raise UsageError(f"--events {quoted(entry)}: invalid event model name "
                             f"{quoted(name)} (names are [A-Za-z][A-Za-z0-9_]*, not a keyword, "
                             "not beginning with a modal prefix, as in formulas [NAME:e])")
        event_model = _load_event_file(path, args.max_input_size)
        difference = event_model.agents_difference(loaded.model.agents)
        if difference:
            raise UsageError(f"--events {quoted(entry)}: {difference}")
        event_models[name] = event_model
    steps: list[tuple[str, StepKind, object]] = []
    for index, step in enumerate(args.steps, start=1):
        if step.kind is StepKind.ANNOUNCE:
            label = f"--announce {{}} (step {index})"
            steps.append((label.format(quoted(step.text)), StepKind.ANNOUNCE,
                          _parse_formula(step.text, label)))
        else:
            label = f"--update {_shown_path(step.text)} (step {index})"
            path, event = _split_update(step.text, label)
            event_model = _load_event_file(path, args.max_input_size)
            if event is not None:
                try:
                    event_model.event(event)
                except DelError as error:
                    raise UsageError(f"{label}: {error}") from None
            steps.append((label, StepKind.UPDATE, (event_model, event)))
    formulas = tuple(
        _parse_formula(text, f"formula {index} ({{}})")
        for index, text in enumerate(args.formulas, start=1)
    )
    return Plan(loaded.model, event_models, tuple(steps), formulas, tuple(args.formulas),  # type: ignore[arg-type]
                budget, loaded.queries)


# -- running ----------------------------------------------------------------------------------


def _apply_steps(plan: Plan, minimize: bool, world: str | None = None
                 ) -> tuple[KripkeModel, str | None]:
    """The model after every announcement and update, in order, and, when the world ``world``
    is in the first model but not in the final one, what made it go (for the error message)."""
    model = plan.model
    if not plan.steps:
        return model, None
    from del_core.semantics.bisimulation import contract
    from del_core.semantics.update import announce, product_update

    gone: str | None = None
    for label, kind, payload in plan.steps:
        before = model
        try:
            if kind is StepKind.ANNOUNCE:
                assert isinstance(payload, Formula)
                model = announce(model, payload, event_models=plan.event_models,
                                 budget=plan.budget)
            else:
                event_model, event = payload  # type: ignore[misc]
                model = product_update(model, event_model, event=event,
                                       event_models=plan.event_models, budget=plan.budget)
        except DelError as error:
            raise UsageError(f"{label}: {_described(error)}") from None
        after_step = model
        if minimize:
            model = contract(model)
        if gone is None and world is not None and world in before.world_names:
            gone = _how_world_went(world, label, kind, after_step, model)
    return model, gone


#: How many world names a message lists.
_NAMES_SHOWN = 3


def _how_world_went(world: str, label: str, kind: StepKind, after_step: KripkeModel,
                    model: KripkeModel) -> str | None:
    """Why ``world`` of the model before a step is not in ``model`` after it (None if it is):
    the step removed it, renamed it (a product update names its copies ``world.event``), or
    ``--minimize`` merged it with a bisimilar world."""
    if world in model.world_names:
        return None
    if world in after_step.world_names:
        return f"--minimize after {label} merged it with a bisimilar world"
    copies = [name for name in model.world_names if name.rpartition(".")[0] == world]
    if kind is StepKind.UPDATE and copies:
        shown = ", ".join(map(repr, copies[:_NAMES_SHOWN])) + (
            ", ..." if len(copies) > _NAMES_SHOWN else "")
        return f"{label} renamed it: its copies are {shown}"
    return f"{label} removed it"


@dataclass(frozen=True)
class Answer:
    """The result for one formula."""

    formula: Formula
    holds: bool
    worlds: tuple[str, ...]
    explanation: object | None


def _evaluate(model: KripkeModel, plan: Plan, args: argparse.Namespace,
              gone: str | None = None) -> list[Answer]:
    import numpy as np

    from del_core.semantics.checker import Checker

    if args.world is not None:
        if args.world not in model.world_names:
            if gone is not None:
                raise UsageError(f"--world {quoted(args.world)}: not in the final model ({gone})")
            where = "the final model" if plan.steps else "the model"
            raise UsageError(f"--world {quoted(args.world)}: no such world in {where}")
        points = np.array([model.world(args.world)])
    else:
        points = np.array(model.designated, dtype=np.int64)
        if points.size == 0:
            raise UsageError("the final model has no designated world")
    checker = Checker(model, event_models=plan.event_models, budget=plan.budget)
    answers: list[Answer] = []
    for index, formula in enumerate(plan.formulas):
        try:
            extension = checker.extension(formula)
            holds = bool(extension[points].all())
            worlds = tuple(sorted(model.world_names[w] for w in np.flatnonzero(extension)))
            explanation = None
            if args.explain and not holds:
                from del_core.semantics.explain import explain

                failing = int(points[~extension[points]][0])
                explanation = explain(model, failing, formula, event_models=plan.event_models,
                                      checker=checker)
        except DelError as error:
            raise UsageError(f"{plan.formula_label(index)}: {_described(error)}") from None
        answers.append(Answer(formula, holds, worlds, explanation))
    return answers


def _write_outputs(model: KripkeModel, event_models: Mapping[str, EventModel],
                   args: argparse.Namespace) -> None:
    """Write the saved model and the picture together or not at all: both are made in memory
    first, then written through temporary files that replace the targets only once both are
    complete and both targets were checked (regular files or new ones, not the same file
    twice), the first put back if the second still fails (``--save-model -`` writes the model
    to standard output instead).

    The saved file carries the event models formulas could name (MODEL's ``event_models`` and
    ``--events``), so it answers formulas as this command did."""
    files: list[tuple[str, bytes]] = []
    model_text = None
    if args.save_model:
        from del_core.io import dumps_model

        model_text = dumps_model(model, event_models=event_models)
        if args.save_model != "-":
            files.append((args.save_model, model_text.encode("utf-8")))
    if args.render:
        from del_core.render import picture

        files.append((args.render, picture(model, args.render)))
    if files:
        from del_core.files import write_files_atomically

        write_files_atomically(files)
    if args.save_model == "-" and model_text is not None:
        _write_standard_output(model_text)


def _write_standard_output(text: str) -> None:
    """Write ``text`` to standard output and flush it, so that a failure (a full disk, a
    closed pipe) is an error that says "standard output" while the program can still say it."""
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except OSError as error:
        if sys.stdout is sys.__stdout__:  # what is still buffered cannot fail again at exit
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            os.close(devnull)
        raise UsageError(f"cannot write to standard output: {error.strerror or error}"
                         ) from None


def _print_answers(answers: Sequence[Answer], args: argparse.Namespace, out: TextIO) -> None:
    if args.json:
        records = []
        for answer in answers:
            record: dict[str, object] = {
                "formula": str(answer.formula),
                "holds": answer.holds,
                "worlds": list(answer.worlds) if answer.worlds is not None else None,
            }
            if args.explain:
                record["explanation"] = (
                    answer.explanation.to_dict() if answer.explanation is not None else None
                )
            records.append(record)
        from del_core.io.writing import json_text

        out.write(json_text(records) + "\n")
        return
    for answer in answers:
        if args.worlds:
            out.write(f"{answer.formula}\t{' '.join(answer.worlds)}\n")
        else:
            out.write("true\n" if answer.holds else "false\n")
        if answer.explanation is not None:
            for line in str(answer.explanation).splitlines():
                out.write(f"  {line}\n")


def _unknown_atom_warnings(plan: Plan) -> list[str]:
    """One warning per formula (announced or checked) that names an atom neither the model nor
    any event model's postconditions mention: such an atom is false everywhere, and usually a
    typo (``a_0`` for ``a0``)."""
    from del_core.syntax.analysis import atom_keys

    known = set(plan.model.atoms)
    for event_model in plan.event_models.values():
        known |= event_model.changed_atoms()
    labelled: list[tuple[str, Formula]] = []
    for label, kind, payload in plan.steps:
        if kind is StepKind.UPDATE:
            known |= payload[0].changed_atoms()  # type: ignore[index]
        else:
            labelled.append((label, payload))  # type: ignore[arg-type]
    labelled += [(plan.formula_label(index), formula)
                 for index, formula in enumerate(plan.formulas)]
    warnings = []
    for label, formula in labelled:
        unknown = sorted(atom_keys(formula) - known)
        if unknown:
            named = quoted_list(unknown)
            verb = "does" if len(unknown) == 1 else "do"
            warnings.append(f"{PROGRAM}: warning: {label}: {_plural('atom', unknown)} {named} "
                            f"{verb} not occur in the model, so "
                            f"{'it is' if len(unknown) == 1 else 'they are'} false everywhere")
    return warnings


def _plural(noun: str, items: Sequence[object]) -> str:
    return noun if len(items) == 1 else noun + "s"


def _mentions_distributed_knowledge(formulas: Sequence[Formula]) -> bool:
    from del_core.syntax.formula import DistributedKnowledge

    return any(isinstance(node, DistributedKnowledge) for f in formulas for node in f.walk())


def _described(error: DelError) -> str:
    """The error's message, with the option that lifts the limit when it is one."""
    if isinstance(error, InputTooLargeError):
        return f"{error} (--max-input-size raises the limit)"
    if isinstance(error, BudgetError):
        per_world = {"relation entries": Budget.RELATION_ENTRIES_PER_WORLD,
                     "valuation entries": Budget.VALUATION_ENTRIES_PER_WORLD}.get(error.measure)
        scale = f": N worlds allow {per_world} N {error.measure}" if per_world else ""
        return f"{error} (--max-worlds N raises the budget{scale})"
    return str(error)


def _guarded(run: Callable[[], int], program: str = PROGRAM) -> int:
    """Turn every failure into a one-line message from ``program`` and exit status 2 (never a
    traceback)."""
    try:
        return run()
    except (DelError, OSError) as error:
        message = _described(error) if isinstance(error, DelError) else str(error)
        if isinstance(error, OSError) and error.filename is not None:
            message = f"{error.filename}: {error.strerror or error}"
        print(f"{program}: {message}", file=sys.stderr)
        return 2
    except RecursionError:
        print(f"{program}: the input is nested too deeply to process", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"{program}: out of memory", file=sys.stderr)
        return 2
    except Exception as error:  # a bug: still a message, never a traceback
        print(f"{program}: internal error ({type(error).__name__}: {error}); please report it "
              "with the command that caused it", file=sys.stderr)
        return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``del-check`` with ``argv`` (default: the process arguments); returns the status."""
    parser = build_parser()
    try:
        args = parser.parse_intermixed_args(argv)
    except SystemExit as stop:  # argparse has printed its message
        return int(stop.code or 0) if stop.code in (0, None) else 2
    if args.model is None:
        parser.print_usage(sys.stderr)
        print(f"{PROGRAM}: error: MODEL is required: a model file (JSON), or - for standard "
              "input", file=sys.stderr)
        return 2

    def run() -> int:
        plan = _load_plan(args)
        if sys.stdout is None and (plan.formulas or args.json or args.save_model == "-"):
            raise UsageError("standard output is closed: there is nowhere to print the answers")
        for warning in _unknown_atom_warnings(plan):
            print(warning, file=sys.stderr)
        if args.minimize and plan.steps and _mentions_distributed_knowledge(plan.formulas):
            print(f"{PROGRAM}: warning: --minimize can change the answers of D_ formulas "
                  "(distributed knowledge is not invariant under bisimulation)", file=sys.stderr)
        from del_core.models.kripke import KripkeModel

        if not isinstance(plan.model, KripkeModel):  # a structure: the symbolic backend
            from del_core.cli_symbolic import run_symbolic

            return run_symbolic(plan, args, plan.queries, sys.stdout)  # type: ignore[arg-type]
        model, gone = _apply_steps(plan, args.minimize, args.world)
        answers = _evaluate(model, plan, args, gone)
        _write_outputs(model, plan.event_models, args)
        printed = io.StringIO()
        _print_answers(answers, args, printed)
        if printed.getvalue():
            _write_standard_output(printed.getvalue())
        return 0 if all(answer.holds for answer in answers) else 1

    return _guarded(run)
