"""``del-check`` world by world: the answers of the explicit checker on a Kripke model, at the
designated worlds or at ``--world``."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, TextIO

from del_core.cli.errors import UsageError, described
from del_core.cli.output import Answer, print_answers, write_outputs
from del_core.cli.steps import apply_steps
from del_core.errors import DelError
from del_core.messages import quoted

if TYPE_CHECKING:
    from del_core.cli.loading import Plan
    from del_core.models.kripke import KripkeModel

__all__ = ["evaluate", "run_explicit"]


def evaluate(model: KripkeModel, plan: Plan, args: argparse.Namespace,
             gone: str | None = None) -> list[Answer]:
    """The answer of every formula of the plan on ``model`` (the final model), with a witness
    for each false one under ``--explain``; ``gone`` says why ``--world`` is no longer there."""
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
            raise UsageError(f"{plan.formula_label(index)}: {described(error)}") from None
        answers.append(Answer(formula, holds, worlds, explanation))
    return answers


def run_explicit(plan: Plan, args: argparse.Namespace, out: TextIO) -> int:
    """Everything ``del-check`` does on a Kripke model: the steps, the answers, the files;
    the answers are printed on ``out``. Returns the exit status."""
    model, gone = apply_steps(plan, args.minimize, args.world)
    answers = evaluate(model, plan, args, gone)  # type: ignore[arg-type]
    write_outputs(model, plan.event_models, args)  # type: ignore[arg-type]
    print_answers(answers, args, out)
    return 0 if all(answer.holds for answer in answers) else 1
