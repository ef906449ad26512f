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
from robot 0 (:meth:`TeamTree.parent`), goes to the parent first, so a chain contracts toward it.

>>> import numpy as np
>>> violation = TeamTree(np.array([[0.0, 0.0], [9.0, 0.0]])).violation(0, 10.0, 1.0)
>>> (violation(np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])) <= 0).tolist()
[True, False, True]
"""

from __future__ import annotations

from collections.abc import Callable

import networkx as nx
import numpy as np

__all__ = ["CONNECTIVITY_MARGIN", "TeamTree", "regrouped_goal"]

CONNECTIVITY_MARGIN = 0.5
"""m the connected baseline keeps inside the communication range."""


class TeamTree:
    """The team's minimum spanning tree by distance (Kruskal's, ties broken by index, so every
    robot computes the same tree), built once a step for the filter and the regrouping.

    >>> line = TeamTree(np.array([[0.0, 0.0], [9.0, 0.0], [18.0, 0.0]]))
    >>> line.neighbours(1), [line.parent(robot) for robot in range(3)]
    ([0, 2], [None, 0, 1])
    """

    def __init__(self, positions: np.ndarray) -> None:
        self.positions = np.asarray(positions, dtype=float)
        graph = nx.Graph()
        count = len(self.positions)
        graph.add_nodes_from(range(count))
        for i in range(count):
            for j in range(i + 1, count):
                graph.add_edge(i, j, weight=float(np.linalg.norm(
                    self.positions[i] - self.positions[j])))
        self._tree = nx.minimum_spanning_tree(graph, algorithm="kruskal")

    def neighbours(self, robot: int) -> list[int]:
        """Robot ``robot``'s neighbours (indices into the positions) in the tree."""
        return sorted(self._tree.neighbors(robot))

    def parent(self, robot: int) -> int | None:
        """Robot ``robot``'s parent in the tree hung from robot 0: its neighbour on the tree
        path to robot 0 (None for robot 0 itself)."""
        if robot == 0:
            return None
        return nx.shortest_path(self._tree, robot, 0)[1]

    def violation(self, robot: int, communication_range: float,
                  margin: float) -> Callable[[np.ndarray], np.ndarray]:
        """A constraint for ``track_particle``: how far each next pose ``(C, 3)`` of robot
        ``robot`` leaves the discs of the module docstring (at most 0 where it keeps every
        tree edge)."""
        here = self.positions[robot]
        discs = []
        for j in self.neighbours(robot):
            distance = float(np.linalg.norm(here - self.positions[j]))
            discs.append((0.5 * (here + self.positions[j]),
                          0.5 * max(communication_range - margin, distance)))

        def violation(poses: np.ndarray) -> np.ndarray:
            worst = np.full(len(poses), -np.inf)
            for centre, radius in discs:
                worst = np.maximum(worst, np.linalg.norm(poses[:, :2] - centre, axis=1) - radius)
            return worst

        return violation


def regrouped_goal(tree: TeamTree, robot: int, goal: np.ndarray, regrouping: frozenset[int],
                   reach: float, released: float) -> tuple[np.ndarray, frozenset[int]]:
    """The connected baseline's goal for ``robot`` (0-based) and the tree neighbours it now
    regroups with: its own ``goal``, or a neighbour's position while the two regroup. An edge
    regroups from ``reach`` (within a band of its disc's edge) until its robots are
    ``released`` apart (half the range), so neither stands on the disc's rim, where an
    obstacle inside the disc leaves no move. Both ends of an edge see the same positions, so
    they regroup together; a robot regrouping with its parent goes to it, else to its
    farthest regrouping child."""
    positions = tree.positions
    parent = tree.parent(robot)
    neighbours = tree.neighbours(robot)
    distance = {j: float(np.linalg.norm(positions[j] - positions[robot])) for j in neighbours}
    now = frozenset(j for j in neighbours if distance[j] >= reach or (
        j in regrouping and distance[j] > released))
    if parent in now:
        return positions[parent], now
    if now:
        return positions[max(now, key=lambda j: (distance[j], -j))], now
    return goal, now
