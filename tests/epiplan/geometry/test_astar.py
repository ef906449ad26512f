"""Grid A*: optimal against an independent networkx Dijkstra; distance fields; stagnation."""

import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from epiplan.geometry import fields
from epiplan.geometry.astar import (
    StagnationDetector,
    astar_path,
    distance_field,
    grid_graph,
    nearest_traversable_cell,
    next_waypoint,
    path_completed,
    sample_field,
    traversable_mask,
)
from epiplan.geometry.grid import GridError, cell_centers, points_to_cells


def reference_graph(traversable, resolution):
    """The 8-connected move graph built cell by cell, independently of the library: a diagonal
    move needs both cells beside it to be traversable."""
    rows, cols = traversable.shape
    graph = nx.Graph()
    for iy in range(rows):
        for ix in range(cols):
            if not traversable[iy, ix]:
                continue
            graph.add_node((iy, ix))
            for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
                y, x = iy + dy, ix + dx
                if not (0 <= y < rows and 0 <= x < cols and traversable[y, x]):
                    continue
                if dy and dx and not (traversable[iy, x] and traversable[y, ix]):
                    continue
                step = resolution * (math.sqrt(2.0) if dy and dx else 1.0)
                graph.add_edge((iy, ix), (y, x), weight=step)
    return graph


def centre(cell, resolution):
    return cell_centers(np.array([cell]), resolution)[0]


def assert_valid_path(path, traversable, resolution):
    cells = path.cells
    assert traversable[cells[:, 0], cells[:, 1]].all()
    steps = np.diff(cells, axis=0)
    assert (np.abs(steps).max(axis=1) == 1).all()
    for (iy, ix), (dy, dx) in zip(cells[:-1], steps, strict=True):
        if dy and dx:
            assert traversable[iy + dy, ix] and traversable[iy, ix + dx]
    lengths = resolution * np.where(np.abs(steps).sum(axis=1) == 2, math.sqrt(2.0), 1.0)
    assert path.length == pytest.approx(lengths.sum())
    np.testing.assert_allclose(path.points, cell_centers(cells, resolution))


# --- hand-drawn grids -------------------------------------------------------------------------


def test_straight_and_diagonal_paths_on_an_empty_grid():
    free = np.ones((5, 5), dtype=bool)
    path = astar_path(free, centre((0, 0), 1.0), centre((0, 4), 1.0), resolution=1.0)
    assert path.length == pytest.approx(4.0) and len(path.cells) == 5
    path = astar_path(free, centre((0, 0), 1.0), centre((4, 4), 1.0), resolution=1.0)
    assert path.length == pytest.approx(4 * math.sqrt(2.0))
    path = astar_path(free, centre((0, 0), 1.0), centre((2, 4), 1.0), resolution=1.0)
    assert path.length == pytest.approx(2 + 2 * math.sqrt(2.0))  # octile distance


def test_path_around_a_wall_without_cutting_corners():
    free = np.ones((4, 5), dtype=bool)
    free[0:3, 2] = False  # a wall with a gap at the top row
    path = astar_path(free, (0.5, 0.5), (4.5, 0.5), resolution=1.0)
    assert_valid_path(path, free, 1.0)
    # one diagonal up, straight past the wall's end (the blocked corner at (2, 2) forbids the
    # diagonals beside it), one diagonal back: 6 straight moves and 2 diagonals
    assert path.length == pytest.approx(6 + 2 * math.sqrt(2.0))
    assert path.cells[0].tolist() == [0, 0] and path.cells[-1].tolist() == [0, 4]


def test_unreachable_goal_and_fully_blocked_grid():
    free = np.ones((3, 3), dtype=bool)
    free[:, 1] = False
    assert astar_path(free, (0.5, 0.5), (2.5, 0.5), resolution=1.0) is None
    assert astar_path(np.zeros((3, 3), dtype=bool), (0.5, 0.5), (2.5, 0.5), resolution=1.0) is None


def test_two_blocked_cells_touching_at_a_corner_are_a_wall():
    free = np.ones((2, 2), dtype=bool)
    free[0, 1] = free[1, 0] = False
    assert astar_path(free, (0.5, 0.5), (1.5, 1.5), resolution=1.0) is None


def test_start_and_goal_in_blocked_cells_snap_to_the_nearest_free_cell():
    free = np.ones((3, 5), dtype=bool)
    free[1, 0] = free[1, 4] = False
    path = astar_path(free, (0.5, 1.5), (4.5, 1.5), resolution=1.0)
    assert path is not None
    assert_valid_path(path, free, 1.0)
    assert np.linalg.norm(path.cells[0] - [1, 0]) == 1.0
    assert np.linalg.norm(path.cells[-1] - [1, 4]) == 1.0
    assert astar_path(free, (0.5, 1.5), (4.5, 1.5), resolution=1.0, snap=False) is None
    assert nearest_traversable_cell(free, (1, 0)) in {(0, 0), (2, 0)}
    with pytest.raises(GridError, match="no cell"):
        nearest_traversable_cell(np.zeros((2, 2), dtype=bool), (0, 0))


