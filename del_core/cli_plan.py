"""``del-plan``: search for a plan from an initial model file, through actions in action files,
to a goal formula (``docs/planning.md``).

Everything is loaded and validated before the search starts; the output is the plan (one
action a line) and a line of search statistics, or one JSON object with ``--json``. Exit
status 0: a plan was found; 1: none exists within ``--max-depth``, or the node or time budget
ran out first (the output says which); 2: an error (one message on standard error). Progress
goes to standard error during long searches.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, TextIO

from del_core._version import __version__
from del_core.budget import MAX_INPUT_SIZE, Budget
from del_core.cli.arguments import input_size, world_count
from del_core.cli.errors import UsageError, guarded
from del_core.cli.loading import parse_formula, shown_path
from del_core.cli.output import write_standard_output
from del_core.messages import size_text

if TYPE_CHECKING:  # the planner (and numpy with it) loads when the files are read
    from del_core.models.kripke import KripkeModel
    from del_core.planning.actions import Action
    from del_core.planning.plans import SearchStatistics
    from del_core.planning.search import SearchResult
    from del_core.syntax.formula import Formula

__all__ = ["build_parser", "main"]

PROGRAM = "del-plan"

#: Seconds of searching before progress is first shown, and between two reports.
PROGRESS_INTERVAL = 2.0

#: The names of ``del_core.planning.search.SEARCHES`` and ``del_core.planning.HEURISTICS``,
#: sorted, written out so that building the parser (and ``--help``) loads no planner and no
#: numpy; a test checks that they are the planner's.
SEARCH_NAMES = ("astar", "bfs", "greedy")
HEURISTIC_NAMES = ("goal-count", "planning-graph", "zero")


def _positive(kind: type) -> object:
    def value(text: str) -> object:
        try:
            number = kind(text.replace("_", ""))
        except ValueError:
            number = None
        if number is None or number <= 0:
            raise argparse.ArgumentTypeError(f"expected a positive number, not {text!r}")
        return number
    return value


def _depth(text: str) -> int:
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"expected a whole number of actions, not {text!r}")
    return int(text)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``del-plan`` (see docs/cli.md)."""
    parser = argparse.ArgumentParser(
        prog=PROGRAM,
        usage="%(prog)s INITIAL --actions FILE [FILE ...] --goal FORMULA [--validate PLAN] "
              "[options]\n       %(prog)s PROBLEM.txt [--validate PLAN] [options]",
        description="Search for a sequence of actions (event models) after which a goal "
                    "formula holds, from the initial model in INITIAL (JSON), or for the mA* "
                    "problem in PROBLEM.txt (its actions and goal in the file). Prints the plan, "
                    "one action a line, and the search statistics. Exit status 0: plan found; "
                    "1: no plan within the bounds; 2: error.",
        epilog="Formulas stand in single quotes in the shell: --goal 'B_a sb & !B_a sc'.",
    )
    parser.add_argument("initial", metavar="INITIAL",
                        help="initial model file (JSON), or -; or an mA* problem (.txt)")
    parser.add_argument("--actions", metavar="FILE", nargs="+", action="extend",
                        help="action files (an event model with 'agent', or {\"actions\": "
                        "{...}}); repeatable")
    parser.add_argument("--goal", metavar="FORMULA", help="the goal formula")
    parser.add_argument("--search", choices=SEARCH_NAMES, default="bfs",
                        help="bfs (shortest plans, default), astar or greedy")
    parser.add_argument("--heuristic", choices=HEURISTIC_NAMES, default="goal-count",
                        help="the estimate of astar and greedy (default goal-count)")
    parser.add_argument("--max-depth", metavar="N", type=_depth,
                        help="look for plans of at most N actions")
    parser.add_argument("--max-nodes", metavar="N", type=_positive(int),
                        help="stop after expanding N states")
    parser.add_argument("--max-seconds", metavar="S", type=_positive(float),
                        help="stop after S seconds")
    parser.add_argument("--implicit", action="store_true",
                        help="only implicitly coordinated plans: each action chosen by its "
                        "agent from what it knows")
    parser.add_argument("--validate", metavar="PLAN",
                        help="check the plan in PLAN (one action a line, as del-plan prints "
                        "plans; - reads standard input) instead of searching")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--quiet", action="store_true", help="no progress on standard error")
    parser.add_argument("--progress", action="store_true",
                        help="progress lines on standard error even when it is not a terminal")
    parser.add_argument("--max-input-size", metavar="SIZE", type=input_size,
                        default=MAX_INPUT_SIZE,
                        help=f"read no input larger than SIZE bytes (default "
                        f"{size_text(MAX_INPUT_SIZE)})")
    parser.add_argument("--max-worlds", metavar="N", type=world_count,
                        default=Budget().max_worlds,
                        help="load or build no model with more than N worlds (default "
                        f"{Budget().max_worlds:,})")
    parser.add_argument("--version", action="version", version=f"{PROGRAM} {__version__}")
    return parser


def _progress(stream: TextIO) -> Callable[[SearchStatistics], None]:
    """A progress report: one line on ``stream`` with the figures so far."""
    def report(statistics: SearchStatistics) -> None:
        print(f"{PROGRAM}: searching: {statistics}", file=stream, flush=True)
    return report


def _shows_progress(args: argparse.Namespace) -> bool:
    """Progress lines go to a terminal (or anywhere with ``--progress``), never with
    ``--quiet``: a log or a test reading standard error sees the same text on any machine."""
    if args.quiet:
        return False
    return bool(args.progress or (hasattr(sys.stderr, "isatty") and sys.stderr.isatty()))


