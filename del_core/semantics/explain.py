"""Witnesses: why a formula is true or false at a world, as a readable chain of worlds.

``explain(model, world, φ)`` evaluates φ at the world and returns an ``Explanation`` tree: each
node says that a sub-formula is true or false at a world, how that world is reached from its
parent's world (``w110 -c0-> w010``), and, below it, the nodes that make it so. The witnesses:

- an atom or constant is its own reason (an atom the model never mentions is false everywhere);
- ``!φ``: the explanation of φ; ``φ & ψ`` false: the first false conjunct, true: every conjunct;
  ``φ | ψ`` dually; ``φ -> ψ`` false: φ true and ψ false, true: φ false or else ψ true;
  ``φ <-> ψ``: both sides;
- ``K_a φ`` and ``B_a φ`` false: a world the agent considers possible where φ fails (the world
  itself when it is one), explained in turn; true: a summary of the worlds it considers
  possible (a universal claim is summarised, not explained world by world);
- ``Kw_a φ`` false: two worlds a considers possible that disagree on φ; true: a summary;
- ``E_G φ`` false: ``K_b φ`` false for the first agent b of G that does not know φ; true: ``K_b φ``
  for each agent b;
- ``D_G φ`` false: a world every agent of G considers possible where φ fails (step labelled
  ``{a,b}``); true: a summary;
- ``C_G φ`` and ``CB_G φ`` false: a path of one step or more, found by breadth-first search over
  the group's relations, to a world where φ fails, each step labelled by its agent; true: a
  summary of the worlds reachable;
- ``[!φ]ψ`` false: φ true and ψ false at the world after the announcement; true: φ false, or ψ
  true after it (``<!φ>ψ`` dually);
- ``[E:e]ψ`` and ``[E]ψ`` false: an executable event after which ψ fails, at the product world
  ``w.e``; true: every executable event's outcome, or that none is executable (``<E:e>ψ``,
  ``<E>ψ`` dually).

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.syntax.formula import Atom, Knows
>>> model = KripkeModel(("c0",), ("w110", "w010"), ("m0",), np.array([[True], [False]]),
...                     {"c0": Partition.total(2)}, designated=(0,))
>>> print(explain(model, "w110", Knows("c0", Atom("m0"))))
w110: K_c0 m0 is false
w110 -c0-> w010: m0 is false
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from del_core.models.kripke import KripkeModel
from del_core.semantics.checker import BELIEF, KNOWLEDGE, Checker
from del_core.syntax.formula import (
    And,
    Announcement,
    AnnouncementDual,
    AtomicFormula,
    Believes,
    Bottom,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
    Top,
    as_formula,
)

if TYPE_CHECKING:
    from del_core.models.events import EventModel

__all__ = ["Explanation", "explain"]

#: How many world names a summary lists before it gives only their number.
_WORLDS_SHOWN = 5


@dataclass(frozen=True)
class Explanation:
    """One step of a witness: ``formula`` is ``holds`` (true or false) at ``world``.

    ``path`` is how ``world`` is reached from the parent node's world: (label, world) steps, a
    label being an agent or a group ``{a,b}``; empty when the parent's world is this one, or
    when the model changed (``after`` then names the announcements and updates, in order,
    that lead from the explained model to the one this node is about). ``reason`` is a
    summary where the node is not explained further; ``children`` are the nodes that make it
    so.
    """

    formula: Formula
    world: str
    holds: bool
    path: tuple[tuple[str, str], ...] = ()
    after: str = ""
    reason: str = ""
    children: tuple[Explanation, ...] = field(default=())

    def line(self, parent_world: str | None = None) -> str:
        """This node as one line, the path starting at the parent's world."""
        steps = "".join(f" -{label}-> {world}" for label, world in self.path)
        start = f"{parent_world}{steps}" if steps and parent_world is not None else self.world
        text = f"{start}: {self.formula} is {'true' if self.holds else 'false'}"
        if self.after:
            text += f" after {self.after}"
        if self.reason:
            text += f" ({self.reason})"
        return text

    def __str__(self) -> str:
        """One line per node. A node with one child continues its chain on the next line at
        the same indentation; the children of a node with several each start a branch with
        ``- `` below it, indented, and their own chains continue under the branch's text.
        """
        lines: list[str] = []
        # (node, column where its text starts, whether it opens a branch, its parent's world)
        stack: list[tuple[Explanation, int, bool, str | None]] = [(self, 0, False, None)]
        while stack:
            node, column, branch, parent_world = stack.pop()
            marker = "- " if branch else ""
            lines.append(" " * (column - len(marker)) + marker + node.line(parent_world))
            if len(node.children) == 1:
                stack.append((node.children[0], column, False, node.world))
            else:
                stack.extend((child, column + 4, True, node.world)
                             for child in reversed(node.children))
        return "\n".join(lines)

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready form: ``world``, ``formula`` (canonical text), ``holds``, ``path`` (a
        list of ``{"label", "world"}``), ``after``, ``reason`` (null when empty) and
        ``children``."""
        built: dict[int, dict[str, object]] = {}
        stack: list[tuple[Explanation, bool]] = [(self, False)]
        while stack:
            node, expanded = stack.pop()
            if not expanded:
                stack.append((node, True))
                stack.extend((child, False) for child in node.children)
                continue
            built[id(node)] = {
                "world": node.world,
                "formula": str(node.formula),
                "holds": node.holds,
                "path": [{"label": label, "world": world} for label, world in node.path],
                "after": node.after or None,
                "reason": node.reason or None,
                "children": [built.pop(id(child)) for child in node.children],
            }
        return built[id(self)]


@dataclass(frozen=True)
class _Task:
    """A node to explain: a formula at a world of the checker's model."""

    checker: Checker
    world: int
    formula: Formula
    path: tuple[tuple[str, str], ...] = ()
    after: str = ""


