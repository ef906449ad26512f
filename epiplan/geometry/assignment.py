"""Frontier assignment: the generalized assignment problem of eq:gapProb.

For robot i and behaviour b, the frontier points F are split among the robots k of the team as
robot i believes them under b (its particles p_ik,b): every point goes to exactly one robot, every
robot receives between l and u points, and the total cost sum_k sum_z lambda_zk gamma_zk is
minimal. Robot j's share is the set F_ij,b that attracts particle p_ij,b (eq:gotofront). A robot
therefore solves one GAP per behaviour, with one column per robot.

Two solvers give the same optimum:

- :func:`solve_assignment_model` states the problem in cvxpy exactly as the paper writes it
  (boolean Gamma, cost Lambda, ``solver=cp.HIGHS``); :func:`build_assignment_model` returns the
  problem for a user to read or change (weighted capacities, other costs, more constraints).
- :func:`solve_assignment` is the per-step fast path for unit weights. With unit weights the
  problem is a transportation problem (totally unimodular), that is, a min-cost flow: every
  point is a node of supply 1, robot k a node of demand l_k, and one slack node takes the
  remaining |F| - sum_k l_k points; arcs run from every point to every robot (capacity 1, cost
  lambda_zk) and from robot k to the slack node (capacity u_k - l_k, cost 0). A flow meeting
  these supplies is exactly an assignment within the bounds, and its cost is the objective.
  It is solved by OR-Tools' min-cost flow (``SimpleMinCostFlow``, cost-scaling push-relabel):
  exact, integral by construction (integer supplies and capacities give an integral optimal
  flow), and the fastest of the exact library solvers measured. At 500 points
  (``benchmarks/bench_planning_geometry.py``) it takes about 0.35 ms at 2 robots and under
  1 ms at 5, 13-23 times faster than the LP relaxation through HiGHS and 50-300 times faster
  than the cvxpy model.

  OR-Tools needs integer costs. Each point's costs are shifted by their minimum (every
  assignment then costs the same constant less, so the optimum is unchanged) and scaled by
  ``s = C / spread`` onto the integers 0..C, where spread is the largest shifted cost and
  C = floor((2^63 - 1) / (4 (n + 1)^2)) for the n = |F| + N + 1 nodes (about 9e12 at 500
  points), which keeps the solver's internally scaled costs C (n + 1) and its node potentials
  (a few n times those) within int64.
  The assignment is optimal for the rounded costs; since each rounded cost is within 1/(2 s)
  of the real one, its real cost exceeds the optimum by at most |F| / s = |F| spread / C (about
  6e-11 spread at 500 points x 5 robots). ``total_cost`` is always summed from the real costs.

Costs default to traversal times (:func:`traversal_time_costs`): Euclidean distance over the
particle's speed. Any finite ``(|F|, N)`` matrix may be passed instead, such as grid path
lengths over speed (:func:`grid_traversal_time_costs`).

>>> points = np.array([[0.0, 0.0], [1.0, 0.0], [9.0, 0.0], [10.0, 0.0]])
>>> robots = np.array([[0.0, 1.0], [10.0, 1.0]])
>>> result = assign_frontiers(points, robots, np.array([1.0, 1.0]))
>>> result.owners.tolist()
[0, 0, 1, 1]
>>> [share.tolist() for share in result.shares]
[[0, 1], [2, 3]]
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from epiplan.errors import AssignmentError
from epiplan.extras import require
from epiplan.geometry.conventions import as_points
from epiplan.geometry.costs import (
    DEFAULT_SPEED_FLOOR,
    grid_traversal_time_costs,
    traversal_time_costs,
)

if TYPE_CHECKING:
    import cvxpy as cp

__all__ = [
    "DEFAULT_SPEED_FLOOR",
    "AssignmentError",
    "FrontierAssignment",
    "assign_frontiers",
    "build_assignment_model",
    "frontier_share_bounds",
    "grid_traversal_time_costs",
    "solve_assignment",
    "solve_assignment_model",
    "traversal_time_costs",
]

_INTEGRALITY_TOLERANCE = 1e-6
_INT64_MAX = np.iinfo(np.int64).max


@dataclass(frozen=True, eq=False)
class FrontierAssignment:
    """A solution of eq:gapProb: which robot (column) owns each frontier point.

    ``owners[z]`` is the robot of point z, ``shares[k]`` the sorted indices of robot k's points
    (the set F_ik,b of eq:gotofront), ``total_cost`` the objective value. Arrays are read-only.

    >>> result = solve_assignment(np.array([[1.0, 2.0], [3.0, 1.0]]))
    >>> result.owners.tolist(), result.total_cost
    ([0, 1], 2.0)
    """

    owners: np.ndarray
    shares: tuple[np.ndarray, ...]
    total_cost: float

    @classmethod
    def from_owners(cls, owners: np.ndarray, costs: np.ndarray) -> FrontierAssignment:
        """The assignment with these point owners, its shares and its cost under ``costs``."""
        owner_array = np.asarray(owners, dtype=np.intp).copy()
        robot_count = costs.shape[1]
        order = np.argsort(owner_array, kind="stable")
        bounds = np.searchsorted(owner_array[order], np.arange(robot_count + 1))
        shares = tuple(order[bounds[k] : bounds[k + 1]].copy() for k in range(robot_count))
        for array in (owner_array, *shares):
            array.setflags(write=False)
        total = float(costs[np.arange(owner_array.size), owner_array].sum())
        return cls(owners=owner_array, shares=shares, total_cost=total)

    @property
    def robot_count(self) -> int:
        """Number of robots (columns) the points were split among."""
        return len(self.shares)

    def counts(self) -> np.ndarray:
        """Number of points each robot received, shape ``(N,)``."""
        return np.array([share.size for share in self.shares], dtype=np.intp)


def frontier_share_bounds(point_count: int, robot_count: int) -> tuple[int, int]:
    """Default bounds (l, u) of eq:gapProb: l = floor(|F|/(2 N)), u = ceil(3 |F|/(2 N)).

    They are always feasible (N l <= |F|/2 and N u >= 3|F|/2), and with fewer points than robots
    l is 0, so a robot may receive nothing; u is clamped to |F|.

    >>> frontier_share_bounds(500, 2), frontier_share_bounds(3, 5), frontier_share_bounds(0, 2)
    ((125, 375), (0, 1), (0, 0))
    """
    if robot_count < 1:
        raise AssignmentError(f"frontier_share_bounds: need at least one robot, got {robot_count}")
    if point_count < 0:
        raise AssignmentError(f"frontier_share_bounds: negative point count {point_count}")
    lower = point_count // (2 * robot_count)
    upper = -(-3 * point_count // (2 * robot_count))
    return lower, min(upper, point_count)


def build_assignment_model(
    costs: np.ndarray,
    lower: np.ndarray | int,
    upper: np.ndarray | int,
    weights: np.ndarray | None = None,
) -> tuple[cp.Problem, cp.Variable]:
    """The cvxpy problem of eq:gapProb and its boolean variable Gamma ``(|F|, N)``.

    min sum_k sum_z lambda_zk gamma_zk  s.t.  sum_k gamma_zk = 1 for every z,
    l_k <= sum_z w_zk gamma_zk <= u_k for every k, gamma_zk in {0, 1}.
    The weights w default to 1 (the paper's capacities count points); ``lower`` and ``upper``
    may be scalars or one value per robot. Change the returned problem freely, then call
    ``problem.solve(solver="HIGHS")`` (``cp.HIGHS``).

    cvxpy (the ``planner`` extra) is imported here, on first use, so the per-step fast path
    never loads it.

    >>> problem, gamma = build_assignment_model(np.array([[1.0, 2.0], [3.0, 1.0]]), 0, 2)
    >>> float(problem.solve(solver="HIGHS")), gamma.value.round().astype(int).tolist()
    (2.0, [[1, 0], [0, 1]])
    """
    cp = require("cvxpy", "planner", "build_assignment_model")

    cost_matrix = _as_costs(costs)
    point_count, robot_count = cost_matrix.shape
    lower_bounds, upper_bounds = _as_bounds(lower, upper, robot_count)
    gamma = cp.Variable((point_count, robot_count), boolean=True, name="gamma")
    if weights is None:
        load = cp.sum(gamma, axis=0)
    else:
        weight_matrix = np.asarray(weights, dtype=float)
        if weight_matrix.shape != cost_matrix.shape:
            raise AssignmentError(
                f"build_assignment_model: weights shape {weight_matrix.shape} differs from "
                f"costs shape {cost_matrix.shape}"
            )
        load = cp.sum(cp.multiply(weight_matrix, gamma), axis=0)
    objective = cp.Minimize(cp.sum(cp.multiply(cost_matrix, gamma)))
    constraints = [
        cp.sum(gamma, axis=1) == 1,
        load <= upper_bounds,
        load >= lower_bounds,
    ]
    return cp.Problem(objective, constraints), gamma


def solve_assignment_model(
    costs: np.ndarray,
    lower: np.ndarray | int | None = None,
    upper: np.ndarray | int | None = None,
    weights: np.ndarray | None = None,
    solver: str = "HIGHS",
) -> FrontierAssignment:
    """Solve eq:gapProb as the cvxpy model of :func:`build_assignment_model` (a MILP).

    Bounds default to :func:`frontier_share_bounds`. Readable rather than fast: use
    :func:`solve_assignment` per control step.

    >>> solve_assignment_model(np.array([[1.0, 2.0], [3.0, 1.0]])).owners.tolist()
    [0, 1]
    """
    cost_matrix = _as_costs(costs)
    lower_bounds, upper_bounds = _bounds_or_defaults(cost_matrix, lower, upper)
    if cost_matrix.shape[0] == 0:
        return FrontierAssignment.from_owners(np.zeros(0, dtype=np.intp), cost_matrix)
    if weights is None:
        _check_feasible(lower_bounds, upper_bounds, cost_matrix.shape[0], "solve_assignment_model")
    problem, gamma = build_assignment_model(cost_matrix, lower_bounds, upper_bounds, weights)
    with _solver_banner_off_stdout():
        problem.solve(solver=solver)
    if problem.status != "optimal" or gamma.value is None:
        raise AssignmentError(f"solve_assignment_model: solver {solver} ended '{problem.status}'")
    owners = _owners_from_indicator(gamma.value, "solve_assignment_model")
    return FrontierAssignment.from_owners(owners, cost_matrix)


def solve_assignment(
    costs: np.ndarray,
    lower: np.ndarray | int | None = None,
    upper: np.ndarray | int | None = None,
) -> FrontierAssignment:
    """Solve eq:gapProb with unit weights exactly, as an OR-Tools min-cost flow (module docstring).

    Bounds default to :func:`frontier_share_bounds`; they may be scalars or per robot. The
    result is optimal for the costs rounded to the solver's integer grid, within
    ``|F| spread / C`` of the real optimum (module docstring); ``total_cost`` uses the real costs.
    Without OR-Tools (the ``planner`` extra) the same problem is solved, more slowly, as its
    LP relaxation by scipy's HiGHS dual simplex, whose vertex optimum is integral (the
    constraint matrix is totally unimodular) and optimal for the real costs.

    >>> costs = np.array([[1.0, 5.0], [1.0, 4.0], [1.0, 9.0]])
    >>> solve_assignment(costs, lower=1, upper=2).owners.tolist()  # robot 1 must take one
    [0, 1, 0]
    """
    cost_matrix = _as_costs(costs)
    lower_bounds, upper_bounds = _bounds_or_defaults(cost_matrix, lower, upper)
    point_count = cost_matrix.shape[0]
    # Counts are integers: l <= n is ceil(l) <= n, and n <= u is n <= floor(u) (at most |F|).
    lower_bounds = np.ceil(lower_bounds - _INTEGRALITY_TOLERANCE).astype(np.int64)
    upper_bounds = np.floor(np.minimum(upper_bounds, point_count) + _INTEGRALITY_TOLERANCE)
    upper_bounds = upper_bounds.astype(np.int64)
    _check_feasible(lower_bounds, upper_bounds, point_count, "solve_assignment")
    if point_count == 0:
        return FrontierAssignment.from_owners(np.zeros(0, dtype=np.intp), cost_matrix)
    solver = _min_cost_flow_solver()
    if solver is None:
        owners = _owners_by_linear_program(cost_matrix, lower_bounds, upper_bounds)
    else:
        owners = _owners_by_min_cost_flow(solver, cost_matrix, lower_bounds, upper_bounds)
    return FrontierAssignment.from_owners(owners, cost_matrix)


@contextmanager
def _solver_banner_off_stdout() -> Iterator[None]:
    """Send what native solvers print on the process's standard output (HiGHS prints its
    banner there, below Python) to standard error while the block runs."""
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no standard output to protect
        yield
        return
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def _min_cost_flow_solver() -> type | None:
    """OR-Tools' ``SimpleMinCostFlow`` class, or None when OR-Tools is not installed."""
    try:
        from ortools.graph.python.min_cost_flow import SimpleMinCostFlow
    except ModuleNotFoundError:
        return None
    return SimpleMinCostFlow


