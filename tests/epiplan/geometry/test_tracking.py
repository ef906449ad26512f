"""Unicycle kinematics, the receding-horizon tracker and its safety filter."""

import dataclasses

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from epiplan.geometry import kinematics
from epiplan.geometry.kinematics import KinematicsError, unicycle_rollout, unicycle_step
from epiplan.geometry.occupancy import OccupancyGrid
from epiplan.geometry.tracking import (
    TrackingError,
    TrackingSettings,
    filter_command,
    first_step_clearance,
    track_particle,
)

SETTINGS = TrackingSettings()
RADIUS = SETTINGS.obstacle_radius




# --- kinematics ------------------------------------------------------------------------------


def test_straight_and_quarter_circle_by_hand():
    assert unicycle_step(np.array([1.0, 2.0, np.pi / 2]), 2.0, 0.0, 1.5) == pytest.approx(
        [1.0, 5.0, np.pi / 2]
    )
    # quarter circle of radius 2 to the left, from the origin facing +x
    end = unicycle_step(np.zeros(3), 1.0, 0.5, np.pi)
    assert end == pytest.approx([2.0, 2.0, np.pi / 2])


def test_step_matches_fine_euler_integration():
    pose = np.array([0.3, -0.2, 2.5])
    euler = pose.copy()
    steps = 20000
    for _ in range(steps):
        euler = euler + (0.8 / steps) * np.array([1.2 * np.cos(euler[2]), 1.2 * np.sin(euler[2]),
                                                  -1.1])
    exact = unicycle_step(pose, 1.2, -1.1, 0.8)
    assert exact[:2] == pytest.approx(euler[:2], abs=1e-4)
    assert np.cos(exact[2] - euler[2]) == pytest.approx(1.0)


def test_heading_wraps_into_minus_pi_pi():
    theta = unicycle_step(np.array([0.0, 0.0, 3.0]), 0.0, 1.0, 1.0)[2]
    assert -np.pi <= theta < np.pi and theta == pytest.approx(4.0 - 2 * np.pi)


def test_rollout_is_repeated_steps():
    speeds = np.array([[1.0, 0.5, 0.0], [0.2, 0.2, 0.2]])
    rates = np.array([[0.3, -1.0, 2.0], [0.0, 0.0, 1.0]])
    poses = unicycle_rollout(np.array([1.0, 1.0, 0.2]), speeds, rates, 0.4)
    for row in range(2):
        current = np.array([1.0, 1.0, 0.2])
        for step in range(3):
            current = unicycle_step(current, speeds[row, step], rates[row, step], 0.4)
            assert poses[row, step] == pytest.approx(current)


def test_bad_pose_is_reported():
    with pytest.raises(KinematicsError, match="pose"):
        unicycle_step(np.zeros(2), 1.0, 0.0, 1.0)
    with pytest.raises(TrackingError, match="pose"):
        track_particle(np.array([0.0, np.nan, 0.0]), np.zeros(2), np.zeros((0, 2)))


# --- the swept-arc bound -------------------------------------------------------------------------


def _arc_points(pose, speed, rate, dt, samples=64):
    """Points densely along the arc actually driven (exact kinematics at fractions of dt)."""
    fractions = np.linspace(0.0, 1.0, samples)
    return unicycle_step(pose, speed, rate, dt * fractions)[:, :2]


def test_first_step_clearance_by_hand():
    obstacles = np.array([[2.0, 0.0]])
    clearance = first_step_clearance(np.zeros(3), [0.0, 1.0, 3.0], [0.0, 0.0, 0.0], 1.0,
                                     obstacles, 5.0)
    assert clearance.tolist() == [2.0, 1.0, 0.0]  # stop; 1 m short; through the centre


def test_far_obstacles_are_ignored():
    clearance = first_step_clearance(np.zeros(3), [1.0], [0.0], 1.0, np.array([[9.0, 0.0]]), 1.0)
    assert clearance.tolist() == [np.inf]