def test_start_equals_goal():
    path = astar_path(np.ones((3, 3), dtype=bool), (1.2, 1.2), (1.4, 1.9), resolution=1.0)
    assert path.cells.tolist() == [[1, 1]] and path.length == 0.0


def test_points_outside_the_grid_use_the_border_cell():
    path = astar_path(np.ones((2, 2), dtype=bool), (-3.0, 0.2), (9.0, 0.2), resolution=1.0)
    assert path.cells.tolist() == [[0, 0], [0, 1]]


def test_astar_refuses_a_non_grid():
    with pytest.raises(GridError, match="2-D"):
        astar_path(np.ones(4, dtype=bool), (0.0, 0.0), (1.0, 0.0))


# --- against Dijkstra ----------------------------------------------------------------------------

# mostly free grids, so that paths are long and wind around obstacles
grids = arrays(
    bool,
    st.tuples(st.integers(1, 10), st.integers(1, 10)),
    elements=st.sampled_from([True, True, True, False]),
)


@given(grids, st.data())
def test_astar_length_equals_networkx_dijkstra_on_random_grids(traversable, data):
    rows, cols = traversable.shape
    start = data.draw(st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1)))
    goal = data.draw(st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1)))
    resolution = data.draw(st.sampled_from([0.5, 1.0]))
    path = astar_path(
        traversable,
        centre(start, resolution),
        centre(goal, resolution),
        resolution=resolution,
        snap=False,
    )
    reference = reference_graph(traversable, resolution)
    if not (traversable[start] and traversable[goal]) or not nx.has_path(reference, start, goal):
        assert path is None
        return
    expected = nx.dijkstra_path_length(reference, start, goal)
    assert path is not None
    assert path.length == pytest.approx(expected)
    assert_valid_path(path, traversable, resolution)


@given(grids, st.data())
def test_distance_field_equals_networkx_dijkstra_on_random_grids(traversable, data):
    rows, cols = traversable.shape
    source = data.draw(st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1)))
    field = distance_field(traversable, centre(source, 0.5)[None], resolution=0.5, snap=False)
    assert field.shape == (1, rows, cols)
    expected = np.full((rows, cols), np.inf)
    if traversable[source]:
        lengths = nx.single_source_dijkstra_path_length(reference_graph(traversable, 0.5), source)
        for (iy, ix), length in lengths.items():
            expected[iy, ix] = length
    np.testing.assert_allclose(field[0], expected)


def test_grid_graph_matches_the_reference_graph():
    free = np.ones((4, 4), dtype=bool)
    free[1, 2] = False
    matrix = grid_graph(free, 0.5)
    reference = reference_graph(free, 0.5)
    assert matrix.nnz == 2 * reference.number_of_edges()
    for (a, b), weight in nx.get_edge_attributes(reference, "weight").items():
        assert matrix[a[0] * 4 + a[1], b[0] * 4 + b[1]] == pytest.approx(weight)


def test_distance_field_on_a_paper_sized_grid_and_sampling():
    free = np.ones((100, 100), dtype=bool)
    free[20:80, 50] = False
    sources = np.array([[10.0, 25.0], [40.0, 25.0]])
    field = distance_field(free, sources)
    assert field.shape == (2, 100, 100)
    targets = np.array([[10.25, 25.25], [30.25, 25.25]])
    costs = sample_field(field, targets)
    assert costs.shape == (2, 2)
    assert costs[0, 0] == pytest.approx(0.0)
    path = astar_path(free, sources[0], targets[1])
    assert costs[0, 1] == pytest.approx(path.length)
    assert costs[0, 1] > 20.0 + 10.0  # the wall forces a detour
    assert not np.isfinite(field[0][25, 50])  # blocked cells are unreachable


def test_sources_in_one_cell_share_a_field():
    free = np.ones((6, 6), dtype=bool)
    free[2:4, 3] = False
    sources = np.array([[0.3, 0.3], [2.7, 2.9], [0.4, 0.2]])
    field = distance_field(free, sources, resolution=1.0)
    np.testing.assert_array_equal(field[0], field[2])
    assert field[1][2, 2] == 0.0 and field[0][0, 0] == 0.0
    single = distance_field(free, sources[1:2], resolution=1.0)
    np.testing.assert_array_equal(field[1], single[0])