def _owners_by_min_cost_flow(
    solver: type, costs: np.ndarray, lower_bounds: np.ndarray, upper_bounds: np.ndarray
) -> np.ndarray:
    """The owners of an optimal assignment as OR-Tools' min-cost flow (module docstring)."""
    point_count, robot_count = costs.shape
    points = np.arange(point_count, dtype=np.int32)
    robots = np.arange(point_count, point_count + robot_count, dtype=np.int32)
    slack = point_count + robot_count
    flow = solver()
    flow.add_arcs_with_capacity_and_unit_cost(
        np.concatenate([np.repeat(points, robot_count), robots]),
        np.concatenate([np.tile(robots, point_count), np.full(robot_count, slack, np.int32)]),
        np.concatenate([np.ones(point_count * robot_count, np.int64), upper_bounds - lower_bounds]),
        np.concatenate([_integer_costs(costs).ravel(), np.zeros(robot_count, np.int64)]),
    )
    flow.set_nodes_supplies(
        np.arange(slack + 1, dtype=np.int32),
        np.concatenate([np.ones(point_count, np.int64), -lower_bounds,
                        [lower_bounds.sum() - point_count]]),
    )
    status = flow.solve()
    if status != solver.OPTIMAL:
        raise AssignmentError(
            f"solve_assignment: OR-Tools min-cost flow ended {status.name} on "
            f"{point_count} points x {robot_count} robots"
        )
    point_flows = flow.flows(np.arange(point_count * robot_count, dtype=np.int32))
    return np.argmax(point_flows.reshape(point_count, robot_count), axis=1)


