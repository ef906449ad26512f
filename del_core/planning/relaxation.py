"""The relaxed planning problem behind the planning-graph heuristics: each action read, once per
search, as operators ``(literals before) -> literal after`` over epistemic literals
(:mod:`del_core.planning.literals`), with deletions ignored.

The literals are those of the goal's conjuncts and of the actions' preconditions (and of the
conditions of conditional effects). Action a with designated event e *adds* literal L under
the conjunctions of the disjunctive form of ``executable(a) & pre(e)``, when after e the
literal holds at every world of the product that e reaches (:func:`holds_after`): ``p`` when
e sets p to true (or to a formula, then under that formula's form too), ``!p`` when it sets p
to false, ``B_i φ`` (``K_i φ``) when φ holds after every event i cannot tell from e,
``C_G φ`` when φ holds after every event reachable from e through the group's relations, and
``!B_i φ`` when ``!φ`` holds after each of those events (beliefs assumed consistent). So a
fully observant agent learns what the event announces or sets, a partially observant one
only what every outcome it considers shares, and an oblivious one (whose events lead only to
``skip``) nothing. An operator's conditions are read at the designated worlds (a state's
literal holds when it holds at each of them).

>>> from del_core.models.event_builders import announcement_event
>>> from del_core.planning.actions import Action
>>> from del_core.syntax.parser import parse
>>> tell = Action("tell", announcement_event("p", ("a", "b")), executable="B_a p")
>>> relaxed = relax(parse("B_b p & K_b K_a p"), [tell])
>>> [(sorted(str(relaxed.literals[k]) for k in before), str(relaxed.literals[added]))
...  for before, added in relaxed.operators]
[(['B_a p', 'p'], 'B_b p'), (['B_a p', 'p'], 'K_b K_a p')]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from del_core.models.events import EventModel
from del_core.planning.actions import Action
from del_core.planning.literals import (
    FALSE,
    TRUE,
    DisjunctiveForm,
    LiteralTable,
    conjoin,
    disjunctive_form,
)
from del_core.syntax.formula import (
    And,
    AtomicFormula,
    Believes,
    Bottom,
    CommonBelief,
    CommonKnowledge,
    EverybodyKnows,
    Formula,
    Knows,
    Not,
    Or,
    Top,
)

__all__ = ["Relaxation", "holds_after", "relax"]


@dataclass(frozen=True)
class Relaxation:
    """The relaxed problem: ``literals`` (literal k is ``literals[k]``), the ``operators``
    (the literals they need, the literal they add) and each top-level ``goal`` conjunct with
    its disjunctive form."""

    literals: tuple[Formula, ...]
    operators: tuple[tuple[tuple[int, ...], int], ...]
    goal: tuple[tuple[Formula, DisjunctiveForm], ...]


class _EventAnalysis:
    """What holds after each event of one event model, whatever the world it happens at."""

    def __init__(self, model: EventModel) -> None:
        self.model = model
        self.memo: dict[tuple[Formula, int, bool], bool] = {}
        self.known: list[dict[str, bool]] = [self._known(e) for e in range(model.n_events)]

    def _known(self, event: int) -> dict[str, bool]:
        """The atoms' values at every world after ``event``: set by its postconditions to a
        constant, or left alone and fixed by a literal conjunct of its precondition."""
        pre = self.model.preconditions[event]
        values: dict[str, bool] = {}
        for part in pre.operands if isinstance(pre, And) else (pre,):
            inner = part.operand if isinstance(part, Not) else part
            if isinstance(inner, AtomicFormula):
                values[inner.key] = not isinstance(part, Not)
        for key, value in self.model.postconditions[event].items():
            values.pop(key, None)
            if isinstance(value, Top | Bottom):
                values[key] = isinstance(value, Top)
        return values

    def successors(self, modality: Formula, event: int) -> tuple[int, ...]:
        """The events the modality's agents consider possible at ``event``: one step of its
        agent's (or group's) relation, or every step (``C_G``)."""
        kind = "belief" if isinstance(modality, Believes | CommonBelief) else "knowledge"
        group = (modality.agent,) if isinstance(modality, Knows | Believes) else modality.group
        relations = [self.model.belief_relation(agent) if kind == "belief" else
                     self.model.knowledge_relation(agent) for agent in group]
        step = {int(f) for relation in relations for f in relation.successors(event)}
        if not isinstance(modality, CommonKnowledge | CommonBelief):
            return tuple(sorted(step))
        reached, frontier = set(step), list(step)
        while frontier:
            current = frontier.pop()
            for relation in relations:
                for f in relation.successors(current).tolist():
                    if f not in reached:
                        reached.add(f)
                        frontier.append(f)
        return tuple(sorted(reached))

    def holds(self, formula: Formula, event: int, positive: bool = True) -> bool:
        """Whether ``formula`` (its negation when not ``positive``) surely holds at every
        world after ``event``."""
        key = (formula, event, positive)
        found = self.memo.get(key)
        if found is None:
            found = self.memo[key] = self._holds(formula, event, positive)
        return found

    def _holds(self, formula: Formula, event: int, positive: bool) -> bool:
        if isinstance(formula, Not):
            return self.holds(formula.operand, event, not positive)
        if isinstance(formula, Top | Bottom):
            return isinstance(formula, Top) == positive
        if isinstance(formula, AtomicFormula):
            return self.known[event].get(formula.key) is positive
        if isinstance(formula, And | Or):
            parts = (self.holds(part, event, positive) for part in formula.operands)
            return all(parts) if isinstance(formula, And) == positive else any(parts)
        if isinstance(formula, Knows | Believes | EverybodyKnows | CommonKnowledge
                      | CommonBelief):
            if not positive and isinstance(formula, EverybodyKnows | CommonKnowledge
                                           | CommonBelief):
                return False
            seen = self.successors(formula, event)
            return (positive or bool(seen)) and all(
                self.holds(formula.operand, f, positive) for f in seen)
        return False


def holds_after(formula: Formula, model: EventModel, event: int) -> bool:
    """Whether ``formula`` surely holds at every world of the product with ``model`` that
    comes from ``event`` (of every world its precondition holds at).

    >>> from del_core.models.event_builders import announcement_event
    >>> from del_core.syntax.formula import Atom
    >>> holds_after(Believes("b", Atom("p")), announcement_event("p", ("a", "b")), 0)
    True
    """
    return _EventAnalysis(model).holds(formula, event)


def _adds(analysis: _EventAnalysis, literal: Formula, event: int,
          table: LiteralTable) -> DisjunctiveForm:
    """The condition before ``event`` under which ``literal`` holds at the worlds after it."""
    if analysis.holds(literal, event):
        return TRUE
    inner = literal.operand if isinstance(literal, Not) else literal
    if isinstance(inner, AtomicFormula):
        value = analysis.model.postconditions[event].get(inner.key)
        if value is not None and not isinstance(value, Top | Bottom):
            return disjunctive_form(value, table, not isinstance(literal, Not))
    return FALSE


def _operators(action: Action, table: LiteralTable, literals: Sequence[int]
               ) -> set[tuple[tuple[int, ...], int]]:
    """The operators of one action, for each of ``literals`` it may add."""
    model = action.event_model
    analysis = _EventAnalysis(model)
    executable = disjunctive_form(action.executable, table)
    found = set()
    for event in model.designated:
        before = conjoin(executable, disjunctive_form(model.preconditions[event], table))
        if not before:
            continue
        for number in literals:
            condition = _adds(analysis, table.formulas[number], event, table)
            for part in conjoin(before, condition) if condition else ():
                if number not in part:
                    found.add((tuple(sorted(part)), number))
    return found


def relax(goal: Formula, actions: Sequence[Action]) -> Relaxation:
    """The relaxed problem of reaching ``goal`` with ``actions``."""
    table = LiteralTable()
    conjuncts = goal.operands if isinstance(goal, And) else (goal,)
    forms = tuple((conjunct, disjunctive_form(conjunct, table)) for conjunct in conjuncts)
    for action in actions:
        disjunctive_form(action.precondition, table)
    operators: set[tuple[tuple[int, ...], int]] = set()
    done = 0
    while done < len(table.formulas):  # conditions of effects may bring new literals
        start, done = done, len(table.formulas)
        for action in actions:
            operators |= _operators(action, table, range(start, done))
    return Relaxation(tuple(table.formulas), tuple(sorted(operators)), forms)
