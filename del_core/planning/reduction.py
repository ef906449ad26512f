"""The reduction of a search state, ``contract(generated_submodel(model))``, computed on Python
lists when the model is small.

A plan search reduces every state it generates, and those models have a few dozen worlds: the
vectorised submodel, refinement and quotient (built for models of millions of worlds) then cost
a few numpy calls each per world-sized array, which is most of a state's time. Here the worlds
the designated ones reach are found by a breadth-first search over successor lists, the largest
bisimulation by partition refinement over Python sets, and one model is built at the end. The
result is the same model: the same worlds in the same order (a class of bisimilar worlds
stands where its first world stood, named after its smallest member name), the same valuation
rows, relations and designated worlds.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> coin = KripkeModel(("a",), ("h", "t", "h2", "x"), ("p",),
...                    np.array([[True], [False], [True], [True]]),
...                    {"a": Partition.from_blocks([[0, 1, 2], [3]], 4)}, (0,))
>>> small = reduced(coin)
>>> small.world_names, small.knowledge["a"]
(('h', 't'), Partition(blocks=[[0, 1]]))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.models.submodels import generated_submodel
from del_core.semantics.bisimulation import contract

__all__ = ["SMALL", "Reduction", "reduced", "reduction"]

SMALL = 256
"""Models with at most this many worlds are reduced here; larger ones by the vectorised
:func:`~del_core.models.submodels.generated_submodel` and
:func:`~del_core.semantics.bisimulation.contract`."""


def _successor_lists(relation: Relation) -> list[list[int]]:
    """Each world's successors, sorted."""
    if isinstance(relation, Partition):
        labels = relation.labels.tolist()
        members: list[list[int]] = [[] for _ in range(relation.n_blocks)]
        for world, label in enumerate(labels):
            members[label].append(world)
        return [members[label] for label in labels]
    indptr, indices = relation.compressed()
    bounds, targets = indptr.tolist(), indices.tolist()
    return [targets[bounds[w]:bounds[w + 1]] for w in range(len(bounds) - 1)]


def _reached(designated: tuple[int, ...], successors: list[list[list[int]]]) -> list[int]:
    """The designated worlds and every world reachable from them, in world order."""
    seen = set(designated)
    frontier = list(designated)
    while frontier:
        world = frontier.pop()
        for lists in successors:
            for target in lists[world]:
                if target not in seen:
                    seen.add(target)
                    frontier.append(target)
    return sorted(seen)


def _numbered(signatures: list) -> tuple[list[int], int]:
    """A class per position, equal signatures one class, numbered by first appearance."""
    number: dict = {}
    classes = [number.setdefault(signature, len(number)) for signature in signatures]
    return classes, len(number)


def _bisimulation(rows: list[tuple], successors: list[list[list[int]]]) -> tuple[list[int], int]:
    """The classes of the largest bisimulation (numbered by first world) of worlds with these
    valuation rows and successor lists (positions 0..n-1)."""
    classes, count = _numbered(rows)
    while count < len(rows):
        refined, refined_count = _numbered([
            (classes[w], *(frozenset([classes[v] for v in lists[w]]) for lists in successors))
            for w in range(len(rows))])
        if refined_count == count:
            break
        classes, count = refined, refined_count
    return classes, count


def _quotient(relation: Relation, lists: list[list[int]], classes: list[int], count: int
              ) -> tuple[Relation, list[list[int]]]:
    """The relation between classes, X R Y iff some member of X relates to some member of Y,
    and its successor lists, from ``lists``: the successors (positions among the kept worlds)
    of each class's first member. Every member of a class of a bisimulation relates to the
    same classes, so the first one's are the class's. A partition stays a partition: each
    class's successors are the classes meeting its block, named after the smallest of them."""
    rows = [sorted({classes[v] for v in successors}) for successors in lists]
    if isinstance(relation, Partition):
        number: dict[int, int] = {}  # the smallest classes, renumbered by first appearance
        labels = [number.setdefault(row[0], len(number)) for row in rows]
        return Partition.from_canonical_labels(np.array(labels, dtype=np.int64)), rows
    bounds, indices = [0], []
    for row in rows:
        indices += row
        bounds.append(len(indices))
    return SparseRelation.from_canonical_rows(np.array(bounds, dtype=np.int32),
                                              np.array(indices, dtype=np.int32), count), rows


@dataclass(frozen=True, eq=False)
class Reduction:
    """The parts of ``contract(generated_submodel(model))`` (:func:`reduced` makes the model of
    them), and each of its relations' successor lists, by the relation's id."""

    names: tuple[str, ...]
    valuation: np.ndarray
    knowledge: dict[str, Relation]
    belief: dict[str, Relation]
    designated: tuple[int, ...]
    successors: dict[int, list[list[int]]]


def _vectorised(model: KripkeModel) -> Reduction:
    """The reduction of a large model, by the vectorised submodel and contraction."""
    small = contract(generated_submodel(model))
    relations = (*small.knowledge.values(), *small.belief.values())
    return Reduction(small.world_names, small.valuation, dict(small.knowledge),
                     dict(small.belief), small.designated,
                     {id(r): _successor_lists(r) for r in relations})


def reduction(model: KripkeModel) -> Reduction:
    """The parts of ``contract(generated_submodel(model))``, computed on Python lists for a
    model of at most :data:`SMALL` worlds."""
    if model.n_worlds > SMALL:
        return _vectorised(model)
    distinct = list({id(relation): relation for agent in model.agents for relation in
                     (model.knowledge[agent], model.belief_relation(agent))}.values())
    everywhere = [_successor_lists(relation) for relation in distinct]
    kept = _reached(model.designated, everywhere)
    position = {world: index for index, world in enumerate(kept)}
    successors = [[[position[v] for v in lists[w]] for w in kept] for lists in everywhere]
    classes, count = _bisimulation(list(map(tuple, model.valuation[kept].tolist())),
                                   successors)
    first: list[int] = []
    names: list[str] = []
    for index, label in enumerate(classes):
        name = model.world_names[kept[index]]
        if label == len(first):
            first.append(index)
            names.append(name)
        elif name < names[label]:
            names[label] = name
    quotient = {id(relation): _quotient(relation, [lists[w] for w in first], classes, count)
                for relation, lists in zip(distinct, successors, strict=True)}
    return Reduction(
        tuple(names), model.valuation[[kept[w] for w in first]],
        {a: quotient[id(r)][0] for a, r in model.knowledge.items()},
        {a: quotient[id(r)][0] for a, r in model.belief.items()},
        tuple(sorted({classes[position[w]] for w in model.designated})),
        {id(relation): lists for relation, lists in quotient.values()})


def reduced(model: KripkeModel) -> KripkeModel:
    """``contract(generated_submodel(model))``, computed on Python lists for a model of at
    most :data:`SMALL` worlds."""
    parts = reduction(model)
    return KripkeModel(model.agents, parts.names, model.atoms, parts.valuation, parts.knowledge,
                       parts.designated, parts.belief)
