"""Potential field (eq:taskTotalForce): each force by hand, the phases of phi, no NaN."""


import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from epiplan.geometry.fields import (
    FieldError,
    FieldSettings,
    cooperative_force,
    force_weights,
    frontier_attraction,
    obstacle_repulsion,
    propagate_particles,
    rendezvous_factor,
    rendezvous_shaping,
    task_attraction,
    total_force,
)

EPS = FieldSettings().softening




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


def test_phi_has_the_three_phases():
    settings = FieldSettings(rendezvous_threshold=5.0)
    before = [rendezvous_factor(t, settings) for t in (0.0, 2.0, 4.9)]
    after = [rendezvous_factor(t, settings) for t in (5.1, 20.0, 600.0)]
    assert all(phi < 0 for phi in before)  # repel from C_i
    assert rendezvous_factor(5.0, settings) == 0.0  # neutral: frontier only
    assert all(phi > 0 for phi in after)  # attract to C_i
    assert before == sorted(before)  # the repulsion fades toward tau
    assert after == sorted(after)  # the attraction grows after it


def test_phi_is_continuous_and_bounded():
    settings = FieldSettings(rendezvous_gain=2.0)
    tau = settings.rendezvous_threshold
    assert abs(rendezvous_factor(tau - 1e-9, settings)) < 1e-9
    assert abs(rendezvous_factor(tau + 1e-9, settings)) < 1e-9
    times = np.linspace(0.0, 1e5, 2001)
    values = np.array([rendezvous_factor(t, settings) for t in times])
    assert np.all(np.abs(values) <= 2.0)
    assert values[-1] == pytest.approx(2.0)


def test_neutral_band_widens_the_neutral_phase():
    settings = FieldSettings(rendezvous_threshold=10.0, rendezvous_neutral_band=4.0)
    assert rendezvous_factor(6.0, settings) == 0.0
    assert rendezvous_factor(14.0, settings) == 0.0
    assert rendezvous_factor(5.0, settings) < 0 < rendezvous_factor(15.0, settings)


def test_shaping_by_hand():
    settings = FieldSettings(rendezvous_threshold=5.0, rendezvous_time_scale=10.0)
    assert rendezvous_shaping(15.0, settings) == pytest.approx(np.tanh(1.0))
    assert rendezvous_factor(0.0, settings) == pytest.approx(-np.tanh(0.5))


def test_negative_time_is_reported():
    with pytest.raises(FieldError, match="time since communication"):
        rendezvous_factor(-1.0, FieldSettings())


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


# --- F4 and the beta rule ----------------------------------------------------------------------


def test_task_attraction_by_hand():
    force = task_attraction(np.array([[1.0, 2.0]]), np.array([[4.0, -2.0]]), np.array([True]))
    assert force.tolist() == [[3.0, -4.0]]


def test_beta_rule_switches_frontier_for_task():
    settings = FieldSettings(frontier_weight=2.0, task_weight=0.5)
    weights = force_weights(np.array([True, False]), settings)
    assert weights[0, 0] == 0.0 and weights[0, 3] == 0.5  # queue non-empty
    assert weights[1, 0] == 2.0 and weights[1, 3] == 0.0  # queue empty
    assert weights[:, 1].tolist() == [1.0, 1.0] and weights[:, 2].tolist() == [10.0, 10.0]


def test_default_obstacle_weight_is_well_above_frontier_weight():
    settings = FieldSettings()
    assert settings.obstacle_weight >= 5 * settings.frontier_weight


def test_settings_reject_bad_values():
    with pytest.raises(FieldError, match="obstacle_weight"):
        FieldSettings(obstacle_weight=-1.0)
    with pytest.raises(FieldError, match="task_weight"):
        FieldSettings(task_weight=0.0)  # the beta rule needs beta_4 > 0


# --- the total and propagation -------------------------------------------------------------------


