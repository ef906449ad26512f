"""Event models described symbolically (SMCDEL's knowledge and belief transformers): events are
the valuations of an *event vocabulary*, so an event model of 2^20 events is written in a few
lines and applied to a structure without listing its events.

A transformer has
- ``event_vocabulary``: the event atoms (names local to the transformer);
- ``law``: the event law, a formula over the structure's atoms and the event atoms: event x
  can happen at state s when the law holds at (s, x) (so it is each event's precondition;
  modal sub-formulas may speak of the structure, not of the event atoms);
- ``postconditions``: atom -> formula over both vocabularies, evaluated before the update
  (atoms not assigned keep their value);
- what each agent observes of the event: :class:`KnowledgeTransformer` gives the event atoms
  it observes (it cannot tell two events apart when they agree on them), and
  :class:`BeliefTransformer` a relation over event atoms and their primed copies ``x'``;
  either may add ``belief`` relations for ``B_a``;
- ``designated``: a Boolean formula over the event atoms (default: every event).

``update(structure, transformer)`` (:mod:`del_core.symbolic.transformers`) is the product;
:meth:`SymbolicEventModel.to_event_model` lists the events as an explicit event model, named
``x`` and one bit per event atom.

>>> told = KnowledgeTransformer(("a", "b"), ["x"], "x <-> p", observables={"a": ["x"], "b": []})
>>> explicit = told.to_event_model()
>>> explicit.event_names, [str(pre) for pre in explicit.preconditions]
(('x0', 'x1'), ['!p', 'p'])
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import reduce
from itertools import product
from types import MappingProxyType
from typing import TYPE_CHECKING

from del_core.errors import DelError, ModelError, UpdateError
from del_core.syntax.formula import (
    And,
    AtomicFormula,
    Bottom,
    Formula,
    Iff,
    Implies,
    Not,
    Or,
    Top,
    as_formula,
)

if TYPE_CHECKING:  # the models load numpy: a structure's update does not need them
    from del_core.models.events import EventModel
    from del_core.models.relations import Relation

__all__ = ["MAX_LISTED_EVENT_ATOMS", "MAX_LISTED_PAIRS", "BeliefTransformer",
           "KnowledgeTransformer", "SymbolicEventModel", "boolean_skeleton", "literal",
           "pairs_where", "substituted"]

MAX_LISTED_EVENT_ATOMS = 16
"""The most event atoms :meth:`SymbolicEventModel.to_event_model` lists the events of."""

_CONNECTIVES = (Not, And, Or, Implies, Iff, Top, Bottom)


def boolean_skeleton(formula: Formula) -> list[Formula]:
    """The nodes of the formula's Boolean skeleton (connectives and atoms reached from the root
    through connectives only), in post-order: children before parents. Every other node met
    (a modality, an announcement) is listed too, as a leaf."""
    order: list[Formula] = []
    seen: set[Formula] = set()
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, expanded = stack.pop()
        if node in seen:
            continue
        if expanded or not isinstance(node, _CONNECTIVES):
            seen.add(node)
            order.append(node)
            continue
        stack.append((node, True))
        stack.extend((child, False) for child in node.children() if child not in seen)
    return order


def _negated(formula: Formula) -> Formula:
    top, bottom = Top(), Bottom()
    return bottom if formula == top else top if formula == bottom else Not(formula)


def _rebuilt(node: Formula, done: Mapping[Formula, Formula]) -> Formula:
    """A connective over its children's substituted forms, constants folded."""
    top, bottom = Top(), Bottom()
    match node:
        case Not(operand=operand):
            return _negated(done[operand])
        case And(operands=operands):
            kept = [done[o] for o in operands if done[o] != top]
            return bottom if bottom in kept else top if not kept else (
                kept[0] if len(kept) == 1 else And(tuple(kept)))
        case Or(operands=operands):
            kept = [done[o] for o in operands if done[o] != bottom]
            return top if top in kept else bottom if not kept else (
                kept[0] if len(kept) == 1 else Or(tuple(kept)))
        case Implies(left=left, right=right):
            a, b = done[left], done[right]
            if a == bottom or b == top:
                return top
            return b if a == top else _negated(a) if b == bottom else Implies(a, b)
        case Iff(left=left, right=right):
            a, b = done[left], done[right]
            for one, other in ((a, b), (b, a)):
                if one in (top, bottom):
                    return other if one == top else _negated(other)
            return Iff(a, b)
    return node


