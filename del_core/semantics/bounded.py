"""The bounded contraction: a model cut down to what its designated worlds can see within k
steps, and merged as far as formulas of modal depth k can tell.

A formula of modal depth k, evaluated at a designated world, looks at most k steps along the
relations, and at a world d steps away it looks only k - d further. So worlds more than k steps
from every designated world can go, and two worlds d steps away can be merged when they are
(k - d)-bisimilar. What remains is (k-bisimilar at the designated worlds to) the model, and often
far smaller than the model's k-bisimulation quotient, whose every world keeps k levels. The
result is then contracted by bisimulation, which merges what is alike at different distances.

It stays exact through later updates: an update by an event model whose pre- and postconditions
are propositional keeps k-bisimilarity, its product never brings a world nearer to the
designated ones than its origin was, and belief revision by valuation ranks keeps
k-bisimilarity as well. Knowledge partitions stay partitions: a merged class whose worlds lie
in blocks that meet different classes is split until none is (merging less is always exact).
Not every frame property is kept: a merged world believes what its members believed together,
which may not be KD45, and worlds k steps away keep only their edges to worlds that remain.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import SparseRelation
>>> chain = KripkeModel(("a",), ("w0", "w1", "w2", "w3"), ("p",),
...     np.array([[False], [False], [False], [True]]),
...     {"a": SparseRelation.from_edges([(0, 1), (1, 2), (2, 3)], 4)}, (0,))
>>> bounded_contraction(chain, 1).world_names
('w0', 'w1')
>>> bounded_contraction(chain, 1).check("K_a !p"), chain.check("K_a !p")
(True, True)
"""

from __future__ import annotations

import numpy as np

from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.semantics.bisimulation import (
    block_quotient,
    checked_depth,
    contract,
    quotient_by,
    refinement_rounds,
    relations_of,
    smallest_names,
    split_for_partitions,
)

__all__ = ["bounded_contraction", "distances"]


def _successors(relation: Relation, frontier: np.ndarray) -> np.ndarray:
    """A mask of the worlds some world of the mask ``frontier`` relates to."""
    if isinstance(relation, Partition):
        blocks = np.zeros(relation.n_blocks, dtype=bool)
        blocks[relation.labels[frontier]] = True
        return blocks[relation.labels]
    return (relation.to_csr().T @ frontier.astype(np.int32)) > 0


def distances(model: KripkeModel, depth: int) -> np.ndarray:
    """Each world's number of steps from the nearest designated world along any relation of
    any agent, or -1 for worlds more than ``depth`` steps away."""
    relations = {id(r): r for r in relations_of(model)}.values()
    distance = np.full(model.n_worlds, -1, dtype=np.int64)
    frontier = model.designated_mask
    distance[frontier] = 0
    for step in range(1, depth + 1):
        reached = np.zeros(model.n_worlds, dtype=bool)
        for relation in relations:
            reached |= _successors(relation, frontier)
        frontier = reached & (distance < 0)
        if not frontier.any():
            break
        distance[frontier] = step
    return distance


def _quotient(relation: Relation, kept: np.ndarray, node: np.ndarray, n_nodes: int
              ) -> Relation:
    """The relation between nodes: X R Y iff some kept x of X has some kept y of Y as a
    successor."""
    import scipy.sparse as sp

    if isinstance(relation, Partition):
        return block_quotient(Partition(relation.labels[kept]), node, n_nodes)
    coo = relation.to_csr()[kept][:, kept].tocoo()
    matrix = sp.csr_matrix((np.ones(coo.nnz, dtype=bool), (node[coo.row], node[coo.col])),
                           shape=(n_nodes, n_nodes))
    return SparseRelation(matrix)


