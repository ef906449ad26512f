"""Accessibility relations over worlds 0..n-1: partitions (S5) and sparse relations (any frame).

Both kinds answer the same questions without a Python loop over worlds: the box of an extension
(``box(ext)[w]`` iff ext holds at every successor of w), its diamond, restriction to a subset of
worlds, and conversion to a scipy CSR matrix.

>>> import numpy as np

from del_core.errors import ModelError
>>> part = Partition.from_blocks([[0, 1], [2]], 3)
>>> part.box(np.array([True, False, True])).tolist()
[False, False, True]
>>> rel = SparseRelation.from_edges([(0, 1), (1, 1)], 3)
>>> rel.box(np.array([False, True, False])).tolist()
[True, True, True]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from del_core.errors import ModelError

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["Partition", "SparseRelation", "Relation", "as_relation", "check_relations",
           "readonly"]


def readonly(array: np.ndarray) -> np.ndarray:
    """``array`` itself, made read-only: the one contract for every array del_core hands out
    (labels, valuations, extensions, origins). Pass an array no caller can still write: a new
    one or a private copy; it is not copied here.

    >>> readonly(np.zeros(2)).flags.writeable
    False
    """
    array.setflags(write=False)
    return array



def _canonical_labels(labels: np.ndarray) -> np.ndarray:
    """Renumber blocks 0..k-1 in order of their smallest world, in O(n) when labels are small
    non-negative integers (the common case: restrictions and products of canonical labels)."""
    n = labels.shape[0]
    if n == 0:
        return labels.copy()
    low, high = int(labels.min()), int(labels.max())
    if low < 0 or high > 4 * n:
        _, first, inverse = np.unique(labels, return_index=True, return_inverse=True)
        rank = np.empty(len(first), dtype=np.int64)
        rank[np.argsort(first, kind="stable")] = np.arange(len(first))
        return rank[inverse].reshape(-1)
    seen_before = np.maximum.accumulate(labels)
    if labels[0] == 0 and np.all(labels[1:] <= seen_before[:-1] + 1):
        return labels.copy()  # already numbered by first appearance
    first = np.full(high + 1, n, dtype=np.int64)
    first[labels[::-1]] = np.arange(n - 1, -1, -1)  # the last write is the first appearance
    present = np.flatnonzero(first < n)
    rank = np.empty(high + 1, dtype=np.int64)
    rank[present[np.argsort(first[present], kind="stable")]] = np.arange(len(present))
    return rank[labels]


@dataclass(frozen=True, eq=False)
class Partition:
    """An equivalence relation given by a block label per world (labels are 0..k-1 in order of
    first appearance): w ~ v iff ``labels[w] == labels[v]``."""

    labels: np.ndarray

    def __post_init__(self) -> None:
        labels = np.asarray(self.labels, dtype=np.int64)
        if labels.ndim != 1:
            raise ModelError("Partition: the labels must be one-dimensional")
        object.__setattr__(self, "labels", readonly(_canonical_labels(labels)))

    @classmethod
    def from_blocks(cls, blocks: Iterable[Iterable[int]], n_worlds: int) -> Partition:
        """The partition whose blocks are the given lists of worlds (they must cover 0..n-1
        exactly once)."""
        labels = np.full(n_worlds, -1, dtype=np.int64)
        for index, block in enumerate(blocks):
            members = np.fromiter(block, dtype=np.int64)
            if np.any(labels[members] != -1):
                raise ModelError(f"Partition.from_blocks: world "
                                 f"{int(members[labels[members] != -1][0])} stands in two blocks")
            labels[members] = index
        if np.any(labels == -1):
            raise ModelError(f"Partition.from_blocks: world {int(np.flatnonzero(labels == -1)[0])} "
                             "stands in no block")
        return cls(labels)

    @classmethod
    def identity(cls, n_worlds: int) -> Partition:
        """Every world alone in its block (perfect knowledge)."""
        return cls(np.arange(n_worlds))

    @classmethod
    def total(cls, n_worlds: int) -> Partition:
        """One block holding every world (no knowledge)."""
        return cls(np.zeros(n_worlds, dtype=np.int64))

    @property
    def n_worlds(self) -> int:
        return int(self.labels.shape[0])

    @property
    def n_blocks(self) -> int:
        return int(self.labels.max()) + 1 if self.labels.size else 0

    def blocks(self) -> list[np.ndarray]:
        """The blocks as sorted arrays of worlds, in label order."""
        order = np.argsort(self.labels, kind="stable")
        bounds = np.flatnonzero(np.diff(self.labels[order])) + 1
        return np.split(order, bounds)

    def box(self, extension: np.ndarray) -> np.ndarray:
        """``box(ext)[w]``: ext holds at every world of w's block."""
        failing = np.bincount(self.labels, weights=~extension, minlength=self.n_blocks)
        return (failing == 0)[self.labels]

    def diamond(self, extension: np.ndarray) -> np.ndarray:
        """``diamond(ext)[w]``: ext holds at some world of w's block."""
        holding = np.bincount(self.labels, weights=extension, minlength=self.n_blocks)
        return (holding > 0)[self.labels]

    def successors(self, world: int) -> np.ndarray:
        """The worlds in ``world``'s block, sorted."""
        return np.flatnonzero(self.labels == self.labels[world])

    def restrict(self, keep: np.ndarray) -> Partition:
        """The partition induced on the worlds ``keep`` (indices, in the order given)."""
        return Partition(self.labels[np.asarray(keep, dtype=np.int64)])

    def to_csr(self) -> sp.csr_matrix:
        """The relation as a boolean n x n CSR matrix."""
        import scipy.sparse as sp

        n = self.n_worlds
        membership = sp.csr_matrix(
            (np.ones(n, dtype=bool), (np.arange(n), self.labels)), shape=(n, self.n_blocks)
        )
        return (membership @ membership.T).astype(bool).tocsr()

    def edge_count(self) -> int:
        """Number of pairs (w, v) in the relation."""
        sizes = np.bincount(self.labels)
        return int(np.sum(sizes * sizes))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Partition):
            return bool(np.array_equal(self.labels, other.labels))
        if isinstance(other, SparseRelation):
            return other == self
        return NotImplemented

    def __hash__(self) -> int:
        return hash(self.labels.tobytes())

    def __repr__(self) -> str:
        return f"Partition(blocks={[block.tolist() for block in self.blocks()]})"


