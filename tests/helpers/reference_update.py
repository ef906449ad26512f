"""A naive reference product update, straight from models.md, in plain Python sets and loops.

Models here are ``PlainModel`` values: world names, the set of atoms true at each world, the
relations as sets of name pairs. ``reference_product_update`` builds M ⊗ E pair by pair:

- worlds: the pairs (w, e) with M, w ⊨ pre(e), named ``w.e``, ordered by w, then e;
- (w, e) R_a (v, f) iff w R_a v and e R_a f, for knowledge and, separately, for belief (an agent
  with a belief relation in M or E gets one: its belief-or-knowledge relation in each);
- the atoms true at (w, e): those of w, each atom of post(e) set to its formula's value at w;
- designated: the pairs of designated worlds and designated events.

Formulas are evaluated in the model before the update by ``holds(model, world, formula)`` on
the ``reference_semantics.ReferenceModel`` form of the plain model (worlds are the names); the
default is that module's reference evaluator.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from reference_semantics import ReferenceModel, evaluate

from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Relation, SparseRelation
from del_core.syntax.formula import Formula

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


def reference_product_update(
    plain: PlainModel,
    event_model: EventModel,
    holds: Callable[[ReferenceModel, str, Formula], bool] = evaluate,
) -> PlainModel:
    """M ⊗ E over every pair (w, e) with M, w ⊨ pre(e), by the definition, pair by pair."""
    before = reference_model(plain)
    events = event_model.event_names
    event_knowledge = {a: _pairs(event_model.knowledge[a], events) for a in event_model.agents}
    event_belief = {a: _pairs(event_model.belief_relation(a), events) for a in event_model.agents}
    pairs = [
        (w, e) for w in plain.worlds for k, e in enumerate(events)
        if holds(before, w, event_model.preconditions[k])
    ]

    def name(pair: tuple[str, str]) -> str:
        return f"{pair[0]}.{pair[1]}"

    true_atoms = {}
    for w, e in pairs:
        atoms = set(plain.true_atoms[w])
        for atom, value in event_model.postconditions[event_model.event(e)].items():
            if holds(before, w, value):
                atoms.add(atom)
            else:
                atoms.discard(atom)
        true_atoms[name((w, e))] = frozenset(atoms)

    def product(world_pairs: Pairs, event_pairs: Pairs) -> Pairs:
        return frozenset(
            (name(first), name(second)) for first in pairs for second in pairs
            if (first[0], second[0]) in world_pairs and (first[1], second[1]) in event_pairs
        )

    designated_events = {events[e] for e in event_model.designated}
    return PlainModel(
        agents=plain.agents,
        worlds=tuple(name(pair) for pair in pairs),
        true_atoms=true_atoms,
        knowledge={a: product(plain.knowledge[a], event_knowledge[a]) for a in plain.agents},
        belief={
            a: product(plain.belief_or_knowledge(a), event_belief[a])
            for a in plain.agents if a in plain.belief or a in event_model.belief
        },
        designated=frozenset(
            name((w, e)) for w, e in pairs if w in plain.designated and e in designated_events
        ),
    )
