"""Grid coordinates, ray casting, the occupancy grid and frontiers: log-odds updates by hand,
exact beam traversal, frontiers and clusters."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from epiplan.geometry.frontiers import cluster_frontiers, frontier_mask
from epiplan.geometry.grid import CellState, GridError, cell_centers, grid_shape, points_to_cells
from epiplan.geometry.occupancy import (
    OccupancyGrid,
    OccupancySettings,
    apply_observations,
    classify_cells,
    log_odds,
    probability,
)
from epiplan.geometry.raycast import line_of_sight_on_grid, scan_cells, traverse_segments

F, X, U = CellState.FREE, CellState.OCCUPIED, CellState.UNKNOWN
HIT = math.log(0.86 / 0.14)  # logit of the hit probability, by hand


# --- conventions -----------------------------------------------------------------------------


def test_grid_of_the_paper_is_100_by_100():
    assert grid_shape(50.0, 50.0, 0.5) == (100, 100)
    assert OccupancyGrid().shape == (100, 100)
    assert grid_shape(10.2, 3.0, 0.5) == (6, 21)


def test_cell_centres_are_indexed_iy_ix():
    centres = cell_centers(np.array([[0, 0], [1, 3]]), 0.5)
    np.testing.assert_allclose(centres, [[0.25, 0.25], [1.75, 0.75]])
    mask = np.zeros((2, 3), dtype=bool)
    mask[1, 2] = True
    np.testing.assert_allclose(cell_centers(mask, 1.0), [[2.5, 1.5]])
    assert cell_centers(np.zeros((2, 2), dtype=bool)).shape == (0, 2)


def test_points_to_cells_round_trips_and_clips():
    cells = np.array([[0, 0], [3, 7], [99, 99]])
    np.testing.assert_array_equal(points_to_cells(cell_centers(cells)), cells)
    np.testing.assert_array_equal(
        points_to_cells(np.array([[50.0, 50.0], [-1.0, 0.1]]), 0.5, shape=(100, 100)),
        [[99, 99], [0, 0]],
    )
    np.testing.assert_array_equal(points_to_cells(np.array([[-0.1, 0.1]])), [[0, -1]])


# --- Bayesian update in log-odds ---------------------------------------------------------------


def test_probability_and_log_odds_are_inverse():
    values = np.array([0.01, 0.14, 0.5, 0.86, 0.99])
    np.testing.assert_allclose(probability(log_odds(values)), values)


def test_one_hit_and_one_miss_from_the_even_prior():
    grid = np.zeros((2, 2))
    updated = apply_observations(grid, np.array([[0, 0]]), np.array([[1, 1]]))
    assert updated[0, 0] == pytest.approx(HIT)
    assert updated[1, 1] == pytest.approx(-HIT)
    assert updated[0, 1] == 0.0 and updated[1, 0] == 0.0
    assert probability(updated[0, 0]) == pytest.approx(0.86)
    assert grid[0, 0] == 0.0  # a new array unless asked to write in place


def test_hit_then_miss_returns_to_the_prior():
    grid = OccupancyGrid(1.0, 0.5)
    grid.integrate_cells(np.array([[0, 0]]), np.zeros((0, 2), dtype=int))
    grid.integrate_cells(np.zeros((0, 2), dtype=int), np.array([[0, 0]]))
    assert grid.log_odds[0, 0] == pytest.approx(0.0)


def test_two_hits_by_bayes_rule_with_an_uneven_prior():
    settings = OccupancySettings(prior_probability=0.3, max_probability=0.999)
    grid = OccupancyGrid(0.5, 0.5, settings)
    assert probability(grid.log_odds[0, 0]) == pytest.approx(0.3)
    for _ in range(2):
        grid.integrate_cells(np.array([[0, 0]]), np.zeros((0, 2), dtype=int))
    # posterior odds = prior odds * (likelihood ratio)^2, likelihood ratio = odds(0.86)/odds(0.3)
    ratio = (0.86 / 0.14) / (0.3 / 0.7)
    odds = (0.3 / 0.7) * ratio**2
    assert probability(grid.log_odds[0, 0]) == pytest.approx(odds / (1 + odds))


def test_log_odds_are_clamped():
    grid = OccupancyGrid(1.0, 0.5)
    for _ in range(10):
        grid.integrate_cells(np.array([[0, 0]]), np.array([[0, 1]]))
    assert probability(grid.log_odds[0, 0]) == pytest.approx(0.97)
    assert probability(grid.log_odds[0, 1]) == pytest.approx(0.12)
    # after clamping, two contrary observations flip the occupied cell back below 0.65
    for _ in range(2):
        grid.integrate_cells(np.zeros((0, 2), dtype=int), np.array([[0, 0]]))
    assert grid.states()[0, 0] != CellState.OCCUPIED


def test_a_cell_listed_twice_counts_once_per_update():
    updated = apply_observations(np.zeros((1, 1)), np.array([[0, 0], [0, 0]]), np.zeros((0, 2)))
    assert updated[0, 0] == pytest.approx(HIT)


def test_update_outside_the_grid_is_an_error():
    with pytest.raises(GridError, match="outside the grid"):
        apply_observations(np.zeros((2, 2)), np.array([[2, 0]]), np.zeros((0, 2)))


def test_classification_thresholds():
    values = log_odds(np.array([[0.2, 0.35, 0.5, 0.65, 0.9]]))
    assert classify_cells(values).tolist() == [[F, F, U, X, X]]
    strict = OccupancySettings(free_threshold=0.1, occupied_threshold=0.95)
    assert classify_cells(values, strict).tolist() == [[U, U, U, U, U]]


@pytest.mark.parametrize(
    "changes",
    [
        {"resolution": 0.0},
        {"hit_probability": 1.0},
        {"hit_probability": 0.4},
        {"free_threshold": 0.7},
        {"min_probability": 0.6},
    ],
)
def test_bad_settings_are_refused(changes):
    with pytest.raises(GridError, match="OccupancySettings"):
        OccupancySettings(**changes)


# --- beam traversal ----------------------------------------------------------------------------


def test_traversal_of_axis_aligned_and_backward_beams():
    _, cells = traverse_segments([0.2, 0.2], [[1.2, 0.2]], 0.5)
    assert cells.tolist() == [[0, 0], [0, 1], [0, 2]]
    _, cells = traverse_segments([0.2, 1.4], [[0.2, 0.1]], 0.5)
    assert cells.tolist() == [[2, 0], [1, 0], [0, 0]]


def test_traversal_through_a_grid_corner_skips_the_touched_cells():
    _, cells = traverse_segments([0.25, 0.25], [[1.25, 1.25]], 0.5)
    assert cells.tolist() == [[0, 0], [1, 1], [2, 2]]


def test_traversal_groups_cells_by_segment():
    ids, cells = traverse_segments([0.1, 0.1], [[0.9, 0.1], [0.1, 0.2]], 0.5)
    assert ids.tolist() == [0, 0, 1]
    assert cells.tolist() == [[0, 0], [0, 1], [0, 0]]


coordinate = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def clipped_lengths(cells, start, end, resolution):
    """Length of the segment inside each closed cell box (Liang-Barsky clipping, by hand)."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    delta = end - start
    low_t, high_t = np.zeros(len(cells)), np.ones(len(cells))
    for axis, column in ((0, 1), (1, 0)):
        low = cells[:, column] * resolution
        high = low + resolution
        if delta[axis] == 0:
            inside = (low <= start[axis]) & (start[axis] <= high)
            high_t = np.where(inside, high_t, 0.0)
            continue
        a, b = (low - start[axis]) / delta[axis], (high - start[axis]) / delta[axis]
        low_t = np.maximum(low_t, np.minimum(a, b))
        high_t = np.minimum(high_t, np.maximum(a, b))
    return np.maximum(high_t - low_t, 0.0) * np.linalg.norm(delta)


