"""Bisimulation: the largest bisimulation of a Kripke model (or its k-bisimilarity, for a
depth k) and its contraction. Bisimilarity of worlds across two models is
:mod:`del_core.semantics.bisimilarity`.

Two worlds are bisimilar when they agree on every atom and, for every relation of every agent
(knowledge and belief alike), each successor of one is matched by a bisimilar successor of the
other. The largest bisimulation is found by partition refinement: start from the classes of equal
valuations and split every class by the *signature* of its worlds (the set of current classes
among each relation's successors) until no class splits; after k rounds the classes are those
of k-bisimilarity. Each round is a handful of sorts over the
worlds and edges, with no Python loop over worlds; signatures are compared through a 64-bit hash
that is then checked exactly, so a hash collision can never merge two worlds that differ.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> model = KripkeModel(
...     agents=("a",),
...     world_names=("w0", "w1", "w2"),
...     atoms=("p",),
...     valuation=np.array([[True], [True], [False]]),
...     knowledge={"a": Partition.total(3)},
...     designated=(1,),
... )
>>> bisimulation_classes(model).tolist()
[0, 0, 1]
>>> small = contract(model)
>>> small.world_names, [small.world_names[w] for w in small.designated]
(('w0', 'w2'), ['w0'])
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from del_core.errors import ModelError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.semantics.refinement import (
    distinct,
    first_appearance_order,
    informative,
    pseudo_random_weights,
    rank_rows,
    rank_sets,
    successor_class_ids,
    valuation_classes,
)

__all__ = ["block_quotient", "bisimulation_classes", "checked_depth", "contract",
           "refined_classes", "relations_of", "smallest_names", "split_for_partitions"]

def refined_classes(valuation: np.ndarray, relations: Sequence[Relation],
                    depth: int | None = None) -> np.ndarray:
    """Class labels of the largest bisimulation over worlds with this valuation and these
    relations (with ``depth``: of ``depth``-bisimilarity, after that many rounds of refinement
    from the valuation's classes), numbered in order of their smallest world."""
    n_worlds = valuation.shape[0]
    classes = valuation_classes(valuation)
    n_classes = int(classes.max()) + 1 if n_worlds else 0
    active = informative(relations, n_worlds)
    weights = pseudo_random_weights(n_worlds) if active else None
    rounds = 0
    while active and n_classes < n_worlds and (depth is None or rounds < depth):
        columns = [classes] + [
            successor_class_ids(relation, classes, n_classes, weights) for relation in active
        ]
        refined = rank_rows(columns, weights)
        n_refined = int(refined.max()) + 1
        if n_refined == n_classes:
            break
        classes, n_classes, rounds = refined, n_refined, rounds + 1
    return first_appearance_order(classes, n_classes)


def split_for_partitions(labels: np.ndarray, partitions: Sequence[Partition]) -> np.ndarray:
    """The coarsest refinement of the classes ``labels`` (one per world) whose quotient of each
    partition is again a partition: a class whose worlds lie in blocks that meet different sets
    of classes is split by those sets, until none is. Numbered by smallest world."""
    n_worlds = labels.size
    weights = pseudo_random_weights(n_worlds)
    n_classes = int(labels.max()) + 1 if n_worlds else 0
    changed = True
    while changed:
        changed = False
        for partition in partitions:
            pairs = distinct(partition.labels * n_classes + labels)
            block, member = np.divmod(pairs, n_classes)
            classes_of_block = rank_sets(block, member, partition.n_blocks, weights)
            refined = rank_rows([labels, classes_of_block[partition.labels]], weights)
            n_refined = int(refined.max()) + 1
            if n_refined > n_classes:
                labels, n_classes, changed = refined, n_refined, True
    return first_appearance_order(labels, n_classes)


def relations_of(model: KripkeModel) -> list[Relation]:
    """Every relation of the model: each agent's knowledge and belief relation."""
    return [relation for agent in model.agents
            for relation in (model.knowledge[agent], model.belief_relation(agent))]


def bisimulation_classes(model: KripkeModel, depth: int | None = None) -> np.ndarray:
    """The class of every world in the model's largest bisimulation (the coarsest partition that
    refines the valuation and is stable for every agent's knowledge and belief relation); with
    ``depth`` = k, its classes of k-bisimilarity instead (worlds that no formula of modal depth
    at most k tells apart: see :func:`contract`).

    Classes are numbered 0..k-1 in order of their smallest world, so ``classes[w]`` is the index
    of w's world in ``contract(model)``.

    >>> import numpy as np
    >>> from del_core.models.relations import SparseRelation
    >>> chain = KripkeModel(("a",), ("w0", "w1", "w2", "w3"), ("p",),
    ...     np.array([[False], [False], [False], [True]]),
    ...     {"a": SparseRelation.from_edges([(0, 1), (1, 3), (2, 3)], 4)}, (0,))
    >>> bisimulation_classes(chain).tolist()
    [0, 1, 1, 2]
    >>> bisimulation_classes(chain, depth=0).tolist()
    [0, 0, 0, 1]
    """
    return refined_classes(model.valuation, relations_of(model), checked_depth(depth))


def checked_depth(depth: int | None) -> int | None:
    """``depth`` itself if it is None or a whole number >= 0, else a ``ModelError``."""
    if depth is not None and (isinstance(depth, bool) or not isinstance(depth, int)
                              or depth < 0):
        raise ModelError(f"bisimulation depth: a depth is a whole number >= 0, not {depth!r}")
    return depth


# -- quotient ---------------------------------------------------------------------------------

def _quotient_relation(relation: Relation, classes: np.ndarray, representative: np.ndarray,
                       n_classes: int, stable: bool) -> Relation:
    """The relation between classes: X R Y iff some x in X has some y in Y as a successor.

    For a partition and ``stable`` classes (a bisimulation), every block meets exactly the
    classes of one quotient block, so a class's quotient block is named after the smallest class
    meeting the block of its representative. Classes of bounded depth may meet blocks that meet
    different classes: the quotient is then the union of the blocks' squares, a partition only
    where those sets of classes are equal or disjoint."""
    if isinstance(relation, Partition):
        if stable:
            smallest_class_in_block = np.full(relation.n_blocks, n_classes, dtype=np.int64)
            np.minimum.at(smallest_class_in_block, relation.labels, classes)
            return Partition(smallest_class_in_block[relation.labels[representative]])
        return block_quotient(relation, classes, n_classes)
    return SparseRelation.from_pairs(classes[relation.sources()], classes[relation.indices],
                                     n_classes)


def block_quotient(relation: Partition, classes: np.ndarray, n_classes: int) -> Relation:
    """The quotient of a partition by classes that need not be stable for it."""
    pairs = distinct(relation.labels * n_classes + classes)
    block, member = np.divmod(pairs, n_classes)
    weights = pseudo_random_weights(n_classes)
    set_of_block = rank_sets(block, member, relation.n_blocks, weights)
    sets_of_class = distinct(member * relation.n_blocks + set_of_block[block])
    if sets_of_class.size == n_classes:  # every class meets blocks of one set of classes
        owner_set = np.empty(n_classes, dtype=np.int64)
        owner_set[sets_of_class // relation.n_blocks] = sets_of_class % relation.n_blocks
        return Partition(owner_set)
    starts = np.searchsorted(block, np.arange(relation.n_blocks + 1))
    rows, cols = [], []
    for b in range(relation.n_blocks):
        square = member[starts[b]:starts[b + 1]]
        rows.append(np.repeat(square, square.size))
        cols.append(np.tile(square, square.size))
    return SparseRelation.from_pairs(np.concatenate(rows), np.concatenate(cols), n_classes)


def smallest_names(names: tuple[str, ...], classes: np.ndarray, n_classes: int) -> list[str]:
    """For each class, the smallest name of its members in plain string order."""
    smallest: list[str | None] = [None] * n_classes
    for name, label in zip(names, classes.tolist(), strict=True):
        current = smallest[label]
        if current is None or name < current:
            smallest[label] = name
    return smallest  # type: ignore[return-value]


def contract(model: KripkeModel, depth: int | None = None) -> KripkeModel:
    """The bisimulation contraction: the quotient of the model by its largest bisimulation.

    One world per class, in order of the class's smallest world index and named after its
    smallest member name in plain string order (``"w10" < "w2"``); the valuation of any member;
    X R_a Y iff some member of X has some member of Y as an R_a-successor (for knowledge and for
    belief relations; partitions stay partitions); designated: the classes of the designated
    worlds. Every world is bisimilar to its class, so every formula without distributed
    knowledge has the same truth value at a world and at its class (``D_G`` quantifies over an
    intersection of relations, which bisimulation does not preserve). Idempotent:
    ``contract(contract(m)) == contract(m)``; a model that is already minimal comes back as is.

    With ``depth`` = k, the quotient by k-bisimilarity, smaller and exact for less: every world
    is k-bisimilar to its class, so formulas of modal depth at most k built from K, B, Kw and E
    (no C, CB, D or dynamic modality, which look deeper) keep their truth values; an update by
    an event model whose pre- and postconditions are propositional keeps k-bisimilarity, and
    so does belief revision by ranks that depend on the valuation alone. A knowledge partition
    may come out as a relation that is no longer an equivalence (two blocks that meet different
    classes of one world), and the quotient of a quotient is itself.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> model = KripkeModel(("a",), ("w2", "w10", "w3"), ("p",),
    ...     np.array([[True], [True], [False]]), {"a": Partition.total(3)}, (0,))
    >>> contract(model).world_names
    ('w10', 'w3')
    >>> contract(model, depth=0).n_worlds
    2
    """
    depth = checked_depth(depth)
    return _quotient_by(model, bisimulation_classes(model, depth), stable=depth is None)


def _quotient_by(model: KripkeModel, classes: np.ndarray, *, stable: bool) -> KripkeModel:
    """The quotient of the model by ``classes`` (numbered by smallest world): a bisimulation's
    when ``stable``, else any refinement of the valuation's classes (see :func:`contract`)."""
    n_classes = int(classes.max()) + 1 if classes.size else 0
    if n_classes == model.n_worlds:
        return model
    representative = np.full(n_classes, model.n_worlds, dtype=np.int64)
    np.minimum.at(representative, classes, np.arange(model.n_worlds))
    quotient = {}
    for relation in {id(r): r for r in relations_of(model)}.values():
        quotient[id(relation)] = _quotient_relation(relation, classes, representative,
                                                    n_classes, stable)
    return KripkeModel(
        agents=model.agents,
        world_names=tuple(smallest_names(model.world_names, classes, n_classes)),
        atoms=model.atoms,
        valuation=model.valuation[representative],
        knowledge={a: quotient[id(r)] for a, r in model.knowledge.items()},
        belief={a: quotient[id(r)] for a, r in model.belief.items()},
        designated=tuple(int(c) for c in np.unique(classes[list(model.designated)])),
    )