@given(
    st.floats(-2.0, 2.0),
    st.floats(-8.0, 8.0),
    st.floats(0.05, 1.0),
    st.floats(-3.0, 3.0),
    st.floats(-3.0, 3.0),
    st.floats(-np.pi, np.pi),
)
def test_clearance_bound_never_exceeds_the_true_arc_distance(speed, rate_fraction, dt, x, y,
                                                             theta):
    rate = rate_fraction * np.pi / dt  # up to four full turns in one step, either way, reversing
    obstacle = np.array([[x, y]])
    pose = np.array([0.0, 0.0, theta])
    bound = first_step_clearance(pose, [speed], [rate], dt, obstacle, 10.0)[0]
    true_distance = np.linalg.norm(_arc_points(pose, speed, rate, dt, 400) - obstacle, axis=1).min()
    assert bound <= true_distance + 1e-9


# --- the safety filter ---------------------------------------------------------------------------


def test_filter_refuses_a_fast_loop_into_an_obstacle():
    # 4 m/s at -25.15 rad/s for 0.25 s: more than a full turn on a 16 cm circle, which dips
    # 0.31 m toward an obstacle that is 0.01 m beyond the blocking radius at the start
    pose = np.zeros(3)
    obstacle = np.array([[0.0, -(RADIUS + 0.01)]])
    arc = _arc_points(pose, 4.0, -25.15, SETTINGS.time_step, 2000)
    assert np.linalg.norm(arc - obstacle, axis=1).min() < RADIUS  # the loop would enter
    assert first_step_clearance(pose, [4.0], [-25.15], SETTINGS.time_step, obstacle,
                                RADIUS)[0] < RADIUS
    assert filter_command(pose, 4.0, -25.15, obstacle) == (0.0, -25.15)


def test_filter_refuses_commands_that_are_not_numbers():
    for speed, rate in ((np.nan, 0.0), (1.0, np.inf)):
        with pytest.raises(TrackingError, match="command"):
            filter_command(np.zeros(3), speed, rate, np.zeros((0, 2)))
    with pytest.raises(TrackingError, match="dt"):
        first_step_clearance(np.zeros(3), [1.0], [0.0], np.nan, np.zeros((0, 2)), 1.0)


def test_filter_turns_in_place_instead_of_hitting():
    obstacles = np.array([[0.5, 0.0]])  # a 0.25 m step would end 0.25 m from its centre
    assert filter_command(np.zeros(3), 1.0, 0.2, obstacles) == (0.0, 0.2)
    assert filter_command(np.zeros(3), 1.0, 0.2, np.array([[5.0, 0.0]])) == (1.0, 0.2)
    assert filter_command(np.zeros(3), 0.0, 0.0, obstacles) == (0.0, 0.0)


def test_robot_inside_a_new_obstacle_never_moves_deeper():
    obstacle = np.array([[0.2, 0.0]])  # discovered 0.2 m away, inside its blocking disc
    pose = np.array([0.0, 0.0, 0.0])
    distance = 0.2
    for _ in range(20):
        command = track_particle(pose, np.array([3.0, 0.0]), obstacle)
        arc = _arc_points(pose, command.linear_speed, command.turn_rate, SETTINGS.time_step)
        assert np.linalg.norm(arc - obstacle, axis=1).min() >= min(distance, RADIUS) - 1e-8
        pose = unicycle_step(pose, command.linear_speed, command.turn_rate, SETTINGS.time_step)
        distance = float(np.linalg.norm(pose[:2] - obstacle[0]))
    assert distance > RADIUS  # it has backed out of the disc by turning and driving away


@pytest.mark.parametrize("max_speed", [1.0, 2.0])
def test_robot_inside_a_new_obstacle_backs_out_at_any_top_speed(max_speed):
    # the fast plan "stay, then drive straight through the disc" samples few poses inside it;
    # checked continuously it enters the obstacle, so the robot turns round and backs out
    settings = TrackingSettings(max_speed=max_speed)
    for angle in np.linspace(-np.pi, np.pi, 8, endpoint=False):
        obstacle = 0.2 * np.array([[np.cos(angle), np.sin(angle)]])
        pose = np.zeros(3)
        for _ in range(40):
            command = track_particle(pose, np.array([3.0, 0.0]), obstacle, settings)
            pose = unicycle_step(pose, command.linear_speed, command.turn_rate,
                                 settings.time_step)
        assert np.linalg.norm(pose[:2] - [3.0, 0.0]) < 0.5


