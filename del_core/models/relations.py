"""Accessibility relations over worlds 0..n-1: partitions (S5) and sparse relations (any frame).

Both kinds answer the same questions without a Python loop over worlds: the box of an extension
(``box(ext)[w]`` iff ext holds at every successor of w), its diamond, restriction to a subset of
worlds, and conversion to a scipy CSR matrix. Sparse relations are compressed rows of plain
numpy arrays; scipy is loaded only when a scipy matrix is asked for.

>>> import numpy as np
>>> part = Partition.from_blocks([[0, 1], [2]], 3)
>>> part.box(np.array([True, False, True])).tolist()
[False, False, True]
>>> rel = SparseRelation.from_edges([(0, 1), (1, 1)], 3)
>>> rel.box(np.array([False, True, False])).tolist()
[True, True, True]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import FrozenInstanceError, dataclass
from typing import TYPE_CHECKING

import numpy as np

from del_core.errors import ModelError
from del_core.models.compressed import (
    DENSE_WORLDS,
    check_range,
    check_square,
    compressed_rows,
    readonly,
    truth,
)

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["Partition", "SparseRelation", "Relation", "as_relation", "check_relations",
           "readonly"]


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
    def from_canonical_labels(cls, labels: np.ndarray) -> Partition:
        """The partition of ``labels`` already numbered 0..k-1 in order of first appearance
        (int64, one-dimensional): nothing is checked and the array, which no one else may
        hold, is kept."""
        partition = object.__new__(cls)
        object.__setattr__(partition, "labels", readonly(labels))
        return partition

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
        if self.n_worlds <= DENSE_WORLDS:
            return ~(self.to_dense() @ ~truth(extension))
        failing = np.bincount(self.labels, weights=~extension, minlength=self.n_blocks)
        return (failing == 0)[self.labels]

    def diamond(self, extension: np.ndarray) -> np.ndarray:
        """``diamond(ext)[w]``: ext holds at some world of w's block."""
        if self.n_worlds <= DENSE_WORLDS:
            return self.to_dense() @ truth(extension)
        holding = np.bincount(self.labels, weights=extension, minlength=self.n_blocks)
        return (holding > 0)[self.labels]

    def to_dense(self) -> np.ndarray:
        """The relation as a read-only n x n boolean matrix (kept for a partition of at most
        :data:`DENSE_WORLDS` worlds)."""
        dense = self.__dict__.get("_dense")
        if dense is None:
            dense = readonly(self.labels[:, None] == self.labels[None, :])
            if self.n_worlds <= DENSE_WORLDS:
                object.__setattr__(self, "_dense", dense)
        return dense

    def successors(self, world: int) -> np.ndarray:
        """The worlds in ``world``'s block, sorted."""
        return np.flatnonzero(self.labels == self.labels[world])

    def restrict(self, keep: np.ndarray) -> Partition:
        """The partition induced on the worlds ``keep`` (indices, in the order given)."""
        return Partition(self.labels[np.asarray(keep, dtype=np.int64)])

    def compressed(self) -> tuple[np.ndarray, np.ndarray]:
        """``(indptr, indices)``: each world's successors (its block), sorted, laid end to end
        (world w's are ``indices[indptr[w]:indptr[w + 1]]``)."""
        members = np.argsort(self.labels, kind="stable")
        sizes = np.bincount(self.labels)
        row_sizes = sizes[self.labels]
        indptr = np.zeros(self.n_worlds + 1, dtype=np.int64)
        np.cumsum(row_sizes, out=indptr[1:])
        starts = np.repeat((np.cumsum(sizes) - sizes)[self.labels] - indptr[:-1], row_sizes)
        return indptr, members[starts + np.arange(indptr[-1])]

    def to_csr(self) -> sp.csr_matrix:
        """The relation as a boolean n x n scipy CSR matrix."""
        import scipy.sparse as sp

        indptr, indices = self.compressed()
        matrix = sp.csr_matrix((np.ones(indices.size, dtype=bool), indices, indptr),
                               shape=(self.n_worlds, self.n_worlds))
        matrix.has_sorted_indices = True
        return matrix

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


