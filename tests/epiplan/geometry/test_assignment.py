"""Frontier assignment (eq:gapProb): bounds, hand instances, fast path against the cvxpy model."""

import subprocess
import sys

import cvxpy as cp
import numpy as np
import pytest
import scipy.sparse as sparse
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import linprog

from epiplan.geometry import assignment
from epiplan.geometry.assignment import (
    AssignmentError,
    FrontierAssignment,
    assign_frontiers,
    build_assignment_model,
    frontier_share_bounds,
    grid_traversal_time_costs,
    solve_assignment,
    solve_assignment_model,
    traversal_time_costs,
)
from epiplan.geometry.astar import distance_field, sample_field, traversable_mask


def test_the_fast_path_does_not_load_cvxpy():
    # cvxpy takes most of a second to import: only the readable model needs it
    code = ("import sys, numpy as np; from epiplan import tasks; "
            "from epiplan.geometry.assignment import assign_frontiers; "
            "assign_frontiers(np.ones((3, 2)), np.zeros((2, 2)), 1.0); "
            "print('cvxpy' in sys.modules)")
    output = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout
    assert output.strip() == "False"




# --- bounds ----------------------------------------------------------------------------------


def test_default_bounds_by_hand():
    assert frontier_share_bounds(500, 2) == (125, 375)
    assert frontier_share_bounds(500, 5) == (50, 150)
    assert frontier_share_bounds(7, 2) == (1, 6)
    assert frontier_share_bounds(1, 3) == (0, 1)  # |F| < N_a: l = 0
    assert frontier_share_bounds(0, 4) == (0, 0)


@given(st.integers(0, 2000), st.integers(1, 12))
def test_default_bounds_are_always_feasible(point_count, robot_count):
    lower, upper = frontier_share_bounds(point_count, robot_count)
    assert 0 <= lower <= upper <= max(point_count, 0)
    assert robot_count * lower <= point_count <= robot_count * upper


def test_bad_bounds_are_reported():
    costs = np.ones((4, 2))
    with pytest.raises(AssignmentError, match="no split of 4 points"):
        solve_assignment(costs, lower=3, upper=4)
    with pytest.raises(AssignmentError, match="no split of 4 points"):
        solve_assignment(costs, lower=0, upper=1)
    with pytest.raises(AssignmentError, match="0 <= l <= u"):
        solve_assignment(costs, lower=2, upper=1)
    with pytest.raises(AssignmentError, match="robot"):
        frontier_share_bounds(3, 0)


def test_bad_costs_are_reported():
    with pytest.raises(AssignmentError, match="finite"):
        solve_assignment(np.array([[1.0, np.inf]]))
    with pytest.raises(AssignmentError, match="costs"):
        solve_assignment(np.ones(3))


# --- costs -----------------------------------------------------------------------------------


def test_traversal_time_is_distance_over_speed():
    points = np.array([[3.0, 4.0], [0.0, 0.0]])
    robots = np.array([[0.0, 0.0], [0.0, 2.0]])
    costs = traversal_time_costs(points, robots, np.array([1.0, 0.5]))
    assert costs.tolist() == [[5.0, np.hypot(3.0, 2.0) / 0.5], [0.0, 4.0]]


def test_stopped_particle_costs_are_large_and_finite():
    costs = traversal_time_costs(np.array([[1.0, 0.0]]), np.zeros((1, 2)), 0.0)
    assert costs.tolist() == [[1.0 / assignment.DEFAULT_SPEED_FLOOR]]


def test_user_cost_matrix_replaces_traversal_time():
    points = np.array([[0.0, 0.0], [10.0, 0.0]])
    robots = np.array([[0.0, 0.0], [10.0, 0.0]])
    # path lengths that make the far point cheap for robot 0 (a wall, say)
    path_lengths = np.array([[50.0, 0.0], [0.0, 50.0]])
    result = assign_frontiers(points, robots, 1.0, costs=path_lengths, lower=1, upper=1)
    assert result.owners.tolist() == [1, 0]
    with pytest.raises(AssignmentError, match="expected"):
        assign_frontiers(points, robots, 1.0, costs=np.ones((3, 2)))