def _cell_centres(cells):
    return (np.asarray(sorted(cells), dtype=float) + 0.5) * 0.5


# without the soft clearance the tracker skims obstacles and the filter does the work
BOLD = TrackingSettings(clearance=0.0, clearance_weight=0.0)
# turn rates that loop more than half a circle in one step, at a long and at a short step
LOOPING = TrackingSettings(max_turn_rate=20.0, max_speed=3.0, clearance=0.0, clearance_weight=0.0)
TWITCHY = TrackingSettings(time_step=0.02, max_turn_rate=300.0, max_speed=2.0)


@given(
    st.sets(st.tuples(st.integers(0, 15), st.integers(0, 15)), min_size=1, max_size=60),
    st.tuples(st.floats(0.0, 8.0), st.floats(0.0, 8.0), st.floats(-np.pi, np.pi)),
    st.tuples(st.floats(0.0, 8.0), st.floats(0.0, 8.0)),
    st.sampled_from([SETTINGS, BOLD, LOOPING, TWITCHY]),
)
def test_controller_never_enters_a_known_obstacle(cells, start, target, settings):
    obstacles = _cell_centres(cells)
    tree = cKDTree(obstacles)
    pose = np.array(start)
    assume(tree.query(pose[:2])[0] >= RADIUS)
    for _ in range(15):
        command = track_particle(pose, np.array(target), tree, settings)
        arc = _arc_points(pose, command.linear_speed, command.turn_rate, settings.time_step, 32)
        assert tree.query(arc)[0].min() >= RADIUS - 1e-9
        pose = unicycle_step(pose, command.linear_speed, command.turn_rate, settings.time_step)


def _predicted_path(pose, command, dt, samples=32):
    """Points densely along the whole predicted path: the first arc, then the follow arc.

    The follow command is recovered from consecutive predicted poses (turns of at most pi a
    step, so the heading change gives the turn rate and the chord the speed).
    """
    path = [_arc_points(pose, command.linear_speed, command.turn_rate, dt, samples)]
    poses = command.predicted_poses
    if len(poses) > 1:
        turn = float(kinematics.wrap_angle(poses[1, 2] - poses[0, 2]))
        chord = np.linalg.norm(poses[1, :2] - poses[0, :2])
        speed = chord / (dt * np.sinc(turn / (2 * np.pi)))
        fractions = np.linspace(0.0, 1.0, samples * (len(poses) - 1))
        path.append(unicycle_step(poses[0], speed, turn / dt,
                                  dt * (len(poses) - 1) * fractions)[:, :2])
    return np.vstack(path)


@given(
    st.sets(st.tuples(st.integers(0, 11), st.integers(0, 11)), min_size=1, max_size=40),
    st.tuples(st.floats(0.0, 6.0), st.floats(0.0, 6.0), st.floats(-np.pi, np.pi)),
    st.tuples(st.floats(0.0, 6.0), st.floats(0.0, 6.0)),
    st.sampled_from([TrackingSettings(max_speed=2.0), TrackingSettings(max_speed=3.0), BOLD]),
)
def test_the_chosen_plan_is_clear_along_its_whole_path(cells, start, target, settings):
    # stopping is always a clear plan, so the plan chosen from a clear start never enters an
    # obstacle, checked continuously: a fast plan must not tunnel between its sampled poses
    tree = cKDTree(_cell_centres(cells))
    pose = np.array(start)
    assume(tree.query(pose[:2])[0] >= settings.obstacle_radius)
    command = track_particle(pose, np.array(target), tree, settings)
    path = _predicted_path(pose, command, settings.time_step)
    assert tree.query(path)[0].min() >= settings.obstacle_radius - 1e-6


