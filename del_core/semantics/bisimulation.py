"""Bisimulation: the largest bisimulation of a Kripke model, its contraction, and bisimilarity
of worlds across two models.

Two worlds are bisimilar when they agree on every atom and, for every relation of every agent
(knowledge and belief alike), each successor of one is matched by a bisimilar successor of the
other. The largest bisimulation is found by partition refinement: start from the classes of equal
valuations and split every class by the *signature* of its worlds (the set of current classes
among each relation's successors) until no class splits. Each round is a handful of sorts over the
worlds and edges, with no Python loop over worlds; signatures are compared through a 64-bit hash
that is then checked exactly, so a hash collision can never merge two worlds that differ.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> model = KripkeModel(
...     agents=("a",),
...     world_names=("w0", "w1", "w2"),
...     atoms=("p",),
...     valuation=np.array([[True], [True], [False]]),
...     knowledge={"a": Partition.total(3)},
...     designated=(1,),
... )
>>> bisimulation_classes(model).tolist()
[0, 0, 1]
>>> small = contract(model)
>>> small.world_names, [small.world_names[w] for w in small.designated]
(('w0', 'w2'), ['w0'])
>>> bisimilar(model, "w1", small, "w0")
True
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from del_core.errors import ModelError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation

__all__ = ["bisimulation_classes", "contract", "bisimilar", "bisimilar_models"]

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX_1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX_2 = np.uint64(0x94D049BB133111EB)


# -- hashing with exact confirmation ----------------------------------------------------------

def _pseudo_random_weights(count: int) -> np.ndarray:
    """``count`` well-mixed 64-bit words (splitmix64 of 1..count): the weights whose sums hash
    sets of classes and whose combinations hash rows of ids."""
    state = np.arange(1, count + 1, dtype=np.uint64) * _GOLDEN
    state ^= state >> np.uint64(30)
    state *= _MIX_1
    state ^= state >> np.uint64(27)
    state *= _MIX_2
    state ^= state >> np.uint64(31)
    return state


def _group(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Group equal keys: a group id per position (0..g-1 in key order) and one member of every
    group (a sort, cheaper than ``np.unique`` with its index and inverse)."""
    order = np.argsort(keys)
    ordered = keys[order]
    starts = np.ones(keys.size, dtype=bool)
    np.not_equal(ordered[1:], ordered[:-1], out=starts[1:])
    ids = np.empty(keys.size, dtype=np.int64)
    ids[order] = np.cumsum(starts) - 1
    return ids, order[starts]


def _distinct(keys: np.ndarray) -> np.ndarray:
    """The distinct keys, sorted."""
    ordered = np.sort(keys)
    keep = np.ones(ordered.size, dtype=bool)
    np.not_equal(ordered[1:], ordered[:-1], out=keep[1:])
    return ordered[keep]


def _rank_sets(owner: np.ndarray, element: np.ndarray, n_owners: int, weights: np.ndarray
               ) -> np.ndarray:
    """An id per owner, equal for two owners exactly when their sets of elements are equal.

    ``(owner, element)`` are distinct pairs sorted by owner, then element (owners with no pair
    have the empty set); ``weights`` has one entry per possible element. The hash of a set is
    the sum of its elements' weights; owners sharing a hash are then compared element by element
    against one owner of their group."""
    counts = np.bincount(owner, minlength=n_owners)
    start = np.zeros(n_owners + 1, dtype=np.int64)
    np.cumsum(counts, out=start[1:])
    running = np.zeros(element.size + 1, dtype=np.uint64)
    np.cumsum(weights[element], out=running[1:])
    ids, member = _group(running[start[1:]] - running[start[:-1]])
    representative = member[ids]
    if np.array_equal(counts, counts[representative]):
        offset = np.arange(element.size) - start[owner]
        if np.array_equal(element, element[start[representative[owner]] + offset]):
            return ids
    # A hash collision: rank the sets as tuples instead.
    bounds = start.tolist()
    table: dict[tuple[int, ...], int] = {}
    elements = element.tolist()
    return np.array([table.setdefault(tuple(elements[bounds[o]:bounds[o + 1]]), len(table))
                     for o in range(n_owners)], dtype=np.int64)


