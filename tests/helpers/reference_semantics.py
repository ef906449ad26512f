"""A small, obviously correct reference evaluator for the formulas of formulas.md.

Worlds are plain hashable values, relations are dictionaries from a world to the set of its
successors, and every operator is one function written straight from its truth condition with
loops, sets and recursion. It is slow on purpose: the fast checker is tested against it.

The product update M ⊗ E of models.md has its own section (``reference_product``, the one
reference product update); the dynamic operators call it and nothing else of the library's
update code. ``PlainModel`` writes a model with names everywhere (``plain_model``,
``kripke_model``) and ``reference_product_update`` is the same product in that form. The example
model and event model of the model-file specification close the module (``SPEC_MODEL``,
``SPEC_EVENT_MODEL``).

Usage (tests/helpers is on pytest's pythonpath)::

    from reference_semantics import evaluate
    evaluate(model, world, formula, event_models={"E": event_model})
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping
from dataclasses import dataclass

import numpy as np

from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Relation, SparseRelation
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
)

World = Hashable
Successors = dict[World, frozenset[World]]


@dataclass(frozen=True)
class ReferenceModel:
    """Worlds, the atoms true at each, and per agent the successors of each world under the
    knowledge and the belief relation (every agent has both: belief defaults to knowledge)."""

    worlds: tuple[World, ...]
    valuation: Mapping[World, frozenset[str]]
    knowledge: Mapping[str, Successors]
    belief: Mapping[str, Successors]


def from_kripke(model: KripkeModel) -> ReferenceModel:
    """The reference form of a Kripke model; worlds are its indices 0..n-1."""
    worlds = tuple(range(model.n_worlds))

    def successors(relation) -> Successors:
        return {w: frozenset(int(v) for v in relation.successors(w)) for w in worlds}

    return ReferenceModel(
        worlds=worlds,
        valuation={w: frozenset(model.true_atoms(w)) for w in worlds},
        knowledge={a: successors(model.knowledge_relation(a)) for a in model.agents},
        belief={a: successors(model.belief_relation(a)) for a in model.agents},
    )


def evaluate(model: KripkeModel | ReferenceModel, world: World, formula: Formula,
             event_models: Mapping[str, EventModel] | None = None) -> bool:
    """M, w ⊨ φ, straight from the truth conditions."""
    reference = from_kripke(model) if isinstance(model, KripkeModel) else model
    return _holds(reference, world, formula, dict(event_models or {}))


def extension(model: KripkeModel, formula: Formula,
              event_models: Mapping[str, EventModel] | None = None) -> list[bool]:
    """The truth value of φ at each world of a Kripke model, in index order."""
    reference = from_kripke(model)
    return [_holds(reference, w, formula, dict(event_models or {})) for w in reference.worlds]


def _holds(model: ReferenceModel, w: World, formula: Formula, events: dict) -> bool:
    handler = _HANDLERS.get(type(formula))
    if handler is None:
        if isinstance(formula, AtomicFormula):
            return formula.key in model.valuation[w]
        raise TypeError(f"no reference semantics for {type(formula).__name__}")
    return handler(model, w, formula, events)


def _knowledge(model: ReferenceModel, agent: str) -> Successors:
    if agent not in model.knowledge:
        raise KeyError(agent)
    return model.knowledge[agent]


def _belief(model: ReferenceModel, agent: str) -> Successors:
    if agent not in model.belief:
        raise KeyError(agent)
    return model.belief[agent]


# -- static operators ---------------------------------------------------------------------------


def _top(model, w, formula, events):
    return True


def _bottom(model, w, formula, events):
    return False


def _not(model, w, formula, events):
    return not _holds(model, w, formula.operand, events)


def _and(model, w, formula, events):
    return all(_holds(model, w, operand, events) for operand in formula.operands)


def _or(model, w, formula, events):
    return any(_holds(model, w, operand, events) for operand in formula.operands)


def _implies(model, w, formula, events):
    return (not _holds(model, w, formula.left, events)) or _holds(model, w, formula.right, events)


def _iff(model, w, formula, events):
    return _holds(model, w, formula.left, events) == _holds(model, w, formula.right, events)


def _knows(model, w, formula, events):
    """K_a φ: φ at every world a considers possible from w."""
    return all(_holds(model, v, formula.operand, events)
               for v in _knowledge(model, formula.agent)[w])


def _believes(model, w, formula, events):
    """B_a φ: φ at every world of a's belief relation from w."""
    return all(_holds(model, v, formula.operand, events) for v in _belief(model, formula.agent)[w])