def test_grid_path_costs_go_round_walls():
    # a wall at x in [5, 5.5] from y = 0 to 9 m of a 10 m x 10 m map: robot 0 is nearer to the
    # point in Euclidean distance but must go round the wall's top end
    occupied = np.zeros((20, 20), dtype=bool)
    occupied[0:18, 10] = True
    free = traversable_mask(occupied)
    points = np.array([[6.25, 1.25]])
    robots = np.array([[4.25, 1.25], [9.25, 1.25]])
    euclidean = traversal_time_costs(points, robots, 1.0)
    grid = grid_traversal_time_costs(points, robots, 1.0, free)
    assert euclidean[0, 0] < euclidean[0, 1] and grid[0, 0] > grid[0, 1]
    lengths = sample_field(distance_field(free, robots), points)  # (robots, points)
    np.testing.assert_allclose(grid, lengths.T)
    assert assign_frontiers(points, robots, 1.0, costs=grid, lower=0, upper=1).owners[0] == 1
    assert grid_traversal_time_costs(points, robots, np.array([2.0, 0.5]), free)[0] == (
        pytest.approx(lengths[:, 0] / [2.0, 0.5])
    )


def test_grid_path_costs_are_finite_beside_obstacles_and_for_unreachable_points():
    occupied = np.zeros((10, 10), dtype=bool)
    occupied[:, 5] = True  # a full wall: the right half is unreachable from the left
    free = traversable_mask(occupied)  # also blocks the cells beside the wall
    beside = np.array([[2.25, 2.25]])  # a frontier cell in the wall's inflation, left side
    beyond = np.array([[4.25, 2.25]])  # the other side
    robots = np.array([[0.25, 2.25]])
    near = grid_traversal_time_costs(beside, robots, 1.0, free)
    far = grid_traversal_time_costs(beyond, robots, 1.0, free)
    assert np.isfinite(near).all() and np.isfinite(far).all()
    assert near[0, 0] == pytest.approx(2.0)  # to the nearest traversable cell, then across
    assert far[0, 0] > 99 * np.sqrt(2.0) * 0.5  # longer than any path on the 100-cell grid
    result = assign_frontiers(np.vstack([beside, beyond]), robots, 1.0,
                              costs=grid_traversal_time_costs(np.vstack([beside, beyond]),
                                                              robots, 1.0, free))
    assert result.owners.tolist() == [0, 0]


# --- hand instances --------------------------------------------------------------------------


def test_lower_bound_forces_a_point_onto_the_expensive_robot():
    costs = np.array([[1.0, 5.0], [1.0, 4.0], [1.0, 9.0]])
    for solve in (solve_assignment, solve_assignment_model):
        result = solve(costs, lower=1, upper=2)
        assert result.owners.tolist() == [0, 1, 0]
        assert result.total_cost == 6.0
        assert [share.tolist() for share in result.shares] == [[0, 2], [1]]