def _owners_by_linear_program(
    costs: np.ndarray, lower_bounds: np.ndarray, upper_bounds: np.ndarray
) -> np.ndarray:
    """The owners of an optimal assignment as the LP relaxation, by scipy's HiGHS dual simplex.

    Variables x_zk (row-major); every point once (sum_k x_zk = 1), every robot between its
    bounds (l_k <= sum_z x_zk <= u_k), 0 <= x_zk <= 1. A simplex vertex of this totally
    unimodular system is 0/1.
    """
    from scipy import sparse
    from scipy.optimize import linprog

    point_count, robot_count = costs.shape
    once = sparse.kron(sparse.eye(point_count), np.ones((1, robot_count)), format="csr")
    load = sparse.kron(np.ones((1, point_count)), sparse.eye(robot_count), format="csr")
    result = linprog(
        costs.ravel(),
        A_ub=sparse.vstack([load, -load], format="csr"),
        b_ub=np.concatenate([upper_bounds, -lower_bounds]),
        A_eq=once,
        b_eq=np.ones(point_count),
        bounds=(0.0, 1.0),
        method="highs-ds",
    )
    if result.status != 0:
        raise AssignmentError(
            f"solve_assignment: scipy's linear program ended '{result.message}' on "
            f"{point_count} points x {robot_count} robots"
        )
    return _owners_from_indicator(result.x.reshape(point_count, robot_count), "solve_assignment")


