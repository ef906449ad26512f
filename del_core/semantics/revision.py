"""Belief revision: an agent whose beliefs an observation contradicted comes to believe the most
plausible worlds it still considers possible.

The product update keeps a belief edge (w, e) -> (v, f) only where both w -> v and e -> f are
belief edges; when the actual observation rules out every world an agent believed, its belief
relation is left with no successor and the agent believes ``false`` (``B_a false`` holds). This
is the revision step of plausibility models (Baltag and Smets, "A qualitative theory of dynamic
interactive belief revision", 2008): a plausibility ``rank`` per world (lower is more plausible)
orders what the agent knows, and where its belief is empty at w it comes to believe the
lowest-ranked worlds of its knowledge relation at w,

    B'_a(w) = B_a(w)                                   if B_a(w) is not empty,
    B'_a(w) = {v in K_a(w) : rank(v) = min rank(K_a(w))}   otherwise.

With every rank equal (the default) a contradicted agent falls back on what it knows. When
belief is constant on each knowledge cell and inside it (as every model built from partitions and
event models with that property is), the revised relation is KD45 again.

>>> import numpy as np
>>> import scipy.sparse as sp
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition, SparseRelation
>>> model = KripkeModel(("a",), ("w0", "w1", "w2"), ("p", "q"),
...     np.array([[True, False], [False, True], [False, False]]),
...     {"a": Partition.total(3)}, (1,),
...     belief={"a": SparseRelation(sp.csr_matrix((3, 3), dtype=bool))})
>>> model.check("B_a false")
True
>>> revised = revise_beliefs(model, ranks=[2, 1, 1])
>>> revised.check("B_a !p & !B_a q & !B_a false")
True
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
import scipy.sparse as sp

from del_core.errors import ModelError, UnknownAgentError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation

__all__ = ["revise_beliefs", "contradicted_agents"]


def _ranks_of(model: KripkeModel, ranks: Sequence[int] | np.ndarray | None) -> np.ndarray:
    if ranks is None:
        return np.zeros(model.n_worlds, dtype=np.int64)
    values = np.asarray(ranks)
    if values.shape != (model.n_worlds,):
        raise ModelError(f"revise_beliefs: ranks must give one number per world "
                         f"({model.n_worlds}), not an array of shape {values.shape}")
    if not np.issubdtype(values.dtype, np.number) or not np.all(np.isfinite(values)):
        raise ModelError("revise_beliefs: ranks must be finite numbers")
    return values


def _empty_rows(relation: Relation) -> np.ndarray:
    if isinstance(relation, Partition):
        return np.zeros(relation.n_worlds, dtype=bool)  # reflexive: never empty
    return np.diff(relation.to_csr().indptr) == 0


def contradicted_agents(model: KripkeModel) -> tuple[str, ...]:
    """The agents that believe ``false`` at some world (their belief relation has a world with
    no successor), in the model's agent order."""
    return tuple(agent for agent in model.agents
                 if _empty_rows(model.belief_relation(agent)).any())


def _best_in_blocks(knowledge: Partition, sources: np.ndarray, ranks: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The edges from each world of ``sources`` to the lowest-ranked worlds of its block,
    without building the partition's (block size squared) matrix."""
    labels = knowledge.labels
    lowest = np.full(knowledge.n_blocks, np.inf)
    np.minimum.at(lowest, labels, ranks)
    best = np.flatnonzero(ranks == lowest[labels])
    best = best[np.argsort(labels[best], kind="stable")]
    counts = np.bincount(labels[best], minlength=knowledge.n_blocks)
    starts = np.cumsum(counts) - counts
    per_source = counts[labels[sources]]
    rows = np.repeat(sources, per_source)
    offsets = np.arange(rows.size) - np.repeat(np.cumsum(per_source) - per_source, per_source)
    return rows, best[starts[labels[rows]] + offsets]


def _best_in_rows(knowledge: Relation, sources: np.ndarray, ranks: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The edges from each world of ``sources`` to its lowest-ranked knowledge successors."""
    known = knowledge.to_csr()
    rows = np.repeat(np.arange(known.shape[0]), np.diff(known.indptr))
    wanted = np.zeros(known.shape[0], dtype=bool)
    wanted[sources] = True
    keep = wanted[rows]
    rows, columns = rows[keep], known.indices[keep]
    if rows.size:
        lowest = np.full(known.shape[0], np.inf)
        np.minimum.at(lowest, rows, ranks[columns])
        best = ranks[columns] == lowest[rows]
        rows, columns = rows[best], columns[best]
    return rows, columns


def _revised(knowledge: Relation, belief: Relation, ranks: np.ndarray) -> SparseRelation:
    """The belief relation with every successor-less row replaced by the lowest-ranked worlds of
    the same row of the knowledge relation."""
    sources = np.flatnonzero(_empty_rows(belief))
    pick = _best_in_blocks if isinstance(knowledge, Partition) else _best_in_rows
    rows, columns = pick(knowledge, sources, ranks)
    n = knowledge.n_worlds
    fallback = sp.csr_matrix((np.ones(rows.size, dtype=bool), (rows, columns)), shape=(n, n))
    return SparseRelation((belief.to_csr() + fallback).astype(bool))


def revise_beliefs(model: KripkeModel, ranks: Sequence[int] | np.ndarray | None = None, *,
                   agents: Iterable[str] | None = None) -> KripkeModel:
    """The model with each contradicted belief revised (see the module): where an agent's belief
    relation has no successor at w, the agent comes to believe the worlds of its knowledge
    relation at w of lowest ``ranks`` (one number per world, lower is more plausible; all equal
    by default, so the agent believes what it knows). Only ``agents`` are revised (all by
    default); worlds, names, valuation, knowledge and designated worlds are kept, and a model
    with nothing to revise comes back as is.

    Raises ``ModelError`` for ranks of the wrong shape and ``UnknownAgentError`` for an agent
    the model does not have.
    """
    values = _ranks_of(model, ranks)
    chosen = model.agents if agents is None else tuple(agents)
    for agent in chosen:
        if agent not in model.knowledge:
            raise UnknownAgentError(f"revise_beliefs: unknown agent {agent!r} (the model's "
                                    f"agents: {', '.join(model.agents)})")
    belief: dict[str, Relation] = dict(model.belief)
    changed = False
    for agent in chosen:
        relation = model.belief_relation(agent)
        if _empty_rows(relation).any():
            belief[agent] = _revised(model.knowledge[agent], relation, values)
            changed = True
    if not changed:
        return model
    return KripkeModel(model.agents, model.world_names, model.atoms, model.valuation,
                       model.knowledge, model.designated, belief)
