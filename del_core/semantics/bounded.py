"""The bounded contraction: a model cut down to what its designated worlds can see within k
steps, along the agents a set of formulas looks through, and merged as far as those formulas can
tell.

A formula of modal depth k, evaluated at a designated world, looks at most k steps along the
relations, and from a world d steps away only along the agents of its modalities at nesting
level d, k - d further. So worlds no such path reaches can go; each remaining world keeps the
relations of the agents some path reads there (the others become a loop on the world itself);
and two worlds on the same levels of the same paths are merged when no such formula tells them
apart from there. What remains answers every such formula at the designated worlds as the
model does, and is often far smaller than the model's bisimulation contraction: what agents
believe about each other's beliefs beyond depth k, or through agents no formula asks, is gone.
The result is then contracted by bisimulation, which merges what is alike at different levels.

It stays exact through later updates: an update by an event model whose pre- and postconditions
are propositional keeps these distinctions (its product never brings a world nearer to the
designated ones than its origin was, and relates worlds agent by agent), and so does belief
revision by valuation ranks (an agent's new beliefs at a world come from its knowledge there).
Knowledge partitions stay partitions: a merged class whose worlds lie in blocks that meet
different classes is split until none is (merging less is always exact), unless the merged
model, its relations stored edge by edge, would still hold fewer entries. Frame properties are
not kept beyond that: a merged world believes what its members believed together.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import SparseRelation
>>> chain = KripkeModel(("a",), ("w0", "w1", "w2", "w3"), ("p",),
...     np.array([[False], [False], [False], [True]]),
...     {"a": SparseRelation.from_edges([(0, 1), (1, 2), (2, 3)], 4)}, (0,))
>>> [bounded_contraction(chain, k).n_worlds for k in range(5)]
[1, 1, 1, 4, 4]
>>> bounded_contraction(chain, 2).check("K_a K_a !p"), chain.check("K_a K_a !p")
(True, True)

Up to depth 2 no formula sees ``p``, so one world that reaches only itself answers them all.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from del_core.errors import ModelError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.models.submodels import successors_of
from del_core.semantics.bisimulation import (
    block_quotient,
    checked_depth,
    contract,
    relations_of,
    smallest_names,
    split_for_partitions,
)
from del_core.semantics.refinement import level_classes, pseudo_random_weights, rank_rows

__all__ = ["bounded_contraction", "checked_levels", "relations_of_agents"]


def relations_of_agents(model: KripkeModel, agents: Iterable[str]) -> list[Relation]:
    """The distinct knowledge and belief relations of ``agents``."""
    found = {}
    for agent in agents:
        for relation in (model.knowledge_relation(agent), model.belief_relation(agent)):
            found[id(relation)] = relation
    return list(found.values())


def _layers(model: KripkeModel, levels: Sequence[tuple[str, ...]]) -> np.ndarray:
    """``layers[d, w]``: world w lies d steps from a designated world along the agents of
    levels 0 .. d - 1 (for d = 0 .. k; a world may lie on several levels)."""
    layers = np.zeros((len(levels) + 1, model.n_worlds), dtype=bool)
    layers[0] = model.designated_mask
    for d, agents in enumerate(levels):
        for relation in relations_of_agents(model, agents):
            layers[d + 1] |= successors_of(relation, layers[d])
    return layers


def _level_labels(model: KripkeModel, layers: np.ndarray, levels: Sequence[tuple[str, ...]]
                  ) -> np.ndarray:
    """A class per world: equal for two worlds on the same levels that no formula following
    ``levels`` from there tells apart."""
    classes = level_classes(model.valuation,
                            [relations_of_agents(model, agents) for agents in levels])
    columns = [np.where(on_level, level + 1, 0)
               for on_level, level in zip(layers, classes, strict=True)]
    return rank_rows(columns, pseudo_random_weights(model.n_worlds + 1))


def _pruned(model: KripkeModel, layers: np.ndarray, levels: Sequence[tuple[str, ...]]
            ) -> KripkeModel:
    """The model on the worlds of some level, each agent's relations kept where a level reads
    them (a knowledge block with such a world kept whole) and a loop elsewhere."""
    kept = layers.any(axis=0)
    read = {agent: np.zeros(model.n_worlds, dtype=bool) for agent in model.agents}
    for d, agents in enumerate(levels):
        for agent in agents:
            read[agent] |= layers[d]
    index = np.flatnonzero(kept)

    def pruned(relation: Relation, where: np.ndarray) -> Relation:
        if isinstance(relation, Partition):
            blocks = np.zeros(relation.n_blocks, dtype=bool)
            blocks[relation.labels[where]] = True
            alone = ~blocks[relation.labels]
            labels = np.where(alone, relation.n_blocks + np.arange(model.n_worlds),
                              relation.labels)
            return Partition(labels[index])
        import scipy.sparse as sp

        matrix = relation.to_csr()[index][:, index].tocsr()
        loops = sp.diags((~where[index]).astype(np.int8), format="csr", dtype=np.int8)
        keep = sp.diags(where[index].astype(np.int8), format="csr", dtype=np.int8)
        return SparseRelation(((keep @ matrix) + loops).astype(bool).tocsr())

    knowledge = {a: pruned(model.knowledge_relation(a), read[a]) for a in model.agents}
    belief = {a: pruned(model.belief_relation(a), read[a]) for a in model.belief}
    return KripkeModel(model.agents, tuple(model.world_names[w] for w in index), model.atoms,
                       model.valuation[index], knowledge,
                       tuple(int(np.searchsorted(index, w)) for w in model.designated), belief)


def checked_levels(model: KripkeModel, depth: int, agents: Sequence[Iterable[str]] | None
                   ) -> tuple[tuple[str, ...], ...]:
    """One tuple of agents per nesting level (every agent on each when ``agents`` is None), or
    a ``ModelError`` naming what is wrong."""
    if agents is None:
        return (model.agents,) * depth
    levels = tuple(tuple(level) for level in agents)
    if len(levels) != depth:
        raise ModelError(f"bounded_contraction: {len(levels)} levels of agents for depth "
                         f"{depth}; give one collection of agents per level")
    for level in levels:
        for agent in level:
            if agent not in model.knowledge:
                raise ModelError(f"bounded_contraction: unknown agent {agent!r} (the model's "
                                 f"agents: {', '.join(model.agents)})")
    return levels


def bounded_contraction(model: KripkeModel, depth: int,
                        agents: Sequence[Iterable[str]] | None = None) -> KripkeModel:
    """The model as its designated worlds see it through formulas of modal depth at most
    ``depth`` = k whose modalities at nesting level d are of the agents ``agents[d]`` (all
    agents at every level by default; see the module), contracted. Every such formula built
    from K, B, Kw and E (groups within their level) has the same truth value at the designated
    worlds as in the model (``check`` answers alike); other formulas, and other worlds, are not
    kept. Worlds are named after their smallest member name, in order of their smallest member.
    When the cut and merged model has no fewer worlds than the model's bisimulation
    contraction, the contraction is returned (exact for every formula).
    """
    depth = checked_depth(depth)
    if depth is None:
        raise ModelError("bounded_contraction: a depth is a whole number >= 0, not None")
    levels = checked_levels(model, depth, agents)
    model = contract(model)
    layers = _layers(model, levels)
    labels = _level_labels(model, layers, levels)
    n_labels = int(labels.max()) + 1 if labels.size else 0
    if layers.any(axis=0).all() and n_labels == model.n_worlds:
        return model  # nothing to drop or merge
    pruned = _pruned(model, layers, levels)
    labels = labels[layers.any(axis=0)]
    labels = np.unique(labels, return_inverse=True)[1].reshape(-1)
    partitions = [r for r in relations_of(pruned) if isinstance(r, Partition)]
    split = split_for_partitions(labels, partitions)
    n_merged, n_split = int(labels.max()) + 1, int(split.max()) + 1
    width = pruned.valuation.shape[1]
    chosen = split
    if n_split > n_merged:
        split_cost = n_split * (width + len(partitions))
        if n_merged * width + _entries(partitions, labels, n_merged) < split_cost:
            chosen = labels
    bounded = _merged(pruned, chosen)
    return bounded if bounded.n_worlds < model.n_worlds else model  # the contraction may win


def _entries(partitions: list[Partition], labels: np.ndarray, n_labels: int) -> int:
    """At most how many entries the partitions hold edge by edge once worlds of equal
    ``labels`` are merged: each block's merged worlds, squared."""
    total = 0
    for partition in partitions:
        pairs = np.unique(partition.labels * n_labels + labels)
        total += int((np.bincount(pairs // n_labels) ** 2).sum())
    return total


def _quotient(relation: Relation, node: np.ndarray, n_nodes: int) -> Relation:
    """The relation between nodes: X R Y iff some x of X has some y of Y as a successor."""
    import scipy.sparse as sp

    if isinstance(relation, Partition):
        return block_quotient(relation, node, n_nodes)
    coo = relation.to_csr().tocoo()
    matrix = sp.csr_matrix((np.ones(coo.nnz, dtype=bool), (node[coo.row], node[coo.col])),
                           shape=(n_nodes, n_nodes))
    return SparseRelation(matrix)


def _merged(model: KripkeModel, node: np.ndarray) -> KripkeModel:
    """The model with the worlds of equal ``node`` merged, contracted."""
    node = np.unique(node, return_inverse=True)[1].reshape(-1)
    n_nodes = int(node.max()) + 1
    first = np.full(n_nodes, model.n_worlds, dtype=np.int64)
    np.minimum.at(first, node, np.arange(model.n_worlds))
    order = np.argsort(first)
    rank = np.empty(n_nodes, dtype=np.int64)
    rank[order] = np.arange(n_nodes)
    node = rank[node]
    quotient = {id(r): _quotient(r, node, n_nodes) for r in relations_of(model)}
    return _with_partitions(contract(KripkeModel(
        agents=model.agents,
        world_names=tuple(smallest_names(model.world_names, node, n_nodes)),
        atoms=model.atoms,
        valuation=model.valuation[first[order]],
        knowledge={a: quotient[id(r)] for a, r in model.knowledge.items()},
        belief={a: quotient[id(r)] for a, r in model.belief.items()},
        designated=tuple(int(c) for c in np.unique(node[list(model.designated)])),
    )))


def _equivalence_classes(relation: SparseRelation) -> Partition | None:
    """The relation as a partition when it is an equivalence (each connected component
    complete), else None."""
    from scipy.sparse.csgraph import connected_components

    matrix = relation.to_csr()
    _, labels = connected_components(matrix, directed=True, connection="strong")
    coo = matrix.tocoo()
    inside = bool((labels[coo.row] == labels[coo.col]).all())
    complete = inside and matrix.nnz == int((np.bincount(labels) ** 2).sum())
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