def bounded_contraction(model: KripkeModel, depth: int) -> KripkeModel:
    """The model as its designated worlds see it to modal depth ``depth`` = k: the worlds within
    k steps of a designated one, those d steps away merged when (k - d)-bisimilar (see the
    module), then contracted by bisimulation. Every formula of modal depth at most k built from
    K, B, Kw and E has the same truth value at the designated worlds as in the model (``check``
    answers alike); the truth values at other worlds, and deeper formulas, are not kept.

    Where merging would turn a knowledge partition into a relation that is no equivalence, the
    merges are split until every partition stays one, unless the merged model, its relations
    edge by edge, would still hold fewer entries (valuation rows and relations, bounded from
    above) than the split one: both are exact, and edges can outgrow the worlds they save.
    Worlds are named after their smallest member name and ordered by their smallest member."""
    depth = checked_depth(depth)
    if depth is None:
        raise TypeError("bounded_contraction needs a depth")
    rounds, full = refinement_rounds(model.valuation, relations_of(model), depth)
    contracted = quotient_by(model, full, stable=True)
    member = np.full(contracted.n_worlds, model.n_worlds, dtype=np.int64)
    np.minimum.at(member, full, np.arange(model.n_worlds))  # a world of each class
    distance = distances(contracted, depth)
    kept = np.flatnonzero(distance >= 0)
    at = distance[kept]
    classes = np.stack(rounds)[depth - at, member[kept]]
    keys = at * (int(classes.max()) + 1 if classes.size else 1) + classes
    labels = np.unique(keys, return_inverse=True)[1].reshape(-1)
    if labels.size and int(labels.max()) + 1 == contracted.n_worlds:  # nothing more to merge
        return contracted
    model = contracted
    partitions = [Partition(r.labels[kept]) for r in {id(r): r for r in relations_of(model)
                                                     }.values() if isinstance(r, Partition)]
    split = split_for_partitions(labels, partitions)
    n_merged, n_split = int(labels.max()) + 1, int(split.max()) + 1
    width = model.valuation.shape[1]
    if n_split > n_merged:
        split_cost = n_split * (width + len(partitions))
        if n_merged * width + _entries(partitions, labels, n_merged) < split_cost:
            return _merged(model, kept, labels)
    return _merged(model, kept, split)


def _entries(partitions: list[Partition], labels: np.ndarray, n_labels: int) -> int:
    """At most how many entries the partitions hold edge by edge once worlds of equal
    ``labels`` are merged: each block's merged worlds, squared."""
    total = 0
    for partition in partitions:
        pairs = np.unique(partition.labels * n_labels + labels)
        total += int((np.bincount(pairs // n_labels) ** 2).sum())
    return total


def _merged(model: KripkeModel, kept: np.ndarray, node: np.ndarray) -> KripkeModel:
    """The model on the ``kept`` worlds with those of equal ``node`` merged, contracted."""
    node = np.unique(node, return_inverse=True)[1].reshape(-1)
    n_nodes = int(node.max()) + 1
    smallest = np.full(n_nodes, kept.size, dtype=np.int64)
    np.minimum.at(smallest, node, np.arange(kept.size))
    representative = kept[smallest]
    names = tuple(model.world_names[w] for w in kept)
    quotient = {}
    for relation in {id(r): r for r in relations_of(model)}.values():
        quotient[id(relation)] = _quotient(relation, kept, node, n_nodes)
    designated_nodes = node[np.searchsorted(kept, np.asarray(model.designated, dtype=np.int64))]
    return _with_partitions(contract(KripkeModel(
        agents=model.agents,
        world_names=tuple(smallest_names(names, node, n_nodes)),
        atoms=model.atoms,
        valuation=model.valuation[representative],
        knowledge={a: quotient[id(r)] for a, r in model.knowledge.items()},
        belief={a: quotient[id(r)] for a, r in model.belief.items()},
        designated=tuple(int(c) for c in np.unique(designated_nodes)),
    )))


def _equivalence_classes(relation: SparseRelation) -> Partition | None:
    """The relation as a partition when it is an equivalence (each connected component
    complete), else None."""
    from scipy.sparse.csgraph import connected_components

    matrix = relation.to_csr()
    _, labels = connected_components(matrix, directed=True, connection="strong")
    sizes = np.bincount(labels)
    complete = matrix.nnz == int((sizes ** 2).sum()) and bool(matrix.diagonal().all())
    return Partition(labels) if complete else None


def _with_partitions(model: KripkeModel) -> KripkeModel:
    """The model with every knowledge relation that is an equivalence given as a partition
    (merges may leave one stored edge by edge; partitions keep later products small)."""
    knowledge: dict[str, Relation] = {}
    for agent, relation in model.knowledge.items():
        partition = (_equivalence_classes(relation) if isinstance(relation, SparseRelation)
                     else None)
        knowledge[agent] = relation if partition is None else partition
    if all(knowledge[a] is model.knowledge[a] for a in model.agents):
        return model
    return KripkeModel(model.agents, model.world_names, model.atoms, model.valuation, knowledge,
                       model.designated, model.belief)
