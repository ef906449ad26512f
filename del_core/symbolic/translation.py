"""Translations between explicit Kripke models and structures.

``to_symbolic(M)`` describes a model by a structure with the same answers: the vocabulary is
M's atoms; worlds that share a valuation are told apart by hidden *copy bits*. An S5 model whose
every partition is "agree on some atoms" becomes a :class:`KnowledgeStructure` with those atoms
as observables; any other partition adds hidden bits that number the agent's blocks, which it
observes. A model with a relation that is not a partition (K, KD45, ...) becomes a
:class:`BeliefStructure` whose relations list the model's edges over primed twins. Belief
relations become belief relations. The states of the law are exactly the codes of M's worlds.

``to_explicit(F)`` lists a structure's worlds (below a size budget) and builds the Kripke
model: partitions from observables, edges from relations, worlds named as the structure names
them (``w110``).

>>> from del_core.models.builders import from_observations
>>> model = from_observations({"a": ["p"], "b": ["q"]}, ["p", "q"], actual={"p"})
>>> structure = to_symbolic(model)
>>> type(structure).__name__, dict(structure.observables), structure.hidden
('KnowledgeStructure', {'a': ('p',), 'b': ('q',)}, ())
>>> to_explicit(structure) == model
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from del_core.budget import check_worlds
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.symbolic.manager import declare, fresh_names, manager, primed, state_cube
from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure, Structure

__all__ = ["Translation", "to_explicit", "to_symbolic", "translate"]


@dataclass(frozen=True, eq=False)
class Translation:
    """A model's structure and the state that stands for each of its worlds."""

    structure: Structure
    states: tuple[dict[str, bool], ...]


def _bits(names: tuple[str, ...], numbers: np.ndarray) -> np.ndarray:
    """Row w: the bits of ``numbers[w]`` on ``names`` (highest first)."""
    shifts = len(names) - 1 - np.arange(len(names))
    return ((numbers[:, None] >> shifts) & 1).astype(bool)


def _observed_atoms(partition: Partition, valuation: np.ndarray) -> list[int] | None:
    """The atoms constant on every block, if agreeing on them is exactly the partition."""
    labels = partition.labels
    constant = [k for k in range(valuation.shape[1])
                if _constant_on_blocks(labels, valuation[:, k])]
    rows = valuation[:, constant]
    induced = Partition(np.unique(rows, axis=0, return_inverse=True)[1].reshape(-1)
                        if constant else np.zeros(len(labels), dtype=np.int64))
    return constant if induced == partition else None


def _constant_on_blocks(labels: np.ndarray, column: np.ndarray) -> bool:
    ones = np.bincount(labels, weights=column)
    sizes = np.bincount(labels)
    return bool(np.all((ones == 0) | (ones == sizes)))