def _rank_rows(columns: Sequence[np.ndarray], weights: np.ndarray) -> np.ndarray:
    """An id per world, equal for two worlds exactly when they agree in every column (integer
    arrays of equal length with entries indexing ``weights``). A row's hash is the polynomial
    in ``_MIX_1`` with its columns' weights as coefficients, confirmed column by column."""
    hashes = np.zeros(columns[0].size, dtype=np.uint64)
    for column in columns:
        hashes *= _MIX_1
        hashes += weights[column]
    ids, member = _group(hashes)
    representative = member[ids]
    if all(np.array_equal(column, column[representative]) for column in columns):
        return ids
    # A hash collision: rank the rows exactly.
    _, ids = np.unique(np.column_stack(columns), axis=0, return_inverse=True)
    return ids.reshape(-1)


def _first_appearance_order(labels: np.ndarray, n_classes: int) -> np.ndarray:
    """The same partition (labels 0..n_classes-1) with classes renumbered in order of their
    smallest world."""
    first = np.full(n_classes, labels.size, dtype=np.int64)
    np.minimum.at(first, labels, np.arange(labels.size))
    rank = np.empty(n_classes, dtype=np.int64)
    rank[np.argsort(first)] = np.arange(n_classes)
    return rank[labels]


# -- partition refinement ---------------------------------------------------------------------