def _knows_whether(model, w, formula, events):
    """Kw_a φ: K_a φ or K_a ¬φ."""
    successors = _knowledge(model, formula.agent)[w]
    knows_it = all(_holds(model, v, formula.operand, events) for v in successors)
    knows_not = all(not _holds(model, v, formula.operand, events) for v in successors)
    return knows_it or knows_not


def _everybody_knows(model, w, formula, events):
    """E_G φ: every agent of G knows φ."""
    return all(
        all(_holds(model, v, formula.operand, events) for v in _knowledge(model, agent)[w])
        for agent in formula.group
    )


def _distributed_knowledge(model, w, formula, events):
    """D_G φ: φ at every world that every agent of G considers possible from w."""
    common = None
    for agent in formula.group:
        successors = set(_knowledge(model, agent)[w])
        common = successors if common is None else common & successors
    return all(_holds(model, v, formula.operand, events) for v in common)


def _reachable(model: ReferenceModel, w: World, relations: list[Successors]) -> set[World]:
    """The worlds at the end of a path of one step or more from w (breadth-first)."""
    reached: set[World] = set()
    frontier = [v for relation in relations for v in relation[w]]
    while frontier:
        v = frontier.pop()
        if v in reached:
            continue
        reached.add(v)
        frontier.extend(u for relation in relations for u in relation[v])
    return reached


def _common_knowledge(model, w, formula, events):
    """C_G φ: φ along every path of one step or more of the group's knowledge relations."""
    relations = [_knowledge(model, agent) for agent in formula.group]
    return all(_holds(model, v, formula.operand, events) for v in _reachable(model, w, relations))


def _common_belief(model, w, formula, events):
    """CB_G φ: φ along every path of one step or more of the group's belief relations."""
    relations = [_belief(model, agent) for agent in formula.group]
    return all(_holds(model, v, formula.operand, events) for v in _reachable(model, w, relations))


# -- announcements ------------------------------------------------------------------------------


def _restricted(model: ReferenceModel, formula: Formula, events: dict) -> ReferenceModel:
    """The sub-model on the worlds where the formula holds."""
    kept = tuple(v for v in model.worlds if _holds(model, v, formula, events))
    keep = set(kept)

    def restrict(relations: Mapping[str, Successors]) -> dict[str, Successors]:
        return {a: {v: frozenset(u for u in succ[v] if u in keep) for v in kept}
                for a, succ in relations.items()}

    return ReferenceModel(kept, {v: model.valuation[v] for v in kept},
                          restrict(model.knowledge), restrict(model.belief))


def _announcement(model, w, formula, events):
    """[!φ]ψ: φ false at w, or ψ true at w after restricting to the φ-worlds."""
    if not _holds(model, w, formula.announced, events):
        return True
    return _holds(_restricted(model, formula.announced, events), w, formula.operand, events)


def _announcement_dual(model, w, formula, events):
    """<!φ>ψ: φ true at w and ψ true at w after announcing it."""
    if not _holds(model, w, formula.announced, events):
        return False
    return _holds(_restricted(model, formula.announced, events), w, formula.operand, events)


# -- event updates ------------------------------------------------------------------------------


def _quantified_events(event_model: EventModel, formula) -> list[int]:
    if formula.event is None:
        return list(event_model.designated)
    return [event_model.event_names.index(formula.event)]


def _event_update(model, w, formula, events):
    """[E:e]ψ / [E]ψ: ψ at (w, e) for each quantified event e executable at w."""
    event_model = events[formula.model]
    product = reference_product(model, event_model, events)
    return all(_holds(product, (w, e), formula.operand, events)
               for e in _quantified_events(event_model, formula) if (w, e) in product.valuation)


