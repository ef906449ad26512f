"""Checking a given plan: its text read (one action name a line, as ``del-plan`` prints plans;
``#`` starts a comment, blank lines are skipped), then replayed from the initial model, the
first step that names no action or is not applicable reported with its line, and the goal
checked at the end.

>>> import numpy as np
>>> from del_core.models.event_builders import announcement_event
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.planning.actions import Action
>>> coin = KripkeModel(("a",), ("h", "t"), ("p",), np.array([[True], [False]]),
...                    {"a": Partition.total(2)}, (0,))
>>> look = Action("look", announcement_event("p", ("a",)), agent="a")
>>> steps = read_plan("look\\n# plan of 1 action\\n")
>>> validate_plan(coin, [look], steps, "K_a p")
PlanCheck(valid=True, length=1, line=None, reason=None)
>>> validate_plan(coin, [look], read_plan("look\\nlook\\njump\\n"), "K_a p").reason
"no action is named 'jump'"
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from del_core.budget import Budget
from del_core.errors import UpdateError
from del_core.messages import quoted
from del_core.models.kripke import KripkeModel
from del_core.planning.actions import Action
from del_core.planning.plans import replay
from del_core.semantics.checker import Checker
from del_core.syntax.formula import Formula, as_formula

__all__ = ["PlanCheck", "read_plan", "validate_plan"]


@dataclass(frozen=True)
class PlanCheck:
    """The verdict on a plan: ``valid``, its ``length`` (the steps read), and for an invalid
    plan the ``line`` of the step at fault (None when the goal fails at the end) and the
    ``reason``."""

    valid: bool
    length: int
    line: int | None = None
    reason: str | None = None


def read_plan(text: str) -> tuple[tuple[int, str], ...]:
    """The steps of a plan's text: (line number, action name) for each line that holds a
    name once its comment is cut off."""
    steps = []
    for number, line in enumerate(text.splitlines(), start=1):
        name = line.split("#", 1)[0].strip()
        if name:
            steps.append((number, name))
    return tuple(steps)


def validate_plan(initial: KripkeModel, actions: Sequence[Action],
                  steps: Sequence[tuple[int, str]], goal: Formula | str, *,
                  coordinated: bool = False, budget: Budget | None = None) -> PlanCheck:
    """Replay ``steps`` (from :func:`read_plan`) from ``initial``: invalid at the first step
    naming no action or not applicable (when ``coordinated``, not known applicable by its
    agent), or when the goal fails at a designated world of the last model. A product over
    ``budget`` is a ``BudgetError``, as for a search."""
    by_name = {action.name: action for action in actions}
    model = initial
    for number, name in steps:
        action = by_name.get(name)
        if action is None:
            return PlanCheck(False, len(steps), number, f"no action is named {quoted(name)}")
        try:
            model = replay(model, [action], coordinated=coordinated, budget=budget)
        except UpdateError as error:
            reason = str(error).split(": ", 1)[1]  # without replay's "step 1 (name)"
            return PlanCheck(False, len(steps), number, f"{quoted(name)}: {reason}")
    goal = as_formula(goal)
    if not Checker(model, budget=budget).check(goal):
        return PlanCheck(False, len(steps), None, f"the goal {goal} does not hold after the "
                         "plan")
    return PlanCheck(True, len(steps))