@given(st.tuples(coordinate, coordinate, coordinate, coordinate), st.sampled_from([0.5, 0.3, 1.0]))
def test_traversal_covers_the_segment_exactly(coordinates, resolution):
    """The visited cells are distinct, each meets the segment in a piece of positive length, and
    those pieces add up to the whole segment (so no cell is missing)."""
    x0, y0, x1, y1 = coordinates
    _, cells = traverse_segments([x0, y0], [[x1, y1]], resolution)
    assert len({tuple(c) for c in cells.tolist()}) == len(cells)
    steps = np.abs(np.diff(cells, axis=0))
    assert (steps.max(axis=1, initial=1) == 1).all()
    length = math.hypot(x1 - x0, y1 - y0)
    if length < 1e-6:
        start_cell = points_to_cells(np.array([x0, y0]), resolution)
        assert len(cells) >= 1 and (np.abs(cells - start_cell) <= 1).all()
        return
    pieces = clipped_lengths(cells, (x0, y0), (x1, y1), resolution)
    assert (pieces > 0).all()
    assert pieces.sum() == pytest.approx(length, rel=1e-9, abs=1e-9)


# --- scans ------------------------------------------------------------------------------------


def test_scan_marks_crossed_cells_as_misses_and_the_end_cell_as_hit():
    misses, hits = scan_cells([0.25, 0.25], [[1.6, 0.25], [0.25, 0.9]], [True, False], (2, 4))
    assert hits.tolist() == [[0, 3]]
    assert misses.tolist() == [[0, 0], [0, 1], [0, 2], [1, 0]]