@dataclass(frozen=True, eq=False)
class SparseRelation:
    """Any binary relation as a boolean n x n CSR matrix: ``matrix[w, v]`` iff w R v."""

    matrix: sp.csr_matrix

    def __post_init__(self) -> None:
        import scipy.sparse as sp

        matrix = sp.csr_matrix(self.matrix, dtype=bool)
        if matrix.shape[0] != matrix.shape[1]:
            raise ModelError(f"SparseRelation: the matrix must be square, not "
                             f"{matrix.shape[0]} x {matrix.shape[1]}")
        matrix.eliminate_zeros()
        matrix.sum_duplicates()
        matrix.sort_indices()
        for part in (matrix.data, matrix.indices, matrix.indptr):
            readonly(part)
        object.__setattr__(self, "matrix", matrix)

    @classmethod
    def from_edges(cls, edges: Iterable[tuple[int, int]], n_worlds: int) -> SparseRelation:
        """The relation holding exactly the given pairs (w, v)."""
        import scipy.sparse as sp

        pairs = np.array(list(edges), dtype=np.int64).reshape(-1, 2)
        data = np.ones(len(pairs), dtype=bool)
        return cls(sp.csr_matrix((data, (pairs[:, 0], pairs[:, 1])), shape=(n_worlds, n_worlds)))

    @property
    def n_worlds(self) -> int:
        return int(self.matrix.shape[0])

    def box(self, extension: np.ndarray) -> np.ndarray:
        """``box(ext)[w]``: ext holds at every successor of w (vacuously at dead ends)."""
        return (self.matrix @ (~extension).astype(np.int32)) == 0

    def diamond(self, extension: np.ndarray) -> np.ndarray:
        """``diamond(ext)[w]``: ext holds at some successor of w."""
        return (self.matrix @ extension.astype(np.int32)) > 0

    def successors(self, world: int) -> np.ndarray:
        """The successors of ``world``, sorted."""
        start, stop = self.matrix.indptr[world], self.matrix.indptr[world + 1]
        return np.asarray(self.matrix.indices[start:stop], dtype=np.int64)

    def restrict(self, keep: np.ndarray) -> SparseRelation:
        """The relation induced on the worlds ``keep`` (distinct indices, in the order given):
        the edges between kept worlds, renumbered, built as a sorted CSR matrix directly (no
        sparse fancy indexing, whose overhead dominates on the small models of a search)."""
        import scipy.sparse as sp

        index = np.asarray(keep, dtype=np.int64)
        matrix = self.matrix
        position = np.full(self.n_worlds, -1, dtype=np.int64)
        position[index] = np.arange(index.size)
        rows = position[np.repeat(np.arange(self.n_worlds), np.diff(matrix.indptr))]
        columns = position[matrix.indices]
        kept = (rows >= 0) & (columns >= 0)
        rows, columns = rows[kept], columns[kept]
        order = np.lexsort((columns, rows))
        indptr = np.zeros(index.size + 1, dtype=np.int64)
        np.cumsum(np.bincount(rows, minlength=index.size), out=indptr[1:])
        restricted = sp.csr_matrix((np.ones(rows.size, dtype=bool), columns[order], indptr),
                                   shape=(index.size, index.size))
        restricted.has_sorted_indices = True
        return SparseRelation(restricted)

    def to_csr(self) -> sp.csr_matrix:
        """The relation as a boolean n x n CSR matrix."""
        return self.matrix

    def edge_count(self) -> int:
        """Number of pairs (w, v) in the relation."""
        return int(self.matrix.nnz)

    def edges(self) -> np.ndarray:
        """The pairs (w, v) as an (m, 2) array, sorted."""
        coo = self.matrix.tocoo()
        return np.column_stack([coo.row, coo.col]).astype(np.int64)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (Partition, SparseRelation)):
            mine, theirs = self.matrix, other.to_csr()
            return mine.shape == theirs.shape and (mine != theirs).nnz == 0
        return NotImplemented

    def __hash__(self) -> int:
        return hash((self.matrix.shape, self.matrix.indices.tobytes()))

    def __repr__(self) -> str:
        return f"SparseRelation(n_worlds={self.n_worlds}, edges={self.edges().tolist()})"


