"""Bisimilarity of worlds across two models, and of pointed models: the largest bisimulation
(or k-bisimilarity, for a depth k) of the two models' disjoint union.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> model = KripkeModel(("a",), ("w0", "w1", "w2"), ("p",),
...     np.array([[True], [True], [False]]), {"a": Partition.total(3)}, (1,))
>>> from del_core.semantics.bisimulation import contract
>>> bisimilar(model, "w1", contract(model), "w0")
True
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from del_core.errors import ModelError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.semantics.bisimulation import checked_depth, refined_classes
from del_core.semantics.bounded import checked_levels
from del_core.semantics.refinement import level_classes

__all__ = ["bisimilar", "bisimilar_models"]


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


def _union_classes(model1: KripkeModel, model2: KripkeModel, depth: int | None,
                   agents: Sequence[Iterable[str]] | None = None) -> np.ndarray:
    """The bisimulation classes (of ``depth``-bisimilarity, if given, along ``agents[d]`` at
    level d, if given) of the two models' disjoint union (the second's worlds after the
    first's), atoms matched by valuation key."""
    atoms = sorted(set(model1.atoms) | set(model2.atoms))
    valuation = np.vstack([_aligned_valuation(model1, atoms), _aligned_valuation(model2, atoms)])
    relations = {
        agent: [_disjoint_union(relation_of(model1, agent), relation_of(model2, agent))
                for relation_of in (KripkeModel.knowledge_relation, KripkeModel.belief_relation)]
        for agent in model1.agents
    }
    depth = checked_depth(depth)
    if agents is None:
        return refined_classes(valuation, [r for rs in relations.values() for r in rs], depth)
    if depth is None:
        raise ModelError("bisimilar_models: agents per level need a depth")
    levels = checked_levels(model1, depth, agents)
    return level_classes(valuation, [[r for a in level for r in relations[a]]
                                     for level in levels])[0]


def bisimilar(model1: KripkeModel, world1: int | str, model2: KripkeModel, world2: int | str,
              *, depth: int | None = None) -> bool:
    """Whether ``world1`` of ``model1`` and ``world2`` of ``model2`` (indices or names) are
    bisimilar: related by the largest bisimulation of the two models' disjoint union, for
    every agent's knowledge and belief relation. Atoms are matched by valuation key, so the
    models' atom orders do not matter. The models must have the same agents. With ``depth`` =
    k: whether they are k-bisimilar (no formula of modal depth at most k of K, B, Kw and E tells
    them apart).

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
    classes = _union_classes(model1, model2, depth)
    return bool(classes[index1] == classes[model1.n_worlds + index2])


def bisimilar_models(model1: KripkeModel, model2: KripkeModel, *, depth: int | None = None,
                     agents: Sequence[Iterable[str]] | None = None) -> bool:
    """Whether two multi-pointed models are bisimilar as pointed models: every designated world
    of each is bisimilar to some designated world of the other (so both satisfy the same
    formulas without distributed knowledge; with ``depth`` = k, k-bisimilar, so both satisfy the
    same formulas of modal depth at most k of K, B, Kw and E; with ``agents`` too, only those
    whose modalities at nesting level d are of ``agents[d]``, as
    :func:`~del_core.semantics.bounded.bounded_contraction` keeps). One refinement of the
    disjoint union answers it.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> two = KripkeModel(("a",), ("v0", "v1"), ("p",), np.array([[True], [False]]),
    ...     {"a": Partition.total(2)}, (0, 1))
    >>> bisimilar_models(two, two.with_designated([0])), bisimilar_models(two, two)
    (False, True)
    """
    _check_same_agents(model1, model2, "bisimilar_models")
    classes = _union_classes(model1, model2, depth, agents)
    first = set(classes[list(model1.designated)].tolist())
    second = set(classes[[model1.n_worlds + w for w in model2.designated]].tolist())
    return first == second
