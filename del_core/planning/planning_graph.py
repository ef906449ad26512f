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

import numpy as np

from del_core.planning.actions import Action
from del_core.planning.relaxation import relax
from del_core.planning.sharing import shared
from del_core.semantics.checker import Checker
from del_core.syntax.formula import Formula

__all__ = ["PlanningGraph"]


class PlanningGraph:
    """The relaxed operators of ``actions`` towards ``goal``, with the literals each needs laid
    end to end (``needs``, operator by operator, ``bounds`` where each one's begin) for the
    sweep."""

    def __init__(self, goal: Formula, actions: Sequence[Action]) -> None:
        relaxation = relax(goal, actions)
        *self.literals, = shared(relaxation.literals)
        self.conjuncts = shared(conjunct for conjunct, _ in relaxation.goal)
        self.forms = [[np.array(sorted(part), dtype=np.intp) for part in form]
                      for _, form in relaxation.goal]
        operators = relaxation.operators
        self.needs = np.array([number for before, _ in operators for number in before],
                              dtype=np.intp)
        self.counts = np.array([len(before) for before, _ in operators], dtype=np.intp)
        self.bounds = np.zeros(len(operators) + 1, dtype=np.intp)
        np.cumsum(self.counts, out=self.bounds[1:])
        self.adds = np.array([added for _, added in operators], dtype=np.intp)
        self.protected = [(number, np.array(spoilers, dtype=np.intp))
                          for number, spoilers in relaxation.protected]

    @property
    def size(self) -> tuple[int, int]:
        """(literals, operators)."""
        return len(self.literals), len(self.adds)

    def _reached_needs(self, reached: np.ndarray) -> np.ndarray:
        """How many of each operator's needed literals are ``reached``."""
        running = np.zeros(self.needs.size + 1, dtype=np.intp)
        np.cumsum(reached[self.needs], out=running[1:])
        return running[self.bounds[1:]] - running[self.bounds[:-1]]

    def levels(self, checker: Checker) -> tuple[int, ...]:
        """Each goal conjunct's level in the graph of the state ``checker`` holds."""
        result = [0 if checker.check(conjunct) else None for conjunct in self.conjuncts]
        waiting = [i for i, value in enumerate(result) if value is None]
        if not waiting:
            return tuple(result)
        reached = np.fromiter(map(checker.check, self.literals), dtype=bool,
                              count=len(self.literals))
        allowed = np.ones(len(self.adds), dtype=bool)
        for number, spoilers in self.protected:
            if reached[number]:
                allowed[spoilers] = False
        layer = 0
        while waiting:
            ready = allowed & (self._reached_needs(reached) == self.counts)
            added = self.adds[ready]
            added = added[~reached[added]]
            if not added.size:
                break
            layer += 1
            reached[added] = True
            for i in waiting:
                if any(reached[part].all() for part in self.forms[i]):
                    result[i] = layer
            waiting = [i for i in waiting if result[i] is None]
        for i in waiting:
            result[i] = layer + 1
        return tuple(result)