def _event_update_dual(model, w, formula, events):
    """<E:e>ψ / <E>ψ: some quantified event e executable at w with ψ at (w, e)."""
    event_model = events[formula.model]
    product = reference_product(model, event_model, events)
    return any(_holds(product, (w, e), formula.operand, events)
               for e in _quantified_events(event_model, formula) if (w, e) in product.valuation)


_HANDLERS = {
    Top: _top,
    Bottom: _bottom,
    Not: _not,
    And: _and,
    Or: _or,
    Implies: _implies,
    Iff: _iff,
    Knows: _knows,
    Believes: _believes,
    KnowsWhether: _knows_whether,
    EverybodyKnows: _everybody_knows,
    DistributedKnowledge: _distributed_knowledge,
    CommonKnowledge: _common_knowledge,
    CommonBelief: _common_belief,
    Announcement: _announcement,
    AnnouncementDual: _announcement_dual,
    EventUpdate: _event_update,
    EventUpdateDual: _event_update_dual,
}


# -- the reference product update (models.md, "Product update M ⊗ E") ---------------------------


def _event_successors(relation, n_events: int) -> Successors:
    return {e: frozenset(int(f) for f in relation.successors(e)) for e in range(n_events)}


def reference_product(model: KripkeModel | ReferenceModel, event_model: EventModel,
                      event_models: Mapping[str, EventModel] | None = None) -> ReferenceModel:
    """M ⊗ E over the pairs (w, e) with M, w ⊨ pre(e): (w, e) R_a (v, f) iff w R_a v and e R_a f
    (knowledge and belief separately); the valuation at (w, e) follows post(e) evaluated at w.
    Worlds are the pairs themselves."""
    base = from_kripke(model) if isinstance(model, KripkeModel) else model
    events = dict(event_models or {})
    n_events = event_model.n_events
    pairs = tuple((w, e) for w in base.worlds for e in range(n_events)
                  if _holds(base, w, event_model.preconditions[e], events))
    valuation = {}
    for w, e in pairs:
        true_atoms = set(base.valuation[w])
        for atom, assigned in event_model.postconditions[e].items():
            if _holds(base, w, assigned, events):
                true_atoms.add(atom)
            else:
                true_atoms.discard(atom)
        valuation[(w, e)] = frozenset(true_atoms)

    def multiply(world_relation: Successors, event_relation: Successors) -> Successors:
        return {(w, e): frozenset((v, f) for (v, f) in pairs
                                  if v in world_relation[w] and f in event_relation[e])
                for (w, e) in pairs}

    knowledge = {a: multiply(base.knowledge[a],
                             _event_successors(event_model.knowledge_relation(a), n_events))
                 for a in base.knowledge}
    belief = {a: multiply(base.belief[a],
                          _event_successors(event_model.belief_relation(a), n_events))
              for a in base.belief}
    return ReferenceModel(pairs, valuation, knowledge, belief)


# -- plain models: names everywhere, relations as sets of name pairs ------------------------------


Pairs = frozenset[tuple[str, str]]


@dataclass(frozen=True)
class PlainModel:
    """A Kripke model as plain Python values (names everywhere, no arrays)."""

    agents: tuple[str, ...]
    worlds: tuple[str, ...]
    true_atoms: dict[str, frozenset[str]]
    knowledge: dict[str, Pairs]
    belief: dict[str, Pairs]
    designated: frozenset[str]

    def belief_or_knowledge(self, agent: str) -> Pairs:
        return self.belief.get(agent, self.knowledge[agent])


def _pairs(relation: Relation, names: tuple[str, ...]) -> Pairs:
    return frozenset(
        (names[w], names[int(v)]) for w in range(len(names)) for v in relation.successors(w)
    )


def plain_model(model: KripkeModel) -> PlainModel:
    """The KripkeModel as plain values."""
    names = model.world_names
    return PlainModel(
        agents=model.agents,
        worlds=names,
        true_atoms={names[w]: frozenset(model.true_atoms(w)) for w in range(len(names))},
        knowledge={a: _pairs(model.knowledge[a], names) for a in model.agents},
        belief={a: _pairs(model.belief[a], names) for a in model.belief},
        designated=frozenset(names[w] for w in model.designated),
    )


