"""Builders for the event models users otherwise write by hand.

- ``announcement_event``: a public announcement of φ (one event, pre φ, everyone sees it);
- ``factual_change_event``: a public assignment ("p becomes true"), optionally conditional;
- ``semi_private_announcement_event``: the learners learn whether φ, the others see that they do
  (events ``yes``/``no``, pre φ / ¬φ, both designated);
- ``observed_action_event``: any action that only some agents observe: the observers see which
  of its events happened, the others believe nothing happened (an extra event ``skip``);
- ``private_announcement_event``: φ announced to a group only (``observed_action_event`` of the
  public announcement).

Formulas may be given as Formula values or as text in the language of formulas.md.

>>> from del_core.syntax.formula import Atom
>>> private = private_announcement_event(Atom("p"), ("a",), ("a", "b"))
>>> private.event_names, private.designated
(('e', 'skip'), (0,))
>>> private.knowledge["b"], private.belief["b"]
(Partition(blocks=[[0, 1]]), SparseRelation(n_worlds=2, edges=[[0, 1], [1, 1]]))
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from del_core.errors import FormulaSyntaxError, ModelError
from del_core.models.events import EventModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.syntax.formula import AtomicFormula, Bottom, Formula, Not, Top
from del_core.syntax.parser import atom_key, parse

__all__ = [
    "announcement_event",
    "factual_change_event",
    "semi_private_announcement_event",
    "observed_action_event",
    "private_announcement_event",
]

#: The event an observed action adds for "nothing happened".
SKIP = "skip"


def _formula(value: Formula | str) -> Formula:
    return parse(value) if isinstance(value, str) else value


def _atom_key(atom: str | AtomicFormula, where: str) -> str:
    """The valuation key of the atom written ``atom`` (``"track(A1, p11_2)"`` is the key
    ``track(A1,p11_2)``, ``"A2 @ A1"`` is ``A1@A2``), or a ModelError saying why it is none."""
    if isinstance(atom, AtomicFormula):
        return atom.key
    if not isinstance(atom, str):
        raise ModelError(f"{where}: an atom is its text or an atom node, not "
                         f"{type(atom).__name__} {atom!r}")
    try:
        return atom_key(atom)
    except FormulaSyntaxError as error:
        raise ModelError(f"{where}: {atom!r} is not an atom: {error.reason}") from None


def _agents(agents: Iterable[str]) -> tuple[str, ...]:
    members = tuple(agents)
    if not members:
        raise ModelError("an event model needs at least one agent")
    return members


def _group(group: Iterable[str] | str, agents: tuple[str, ...], role: str) -> frozenset[str]:
    members = frozenset((group,) if isinstance(group, str) else group)
    unknown = sorted(members - set(agents))
    if unknown:
        raise ModelError(f"{role} {', '.join(map(repr, unknown))} not among the agents "
                         f"({', '.join(agents)})")
    return members


def announcement_event(formula: Formula | str, agents: Iterable[str]) -> EventModel:
    """The public announcement of φ: one event ``e`` with precondition φ that every agent sees
    (M ⊗ this is the restriction of M to the φ-worlds, the worlds renamed ``w.e``).

    >>> announcement_event("p & q", ("a", "b")).preconditions
    (And((Atom('p'), Atom('q'))),)
    """
    members = _agents(agents)
    return EventModel(
        agents=members,
        event_names=("e",),
        preconditions=(_formula(formula),),
        postconditions=({},),
        knowledge={agent: Partition.total(1) for agent in members},
        designated=(0,),
    )


def factual_change_event(
    assignments: Mapping[str | AtomicFormula, Formula | str | bool],
    agents: Iterable[str],
    *,
    precondition: Formula | str = "true",
) -> EventModel:
    """A public factual change: one event ``e`` that sets each atom to the value its formula
    had before the event, where ``precondition`` holds; every agent sees it.

    Atoms are written as in formulas (or given as atom nodes) and stored by their valuation key,
    so ``"track(A1, p11_2)"`` and ``"track(A1,p11_2)"`` are one atom; text that is not an atom,
    or an atom assigned twice, is a :class:`~del_core.errors.ModelError`.

    >>> change = factual_change_event({"p": True, "q": "p", "A2 @ A1": False}, ("a",))
    >>> dict(change.postconditions[0])
    {'p': Top(), 'q': Atom('p'), 'A1@A2': Bottom()}
    """
    members = _agents(agents)
    post: dict[str, Formula] = {}
    for atom, value in assignments.items():
        key = _atom_key(atom, "factual_change_event")
        if key in post:
            raise ModelError(f"factual_change_event: atom {key!r} is assigned twice "
                             f"(as {atom!r} and before)")
        post[key] = (Top() if value else Bottom()) if isinstance(value, bool) else _formula(value)
    return EventModel(
        agents=members,
        event_names=("e",),
        preconditions=(_formula(precondition),),
        postconditions=(post,),
        knowledge={agent: Partition.total(1) for agent in members},
        designated=(0,),
    )


def semi_private_announcement_event(
    formula: Formula | str, learners: Iterable[str] | str, agents: Iterable[str]
) -> EventModel:
    """The learners learn whether φ and everyone else sees that they do ("b sees that a learns
    whether p"): events ``yes`` (pre φ) and ``no`` (pre ¬φ), both designated; the learners tell
    them apart, the others do not.

    >>> peek = semi_private_announcement_event("p", "a", ("a", "b"))
    >>> peek.event_names, peek.knowledge["a"], peek.knowledge["b"]
    (('yes', 'no'), Partition(blocks=[[0], [1]]), Partition(blocks=[[0, 1]]))
    """
    members = _agents(agents)
    learning = _group(learners, members, "learners")
    announced = _formula(formula)
    return EventModel(
        agents=members,
        event_names=("yes", "no"),
        preconditions=(announced, Not(announced)),
        postconditions=({}, {}),
        knowledge={agent: Partition.identity(2) if agent in learning else Partition.total(2)
                   for agent in members},
        designated=(0, 1),
    )


def _with_skip(relation: Relation) -> Relation:
    """The relation over one more event (``skip``, last) that relates skip only to itself."""
    if isinstance(relation, Partition):
        return Partition(np.append(relation.labels, relation.n_blocks))
    n = relation.n_worlds
    return SparseRelation.from_rows(np.append(relation.indptr, relation.indices.size + 1),
                                    np.append(relation.indices, n), n + 1)


def observed_action_event(action: EventModel, observers: Iterable[str] | str) -> EventModel:
    """The action as only the observers see it: its events plus ``skip`` (pre true, no change).

    Observers keep their relations over the action's events and tell skip from all of them.
    The others cannot tell any two events apart (knowledge: one block) and believe that nothing
    happened (belief: every event to skip). Designated: the action's designated events.

    >>> from del_core.syntax.formula import Top
    >>> flip = factual_change_event({"p": "!p"}, ("a", "b"))
    >>> secret = observed_action_event(flip, "a")
    >>> secret.event_names, secret.knowledge["a"], sorted(secret.belief)
    (('e', 'skip'), Partition(blocks=[[0], [1]]), ['b'])
    """
    watching = _group(observers, action.agents, "observers")
    if SKIP in action.event_names:
        raise ModelError(f"the action already has an event named {SKIP!r}")
    n = action.n_events + 1
    knowledge: dict[str, Relation] = {}
    belief: dict[str, Relation] = {}
    for agent in action.agents:
        if agent in watching:
            knowledge[agent] = _with_skip(action.knowledge[agent])
            if agent in action.belief:
                belief[agent] = _with_skip(action.belief[agent])
        else:
            knowledge[agent] = Partition.total(n)
            belief[agent] = SparseRelation.from_edges([(e, n - 1) for e in range(n)], n)
    return EventModel(
        agents=action.agents,
        event_names=(*action.event_names, SKIP),
        preconditions=(*action.preconditions, Top()),
        postconditions=(*action.postconditions, {}),
        knowledge=knowledge,
        designated=action.designated,
        belief=belief,
    )


def private_announcement_event(
    formula: Formula | str, group: Iterable[str] | str, agents: Iterable[str]
) -> EventModel:
    """φ announced to the group only: events ``e`` (pre φ, designated) and ``skip`` (pre true);
    the group sees which happened, the others believe nothing happened.

    >>> private_announcement_event("p", ("a",), ("a", "b")).preconditions
    (Atom('p'), Top())
    """
    return observed_action_event(announcement_event(formula, agents), group)