def _load(args: argparse.Namespace
          ) -> tuple[KripkeModel, tuple[Action, ...], Formula, Budget]:
    """The initial model, every action file's actions and the goal, all validated."""
    budget = Budget(max_worlds=args.max_worlds)
    if args.initial.endswith(".txt"):
        return (*_load_mastar(args, budget), budget)
    from del_core.io.actions import load_actions
    from del_core.io.reading import load_model

    missing = [option for option, value in (("--actions", args.actions), ("--goal", args.goal))
               if value is None]
    if missing:
        raise UsageError(f"{' and '.join(missing)} needed: INITIAL is a model file (JSON); "
                         "only an mA* problem (.txt) states its own actions and goal")
    initial = load_model(args.initial, name=None if args.initial == "-" else
                         shown_path(args.initial), max_input_size=args.max_input_size,
                         budget=budget)
    actions = []
    for path in args.actions:
        actions += load_actions(path, name=shown_path(path), max_input_size=args.max_input_size)
    goal = parse_formula(args.goal, "--goal {}")
    return initial, tuple(actions), goal, budget


def _load_mastar(args: argparse.Namespace, budget: Budget
                 ) -> tuple[KripkeModel, tuple[Action, ...], Formula]:
    """The initial state, actions and goal of the mA* problem in ``args.initial``."""
    from del_core.mastar import load_problem

    given = [option for option, value in (("--actions", args.actions), ("--goal", args.goal))
             if value is not None]
    if given:
        raise UsageError(f"{given[0]} does not apply: {shown_path(args.initial)} is an mA* "
                         "problem, whose actions and goal are in the file")
    problem = load_problem(args.initial, name=shown_path(args.initial),
                           max_input_size=args.max_input_size, budget=budget)
    return problem.initial, problem.actions, problem.goal


def _report(result: SearchResult, args: argparse.Namespace) -> str:
    """The text ``del-plan`` prints for the search's result."""
    from del_core.planning.search import Status

    if args.json:
        from del_core.io.writing import json_text

        plan = result.plan
        record = {
            "status": result.status.value,
            "plan": list(plan.names) if plan is not None else None,
            "length": len(plan) if plan is not None else None,
            "search": args.search,
            "implicit": args.implicit,
            "statistics": result.statistics.to_dict(),
            "reason": str(result.exhausted) if result.exhausted is not None else None,
        }
        return json_text(record) + "\n"
    if result.status is Status.FOUND:
        lines = [*result.plan.names, f"# plan of {len(result.plan)} actions ({args.search}"
                 f"{', implicitly coordinated' if args.implicit else ''}): {result.statistics}"]
    elif result.status is Status.NO_PLAN:
        bound = f" of at most {args.max_depth} actions" if args.max_depth is not None else ""
        lines = [f"# no plan{bound} exists: {result.statistics}"]
    else:
        lines = [f"# no plan found: {result.exhausted}: {result.statistics}"]
    return "\n".join(lines) + "\n"


def _validation(args: argparse.Namespace, initial: KripkeModel, actions: tuple[Action, ...],
                goal: Formula, budget: Budget) -> int:
    """``--validate PLAN``: the verdict on the plan, printed; 0 valid, 1 invalid."""
    from del_core.io.sources import read_text
    from del_core.planning.plans import check_actions
    from del_core.planning.validation import read_plan, validate_plan

    searching = [option for option, given in (
        ("--search", args.search != "bfs"), ("--heuristic", args.heuristic != "goal-count"),
        ("--max-depth", args.max_depth is not None), ("--max-nodes", args.max_nodes is not None),
        ("--max-seconds", args.max_seconds is not None)) if given]
    if searching:
        raise UsageError(f"--validate checks a plan without searching: {searching[0]} does "
                         "not apply")
    check_actions(actions, initial.agents, args.implicit)
    shown = "<stdin>" if args.validate == "-" else shown_path(args.validate)
    text = read_text(args.validate, name=shown, limit=args.max_input_size)
    verdict = validate_plan(initial, actions, read_plan(text), goal, coordinated=args.implicit,
                            budget=budget)
    if args.json:
        from del_core.io.writing import json_text

        record = {"valid": verdict.valid, "length": verdict.length, "line": verdict.line,
                  "reason": verdict.reason, "implicit": args.implicit}
        write_standard_output(json_text(record) + "\n")
    elif verdict.valid:
        write_standard_output(f"valid: {verdict.length} actions, each applicable"
                              f"{' and known so by its agent' if args.implicit else ''}, "
                              "reach the goal\n")
    else:
        where = f"{shown}: line {verdict.line}: " if verdict.line is not None else f"{shown}: "
        write_standard_output(f"invalid: {where}{verdict.reason}\n")
    return 0 if verdict.valid else 1


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``del-plan`` with ``argv`` (default: the process arguments); returns the status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:  # argparse has printed its message
        return int(stop.code or 0) if stop.code in (0, None) else 2

    def run() -> int:
        from del_core.planning.search import SearchBudget, Status, search

        initial, actions, goal, budget = _load(args)
        if sys.stdout is None:
            raise UsageError("standard output is closed: there is nowhere to print the plan")
        if args.validate is not None:
            return _validation(args, initial, actions, goal, budget)
        limits = SearchBudget(args.max_nodes, args.max_seconds, budget)
        result = search(initial, actions, goal, search=args.search, heuristic=args.heuristic,
                        max_depth=args.max_depth, budget=limits, coordinated=args.implicit,
                        progress=_progress(sys.stderr) if _shows_progress(args) else None,
                        progress_interval=PROGRESS_INTERVAL)
        write_standard_output(_report(result, args))
        return 0 if result.status is Status.FOUND else 1

    return guarded(run, PROGRAM)