def _valuation_classes(valuation: np.ndarray) -> np.ndarray:
    """An id per world, equal for worlds with equal rows of the valuation: rows packed into
    64-bit words, hashed, grouped, and confirmed word by word (a sort of a thousand-column
    boolean matrix row by row is what this avoids)."""
    n_worlds, n_atoms = valuation.shape
    if n_atoms == 0:
        return np.zeros(n_worlds, dtype=np.int64)
    packed = np.packbits(valuation, axis=1)
    if packed.shape[1] <= 8:
        padded = np.zeros((n_worlds, 8), dtype=np.uint8)
        padded[:, :packed.shape[1]] = packed
        return _group(padded.view(np.uint64).reshape(-1))[0]
    width = -(-packed.shape[1] // 8) * 8
    padded = np.zeros((n_worlds, width), dtype=np.uint8)
    padded[:, :packed.shape[1]] = packed
    words = padded.view(np.uint64)
    hashes = np.zeros(n_worlds, dtype=np.uint64)
    for column in words.T:
        hashes *= _MIX_1
        hashes += column ^ _GOLDEN
    ids, member = _group(hashes)
    if np.array_equal(words, words[member[ids]]):
        return ids
    # A hash collision: compare the rows themselves.
    _, ids = np.unique(packed, axis=0, return_inverse=True)
    return ids.reshape(-1).astype(np.int64)


def _successor_class_ids(relation: Relation, classes: np.ndarray, n_classes: int,
                         weights: np.ndarray) -> np.ndarray:
    """An id per world for the set of classes among its successors.

    For a partition that set is the set of classes meeting the world's block, so it is ranked
    once per block; for a sparse relation once per world, over its edges."""
    if isinstance(relation, Partition):
        owner_of_world = relation.labels
        n_owners = relation.n_blocks
        pairs = _distinct(owner_of_world * n_classes + classes)
    else:
        matrix = relation.matrix
        n_owners = matrix.shape[0]
        rows = np.repeat(np.arange(n_owners, dtype=np.int64), np.diff(matrix.indptr))
        pairs = _distinct(rows * n_classes + classes[matrix.indices])
        owner_of_world = None
    owner, element = np.divmod(pairs, n_classes)
    ids = _rank_sets(owner, element, n_owners, weights)
    return ids if owner_of_world is None else ids[owner_of_world]


def _informative(relations: Sequence[Relation], n_worlds: int) -> list[Relation]:
    """The distinct relations that can split a class. Equal relations split alike, and a
    partition with one block or with every world alone, like an empty relation, gives every
    world of a class the same signature."""
    distinct: dict[tuple[type, int], list[Relation]] = {}
    for relation in relations:
        if isinstance(relation, Partition) and relation.n_blocks in (1, n_worlds):
            continue
        if isinstance(relation, SparseRelation) and relation.edge_count() == 0:
            continue
        bucket = distinct.setdefault((type(relation), hash(relation)), [])
        if not any(relation is other or relation == other for other in bucket):
            bucket.append(relation)
    return [relation for bucket in distinct.values() for relation in bucket]


def _refine(valuation: np.ndarray, relations: Sequence[Relation]) -> np.ndarray:
    """Class labels of the largest bisimulation over worlds with this valuation and these
    relations, numbered in order of their smallest world."""
    n_worlds = valuation.shape[0]
    classes = _valuation_classes(valuation)
    n_classes = int(classes.max()) + 1 if n_worlds else 0
    active = _informative(relations, n_worlds)
    weights = _pseudo_random_weights(n_worlds) if active else None
    while active and n_classes < n_worlds:
        columns = [classes] + [
            _successor_class_ids(relation, classes, n_classes, weights) for relation in active
        ]
        refined = _rank_rows(columns, weights)
        n_refined = int(refined.max()) + 1
        if n_refined == n_classes:
            break
        classes, n_classes = refined, n_refined
    return _first_appearance_order(classes, n_classes)


def _relations_of(model: KripkeModel) -> list[Relation]:
    """Every relation of the model: each agent's knowledge and belief relation."""
    return [relation for agent in model.agents
            for relation in (model.knowledge[agent], model.belief_relation(agent))]


def bisimulation_classes(model: KripkeModel) -> np.ndarray:
    """The class of every world in the model's largest bisimulation (the coarsest partition that
    refines the valuation and is stable for every agent's knowledge and belief relation).

    Classes are numbered 0..k-1 in order of their smallest world, so ``classes[w]`` is the index
    of w's world in ``contract(model)``.

    >>> import numpy as np
    >>> from del_core.models.relations import SparseRelation
    >>> chain = KripkeModel(("a",), ("w0", "w1", "w2", "w3"), ("p",),
    ...     np.array([[False], [False], [False], [True]]),
    ...     {"a": SparseRelation.from_edges([(0, 1), (1, 3), (2, 3)], 4)}, (0,))
    >>> bisimulation_classes(chain).tolist()
    [0, 1, 1, 2]
    """
    return _refine(model.valuation, _relations_of(model))


# -- quotient ---------------------------------------------------------------------------------

def _quotient_relation(relation: Relation, classes: np.ndarray, representative: np.ndarray,
                       n_classes: int) -> Relation:
    """The relation between classes: X R Y iff some x in X has some y in Y as a successor.

    For a partition, every block meets exactly the classes of one quotient block (bisimulation
    forces it), so a class's quotient block is named after the smallest class meeting the
    block of its representative."""
    import scipy.sparse as sp

    if isinstance(relation, Partition):
        smallest_class_in_block = np.full(relation.n_blocks, n_classes, dtype=np.int64)
        np.minimum.at(smallest_class_in_block, relation.labels, classes)
        return Partition(smallest_class_in_block[relation.labels[representative]])
    coo = relation.matrix.tocoo()
    data = np.ones(coo.nnz, dtype=bool)
    quotient = sp.csr_matrix((data, (classes[coo.row], classes[coo.col])),
                             shape=(n_classes, n_classes))
    return SparseRelation(quotient)


def _smallest_names(names: tuple[str, ...], classes: np.ndarray, n_classes: int) -> list[str]:
    """For each class, the smallest name of its members in plain string order."""
    smallest: list[str | None] = [None] * n_classes
    for name, label in zip(names, classes.tolist(), strict=True):
        current = smallest[label]
        if current is None or name < current:
            smallest[label] = name
    return smallest  # type: ignore[return-value]


def contract(model: KripkeModel) -> KripkeModel:
    """The bisimulation contraction: the quotient of the model by its largest bisimulation.

    One world per class, in order of the class's smallest world index and named after its
    smallest member name in plain string order (``"w10" < "w2"``); the valuation of any member;
    X R_a Y iff some member of X has some member of Y as an R_a-successor (for knowledge and for
    belief relations; partitions stay partitions); designated: the classes of the designated
    worlds. Every world is bisimilar to its class, so every formula without distributed
    knowledge has the same truth value at a world and at its class (``D_G`` quantifies over an
    intersection of relations, which bisimulation does not preserve). Idempotent:
    ``contract(contract(m)) == contract(m)``; a model that is already minimal comes back as is.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> model = KripkeModel(("a",), ("w2", "w10", "w3"), ("p",),
    ...     np.array([[True], [True], [False]]), {"a": Partition.total(3)}, (0,))
    >>> contract(model).world_names
    ('w10', 'w3')
    """
    classes = bisimulation_classes(model)
    n_classes = int(classes.max()) + 1 if classes.size else 0
    if n_classes == model.n_worlds:
        return model
    representative = np.full(n_classes, model.n_worlds, dtype=np.int64)
    np.minimum.at(representative, classes, np.arange(model.n_worlds))
    quotient = {}
    for relation in {id(r): r for r in _relations_of(model)}.values():
        quotient[id(relation)] = _quotient_relation(relation, classes, representative, n_classes)
    return KripkeModel(
        agents=model.agents,
        world_names=tuple(_smallest_names(model.world_names, classes, n_classes)),
        atoms=model.atoms,
        valuation=model.valuation[representative],
        knowledge={a: quotient[id(r)] for a, r in model.knowledge.items()},
        belief={a: quotient[id(r)] for a, r in model.belief.items()},
        designated=tuple(int(c) for c in np.unique(classes[list(model.designated)])),
    )


# -- bisimilarity across models ---------------------------------------------------------------

def _world_of(model: KripkeModel, world: int | str, position: str) -> int:
    """The index of a world given by index or name, errors naming which model it was for."""
    try:
        return model.world(world)
    except ModelError as error:
        raise ModelError(f"bisimilar: the {position} model: {error}") from None


def _aligned_valuation(model: KripkeModel, atoms: Sequence[str]) -> np.ndarray:
    """The model's valuation with one column per atom of ``atoms`` (false where absent)."""
    columns = [model.atom_extension(atom) for atom in atoms]
    if not columns:
        return np.zeros((model.n_worlds, 0), dtype=bool)
    return np.column_stack(columns)


def _disjoint_union(first: Relation, second: Relation) -> Relation:
    """The relation on the worlds of both models side by side (the second's shifted)."""
    import scipy.sparse as sp

    if isinstance(first, Partition) and isinstance(second, Partition):
        return Partition(np.concatenate([first.labels, second.labels + first.n_blocks]))
    return SparseRelation(sp.block_diag((first.to_csr(), second.to_csr()), format="csr"))


def _check_same_agents(model1: KripkeModel, model2: KripkeModel, operation: str) -> None:
    if set(model1.agents) != set(model2.agents):
        only_first = sorted(set(model1.agents) - set(model2.agents))
        only_second = sorted(set(model2.agents) - set(model1.agents))
        raise ModelError(f"{operation}: the models have different agents (only in the first: "
                         f"{only_first}; only in the second: {only_second})")


def _union_classes(model1: KripkeModel, model2: KripkeModel) -> np.ndarray:
    """The bisimulation classes of the two models' disjoint union (the second's worlds after
    the first's), atoms matched by valuation key."""
    atoms = sorted(set(model1.atoms) | set(model2.atoms))
    valuation = np.vstack([_aligned_valuation(model1, atoms), _aligned_valuation(model2, atoms)])
    relations = [
        _disjoint_union(relation_of(model1, agent), relation_of(model2, agent))
        for agent in model1.agents
        for relation_of in (KripkeModel.knowledge_relation, KripkeModel.belief_relation)
    ]
    return _refine(valuation, relations)


def bisimilar(model1: KripkeModel, world1: int | str, model2: KripkeModel, world2: int | str
              ) -> bool:
    """Whether ``world1`` of ``model1`` and ``world2`` of ``model2`` (indices or names) are
    bisimilar: related by the largest bisimulation of the two models' disjoint union, for
    every agent's knowledge and belief relation. Atoms are matched by valuation key, so the
    models' atom orders do not matter. The models must have the same agents.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> one = KripkeModel(("a",), ("u",), ("p",), np.array([[True]]),
    ...     {"a": Partition.total(1)}, (0,))
    >>> two = KripkeModel(("a",), ("v0", "v1"), ("p",), np.array([[True], [True]]),
    ...     {"a": Partition.identity(2)}, (0,))
    >>> bisimilar(one, "u", two, "v1")
    True
    """
    _check_same_agents(model1, model2, "bisimilar")
    index1 = _world_of(model1, world1, "first")
    index2 = _world_of(model2, world2, "second")
    classes = _union_classes(model1, model2)
    return bool(classes[index1] == classes[model1.n_worlds + index2])


def bisimilar_models(model1: KripkeModel, model2: KripkeModel) -> bool:
    """Whether two multi-pointed models are bisimilar as pointed models: every designated world
    of each is bisimilar to some designated world of the other (so both satisfy the same
    formulas without distributed knowledge). One refinement of the disjoint union answers it.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> two = KripkeModel(("a",), ("v0", "v1"), ("p",), np.array([[True], [False]]),
    ...     {"a": Partition.total(2)}, (0, 1))
    >>> bisimilar_models(two, two.with_designated([0])), bisimilar_models(two, two)
    (False, True)
    """
    _check_same_agents(model1, model2, "bisimilar_models")
    classes = _union_classes(model1, model2)
    first = set(classes[list(model1.designated)].tolist())
    second = set(classes[[model1.n_worlds + w for w in model2.designated]].tolist())
    return first == second
