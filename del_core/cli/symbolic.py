"""``del-check`` on knowledge structures: the answers of the symbolic checker.

On a structure, ``--save-model`` writes a structure file (any size), and ``--worlds``,
``--explain``, ``--render`` and ``--minimize`` need the worlds listed: they work up to
:data:`LISTING_LIMIT` worlds and are refused, naming the size, above it (``--json`` then gives
``"worlds": null``). The queries of SMCDEL input are
answered first, one line each, then the formulas of the command line.
"""

from __future__ import annotations

import argparse
import io
import json
from dataclasses import replace
from typing import TYPE_CHECKING, TextIO

from del_core.cli.errors import UsageError
from del_core.cli.explicit import run_explicit
from del_core.cli.output import Answer, print_answers, write_outputs
from del_core.cli.steps import apply_steps
from del_core.errors import DelError

if TYPE_CHECKING:
    from del_core.cli.loading import Plan
    from del_core.io.smcdel import Query
    from del_core.models.kripke import KripkeModel
    from del_core.symbolic.structures import Structure

__all__ = ["LISTING_LIMIT", "run_symbolic"]

LISTING_LIMIT = 100_000
"""The most worlds a structure may have for the options that list or draw its worlds."""


def _listable(structure: Structure, option: str) -> KripkeModel:
    """The explicit model of a structure small enough to list; else an error naming the size."""
    from del_core.budget import ModelTooLargeError
    from del_core.symbolic.translation import to_explicit

    try:
        return to_explicit(structure, max_worlds=LISTING_LIMIT)
    except ModelTooLargeError:
        raise UsageError(f"{option} needs the worlds listed, and the structure has "
                           f"{structure.n_worlds:,} worlds (more than {LISTING_LIMIT:,}): "
                           "leave the option out, or check formulas only") from None


def _query_lines(structure: Structure, plan: Plan, queries: tuple[Query, ...]
                 ) -> tuple[list[str], list[dict[str, object]], bool]:
    """The answer of each SMCDEL query: true/false, or the worlds of ``WHERE?``."""
    from del_core.symbolic.checker import SymbolicChecker

    checker = SymbolicChecker(structure, plan.event_models)
    lines: list[str] = []
    records: list[dict[str, object]] = []
    every = True
    for query in queries:
        where = f"query on line {query.line} ({query.kind})"
        try:
            if query.kind == "WHERE?":
                if structure.n_worlds > LISTING_LIMIT:
                    raise UsageError(f"{where}: WHERE? lists worlds, and the structure has "
                                       f"{structure.n_worlds:,} (more than {LISTING_LIMIT:,})")
                worlds = checker.worlds_where(query.formula)
                lines.append(f"{query.formula}\t{' '.join(worlds)}")
                records.append({"query": query.kind, "formula": str(query.formula),
                                "worlds": list(worlds)})
                continue
            holds = (checker.holds_at(query.state, query.formula) if query.kind == "TRUE?"
                     else checker.valid(query.formula))
        except UsageError:
            raise
        except DelError as error:
            raise UsageError(f"{where}: {error}") from None
        every &= holds
        lines.append("true" if holds else "false")
        record: dict[str, object] = {"query": query.kind, "formula": str(query.formula),
                                     "holds": holds}
        if query.state is not None:
            record["state"] = list(query.state)
        records.append(record)
    return lines, records, every


def run_symbolic(plan: Plan, args: argparse.Namespace, out: TextIO) -> int:
    """Everything ``del-check`` does on a structure, the queries of SMCDEL input answered
    first; the answers are printed on ``out``. Returns the exit status."""
    queries = plan.queries
    from del_core.symbolic.checker import SymbolicChecker
    from del_core.symbolic.manager import manager, state_cube

    if args.minimize:  # contraction is explicit: list the worlds from the start
        if queries:
            raise UsageError("--minimize: SMCDEL queries are answered on structures only")
        return run_explicit(replace(plan, model=_listable(plan.model, "--minimize")), args, out)
    structure, _ = apply_steps(plan)
    listing = [option for option, wanted in (("--worlds", args.worlds),
                                             ("--explain", args.explain),
                                             ("--render", args.render)) if wanted]
    explicit_model = _listable(structure, listing[0]) if listing else None
    bdd = manager()
    if args.world is not None:
        try:
            points = state_cube(structure.state_of(args.world))
        except DelError as error:
            raise UsageError(f"--world {args.world!r}: {error}") from None
    else:
        points = structure.designated
        if points == bdd.false and plan.formulas:
            raise UsageError("the final model has no designated world")
    query_lines, query_records, every = _query_lines(structure, plan, queries)
    checker = SymbolicChecker(structure, plan.event_models)
    answers = []
    small = structure.n_worlds <= LISTING_LIMIT
    for index, formula in enumerate(plan.formulas):
        try:
            extension = checker.extension(formula)
            holds = (points & ~extension) == bdd.false
            worlds = checker.worlds_where(formula) if small else None
            explanation = None
            if args.explain and not holds:
                from del_core.semantics.explain import explain

                assert explicit_model is not None
                failing = next(structure.states(points & ~extension))
                explanation = explain(explicit_model, structure.world_name(failing), formula,
                                      event_models=plan.event_models)
        except DelError as error:
            raise UsageError(f"{plan.formula_label(index)}: {error}") from None
        answers.append(Answer(formula, holds, worlds, explanation))  # type: ignore[arg-type]
    if explicit_model is not None or args.save_model:
        saved = None
        if args.save_model:
            from del_core.io.structure_writing import dumps_structure

            saved = dumps_structure(structure, event_models=plan.event_models)
        write_outputs(explicit_model, plan.event_models, args, saved_text=saved)
    if args.json:  # one array: the queries' records, then the formulas'
        from del_core.io.writing import json_text

        buffer = io.StringIO()
        print_answers(answers, args, buffer)
        out.write(json_text(query_records + json.loads(buffer.getvalue())) + "\n")
    else:
        for line in query_lines:
            out.write(line + "\n")
        print_answers(answers, args, out)
    return 0 if every and all(answer.holds for answer in answers) else 1
