"""The shared array conventions: malformed points, poses and speeds are refused everywhere with
the module's own error, never reshaped into something else or passed on as NaN."""


import numpy as np
import pytest

from epiplan import tasks
from epiplan.errors import EpiplanError
from epiplan.geometry import (
    assignment,
    astar,
    communication,
    fields,
    grid,
    occupancy,
    raycast,
    tracking,
)
from epiplan.geometry.conventions import as_points, as_pose, as_speeds
from epiplan.sim import lidar, world

POSES = np.array([[1.0, 1.0, 0.0], [4.0, 1.0, 0.0]])  # two poses: six numbers, not three points
NAN_POINT = np.array([[1.0, np.nan]])
FREE = np.ones((10, 10), dtype=bool)
WORLD = world.World(5.0, 5.0)




def test_points_poses_and_speeds_by_hand():
    assert as_points(np.array([[1, 2], [3, 4]]), "here").dtype == float
    assert as_points([], "here").shape == (0, 2)
    assert as_points(np.zeros((0, 2)), "here").shape == (0, 2)
    for bad in (np.zeros((0, 3)), np.zeros((5, 0)), np.zeros(3), np.zeros((2, 2, 2))):
        with pytest.raises(EpiplanError, match="here: expected"):
            as_points(bad, "here")
    with pytest.raises(EpiplanError, match="finite"):
        as_points(NAN_POINT, "here")
    with pytest.raises(EpiplanError, match="pose"):
        as_pose([0.0, np.inf, 0.0], "here")
    assert as_speeds([1.0, 2.0], 2, "here").tolist() == [1.0, 2.0]
    for bad in ([1.0, 2.0, 3.0], [-1.0], [np.nan]):
        with pytest.raises(EpiplanError, match="here"):
            as_speeds(bad, 2, "here")


# each call receives poses where points belong, or a NaN coordinate: every one must refuse
MALFORMED = {
    "points_to_cells poses": (grid.GridError, lambda: grid.points_to_cells(POSES)),
    "points_to_cells nan": (grid.GridError, lambda: grid.points_to_cells(NAN_POINT)),
    "cell_centers poses": (grid.GridError, lambda: grid.cell_centers(POSES.astype(int))),
    "fractional cells": (
        grid.GridError,
        lambda: occupancy.apply_observations(np.zeros((2, 2)), [[0.7, 0.2]], np.zeros((0, 2))),
    ),
    "task targets without flags": (
        fields.FieldError,
        lambda: fields.task_attraction(np.zeros((1, 2)), np.ones((1, 2)), np.zeros(0, bool)),
    ),
    "total force of three forces": (
        fields.FieldError,
        lambda: fields.total_force([np.zeros((1, 2))] * 3, np.ones((1, 4))),
    ),
    "traverse_segments nan": (
        grid.GridError, lambda: raycast.traverse_segments([0.0, 0.0], NAN_POINT)
    ),
    "scan nan origin": (
        grid.GridError,
        lambda: occupancy.OccupancyGrid(2.0, 2.0).integrate_scan([np.nan, 0.0], [[1, 1]], [True]),
    ),
    "scan infinite end": (
        grid.GridError,
        lambda: occupancy.OccupancyGrid(2.0, 2.0).integrate_scan([0, 0], [[np.inf, 1]], [True]),
    ),
    "line of sight poses": (
        grid.GridError,
        lambda: raycast.line_of_sight_on_grid(POSES, POSES, FREE),
    ),
    "communication poses": (
        communication.CommunicationError, lambda: communication.communication_graph(POSES)
    ),
    "communication nan": (
        communication.CommunicationError,
        lambda: communication.communication_graph(np.vstack([[0.0, 0.0], NAN_POINT])),
    ),
    "astar nan start": (grid.GridError, lambda: astar.astar_path(FREE, (np.nan, 0.0), (1, 1))),
    "astar pose start": (grid.GridError, lambda: astar.astar_path(FREE, (0, 0, 0), (1, 1))),
    "distance field poses": (grid.GridError, lambda: astar.distance_field(FREE, POSES)),
    "sample field poses": (
        grid.GridError, lambda: astar.sample_field(np.zeros((10, 10)), POSES)
    ),
    "waypoint poses": (grid.GridError, lambda: astar.next_waypoint(POSES, np.zeros(2))),
    "path completed nan": (
        grid.GridError, lambda: astar.path_completed(np.zeros((2, 2)), np.array([np.nan, 0]))
    ),
    "stagnation nan": (
        grid.GridError, lambda: astar.StagnationDetector().update(np.array([np.nan, 0.0]))
    ),
    "speeds of the wrong length": (
        assignment.AssignmentError,
        lambda: assignment.traversal_time_costs(np.ones((3, 2)), np.zeros((2, 2)), [1.0, 2, 3]),
    ),
    "fractional owners": (
        fields.FieldError,
        lambda: fields.frontier_attraction(np.zeros((2, 2)), np.ones((2, 2)), np.array([0.7, 1])),
    ),
    "infinite propagation step": (
        fields.FieldError,
        lambda: fields.propagate_particles(np.zeros((1, 2)), np.ones((1, 2)), 1.0, np.inf),
    ),
    "propagation speeds of the wrong length": (
        fields.FieldError,
        lambda: fields.propagate_particles(np.zeros((2, 2)), np.ones((2, 2)), [1.0, 2, 3], 1.0),
    ),
    "tracking obstacles as poses": (
        tracking.TrackingError, lambda: tracking.track_particle(np.zeros(3), np.ones(2), POSES)
    ),
    "task bids, speeds of the wrong length": (
        tasks.TaskError,
        lambda: tasks.traversal_times((tasks.Task(0, (1, 1)),), np.zeros((2, 2)), [1.0, 2, 3]),
    ),
    "world query poses": (world.WorldError, lambda: WORLD.in_obstacle(POSES)),
    "world clearance nan": (world.WorldError, lambda: WORLD.clearance(NAN_POINT)),
    "world collides poses": (world.WorldError, lambda: WORLD.collides(POSES)),
    "world line of sight poses": (world.WorldError, lambda: WORLD.line_of_sight(POSES, POSES)),
    "lidar nan pose": (world.WorldError, lambda: lidar.simulate_lidar(WORLD, [np.nan, 1.0, 0.0])),
    "lidar point for a pose": (world.WorldError, lambda: lidar.simulate_lidar(WORLD, [1.0, 1.0])),
    "world nan polygon": (
        world.WorldError, lambda: world.World(5.0, 5.0, (np.array([[0, 0], [1, np.nan], [1, 1]]),))
    ),
    "world self-crossing polygon": (
        world.WorldError,
        lambda: world.World(5.0, 5.0, (np.array([[0, 0], [2, 2], [2, 0], [0, 2]]),)),
    ),
    "world nan circle": (world.WorldError, lambda: world.World(5.0, 5.0, (), [[1.0, 1.0, np.nan]])),
}


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_arrays_raise_the_module_error(name):
    error, call = MALFORMED[name]
    with pytest.raises(error):
        call()
