"""The model checker: the extension of a formula, a boolean array over a model's worlds.

``extension(model, φ)[w]`` is whether M, w ⊨ φ (formulas.md gives every truth condition). A
``Checker`` holds one model and a memo: each distinct sub-formula's extension is computed once
and reused by every later formula checked on that model, so checking many formulas on one model
costs little more than checking their distinct sub-formulas.

Evaluation is an iterative post-order walk over the distinct sub-formulas (an explicit stack, no
recursion: formulas ten thousand levels deep are fine), and each operator is one vectorised step
over all worlds at once, never a Python loop over worlds or edges:

- Boolean connectives are numpy operations on the operands' extensions.
- ``K_a``, ``B_a`` are the box of the agent's relation (a per-block reduction for partitions,
  ``(R @ ~ext) == 0`` for sparse relations); ``Kw_a`` two boxes; ``E_G`` their conjunction.
- ``D_G`` is the box of the intersection of the group's relations (computed once per group): the
  meet of the block labels for partitions, the elementwise product for sparse matrices, and for a
  mixed group the sparse pairs that stay inside every partition's blocks.
- ``C_G`` and ``CB_G`` are the box of the transitive closure R⁺ (paths of one step or more) of the
  union of the group's relations. For a group of partitions R⁺ is "same connected component"
  (components computed once per group, then a per-component reduction). Otherwise a world
  satisfies ``C_G φ`` unless it reaches a ¬φ-world in one step or more: one breadth-first search
  backwards from the worlds that have a ¬φ-successor, linear in worlds plus edges
  (``scipy.sparse.csgraph.breadth_first_order``). Partitions in a mixed group enter that graph
  through one auxiliary node per block, so their blocks cost linear, not quadratic, space.
- ``[!φ]ψ`` restricts the model to the φ-worlds once per announced φ, evaluates ψ there (with its
  own memo) and maps the result back; ``[E:e]ψ`` and ``[E]ψ`` build the product M ⊗ E once per
  event model (the kernel ``del_core.semantics.product.product_model``) and map ψ's extension back
  through each new world's origin.

Atoms the model never mentions are false everywhere; an agent the model does not have raises
``UnknownAgentError``; an event model or event that is not known raises ``ModelError``.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.syntax.formula import Atom, Knows, Not
>>> coin = KripkeModel(("a",), ("heads", "tails"), ("p",), np.array([[True], [False]]),
...                    {"a": Partition.total(2)}, designated=(0,))
>>> extension(coin, Atom("p")).tolist(), check(coin, Not(Knows("a", Atom("p"))))
([True, False], True)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import Enum
from functools import cached_property
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from del_core.errors import DelError, ModelError
from del_core.models.events import EventModel, event_model_cycle
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation, readonly
from del_core.semantics.product import product_model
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
    as_formula,
)

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = [
    "KNOWLEDGE",
    "BELIEF",
    "RelationKind",
    "Checker",
    "Restriction",
    "Product",
    "TransitiveClosure",
    "as_formula",
    "world_index",
    "extension",
    "check",
    "holds_at",
    "worlds_where",
    "knows",
    "knows_whether",
    "everybody_knows",
    "intersect_relations",
    "distributed_knowledge",
    "common_knowledge",
    "box_after_announcement",
    "diamond_after_announcement",
    "box_after_events",
    "diamond_after_events",
]

class RelationKind(str, Enum):
    """Which relations a modality quantifies over: ``K``, ``E``, ``D``, ``C`` use knowledge;
    ``B`` and ``CB`` use the belief relations (an agent without one believes by knowledge).
    Members equal their text (``RelationKind.BELIEF == "belief"``)."""

    KNOWLEDGE = "knowledge"
    BELIEF = "belief"


#: The knowledge relations (``K``, ``E``, ``D``, ``C``).
KNOWLEDGE = RelationKind.KNOWLEDGE
#: The belief relations (``B``, ``CB``).
BELIEF = RelationKind.BELIEF




# -- the modal operators, one vectorised step each ----------------------------------------------


def knows(relation: Relation, operand: np.ndarray) -> np.ndarray:
    """``K_a φ`` (and ``B_a φ`` over the belief relation): true at w iff φ holds at every v with
    w R_a v (vacuously at a world with no successor).

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> knows(Partition.from_blocks([[0, 1], [2]], 3), np.array([True, False, True])).tolist()
    [False, False, True]
    """
    return relation.box(operand)


def knows_whether(relation: Relation, operand: np.ndarray) -> np.ndarray:
    """``Kw_a φ``: true at w iff ``K_a φ | K_a !φ`` holds at w.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> blocks = Partition.from_blocks([[0, 1], [2, 3]], 4)
    >>> knows_whether(blocks, np.array([True, True, True, False])).tolist()
    [True, True, False, False]
    """
    return relation.box(operand) | relation.box(~operand)


def everybody_knows(relations: Sequence[Relation], operand: np.ndarray) -> np.ndarray:
    """``E_G φ``: true at w iff ``K_a φ`` holds at w for every agent a of the group G.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> a, b = Partition.from_blocks([[0, 1], [2]], 3), Partition.from_blocks([[0], [1, 2]], 3)
    >>> everybody_knows([a, b], np.array([True, True, False])).tolist()
    [True, False, False]
    """
    result = np.ones(operand.shape[0], dtype=bool)
    for relation in relations:
        result &= relation.box(operand)
    return result


def intersect_relations(relations: Sequence[Relation]) -> Relation:
    """The intersection of relations over the same worlds: w R v iff w R_a v for every one.

    Partitions meet into the partition of their combined block labels (``np.unique`` over label
    pairs, one relation at a time); sparse relations multiply elementwise; in a mixed list the
    sparse pairs are kept where both worlds share every partition's block.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> a = Partition.from_blocks([[0, 1, 2], [3]], 4)
    >>> b = Partition.from_blocks([[0, 1], [2, 3]], 4)
    >>> intersect_relations([a, b])
    Partition(blocks=[[0, 1], [2], [3]])
    """
    import scipy.sparse as sp

    if not relations:
        raise ValueError("cannot intersect an empty list of relations")
    if len(relations) == 1:
        return relations[0]
    partitions = [r for r in relations if isinstance(r, Partition)]
    matrices = [r.matrix for r in relations if isinstance(r, SparseRelation)]
    if not matrices:
        labels = partitions[0].labels
        for partition in partitions[1:]:
            combined = labels * max(partition.n_blocks, 1) + partition.labels
            labels = np.unique(combined, return_inverse=True)[1].reshape(-1)
        return Partition(labels)
    matrix = matrices[0]
    for other in matrices[1:]:
        matrix = sp.csr_matrix(matrix.multiply(other), dtype=bool)
    if partitions:
        pairs = matrix.tocoo()
        kept = np.ones(pairs.nnz, dtype=bool)
        for partition in partitions:
            kept &= partition.labels[pairs.row] == partition.labels[pairs.col]
        matrix = sp.csr_matrix((np.ones(int(kept.sum()), dtype=bool),
                                (pairs.row[kept], pairs.col[kept])), shape=matrix.shape)
    return SparseRelation(matrix)


def distributed_knowledge(relations: Sequence[Relation], operand: np.ndarray) -> np.ndarray:
    """``D_G φ``: true at w iff φ holds at every v that every agent of G considers possible
    from w (the box of the intersection of the group's relations).

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> a, b = Partition.from_blocks([[0, 1, 2]], 3), Partition.from_blocks([[0, 1], [2]], 3)
    >>> distributed_knowledge([a, b], np.array([True, True, False])).tolist()
    [True, True, False]
    """
    return intersect_relations(relations).box(operand)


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
                pairs = relation.matrix.tocoo()
                sources.append(pairs.row.astype(np.int64))
                targets.append(pairs.col.astype(np.int64))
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


def common_knowledge(closure: TransitiveClosure, operand: np.ndarray) -> np.ndarray:
    """``C_G φ`` (and ``CB_G φ`` over belief relations): true at w iff φ holds at every v at the
    end of a path of one step or more from w, each step in the relation of some agent of G.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition, SparseRelation
    >>> a = Partition.from_blocks([[0, 1], [2], [3]], 4)
    >>> b = Partition.from_blocks([[0], [1, 2], [3]], 4)
    >>> common_knowledge(TransitiveClosure(("a", "b"), (a, b)),
    ...                  np.array([True, True, False, True])).tolist()
    [False, False, False, True]
    >>> dead_end = SparseRelation.from_edges([(0, 1)], 2)
    >>> common_knowledge(TransitiveClosure(("a",), (dead_end,)), np.array([True, False])).tolist()
    [False, True]
    """
    return closure.box(operand)


def box_after_announcement(announced: np.ndarray, operand_after: np.ndarray) -> np.ndarray:
    """``[!φ]ψ``: true at w iff φ is false at w, or ψ holds at w in the model restricted to the
    φ-worlds. ``operand_after`` is ψ's extension over the restricted model, in world order.

    >>> import numpy as np
    >>> box_after_announcement(np.array([True, False, True]), np.array([False, True])).tolist()
    [False, True, True]
    """
    result = ~announced
    result[announced] = operand_after
    return result


def diamond_after_announcement(announced: np.ndarray, operand_after: np.ndarray) -> np.ndarray:
    """``<!φ>ψ``: true at w iff φ holds at w and ψ holds at w after announcing φ.

    >>> import numpy as np
    >>> diamond_after_announcement(np.array([True, False, True]), np.array([False, True])).tolist()
    [False, False, True]
    """
    result = np.zeros(announced.shape[0], dtype=bool)
    result[announced] = operand_after
    return result


def box_after_events(n_worlds: int, world_of: np.ndarray, chosen: np.ndarray,
                     operand_after: np.ndarray) -> np.ndarray:
    """``[E:e]ψ`` and ``[E]ψ``: true at w iff ψ holds at every pair (w, e) of the product whose
    event is among the ``chosen`` ones (e alone, or E's designated events); a pair exists iff
    pre(e) holds at w. Arrays over the product's worlds: ``world_of`` (origin world), ``chosen``,
    ``operand_after`` (ψ's extension).

    >>> import numpy as np
    >>> box_after_events(3, np.array([0, 0, 1]), np.array([True, True, True]),
    ...                  np.array([True, False, True])).tolist()
    [False, True, True]
    """
    result = np.ones(n_worlds, dtype=bool)
    result[world_of[chosen & ~operand_after]] = False
    return result


def diamond_after_events(n_worlds: int, world_of: np.ndarray, chosen: np.ndarray,
                         operand_after: np.ndarray) -> np.ndarray:
    """``<E:e>ψ`` and ``<E>ψ``: true at w iff some chosen event e is executable at w (pre(e)
    holds, so (w, e) is in the product) and ψ holds at (w, e).

    >>> import numpy as np
    >>> diamond_after_events(3, np.array([0, 0, 1]), np.array([True, True, True]),
    ...                      np.array([True, False, False])).tolist()
    [True, False, False]
    """
    result = np.zeros(n_worlds, dtype=bool)
    result[world_of[chosen & operand_after]] = True
    return result


# -- the checker ------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Restriction:
    """The model after a public announcement: a checker for the sub-model on the announced
    formula's worlds, and ``kept[k]``, the world of the original model that world k is."""

    checker: Checker
    kept: np.ndarray


@dataclass(frozen=True, eq=False)
class Product:
    """The full product M ⊗ E: a checker for it, the event model, and each new world's origin
    (``world_of[k]`` in M, ``event_of[k]`` in E)."""

    checker: Checker
    event_model: EventModel
    world_of: np.ndarray
    event_of: np.ndarray


_DYNAMIC = (Announcement, AnnouncementDual, EventUpdate, EventUpdateDual)


class Checker:
    """A model and the memo of its sub-formulas' extensions.

    Every distinct sub-formula is evaluated once per checker; models derived by announcements
    and event updates inside formulas get checkers of their own, built once and kept.
    Extensions are read-only arrays owned by the memo, which keeps one byte per world for each
    distinct sub-formula seen as long as the checker lives. ``event_models`` names the event
    models that ``[E:e]ψ`` formulas refer to.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom, Knows
    >>> coin = KripkeModel(("a",), ("heads", "tails"), ("p",), np.array([[True], [False]]),
    ...                    {"a": Partition.total(2)}, designated=(0,))
    >>> checker = Checker(coin)
    >>> checker.check(Atom("p")), checker.check(Knows("a", Atom("p"))), checker.computed
    (True, False, 2)
    """

    def __init__(self, model: KripkeModel,
                 event_models: Mapping[str, EventModel] | None = None) -> None:
        if not isinstance(model, KripkeModel):
            raise TypeError(f"expected a KripkeModel, got {type(model).__name__}")
        self._model = model
        self._event_models: Mapping[str, EventModel] = MappingProxyType(dict(event_models or {}))
        self._extensions: dict[Formula, np.ndarray] = {}
        self._intersections: dict[tuple[str, tuple[str, ...]], Relation] = {}
        self._closures: dict[tuple[str, tuple[str, ...]], TransitiveClosure] = {}
        self._restrictions: dict[Formula, Restriction] = {}
        self._products: dict[str, Product] = {}
        self._computed = 0

    @property
    def model(self) -> KripkeModel:
        """The model this checker evaluates formulas on."""
        return self._model

    @property
    def event_models(self) -> Mapping[str, EventModel]:
        """The event models ``[E:e]ψ`` can name, by name (read-only)."""
        return self._event_models

    @property
    def computed(self) -> int:
        """How many extensions this checker has computed (one per distinct sub-formula)."""
        return self._computed

    # -- queries ----------------------------------------------------------------------------

    def extension(self, formula: Formula | str) -> np.ndarray:
        """The read-only boolean array over worlds: where the formula holds.

        >>> import numpy as np
        >>> from del_core.models.kripke import KripkeModel
        >>> from del_core.models.relations import Partition
        >>> from del_core.syntax.formula import Atom
        >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
        ...                     {"a": Partition.identity(2)}, designated=(0,))
        >>> Checker(model).extension(~Atom("p")).tolist()
        [False, True]
        """
        return _evaluate(self, as_formula(formula))

    def check(self, formula: Formula | str) -> bool:
        """Whether the formula holds at every designated world (a ``ModelError`` if none)."""
        if not self._model.designated:
            raise ModelError("the model has no designated world: check a formula at a world "
                             "(holds_at) or get its extension instead")
        return bool(self.extension(formula)[list(self._model.designated)].all())

    def holds_at(self, world: int | str, formula: Formula | str) -> bool:
        """Whether the formula holds at one world, given by index or by name."""
        return bool(self.extension(formula)[self._model.world(world)])

    def worlds_where(self, formula: Formula | str) -> tuple[str, ...]:
        """The names of the worlds where the formula holds, in world order."""
        names = self._model.world_names
        return tuple(names[w] for w in np.flatnonzero(self.extension(formula)))

    # -- derived structure, each built once ---------------------------------------------------

    def relations(self, group: Sequence[str], kind: RelationKind | str = KNOWLEDGE
                  ) -> tuple[Relation, ...]:
        """The knowledge (or belief) relations of the group's agents, in group order; an
        agent the model does not have is an ``UnknownAgentError`` naming it."""
        model = self._model
        if kind not in (KNOWLEDGE, BELIEF):
            raise ValueError(f"relation kind must be {KNOWLEDGE.value!r} or {BELIEF.value!r}, "
                             f"not {kind!r}")
        relation_of = model.knowledge_relation if kind == KNOWLEDGE else model.belief_relation
        return tuple(relation_of(agent) for agent in group)

    def intersection(self, group: tuple[str, ...], kind: RelationKind | str = KNOWLEDGE
                     ) -> Relation:
        """The intersection of the group's relations (``D_G``), built once per group."""
        key = (kind, group)
        if key not in self._intersections:
            self._intersections[key] = intersect_relations(self.relations(group, kind))
        return self._intersections[key]

    def closure(self, group: tuple[str, ...], kind: RelationKind | str = KNOWLEDGE
                ) -> TransitiveClosure:
        """The transitive closure of the union of the group's relations (``C_G``, ``CB_G``)."""
        key = (kind, group)
        if key not in self._closures:
            self._closures[key] = TransitiveClosure(tuple(group), self.relations(group, kind))
        return self._closures[key]

    def after_announcement(self, announced: Formula | str) -> Restriction:
        """The model restricted to the worlds where ``announced`` holds, names kept (built
        once per announced formula; ``[!φ]ψ`` evaluates ψ with its checker).

        >>> import numpy as np
        >>> from del_core.models.kripke import KripkeModel
        >>> from del_core.models.relations import Partition
        >>> from del_core.syntax.formula import Atom
        >>> model = KripkeModel(("a",), ("w0", "w1", "w2"), ("p",),
        ...                     np.array([[True], [False], [True]]), {"a": Partition.total(3)},
        ...                     designated=(0,))
        >>> after = Checker(model).after_announcement(Atom("p"))
        >>> after.checker.model.world_names, after.kept.tolist()
        (('w0', 'w2'), [0, 2])
        """
        announced = as_formula(announced)
        if announced not in self._restrictions:
            kept = np.flatnonzero(self.extension(announced))
            restricted = self._model.restrict(kept)
            self._restrictions[announced] = Restriction(
                Checker(restricted, self._event_models), readonly(kept))
        return self._restrictions[announced]

    def event_model(self, name: str) -> EventModel:
        """The event model called ``name`` (a ``ModelError`` naming it if unknown)."""
        try:
            return self._event_models[name]
        except KeyError:
            known = ", ".join(sorted(self._event_models)) or "none given"
            raise ModelError(f"unknown event model {name!r} (known event models: {known})"
                             ) from None

    def preconditions(self, event_model: EventModel) -> np.ndarray:
        """The matrix P[w, e]: M, w ⊨ pre(e), over this model's worlds and the events."""
        return np.column_stack(
            [self.extension(pre) for pre in event_model.preconditions]
        ).reshape(self._model.n_worlds, event_model.n_events)

    def after_update(self, name: str) -> Product:
        """The full product of the model with the event model called ``name`` (built once per
        event model; ``[E:e]ψ`` evaluates ψ with its checker).

        >>> import numpy as np
        >>> from del_core.models.event_builders import factual_change_event
        >>> from del_core.models.kripke import KripkeModel
        >>> from del_core.models.relations import Partition
        >>> from del_core.syntax.formula import Atom, Not
        >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
        ...                     {"a": Partition.total(2)}, designated=(0,))
        >>> flip = {"F": factual_change_event({"p": Not(Atom("p"))}, ("a",))}
        >>> product = Checker(model, flip).after_update("F")
        >>> product.checker.model.world_names, product.world_of.tolist()
        (('w0.e', 'w1.e'), [0, 1])
        """
        if name not in self._products:
            event_model = self.event_model(name)
            cycle = event_model_cycle(name, self._event_models)
            if cycle is not None:
                raise ModelError(
                    f"event model {name!r} is defined in terms of itself "
                    f"({' -> '.join(cycle)}): the pre- and postconditions of an event model "
                    "cannot use [E:e] of that event model, directly or through others")
            event_model.check_agents(self._model.agents)
            product, world_of, event_of = product_model(
                self._model, event_model, self.preconditions(event_model), self.extension)
            self._products[name] = Product(
                Checker(product, self._event_models), event_model,
                readonly(np.asarray(world_of, dtype=np.int64)),
                readonly(np.asarray(event_of, dtype=np.int64)))
        return self._products[name]

    def chosen_events(self, node: EventUpdate | EventUpdateDual) -> np.ndarray:
        """Over the product's worlds: whether a world's event is the one ``[E:e]`` names, or
        for ``[E]``, one of E's designated events."""
        event_model = self.event_model(node.model)
        wanted = self._event_index(event_model, node)
        product = self.after_update(node.model)
        if wanted is not None:
            return product.event_of == wanted
        designated = np.zeros(event_model.n_events, dtype=bool)
        designated[list(event_model.designated)] = True
        return designated[product.event_of]

    @staticmethod
    def _event_index(event_model: EventModel, node: EventUpdate | EventUpdateDual) -> int | None:
        if node.event is None:
            return None
        try:
            return event_model.event(node.event)
        except ModelError:
            raise ModelError(f"unknown event {node.event!r} of event model {node.model!r} "
                             f"(its events: {', '.join(event_model.event_names)})") from None

    # -- evaluation steps ---------------------------------------------------------------------

    def _inner(self, node: Formula) -> Checker | None:
        """The checker a dynamic modality evaluates its operand in (None for static nodes)."""
        if isinstance(node, (Announcement, AnnouncementDual)):
            return self.after_announcement(node.announced).checker
        if isinstance(node, (EventUpdate, EventUpdateDual)):
            self._event_index(self.event_model(node.model), node)
            return self.after_update(node.model).checker
        return None

    def _compute(self, node: Formula, inner: Checker | None) -> np.ndarray:
        """The extension of ``node`` from its operands' (already in the memo)."""
        memo = self._extensions
        n = self._model.n_worlds
        match node:
            case Top():
                return np.ones(n, dtype=bool)
            case Bottom():
                return np.zeros(n, dtype=bool)
            case AtomicFormula():
                return np.array(self._model.atom_extension(node.key), dtype=bool)
            case Not(operand=operand):
                return ~memo[operand]
            case And(operands=operands):
                result = memo[operands[0]].copy()
                for operand in operands[1:]:
                    result &= memo[operand]
                return result
            case Or(operands=operands):
                result = memo[operands[0]].copy()
                for operand in operands[1:]:
                    result |= memo[operand]
                return result
            case Implies(left=left, right=right):
                return ~memo[left] | memo[right]
            case Iff(left=left, right=right):
                return memo[left] == memo[right]
            case Knows(agent=agent, operand=operand):
                return knows(self._model.knowledge_relation(agent), memo[operand])
            case Believes(agent=agent, operand=operand):
                return knows(self._model.belief_relation(agent), memo[operand])
            case KnowsWhether(agent=agent, operand=operand):
                return knows_whether(self._model.knowledge_relation(agent), memo[operand])
            case EverybodyKnows(group=group, operand=operand):
                return everybody_knows(self.relations(group), memo[operand])
            case DistributedKnowledge(group=group, operand=operand):
                return self.intersection(group).box(memo[operand])
            case CommonKnowledge(group=group, operand=operand):
                return common_knowledge(self.closure(group), memo[operand])
            case CommonBelief(group=group, operand=operand):
                return common_knowledge(self.closure(group, BELIEF), memo[operand])
            case Announcement(announced=announced, operand=operand):
                assert inner is not None
                return box_after_announcement(memo[announced], inner._extensions[operand])
            case AnnouncementDual(announced=announced, operand=operand):
                assert inner is not None
                return diamond_after_announcement(memo[announced], inner._extensions[operand])
            case EventUpdate(operand=operand):
                assert inner is not None
                product = self.after_update(node.model)
                return box_after_events(n, product.world_of, self.chosen_events(node),
                                        inner._extensions[operand])
            case EventUpdateDual(operand=operand):
                assert inner is not None
                product = self.after_update(node.model)
                return diamond_after_events(n, product.world_of, self.chosen_events(node),
                                            inner._extensions[operand])
        raise DelError(f"the model checker cannot evaluate a {type(node).__name__} formula")


def _prerequisites(node: Formula) -> tuple[Formula, ...]:
    """The sub-formulas evaluated in the same model before ``node``."""
    if isinstance(node, (Announcement, AnnouncementDual)):
        return (node.announced,)
    if isinstance(node, (EventUpdate, EventUpdateDual)):
        return ()
    return node.children()


def _evaluate(checker: Checker, formula: Formula) -> np.ndarray:
    """Post-order over the distinct sub-formulas not yet in the memo, with an explicit stack of
    (checker, formula, expanded) items; a dynamic modality moves its operand to the checker of
    the announced or updated model."""
    known = checker._extensions.get(formula)
    if known is not None:
        return known
    stack: list[tuple[Checker, Formula, bool]] = [(checker, formula, False)]
    while stack:
        context, node, expanded = stack.pop()
        memo = context._extensions
        if node in memo:
            continue
        if not expanded:
            stack.append((context, node, True))
            stack.extend((context, child, False)
                         for child in reversed(_prerequisites(node)) if child not in memo)
            continue
        inner = context._inner(node) if isinstance(node, _DYNAMIC) else None
        if inner is not None and node.operand not in inner._extensions:  # type: ignore[attr-defined]
            stack.append((context, node, True))
            stack.append((inner, node.operand, False))  # type: ignore[attr-defined]
            continue
        memo[node] = readonly(context._compute(node, inner))
        context._computed += 1
    return checker._extensions[formula]


def world_index(model: KripkeModel, world: int | str) -> int:
    """The index of a world given by index or by name: ``model.world(world)``, kept here for
    the callers that import it from this module."""
    return model.world(world)


# -- one-shot facades ---------------------------------------------------------------------------


def extension(model: KripkeModel, formula: Formula | str,
              event_models: Mapping[str, EventModel] | None = None) -> np.ndarray:
    """The boolean array over the model's worlds where the formula holds (read-only).

    Builds a fresh ``Checker``; to check several formulas on one model, keep a ``Checker``.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom, KnowsWhether
    >>> model = KripkeModel(("a",), ("w0", "w1", "w2"), ("p",), np.array([[True], [False], [True]]),
    ...                     {"a": Partition.from_blocks([[0, 1], [2]], 3)}, designated=(0,))
    >>> extension(model, KnowsWhether("a", Atom("p"))).tolist()
    [False, False, True]
    """
    return Checker(model, event_models).extension(formula)


def check(model: KripkeModel, formula: Formula | str,
          event_models: Mapping[str, EventModel] | None = None) -> bool:
    """M ⊨ φ: the formula holds at every designated world. A model with no designated world is
    a ``ModelError``.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom, Knows
    >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [True]]),
    ...                     {"a": Partition.total(2)}, designated=(0, 1))
    >>> check(model, Knows("a", Atom("p")))
    True
    """
    return Checker(model, event_models).check(formula)


def holds_at(model: KripkeModel, world: int | str, formula: Formula | str,
             event_models: Mapping[str, EventModel] | None = None) -> bool:
    """M, w ⊨ φ for one world w, given by index or by name.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom
    >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
    ...                     {"a": Partition.total(2)}, designated=(0,))
    >>> holds_at(model, "w1", Atom("p")), holds_at(model, 0, Atom("p"))
    (False, True)
    """
    return Checker(model, event_models).holds_at(world, formula)


def worlds_where(model: KripkeModel, formula: Formula | str,
                 event_models: Mapping[str, EventModel] | None = None) -> tuple[str, ...]:
    """The names of the worlds where the formula holds, in the model's world order.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom
    >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
    ...                     {"a": Partition.total(2)}, designated=(0,))
    >>> worlds_where(model, ~Atom("p"))
    ('w1',)
    """
    return Checker(model, event_models).worlds_where(formula)