def substituted(formula: Formula, values: Mapping[str, bool]) -> Formula:
    """The formula with the atoms of ``values`` (by key) replaced by true or false in its
    Boolean skeleton, constants folded (an atom inside a modality is left alone)."""
    done: dict[Formula, Formula] = {}
    for node in boolean_skeleton(formula):
        if isinstance(node, AtomicFormula) and node.key in values:
            done[node] = Top() if values[node.key] else Bottom()
        elif isinstance(node, _CONNECTIVES):
            done[node] = _rebuilt(node, done)
        else:
            done[node] = node
    return done[formula]


def _keys(atoms: Iterable[str], what: str) -> tuple[str, ...]:
    from del_core.syntax.parser import atom_key

    keys: list[str] = []
    for atom in atoms:
        if not isinstance(atom, str):
            raise ModelError(f"{what}: {atom!r} is not a string")
        try:
            key = atom_key(atom)
        except DelError as error:
            raise ModelError(f"{what}: {atom!r} is not an atom: {error}") from None
        if key.endswith("__primed"):
            raise ModelError(f"{what}: {key!r} ends in __primed, which is reserved (relations "
                             "read x' as x__primed)")
        if key in keys:
            raise ModelError(f"{what}: {key!r} listed twice")
        keys.append(key)
    return tuple(keys)


def _event_formula(value: Formula | str, events: frozenset[str], what: str) -> Formula:
    """A formula whose event atoms stand in its Boolean skeleton only."""
    from del_core.syntax.analysis import atom_keys
    from del_core.syntax.printer import to_text

    formula = as_formula(value)
    for node in boolean_skeleton(formula):
        if isinstance(node, (*_CONNECTIVES, AtomicFormula)):
            continue
        inside = sorted(atom_keys(node) & events)
        if inside:
            raise ModelError(f"{what}: event atom {inside[0]!r} inside {to_text(node)} (event "
                             "atoms stand outside modalities: they are the event, not a fact "
                             "anyone believes)")
    return formula


def _over_events(value: Formula | str, events: frozenset[str], what: str, *,
                 primed: bool) -> Formula:
    """A Boolean formula over the event atoms (and, for relations, their primed copies)."""
    from del_core.syntax.analysis import atom_keys
    from del_core.syntax.primed import parse_primed

    text = value if isinstance(value, str) else str(value)
    try:
        formula = parse_primed(text) if primed else as_formula(value)
    except DelError as error:
        raise ModelError(f"{what}: {text!r} does not parse (a primed copy x' follows a plain "
                         f"name): {error}") from None
    for node in formula.walk():
        if not isinstance(node, (AtomicFormula, *_CONNECTIVES)):
            raise ModelError(f"{what}: {text} is not Boolean (atoms and connectives only)")
    for key in sorted(atom_keys(formula)):
        if key.removesuffix("__primed") not in events:
            raise ModelError(f"{what}: {key.replace('__primed', chr(39))!r} is not an event "
                             "atom")
    return formula


