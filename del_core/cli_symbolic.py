"""``del-check`` on knowledge structures: choosing the backend, the steps, the answers.

``--backend auto`` (the default) keeps each file's form: a knowledge- or belief-structure file
or SMCDEL input is checked symbolically, a file that lists worlds explicitly; ``symbolic``
translates a Kripke model to a structure, ``explicit`` lists a structure's worlds (within the
world budget). On a structure, ``--worlds``, ``--explain``, ``--render``, ``--save-model`` and
``--minimize`` need the worlds listed: they work up to :data:`LISTING_LIMIT` worlds and are
refused, naming the size, above it (``--json`` then gives ``"worlds": null``). The queries of
SMCDEL input are answered first, one line each, then the formulas of the command line.
"""

from __future__ import annotations

import argparse
import io
import json
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, TextIO

from del_core.errors import DelError

if TYPE_CHECKING:
    from del_core.budget import Budget
    from del_core.cli import Plan
    from del_core.io.smcdel import Query
    from del_core.models.events import EventModel
    from del_core.models.kripke import KripkeModel
    from del_core.symbolic.structures import Structure

__all__ = ["BACKENDS", "LISTING_LIMIT", "LoadedInput", "load_input", "run_symbolic"]

BACKENDS = ("auto", "explicit", "symbolic")
"""The values of ``--backend``."""

LISTING_LIMIT = 100_000
"""The most worlds a structure may have for the options that list or draw its worlds."""


@dataclass(frozen=True)
class LoadedInput:
    """A model file read for a backend: a Kripke model or a structure, its event models and
    the queries of SMCDEL input (none for other files)."""

    model: KripkeModel | Structure
    event_models: Mapping[str, EventModel]
    queries: tuple[Query, ...] = ()


def load_input(source: str, backend: str, *, name: str | None = None,
               max_input_size: int | None = None, budget: Budget | None = None) -> LoadedInput:
    """Read MODEL in whichever form it has (within the input limit and the size budget) and
    translate it for the chosen backend."""
    from del_core.io.smcdel import SmcdelInput
    from del_core.io.sources import MAX_INPUT_SIZE
    from del_core.io.structures import StructureFile, load_any_model_file

    loaded = load_any_model_file(source, name=name, budget=budget, max_input_size=(
        MAX_INPUT_SIZE if max_input_size is None else max_input_size))
    if isinstance(loaded, SmcdelInput):
        result = LoadedInput(loaded.structure, {}, loaded.queries)
    elif isinstance(loaded, StructureFile):
        result = LoadedInput(loaded.structure, loaded.event_models)
    else:
        result = LoadedInput(loaded.model, loaded.event_models)
    from del_core.models.kripke import KripkeModel

    if backend == "symbolic" and isinstance(result.model, KripkeModel):
        from del_core.extras import require

        require("dd.cudd", "symbolic", "--backend symbolic")
        from del_core.symbolic.translation import to_symbolic

        return replace(result, model=to_symbolic(result.model))
    if backend == "explicit" and not isinstance(result.model, KripkeModel):
        from del_core.symbolic.translation import to_explicit

        return replace(result, model=to_explicit(result.model))
    return result


def _usage_error(message: str) -> DelError:
    from del_core.cli import UsageError

    return UsageError(message)


def _listable(structure: Structure, option: str) -> KripkeModel:
    """The explicit model of a structure small enough to list; else an error naming the size."""
    from del_core.budget import ModelTooLargeError
    from del_core.symbolic.translation import to_explicit

    try:
        return to_explicit(structure, max_worlds=LISTING_LIMIT)
    except ModelTooLargeError:
        raise _usage_error(f"{option} needs the worlds listed, and the structure has "
                           f"{structure.n_worlds:,} worlds (more than {LISTING_LIMIT:,}): "
                           "leave the option out, or check formulas only") from None


def _apply_steps(plan: Plan) -> Structure:
    """The structure after every announcement and update, in order."""
    from del_core.cli import StepKind
    from del_core.symbolic.transformers import announce, update

    structure = plan.model
    for label, kind, payload in plan.steps:
        try:
            if kind is StepKind.ANNOUNCE:
                structure = announce(structure, payload, event_models=plan.event_models)
            else:
                event_model, event = payload  # type: ignore[misc]
                structure = update(structure, event_model, event=event,
                                   event_models=plan.event_models)
        except DelError as error:
            raise _usage_error(f"{label}: {error}") from None
    return structure  # type: ignore[return-value]


def _query_lines(structure: Structure, plan: Plan, queries: tuple[Query, ...]
                 ) -> tuple[list[str], list[dict[str, object]], bool]:
    """The answer of each SMCDEL query: true/false, or the worlds of ``WHERE?``."""
    from del_core.cli import UsageError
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
                    raise _usage_error(f"{where}: WHERE? lists worlds, and the structure has "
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
            raise _usage_error(f"{where}: {error}") from None
        every &= holds
        lines.append("true" if holds else "false")
        record: dict[str, object] = {"query": query.kind, "formula": str(query.formula),
                                     "holds": holds}
        if query.state is not None:
            record["state"] = list(query.state)
        records.append(record)
    return lines, records, every


def run_symbolic(plan: Plan, args: argparse.Namespace, queries: tuple[Query, ...],
                 out: TextIO) -> int:
    """Everything ``del-check`` does, on a structure; returns the exit status."""
    import del_core.cli as cli
    from del_core.symbolic.checker import SymbolicChecker
    from del_core.symbolic.manager import manager, state_cube

    if args.minimize:  # contraction is explicit: list the worlds from the start
        if queries:
            raise _usage_error("--minimize: SMCDEL queries are answered on structures only")
        explicit = replace(plan, model=_listable(plan.model, "--minimize"))
        model, gone = cli._apply_steps(explicit, True, args.world)
        answers = cli._evaluate(model, explicit, args, gone)
        cli._write_outputs(model, plan.event_models, args)
        cli._print_answers(answers, args, out)
        return 0 if all(answer.holds for answer in answers) else 1
    structure = _apply_steps(plan)
    listing = [option for option, wanted in (("--worlds", args.worlds),
                                             ("--explain", args.explain),
                                             ("--render", args.render),
                                             ("--save-model", args.save_model)) if wanted]
    explicit_model = _listable(structure, listing[0]) if listing else None
    bdd = manager()
    if args.world is not None:
        try:
            points = state_cube(structure.state_of(args.world))
        except DelError as error:
            raise _usage_error(f"--world {args.world!r}: {error}") from None
    else:
        points = structure.designated
        if points == bdd.false and plan.formulas:
            raise _usage_error("the final model has no designated world")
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
            raise _usage_error(f"{plan.formula_label(index)}: {error}") from None
        answers.append(cli.Answer(formula, holds, worlds, explanation))  # type: ignore[arg-type]
    if explicit_model is not None:
        cli._write_outputs(explicit_model, plan.event_models, args)
    if args.json:  # one array: the queries' records, then the formulas'
        from del_core.io.writing import json_text

        buffer = io.StringIO()
        cli._print_answers(answers, args, buffer)
        out.write(json_text(query_records + json.loads(buffer.getvalue())) + "\n")
    else:
        for line in query_lines:
            out.write(line + "\n")
        cli._print_answers(answers, args, out)
    return 0 if every and all(answer.holds for answer in answers) else 1