def test_total_force_by_hand():
    settings = FieldSettings(
        frontier_weight=1.0, rendezvous_weight=2.0, obstacle_weight=10.0, task_weight=0.1,
        rendezvous_threshold=5.0, rendezvous_time_scale=10.0,
    )
    particles = np.array([[0.0, 0.0], [0.0, 0.0]])
    forces = total_force(
        particles,
        settings,
        frontier_points=np.array([[2.0, 0.0]]),
        frontier_owners=np.array([0]),
        common_beliefs=np.array([[0.0, 1.0]]),
        time_since_communication=15.0,
        obstacle_points=np.array([[-1.0, 0.0]]),
        task_targets=np.array([[0.0, 0.0], [3.0, 4.0]]),
        has_task=np.array([False, True]),
    )
    phi = np.tanh(1.0)
    f1 = np.array([2.0, 0.0]) / (8 + EPS)
    f2 = phi * np.array([0.0, 1.0]) / (1 + EPS)
    f3 = np.array([1.0, 0.0]) / (1 + EPS)
    assert forces.total[0] == pytest.approx(f1 + 2.0 * f2 + 10.0 * f3, rel=1e-12)
    # particle 1 has a task: no frontier force (it owns no point anyway), task force on
    assert forces.total[1] == pytest.approx(2.0 * f2 + 10.0 * f3 + 0.1 * np.array([3.0, 4.0]))
    assert forces.weights[1, 0] == 0.0


def test_total_force_without_inputs_is_zero():
    forces = total_force(np.ones((3, 2)), FieldSettings())
    assert np.all(forces.total == 0.0)


def test_propagation_moves_at_speed_along_the_force():
    particles = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])
    forces = np.array([[3.0, 4.0], [0.0, 0.0], [-1e-3, 0.0]])
    moved = propagate_particles(particles, forces, np.array([1.0, 1.0, 2.0]), dt=0.5)
    assert moved[0] == pytest.approx([0.3, 0.4])
    assert moved[1].tolist() == [1.0, 1.0]  # no force: no motion
    assert moved[2] == pytest.approx([1.0, 2.0])  # direction only, not magnitude


def test_particles_descend_toward_their_frontier():
    settings = FieldSettings()
    particles = np.array([[0.0, 0.0]])
    points = np.array([[10.0, 0.0], [10.0, 1.0]])
    gaps = []
    for _ in range(15):
        forces = total_force(particles, settings, points, np.array([0, 0]))
        particles = propagate_particles(particles, forces.total, 1.0, 0.5)
        gaps.append(np.linalg.norm(points.mean(axis=0) - particles[0]))
    assert np.all(np.diff(gaps) == pytest.approx(-0.5, abs=0.01))  # straight at it, 0.5 m a step


# --- no NaN or infinity ------------------------------------------------------------------------


def test_coincident_points_give_finite_forces():
    point = np.array([[1.0, 1.0]])
    forces = total_force(
        np.vstack([point, point]),
        FieldSettings(),
        frontier_points=np.vstack([point, point + 1e-12]),
        frontier_owners=np.array([0, 1]),
        common_beliefs=np.vstack([point, point + 1e-7]),
        time_since_communication=100.0,
        obstacle_points=np.vstack([point, point - 1e-7]),
        task_targets=np.vstack([point, point]),
        has_task=np.array([True, False]),
    )
    for component in (forces.frontier, forces.rendezvous, forces.obstacle, forces.task,
                      forces.total):
        assert np.all(np.isfinite(component))
    moved = propagate_particles(np.vstack([point, point]), forces.total, 1.0, 1.0)
    assert np.all(np.isfinite(moved))


coordinates = st.floats(-3.0, 3.0, allow_nan=False).map(lambda value: round(value, 1))


@given(
    arrays(float, (3, 2), elements=coordinates),
    arrays(float, (4, 2), elements=coordinates),
    arrays(float, (3, 2), elements=coordinates),
    st.floats(0.0, 100.0),
)
def test_forces_are_finite_for_any_coincidences(particles, points, others, elapsed):
    # coarse coordinates make coincident particles, frontier points, beliefs and obstacles likely
    forces = total_force(
        particles,
        FieldSettings(),
        frontier_points=points,
        frontier_owners=np.array([0, 1, 2, 0]),
        common_beliefs=np.vstack([particles[:1], others]),
        time_since_communication=elapsed,
        obstacle_points=np.vstack([points, others]),
        task_targets=others,
        has_task=np.array([True, False, True]),
    )
    assert np.all(np.isfinite(forces.total))
    bound = (EPS / 2) ** (1 / 3) / (1.5 * EPS)  # the maximum of d / (d^3 + eps), at d^3 = eps/2
    assert np.all(np.abs(forces.frontier) <= bound)
    assert np.all(np.abs(forces.obstacle) <= bound)
