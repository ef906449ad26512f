"""Potential field (eq:taskTotalForce): each term by hand, the unit directions, the betas and
their switching rule, the weighted sum, propagation, no NaN.

The schedule of F2's weight phi_i over t_r is the planner's (``rendezvous_weights``): it is
tested with the particles, in tests/epiplan/planner/test_particles.py.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from epiplan.config import TeamConfig
from epiplan.geometry.fields import (
    SOFTENING,
    FieldError,
    cooperative_force,
    force_weights,
    frontier_attraction,
    obstacle_repulsion,
    propagate_particles,
    task_attraction,
    total_force,
    unit_directions,
)

EPS = SOFTENING
CONFIG = TeamConfig()


def weights_for(has_task, teammate_weight):
    """The planner's betas: TeamConfig's beta_1, beta_3, beta_4 and the given beta_2."""
    return force_weights(np.asarray(has_task), CONFIG.frontier_weight, teammate_weight,
                         CONFIG.obstacle_weight, CONFIG.task_weight)


# --- F1, eq:gotofront ------------------------------------------------------------------------


def test_frontier_attraction_by_hand():
    particles = np.array([[0.0, 0.0], [10.0, 10.0]])
    points = np.array([[1.0, 0.0], [0.0, 2.0], [10.0, 13.0], [40.0, 40.0]])
    owners = np.array([0, 0, 1, -1])  # the last point belongs to no particle here
    force = frontier_attraction(particles, points, owners)
    # particle 0: mean of (1, 0)/(1 + eps) and (0, 2)/(8 + eps)
    assert force[0] == pytest.approx([0.5 / (1 + EPS), 1.0 / (8 + EPS)], rel=1e-12)
    # particle 1: its one point 3 m above
    assert force[1] == pytest.approx([0.0, 3.0 / (27 + EPS)], rel=1e-12)


def test_particle_without_frontier_feels_no_attraction():
    force = frontier_attraction(np.zeros((2, 2)), np.array([[1.0, 1.0]]), np.array([1]))
    assert force[0].tolist() == [0.0, 0.0] and force[1, 0] > 0


def test_frontier_owner_mismatch_is_reported():
    with pytest.raises(FieldError, match="owners"):
        frontier_attraction(np.zeros((1, 2)), np.ones((2, 2)), np.array([0]))
    with pytest.raises(FieldError, match="owners must lie"):
        frontier_attraction(np.zeros((1, 2)), np.ones((1, 2)), np.array([1]))


# --- F2, eq:cooperativeBehavior ----------------------------------------------------------------


def test_cooperative_force_by_hand():
    particles = np.array([[0.0, 0.0]])
    beliefs = np.array([[3.0, 4.0], [0.0, -1.0]])
    force = cooperative_force(particles, beliefs, factor=-0.5)
    expected = -0.5 * (np.array([3.0, 4.0]) / (125 + EPS) + np.array([0.0, -1.0]) / (1 + EPS))
    assert force[0] == pytest.approx(expected, rel=1e-12)


def test_cooperative_force_skips_the_particle_itself():
    beliefs = np.array([[0.0, 0.0], [2.0, 0.0]])  # the particle is c_1 itself
    force = cooperative_force(np.array([[0.0, 0.0]]), beliefs, factor=1.0)
    assert force[0] == pytest.approx([2.0 / (8 + EPS), 0.0], rel=1e-12)


# --- F3, eq:avoidobstacles (repulsion) ---------------------------------------------------------


def test_obstacle_repulsion_by_hand():
    particles = np.array([[0.0, 0.0]])
    obstacles = np.array([[1.0, 0.0], [0.0, -2.0], [5.0, 5.0]])  # the last is out of range
    force = obstacle_repulsion(particles, obstacles, influence_radius=3.0)
    expected = -0.5 * (np.array([1.0, 0.0]) / (1 + EPS) + np.array([0.0, -2.0]) / (8 + EPS))
    assert force[0] == pytest.approx(expected, rel=1e-12)
    assert force[0, 0] < 0 and force[0, 1] > 0  # away from both obstacles


def test_obstacles_outside_the_radius_do_nothing():
    force = obstacle_repulsion(np.zeros((1, 2)), np.array([[2.0, 0.0]]), influence_radius=1.5)
    assert force.tolist() == [[0.0, 0.0]]


# --- F4 ------------------------------------------------------------------------------------------


def test_task_attraction_by_hand():
    force = task_attraction(np.array([[1.0, 2.0], [1.0, 2.0]]),
                            np.array([[4.0, -2.0], [9.0, 9.0]]), np.array([True, False]))
    assert force.tolist() == [[3.0, -4.0], [0.0, 0.0]]  # no queued task: no pull


def test_task_attraction_checks_its_shapes():
    with pytest.raises(FieldError, match="targets"):
        task_attraction(np.zeros((2, 2)), np.ones((1, 2)), np.array([True, True]))
    with pytest.raises(FieldError, match="has_task"):
        task_attraction(np.zeros((2, 2)), np.ones((2, 2)), np.array([True]))


# --- unit directions -----------------------------------------------------------------------------


def test_unit_directions_by_hand():
    vectors = np.array([[3.0, 4.0], [0.0, -0.01], [0.0, 0.0], [1e-13, 0.0], [-5e6, 0.0]])
    units = unit_directions(vectors)
    assert units == pytest.approx(np.array([[0.6, 0.8], [0.0, -1.0], [0.0, 0.0], [0.0, 0.0],
                                            [-1.0, 0.0]]))
    assert vectors[0].tolist() == [3.0, 4.0]  # the input is left alone


@given(arrays(float, (5, 2), elements=st.floats(-1e6, 1e6)))
def test_unit_directions_have_length_one_or_zero(vectors):
    lengths = np.hypot(*unit_directions(vectors).T)
    assert np.all((np.abs(lengths - 1.0) < 1e-12) | (lengths == 0.0))
    assert np.all((lengths == 0.0) == (np.hypot(*vectors.T) <= 1e-12))


# --- the betas and the switching rule ------------------------------------------------------------


def test_beta_rule_switches_frontier_for_task():
    weights = weights_for([True, False, True], -1.0)
    assert weights.shape == (3, 4)
    assert weights[0].tolist() == [0.0, -1.0, 10.0, 3.0]  # queue non-empty: beta_1 = 0
    assert weights[1].tolist() == [3.0, -1.0, 10.0, 0.0]  # queue empty: beta_4 = 0
    assert weights[2].tolist() == weights[0].tolist()
    other = force_weights(np.array([True, False]), 2.0, 4.5, 7.0, 0.5)
    assert other.tolist() == [[0.0, 4.5, 7.0, 0.5], [2.0, 4.5, 7.0, 0.0]]
    assert force_weights(np.zeros(0, dtype=bool), 3.0, -1.0, 10.0, 3.0).shape == (0, 4)


def test_the_obstacle_weight_outweighs_every_other_term_together():
    # unit directions: with beta_3 > beta_1 + beta_2,max (and > beta_4 + beta_2,max), F3 wins
    # even when every other term points straight at the obstacle
    assert CONFIG.obstacle_weight > CONFIG.frontier_weight + CONFIG.rendezvous_weight_max
    assert CONFIG.obstacle_weight > CONFIG.task_weight + CONFIG.rendezvous_weight_max
    toward, away = np.array([[1.0, 0.0]] * 2), np.array([[-1.0, 0.0]] * 2)
    weights = weights_for([False, True], CONFIG.rendezvous_weight_max)
    assert np.all(total_force([toward, toward, away, toward], weights)[:, 0] < 0)


# --- the weighted sum and propagation ------------------------------------------------------------


def test_total_force_by_hand():
    directions = [
        np.array([[1.0, 0.0], [1.0, 0.0]]),  # F1
        np.array([[0.0, 1.0], [0.0, 1.0]]),  # F2
        np.array([[-0.6, 0.8], [0.0, 0.0]]),  # F3
        np.array([[0.0, -1.0], [0.6, -0.8]]),  # F4
    ]
    weights = weights_for([False, True], -1.0)  # before tau: repelled from C_i
    total = total_force(directions, weights)
    # particle 0, no task: 3 F1 - F2 + 10 F3; particle 1, a task: -F2 + 3 F4
    assert total == pytest.approx(np.array([[3.0 - 6.0, -1.0 + 8.0], [1.8, -1.0 - 2.4]]))
    after = total_force(directions, weights_for([False, True], 5.0))  # attracted after tau
    assert after == pytest.approx(np.array([[-3.0, 13.0], [1.8, 2.6]]))


def test_total_force_needs_four_forces():
    with pytest.raises(FieldError, match="four forces"):
        total_force([np.zeros((1, 2))] * 3, weights_for([False], -1.0))


def test_the_weights_alone_set_the_balance_whatever_the_distances():
    # the frontier 10 m away pulls with 0.01, the teammate 1 m away pushes with 1: unit
    # directions make the sum 3 (1, 0) - (0, 1) all the same, as in the authors' code
    particle = np.zeros((1, 2))
    f1 = frontier_attraction(particle, np.array([[10.0, 0.0]]), np.array([0]))
    f2 = cooperative_force(particle, np.array([[0.0, 1.0]]), 1.0)
    f3 = obstacle_repulsion(particle, np.array([[5.0, 5.0]]), CONFIG.obstacle_influence_radius)
    f4 = task_attraction(particle, particle, np.array([False]))
    assert np.hypot(*f1[0]) == pytest.approx(0.01, rel=1e-3) and f3.tolist() == [[0.0, 0.0]]
    weights = weights_for([False], -CONFIG.teammate_weight)  # before tau: (3, -1)
    total = total_force([unit_directions(f) for f in (f1, f2, f3, f4)], weights)
    assert total == pytest.approx(np.array([[3.0, -1.0]]))


def test_propagation_moves_at_speed_along_the_force():
    particles = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])
    forces = np.array([[3.0, 4.0], [0.0, 0.0], [-1e-3, 0.0]])
    moved = propagate_particles(particles, forces, np.array([1.0, 1.0, 2.0]), dt=0.5)
    assert moved[0] == pytest.approx([0.3, 0.4])
    assert moved[1].tolist() == [1.0, 1.0]  # no force: no motion
    assert moved[2] == pytest.approx([1.0, 2.0])  # direction only, not magnitude


def test_propagation_checks_its_inputs():
    with pytest.raises(FieldError, match="forces"):
        propagate_particles(np.zeros((2, 2)), np.ones((1, 2)), 1.0, 0.5)
    with pytest.raises(FieldError, match="dt"):
        propagate_particles(np.zeros((1, 2)), np.ones((1, 2)), 1.0, -0.5)


def test_particles_descend_toward_their_frontier():
    particles = np.array([[0.0, 0.0]])
    points = np.array([[10.0, 0.0], [10.0, 1.0]])
    none = np.zeros((1, 2))
    weights = weights_for([False], -CONFIG.teammate_weight)
    gaps = []
    for _ in range(15):
        f1 = unit_directions(frontier_attraction(particles, points, np.array([0, 0])))
        total = total_force([f1, none, none, none], weights)
        particles = propagate_particles(particles, total, 1.0, 0.5)
        gaps.append(np.linalg.norm(points.mean(axis=0) - particles[0]))
    assert np.all(np.diff(gaps) == pytest.approx(-0.5, abs=0.01))  # straight at it, 0.5 m a step


# --- no NaN or infinity ------------------------------------------------------------------------


def terms(particles, points, owners, beliefs, obstacles, targets, has_task):
    """The four raw terms F1 .. F4, as the planner's straight pulls compute them."""
    return (frontier_attraction(particles, points, owners),
            cooperative_force(particles, beliefs, 1.0),
            obstacle_repulsion(particles, obstacles, CONFIG.obstacle_influence_radius),
            task_attraction(particles, targets, has_task))


