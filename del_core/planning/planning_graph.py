"""The epistemic relaxed planning graph of a state: the level at which each goal conjunct
becomes reachable when the relaxed operators (:mod:`del_core.planning.relaxation`) are
applied, all at once, layer after layer, with nothing ever deleted.

Level 0 holds the literals true at the state (each checked with the state's checker, at every
designated world); layer k + 1 adds every literal of an operator whose needed literals are all
in layer k. A goal conjunct that holds at the state (checked as a whole) has level 0; another
has the first layer where some conjunction of its disjunctive form is reached, at least 1. A
conjunct the graph never reaches (its layers stop growing first) gets the last layer plus one,
so that every estimate is finite and no state is cut off. A protected goal literal that holds
at the state (:mod:`del_core.planning.relaxation`) keeps the operators that would make it false
out of the state's graph.

The graph is built once per search (:class:`PlanningGraph`, from the actions and the goal);
each state costs one check per literal and one sweep of the operators.

>>> import numpy as np
>>> from del_core.models.event_builders import announcement_event, factual_change_event
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.planning.actions import Action
>>> from del_core.semantics.checker import Checker
>>> from del_core.syntax.parser import parse
>>> room = KripkeModel(("a", "b"), ("w",), (), np.zeros((1, 0)),
...                    {"a": Partition.total(1), "b": Partition.total(1)}, (0,))
>>> actions = [Action("on", factual_change_event({"light": True}, ("a", "b"))),
...            Action("tell", announcement_event("light", ("a", "b")), executable="B_a light")]
>>> graph = PlanningGraph(parse("light & B_b light & !dark"), actions)
>>> graph.levels(Checker(room))
(1, 1, 0)
"""

from __future__ import annotations

from collections.abc import Sequence

from del_core.planning.actions import Action
from del_core.planning.relaxation import relax
from del_core.planning.sharing import shared
from del_core.semantics.checker import Checker
from del_core.syntax.formula import Formula

__all__ = ["PlanningGraph"]


class PlanningGraph:
    """The relaxed operators of ``actions`` towards ``goal``, indexed for the sweep."""

    def __init__(self, goal: Formula, actions: Sequence[Action]) -> None:
        relaxation = relax(goal, actions)
        count = len(relaxation.literals)
        *self.literals, = shared(relaxation.literals)
        self.conjuncts = shared(conjunct for conjunct, _ in relaxation.goal)
        self.forms = [tuple(tuple(part) for part in form) for _, form in relaxation.goal]
        self.needs = [len(before) for before, _ in relaxation.operators]
        self.adds = [added for _, added in relaxation.operators]
        self.needed_by: list[list[int]] = [[] for _ in range(count)]
        for index, (before, _) in enumerate(relaxation.operators):
            for number in before:
                self.needed_by[number].append(index)
        self.free = [index for index, need in enumerate(self.needs) if need == 0]
        self.protected = relaxation.protected

    @property
    def size(self) -> tuple[int, int]:
        """(literals, operators)."""
        return len(self.literals), len(self.adds)

    def levels(self, checker: Checker) -> tuple[int, ...]:
        """Each goal conjunct's level in the graph of the state ``checker`` holds."""
        unreached = len(self.literals) + 1
        level = [0 if checker.check(literal) else unreached for literal in self.literals]
        result = [0 if checker.check(conjunct) else None for conjunct in self.conjuncts]
        waiting = [i for i, value in enumerate(result) if value is None]
        if not waiting:
            return tuple(result)
        needs = list(self.needs)
        for number, spoilers in self.protected:
            if level[number] == 0:
                for index in spoilers:
                    needs[index] = unreached  # never ready
        ready = [index for index in self.free if needs[index] == 0]
        for number, value in enumerate(level):
            if value == 0:
                for index in self.needed_by[number]:
                    needs[index] -= 1
                    if needs[index] == 0:
                        ready.append(index)
        layer = 0
        while waiting and ready:
            layer += 1
            added = {self.adds[index] for index in ready if level[self.adds[index]] > layer}
            ready = []
            for number in added:
                level[number] = layer
                for index in self.needed_by[number]:
                    needs[index] -= 1
                    if needs[index] == 0:
                        ready.append(index)
            waiting = [i for i in waiting if not self._reached(i, level, layer, result)]
        for i in waiting:
            result[i] = layer + 1
        return tuple(result)

    def _reached(self, conjunct: int, level: list[int], layer: int,
                 result: list[int | None]) -> bool:
        """Whether goal conjunct ``conjunct`` is reached by ``layer`` (then recorded)."""
        if any(all(level[number] <= layer for number in part)
               for part in self.forms[conjunct]):
            result[conjunct] = layer
            return True
        return False