def explain(model: KripkeModel, world: int | str, formula: Formula | str, *,
            event_models: Mapping[str, EventModel] | None = None,
            checker: Checker | None = None) -> Explanation:
    """Why the formula is true or false at the world (index or name): a witness tree.

    Pass the ``checker`` already used on this model to reuse its memo.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom, CommonKnowledge
    >>> model = KripkeModel(("a", "b"), ("w0", "w1", "w2"), ("p",),
    ...                     np.array([[True], [True], [False]]),
    ...                     {"a": Partition.from_blocks([[0, 1], [2]], 3),
    ...                      "b": Partition.from_blocks([[0], [1, 2]], 3)}, designated=(0,))
    >>> print(explain(model, "w0", CommonKnowledge(("a", "b"), Atom("p"))))
    w0: C_{a,b} p is false
    w0 -a-> w1 -b-> w2: p is false
    """
    if checker is None:
        checker = Checker(model, event_models)
    elif checker.model is not model:
        raise ValueError("the checker given to explain belongs to another model")
    root = _Task(checker, model.world(world), as_formula(formula))
    return _build(root)


@dataclass
class _Frame:
    task: _Task
    holds: bool = False
    reason: str = ""
    pending: list[_Task] | None = None
    children: list[Explanation] = field(default_factory=list)


def _build(root: _Task) -> Explanation:
    """Expand the tasks depth first with an explicit stack and assemble the tree bottom-up."""
    stack = [_Frame(root)]
    while True:
        frame = stack[-1]
        if frame.pending is None:
            frame.holds, frame.reason, children = _expand(frame.task)
            frame.pending = list(reversed(children))
        if frame.pending:
            stack.append(_Frame(frame.pending.pop()))
            continue
        task = frame.task
        node = Explanation(task.formula, task.checker.model.world_names[task.world],
                           frame.holds, task.path, task.after, frame.reason,
                           tuple(frame.children))
        stack.pop()
        if not stack:
            return node
        stack[-1].children.append(node)


def _value(checker: Checker, world: int, formula: Formula) -> bool:
    return bool(checker.extension(formula)[world])


