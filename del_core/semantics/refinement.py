"""Partition refinement's building blocks: hashing sets and rows of class ids with exact
confirmation (a hash collision can never merge what differs), and the signature of each world
under a relation (the set of classes among its successors). Bisimulation, its bounded forms and
the contraction all refine classes with these.

>>> import numpy as np
>>> rank_rows([np.array([0, 1, 0]), np.array([2, 2, 2])], pseudo_random_weights(3)).tolist()
[0, 1, 0]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from del_core.models.relations import Partition, Relation, SparseRelation

__all__ = ["distinct", "first_appearance_order", "group", "informative", "level_classes",
           "pseudo_random_weights", "rank_rows", "rank_sets", "successor_class_ids",
           "valuation_classes"]

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX_1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX_2 = np.uint64(0x94D049BB133111EB)


# -- hashing with exact confirmation ----------------------------------------------------------

def pseudo_random_weights(count: int) -> np.ndarray:
    """``count`` well-mixed 64-bit words (splitmix64 of 1..count): the weights whose sums hash
    sets of classes and whose combinations hash rows of ids."""
    state = np.arange(1, count + 1, dtype=np.uint64) * _GOLDEN
    state ^= state >> np.uint64(30)
    state *= _MIX_1
    state ^= state >> np.uint64(27)
    state *= _MIX_2
    state ^= state >> np.uint64(31)
    return state


def group(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Group equal keys: a group id per position (0..g-1 in key order) and one member of every
    group (a sort, cheaper than ``np.unique`` with its index and inverse)."""
    order = np.argsort(keys)
    ordered = keys[order]
    starts = np.ones(keys.size, dtype=bool)
    np.not_equal(ordered[1:], ordered[:-1], out=starts[1:])
    ids = np.empty(keys.size, dtype=np.int64)
    ids[order] = np.cumsum(starts) - 1
    return ids, order[starts]


def distinct(keys: np.ndarray) -> np.ndarray:
    """The distinct keys, sorted."""
    ordered = np.sort(keys)
    keep = np.ones(ordered.size, dtype=bool)
    np.not_equal(ordered[1:], ordered[:-1], out=keep[1:])
    return ordered[keep]


def rank_sets(owner: np.ndarray, element: np.ndarray, n_owners: int, weights: np.ndarray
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
    ids, member = group(running[start[1:]] - running[start[:-1]])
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


def rank_rows(columns: Sequence[np.ndarray], weights: np.ndarray) -> np.ndarray:
    """An id per world, equal for two worlds exactly when they agree in every column (integer
    arrays of equal length with entries indexing ``weights``). A row's hash is the polynomial
    in ``_MIX_1`` with its columns' weights as coefficients, confirmed column by column."""
    hashes = np.zeros(columns[0].size, dtype=np.uint64)
    for column in columns:
        hashes *= _MIX_1
        hashes += weights[column]
    ids, member = group(hashes)
    representative = member[ids]
    if all(np.array_equal(column, column[representative]) for column in columns):
        return ids
    # A hash collision: rank the rows exactly.
    _, ids = np.unique(np.column_stack(columns), axis=0, return_inverse=True)
    return ids.reshape(-1)


def first_appearance_order(labels: np.ndarray, n_classes: int) -> np.ndarray:
    """The same partition (labels 0..n_classes-1) with classes renumbered in order of their
    smallest world."""
    first = np.full(n_classes, labels.size, dtype=np.int64)
    np.minimum.at(first, labels, np.arange(labels.size))
    rank = np.empty(n_classes, dtype=np.int64)
    rank[np.argsort(first)] = np.arange(n_classes)
    return rank[labels]


# -- partition refinement ---------------------------------------------------------------------

def valuation_classes(valuation: np.ndarray) -> np.ndarray:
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
        return group(padded.view(np.uint64).reshape(-1))[0]
    width = -(-packed.shape[1] // 8) * 8
    padded = np.zeros((n_worlds, width), dtype=np.uint8)
    padded[:, :packed.shape[1]] = packed
    words = padded.view(np.uint64)
    hashes = np.zeros(n_worlds, dtype=np.uint64)
    for column in words.T:
        hashes *= _MIX_1
        hashes += column ^ _GOLDEN
    ids, member = group(hashes)
    if np.array_equal(words, words[member[ids]]):
        return ids
    # A hash collision: compare the rows themselves.
    _, ids = np.unique(packed, axis=0, return_inverse=True)
    return ids.reshape(-1).astype(np.int64)


def successor_class_ids(relation: Relation, classes: np.ndarray, n_classes: int,
                         weights: np.ndarray) -> np.ndarray:
    """An id per world for the set of classes among its successors.

    For a partition that set is the set of classes meeting the world's block, so it is ranked
    once per block; for a sparse relation once per world, over its edges."""
    if isinstance(relation, Partition):
        owner_of_world = relation.labels
        n_owners = relation.n_blocks
        pairs = distinct(owner_of_world * n_classes + classes)
    else:
        n_owners = relation.n_worlds
        pairs = distinct(relation.sources() * n_classes + classes[relation.indices])
        owner_of_world = None
    owner, element = np.divmod(pairs, n_classes)
    ids = rank_sets(owner, element, n_owners, weights)
    return ids if owner_of_world is None else ids[owner_of_world]


def informative(relations: Sequence[Relation], n_worlds: int) -> list[Relation]:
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


def level_classes(valuation: np.ndarray, levels: Sequence[Sequence[Relation]]) -> list[np.ndarray]:
    """Classes of worlds per nesting level d = 0 .. k for formulas that follow the relations
    ``levels[d]`` from level d: at level k the valuation's classes; at level d, equal
    valuation and, for each relation of level d, the same set of level d + 1 classes among the
    successors. With every relation on every level, level d's are the (k - d)-bisimilarity
    classes."""
    n_worlds = valuation.shape[0]
    weights = pseudo_random_weights(n_worlds + 1)
    valuation_ids = valuation_classes(valuation)
    classes = [valuation_ids]
    for relations in reversed(levels):
        below = classes[0]
        n_below = int(below.max()) + 1 if below.size else 0
        columns = [valuation_ids] + [successor_class_ids(r, below, n_below, weights)
                                     for r in relations]
        classes.insert(0, rank_rows(columns, weights))
    return classes
