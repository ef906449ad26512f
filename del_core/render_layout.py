"""Where a model picture puts its nodes, and which of its edges it draws as one.

A model whose worlds differ in at most four atoms, every world with its own valuation (muddy
children with three children, a coin and a box), is drawn as the cube of its valuations: each
varying atom is a direction, and a world stands at the sum of the directions of its true atoms
(three atoms: the oblique drawing of a cube; four: two cubes side by side). Any other model
gets a spring layout. Edges of several agents between the same two nodes, of the same kind
(knowledge or belief, directed or not), are drawn as one edge labelled with all of them, so
that labels do not pile up on one another.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> square = KripkeModel(("a",), ("w00", "w01", "w10", "w11"), ("p", "q"),
...                      np.array([[0, 0], [0, 1], [1, 0], [1, 1]]), {"a": Partition.total(4)},
...                      (0,))
>>> valuation_positions(square).tolist()
[[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from del_core.models.kripke import KripkeModel

__all__ = ["CUBE_DIRECTIONS", "merged_edges", "valuation_positions"]

CUBE_DIRECTIONS = ((1.0, 0.0), (0.0, 1.0), (0.55, 0.4), (2.2, 0.25))
"""The direction of each varying atom, in order: right, up, back (the cube's depth) and, for a
fourth atom, a second cube to the right."""


def valuation_positions(model: KripkeModel) -> np.ndarray | None:
    """Each world's position ``(n, 2)`` in the cube of its valuation, or None when the worlds
    differ in more than four atoms or two worlds share a valuation."""
    values = np.asarray(model.valuation, dtype=bool).reshape(model.n_worlds, -1)
    varying = [k for k in range(values.shape[1]) if values[:, k].any() and not values[:, k].all()]
    if model.n_worlds < 2 or len(varying) > len(CUBE_DIRECTIONS):
        return None
    bits = values[:, varying]
    if len({tuple(row) for row in bits.tolist()}) != model.n_worlds:
        return None
    directions = np.array(CUBE_DIRECTIONS[:len(varying)], dtype=float)
    return bits.astype(float) @ directions


def merged_edges(edges: Sequence[tuple[int, int, str, str, bool, bool]]) -> list[
        tuple[int, int, tuple[str, ...], tuple[str, ...], bool, bool]]:
    """Edges ``(source, target, agent, colour, undirected, is_belief)`` grouped by everything
    but the agent: ``(source, target, agents, colours, undirected, is_belief)``, in first-seen
    order."""
    groups: dict[tuple[int, int, bool, bool], tuple[list[str], list[str]]] = {}
    for source, target, agent, colour, undirected, is_belief in edges:
        agents, colours = groups.setdefault((source, target, undirected, is_belief), ([], []))
        agents.append(agent)
        colours.append(colour)
    return [(source, target, tuple(agents), tuple(colours), undirected, is_belief)
            for (source, target, undirected, is_belief), (agents, colours) in groups.items()]
