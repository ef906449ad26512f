"""The connected baseline's filter: no command may break the communication graph.

Every robot of a connected team knows every teammate's position from this step's messages and
computes the same minimum spanning tree of the team's positions. For each tree edge (i, j) at
distance d, both robots keep their next positions inside the disc centred at the edge's midpoint
with radius max(R - margin, d) / 2: two points of one disc are at most its diameter apart, so the
edge ends no longer than max(R - margin, d) <= R, whatever the other robot does within the rule.
Each tree edge therefore stays within range, so the graph stays connected, and the next step's
minimum spanning tree (which minimises the longest edge) is within range as well. Standing still
always satisfies the rule.

The filter alone can deadlock: two robots whose goals lie apart stop on the rim of their disc,
where the only moves left point inward, and an obstacle inside the disc takes those too. So the
two robots of a tree edge near its limit regroup, each steering to the other, until they are
half the range apart (``RobotPlanner``); a robot regrouping with its parent, in the tree hung
from robot 0 (:func:`tree_parent`), goes to the parent first, so a chain contracts toward it.

>>> import numpy as np
>>> violation = tree_violation(0, np.array([[0.0, 0.0], [9.0, 0.0]]), 10.0, 1.0)
>>> (violation(np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])) <= 0).tolist()
[True, False, True]
"""

from __future__ import annotations

from collections.abc import Callable

import networkx as nx
import numpy as np

__all__ = ["tree_neighbours", "tree_parent", "tree_violation"]


def _team_tree(positions: np.ndarray) -> nx.Graph:
    """The team's minimum spanning tree by distance (Kruskal's, ties broken by index, so every
    robot computes the same tree)."""
    graph = nx.Graph()
    count = len(positions)
    graph.add_nodes_from(range(count))
    for i in range(count):
        for j in range(i + 1, count):
            graph.add_edge(i, j, weight=float(np.linalg.norm(positions[i] - positions[j])))
    return nx.minimum_spanning_tree(graph, algorithm="kruskal")


def tree_neighbours(robot: int, positions: np.ndarray) -> list[int]:
    """Robot ``robot``'s neighbours (indices into ``positions``) in the team's minimum spanning
    tree."""
    return sorted(_team_tree(positions).neighbors(robot))


def tree_parent(robot: int, positions: np.ndarray) -> int | None:
    """Robot ``robot``'s parent in the team's minimum spanning tree hung from robot 0: its
    neighbour on the tree path to robot 0 (None for robot 0 itself).

    >>> line = np.array([[0.0, 0.0], [9.0, 0.0], [18.0, 0.0]])
    >>> tree_parent(2, line), tree_parent(1, line), tree_parent(0, line)
    (1, 0, None)
    """
    if robot == 0:
        return None
    return nx.shortest_path(_team_tree(positions), robot, 0)[1]


def tree_violation(robot: int, positions: np.ndarray, communication_range: float,
                   margin: float) -> Callable[[np.ndarray], np.ndarray]:
    """A constraint for ``track_particle``: how far each next pose ``(C, 3)`` leaves the discs
    of the module docstring (at most 0 where it keeps every tree edge)."""
    here = positions[robot]
    discs = []
    for j in tree_neighbours(robot, positions):
        distance = float(np.linalg.norm(here - positions[j]))
        discs.append((0.5 * (here + positions[j]),
                      0.5 * max(communication_range - margin, distance)))

    def violation(poses: np.ndarray) -> np.ndarray:
        worst = np.full(len(poses), -np.inf)
        for centre, radius in discs:
            worst = np.maximum(worst, np.linalg.norm(poses[:, :2] - centre, axis=1) - radius)
        return worst

    return violation
