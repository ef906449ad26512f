"""``main`` of ``del-check``: parse the arguments, load the plan, warn, then answer on the
backend the model's form asks for."""

from __future__ import annotations

import io
import sys
from collections.abc import Sequence

from del_core.cli.arguments import PROGRAM, build_parser
from del_core.cli.diagnostics import mentions_distributed_knowledge, unknown_atom_warnings
from del_core.cli.errors import UsageError, guarded
from del_core.cli.loading import is_structure, load_plan
from del_core.cli.output import write_standard_output

__all__ = ["main"]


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
        plan = load_plan(args)
        if not (plan.formulas or plan.queries or args.save_model or args.render or args.json):
            print(f"{PROGRAM}: the model is valid; no formula to check (give FORMULA arguments, "
                  "or --save-model or --render to write the model)", file=sys.stderr)
        if sys.stdout is None and (plan.formulas or args.json or args.save_model == "-"):
            raise UsageError("standard output is closed: there is nowhere to print the answers")
        for warning in unknown_atom_warnings(plan):
            print(warning, file=sys.stderr)
        if args.minimize and plan.steps and mentions_distributed_knowledge(plan.formulas):
            print(f"{PROGRAM}: warning: --minimize can change the answers of D_ formulas "
                  "(distributed knowledge is not invariant under bisimulation)", file=sys.stderr)
        if is_structure(plan.model):  # the symbolic backend
            from del_core.cli.symbolic import run_symbolic

            return run_symbolic(plan, args, sys.stdout)
        from del_core.cli.explicit import run_explicit

        printed = io.StringIO()
        status = run_explicit(plan, args, printed)
        if printed.getvalue():
            write_standard_output(printed.getvalue())
        return status

    return guarded(run, PROGRAM)
