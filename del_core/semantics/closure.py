"""The transitive closure R⁺ of the union of a group's relations, the relation of ``C_G`` and
``CB_G``: paths of one step or more, each step in the relation of some agent of the group.

For a group of partitions R⁺ is "same connected component" (components computed once, then a
per-component reduction). Otherwise its box is one breadth-first search backwards from the
worlds with a ¬φ-successor (``scipy.sparse.csgraph.breadth_first_order``), linear in worlds plus
edges; partitions in a mixed group enter that graph through one auxiliary node per block.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from del_core.models.relations import Partition, Relation, SparseRelation

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["TransitiveClosure"]


@dataclass(frozen=True, eq=False)
class TransitiveClosure:
    """The transitive closure R⁺ of the union R of some agents' relations: w R⁺ v iff a path of
    one step or more, each step in some agent's relation, leads from w to v.

    It is never built as a matrix. For partitions only, w R⁺ v iff w and v lie in the same
    connected component of the union (every block relation is reflexive). Otherwise it is
    represented by a graph over the worlds plus one auxiliary node per partition block (world →
    block node → world) in which w R⁺ v iff a non-empty path leads from w to v.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition, SparseRelation
    >>> a = Partition.from_blocks([[0, 1], [2], [3]], 4)
    >>> b = Partition.from_blocks([[0], [1, 2], [3]], 4)
    >>> TransitiveClosure(("a", "b"), (a, b)).components
    Partition(blocks=[[0, 1, 2], [3]])
    >>> chain = SparseRelation.from_edges([(0, 1), (1, 2)], 3)
    >>> TransitiveClosure(("a",), (chain,)).box(np.array([True, True, False])).tolist()
    [False, False, True]
    """

    agents: tuple[str, ...]
    relations: tuple[Relation, ...]

    def __post_init__(self) -> None:
        if not self.relations or len(self.agents) != len(self.relations):
            raise ValueError("a transitive closure needs one relation per agent, at least one")
        if len({r.n_worlds for r in self.relations}) != 1:
            raise ValueError("the relations of a transitive closure must share their worlds")

    @property
    def n_worlds(self) -> int:
        return self.relations[0].n_worlds

    @cached_property
    def components(self) -> Partition | None:
        """For partitions only, the connected components of the union (None otherwise)."""
        import scipy.sparse as sp

        if not all(isinstance(r, Partition) for r in self.relations):
            return None
        if len(self.relations) == 1:
            return self.relations[0]
        # One edge from each world to its block node in each partition, built directly in CSR
        # form (row w lists its k block nodes): nothing to sort.
        n, k = self.n_worlds, len(self.relations)
        offsets = np.cumsum([n] + [r.n_blocks for r in self.relations])
        block_nodes = np.column_stack([offset + r.labels for offset, r in
                                       zip(offsets[:-1], self.relations, strict=True)])
        count = int(offsets[-1])
        indptr = np.concatenate([np.arange(0, n * k + 1, k), np.full(count - n, n * k)])
        graph = sp.csr_matrix((np.ones(n * k, dtype=np.int8), block_nodes.reshape(-1), indptr),
                              shape=(count, count))
        labels = _csgraph().connected_components(graph, directed=False)[1]
        return Partition(labels[:n])

    @cached_property
    def _block_node_agents(self) -> np.ndarray:
        """The index (into ``agents``) of the partition each auxiliary block node belongs to."""
        owners = [np.full(r.n_blocks, index, dtype=np.int64)
                  for index, r in enumerate(self.relations) if isinstance(r, Partition)]
        return np.concatenate(owners) if owners else np.zeros(0, dtype=np.int64)

    @cached_property
    def _graph(self) -> sp.csr_matrix:
        """Worlds 0..n-1 then the block nodes: every sparse pair as an edge, and for each
        partition block an edge from each member to the block node and back."""
        import scipy.sparse as sp

        n = self.n_worlds
        sources, targets = [], []
        offset = n
        for relation in self.relations:
            if isinstance(relation, Partition):
                worlds = np.arange(n, dtype=np.int64)
                block_nodes = offset + relation.labels
                sources += [worlds, block_nodes]
                targets += [block_nodes, worlds]
                offset += relation.n_blocks
            else:
                sources.append(relation.sources())
                targets.append(relation.indices.astype(np.int64))
        rows = np.concatenate(sources) if sources else np.zeros(0, dtype=np.int64)
        columns = np.concatenate(targets) if targets else np.zeros(0, dtype=np.int64)
        graph = sp.csr_matrix((np.ones(len(rows), dtype=np.int32), (rows, columns)),
                              shape=(offset, offset))
        graph.sum_duplicates()
        graph.data[:] = 1
        return graph

    @cached_property
    def _reverse_graph(self) -> sp.csr_matrix:
        return self._graph.T.tocsr()

    def box(self, operand: np.ndarray) -> np.ndarray:
        """``box(ext)[w]``: ext holds at every v with w R⁺ v (paths of one step or more)."""
        if self.components is not None:
            return self.components.box(operand)
        graph = self._graph
        failing = np.zeros(graph.shape[0], dtype=np.int32)
        failing[: self.n_worlds] = ~operand
        into_failing = np.flatnonzero(graph @ failing)
        if into_failing.size == 0:
            return np.ones(self.n_worlds, dtype=bool)
        # Backwards from the nodes with an edge into a failing world: whatever reaches them (in
        # zero steps or more) reaches a failing world in one step or more.
        reached = _reached_from(self._reverse_graph, into_failing)
        return ~reached[: self.n_worlds]

    def path_to(self, world: int, targets: np.ndarray) -> tuple[tuple[str, int], ...] | None:
        """A path of one step or more from ``world`` to a world marked in ``targets``, found by
        breadth-first search, as (agent, next world) steps; None when no target is reachable.

        The path is a shortest one when the relations are all partitions or all sparse.

        >>> import numpy as np
        >>> from del_core.models.relations import Partition
        >>> a, b = Partition.from_blocks([[0, 1], [2]], 3), Partition.from_blocks([[0], [1, 2]], 3)
        >>> TransitiveClosure(("a", "b"), (a, b)).path_to(0, np.array([False, False, True]))
        (('a', 1), ('b', 2))
        """
        graph = self._graph
        n = self.n_worlds
        first = graph.indices[graph.indptr[world]: graph.indptr[world + 1]]
        if first.size == 0:
            return None
        start = graph.shape[0]
        extended = _with_source(graph, first)
        order, predecessors = _csgraph().breadth_first_order(extended, start, directed=True,
                                                             return_predecessors=True)
        worlds_in_order = order[order < n]
        hits = worlds_in_order[np.asarray(targets, dtype=bool)[worlds_in_order]]
        if hits.size == 0:
            return None
        nodes = [int(hits[0])]
        while predecessors[nodes[-1]] != start:
            nodes.append(int(predecessors[nodes[-1]]))
        nodes.append(world)
        nodes.reverse()
        steps: list[tuple[str, int]] = []
        for index in range(1, len(nodes)):
            here, previous = nodes[index], nodes[index - 1]
            if here >= n:
                continue
            if previous >= n:
                agent = self.agents[int(self._block_node_agents[previous - n])]
            else:
                agent = self._agent_with_pair(previous, here)
            steps.append((agent, here))
        return tuple(steps)

    def _agent_with_pair(self, source: int, target: int) -> str:
        for agent, relation in zip(self.agents, self.relations, strict=True):
            if isinstance(relation, SparseRelation) and relation.matrix[source, target]:
                return agent
        raise AssertionError("a graph edge between worlds comes from a sparse relation")


def _csgraph():
    """``scipy.sparse.csgraph``, imported on first use (it adds a tenth of a second to the
    start of every program that imports the checker, and most formulas never need it)."""
    from scipy.sparse import csgraph

    return csgraph


def _with_source(graph: sp.csr_matrix, first: np.ndarray) -> sp.csr_matrix:
    """The graph with one more node, numbered last, whose edges go to the nodes ``first``."""
    import scipy.sparse as sp

    count = graph.shape[0]
    indptr = np.concatenate([graph.indptr, [graph.indptr[-1] + len(first)]])
    indices = np.concatenate([graph.indices, first])
    data = np.ones(len(indices), dtype=np.int32)
    return sp.csr_matrix((data, indices, indptr), shape=(count + 1, count + 1))


def _reached_from(graph: sp.csr_matrix, starts: np.ndarray) -> np.ndarray:
    """A boolean mask over the graph's nodes: reachable from ``starts`` in zero steps or more."""
    extended = _with_source(graph, starts)
    order = _csgraph().breadth_first_order(extended, graph.shape[0], directed=True,
                                           return_predecessors=False)
    reached = np.zeros(graph.shape[0] + 1, dtype=bool)
    reached[order] = True
    return reached[:-1]
