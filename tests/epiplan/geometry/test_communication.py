"""Communication graph G: ranges, line of sight through known and true obstacles, components."""


import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from epiplan.geometry.communication import (
    CommunicationError,
    communication_graph,
    connected_components,
    grid_line_of_sight,
    is_connected,
    neighbours,
)
from epiplan.sim.world import World

LINE = np.array([[0.0, 0.0], [8.0, 0.0], [16.0, 0.0], [40.0, 0.0]])


def test_edges_within_the_ten_metre_range():
    graph = communication_graph(LINE)
    assert sorted(graph.edges) == [(0, 1), (1, 2)]
    assert graph.edges[0, 1]["distance"] == pytest.approx(8.0)
    assert sorted(graph.nodes) == [0, 1, 2, 3]


def test_range_is_inclusive_and_configurable():
    assert sorted(communication_graph(LINE, 8.0).edges) == [(0, 1), (1, 2)]
    assert sorted(communication_graph(LINE, 7.9).edges) == []
    assert (0, 2) in communication_graph(LINE, 16.0).edges


def test_per_robot_ranges_need_both_robots_to_reach():
    graph = communication_graph(LINE[:3], np.array([20.0, 5.0, 20.0]))
    assert sorted(graph.edges) == [(0, 2)]


def test_named_nodes():
    graph = communication_graph(LINE[:2], nodes=["A1", "A2"])
    assert sorted(graph.edges) == [("A1", "A2")]
    assert neighbours(graph, "A1") == ("A2",)
    with pytest.raises(CommunicationError, match="node names"):
        communication_graph(LINE[:2], nodes=["A1"])


def test_line_of_sight_through_known_obstacles():
    occupied = np.zeros((40, 40), dtype=bool)  # 20 m x 20 m at 0.5 m
    occupied[:, 10] = True  # a known wall at x in [5, 5.5]
    positions = np.array([[2.0, 2.0], [8.0, 2.0], [2.0, 9.0]])
    without = communication_graph(positions)
    with_sight = communication_graph(positions, line_of_sight=grid_line_of_sight(occupied, 0.5))
    assert sorted(without.edges) == [(0, 1), (0, 2), (1, 2)]
    assert sorted(with_sight.edges) == [(0, 2)]


def test_line_of_sight_through_the_true_world():
    world = World(20.0, 20.0, (np.array([[4.0, 0.5], [5.0, 0.5], [5.0, 4.0], [4.0, 4.0]]),))
    positions = np.array([[2.0, 2.0], [8.0, 2.0], [2.0, 9.0]])
    graph = communication_graph(positions, line_of_sight=world.line_of_sight)
    assert sorted(graph.edges) == [(0, 2), (1, 2)]


def test_components_connectivity_and_neighbours():
    graph = communication_graph(LINE)
    assert connected_components(graph) == [frozenset({0, 1, 2}), frozenset({3})]
    assert is_connected(graph, [0, 2])  # through the relay 1
    assert not is_connected(graph, [0, 3])
    assert not is_connected(graph)
    assert is_connected(graph, [3]) and is_connected(graph, [])
    assert neighbours(graph, 1) == (0, 2) and neighbours(graph, 3) == ()
    assert is_connected(communication_graph(LINE[:3]))


def test_unknown_robots_are_errors():
    graph = communication_graph(LINE)
    with pytest.raises(CommunicationError, match="not in the communication graph"):
        is_connected(graph, [0, 9])
    with pytest.raises(CommunicationError, match="not in the communication graph"):
        neighbours(graph, 9)
    with pytest.raises(CommunicationError, match="non-negative"):
        communication_graph(LINE, -1.0)


@given(
    st.lists(st.tuples(st.floats(0, 30), st.floats(0, 30)), min_size=1, max_size=7),
    st.floats(0.5, 20.0),
)
def test_edges_are_exactly_the_pairs_in_range(points, radius):
    positions = np.array(points)
    graph = communication_graph(positions, radius)
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            close = np.linalg.norm(positions[i] - positions[j]) <= radius
            assert graph.has_edge(i, j) == close