@dataclass(frozen=True, eq=False, init=False)
class SymbolicEventModel:
    """What knowledge and belief transformers share; not built directly."""

    agents: tuple[str, ...]
    event_vocabulary: tuple[str, ...]
    law: Formula
    postconditions: Mapping[str, Formula]
    designated: Formula
    belief: Mapping[str, Formula]

    def _init_common(self, agents: Iterable[str], event_vocabulary: Iterable[str],
                     law: Formula | str, postconditions: Mapping[str, Formula | str] | None,
                     designated: Formula | str | None, actual: Iterable[str] | None,
                     belief: Mapping[str, Formula | str] | None) -> frozenset[str]:
        members = _keys(agents, "agents")
        if not members:
            raise ModelError("a symbolic event model needs at least one agent")
        events = _keys(event_vocabulary, "event_vocabulary")
        known = frozenset(events)
        post: dict[str, Formula] = {}
        for atom, value in (postconditions or {}).items():
            key = _keys([atom], "postconditions")[0]
            if key in known:
                raise ModelError(f"postconditions: {key!r} is an event atom (postconditions "
                                 "assign atoms of the structure)")
            post[key] = _event_formula(value, known, f"postconditions.{key}")
        if designated is not None and actual is not None:
            raise ModelError("give designated or actual, not both")
        if actual is not None:
            true = set(_keys(actual, "actual"))
            outside = sorted(true - known)
            if outside:
                raise ModelError(f"actual: {outside[0]!r} is not an event atom")
            literals = tuple(literal(event, event in true) for event in events)
            chosen: Formula = (Top() if not literals else literals[0] if len(literals) == 1
                               else And(literals))
        else:
            chosen = (Top() if designated is None else
                      _over_events(designated, known, "designated", primed=False))
        for agent in belief or {}:
            if agent not in members:
                raise ModelError(f"beliefs: unknown agent {agent!r}")
        object.__setattr__(self, "agents", members)
        object.__setattr__(self, "event_vocabulary", events)
        object.__setattr__(self, "law", _event_formula(law, known, "law"))
        object.__setattr__(self, "postconditions", MappingProxyType(post))
        object.__setattr__(self, "designated", chosen)
        object.__setattr__(self, "belief", MappingProxyType({
            agent: _over_events(value, known, f"belief.{agent}", primed=True)
            for agent, value in (belief or {}).items()}))
        return known

    def changed_atoms(self) -> set[str]:
        """Every atom a postcondition assigns (as ``EventModel.changed_atoms``)."""
        return set(self.postconditions)

    def check_agents(self, agents: Iterable[str]) -> None:
        """An ``UpdateError`` unless the transformer's agents are ``agents`` (a structure's)."""
        from del_core.messages import agents_difference

        difference = agents_difference(self.agents, agents)
        if difference:
            raise UpdateError(difference)

    def knowledge_relation(self, agent: str, events: list[dict[str, bool]]) -> Relation:
        """The agent's relation over the listed events (the explicit event model's)."""
        raise NotImplementedError

    def to_event_model(self) -> EventModel:
        """The explicit event model: an event per valuation of the event atoms where the law
        can hold (precondition: the law with the event atoms fixed), named ``x`` and the
        bits; a ``ModelError`` beyond :data:`MAX_LISTED_EVENT_ATOMS` event atoms."""
        from del_core.models.events import EventModel

        k = len(self.event_vocabulary)
        if k > MAX_LISTED_EVENT_ATOMS:
            raise ModelError(f"a symbolic event model of {k} event atoms has 2^{k} events, "
                             f"more than this lists (2^{MAX_LISTED_EVENT_ATOMS}): apply it to "
                             "a structure (--backend symbolic)")
        events, names, pre, post = [], [], [], []
        for bits in product((False, True), repeat=k):
            values = dict(zip(self.event_vocabulary, bits, strict=True))
            precondition = substituted(self.law, values)
            if precondition == Bottom():
                continue
            events.append(values)
            names.append("x" + "".join("1" if bit else "0" for bit in bits))
            pre.append(precondition)
            post.append({atom: substituted(formula, values)
                         for atom, formula in self.postconditions.items()})
        if not events:
            raise ModelError("the event law holds for no event")

        knowledge = {agent: self.knowledge_relation(agent, events) for agent in self.agents}
        belief = {agent: pairs_where(relation, events)
                  for agent, relation in self.belief.items()}
        designated = [i for i, values in enumerate(events)
                      if substituted(self.designated, values) == Top()]
        if not designated:
            raise ModelError("no event the law allows is designated")
        return EventModel(self.agents, tuple(names), tuple(pre), tuple(post), knowledge,
                          tuple(designated), belief)


def literal(key: str, value: bool) -> Formula:
    """The literal that says the atom ``key`` has ``value``."""
    from del_core.syntax.parser import parse_atom

    atom = parse_atom(key)
    return atom if value else Not(atom)


MAX_LISTED_PAIRS = 1 << 24
"""The most pairs of events a relation formula is evaluated on when events are listed (4,096
events): each agent's relation is a matrix of them."""


def pairs_where(relation: Formula, events: list[dict[str, bool]]) -> Relation:
    """The relation over the listed events where a Boolean formula over event atoms (the event
    at hand) and their primed copies (the event considered, ``x__primed``) holds: evaluated
    once over every pair at a time, one boolean matrix per sub-formula."""
    import numpy as np
    import scipy.sparse as sp

    from del_core.models.relations import SparseRelation

    m = len(events)
    if m * m > MAX_LISTED_PAIRS:
        raise ModelError(f"a relation over {m:,} events has {m * m:,} pairs, more than this "
                         f"lists ({MAX_LISTED_PAIRS:,}): apply the model to a structure "
                         "(--backend symbolic)")
    value: dict[Formula, np.ndarray] = {}
    for node in boolean_skeleton(relation):
        if isinstance(node, AtomicFormula):
            plain = node.key.removesuffix("__primed")
            bits = np.array([event[plain] for event in events], dtype=bool)
            value[node] = bits[None, :] if node.key != plain else bits[:, None]
            continue
        match node:
            case Top() | Bottom():
                value[node] = np.full((1, 1), isinstance(node, Top))
            case Not(operand=operand):
                value[node] = ~value[operand]
            case And(operands=operands):
                value[node] = reduce(np.logical_and, [value[o] for o in operands])
            case Or(operands=operands):
                value[node] = reduce(np.logical_or, [value[o] for o in operands])
            case Implies(left=left, right=right):
                value[node] = ~value[left] | value[right]
            case Iff(left=left, right=right):
                value[node] = value[left] == value[right]
    return SparseRelation(sp.csr_matrix(np.broadcast_to(value[relation], (m, m))))