def assign_frontiers(
    frontier_points: np.ndarray,
    particle_positions: np.ndarray,
    particle_speeds: np.ndarray | float,
    costs: np.ndarray | None = None,
    lower: np.ndarray | int | None = None,
    upper: np.ndarray | int | None = None,
) -> FrontierAssignment:
    """Split the frontier among one behaviour's particles p_ik,b (one per robot k), eq:gapProb.

    Costs are traversal times unless a ``(|F|, N)`` matrix is given (e.g. grid path lengths);
    solved by the fast path :func:`solve_assignment`.

    >>> assign_frontiers(np.zeros((0, 2)), np.zeros((2, 2)), 1.0).counts().tolist()
    [0, 0]
    """
    particles = as_points(particle_positions, "assign_frontiers: particle_positions",
                          AssignmentError)
    if costs is None:
        cost_matrix = traversal_time_costs(frontier_points, particles, particle_speeds)
    else:
        cost_matrix = _as_costs(costs)
        points = as_points(frontier_points, "assign_frontiers: frontier_points", AssignmentError)
        expected = (points.shape[0], particles.shape[0])
        if cost_matrix.shape != expected:
            raise AssignmentError(
                f"assign_frontiers: costs shape {cost_matrix.shape}, expected {expected}"
            )
    return solve_assignment(cost_matrix, lower, upper)


