"""An mA* problem file read whole: its initial state, its actions and its goal, everything
checked before anything is returned, every error naming the file and the line."""

from __future__ import annotations

from dataclasses import dataclass

from del_core.budget import MAX_INPUT_SIZE, Budget
from del_core.io.sources import Source, read_text
from del_core.mastar.domain import compile_actions, declarations, goal_formula
from del_core.mastar.initial import initial_model
from del_core.mastar.parser import parse_statements
from del_core.models.kripke import KripkeModel
from del_core.planning.observed import ObservedAction
from del_core.syntax.formula import Formula

__all__ = ["MAProblem", "load_problem", "problem_from_text"]


@dataclass(frozen=True, eq=False)
class MAProblem:
    """The ``initial`` pointed model, the ``actions`` and the ``goal`` of an mA* file."""

    initial: KripkeModel
    actions: tuple[ObservedAction, ...]
    goal: Formula


def problem_from_text(text: str, source: str = "<text>", budget: Budget | None = None
                      ) -> MAProblem:
    """The problem an mA* text states; ``source`` names it in errors (``ModelError``), and no
    initial state over ``budget`` is built (``BudgetError``)."""
    statements = parse_statements(text, source)
    known = declarations(statements, source)
    actions = compile_actions(statements, known, source)
    goal = goal_formula(statements, known, source)
    return MAProblem(initial_model(statements, known, source, budget), actions, goal)


def load_problem(source: Source, *, name: str | None = None,
                 max_input_size: int = MAX_INPUT_SIZE, budget: Budget | None = None
                 ) -> MAProblem:
    """The problem in an mA* file (a path, an open file or ``-``), read no further than
    ``max_input_size`` bytes; ``name`` is how errors name it."""
    shown = name if name is not None else str(source)
    return problem_from_text(read_text(source, shown, max_input_size), shown, budget)
