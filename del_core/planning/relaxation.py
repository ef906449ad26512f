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
literal holds when it holds at each of them). An action whose observers or effects depend on
the state (:class:`~del_core.planning.observed.ObservedAction`) is read as each of its event
models, executable where the conditions that select it hold (:meth:`frames`).

Deletions are ignored with one exception: a goal conjunct that is a single literal no operator
adds (``!B_a sc`` in Grapevine: nobody forgets) is *protected* in a state where it holds,
and the graph of that state leaves out every operator whose action event surely makes it
false (one that makes a learn sc): such a step could never be undone on the way to the goal.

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
from del_core.models.relations import Relation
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
    (the literals they need, the literal they add), each top-level ``goal`` conjunct with
    its disjunctive form, and the ``protected`` goal literals: (literal, the operators that
    make it false), for each goal conjunct that is a literal no operator adds."""

    literals: tuple[Formula, ...]
    operators: tuple[tuple[tuple[int, ...], int], ...]
    goal: tuple[tuple[Formula, DisjunctiveForm], ...]
    protected: tuple[tuple[int, tuple[int, ...]], ...]


class _EventAnalysis:
    """What holds after each event of one event model, whatever the world it happens at."""

    def __init__(self, model: EventModel) -> None:
        self.model = model
        self.memo: dict[tuple[int, int, bool], bool] = {}  # by id: the formulas outlive it
        self.steps: dict[tuple[tuple[str, ...], bool, bool, int], tuple[int, ...]] = {}
        self.lists: dict[int, list[list[int]]] = {}  # successor lists, by relation id
        self.known: list[dict[str, bool]] = [self._known(e) for e in range(model.n_events)]
        inert = {e for e in range(model.n_events) if isinstance(model.preconditions[e], Top)
                 and not model.postconditions[e]}
        relations = [(agent, relation) for agent in model.agents for relation in
                     {id(r): r for r in (model.knowledge_relation(agent),
                                         model.belief_relation(agent))}.values()]
        self.blind = {e: {agent for agent, relation in relations
                          if inert.intersection(self.successor_lists(relation)[e])}
                      for e in model.designated}
        """For each designated event, the agents who consider possible at it an event that
        changes nothing and reveals nothing (``skip``): they learn nothing from it."""

    def successor_lists(self, relation: Relation) -> list[list[int]]:
        """Each event's successors under one of the model's relations (made once)."""
        found = self.lists.get(id(relation))
        if found is None:
            indptr, indices = relation.compressed()
            bounds, targets = indptr.tolist(), indices.tolist()
            found = self.lists[id(relation)] = [targets[bounds[e]:bounds[e + 1]]
                                                for e in range(len(bounds) - 1)]
        return found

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
        belief = isinstance(modality, Believes | CommonBelief)
        group = (modality.agent,) if isinstance(modality, Knows | Believes) else modality.group
        closed = isinstance(modality, CommonKnowledge | CommonBelief)
        key = (group, belief, closed, event)
        found = self.steps.get(key)
        if found is None:
            found = self.steps[key] = self._successors(group, belief, closed, event)
        return found

    def _successors(self, group: tuple[str, ...], belief: bool, closed: bool,
                    event: int) -> tuple[int, ...]:
        relations = [self.model.belief_relation(agent) if belief else
                     self.model.knowledge_relation(agent) for agent in group]
        lists = [self.successor_lists(relation) for relation in relations]
        step = {f for successors in lists for f in successors[event]}
        if not closed:
            return tuple(sorted(step))
        reached, frontier = set(step), list(step)
        while frontier:
            current = frontier.pop()
            for successors in lists:
                for f in successors[current]:
                    if f not in reached:
                        reached.add(f)
                        frontier.append(f)
        return tuple(sorted(reached))

    def holds(self, formula: Formula, event: int, positive: bool = True) -> bool:
        """Whether ``formula`` (its negation when not ``positive``) surely holds at every
        world after ``event``."""
        key = (id(formula), event, positive)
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
    inner = literal.operand if isinstance(literal, Not) else literal
    if isinstance(inner, Knows | Believes):
        if inner.agent in analysis.blind[event]:
            return FALSE
    elif isinstance(inner, EverybodyKnows | CommonKnowledge | CommonBelief):
        if analysis.blind[event].intersection(inner.group):
            return FALSE
    elif isinstance(inner, AtomicFormula):  # unchanged, it held before: nothing new
        value = analysis.model.postconditions[event].get(inner.key)
        if value is None:
            return FALSE
        if not isinstance(value, Top | Bottom):
            return disjunctive_form(value, table, not isinstance(literal, Not))
    return TRUE if analysis.holds(literal, event) else FALSE


def _operators(executable: Formula, analysis: _EventAnalysis, table: LiteralTable,
               literals: Sequence[int]
               ) -> dict[int, tuple[set[tuple[tuple[int, ...], int]], set[int]]]:
    """The operators of the event model of ``analysis`` executed where ``executable`` holds,
    for each of ``literals`` it may add, by designated event, with the literals the event adds
    whatever the state (whenever it is executed)."""
    model = analysis.model
    executable = disjunctive_form(executable, table)
    touched = set().union(*analysis.known, *model.postconditions, ("",))
    candidates = {number for key in touched  # an event tells nothing of the other atoms
                  for number in table.mentioning.get(key, ())}
    literals = sorted(candidates.intersection(literals))
    found = {}
    for event in model.designated:
        before = conjoin(executable, disjunctive_form(model.preconditions[event], table))
        if not before:
            continue
        operators, always = set(), set()
        for number in literals:
            condition = _adds(analysis, table.formulas[number], event, table)
            if condition == TRUE:
                always.add(number)
            for part in conjoin(before, condition) if condition else ():
                if number not in part:
                    operators.add((tuple(sorted(part)), number))
        found[event] = operators, always
    return found


def _complement(literal: Formula) -> Formula:
    return literal.operand if isinstance(literal, Not) else Not(literal)


def _protection(table: LiteralTable, forms: Sequence[DisjunctiveForm],
                sources: dict[tuple[tuple[int, ...], int], list[frozenset[int]]]
                ) -> tuple[tuple[int, frozenset[tuple[tuple[int, ...], int]]], ...]:
    """For each goal conjunct that is one literal no operator adds: the operators that make
    it false (every action event they come from adds its complement whatever the state)."""
    added = {number for _, number in sources}
    found = []
    for form in forms:
        if len(form) != 1 or len(next(iter(form))) != 1:
            continue
        (number,), = form
        complement = table.numbers.get(_complement(table.formulas[number]))
        if number in added or complement is None:
            continue
        spoilers = frozenset(operator for operator, groups in sources.items()
                             if all(complement in always for always in groups))
        if spoilers:
            found.append((number, spoilers))
    return tuple(found)


def relax(goal: Formula, actions: Sequence[Action]) -> Relaxation:
    """The relaxed problem of reaching ``goal`` with ``actions``."""
    table = LiteralTable()
    conjuncts = goal.operands if isinstance(goal, And) else (goal,)
    forms = tuple((conjunct, disjunctive_form(conjunct, table)) for conjunct in conjuncts)
    for _, form in forms:  # the complement of a goal literal: what may spoil it
        if len(form) == 1 and len(next(iter(form))) == 1:
            (number,), = form
            table.number(_complement(table.formulas[number]))
    for action in actions:
        disjunctive_form(action.precondition, table)
    sources: dict[tuple[tuple[int, ...], int], list[tuple[int, int]]] = {}  # by frame, event
    always: dict[tuple[int, int], set[int]] = {}
    frames = [(And((action.executable, condition)), model)
              for action in actions for condition, model in action.frames()]
    analyses: dict[int, _EventAnalysis] = {}  # by the event model's id (the frames hold it)
    done = 0
    while done < len(table.formulas):  # conditions of effects may bring new literals
        start, done = done, len(table.formulas)
        for index, (executable, model) in enumerate(frames):
            analysis = analyses.get(id(model))
            if analysis is None:
                analysis = analyses[id(model)] = _EventAnalysis(model)
            for event, (operators, adds) in _operators(executable, analysis, table,
                                                       range(start, done)).items():
                always.setdefault((index, event), set()).update(adds)
                for operator in operators:
                    sources.setdefault(operator, []).append((index, event))
    frozen = {group: frozenset(adds) for group, adds in always.items()}
    groups = {operator: [frozen[group] for group in found] for operator, found in sources.items()}
    operators = tuple(sorted(groups))
    position = {operator: index for index, operator in enumerate(operators)}
    protected = tuple((number, tuple(sorted(position[o] for o in spoilers)))
                      for number, spoilers in _protection(table, [f for _, f in forms], groups))
    return Relaxation(tuple(table.formulas), operators, forms, protected)