def translate(model: KripkeModel) -> Translation:
    """The structure of ``model`` and each world's state (see the module's text)."""
    atoms = model.atoms
    declare(atoms)
    valuation = np.asarray(model.valuation, dtype=bool)
    n = model.n_worlds
    _, groups = np.unique(valuation, axis=0, return_inverse=True)
    groups = groups.reshape(-1)
    copy_number = np.zeros(n, dtype=np.int64)
    seen: dict[int, int] = {}
    for world, group in enumerate(groups.tolist()):
        copy_number[world] = seen.get(group, 0)
        seen[group] = copy_number[world] + 1
    copies = fresh_names("copy", int(copy_number.max()).bit_length()) if n else ()
    columns = [valuation, _bits(copies, copy_number)]
    names: list[str] = [*atoms, *copies]
    s5 = all(isinstance(model.knowledge_relation(a), Partition) for a in model.agents)
    observables: dict[str, tuple[str, ...]] = {}
    if s5:
        for agent in model.agents:
            partition = model.knowledge_relation(agent)
            assert isinstance(partition, Partition)
            observed = _observed_atoms(partition, valuation)
            if observed is not None:
                observables[agent] = tuple(atoms[k] for k in observed)
                continue
            labels = fresh_names(f"{agent}_", max(partition.n_blocks - 1, 0).bit_length())
            columns.append(_bits(labels, partition.labels))
            names.extend(labels)
            observables[agent] = labels
    table = np.hstack(columns) if columns else np.zeros((n, 0), dtype=bool)
    states = tuple({name: bool(value) for name, value in zip(names, row, strict=True)}
                   for row in table.tolist())
    bdd = manager()
    codes = [state_cube(state) for state in states]
    law = _disjunction(codes)
    designated = _disjunction([codes[w] for w in model.designated])
    hidden = tuple(names[len(atoms):])
    primed_codes = [bdd.let({v: primed(v) for v in names}, code) for code in codes]

    def relation_function(relation: Relation) -> object:
        matrix = relation.to_csr()
        result = bdd.false
        for world in range(n):
            targets = matrix.indices[matrix.indptr[world]:matrix.indptr[world + 1]]
            if len(targets):
                result |= codes[world] & _disjunction([primed_codes[int(t)] for t in targets])
        return result

    belief = {agent: relation_function(model.belief[agent]) for agent in model.agents
              if agent in model.belief}
    structure: Structure
    if s5:
        structure = KnowledgeStructure(atoms, law, observables, hidden=hidden,
                                       designated=designated, belief=belief)
    else:
        relations = {agent: relation_function(model.knowledge_relation(agent))
                     for agent in model.agents}
        structure = BeliefStructure(atoms, law, relations, hidden=hidden,
                                    designated=designated, belief=belief)
    return Translation(structure, states)


def _disjunction(items: list) -> object:
    bdd = manager()
    while len(items) > 1:
        items = [items[k] | items[k + 1] if k + 1 < len(items) else items[k]
                 for k in range(0, len(items), 2)]
    return items[0] if items else bdd.false


def to_symbolic(model: KripkeModel) -> Structure:
    """The structure that describes ``model`` (a knowledge structure for S5 models, a belief
    structure otherwise); formulas have the same answers at corresponding worlds."""
    return translate(model).structure


def to_explicit(structure: Structure, *, max_worlds: int | None = None) -> KripkeModel:
    """The Kripke model a structure describes, its worlds named as the structure names them,
    in binary order; refused with a ``ModelTooLargeError`` above the world budget."""
    check_worlds(structure.n_worlds, "the structure's explicit model", max_worlds)
    bdd = manager()
    states = list(structure.states())
    variables = structure.variables
    table = np.array([[state[v] for v in variables] for state in states],
                     dtype=bool).reshape(len(states), len(variables))
    names = tuple(structure.world_name(state) for state in states)
    index = {row: k for k, row in enumerate(map(tuple, table.tolist()))}

    def edges(relation: object) -> SparseRelation:
        both = list(variables) + [primed(v) for v in variables]
        law_twice = structure.law & bdd.let({v: primed(v) for v in variables}, structure.law)
        pairs = []
        for pick in bdd.pick_iter(law_twice & relation, care_vars=set(both)):
            source = index[tuple(pick[v] for v in variables)]
            target = index[tuple(pick[primed(v)] for v in variables)]
            pairs.append((source, target))
        return SparseRelation.from_edges(pairs, len(states))

    knowledge: dict[str, Relation] = {}
    for agent in structure.agents:
        if isinstance(structure, KnowledgeStructure):
            observed = [variables.index(v) for v in structure.observables[agent]]
            rows = table[:, observed]
            labels = (np.unique(rows, axis=0, return_inverse=True)[1].reshape(-1)
                      if observed and len(states) else np.zeros(len(states), dtype=np.int64))
            knowledge[agent] = Partition(labels)
        else:
            knowledge[agent] = edges(structure.knowledge_relation(agent))
    belief = {agent: edges(relation) for agent, relation in structure.belief.items()}
    designated = [k for k, state in enumerate(states)
                  if bdd.let(state, structure.designated) == bdd.true]
    return KripkeModel(agents=structure.agents, world_names=names,
                       atoms=structure.vocabulary, valuation=table[:, :len(structure.vocabulary)],
                       knowledge=knowledge, designated=designated, belief=belief)

