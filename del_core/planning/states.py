"""Search states: pointed models reduced to a canonical form, so that bisimilar states are one.

A state is the bisimulation contraction of the submodel its designated worlds generate, its
worlds named ``s0``, ``s1``, ... by their place in a canonical order; its :attr:`State.key` is
that model written out in that order (atoms, valuation, relations, designated worlds). Two
pointed models get equal keys when their reductions are isomorphic, which is when they are
bisimilar: every formula without distributed knowledge has the same truth value in both
(``D_G`` is not invariant under bisimulation, so goals and preconditions should not use it).

The canonical order comes from partition refinement with colours that depend on content only:
worlds start coloured by (designated or not, the atoms true there) and each round recolours a
world by its colour and, for every relation, the set of colours among its successors, colours
numbered in the sorted order of those signatures. In a contracted model no two worlds are
bisimilar, so the refinement ends with one world per colour: an order that any isomorphic copy
of the model also gets. (Should a tie remain, it is broken by world order: a state may then be
visited twice, never confused with another.)

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> coin = KripkeModel(("a",), ("heads", "tails", "heads2"), ("p",),
...                    np.array([[True], [False], [True]]), {"a": Partition.total(3)}, (0,))
>>> state = canonical_state(coin)
>>> state.model.world_names, [state.model.world_names[w] for w in state.model.designated]
(('s1', 's0'), ['s1'])
>>> state.key == canonical_state(coin.with_designated([2])).key
True
>>> perspective(coin, "a").designated
(0, 1, 2)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation
from del_core.planning.reduction import Reduction, reduction

__all__ = ["State", "canonical_state", "perspective"]


@dataclass(frozen=True, eq=False)
class State:
    """A canonical pointed model and its key (equal keys: bisimilar states)."""

    model: KripkeModel
    key: tuple


def _relations(agents: tuple[str, ...], parts: Reduction) -> list[tuple[str, str, Relation]]:
    """(agent, kind, relation) for every knowledge relation and every separate belief one."""
    found = [(agent, "knowledge", parts.knowledge[agent]) for agent in agents]
    found += [(agent, "belief", parts.belief[agent]) for agent in agents
              if agent in parts.belief]
    return found


def _ranks(signatures: list[tuple]) -> list[int]:
    """Each signature's index among the distinct signatures, sorted."""
    order = {signature: rank for rank, signature in enumerate(sorted(set(signatures)))}
    return [order[signature] for signature in signatures]


def _canonical_order(valuation: np.ndarray, designated: np.ndarray,
                     successors: list[list[list[int]]]) -> list[int]:
    """The worlds in the order of their final colours (ties, if any, by index)."""
    n_worlds = valuation.shape[0]
    rows = np.packbits(valuation, axis=1)
    marks = designated.tolist()
    colours = _ranks([(marks[w], rows[w].tobytes()) for w in range(n_worlds)])
    count = len(set(colours))
    while count < n_worlds:
        refined = _ranks([
            (colours[w], *(tuple(sorted({colours[v] for v in lists[w]})) for lists in successors))
            for w in range(n_worlds)])
        refined_count = len(set(refined))
        if refined_count == count:
            break
        colours, count = refined, refined_count
    return sorted(range(n_worlds), key=lambda w: (colours[w], w))


def canonical_state(model: KripkeModel) -> State:
    """The state of a pointed model: its generated submodel, contracted, each world named
    ``s{k}`` after its place k in the canonical order; the key lists the atoms true somewhere,
    sorted, and the worlds in that order."""
    parts = reduction(model)
    valuation = parts.valuation
    used = np.flatnonzero(valuation.any(axis=0))
    atom_order = sorted(used.tolist(), key=model.atoms.__getitem__)
    atoms = tuple(model.atoms[k] for k in atom_order)
    relations = _relations(model.agents, parts)
    successors = [parts.successors[id(relation)] for _, _, relation in relations]
    designated = np.zeros(valuation.shape[0], dtype=bool)
    designated[list(parts.designated)] = True
    order = _canonical_order(valuation[:, atom_order], designated, successors)
    position = {world: index for index, world in enumerate(order)}
    canonical = KripkeModel(model.agents, tuple(f"s{position[w]}" for w in range(len(order))),
                            model.atoms, valuation, parts.knowledge, parts.designated,
                            parts.belief)
    key = (
        atoms,
        np.packbits(valuation[order][:, atom_order]).tobytes(),
        tuple(sorted(position[w] for w in parts.designated)),
        tuple((agent, kind, isinstance(relation, Partition),
               tuple(tuple(sorted(position[v] for v in lists[w])) for w in order))
              for (agent, kind, relation), lists in zip(relations, successors, strict=True)),
    )
    return State(canonical, key)


def perspective(model: KripkeModel, agent: str) -> KripkeModel:
    """The model as ``agent`` sees it: designated at every world the agent considers possible
    (by its knowledge relation) at some designated world. Engesser et al.'s perspective shift
    (the associated local state s^i)."""
    relation = model.knowledge_relation(agent)
    if isinstance(relation, Partition):
        blocks = np.unique(relation.labels[list(model.designated)])
        seen = np.flatnonzero(np.isin(relation.labels, blocks))
    else:
        seen = np.unique(np.concatenate([np.zeros(0, dtype=np.int64),
                                         *(relation.successors(w) for w in model.designated)]))
    return model.with_designated(seen.tolist())
