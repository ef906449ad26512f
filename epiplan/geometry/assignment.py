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
  problem is a transportation problem (totally unimodular: its LP relaxation has integral
  optimal vertices), that is, a min-cost flow with unit supplies, solved exactly and without a
  solver. Two robots are solved in closed form: robot 0 takes the n points with the smallest
  cost difference lambda_z0 - lambda_z1, for the best feasible n (a sort and a prefix sum).
  More robots are solved by negative-cycle canceling on the condensed residual network of
  N + 1 nodes (robots and a slack node), from a greedy feasible start; the start is usually
  optimal already, and each canceled cycle moves as many points as keep improving. Measured at
  500 points (``benchmarks/bench_planning_geometry.py``) this is 10-40 times faster than the
  LP relaxation through HiGHS (even warm-started from a dual-feasible basis), whose simplex
  needs about one pivot per point, and it returns integral assignments by construction; the
  result is still checked against the bounds.

Costs default to traversal times (:func:`traversal_time_costs`): Euclidean distance over the
particle's speed. Any finite ``(|F|, N)`` matrix may be passed instead, such as grid path lengths.

>>> points = np.array([[0.0, 0.0], [1.0, 0.0], [9.0, 0.0], [10.0, 0.0]])
>>> robots = np.array([[0.0, 1.0], [10.0, 1.0]])
>>> result = assign_frontiers(points, robots, np.array([1.0, 1.0]))
>>> result.owners.tolist()
[0, 0, 1, 1]
>>> [share.tolist() for share in result.shares]
[[0, 1], [2, 3]]
"""

from __future__ import annotations

from dataclasses import dataclass

import cvxpy as cp
import numpy as np

from epiplan.errors import EpiplanError

__all__ = [
    "AssignmentError",
    "FrontierAssignment",
    "assign_frontiers",
    "build_assignment_model",
    "frontier_share_bounds",
    "solve_assignment",
    "solve_assignment_model",
    "traversal_time_costs",
]

DEFAULT_SPEED_FLOOR = 1e-3
"""Speed (m/s) below which a particle counts as this slow when costs are traversal times."""

_INTEGRALITY_TOLERANCE = 1e-6
_CYCLE_TOLERANCE = 1e-12  # relative to the largest |cost|: cycles lighter than this are zero
_MAX_RELAXATION_ROUNDS = 20  # per node; a negative cycle shows up long before


class AssignmentError(EpiplanError):
    """Bad input to the frontier assignment: shapes, bounds, costs, or a solver failure."""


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


def traversal_time_costs(
    points: np.ndarray,
    positions: np.ndarray,
    speeds: np.ndarray | float,
    speed_floor: float = DEFAULT_SPEED_FLOOR,
) -> np.ndarray:
    """Cost matrix Lambda ``(|F|, N)``: Euclidean distance from each particle over its speed.

    ``lambda_zk = ||s_z - p_k|| / max(v_k, speed_floor)``; the floor keeps a stopped particle's
    costs finite (large), so the problem stays solvable when a behaviour is "stop".

    >>> traversal_time_costs(np.array([[3.0, 4.0]]), np.array([[0.0, 0.0], [3.0, 0.0]]), [1.0, 2.0])
    array([[5., 2.]])
    """
    frontier = _as_points(points, "points")
    particles = _as_points(positions, "positions")
    speed_array = np.broadcast_to(np.asarray(speeds, dtype=float), (particles.shape[0],))
    if np.any(~np.isfinite(speed_array)) or np.any(speed_array < 0):
        raise AssignmentError(f"traversal_time_costs: speeds must be finite and >= 0, got {speeds}")
    if not speed_floor > 0:
        raise AssignmentError(f"traversal_time_costs: speed_floor must be > 0, got {speed_floor}")
    offsets = frontier[:, None, :] - particles[None, :, :]
    return np.hypot(offsets[..., 0], offsets[..., 1]) / np.maximum(speed_array, speed_floor)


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
    ``problem.solve(solver=cp.HIGHS)``.

    >>> problem, gamma = build_assignment_model(np.array([[1.0, 2.0], [3.0, 1.0]]), 0, 2)
    >>> float(problem.solve(solver=cp.HIGHS)), gamma.value.round().astype(int).tolist()
    (2.0, [[1, 0], [0, 1]])
    """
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
    solver: str = cp.HIGHS,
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
    problem.solve(solver=solver)
    if problem.status != cp.OPTIMAL or gamma.value is None:
        raise AssignmentError(f"solve_assignment_model: solver {solver} ended '{problem.status}'")
    owners = _owners_from_indicator(gamma.value, "solve_assignment_model")
    return FrontierAssignment.from_owners(owners, cost_matrix)