def test_a_hit_wins_over_a_miss_of_another_beam_in_the_same_scan():
    # beam 1 ends in cell (0, 1); beam 2 crosses it on its way to (0, 3)
    misses, hits = scan_cells([0.25, 0.25], [[0.7, 0.25], [1.9, 0.25]], [True, False], (1, 4))
    assert hits.tolist() == [[0, 1]]
    assert misses.tolist() == [[0, 0], [0, 2], [0, 3]]


def test_a_hit_on_a_grid_line_marks_the_far_side_and_wall_hits_are_dropped():
    misses, hits = scan_cells([0.25, 0.25], [[1.0, 0.25], [2.0, 0.25]], [True, True], (1, 4))
    assert hits.tolist() == [[0, 2]]  # the first beam hit the face x = 1.0 of cell ix = 2
    assert misses.tolist() == [[0, 0], [0, 1], [0, 3]]  # the wall at x = 2.0 is off the grid


def test_scan_needs_one_flag_per_beam():
    with pytest.raises(GridError, match="hit flags"):
        scan_cells([0.0, 0.0], [[1.0, 0.0], [0.0, 1.0]], [True], (4, 4))


def test_integrating_a_scan_updates_each_observed_cell_once():
    grid = OccupancyGrid(2.0, 0.5)
    grid.integrate_scan([0.25, 0.25], [[1.6, 0.25], [1.6, 0.3]], [True, True])
    np.testing.assert_allclose(grid.log_odds[0], [-HIT, -HIT, -HIT, HIT])


# --- frontiers ----------------------------------------------------------------------------------


def test_frontier_on_a_hand_drawn_grid_with_four_and_eight_adjacency():
    states = np.array(
        [
            [F, F, F, F],
            [F, X, F, F],
            [F, F, F, U],
            [X, F, U, U],
        ]
    )
    four = frontier_mask(states, connectivity=4)
    eight = frontier_mask(states, connectivity=8)
    assert four.astype(int).tolist() == [
        [0, 0, 0, 0],
        [0, 0, 0, 1],
        [0, 0, 1, 0],
        [0, 1, 0, 0],
    ]
    assert eight.astype(int).tolist() == [
        [0, 0, 0, 0],
        [0, 0, 1, 1],
        [0, 1, 1, 0],
        [0, 1, 0, 0],
    ]


def test_occupied_cells_and_the_map_border_make_no_frontier():
    states = np.array([[X, U], [X, X]])
    assert not frontier_mask(states).any()
    assert not frontier_mask(np.full((3, 3), F)).any()
    assert frontier_mask(np.full((3, 3), U)).sum() == 0


def test_frontier_connectivity_is_checked():
    with pytest.raises(GridError, match="4 or 8"):
        frontier_mask(np.full((2, 2), F), connectivity=6)


@given(st.lists(st.sampled_from([F, X, U]), min_size=30, max_size=30))
def test_frontier_is_exactly_the_free_cells_with_an_unknown_edge_neighbour(values):
    states = np.array(values).reshape(5, 6)
    expected = np.zeros(states.shape, dtype=bool)
    for iy in range(5):
        for ix in range(6):
            around = [(iy - 1, ix), (iy + 1, ix), (iy, ix - 1), (iy, ix + 1)]
            expected[iy, ix] = states[iy, ix] == F and any(
                0 <= y < 5 and 0 <= x < 6 and states[y, x] == U for y, x in around
            )
    np.testing.assert_array_equal(frontier_mask(states), expected)


def test_boundary_points_ring_the_map_one_cell_outside():
    grid = OccupancyGrid(1.0, 0.5)  # 1 x 2 cells
    ring = grid.boundary_points()
    assert len(ring) == 2 * (2 + 2) + 2 * 1  # rows below and above (corners included), sides
    assert {tuple(point) for point in ring.tolist()} >= {(-0.25, -0.25), (1.25, 0.75),
                                                         (-0.25, 0.25), (1.25, 0.25)}
    inside = (ring[:, 0] > 0) & (ring[:, 0] < 1.0) & (ring[:, 1] > 0) & (ring[:, 1] < 0.5)
    assert not inside.any()


def test_frontier_points_are_free_cell_centres():
    grid = OccupancyGrid(2.0, 1.0)
    grid.integrate_scan([0.25, 0.25], [[1.6, 0.25]], [True])
    np.testing.assert_allclose(grid.frontier_points(), [[0.25, 0.25], [0.75, 0.25], [1.25, 0.25]])
    np.testing.assert_allclose(grid.occupied_points(), [[1.75, 0.25]])
    assert grid.unknown_mask()[1].all() and grid.free_mask().sum() == 3