@pytest.mark.parametrize("settings", [SETTINGS, BOLD, LOOPING, TWITCHY])
def test_robot_starting_exactly_at_the_blocking_radius_stays_out(settings):
    # a thin diagonal wall of cells (discs touching corner to corner) and a start on the edge
    # of a disc, facing into it, in eight directions round it
    wall = _cell_centres({(k, k) for k in range(12)})
    tree = cKDTree(wall)
    for angle in np.linspace(-np.pi, np.pi, 8, endpoint=False):
        offset = settings.obstacle_radius * np.array([np.cos(angle), np.sin(angle)])
        pose = np.array([*(wall[5] + offset), angle + np.pi])
        if tree.query(pose[:2])[0] < settings.obstacle_radius:
            continue  # inside the neighbouring disc: not a clear start
        for _ in range(20):
            command = track_particle(pose, np.array([0.5, 5.5]), tree, settings)
            arc = _arc_points(pose, command.linear_speed, command.turn_rate, settings.time_step)
            assert tree.query(arc)[0].min() >= settings.obstacle_radius - 1e-9
            pose = unicycle_step(pose, command.linear_speed, command.turn_rate,
                                 settings.time_step)


def test_robot_facing_a_wall_at_full_speed_stays_out():
    wall = _cell_centres({(8, row) for row in range(16)})  # a wall of cells at x = 4.25
    pose = np.array([4.25 - RADIUS - 1e-6, 4.0, 0.0])  # touching it, facing it
    for _ in range(30):
        command = track_particle(pose, np.array([7.0, 4.0]), wall)  # the goal is behind the wall
        pose = unicycle_step(pose, command.linear_speed, command.turn_rate, SETTINGS.time_step)
        assert cKDTree(wall).query(pose[:2])[0] >= RADIUS


# --- tracking ------------------------------------------------------------------------------------


def test_robot_stays_on_the_map_when_the_boundary_is_among_the_obstacles():
    # a particle pushed off the map: with the grid's boundary ring as known obstacles the robot
    # follows it only to the edge (without, it drives off the 50 m map)
    grid = OccupancyGrid()
    obstacles = np.vstack([grid.occupied_points(), grid.boundary_points()])
    pose = np.array([48.0, 25.0, 0.0])
    for _ in range(30):
        command = track_particle(pose, np.array([55.0, 25.0]), obstacles)
        pose = unicycle_step(pose, command.linear_speed, command.turn_rate, SETTINGS.time_step)
        assert 0.0 < pose[0] < 50.0 and 0.0 < pose[1] < 50.0
    assert pose[0] > 49.0  # as close to the particle as the edge allows


def test_tracker_reaches_a_point_in_free_space():
    pose = np.array([0.0, 0.0, np.pi])  # facing away from the target
    target = np.array([4.0, 3.0])
    for _ in range(60):
        command = track_particle(pose, target, np.zeros((0, 2)))
        pose = unicycle_step(pose, command.linear_speed, command.turn_rate, SETTINGS.time_step)
    assert np.linalg.norm(pose[:2] - target) < 0.3


def test_tracker_goes_round_a_wall_within_its_horizon():
    # a 2 m wall across the way (x = 3.25, y in [3, 5]); longer walls are local minima that the
    # planner's A* leaves, not the tracker
    wall = _cell_centres({(6, row) for row in range(6, 10)})
    pose = np.array([1.0, 4.0, 0.0])
    target = np.array([6.0, 4.0])
    tree = cKDTree(wall)
    for _ in range(120):
        command = track_particle(pose, target, tree)
        pose = unicycle_step(pose, command.linear_speed, command.turn_rate, SETTINGS.time_step)
        assert tree.query(pose[:2])[0] >= RADIUS
    assert np.linalg.norm(pose[:2] - target) < 0.5


def test_default_robot_keeps_up_with_the_fastest_particle():
    # the paper's particles travel at 2, 1 and 0.5 m/s, and its robots at up to 2 m/s
    dt = SETTINGS.time_step
    pose = np.array([0.0, 0.0, 0.0])
    for step in range(1, 41):
        particle = np.array([0.5 + 2.0 * dt * step, 0.0])
        command = track_particle(pose, particle, np.zeros((0, 2)))
        pose = unicycle_step(pose, command.linear_speed, command.turn_rate, dt)
    assert np.linalg.norm(pose[:2] - particle) < 1.0