def solve_assignment(
    costs: np.ndarray,
    lower: np.ndarray | int | None = None,
    upper: np.ndarray | int | None = None,
) -> FrontierAssignment:
    """Solve eq:gapProb with unit weights exactly and fast (the module docstring says how).

    Bounds default to :func:`frontier_share_bounds`; they may be scalars or per robot.

    >>> costs = np.array([[1.0, 5.0], [1.0, 4.0], [1.0, 9.0]])
    >>> solve_assignment(costs, lower=1, upper=2).owners.tolist()  # robot 1 must take one
    [0, 1, 0]
    """
    cost_matrix = _as_costs(costs)
    lower_bounds, upper_bounds = _bounds_or_defaults(cost_matrix, lower, upper)
    # Counts are integers: l <= n is ceil(l) <= n, and n <= u is n <= floor(u).
    lower_bounds = np.ceil(lower_bounds - _INTEGRALITY_TOLERANCE).astype(np.intp)
    upper_bounds = np.floor(upper_bounds + _INTEGRALITY_TOLERANCE).astype(np.intp)
    point_count, robot_count = cost_matrix.shape
    _check_feasible(lower_bounds, upper_bounds, point_count, "solve_assignment")
    if point_count == 0:
        owners = np.zeros(0, dtype=np.intp)
    elif robot_count == 1:
        owners = np.zeros(point_count, dtype=np.intp)
    elif robot_count == 2:
        owners = _solve_two_robots(cost_matrix, lower_bounds, upper_bounds)
    else:
        owners = _solve_by_cycle_canceling(cost_matrix, lower_bounds, upper_bounds)
    counts = np.bincount(owners, minlength=robot_count)
    if np.any(counts < lower_bounds) or np.any(counts > upper_bounds):
        raise AssignmentError(f"solve_assignment: counts {counts.tolist()} break the bounds")
    return FrontierAssignment.from_owners(owners, cost_matrix)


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
    particles = _as_points(particle_positions, "particle_positions")
    if costs is None:
        cost_matrix = traversal_time_costs(frontier_points, particles, particle_speeds)
    else:
        cost_matrix = _as_costs(costs)
        expected = (_as_points(frontier_points, "frontier_points").shape[0], particles.shape[0])
        if cost_matrix.shape != expected:
            raise AssignmentError(
                f"assign_frontiers: costs shape {cost_matrix.shape}, expected {expected}"
            )
    return solve_assignment(cost_matrix, lower, upper)