Relation = Partition | SparseRelation


def as_relation(value: Relation | sp.spmatrix | np.ndarray) -> Relation:
    """Accept a relation, a scipy sparse matrix or a dense boolean matrix."""
    if isinstance(value, (Partition, SparseRelation)):
        return value
    import scipy.sparse as sp

    return SparseRelation(sp.csr_matrix(value))


def check_relations(agents: tuple[str, ...], knowledge: Mapping[str, Relation],
                    belief: Mapping[str, Relation], size: int, unit: str) -> None:
    """The relation checks Kripke models and event models share (``unit``: "worlds" or
    "events", ``size`` of them): exactly one knowledge relation per agent, belief relations
    only for agents, every relation over all ``size`` worlds or events. ``ModelError`` if not.
    """
    from del_core.errors import ModelError

    owner = "the model" if unit == "worlds" else "the event model"
    if set(knowledge) != set(agents):
        missing = [agent for agent in agents if agent not in knowledge]
        extra = sorted(set(knowledge) - set(agents))
        raise ModelError(f"every agent needs exactly one knowledge relation over {unit}: "
                         f"missing for {missing}, unknown agents {extra}")
    if not set(belief) <= set(agents):
        unknown = sorted(set(belief) - set(agents))
        raise ModelError(f"belief relations for unknown agents {unknown}")
    for kind, relations in (("knowledge", knowledge), ("belief", belief)):
        for agent, relation in relations.items():
            if relation.n_worlds != size:
                raise ModelError(f"{kind} relation of {agent!r} has {relation.n_worlds} "
                                 f"{unit}, {owner} has {size}")