def test_tracker_follows_a_predicted_trajectory():
    horizon = SETTINGS.horizon_steps
    moving = np.column_stack([np.linspace(0.25, 2.0, horizon), np.zeros(horizon)])
    command = track_particle(np.zeros(3), moving, np.zeros((0, 2)))
    assert command.predicted_poses.shape == (horizon, 3)
    assert command.linear_speed > 0 and command.turn_rate == 0.0
    with pytest.raises(TrackingError, match="target"):
        track_particle(np.zeros(3), np.zeros((3, 2)), np.zeros((0, 2)))


def test_filtered_flag_marks_a_blocked_best_command():
    # full speed ahead ends clear of the obstacle but cuts its disc on the way (0.3 m from its
    # centre at x = 0.25): the best sequence's first step is refused, and the flag says so
    obstacles = np.array([[0.25, 0.3]])
    command = track_particle(np.zeros(3), np.array([3.0, 0.0]), obstacles, BOLD)
    assert command.filtered
    assert (command.linear_speed, command.turn_rate) != (BOLD.max_speed, 0.0)
    arc = _arc_points(np.zeros(3), command.linear_speed, command.turn_rate, BOLD.time_step)
    assert np.linalg.norm(arc - obstacles, axis=1).min() >= RADIUS - 1e-12
    free = track_particle(np.zeros(3), np.array([3.0, 0.0]), np.zeros((0, 2)))
    assert not free.filtered


def test_settings_reject_a_speed_grid_without_zero_and_maximum():
    with pytest.raises(TrackingError, match="speed_samples"):
        TrackingSettings(speed_samples=1)


@given(st.floats(0.05, 0.6), st.floats(-np.pi, np.pi), st.floats(-50.0, 50.0),
       st.floats(-50.0, 50.0))
def test_robot_inside_a_disc_drives_straight_out_toward_its_target(depth, angle, x, y):
    # every arc starts at the current clearance; an arc that leaves the disc ties with it up
    # to rounding, and must not lose that tie (the robot would only ever turn in place)
    heading = np.array([np.cos(angle), np.sin(angle)])
    pose = np.array([x, y, angle])
    obstacle = pose[None, :2] - depth * heading
    command = track_particle(pose, pose[:2] + 3.0 * heading, obstacle)
    assert command.linear_speed > 0



# A robot 1.2 m from an A* waypoint, an obstacle's edge in front of it (map 106 with tau = 26.67
# s): every move now overshoots toward the obstacle, so "stand now, move later" scored best at
# every step and the robot stood for the rest of the mission.
_EDGE = np.array([[27.25, 39.75], [27.25, 40.25], [27.75, 40.25], [28.25, 40.25], [28.75, 40.25],
                  [28.75, 40.75], [25.25, 41.25]])
_NEAR_EDGE = TrackingSettings(horizon_steps=6, follow_turn_samples=3,
                              obstacle_radius=0.6535533905932738)


@pytest.mark.parametrize("tolerance", [0.25, 0.5])
def test_a_robot_near_an_obstacle_edge_reaches_its_target_instead_of_standing(tolerance):
    settings = dataclasses.replace(_NEAR_EDGE, arrival_tolerance=tolerance)
    pose, target = np.array([27.17, 41.47, -1.89]), np.array([26.25, 40.75])
    for _ in range(40):
        command = track_particle(pose, target, _EDGE, settings)
        pose = unicycle_step(pose, np.array(command.linear_speed),
                             np.array(command.turn_rate), settings.time_step)
    assert np.hypot(*(pose[:2] - target)) <= tolerance


def test_a_robot_that_would_stand_far_from_its_target_turns_in_place_to_face_it():
    pose = np.array([27.17, 41.47, -1.89])
    command = track_particle(pose, np.array([26.25, 40.75]), _EDGE,
                             dataclasses.replace(_NEAR_EDGE, speed_samples=2, turn_samples=1))
    assert command.linear_speed == 0.0 and command.turn_rate < 0.0  # the target is clockwise