def _listing(names: tuple[str, ...], worlds: np.ndarray) -> str:
    shown = ", ".join(names[w] for w in worlds[:_WORLDS_SHOWN])
    if len(worlds) > _WORLDS_SHOWN:
        shown += f", ... ({len(worlds)} worlds)"
    return shown


def _expand(task: _Task) -> tuple[bool, str, list[_Task]]:
    """The truth value of the task's formula, a summary reason, and the sub-tasks that explain
    it (the witnesses listed in the module docstring)."""
    checker, w, node = task.checker, task.world, task.formula
    holds = _value(checker, w, node)
    model = checker.model

    match node:
        case Top() | Bottom():
            return holds, "", []
        case AtomicFormula():
            unknown = node.key not in model.atoms
            return holds, "the model never mentions it" if unknown else "", []
        case Announcement(announced=announced, operand=operand) | AnnouncementDual(
                announced=announced, operand=operand):
            if not _value(checker, w, announced):
                return holds, "", [_at(task, w, announced)]
            restriction = checker.after_announcement(announced)
            inner = int(np.searchsorted(restriction.kept, w))
            after = f"{task.after}[!{announced}]"
            return holds, "", [_at(task, w, announced),
                               _Task(restriction.checker, inner, operand, (), after)]
        case EventUpdate(operand=operand) | EventUpdateDual(operand=operand):
            return _expand_event(task, node, operand, holds)
    for expand in (_expand_boolean, _expand_agent, _expand_group):
        expanded = expand(task, node, holds)
        if expanded is not None:
            return expanded
    raise TypeError(f"cannot explain a {type(node).__name__} formula")


def _at(task: _Task, world: int, formula: Formula, path: tuple[tuple[str, str], ...] = ()
        ) -> _Task:
    """A sub-task on the task's model: ``formula`` at ``world``, reached along ``path``."""
    return _Task(task.checker, world, formula, path, task.after)


def _expand_boolean(task: _Task, node: Formula, holds: bool
                    ) -> tuple[bool, str, list[_Task]] | None:
    """A negation or a connective: the operands that decide its value."""
    checker, w = task.checker, task.world
    match node:
        case Not(operand=operand):
            return holds, "", [_at(task, w, operand)]
        case And(operands=operands):
            if holds:
                return holds, "", [_at(task, w, operand) for operand in operands]
            return holds, "", [_at(task, w, next(o for o in operands if not _value(checker, w, o)))]
        case Or(operands=operands):
            if not holds:
                return holds, "", [_at(task, w, operand) for operand in operands]
            return holds, "", [_at(task, w, next(o for o in operands if _value(checker, w, o)))]
        case Implies(left=left, right=right):
            if not holds:
                return holds, "", [_at(task, w, left), _at(task, w, right)]
            decisive = left if not _value(checker, w, left) else right
            return holds, "", [_at(task, w, decisive)]
        case Iff(left=left, right=right):
            return holds, "", [_at(task, w, left), _at(task, w, right)]
    return None


def _expand_agent(task: _Task, node: Formula, holds: bool
                  ) -> tuple[bool, str, list[_Task]] | None:
    """``K_a``, ``B_a``, ``Kw_a``: the worlds the agent considers possible, or the witnesses."""
    checker, w = task.checker, task.world
    names = checker.model.world_names
    match node:
        case Knows(agent=agent, operand=operand) | Believes(agent=agent, operand=operand):
            kind = KNOWLEDGE if isinstance(node, Knows) else BELIEF
            successors = checker.relations((agent,), kind)[0].successors(w)
            if holds:
                verb = "considers" if kind == KNOWLEDGE else "believes"
                if successors.size == 0:
                    return holds, f"{agent} {verb} no world possible", []
                return holds, (f"{operand} holds at every world {agent} {verb} possible: "
                               f"{_listing(names, successors)}"), []
            witness = _failing_successor(checker, w, successors, operand)
            return holds, "", [_at(task, witness, operand, ((agent, names[witness]),))]
        case KnowsWhether(agent=agent, operand=operand):
            successors = checker.relations((agent,))[0].successors(w)
            values = checker.extension(operand)[successors]
            if holds:
                which = "true" if values.all() else "false"
                return holds, (f"{operand} is {which} at every world {agent} considers "
                               f"possible: {_listing(names, successors)}"), []
            true_world = int(successors[values][0])
            false_world = int(successors[~values][0])
            return holds, "", [_at(task, true_world, operand, ((agent, names[true_world]),)),
                               _at(task, false_world, operand, ((agent, names[false_world]),))]
    return None