def kripke_model(plain: PlainModel) -> KripkeModel:
    """The plain model as a KripkeModel (every relation sparse)."""
    index = {name: k for k, name in enumerate(plain.worlds)}
    atoms = tuple(sorted({atom for atoms in plain.true_atoms.values() for atom in atoms}))
    valuation = np.array([[atom in plain.true_atoms[w] for atom in atoms] for w in plain.worlds],
                         dtype=bool).reshape(len(plain.worlds), len(atoms))

    def relation(pairs: Pairs) -> SparseRelation:
        return SparseRelation.from_edges([(index[w], index[v]) for w, v in pairs],
                                         len(plain.worlds))

    return KripkeModel(
        agents=plain.agents,
        world_names=plain.worlds,
        atoms=atoms,
        valuation=valuation,
        knowledge={a: relation(plain.knowledge[a]) for a in plain.agents},
        designated=tuple(index[w] for w in plain.designated),
        belief={a: relation(pairs) for a, pairs in plain.belief.items()},
    )


def reference_model(plain: PlainModel) -> ReferenceModel:
    """The plain model in the reference evaluator's form (worlds are the names)."""

    def successors(pairs: Pairs) -> dict[str, frozenset[str]]:
        found: dict[str, set[str]] = {w: set() for w in plain.worlds}
        for w, v in pairs:
            found[w].add(v)
        return {w: frozenset(targets) for w, targets in found.items()}

    return ReferenceModel(
        worlds=plain.worlds,
        valuation=plain.true_atoms,
        knowledge={a: successors(plain.knowledge[a]) for a in plain.agents},
        belief={a: successors(plain.belief_or_knowledge(a)) for a in plain.agents},
    )


def reference_product_update(plain: PlainModel, event_model: EventModel) -> PlainModel:
    """M ⊗ E as plain values: :func:`reference_product` (the one reference product update) on
    the plain model, its pairs (w, e) named ``w.e`` in the order of w, then e; an agent has a
    belief relation in the product when it has one in M or in E; designated: the pairs of
    designated worlds and designated events."""
    product = reference_product(reference_model(plain), event_model)
    events = event_model.event_names

    def name(pair: tuple[str, int]) -> str:
        return f"{pair[0]}.{events[pair[1]]}"

    def pairs(successors: Successors) -> Pairs:
        return frozenset((name(w), name(v)) for w, targets in successors.items() for v in targets)

    order = {w: k for k, w in enumerate(plain.worlds)}
    worlds = sorted(product.worlds, key=lambda pair: (order[pair[0]], pair[1]))
    designated_events = set(event_model.designated)
    return PlainModel(
        agents=plain.agents,
        worlds=tuple(name(pair) for pair in worlds),
        true_atoms={name(pair): product.valuation[pair] for pair in worlds},
        knowledge={a: pairs(product.knowledge[a]) for a in plain.agents},
        belief={a: pairs(product.belief[a]) for a in plain.agents
                if a in plain.belief or a in event_model.belief},
        designated=frozenset(name((w, e)) for w, e in worlds
                             if w in plain.designated and e in designated_events),
    )


# -- the example model and event model of the model-file specification, as Python dicts ---------

SPEC_MODEL = {
    "agents": ["a", "b"],
    "worlds": {"w0": ["p", "track(A1,p11_1)"], "w1": ["p"], "w2": []},
    "relations": {
        "a": {"partition": [["w0", "w1"], ["w2"]]},
        "b": {"edges": [["w0", "w0"], ["w0", "w2"], ["w1", "w1"], ["w2", "w2"]]},
    },
    "beliefs": {"a": {"edges": [["w0", "w1"], ["w1", "w1"], ["w2", "w2"]]}},
    "designated": ["w0"],
}
SPEC_EVENT_MODEL = {
    "agents": ["a", "b"],
    "events": {"e0": {"pre": "p", "post": {"q": "false"}}, "e1": {"pre": "true"}},
    "relations": {"a": {"partition": [["e0", "e1"]]}, "b": {"partition": [["e0"], ["e1"]]}},
    "designated": ["e0"],
}