class SparseRelation:
    """Any binary relation in compressed rows: world w's successors are
    ``indices[indptr[w]:indptr[w + 1]]``, sorted, without repeats (``matrix[w, v]`` iff w R v).

    Built from a scipy sparse matrix, a dense boolean matrix, edges (:meth:`from_edges`) or
    compressed rows (:meth:`from_rows`). Everything but :attr:`matrix` is plain numpy, so a
    relation costs no scipy import until someone asks for its scipy CSR form. Immutable: the
    arrays are read-only and attributes cannot be set."""

    __slots__ = ("_dense", "_hash", "_matrix", "indices", "indptr", "n_worlds")

    n_worlds: int
    indptr: np.ndarray
    indices: np.ndarray

    def __init__(self, matrix: sp.spmatrix | np.ndarray) -> None:
        if hasattr(matrix, "tocsr"):  # a scipy sparse matrix (scipy is loaded already)
            import scipy.sparse as sp

            csr = sp.csr_matrix(matrix, dtype=bool, copy=True)
            check_square(*csr.shape)
            csr.eliminate_zeros()
            csr.sum_duplicates()
            csr.sort_indices()
            self._set(csr.shape[0], csr.indptr, csr.indices, copy=False)
            return
        dense = np.atleast_2d(np.asarray(matrix))
        if dense.ndim != 2:
            raise ModelError(f"SparseRelation: a relation matrix is two-dimensional, not "
                             f"{dense.ndim}-dimensional")
        check_square(*dense.shape)
        rows, columns = np.nonzero(dense)
        self._set(dense.shape[0], *compressed_rows(rows, columns, dense.shape[0]), copy=False)

    def _set(self, n_worlds: int, indptr: np.ndarray, indices: np.ndarray,
             copy: bool = True) -> None:
        """Store canonical rows (sorted, no repeats) in the index type their size needs; a
        private copy of the arrays unless ``copy`` is false (arrays no caller still holds)."""
        kind = np.int32 if max(n_worlds, indices.size) < 2**31 else np.int64
        store = np.array if copy else np.asarray
        for name, value in (("n_worlds", int(n_worlds)),
                            ("indptr", readonly(store(indptr, dtype=kind))),
                            ("indices", readonly(store(indices, dtype=kind))),
                            ("_matrix", None), ("_hash", None), ("_dense", None)):
            object.__setattr__(self, name, value)

    def __setattr__(self, name: str, value: object) -> None:
        raise FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        raise FrozenInstanceError(f"cannot delete field {name!r}")

    def __reduce__(self) -> tuple:
        return _rebuilt, (self.n_worlds, self.indptr, self.indices)

    @classmethod
    def from_edges(cls, edges: Iterable[tuple[int, int]], n_worlds: int) -> SparseRelation:
        """The relation holding exactly the given pairs (w, v)."""
        pairs = np.array(list(edges), dtype=np.int64).reshape(-1, 2)
        return cls.from_pairs(pairs[:, 0], pairs[:, 1], n_worlds)

    @classmethod
    def from_pairs(cls, rows: np.ndarray, columns: np.ndarray, n_worlds: int
                   ) -> SparseRelation:
        """The relation holding the pairs (``rows[k]``, ``columns[k]``), repeats allowed."""
        return _rebuilt(n_worlds, *compressed_rows(np.asarray(rows), np.asarray(columns), n_worlds))

    @classmethod
    def from_rows(cls, indptr: np.ndarray, indices: np.ndarray, n_worlds: int
                  ) -> SparseRelation:
        """The relation whose world w has the successors ``indices[indptr[w]:indptr[w + 1]]``
        (sorted here when they are not, repeats dropped)."""
        indptr, indices = np.asarray(indptr), np.asarray(indices)
        if indptr.shape != (n_worlds + 1,) or indptr[0] != 0 or indptr[-1] != indices.size \
                or np.any(np.diff(indptr) < 0):
            raise ModelError(f"SparseRelation.from_rows: {indptr.size} row bounds do not "
                             f"describe {n_worlds} rows of {indices.size} entries")
        check_range(indices, n_worlds)
        if indices.size > 1:
            increasing = indices[1:] > indices[:-1]
            increasing[indptr[1:-1][(indptr[1:-1] > 0) & (indptr[1:-1] < indices.size)] - 1] \
                = True
            if not increasing.all():
                rows = np.repeat(np.arange(n_worlds), np.diff(indptr))
                return cls.from_pairs(rows, indices, n_worlds)
        return _rebuilt(n_worlds, indptr, indices, copy=True)

    @classmethod
    def from_canonical_rows(cls, indptr: np.ndarray, indices: np.ndarray, n_worlds: int
                            ) -> SparseRelation:
        """:meth:`from_rows` for rows their maker knows canonical (sorted, no repeats, within
        range): nothing is checked and the arrays, which no one else may hold, are kept."""
        return _rebuilt(n_worlds, indptr, indices)

    @property
    def matrix(self) -> sp.csr_matrix:
        """The relation as a boolean n x n scipy CSR matrix (built on first use, read-only)."""
        if self._matrix is None:
            import scipy.sparse as sp

            matrix = sp.csr_matrix((np.ones(self.indices.size, dtype=bool), self.indices,
                                    self.indptr), shape=(self.n_worlds, self.n_worlds))
            matrix.has_sorted_indices = True
            matrix.has_canonical_format = True
            for part in (matrix.data, matrix.indices, matrix.indptr):
                readonly(part)
            object.__setattr__(self, "_matrix", matrix)
        return self._matrix

    def compressed(self) -> tuple[np.ndarray, np.ndarray]:
        """``(indptr, indices)``: each world's successors, sorted (see the class)."""
        return self.indptr, self.indices

    def _per_row(self, marks: np.ndarray) -> np.ndarray:
        """How many of each world's successors are marked (``marks``, one per entry)."""
        running = np.zeros(marks.size + 1, dtype=np.int64)
        np.cumsum(marks, out=running[1:])
        return running[self.indptr[1:]] - running[self.indptr[:-1]]

    def box(self, extension: np.ndarray) -> np.ndarray:
        """``box(ext)[w]``: ext holds at every successor of w (vacuously at dead ends)."""
        if self.n_worlds <= DENSE_WORLDS:
            return ~(self.to_dense() @ ~truth(extension))
        return self._per_row(~extension[self.indices]) == 0

    def diamond(self, extension: np.ndarray) -> np.ndarray:
        """``diamond(ext)[w]``: ext holds at some successor of w."""
        if self.n_worlds <= DENSE_WORLDS:
            return self.to_dense() @ truth(extension)
        return self._per_row(extension[self.indices]) > 0

    def to_dense(self) -> np.ndarray:
        """The relation as a read-only n x n boolean matrix (kept for a relation of at most
        :data:`DENSE_WORLDS` worlds)."""
        dense = self._dense
        if dense is None:
            dense = np.zeros((self.n_worlds, self.n_worlds), dtype=bool)
            dense[self.sources(), self.indices] = True
            readonly(dense)
            if self.n_worlds <= DENSE_WORLDS:
                object.__setattr__(self, "_dense", dense)
        return dense

    def successors(self, world: int) -> np.ndarray:
        """The successors of ``world``, sorted."""
        return np.asarray(self.indices[self.indptr[world]:self.indptr[world + 1]],
                          dtype=np.int64)

    def sources(self) -> np.ndarray:
        """The world each entry of :attr:`indices` belongs to (the rows of the edges)."""
        return np.repeat(np.arange(self.n_worlds, dtype=np.int64), np.diff(self.indptr))

    def restrict(self, keep: np.ndarray) -> SparseRelation:
        """The relation induced on the worlds ``keep`` (distinct indices, in the order given):
        the edges between kept worlds, renumbered, rows sorted."""
        index = np.asarray(keep, dtype=np.int64)
        position = np.full(self.n_worlds, -1, dtype=np.int64)
        position[index] = np.arange(index.size)
        rows, columns = position[self.sources()], position[self.indices]
        kept = (rows >= 0) & (columns >= 0)
        rows, columns = rows[kept], columns[kept]
        order = np.lexsort((columns, rows))
        indptr = np.zeros(index.size + 1, dtype=np.int64)
        np.cumsum(np.bincount(rows, minlength=index.size), out=indptr[1:])
        return _rebuilt(index.size, indptr, columns[order])

    def to_csr(self) -> sp.csr_matrix:
        """The relation as a boolean n x n scipy CSR matrix (:attr:`matrix`)."""
        return self.matrix

    def edge_count(self) -> int:
        """Number of pairs (w, v) in the relation."""
        return int(self.indices.size)

    def edges(self) -> np.ndarray:
        """The pairs (w, v) as an (m, 2) array, sorted."""
        return np.column_stack([self.sources(), self.indices.astype(np.int64)])

    def __eq__(self, other: object) -> bool:
        if isinstance(other, SparseRelation):
            return (self.n_worlds == other.n_worlds
                    and np.array_equal(self.indptr, other.indptr)
                    and np.array_equal(self.indices, other.indices))
        if isinstance(other, Partition):
            if self.n_worlds != other.n_worlds:
                return False
            indptr, indices = other.compressed()
            return (np.array_equal(self.indptr, indptr)
                    and np.array_equal(self.indices, indices))
        return NotImplemented

    def __hash__(self) -> int:
        if self._hash is None:
            object.__setattr__(self, "_hash", hash((self.n_worlds, self.indices.tobytes())))
        return self._hash

    def __repr__(self) -> str:
        return f"SparseRelation(n_worlds={self.n_worlds}, edges={self.edges().tolist()})"


def _rebuilt(n_worlds: int, indptr: np.ndarray, indices: np.ndarray, copy: bool = False
             ) -> SparseRelation:
    """A relation from rows already canonical (sorted, no repeats; nothing is checked), kept
    without a copy unless ``copy``: for arrays no caller holds any more."""
    relation = SparseRelation.__new__(SparseRelation)
    relation._set(n_worlds, indptr, indices, copy)
    return relation


Relation = Partition | SparseRelation


def as_relation(value: Relation | sp.spmatrix | np.ndarray) -> Relation:
    """Accept a relation, a scipy sparse matrix or a dense boolean matrix."""
    if isinstance(value, (Partition, SparseRelation)):
        return value
    return SparseRelation(value)


def check_relations(agents: tuple[str, ...], knowledge: Mapping[str, Relation],
                    belief: Mapping[str, Relation], size: int, unit: str) -> None:
    """The relation checks Kripke models and event models share (``unit``: "worlds" or
    "events", ``size`` of them): exactly one knowledge relation per agent, belief relations
    only for agents, every relation over all ``size`` worlds or events. ``ModelError`` if not.
    """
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
