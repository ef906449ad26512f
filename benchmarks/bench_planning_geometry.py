"""Per-step timings of the planning geometry: frontier GAP, potential field, tracking controller.

At the paper's scale (50 m x 50 m map, 0.5 m cells, 2 robots x 3 behaviours) and at 5 robots:

- GAP (eq:gapProb) with 500 frontier points, as the cvxpy model (MILP, HiGHS), as its LP
  relaxation through scipy's HiGHS (sparse matrices: the other exact alternative, for
  comparison) and by the fast path (OR-Tools min-cost flow), on three kinds of instance:
  "spread" (robots apart, the frontier around them: the usual case), "uniform" (uniform random
  costs), "skewed" (every point nearest to one robot, so the capacities force the most
  re-assignment);
- one robot's whole step of GAPs and forces: N_b = 3 GAPs (traversal-time costs included) and
  the four forces plus propagation for its N_a x 3 particles, with 1500 known obstacle cells,
  summed as the planner sums them (each term a unit direction, the betas of ``TeamConfig``
  and its rendezvous schedule). Since ``geometry.fields`` became that one force sum (its old
  settings class and keyword-style ``total_force`` are gone), this is the same work (the
  straight F1, F2 and F3 terms, the weighted sum, propagation) plus the normalisation of each
  term, with F3 over the planner's 0.6 m obstacle influence radius (the old default was 1.5 m;
  every particle is still measured against every obstacle cell) and t_r = 12 s now before tau
  (repulsion; the old tau of 5 s made it attraction, at the same cost). The planner's default
  geodesic pulls (grid distance fields) are not part of this figure;
- one receding-horizon controller solve (825 sequences of 8 steps, safety filter included),
  with the cKDTree of the known obstacles built inside the call and passed in prebuilt.

Run: ``python benchmarks/bench_planning_geometry.py [--repeats N]``. Figures are medians over the
repeats, in milliseconds. Targets: fast path < 2 ms (500 x 2) and < 5 ms (500 x 5); GAPs and
forces of one robot < 20 ms (2 robots); one controller solve < 10 ms.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

import numpy as np
import scipy.sparse as sparse
from scipy.optimize import linprog
from scipy.spatial import cKDTree
from timing import median_milliseconds

from epiplan.config import TeamConfig
from epiplan.geometry.assignment import (
    frontier_share_bounds,
    solve_assignment,
    solve_assignment_model,
    traversal_time_costs,
)
from epiplan.geometry.fields import (
    cooperative_force,
    force_weights,
    frontier_attraction,
    obstacle_repulsion,
    propagate_particles,
    task_attraction,
    total_force,
    unit_directions,
)
from epiplan.geometry.tracking import TrackingSettings, track_particle
from epiplan.planner.particles import rendezvous_weights

BEHAVIOURS = 3
FRONTIER_POINTS = 500
OBSTACLE_CELLS = 1500
RESOLUTION = 0.5




def cell_centres(points: np.ndarray) -> np.ndarray:
    """The centres of the 0.5 m cells holding the points."""
    return (np.floor(points / RESOLUTION) + 0.5) * RESOLUTION


def frontier_ring(rng: np.random.Generator, count: int) -> np.ndarray:
    """Frontier cell centres on the rim of an explored blob around the map centre."""
    angles = rng.uniform(0, 2 * np.pi, count)
    radii = rng.uniform(12.0, 22.0, count)
    return cell_centres(np.column_stack([25 + radii * np.cos(angles), 25 + radii * np.sin(angles)]))


def gap_instance(kind: str, robot_count: int, rng: np.random.Generator) -> np.ndarray:
    """A (500, N) traversal-time cost matrix of the given kind."""
    if kind == "uniform":
        return rng.uniform(0.0, 50.0, (FRONTIER_POINTS, robot_count))
    points = frontier_ring(rng, FRONTIER_POINTS)
    if kind == "spread":
        robots = rng.uniform(15.0, 35.0, (robot_count, 2))
    else:  # skewed: robot 0 at the centre, the others far outside the map
        robots = np.column_stack([np.r_[25.0, np.full(robot_count - 1, 90.0)],
                                  np.linspace(0.0, 50.0, robot_count)])
    return traversal_time_costs(points, robots, rng.uniform(0.8, 1.2, robot_count))


def solve_relaxation(costs: np.ndarray) -> float:
    """The LP relaxation of eq:gapProb with default bounds, by scipy's HiGHS; its optimum."""
    point_count, robot_count = costs.shape
    lower, upper = frontier_share_bounds(point_count, robot_count)
    columns = np.arange(point_count * robot_count)
    ones = np.ones(columns.size)
    once = sparse.csr_array((ones, (np.repeat(np.arange(point_count), robot_count), columns)),
                            shape=(point_count, columns.size))
    load = sparse.csr_array((ones, (np.tile(np.arange(robot_count), point_count), columns)),
                            shape=(robot_count, columns.size))
    result = linprog(costs.ravel(), A_ub=sparse.vstack([load, -load]),
                     b_ub=np.r_[np.full(robot_count, upper), np.full(robot_count, -lower)],
                     A_eq=once, b_eq=np.ones(point_count), bounds=(0, 1), method="highs")
    return result.fun