@dataclass(frozen=True, eq=False, init=False)
class KnowledgeTransformer(SymbolicEventModel):
    """A knowledge transformer: each agent observes some event atoms, and cannot tell apart
    events that agree on them (SMCDEL's KnowTransformer).

    >>> public = KnowledgeTransformer(["a"], [], "p", observables={"a": []})
    >>> public.to_event_model().preconditions
    (Atom('p'),)
    """

    observables: Mapping[str, tuple[str, ...]]

    def __init__(self, agents: Iterable[str], event_vocabulary: Iterable[str],
                 law: Formula | str, *, observables: Mapping[str, Iterable[str]],
                 postconditions: Mapping[str, Formula | str] | None = None,
                 designated: Formula | str | None = None, actual: Iterable[str] | None = None,
                 belief: Mapping[str, Formula | str] | None = None) -> None:
        known = self._init_common(agents, event_vocabulary, law, postconditions, designated,
                                  actual, belief)
        observed: dict[str, tuple[str, ...]] = {}
        for agent in self.agents:
            if agent not in observables:
                raise ModelError(f"observables: agent {agent!r} has none (give [] for an "
                                 "agent who observes nothing of the event)")
            names = _keys(observables[agent], f"observables.{agent}")
            outside = [name for name in names if name not in known]
            if outside:
                raise ModelError(f"observables.{agent}: {outside[0]!r} is not an event atom")
            observed[agent] = names
        for agent in observables:
            if agent not in self.agents:
                raise ModelError(f"observables: unknown agent {agent!r}")
        object.__setattr__(self, "observables", MappingProxyType(observed))

    def knowledge_relation(self, agent: str, events: list[dict[str, bool]]) -> Relation:
        """A partition: events that agree on what the agent observes form a block."""
        import numpy as np

        from del_core.models.relations import Partition

        seen: dict[tuple[bool, ...], int] = {}
        labels = [seen.setdefault(tuple(values[name] for name in self.observables[agent]),
                                  len(seen)) for values in events]
        return Partition(np.array(labels, dtype=np.int64))


@dataclass(frozen=True, eq=False, init=False)
class BeliefTransformer(SymbolicEventModel):
    """A belief transformer: each agent's relation over events is a Boolean formula over the
    event atoms and their primed copies (SMCDEL's belief transformers).

    >>> secret = BeliefTransformer(["a"], ["x"], "x <-> p", relations={"a": "!x'"})
    >>> [str(pre) for pre in secret.to_event_model().preconditions]
    ['!p', 'p']
    """

    relations: Mapping[str, Formula]

    def __init__(self, agents: Iterable[str], event_vocabulary: Iterable[str],
                 law: Formula | str, *, relations: Mapping[str, Formula | str],
                 postconditions: Mapping[str, Formula | str] | None = None,
                 designated: Formula | str | None = None, actual: Iterable[str] | None = None,
                 belief: Mapping[str, Formula | str] | None = None) -> None:
        known = self._init_common(agents, event_vocabulary, law, postconditions, designated,
                                  actual, belief)
        given: dict[str, Formula] = {}
        for agent in self.agents:
            if agent not in relations:
                raise ModelError(f"relations: agent {agent!r} has none")
            given[agent] = _over_events(relations[agent], known, f"relations.{agent}",
                                        primed=True)
        for agent in relations:
            if agent not in self.agents:
                raise ModelError(f"relations: unknown agent {agent!r}")
        object.__setattr__(self, "relations", MappingProxyType(given))

    def knowledge_relation(self, agent: str, events: list[dict[str, bool]]) -> Relation:
        """The pairs of listed events where the agent's relation formula holds."""
        return pairs_where(self.relations[agent], events)
