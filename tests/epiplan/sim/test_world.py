"""Simulated world, lidar and random maps: unicycle steps, lidar distances and random scenarios,
against hand values."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from epiplan.geometry.kinematics import KinematicsError, unicycle_step, wrap_angle
from epiplan.geometry.occupancy import OccupancyGrid
from epiplan.geometry.raycast import scan_cells
from epiplan.sim.lidar import LidarSettings, simulate_lidar
from epiplan.sim.scenarios import MapSettings, random_scenario
from epiplan.sim.world import World, WorldError

# A 20 m x 10 m world with a wall (the square 10..12 x 0..10 would close the room, so a block
# 10..12 x 2..8) and a circle of radius 1 at (5, 8).
BLOCK = np.array([[10.0, 2.0], [12.0, 2.0], [12.0, 8.0], [10.0, 8.0]])
WORLD = World(20.0, 10.0, (BLOCK,), np.array([[5.0, 8.0, 1.0]]))


# --- unicycle ------------------------------------------------------------------------------------


def test_straight_step():
    pose = unicycle_step(np.array([1.0, 2.0, np.pi / 2]), 2.0, 0.0, 0.5)
    np.testing.assert_allclose(pose, [1.0, 3.0, np.pi / 2], atol=1e-12)


def test_quarter_circle_to_the_left_and_to_the_right():
    # radius v / omega = 2 m, a quarter turn: from the origin heading east to (2, 2) heading north
    left = unicycle_step(np.array([0.0, 0.0, 0.0]), 1.0, 0.5, np.pi)
    np.testing.assert_allclose(left, [2.0, 2.0, np.pi / 2], atol=1e-12)
    right = unicycle_step(np.array([0.0, 0.0, 0.0]), 1.0, -0.5, np.pi)
    np.testing.assert_allclose(right, [2.0, -2.0, -np.pi / 2], atol=1e-12)


def test_turning_in_place_and_heading_wrap():
    pose = unicycle_step(np.array([3.0, 4.0, 3.0]), 0.0, 1.0, 0.5)
    np.testing.assert_allclose(pose, [3.0, 4.0, 3.5 - 2 * np.pi])
    assert float(wrap_angle(np.pi)) == pytest.approx(-np.pi)


def test_small_turn_rates_approach_the_straight_line():
    arc = unicycle_step(np.array([0.0, 0.0, 0.3]), 1.5, 1e-7, 1.0)
    line = unicycle_step(np.array([0.0, 0.0, 0.3]), 1.5, 0.0, 1.0)
    np.testing.assert_allclose(arc, line, atol=1e-6)
    tiny = unicycle_step(np.array([0.0, 0.0, 0.3]), 1.5, 1e-11, 1.0)
    assert np.isfinite(tiny).all()


def test_step_broadcasts_over_a_batch_of_commands():
    speeds = np.array([0.0, 1.0, 2.0])
    rates = np.array([0.0, 0.0, np.pi])
    poses = unicycle_step(np.zeros(3), speeds, rates, 1.0)
    assert poses.shape == (3, 3)
    np.testing.assert_allclose(poses[1], [1.0, 0.0, 0.0])
    # half a turn at radius 2 / pi: straight across the circle's diameter
    np.testing.assert_allclose(poses[2], [0.0, 4.0 / np.pi, -np.pi], atol=1e-12)


def test_step_refuses_a_malformed_pose():
    with pytest.raises(KinematicsError, match="pose"):
        unicycle_step(np.zeros(2), 1.0, 0.0, 1.0)


# --- lidar ---------------------------------------------------------------------------------------


def test_lidar_distance_to_a_wall_and_a_circle_by_hand():
    settings = LidarSettings(max_range=10.0, beam_count=8)
    scan = simulate_lidar(WORLD, np.array([5.0, 5.0, 0.0]), settings)
    degrees = np.round(np.degrees(scan.angles)).astype(int).tolist()
    by_angle = dict(zip(degrees, scan.distances, strict=True))
    assert by_angle[0] == pytest.approx(5.0)  # the block's face x = 10
    assert by_angle[90] == pytest.approx(2.0)  # the circle's bottom at y = 7
    assert by_angle[-180] == pytest.approx(5.0)  # the outer wall x = 0
    assert by_angle[-90] == pytest.approx(5.0)  # the outer wall y = 0
    # 45 degrees up: the corner (10, 10) of the outer wall, above the block; the ray passes
    # 3 / sqrt(2) > 1 from the circle's centre, so it misses the circle.
    assert by_angle[45] == pytest.approx(5.0 * math.sqrt(2.0))
    assert scan.hits.all()


def test_lidar_ray_into_a_circle_at_an_angle():
    world = World(20.0, 20.0, (), np.array([[10.0, 5.0, 2.0]]))
    angle = 0.1
    distances, hits = world.cast_rays(np.array([2.0, 5.0]), np.array([angle]), 20.0)
    # |o + t u - c| = r with d = 8: t = d cos(a) - sqrt(r^2 - d^2 sin^2(a))
    expected = 8 * math.cos(angle) - math.sqrt(4.0 - 64 * math.sin(angle) ** 2)
    assert distances[0] == pytest.approx(expected) and hits[0]


def test_lidar_range_caps_distances_and_clears_hit_flags():
    settings = LidarSettings(max_range=4.0, beam_count=4)
    scan = simulate_lidar(WORLD, np.array([5.0, 5.0, 0.0]), settings)
    np.testing.assert_allclose(scan.distances, [4.0, 2.0, 4.0, 4.0])
    assert scan.hits.tolist() == [False, True, False, False]
    np.testing.assert_allclose(scan.endpoints, [[9.0, 5.0], [5.0, 7.0], [1.0, 5.0], [5.0, 1.0]])
    # a surface exactly at the range still counts as a hit
    assert simulate_lidar(WORLD, np.array([5.0, 5.0, 0.0]), LidarSettings()).hits[0]
    assert LidarSettings().max_range == 5.0


def test_lidar_in_open_space_sees_nothing():
    world = World(50.0, 50.0, (BLOCK,), np.array([[40.0, 40.0, 2.0]]))
    scan = simulate_lidar(world, np.array([25.0, 25.0, 0.3]))
    assert not scan.hits.any() and (scan.distances == 5.0).all()
    assert len(scan.distances) == 360


def test_lidar_field_of_view_is_centred_on_the_heading():
    angles = LidarSettings(beam_count=3, field_of_view=np.pi / 2).beam_angles(np.pi / 2)
    np.testing.assert_allclose(angles, [np.pi / 4, np.pi / 2, 3 * np.pi / 4])


@pytest.mark.parametrize("changes", [{"max_range": 0.0}, {"beam_count": 0}, {"field_of_view": 7.0}])
def test_bad_lidar_settings_are_refused(changes):
    with pytest.raises(WorldError, match="LidarSettings"):
        LidarSettings(**changes)


free_x = st.floats(0.5, 9.5)
free_y = st.floats(0.5, 6.5)


@given(free_x, free_y, st.floats(-np.pi, np.pi))
def test_hit_points_lie_on_a_surface_and_the_beam_before_them_is_free(x, y, heading):
    origin = np.array([x, y])
    if WORLD.collides(origin, 0.0)[0]:
        return
    scan = simulate_lidar(WORLD, np.array([x, y, heading]), LidarSettings(beam_count=32))
    on_surface = WORLD.clearance(scan.endpoints[scan.hits])
    assert (on_surface < 1e-6).all()
    for fraction in (0.25, 0.5, 0.99):
        inside = origin + fraction * (scan.endpoints - origin)
        assert not WORLD.in_obstacle(inside).any()
    assert (scan.distances <= 5.0).all()


def test_a_scan_marks_the_block_occupied_in_the_grid():
    grid = OccupancyGrid(20.0, 10.0)
    scan = simulate_lidar(WORLD, np.array([8.0, 5.0, 0.0]), LidarSettings(max_range=5.0))
    misses, hits = scan_cells(scan.origin, scan.endpoints, scan.hits, grid.shape,
                              grid.resolution)
    grid.integrate_cells(hits, misses)
    occupied = grid.occupied_points()
    near_block = occupied[occupied[:, 0] > 7.0]
    assert len(near_block) > 0
    assert (np.abs(near_block[:, 0] - 10.25) < 1e-9).all()  # the cells at x in [10, 10.5]
    near_circle = occupied[occupied[:, 0] <= 7.0]
    assert len(near_circle) > 0  # the circle, 3.2 m away, is in range too
    assert (np.abs(np.linalg.norm(near_circle - [5.0, 8.0], axis=1) - 1.0) < 0.5 + 1e-9).all()
    assert grid.free_mask()[10, 17]  # the cell centred on (8.75, 5.25), in front of the block
    assert not grid.occupied_mask()[:, 21:].any()  # the block hides what is behind it


# --- geometry queries ----------------------------------------------------------------------------


def test_clearance_and_collisions_by_hand():
    points = np.array([[5.0, 5.0], [11.0, 5.0], [5.0, 7.5], [9.0, 1.5], [25.0, 1.0], [1.0, 4.0]])
    expected = [2.0, 0.0, 0.0, math.sqrt(1.25), 0.0, 1.0]  # ..., the block's corner, the wall
    np.testing.assert_allclose(WORLD.clearance(points), expected)
    assert WORLD.collides(points).tolist() == [False, True, True, False, True, False]
    assert WORLD.collides(np.array([[9.0, 1.5]]), radius=1.2).tolist() == [True]
    assert WORLD.collides(np.array([[5.0, 5.0]]), radius=2.0).tolist() == [False]  # touching


def test_line_of_sight_through_the_true_geometry():
    starts = np.array([[8.0, 5.0], [8.0, 1.0], [3.0, 8.0]])
    ends = np.array([[14.0, 5.0], [14.0, 1.0], [7.0, 8.0]])
    assert WORLD.line_of_sight(starts, ends).tolist() == [False, True, False]


def test_ground_truth_cells():
    cells = WORLD.occupied_cells(0.5)
    assert cells.shape == (20, 40)
    assert cells[10, 21] and not cells[10, 19] and cells[16, 10]  # block and circle centres
    assert cells.sum() == 4 * 12 + np.count_nonzero(
        np.hypot(np.arange(40)[None, :] * 0.5 + 0.25 - 5.0, np.arange(20)[:, None] * 0.5 + 0.25 - 8)
        <= 1.0
    )


def test_ground_truth_cells_use_the_grid_cell_centres():
    cells = WORLD.occupied_cells(0.5)
    centres = OccupancyGrid(20.0, 10.0).cell_centers(np.argwhere(cells))
    assert WORLD.in_obstacle(centres).all()
    assert not WORLD.in_obstacle(OccupancyGrid(20.0, 10.0).cell_centers(np.argwhere(~cells))).any()


def test_clearance_with_a_repeated_polygon_vertex_is_finite():
    square = np.array([[2.0, 2.0], [4.0, 2.0], [4.0, 2.0], [4.0, 4.0], [2.0, 4.0]])
    world_with_repeat = World(10.0, 10.0, (square,))
    np.testing.assert_allclose(world_with_repeat.clearance(np.array([[5.0, 3.0], [1.0, 1.0]])),
                               [1.0, 1.0])


def test_world_validation():
    with pytest.raises(WorldError, match="width"):
        World(0.0, 10.0)
    with pytest.raises(WorldError, match=r"polygons\[0\]"):
        World(10.0, 10.0, (np.array([[0.0, 0.0], [1.0, 1.0]]),))
    with pytest.raises(WorldError, match="radius"):
        World(10.0, 10.0, (), np.array([[1.0, 1.0, 0.0]]))


def test_world_arrays_are_read_only():
    with pytest.raises(ValueError, match="read-only"):
        WORLD.circles[0, 0] = 3.0


# --- random scenarios ----------------------------------------------------------------------


def test_random_scenarios_are_reproducible_from_the_seed():
    first, again, other = random_scenario(11, 3), random_scenario(11, 3), random_scenario(12, 3)
    np.testing.assert_array_equal(first.starts, again.starts)
    np.testing.assert_array_equal(first.tasks, again.tasks)
    np.testing.assert_array_equal(first.world.circles, again.world.circles)
    assert len(first.world.polygons) == len(again.world.polygons)
    for mine, theirs in zip(first.world.polygons, again.world.polygons, strict=True):
        np.testing.assert_array_equal(mine, theirs)
    assert not np.array_equal(first.starts, other.starts)


@pytest.mark.parametrize("seed", range(12))
def test_random_scenarios_follow_the_paper_and_keep_starts_clear(seed):
    settings = MapSettings()
    scenario = random_scenario(seed, robot_count=4, settings=settings)
    world = scenario.world
    assert (world.width, world.height) == (50.0, 50.0)
    assert 5 <= len(world.polygons) + len(world.circles) <= 15
    assert 1 <= len(scenario.tasks) <= 7
    starts = scenario.starts[:, :2]
    assert (world.clearance(starts) >= settings.start_clearance - 1e-9).all()
    assert (world.clearance(scenario.tasks) >= settings.task_clearance).all()
    assert not world.collides(starts, radius=0.25).any()
    # the team starts within communication range of one another
    assert np.ptp(starts[:, 0]) == pytest.approx(3.0) and np.ptp(starts[:, 1]) == 0.0


def test_random_obstacles_keep_their_gap():
    settings = MapSettings(min_obstacles=15, max_obstacles=15, obstacle_gap=2.0)
    world = random_scenario(5, settings=settings).world
    shapes = [shapely.Polygon(p) for p in world.polygons] + [
        shapely.Point(c[:2]).buffer(c[2], quad_segs=64) for c in world.circles
    ]
    for i, first in enumerate(shapes):
        assert first.bounds[0] >= 2.0 - 1e-6 and first.bounds[2] <= 48.0 + 1e-6
        for second in shapes[i + 1 :]:
            assert first.distance(second) >= 2.0 - 1e-2


def test_scenario_settings_are_honoured():
    settings = MapSettings(
        width=30.0,
        height=20.0,
        min_obstacles=0,
        max_obstacles=0,
        min_tasks=3,
        max_tasks=3,
        start_center=(4.0, 4.0),
    )
    scenario = random_scenario(0, robot_count=2, settings=settings)
    assert not scenario.world.polygons and not len(scenario.world.circles)
    assert scenario.tasks.shape == (3, 2)
    np.testing.assert_allclose(scenario.starts, [[3.5, 4.0, 0.0], [4.5, 4.0, 0.0]])


def test_crowded_settings_raise_a_world_error():
    settings = MapSettings(
        width=10.0,
        height=10.0,
        min_obstacles=15,
        max_obstacles=15,
        start_margin=2.0,
        max_attempts=50,
    )
    with pytest.raises(WorldError, match="no room for obstacle"):
        random_scenario(0, settings=settings)
    with pytest.raises(WorldError, match="MapSettings"):
        MapSettings(min_tasks=3, max_tasks=2)
    with pytest.raises(WorldError, match="robot_count"):
        random_scenario(0, robot_count=0)


