"""A mission scenario as an IR-SIM world: the YAML IR-SIM reads, and what IR-SIM then holds.

:func:`irsim_world` translates a scenario and a team configuration into IR-SIM's world
description (the mapping its YAML files hold): every circle and polygon becomes a static IR-SIM
obstacle, the map's outer edge four thin wall polygons just outside it, and each robot a
differential-drive robot (``diff`` kinematics) with a circle of the configuration's robot
radius and a ``lidar2d`` sensor matched to the configuration's lidar: the same range and
number of beams, evenly spread all around, without noise (the builtin lidar has none).
Robots are ``unobstructed`` for one another's lidar, as in the builtin simulator, where robots
do not see one another; IR-SIM still reports a robot running into an obstacle or a wall.

:func:`reachable_target` computes the cells a mission must see from the obstacles IR-SIM built
(shapely distances to its geometries), not from the builtin simulator's world.

>>> from epiplan.config import TeamConfig
>>> from epiplan.sim.scenarios import mission_scenario
>>> world = irsim_world(mission_scenario(3, robots=2), TeamConfig())
>>> world["world"]["step_time"], len(world["robot"]), world["robot"][0]["sensors"][0]["number"]
(0.25, 2, 360)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import ndimage

from epiplan.config import TeamConfig
from epiplan.geometry.grid import cell_centers, grid_shape
from epiplan.sim.scenarios import MissionScenario

__all__ = ["WALL_THICKNESS", "irsim_world", "reachable_target"]

WALL_THICKNESS = 0.5
"""How thick the four wall polygons around the map are (metres, outside the map)."""


def irsim_world(scenario: MissionScenario, config: TeamConfig) -> dict[str, Any]:
    """IR-SIM's world description of ``scenario`` under ``config`` (module docstring): plain
    lists and numbers, ready for ``yaml.safe_dump``."""
    world = scenario.world
    beams = config.lidar_beams
    lidar = {"name": "lidar2d", "range_min": 0.0, "range_max": float(config.lidar_range),
             "number": beams, "noise": False,
             # IR-SIM spreads the beams from -range/2 to +range/2 inclusive: this range puts
             # them 2 pi / beams apart, all around, as the builtin lidar does
             "angle_range": 2 * math.pi * (beams - 1) / beams if beams > 1 else 0.0}
    robots = [{
        "name": f"robot_{i + 1}",
        "kinematics": {"name": "diff"},
        "shape": {"name": "circle", "radius": float(config.robot_radius)},
        "state": [float(v) for v in pose],
        "vel_max": [float(config.max_speed), float(config.max_turn_rate)],
        "vel_min": [0.0, -float(config.max_turn_rate)],
        # the planners' unicycle model reaches a commanded speed within the step
        "acce": [math.inf, math.inf],
        "unobstructed": True,
        "sensors": [dict(lidar)],
    } for i, pose in enumerate(scenario.starts)]
    obstacles = [{"shape": {"name": "circle", "radius": float(r)},
                  "state": [float(x), float(y), 0.0]} for x, y, r in world.circles]
    obstacles += [_polygon(vertices) for vertices in world.polygons]
    obstacles += [_polygon(wall) for wall in _walls(world.width, world.height)]
    return {
        "world": {"height": float(world.height), "width": float(world.width),
                  "step_time": float(config.time_step), "sample_time": float(config.time_step),
                  "collision_mode": "stop"},
        "robot": robots,
        "obstacle": obstacles,
    }


def reachable_target(obstacle_geometries: list[Any], scenario: MissionScenario,
                     config: TeamConfig) -> np.ndarray:
    """The cells to cover, from IR-SIM's own obstacles: centre at least a robot radius from
    every obstacle geometry (walls included), in the 4-connected component of a start cell."""
    import shapely

    world = scenario.world
    shape = grid_shape(world.width, world.height, config.map_resolution)
    centres = cell_centers(np.ones(shape, dtype=bool), config.map_resolution)
    solid = shapely.union_all(obstacle_geometries)
    clearance = shapely.distance(solid, shapely.points(centres))
    labels, _ = ndimage.label((clearance >= config.robot_radius).reshape(shape))
    start_cells = np.floor(scenario.starts[:, 1::-1] / config.map_resolution).astype(int)
    start_cells = np.clip(start_cells, 0, np.array(shape) - 1)
    starts = {int(labels[r, c]) for r, c in start_cells} - {0}
    return np.isin(labels, list(starts))


def _polygon(vertices: Any) -> dict[str, Any]:
    return {"shape": {"name": "polygon",
                      "vertices": [[float(x), float(y)] for x, y in np.asarray(vertices)]},
            "state": [0.0, 0.0, 0.0]}


def _walls(width: float, height: float) -> list[np.ndarray]:
    """Four rectangles around ``[0, width] x [0, height]``, touching it from outside."""
    t = WALL_THICKNESS
    boxes = [(-t, -t, width + t, 0.0), (-t, height, width + t, height + t),
             (-t, 0.0, 0.0, height), (width, 0.0, width + t, height)]
    return [np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]) for x0, y0, x1, y1 in boxes]