def _solve_two_robots(costs: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Exact two-column solution: robot 0 takes the n points with smallest lambda_z0 - lambda_z1.

    Any split with n points at robot 0 costs sum_z lambda_z1 + (sum of the n chosen
    differences), minimised for fixed n by the n smallest differences; n then ranges over the
    feasible counts [max(l_0, |F| - u_1), min(u_0, |F| - l_1)].
    """
    point_count = costs.shape[0]
    differences = costs[:, 0] - costs[:, 1]
    order = np.argsort(differences, kind="stable")
    prefix = np.concatenate(([0.0], np.cumsum(differences[order])))
    smallest = max(int(lower[0]), point_count - int(upper[1]))
    largest = min(int(upper[0]), point_count - int(lower[1]))
    chosen = smallest + int(np.argmin(prefix[smallest : largest + 1]))
    owners = np.ones(point_count, dtype=np.intp)
    owners[order[:chosen]] = 0
    return owners


def _solve_by_cycle_canceling(
    costs: np.ndarray, lower: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """Exact N-robot solution: min-cost flow by negative-cycle canceling on the robot graph.

    An assignment is optimal if and only if its residual network has no negative cycle. With
    unit supplies every residual cycle moves points between robots, so the network condenses to
    N + 1 nodes: an edge a -> b costs min over a's points of lambda_zb - lambda_za (the cheapest
    move of one point from a to b), an edge a -> t (cost 0) exists while a is below u, t -> a
    (cost 0) while a is above l. From a feasible start, find a negative cycle by Bellman-Ford,
    move along it as many points as keep improving, and repeat; each round lowers the cost, so
    it ends, at an optimum.
    """
    robot_count = costs.shape[1]
    owners = _feasible_start(costs, lower, upper)
    tolerance = _CYCLE_TOLERANCE * (1.0 + float(np.max(np.abs(costs))))
    while True:
        counts = np.bincount(owners, minlength=robot_count)
        graph, move_costs = _residual_graph(costs, owners, counts, lower, upper)
        cycle = _find_negative_cycle(graph, tolerance)
        if cycle is None:
            return owners
        _cancel_cycle(owners, counts, lower, upper, move_costs, cycle, tolerance)


def _feasible_start(costs: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """A feasible, usually near-optimal assignment: cheapest robots, then the bounds repaired.

    Robots above u hand their points of least regret to the cheapest robots with room; then
    robots below l take the points that cost least extra from robots above l. Each pass moves
    at least one point, so both loops end (sum l <= |F| <= sum u).
    """
    robot_count = costs.shape[1]
    owners = np.argmin(costs, axis=1)
    counts = np.bincount(owners, minlength=robot_count)
    while np.any(counts > upper):
        room = upper - counts
        movable = np.flatnonzero((counts > upper)[owners])
        destinations = np.where(room[None, :] > 0, costs[movable], np.inf)
        targets = np.argmin(destinations, axis=1)
        regret = destinations[np.arange(movable.size), targets] - costs[movable, owners[movable]]
        order = np.argsort(regret, kind="stable")
        movable, targets = movable[order], targets[order]
        leaving = _rank_within_groups(owners[movable], robot_count)
        keep = leaving < (counts - upper)[owners[movable]]
        movable, targets = movable[keep], targets[keep]
        entering = _rank_within_groups(targets, robot_count) < room[targets]
        owners[movable[entering]] = targets[entering]
        counts = np.bincount(owners, minlength=robot_count)
    while np.any(counts < lower):
        spare, need = counts - lower, lower - counts
        donors = np.flatnonzero(spare[owners] > 0)
        extra = np.where(need[None, :] > 0, costs[donors], np.inf)
        extra -= costs[donors, owners[donors]][:, None]
        targets = np.argmin(extra, axis=1)
        order = np.argsort(extra[np.arange(donors.size), targets], kind="stable")
        donors, targets = donors[order], targets[order]
        keep = _rank_within_groups(owners[donors], robot_count) < spare[owners[donors]]
        donors, targets = donors[keep], targets[keep]
        entering = _rank_within_groups(targets, robot_count) < need[targets]
        owners[donors[entering]] = targets[entering]
        counts = np.bincount(owners, minlength=robot_count)
    return owners


def _rank_within_groups(labels: np.ndarray, group_count: int) -> np.ndarray:
    """For each entry, how many earlier entries carry the same label."""
    order = np.argsort(labels, kind="stable")
    sorted_labels = labels[order]
    starts = np.searchsorted(sorted_labels, np.arange(group_count))
    ranks = np.empty(labels.size, dtype=np.intp)
    ranks[order] = np.arange(labels.size) - starts[sorted_labels]
    return ranks


def _residual_graph(
    costs: np.ndarray,
    owners: np.ndarray,
    counts: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The condensed residual network ``(N + 1, N + 1)`` (node N is t) and the move costs."""
    point_count, robot_count = costs.shape
    move_costs = costs - costs[np.arange(point_count), owners][:, None]
    graph = np.full((robot_count + 1, robot_count + 1), np.inf)
    order = np.argsort(owners, kind="stable")
    starts = np.searchsorted(owners[order], np.arange(robot_count + 1))
    occupied = np.flatnonzero(starts[1:] > starts[:-1])
    graph[occupied, :robot_count] = np.minimum.reduceat(
        move_costs[order], starts[occupied], axis=0
    )
    np.fill_diagonal(graph, np.inf)
    graph[:robot_count, robot_count] = np.where(counts < upper, 0.0, np.inf)
    graph[robot_count, :robot_count] = np.where(counts > lower, 0.0, np.inf)
    return graph, move_costs