def test_clusters_of_frontier_cells():
    mask = np.zeros((5, 6), dtype=bool)
    mask[0, 0:3] = True  # a row of three
    mask[4, 5] = True  # a single cell
    mask[2, 2] = mask[3, 3] = True  # two corner-touching cells
    clusters = cluster_frontiers(mask, resolution=1.0)
    assert clusters.sizes.tolist() == [3, 2, 1]
    np.testing.assert_allclose(clusters.centroids, [[1.5, 0.5], [3.0, 3.0], [5.5, 4.5]])
    np.testing.assert_allclose(clusters.representatives[0], [1.5, 0.5])
    assert clusters.labels[3, 3] == 2 and clusters.labels[1, 1] == 0
    four = cluster_frontiers(mask, resolution=1.0, connectivity=4, min_size=2)
    assert four.sizes.tolist() == [3]
    assert (four.labels > 0).sum() == 3


def test_cluster_representatives_are_member_cells():
    mask = np.zeros((4, 4), dtype=bool)
    mask[0, :] = True
    mask[:, 0] = True  # an L whose centroid lies off the frontier
    clusters = cluster_frontiers(mask, resolution=1.0)
    representative = points_to_cells(clusters.representatives, 1.0)[0]
    assert mask[representative[0], representative[1]]
    assert not mask[points_to_cells(clusters.centroids, 1.0)[0][0], 1]


def test_no_frontier_no_cluster():
    clusters = cluster_frontiers(np.zeros((3, 3), dtype=bool))
    assert clusters.sizes.shape == (0,) and clusters.centroids.shape == (0, 2)
    assert clusters.representatives.shape == (0, 2)


# --- line of sight and merging ------------------------------------------------------------


def test_line_of_sight_on_grid():
    blocked = np.zeros((3, 3), dtype=bool)
    blocked[1, 1] = True
    starts = np.array([[0.5, 0.5], [0.5, 0.5], [0.5, 1.5], [1.5, 1.5]])
    ends = np.array([[2.5, 2.5], [2.5, 0.5], [2.5, 1.5], [1.5, 2.5]])
    assert line_of_sight_on_grid(starts, ends, blocked, 1.0).tolist() == [False, True, False, True]


def test_merged_map_keeps_the_more_confident_cell_and_is_idempotent():
    first = OccupancyGrid(1.0, 0.5)
    second = OccupancyGrid(1.0, 0.5)
    first.integrate_cells(np.array([[0, 0]]), np.zeros((0, 2), dtype=int))
    second.integrate_cells(np.zeros((0, 2), dtype=int), np.array([[0, 1]]))
    merged = first.merged_with(second)
    np.testing.assert_allclose(merged.log_odds, [[HIT, -HIT]])
    np.testing.assert_allclose(second.merged_with(first).log_odds, merged.log_odds)
    np.testing.assert_allclose(merged.merged_with(merged).log_odds, merged.log_odds)
    with pytest.raises(GridError, match="differ"):
        first.merged_with(OccupancyGrid(2.0, 0.5))


def test_merging_opposite_observations_of_equal_weight_agrees_both_ways():
    # one robot saw a hit, the other a miss: both merged maps must hold the same cell, or the
    # "commonly known" obstacles of the two robots differ; the occupied reading wins (caution)
    first = OccupancyGrid(0.5, 0.5)
    second = OccupancyGrid(0.5, 0.5)
    first.integrate_cells(np.array([[0, 0]]), np.zeros((0, 2), dtype=int))
    second.integrate_cells(np.zeros((0, 2), dtype=int), np.array([[0, 0]]))
    np.testing.assert_array_equal(first.merged_with(second).log_odds,
                                  second.merged_with(first).log_odds)
    assert first.merged_with(second).occupied_mask()[0, 0]


@given(st.lists(st.sampled_from([-2.0, -1.0, 0.0, 1.0, 2.0]), min_size=12, max_size=12))
def test_merging_is_commutative_associative_and_idempotent(values):
    a, b, c = (OccupancyGrid(1.0, 1.0, log_odds_grid=np.reshape(values[k::3], (2, 2)))
               for k in range(3))
    np.testing.assert_array_equal(a.merged_with(b).log_odds, b.merged_with(a).log_odds)
    np.testing.assert_array_equal(a.merged_with(b).merged_with(c).log_odds,
                                  a.merged_with(b.merged_with(c)).log_odds)
    np.testing.assert_array_equal(a.merged_with(a).log_odds, a.log_odds)


def test_copy_is_independent():
    grid = OccupancyGrid(1.0, 0.5)
    copy = grid.copy()
    copy.integrate_cells(np.array([[0, 0]]), np.zeros((0, 2), dtype=int))
    assert grid.log_odds[0, 0] == 0.0 and copy.log_odds[0, 0] != 0.0


def test_grid_refuses_a_log_odds_array_of_the_wrong_shape():
    with pytest.raises(GridError, match="does not match"):
        OccupancyGrid(1.0, 1.0, log_odds_grid=np.zeros((3, 3)))


