"""The communication graph G = (A, E) of the paper's Preliminaries, built with networkx.

Robots i and j are connected, (i, j) in E and the observability atom ``i ∢ j`` true, when each is
within the other's communication range (10 m in the paper's simulations) and, optionally, the
segment between them has line of sight. Line of sight is any vectorised test
``(starts, ends) -> bool``: through the obstacles a robot knows (``grid_line_of_sight`` over an
occupancy grid) or through the true geometry of a simulated world (``World.line_of_sight``).

>>> graph = communication_graph(np.array([[0.0, 0.0], [8.0, 0.0], [30.0, 0.0]]))
>>> sorted(graph.edges), connected_components(graph)
([(0, 1)], [frozenset({0, 1}), frozenset({2})])
>>> is_connected(graph, team=[0, 1]), is_connected(graph), neighbours(graph, 0)
(True, False, (1,))
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Sequence

import networkx as nx
import numpy as np

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points
from epiplan.geometry.raycast import line_of_sight_on_grid

__all__ = [
    "CommunicationError",
    "LineOfSight",
    "communication_graph",
    "connected_components",
    "grid_line_of_sight",
    "is_connected",
    "neighbours",
]

class CommunicationError(EpiplanError):
    """Bad input to the communication graph: positions, ranges, node names or robots."""


LineOfSight = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""A vectorised sight test: ``(starts (P, 2), ends (P, 2)) -> (P,)`` bool, True when clear."""


def grid_line_of_sight(occupied: np.ndarray, resolution: float = 0.5) -> LineOfSight:
    """A sight test through the known obstacles: the occupied cells of an occupancy grid.

    See ``occupancy.line_of_sight_on_grid`` (the end points' own cells are not tested).

    >>> sight = grid_line_of_sight(np.array([[False, True, False]]), resolution=1.0)
    >>> sight(np.array([[0.5, 0.5]]), np.array([[2.5, 0.5]])).tolist()
    [False]
    """
    blocked = np.array(occupied, dtype=bool)

    def sight(starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        return line_of_sight_on_grid(starts, ends, blocked, resolution)

    return sight


def communication_graph(
    positions: np.ndarray,
    communication_range: float | np.ndarray = 10.0,
    line_of_sight: LineOfSight | None = None,
    nodes: Sequence[Hashable] | None = None,
) -> nx.Graph:
    """The graph G over robots at ``positions`` ``(N, 2)``: an edge when the two can talk.

    ``communication_range`` is one range or one per robot; robots i and j are linked when their
    distance is at most ``min(r_i, r_j)`` (each must reach the other) and, if ``line_of_sight`` is
    given, the segment between them is clear. Nodes are ``0..N-1`` unless ``nodes`` names them;
    every edge carries its ``distance``.

    >>> sight = grid_line_of_sight(np.array([[False, True, False]]), resolution=1.0)
    >>> sorted(communication_graph(np.array([[0.5, 0.5], [2.5, 0.5]]), 10.0, sight).edges)
    []
    """
    points = as_points(positions, "communication_graph: positions", CommunicationError)
    count = len(points)
    labels = list(range(count)) if nodes is None else list(nodes)
    if len(labels) != count:
        raise CommunicationError(
            f"communication_graph: {count} positions but {len(labels)} node names"
        )
    ranges = np.asarray(communication_range, dtype=float)
    if ranges.ndim > 1 or ranges.size not in (1, count) or np.isnan(ranges).any():
        raise CommunicationError(
            f"communication_graph: expected one range or {count}, got {communication_range!r}"
        )
    ranges = np.broadcast_to(ranges.reshape(-1), (count,))
    if (ranges < 0).any():
        raise CommunicationError("communication_graph: communication ranges must be non-negative")
    distance = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    first, second = np.triu_indices(count, k=1)
    linked = distance[first, second] <= np.minimum(ranges[first], ranges[second])
    first, second = first[linked], second[linked]
    if line_of_sight is not None and len(first):
        clear = np.asarray(line_of_sight(points[first], points[second]), dtype=bool)
        first, second = first[clear], second[clear]
    graph = nx.Graph()
    graph.add_nodes_from(labels)
    graph.add_edges_from(
        (labels[i], labels[j], {"distance": float(distance[i, j])})
        for i, j in zip(first.tolist(), second.tolist(), strict=True)
    )
    return graph


def connected_components(graph: nx.Graph) -> list[frozenset]:
    """The groups of robots that can exchange messages (directly or by relay).

    Ordered by their first member in the graph's node order, so the order is reproducible.
    """
    order = {node: index for index, node in enumerate(graph.nodes)}
    components = [frozenset(component) for component in nx.connected_components(graph)]
    return sorted(components, key=lambda group: min(order[node] for node in group))


def is_connected(graph: nx.Graph, team: Iterable[Hashable] | None = None) -> bool:
    """Whether every robot of ``team`` (default: all) lies in one component of G.

    Messages may be relayed through robots outside the team.
    """
    members = list(graph.nodes if team is None else team)
    missing = [member for member in members if member not in graph]
    if missing:
        raise CommunicationError(
            f"is_connected: robots {missing} are not in the communication graph"
        )
    if len(members) <= 1:
        return True
    reachable = nx.node_connected_component(graph, members[0])
    return all(member in reachable for member in members)


def neighbours(graph: nx.Graph, robot: Hashable) -> tuple:
    """The robots directly linked to ``robot`` in G, sorted."""
    if robot not in graph:
        raise CommunicationError(f"neighbours: robot {robot!r} is not in the communication graph")
    return tuple(sorted(graph.neighbors(robot)))
