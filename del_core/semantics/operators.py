"""The modal operators of the checker, one vectorised step each over all worlds: boxes of
relations, their intersection (``D_G``) and transitive closure (``C_G``), and the dynamic
operators that map an extension after an update back to the worlds before it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.semantics.closure import TransitiveClosure
from del_core.syntax.formula import And, Bottom, Formula, Iff, Implies, Not, Or, Top

__all__ = [
    "boolean_connective",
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


# -- Boolean connectives -----------------------------------------------------------------------


def boolean_connective(node: Formula, memo: Mapping[Formula, np.ndarray], n_worlds: int
                       ) -> np.ndarray | None:
    """The extension of a constant or a Boolean connective from its operands' (in ``memo``),
    or None when ``node`` is neither: the connectives are elementwise operations.

    >>> import numpy as np
    >>> from del_core.syntax.formula import Atom
    >>> p, q = Atom("p"), Atom("q")
    >>> memo = {p: np.array([True, False]), q: np.array([True, True])}
    >>> boolean_connective(p & ~q, {**memo, ~q: ~memo[q]}, 2).tolist()
    [False, False]
    """
    match node:
        case Top():
            return np.ones(n_worlds, dtype=bool)
        case Bottom():
            return np.zeros(n_worlds, dtype=bool)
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
    return None


# -- boxes and their group forms ---------------------------------------------------------------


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