def _expand_group(task: _Task, node: Formula, holds: bool
                  ) -> tuple[bool, str, list[_Task]] | None:
    """``E_G``, ``D_G``, ``C_G``, ``CB_G``: the ignorant agent, the common successors, or a path."""
    checker, w = task.checker, task.world
    names = checker.model.world_names
    match node:
        case EverybodyKnows(group=group, operand=operand):
            if holds:
                return holds, "", [_at(task, w, Knows(agent, operand)) for agent in group]
            ignorant = next(a for a in group if not _value(checker, w, Knows(a, operand)))
            return holds, "", [_at(task, w, Knows(ignorant, operand))]
        case DistributedKnowledge(group=group, operand=operand):
            successors = checker.intersection(group).successors(w)
            label = "{" + ",".join(group) + "}"
            if holds:
                if successors.size == 0:
                    return holds, f"no world is possible for all of {label}", []
                return holds, (f"{operand} holds at every world all of {label} consider "
                               f"possible: {_listing(names, successors)}"), []
            witness = _failing_successor(checker, w, successors, operand)
            return holds, "", [_at(task, witness, operand, ((label, names[witness]),))]
        case CommonKnowledge(group=group, operand=operand) | CommonBelief(
                group=group, operand=operand):
            kind = KNOWLEDGE if isinstance(node, CommonKnowledge) else BELIEF
            closure = checker.closure(group, kind)
            label = "{" + ",".join(group) + "}"
            if holds:
                return holds, (f"{operand} holds at every world reachable from {names[w]} "
                               f"along the {kind} relations of {label}"), []
            steps = closure.path_to(w, ~checker.extension(operand))
            assert steps is not None, "a false C or CB has a path to a failing world"
            path = tuple((agent, names[v]) for agent, v in steps)
            return holds, "", [_at(task, steps[-1][1], operand, path)]
    return None


def _failing_successor(checker: Checker, world: int, successors: np.ndarray,
                       operand: Formula) -> int:
    """A successor where the operand fails: the world itself if it is one, else the first."""
    failing = successors[~checker.extension(operand)[successors]]
    return world if world in failing else int(failing[0])


def _expand_event(task: _Task, node: EventUpdate | EventUpdateDual, operand: Formula,
                  holds: bool) -> tuple[bool, str, list[_Task]]:
    """``[E:e]ψ``, ``[E]ψ`` and their duals: the product worlds (w, e) of the chosen events."""
    checker, w = task.checker, task.world
    product = checker.after_update(node.model)
    chosen = checker.chosen_events(node)
    pairs = np.flatnonzero(chosen & (product.world_of == w))
    outcome = product.checker.extension(operand)
    event_names = product.event_model.event_names

    def after(pair: int) -> _Task:
        event = event_names[int(product.event_of[pair])]
        return _Task(product.checker, int(pair), operand, (),
                     f"{task.after}[{node.model}:{event}]")

    if pairs.size == 0:
        which = (f"the precondition of {node.event!r} is false" if node.event is not None
                 else "no designated event is executable")
        return holds, f"{which} at {checker.model.world_names[w]}", []
    box = isinstance(node, EventUpdate)
    if box and not holds:
        return holds, "", [after(int(next(p for p in pairs if not outcome[p])))]
    if not box and holds:
        return holds, "", [after(int(next(p for p in pairs if outcome[p])))]
    return holds, "", [after(int(pair)) for pair in pairs]
