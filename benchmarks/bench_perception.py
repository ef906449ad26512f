"""Per-step perception and path-planning timings at the paper's scale.

A 50 m x 50 m random map (seed 0), 0.5 m cells (100 x 100), 2 and 5 robots with 5 m lidars of
360 beams. The map is first partly explored (every robot scans while driving a spiral for 80
steps), so the frontier and the known obstacles are realistic. Per control step it times:

- lidar + grid update: one scan per robot, ray cast and integrated into that robot's grid;
- frontier detection: classify the grid and find the frontier cells (one robot's grid), and
  the same followed by clustering;
- A*: across the explored map, on the traversable mask of one robot's grid (unknown cells
  traversable, 0.5 m clearance), corner to corner on the ground-truth map, and through a
  serpentine maze where it must expand most of the grid;
- distance field: Dijkstra from the N_a x 3 particles of one robot (2 robots x 3 behaviours, as
  in the paper) to every cell;
- communication graph with line of sight through the known obstacles.

Run: ``python benchmarks/bench_perception.py [--repeats N]``. Figures are medians over the
repeats, in milliseconds.
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import median_milliseconds

from epiplan.geometry.astar import astar_path, distance_field, traversable_mask
from epiplan.geometry.communication import communication_graph, grid_line_of_sight
from epiplan.geometry.frontiers import cluster_frontiers, frontier_mask
from epiplan.geometry.kinematics import unicycle_step
from epiplan.geometry.occupancy import OccupancyGrid
from epiplan.sim.lidar import LidarSettings, simulate_lidar
from epiplan.sim.scenarios import random_scenario

BEHAVIOURS = 3




def explored_team(robot_count: int, steps: int = 80):
    """A scenario whose robots have scanned while driving outward spirals."""
    scenario = random_scenario(0, robot_count)
    world = scenario.world
    grids = [OccupancyGrid(world.width, world.height) for _ in range(robot_count)]
    poses = scenario.starts.copy()
    poses[:, 2] = np.linspace(0, 2 * np.pi, robot_count, endpoint=False)
    lidar = LidarSettings()
    for step in range(steps):
        for robot in range(robot_count):
            scan = simulate_lidar(world, poses[robot], lidar)
            grids[robot].integrate_scan(scan.origin, scan.endpoints, scan.hits)
        rate = 0.6 / (1.0 + 0.05 * step)
        moved = unicycle_step(poses, 2.0, rate, 0.5)
        stuck = world.collides(moved[:, :2], 0.3)
        turned = poses.copy()
        turned[:, 2] += 1.5
        poses = np.where(stuck[:, None], turned, moved)
    return scenario, grids, poses


def run(robot_count: int, repeats: int) -> dict[str, float]:
    """Timings (ms) for one team size."""
    scenario, grids, poses = explored_team(robot_count)
    world, grid = scenario.world, grids[0]
    lidar = LidarSettings()

    def sense_all() -> None:
        for robot in range(robot_count):
            scan = simulate_lidar(world, poses[robot], lidar)
            grids[robot].integrate_scan(scan.origin, scan.endpoints, scan.hits)

    def frontiers() -> np.ndarray:
        return grid.frontier_points()

    def frontiers_clustered() -> object:
        return cluster_frontiers(frontier_mask(grid.states()), grid.resolution)

    states = grid.states()
    traversable = traversable_mask(grid.occupied_mask(), grid.unknown_mask())
    frontier = grid.frontier_points()
    far_goal = frontier[np.argmax(np.linalg.norm(frontier - poses[0, :2], axis=1))]
    truth = traversable_mask(world.occupied_cells(grid.resolution))
    spread = np.random.default_rng(1).normal(0.0, 3.0, (robot_count * BEHAVIOURS, 2))
    particles = np.clip(poses[:, :2][np.repeat(np.arange(robot_count), BEHAVIOURS)] + spread, 0, 50)
    sight = grid_line_of_sight(grid.occupied_mask(), grid.resolution)
    maze = np.ones((100, 100), dtype=bool)  # a serpentine: A* must expand most of the grid
    maze[5:95:10, :95] = False
    maze[10:95:10, 5:] = False
    path = astar_path(traversable, poses[0, :2], far_goal)
    corner = astar_path(truth, (0.3, 0.3), (49.7, 49.7))
    print(
        f"  {robot_count} robots: {len(frontier)} frontier cells, "
        f"{int((states == 1).sum())} occupied, {int((states == 2).sum())} unknown; "
        f"A* path {path.length:.1f} m across the known map, {corner.length:.1f} m corner to corner"
    )
    sensing = median_milliseconds(sense_all, repeats)
    return {
        "lidar + grid update, all robots": sensing,
        "lidar + grid update, per robot": sensing / robot_count,
        "frontier detection": median_milliseconds(frontiers, repeats),
        "frontier detection + clustering": median_milliseconds(frontiers_clustered, repeats),
        "traversable mask (inflation)": median_milliseconds(
            lambda: traversable_mask(grid.occupied_mask(), grid.unknown_mask()), repeats
        ),
        "A*, known map, robot to far frontier": median_milliseconds(
            lambda: astar_path(traversable, poses[0, :2], far_goal), repeats
        ),
        "A*, true map, corner to corner": median_milliseconds(
            lambda: astar_path(truth, (0.3, 0.3), (49.7, 49.7)), repeats
        ),
        "A*, serpentine maze (worst case)": median_milliseconds(
            lambda: astar_path(maze, (0.3, 0.3), (49.7, 49.7)), repeats
        ),
        "distance field, 1 source": median_milliseconds(
            lambda: distance_field(traversable, particles[:1]), repeats
        ),
        "distance field, N_a x 3 sources": median_milliseconds(
            lambda: distance_field(traversable, particles), repeats
        ),
        "communication graph + line of sight": median_milliseconds(
            lambda: communication_graph(poses[:, :2], 10.0, sight), repeats
        ),
    }


def main() -> None:
    """Print the table for 2 and 5 robots."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    arguments = parser.parse_args()
    print(f"perception per step, 50 m x 50 m, 0.5 m cells, medians of {arguments.repeats} (ms)")
    results = {count: run(count, arguments.repeats) for count in (2, 5)}
    names = list(results[2])
    width = max(map(len, names))
    print(f"  {'':{width}}  {'2 robots':>9}  {'5 robots':>9}")
    for name in names:
        print(f"  {name:{width}}  {results[2][name]:9.3f}  {results[5][name]:9.3f}")


if __name__ == "__main__":
    main()