def known_obstacles(rng: np.random.Generator) -> np.ndarray:
    """About 1500 occupied cell centres: the outlines of random rectangles."""
    cells = []
    while sum(len(block) for block in cells) < OBSTACLE_CELLS:
        corner = rng.uniform(2.0, 44.0, 2)
        width, height = rng.uniform(2.0, 6.0, 2)
        xs = np.arange(corner[0], corner[0] + width, RESOLUTION)
        ys = np.arange(corner[1], corner[1] + height, RESOLUTION)
        outline = np.vstack([
            np.column_stack([xs, np.full_like(xs, ys[0])]),
            np.column_stack([xs, np.full_like(xs, ys[-1])]),
            np.column_stack([np.full_like(ys, xs[0]), ys]),
            np.column_stack([np.full_like(ys, xs[-1]), ys]),
        ])
        cells.append(cell_centres(outline))
    return np.unique(np.vstack(cells), axis=0)[:OBSTACLE_CELLS]


def robot_step(robot_count: int, rng: np.random.Generator) -> Callable[[], object]:
    """One robot's GAPs (one per behaviour) and forces on its N_a x N_b particles."""
    frontier = frontier_ring(rng, FRONTIER_POINTS)
    obstacles = known_obstacles(rng)
    particles = rng.uniform(15.0, 35.0, (BEHAVIOURS, robot_count, 2))
    speeds = np.array([1.0, 0.5, 0.0])[:, None] * np.ones(robot_count)  # nominal, slow, stop
    common_beliefs = particles[0]
    config = TeamConfig()
    no_task = np.zeros(BEHAVIOURS * robot_count, dtype=bool)

    def step() -> np.ndarray:
        owners = []
        for behaviour in range(BEHAVIOURS):
            costs = traversal_time_costs(frontier, particles[behaviour], speeds[behaviour])
            owners.append(solve_assignment(costs).owners + behaviour * robot_count)
        stacked = particles.reshape(-1, 2)
        terms = (
            frontier_attraction(stacked, np.tile(frontier, (BEHAVIOURS, 1)),
                                np.concatenate(owners)),
            cooperative_force(stacked, common_beliefs, 1.0),
            obstacle_repulsion(stacked, obstacles, config.obstacle_influence_radius),
            task_attraction(stacked, stacked, no_task),
        )
        frontier_weight, teammate_weight = rendezvous_weights(12.0, config)
        weights = force_weights(no_task, frontier_weight, teammate_weight,
                                config.obstacle_weight, config.task_weight)
        total = total_force([unit_directions(term) for term in terms], weights)
        return propagate_particles(stacked, total, speeds.reshape(-1), config.time_step)

    return step


def main() -> None:
    """Print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=50)
    args = parser.parse_args()
    repeats = args.repeats
    rng = np.random.default_rng(0)

    print(f"GAP, {FRONTIER_POINTS} frontier points (median ms over {repeats} repeats; "
          f"cvxpy over {max(repeats // 10, 3)})")
    print(f"{'robots':>6} {'instance':>8} {'cvxpy model':>12} {'LP relaxation':>14} "
          f"{'fast path':>10} {'model/fast':>11} {'LP/fast':>8}")
    for robot_count in (2, 5):
        for kind in ("spread", "uniform", "skewed"):
            costs = gap_instance(kind, robot_count, rng)
            model = median_milliseconds(lambda c=costs: solve_assignment_model(c),
                                        max(repeats // 10, 3))
            relaxation = median_milliseconds(lambda c=costs: solve_relaxation(c), repeats)
            fast = median_milliseconds(lambda c=costs: solve_assignment(c), repeats)
            print(f"{robot_count:>6} {kind:>8} {model:>12.2f} {relaxation:>14.2f} "
                  f"{fast:>10.3f} {model / fast:>10.0f}x {relaxation / fast:>7.1f}x")

    print(f"\nOne robot's step: {BEHAVIOURS} GAPs + forces + propagation "
          f"({OBSTACLE_CELLS} obstacle cells)")
    for robot_count in (2, 5):
        step = robot_step(robot_count, rng)
        print(f"  {robot_count} robots x {BEHAVIOURS} behaviours: "
              f"{median_milliseconds(step, repeats):.2f} ms")

    obstacles = known_obstacles(rng)
    tree = cKDTree(obstacles)
    distances, _ = tree.query(rng.uniform(0, 50, (2000, 2)))
    starts = rng.uniform(0, 50, (2000, 2))[distances > 0.8][:repeats]
    settings = TrackingSettings()
    poses = [np.r_[start, rng.uniform(-np.pi, np.pi)] for start in starts]
    targets = [start + rng.uniform(-2.0, 2.0, 2) for start in starts]
    cycle = iter(range(10**9))

    def solve_with(obstacle_input) -> object:
        index = next(cycle) % len(poses)
        return track_particle(poses[index], targets[index], obstacle_input, settings)

    print("\nOne controller solve (825 sequences x 8 steps, safety filter):")
    print(f"  obstacle tree built in the call: "
          f"{median_milliseconds(lambda: solve_with(obstacles), repeats):.2f} ms")
    print(f"  obstacle tree passed prebuilt:   "
          f"{median_milliseconds(lambda: solve_with(tree), repeats):.2f} ms")


if __name__ == "__main__":
    main()
