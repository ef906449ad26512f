"""The connected baseline's filter: no command may break the communication graph.

Every robot of a connected team knows every teammate's pose and speed cap from this step's
messages, and computes the same minimum spanning tree of the team's positions. Robot i accepts
a command only if, for each tree neighbour j, its next position p_i' satisfies
``|p_i' - p_j| + v_j dt <= max(R - margin, |p_i - p_j|)``: whatever j does within its own speed
cap, the tree edge ends no longer than R - margin, or no longer than it was. Each edge of the
tree therefore stays within range, so the graph stays connected, and the next step's minimum
spanning tree (which minimises the longest edge) is within range as well.

>>> import numpy as np
>>> violation = tree_violation(0, np.array([[0.0, 0.0], [9.0, 0.0]]), np.array([2.0, 2.0]),
...                            10.0, 0.25, 0.0)
>>> (violation(np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])) > 0).tolist()
[False, True]
"""

from __future__ import annotations

from collections.abc import Callable

import networkx as nx
import numpy as np

__all__ = ["tree_neighbours", "tree_violation"]


def tree_neighbours(robot: int, positions: np.ndarray) -> list[int]:
    """Robot ``robot``'s neighbours (indices into ``positions``) in the team's minimum spanning
    tree by distance (ties broken by index, so every robot computes the same tree)."""
    graph = nx.Graph()
    count = len(positions)
    graph.add_nodes_from(range(count))
    for i in range(count):
        for j in range(i + 1, count):
            graph.add_edge(i, j, weight=float(np.linalg.norm(positions[i] - positions[j])))
    tree = nx.minimum_spanning_tree(graph, algorithm="kruskal")
    return sorted(tree.neighbors(robot))


def tree_violation(robot: int, positions: np.ndarray, speed_caps: np.ndarray,
                   communication_range: float, time_step: float, margin: float
                   ) -> Callable[[np.ndarray], np.ndarray]:
    """A constraint for ``track_particle``: how far each next pose ``(C, 3)`` breaks the rule
    of the module docstring (at most 0 where it keeps every tree edge)."""
    here = positions[robot]
    neighbours = tree_neighbours(robot, positions)

    def violation(poses: np.ndarray) -> np.ndarray:
        worst = np.full(len(poses), -np.inf)
        for j in neighbours:
            now = float(np.linalg.norm(here - positions[j]))
            limit = max(communication_range - margin, now)
            reach = np.linalg.norm(poses[:, :2] - positions[j], axis=1) + speed_caps[j] * time_step
            worst = np.maximum(worst, reach - limit)
        return worst

    return violation