def test_coincident_points_give_finite_forces():
    point = np.array([[1.0, 1.0]])
    particles = np.vstack([point, point])
    has_task = np.array([True, False])
    raw = terms(particles, np.vstack([point, point + 1e-12]), np.array([0, 1]),
                np.vstack([point, point + 1e-7]), np.vstack([point, point - 1e-7]),
                np.vstack([point, point]), has_task)
    directions = [unit_directions(term) for term in raw]
    total = total_force(directions, weights_for(has_task, CONFIG.rendezvous_weight_max))
    for component in (*raw, *directions, total):
        assert np.all(np.isfinite(component))
    assert np.all(np.isfinite(propagate_particles(particles, total, 1.0, 1.0)))


coordinates = st.floats(-3.0, 3.0, allow_nan=False).map(lambda value: round(value, 1))


@given(
    arrays(float, (3, 2), elements=coordinates),
    arrays(float, (4, 2), elements=coordinates),
    arrays(float, (3, 2), elements=coordinates),
    st.floats(-5.0, 5.0),
)
def test_forces_are_finite_for_any_coincidences(particles, points, others, teammate_weight):
    # coarse coordinates make coincident particles, frontier points, beliefs and obstacles likely
    has_task = np.array([True, False, True])
    raw = terms(particles, points, np.array([0, 1, 2, 0]), np.vstack([particles[:1], others]),
                np.vstack([points, others]), others, has_task)
    weights = weights_for(has_task, teammate_weight)
    total = total_force([unit_directions(term) for term in raw], weights)
    assert np.all(np.isfinite(total))
    # unit directions: the total is no longer than the sum of the betas' sizes
    assert np.all(np.hypot(*total.T) <= np.abs(weights).sum(axis=1) + 1e-9)
    bound = (EPS / 2) ** (1 / 3) / (1.5 * EPS)  # the maximum of d / (d^3 + eps), at d^3 = eps/2
    assert np.all(np.abs(raw[0]) <= bound)
    assert np.all(np.abs(raw[2]) <= bound)
    moved = propagate_particles(particles, total, np.array([2.0, 1.0, 0.5]), CONFIG.time_step)
    assert np.all(np.isfinite(moved))
    assert np.all(np.hypot(*(moved - particles).T) <= 2.0 * CONFIG.time_step + 1e-9)