def _find_negative_cycle(graph: np.ndarray, tolerance: float) -> list[int] | None:
    """A cycle of weight below -tolerance, as nodes in edge order, or None if there is none.

    Bellman-Ford from a virtual source joined to every node; a cycle among the predecessor
    pointers always has negative weight, and one appears while a negative cycle exists.
    """
    node_count = graph.shape[0]
    distances = np.zeros(node_count)
    predecessors = np.full(node_count, -1)
    nodes = np.arange(node_count)
    for _ in range(_MAX_RELAXATION_ROUNDS * node_count):
        candidates = distances[:, None] + graph
        best = np.argmin(candidates, axis=0)
        values = candidates[best, nodes]
        improved = values < distances - tolerance
        if not improved.any():
            return None
        distances[improved] = values[improved]
        predecessors[improved] = best[improved]
        cycle = _predecessor_cycle(predecessors)
        if cycle is not None:
            weight = sum(graph[node, cycle[(index + 1) % len(cycle)]]
                         for index, node in enumerate(cycle))
            if weight < -tolerance:
                return cycle
    raise AssignmentError("solve_assignment: negative-cycle search did not settle")


def _predecessor_cycle(predecessors: np.ndarray) -> list[int] | None:
    """A cycle of the predecessor pointers, listed so that each node precedes its successor."""
    state = [0] * predecessors.size  # 0 unseen, 1 on the current walk, 2 done
    for start in range(predecessors.size):
        walk = []
        node = start
        while node >= 0 and state[node] == 0:
            state[node] = 1
            walk.append(node)
            node = int(predecessors[node])
        if node >= 0 and state[node] == 1:
            return walk[walk.index(node):][::-1]
        for visited in walk:
            state[visited] = 2
    return None


def _cancel_cycle(
    owners: np.ndarray,
    counts: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    move_costs: np.ndarray,
    cycle: list[int],
    tolerance: float,
) -> None:
    """Move points along the cycle: k per edge, for the largest k that keeps improving.

    Edge a -> b moves a's k cheapest points (by lambda_zb - lambda_za) to b; an edge through t
    shifts a count within its bounds. The k-th points' costs add up to the marginal gain of
    the k-th unit, non-decreasing in k, so the improving units form a prefix.
    """
    robot_count = move_costs.shape[1]
    limit = owners.size
    moves = []
    for index, source in enumerate(cycle):
        destination = cycle[(index + 1) % len(cycle)]
        if source == robot_count:
            limit = min(limit, int(counts[destination] - lower[destination]))
        elif destination == robot_count:
            limit = min(limit, int(upper[source] - counts[source]))
        else:
            members = np.flatnonzero(owners == source)
            ranked = members[np.argsort(move_costs[members, destination], kind="stable")]
            moves.append((ranked, destination))
            limit = min(limit, ranked.size)
    marginal = np.zeros(limit)
    for ranked, destination in moves:
        marginal += move_costs[ranked[:limit], destination]
    improving = marginal < -tolerance
    units = limit if improving.all() else max(int(np.argmin(improving)), 1)
    for ranked, destination in moves:
        owners[ranked[:units]] = destination


def _owners_from_indicator(values: np.ndarray, where: str) -> np.ndarray:
    """Round a 0/1 matrix Gamma to owners, checking it is integral with one 1 per row."""
    rounded = np.rint(values)
    if np.max(np.abs(values - rounded), initial=0.0) > _INTEGRALITY_TOLERANCE:
        raise AssignmentError(f"{where}: solver returned a fractional assignment")
    if np.any(rounded.sum(axis=1) != 1) or np.any((rounded != 0) & (rounded != 1)):
        raise AssignmentError(f"{where}: solver returned a point not assigned exactly once")
    return np.argmax(rounded, axis=1).astype(np.intp)


def _as_points(points: np.ndarray, name: str) -> np.ndarray:
    array = np.asarray(points, dtype=float)
    if array.size == 0:
        return array.reshape(0, 2)
    if array.ndim != 2 or array.shape[1] != 2:
        raise AssignmentError(f"{name}: expected an (N, 2) array, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise AssignmentError(f"{name}: coordinates must be finite")
    return array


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
    lower_bounds = np.broadcast_to(np.asarray(lower), (robot_count,))
    upper_bounds = np.broadcast_to(np.asarray(upper), (robot_count,))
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