def test_distance_field_with_no_sources_or_no_free_cell():
    assert distance_field(np.ones((2, 2), dtype=bool), np.zeros((0, 2))).shape == (0, 2, 2)
    field = distance_field(np.zeros((2, 2), dtype=bool), np.array([[0.1, 0.1]]))
    assert np.isinf(field).all()


# --- traversable mask ----------------------------------------------------------------------------


def test_inflation_by_clearance_and_unknown_cells():
    occupied = np.zeros((5, 5), dtype=bool)
    occupied[2, 2] = True
    unknown = np.zeros((5, 5), dtype=bool)
    unknown[0, 0] = True
    assert traversable_mask(occupied, clearance=0.0).sum() == 24
    one_ring = traversable_mask(occupied)  # 0.5 m at 0.5 m: the four edge neighbours
    assert one_ring.sum() == 20 and one_ring[1, 1] and not one_ring[1, 2]
    assert traversable_mask(occupied, clearance=0.75).sum() == 16
    assert traversable_mask(occupied, unknown)[0, 0]
    assert not traversable_mask(occupied, unknown, unknown_traversable=False)[0, 0]
    assert traversable_mask(np.zeros((2, 2), dtype=bool)).all()
    with pytest.raises(GridError, match="clearance"):
        traversable_mask(occupied, clearance=-1.0)


# --- following a path, stagnation ------------------------------------------------------


def test_waypoints_along_a_path():
    path = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]])
    np.testing.assert_allclose(next_waypoint(path, np.array([0.1, 0.1]), 1.0), [1.0, 0.0])
    np.testing.assert_allclose(next_waypoint(path, np.array([1.9, 0.2]), 5.0), [2.0, 1.0])
    assert not path_completed(path, np.array([2.0, 0.0]))
    assert path_completed(path, np.array([2.0, 0.6]))
    with pytest.raises(GridError, match="empty"):
        next_waypoint(np.zeros((0, 2)), np.zeros(2))


def test_stagnation_needs_a_full_window_of_small_moves():
    detector = StagnationDetector(window=4, threshold=0.3)
    moving = [detector.update(np.array([0.5 * k, 0.0])) for k in range(6)]
    assert not any(moving)
    detector.reset()
    jitter = [detector.update(np.array([0.1 * (-1) ** k, 0.0])) for k in range(6)]
    assert jitter == [False, False, False, True, True, True]
    assert detector.stagnating
    escaping = detector.update(np.array([3.0, 0.0]))
    assert not escaping


def test_stagnation_settings_are_checked():
    with pytest.raises(GridError, match="window"):
        StagnationDetector(window=1)
    with pytest.raises(GridError, match="threshold"):
        StagnationDetector(threshold=-0.1)


def test_a_particle_trapped_by_the_field_leaves_by_astar_and_reaches_its_frontier():
    # a U-shaped known wall open away from the frontier: the frontier pull (eq:gotofront) and
    # the obstacle push (eq:avoidobstacles) balance inside the U, a local minimum; the
    # stagnation detector notices, the particle follows an A* path round the U, and once the
    # path is done the field takes it on to its frontier point
    occupied = np.zeros((40, 40), dtype=bool)  # 20 m x 20 m at 0.5 m
    occupied[14:27, 24] = True  # the bottom of the U, x in [12, 12.5]
    occupied[14, 14:25] = True
    occupied[26, 14:25] = True
    obstacles = cell_centers(occupied, 0.5)
    frontier = np.array([[17.0, 10.25]])
    weights = fields.force_weights(np.array([False]), 1.0, 0.0, 10.0, 0.0)
    particle = np.array([[10.0, 10.25]])
    detector = StagnationDetector()
    free = traversable_mask(occupied)
    path, events = None, []
    for _ in range(400):
        if path is None:
            pull = fields.frontier_attraction(particle, frontier, np.array([0]))
            push = fields.obstacle_repulsion(particle, obstacles, 1.5)
            none = np.zeros_like(particle)
            force = fields.total_force([fields.unit_directions(pull), none,
                                        fields.unit_directions(push), none], weights)
            particle = fields.propagate_particles(particle, force, 1.0, 0.25)
            if detector.update(particle[0]):
                events.append("stuck")
                path = astar_path(free, particle[0], frontier[0]).points
                detector.reset()
        else:
            step_to = next_waypoint(path, particle[0], lookahead=1.0) - particle[0]
            particle = particle + step_to * min(1.0, 0.25 / np.linalg.norm(step_to))
            assert not occupied[tuple(points_to_cells(particle, 0.5, occupied.shape)[0])]
            if path_completed(path, particle[0]):
                events.append("path done")
                path = None
        if np.linalg.norm(particle[0] - frontier[0]) < 0.5:
            events.append("reached")
            break
    assert events[0] == "stuck" and events[-1] == "reached" and "path done" in events
    assert particle[0, 0] > 12.5  # past the wall it could not cross by the field alone