def _integer_costs(costs: np.ndarray) -> np.ndarray:
    """Costs shifted per point to start at 0 and scaled onto 0..C, C as in the module docstring.

    The shift changes every assignment's cost by the same constant; C keeps the solver's scaled
    costs (C (n + 1)) and node potentials (a few n times that) within int64.
    """
    shifted = costs - costs.min(axis=1, keepdims=True)
    spread = float(shifted.max(initial=0.0))
    if spread == 0.0:
        return np.zeros(costs.shape, dtype=np.int64)
    node_count = costs.shape[0] + costs.shape[1] + 1
    largest = _INT64_MAX // (4 * (node_count + 1) ** 2)
    return np.rint(shifted / spread * largest).astype(np.int64)


def _owners_from_indicator(values: np.ndarray, where: str) -> np.ndarray:
    """Round a 0/1 matrix Gamma to owners, checking it is integral with one 1 per row."""
    rounded = np.rint(values)
    if np.max(np.abs(values - rounded), initial=0.0) > _INTEGRALITY_TOLERANCE:
        raise AssignmentError(f"{where}: solver returned a fractional assignment")
    if np.any(rounded.sum(axis=1) != 1) or np.any((rounded != 0) & (rounded != 1)):
        raise AssignmentError(f"{where}: solver returned a point not assigned exactly once")
    return np.argmax(rounded, axis=1).astype(np.intp)


def _as_costs(costs: np.ndarray) -> np.ndarray:
    array = np.asarray(costs, dtype=float)
    if array.ndim != 2 or array.shape[1] < 1:
        raise AssignmentError(f"costs: expected a (|F|, N) array with N >= 1, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise AssignmentError("costs: every entry must be finite")
    return array


def _as_bounds(
    lower: np.ndarray | int, upper: np.ndarray | int, robot_count: int
) -> tuple[np.ndarray, np.ndarray]:
    try:
        lower_bounds = np.broadcast_to(np.asarray(lower, dtype=float), (robot_count,))
        upper_bounds = np.broadcast_to(np.asarray(upper, dtype=float), (robot_count,))
    except ValueError:
        raise AssignmentError(
            f"bounds: expected one value or {robot_count} for l and for u, got l={lower}, u={upper}"
        ) from None
    if not np.isfinite(lower_bounds).all() or np.isnan(upper_bounds).any():
        raise AssignmentError(f"bounds: l must be finite and u a number, got l={lower}, u={upper}")
    if np.any(lower_bounds < 0) or np.any(lower_bounds > upper_bounds):
        raise AssignmentError(f"bounds: need 0 <= l <= u, got l={lower}, u={upper}")
    return lower_bounds, upper_bounds


def _bounds_or_defaults(
    costs: np.ndarray, lower: np.ndarray | int | None, upper: np.ndarray | int | None
) -> tuple[np.ndarray, np.ndarray]:
    default_lower, default_upper = frontier_share_bounds(*costs.shape)
    return _as_bounds(
        default_lower if lower is None else lower,
        default_upper if upper is None else upper,
        costs.shape[1],
    )


def _check_feasible(lower: np.ndarray, upper: np.ndarray, point_count: int, where: str) -> None:
    if lower.sum() > point_count or upper.sum() < point_count:
        raise AssignmentError(
            f"{where}: no split of {point_count} points meets the bounds "
            f"(sum of l = {lower.sum()}, sum of u = {upper.sum()})"
        )