def test_three_robots_by_hand():
    costs = np.array([[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [5.0, 1.0, 1.5]])
    # each robot between 1 and 2 points: robot 0 takes two of the three equal points, robot 1
    # the third (2), and robot 2 the last point (1.5), cheaper than 1 + 3 the other way round
    result = solve_assignment(costs, lower=1, upper=2)
    assert result.counts().tolist() == [2, 1, 1]
    assert result.owners[3] == 2
    assert result.total_cost == pytest.approx(1 + 1 + 2 + 1.5)


def test_empty_frontier():
    for solve in (solve_assignment, solve_assignment_model):
        result = solve(np.zeros((0, 3)))
        assert result.owners.shape == (0,)
        assert result.counts().tolist() == [0, 0, 0]
        assert result.total_cost == 0.0


def test_single_robot_takes_everything():
    result = solve_assignment(np.arange(5.0).reshape(5, 1))
    assert result.owners.tolist() == [0] * 5 and result.total_cost == 10.0


def test_result_is_read_only():
    result = solve_assignment(np.ones((4, 2)))
    with pytest.raises(ValueError):
        result.owners[0] = 1
    with pytest.raises(ValueError):
        result.shares[0][0] = 3


# --- the cvxpy model -------------------------------------------------------------------------


def test_model_is_the_paper_milp():
    problem, gamma = build_assignment_model(np.ones((3, 2)), 1, 2)
    assert gamma.attributes["boolean"] and gamma.shape == (3, 2)
    assert problem.is_mixed_integer()
    assert len(problem.constraints) == 3  # assigned once; at most u; at least l
    assert problem.solve(solver=cp.HIGHS) == pytest.approx(3.0)


def test_weighted_capacities_change_the_split():
    costs = np.array([[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]])
    plain = solve_assignment_model(costs, lower=0, upper=3)
    assert plain.owners.tolist() == [0, 0, 0]
    # point 0 weighs 3 on robot 0, whose capacity is 3: it fits alone, or the others do
    weights = np.array([[3.0, 1.0], [1.0, 1.0], [1.0, 1.0]])
    weighted = solve_assignment_model(costs, lower=0, upper=np.array([2.0, 3.0]), weights=weights)
    assert weighted.owners.tolist() == [1, 0, 0]
    assert weighted.total_cost == 4.0


# --- fast path against the model ---------------------------------------------------------------


def _rounding_tolerance(costs):
    """The documented bound on the fast path's excess cost: |F| spread / C (module docstring).

    Plus 1e-9 for floating-point summation and the reference solvers' own tolerances.
    """
    point_count, robot_count = costs.shape
    spread = float(np.max(costs.max(axis=1) - costs.min(axis=1), initial=0.0))
    largest = np.iinfo(np.int64).max // (4 * (point_count + robot_count + 2) ** 2)
    return point_count * spread / largest + 1e-9


def _random_instance(rng):
    point_count = int(rng.integers(0, 13))
    robot_count = int(rng.integers(1, 5))
    if rng.random() < 0.3:  # integer costs: many ties
        costs = rng.integers(0, 4, (point_count, robot_count)).astype(float)
    else:
        costs = rng.random((point_count, robot_count)) * 10
    if rng.random() < 0.5:
        return costs, None, None
    lower = rng.integers(0, point_count // robot_count + 1, robot_count)
    upper = lower + rng.integers(0, point_count + 1, robot_count)
    upper[0] = max(upper[0], point_count - upper[1:].sum())  # keep the instance feasible
    return costs, lower, upper


def test_fast_path_equals_model_optimum_on_random_instances():
    rng = np.random.default_rng(20240605)
    robot_counts = set()
    for _ in range(120):
        costs, lower, upper = _random_instance(rng)
        fast = solve_assignment(costs, lower, upper)
        model = solve_assignment_model(costs, lower, upper)
        assert fast.total_cost == pytest.approx(model.total_cost, abs=_rounding_tolerance(costs))
        expected_lower, expected_upper = frontier_share_bounds(*costs.shape)
        low = expected_lower if lower is None else lower
        high = expected_upper if upper is None else upper
        assert np.all(fast.counts() >= low) and np.all(fast.counts() <= high)
        robot_counts.add(costs.shape[1])
    assert robot_counts == {1, 2, 3, 4}


def _relaxation_optimum(costs, lower, upper):
    """The LP relaxation's optimum (equal to the integer optimum: the matrix is TU)."""
    point_count, robot_count = costs.shape
    columns = np.arange(point_count * robot_count)
    once = sparse.csr_array(
        (np.ones(columns.size), (np.repeat(np.arange(point_count), robot_count), columns)),
        shape=(point_count, columns.size),
    )
    load = sparse.csr_array(
        (np.ones(columns.size), (np.tile(np.arange(robot_count), point_count), columns)),
        shape=(robot_count, columns.size),
    )
    result = linprog(costs.ravel(), A_ub=sparse.vstack([load, -load]),
                     b_ub=np.concatenate([upper, -lower]), A_eq=once, b_eq=np.ones(point_count),
                     bounds=(0, 1), method="highs")
    return result.fun


def test_fast_path_equals_lp_relaxation_on_larger_random_instances():
    rng = np.random.default_rng(11)
    for _ in range(150):
        point_count, robot_count = int(rng.integers(1, 70)), int(rng.integers(3, 8))
        kind = rng.random()
        if kind < 0.3:
            costs = rng.integers(0, 4, (point_count, robot_count)).astype(float)
        elif kind < 0.6:
            points = rng.uniform(0, 50, (point_count, 2))
            costs = traversal_time_costs(points, rng.uniform(0, 50, (robot_count, 2)), 1.0)
        else:
            costs = rng.random((point_count, robot_count)) * 10
        if rng.random() < 0.4:  # one robot much cheaper: the bounds force many moves
            costs[:, int(rng.integers(robot_count))] -= rng.uniform(0, 10)
        lower, upper = frontier_share_bounds(point_count, robot_count)
        lower, upper = np.full(robot_count, lower), np.full(robot_count, upper)
        if rng.random() < 0.5:
            lower = rng.integers(0, point_count // robot_count + 1, robot_count)
            upper = lower + rng.integers(0, point_count + 1, robot_count)
            upper[0] = max(upper[0], point_count - upper[1:].sum())
        fast = solve_assignment(costs, lower, upper)
        assert np.all(fast.counts() >= lower) and np.all(fast.counts() <= upper)
        assert fast.total_cost == pytest.approx(_relaxation_optimum(costs, lower, upper),
                                                rel=1e-9, abs=_rounding_tolerance(costs))


@pytest.mark.parametrize("robot_count", [2, 3, 5])
def test_fast_path_equals_model_optimum_on_geometric_instances(robot_count):
    rng = np.random.default_rng(100 + robot_count)
    for _ in range(3):
        points = rng.uniform(0, 50, (60, 2))
        robots = rng.uniform(0, 50, (robot_count, 2))
        costs = traversal_time_costs(points, robots, rng.uniform(0.5, 1.5, robot_count))
        fast = solve_assignment(costs)
        assert fast.total_cost == pytest.approx(solve_assignment_model(costs).total_cost,
                                                abs=_rounding_tolerance(costs))


@pytest.mark.parametrize("robot_count", [2, 3, 5])
def test_fast_path_honours_default_bounds_and_is_a_partition(robot_count):
    rng = np.random.default_rng(robot_count)
    points = rng.uniform(0, 50, (300, 2))
    robots = rng.uniform(20, 30, (robot_count, 2))
    result = assign_frontiers(points, robots, rng.uniform(0.5, 1.5, robot_count))
    lower, upper = frontier_share_bounds(300, robot_count)
    assert np.all(result.counts() >= lower) and np.all(result.counts() <= upper)
    together = np.sort(np.concatenate(result.shares))
    assert together.tolist() == list(range(300))
    for robot, share in enumerate(result.shares):
        assert np.all(result.owners[share] == robot)


@pytest.mark.parametrize("robot_count", [2, 4])
def test_skewed_costs_fill_the_preferred_robot_to_its_upper_bound(robot_count):
    rng = np.random.default_rng(7)
    costs = rng.random((40, robot_count))
    costs[:, 0] -= 5.0  # every point prefers robot 0
    lower, upper = frontier_share_bounds(40, robot_count)
    result = solve_assignment(costs)
    assert result.counts()[0] == upper
    assert result.total_cost == pytest.approx(solve_assignment_model(costs).total_cost)
    assert np.all(result.counts() >= lower)


def test_fractional_bounds_are_rounded_inward():
    costs = np.array([[0.0, 1.0], [0.0, 1.0], [0.0, 1.0]])
    result = solve_assignment(costs, lower=0.5, upper=2.5)  # counts in [1, 2]
    assert result.counts().tolist() == [2, 1]


@pytest.mark.parametrize("robot_count", [2, 5])
def test_fast_path_equals_lp_relaxation_at_benchmark_scale(robot_count):
    rng = np.random.default_rng(500 + robot_count)
    points = rng.uniform(0, 50, (500, 2))
    costs = traversal_time_costs(points, rng.uniform(0, 50, (robot_count, 2)), 1.0)
    costs[:, 0] -= 20.0  # robot 0 preferred everywhere: the upper bound binds
    lower, upper = frontier_share_bounds(500, robot_count)
    fast = solve_assignment(costs)
    assert fast.counts()[0] == upper and np.all(fast.counts() >= lower)
    relaxation = _relaxation_optimum(costs, np.full(robot_count, lower),
                                     np.full(robot_count, upper))
    assert fast.total_cost == pytest.approx(relaxation, rel=1e-9, abs=_rounding_tolerance(costs))


@pytest.mark.parametrize("magnitude", [1e-9, 1.0, 1e12])
def test_cost_magnitude_and_offset_do_not_change_the_optimum(magnitude):
    rng = np.random.default_rng(3)
    costs = rng.random((30, 3))
    optimum = solve_assignment_model(costs, lower=5, upper=15).total_cost
    offsets = rng.uniform(-50.0, 50.0, (30, 1))  # per point: removed before scaling
    fast = solve_assignment(costs * magnitude + offsets * magnitude, lower=5, upper=15)
    recosted = FrontierAssignment.from_owners(fast.owners, costs).total_cost
    assert recosted == pytest.approx(optimum, abs=_rounding_tolerance(costs))


def test_upper_bounds_beyond_the_frontier_size_are_accepted():
    costs = np.array([[0.0, 1.0], [0.0, 1.0], [1.0, 0.0]])
    result = solve_assignment(costs, lower=0, upper=np.array([10**15, np.inf]))
    assert result.owners.tolist() == [0, 0, 1]


def test_infeasible_per_robot_bounds_name_the_sums():
    with pytest.raises(AssignmentError, match=r"no split of 5 points.*sum of l = 6"):
        solve_assignment(np.ones((5, 3)), lower=np.array([2, 2, 2]), upper=5)
    with pytest.raises(AssignmentError, match=r"sum of u = 2"):
        solve_assignment(np.zeros((3, 2)), lower=0, upper=1)


# --- without the planner extra ---------------------------------------------------------------


def test_tasks_and_costs_load_no_solver_and_no_scipy():
    code = ("import sys; from epiplan import tasks; from epiplan.geometry import costs; "
            "print(sorted(m for m in ('ortools', 'cvxpy', 'scipy') if m in sys.modules))")
    output = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout
    assert output.strip() == "[]"


def test_cost_functions_are_reexported_unchanged():
    from epiplan.geometry import costs

    assert assignment.traversal_time_costs is costs.traversal_time_costs
    assert assignment.grid_traversal_time_costs is costs.grid_traversal_time_costs
    assert assignment.DEFAULT_SPEED_FLOOR == costs.DEFAULT_SPEED_FLOOR


def test_without_ortools_the_solver_is_absent(monkeypatch):
    monkeypatch.setitem(sys.modules, "ortools.graph.python.min_cost_flow", None)
    assert assignment._min_cost_flow_solver() is None


@pytest.mark.parametrize("robot_count", [1, 2, 5])
def test_scipy_fallback_finds_the_same_optimum(monkeypatch, robot_count):
    rng = np.random.default_rng(70 + robot_count)
    costs = traversal_time_costs(rng.uniform(0, 50, (120, 2)),
                                 rng.uniform(0, 50, (robot_count, 2)), 1.0)
    costs[:, 0] -= 20.0  # the upper bound binds
    fast = solve_assignment(costs)
    monkeypatch.setattr(assignment, "_min_cost_flow_solver", lambda: None)
    fallback = solve_assignment(costs)
    lower, upper = frontier_share_bounds(120, robot_count)
    assert np.all(fallback.counts() >= lower) and np.all(fallback.counts() <= upper)
    assert fallback.total_cost == pytest.approx(fast.total_cost, abs=_rounding_tolerance(costs))
    assert fallback.total_cost <= fast.total_cost + 1e-9  # exact for the real costs


def test_scipy_fallback_keeps_bounds_and_errors(monkeypatch):
    monkeypatch.setattr(assignment, "_min_cost_flow_solver", lambda: None)
    costs = np.array([[1.0, 5.0], [1.0, 4.0], [1.0, 9.0]])
    assert solve_assignment(costs, lower=1, upper=2).owners.tolist() == [0, 1, 0]
    assert solve_assignment(np.zeros((0, 2))).counts().tolist() == [0, 0]
    with pytest.raises(AssignmentError, match="no split of 4 points"):
        solve_assignment(np.ones((4, 2)), lower=3, upper=4)


def test_without_cvxpy_the_model_names_the_planner_extra(monkeypatch):
    from epiplan.errors import MissingExtraError

    monkeypatch.setitem(sys.modules, "cvxpy", None)
    with pytest.raises(MissingExtraError, match=r"pip install 'epiplan\[planner\]'"):
        build_assignment_model(np.ones((2, 2)), 0, 2)


def test_the_cvxpy_model_keeps_the_solver_banner_off_stdout():
    code = ("import numpy as np\nfrom epiplan.geometry.assignment import solve_assignment_model\n"
            "print(solve_assignment_model(np.array([[1.0, 2.0], [3.0, 1.0]])).owners.tolist())")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout == "[0, 1]\n"
