"""Artificial potential field that propagates the particles: eq:taskTotalForce and its terms.

The total force on particle p_ij,b is F = beta_1 F1 + beta_2 F2 + beta_3 F3 + beta_4 F4
(eq:taskTotalForce), with

- F1, attraction to the particle's assigned frontier points (eq:gotofront);
- F2, cooperative rendezvous toward the common belief set C_i, signed by phi_i
  (eq:cooperativeBehavior): repulsion before the rendezvous threshold tau, attraction after;
- F3, repulsion from the commonly known obstacles near the particle (eq:avoidobstacles, with the
  sign turned: see :func:`obstacle_repulsion`);
- F4, attraction to the first queued task, with the switching rule of section "Obstacle
  Avoidance & Task Completion": beta_1 = 0 and beta_4 > 0 while the queue is non-empty,
  beta_1 > 0 and beta_4 = 0 otherwise (:func:`force_weights`).

As in the authors' code, every term enters the sum as a unit direction (:func:`unit_directions`)
before its weight, so the weights alone set the balance whatever the map's scale;
:func:`total_force` is that one sum, and :func:`propagate_particles` moves each particle a step
along it. The planner's particles (``epiplan.planner.particles``) use exactly these functions.

Every inverse-cube term divides by ||d||^3 + epsilon (:data:`SOFTENING`) instead of ||d||^3,
so coincident points give a zero term and near-coincident ones a bounded term: no NaN or
infinity for any finite input. Terms whose two points coincide (a particle and itself as a
member of C_i) are skipped. All functions are vectorised over P particles, arrays ``(P, 2)``.

>>> particles = np.array([[0.0, 0.0]])
>>> pull = frontier_attraction(particles, np.array([[2.0, 0.0]]), np.array([0]))
>>> weights = force_weights(np.array([False]), 3.0, 1.0, 10.0, 3.0)
>>> total = total_force([unit_directions(pull), np.zeros((1, 2)), np.zeros((1, 2)),
...                      np.zeros((1, 2))], weights)
>>> total.tolist(), propagate_particles(particles, total, speeds=np.array([1.0]), dt=0.5).tolist()
([[3.0, 0.0]], [[0.5, 0.0]])
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points, as_speeds

__all__ = [
    "SOFTENING",
    "FieldError",
    "cooperative_force",
    "force_weights",
    "frontier_attraction",
    "obstacle_repulsion",
    "propagate_particles",
    "task_attraction",
    "total_force",
    "unit_directions",
]

SOFTENING = 1e-3
"""epsilon in ||d||^3 + epsilon, m^3: changes a term by less than 0.1 % beyond 1 m and caps it
near 53 (at about 8 cm)."""

_COINCIDENT = 1e-9  # m: closer than this, two points are the same point and the term is skipped
_FORCE_FLOOR = 1e-12  # a vector shorter than this has no direction (a zero unit vector)


class FieldError(EpiplanError):
    """Bad input to a potential field function: a shape, a weight or a mismatched index."""


def frontier_attraction(
    particles: np.ndarray,
    frontier_points: np.ndarray,
    frontier_owners: np.ndarray,
    softening: float = SOFTENING,
) -> np.ndarray:
    """F1 of eq:gotofront: the mean of (s_z - p)/||s_z - p||^3 over the particle's points.

    ``frontier_owners[z]`` is the particle owning point z (its GAP share), or -1 for a point
    owned by none of these particles. A particle without points feels no F1.

    >>> frontier_attraction(np.array([[0.0, 0.0], [5.0, 5.0]]),
    ...                     np.array([[1.0, 0.0], [0.0, 2.0]]), np.array([0, 0]), 0.0).tolist()
    [[0.5, 0.125], [0.0, 0.0]]
    """
    positions = _as_points(particles, "particles")
    points = _as_points(frontier_points, "frontier_points")
    given = np.asarray(frontier_owners).reshape(-1)
    owners = given.astype(np.intp)
    if given.size and not np.array_equal(owners, given):
        raise FieldError("frontier_attraction: owners must be whole particle indices (or -1)")
    if owners.shape[0] != points.shape[0]:
        raise FieldError(
            f"frontier_attraction: {points.shape[0]} points but {owners.shape[0]} owners"
        )
    if np.any((owners < -1) | (owners >= positions.shape[0])):
        raise FieldError(
            f"frontier_attraction: owners must lie in [-1, {positions.shape[0]}), got {owners}"
        )
    owned = owners >= 0
    owners, points = owners[owned], points[owned]
    terms = _inverse_cube_terms(points - positions[owners], softening)
    count = positions.shape[0]
    sums = np.stack(
        [np.bincount(owners, weights=terms[:, axis], minlength=count) for axis in (0, 1)], axis=1
    )
    sizes = np.bincount(owners, minlength=count)
    return sums / np.maximum(sizes, 1)[:, None]


def cooperative_force(
    particles: np.ndarray,
    common_beliefs: np.ndarray,
    factor: float,
    softening: float = SOFTENING,
) -> np.ndarray:
    """F2 of eq:cooperativeBehavior: phi_i * sum_k (c_k - p)/||c_k - p||^3 over C_i.

    ``common_beliefs`` ``(K, 2)`` holds the positions c_k; a c_k at the particle itself (the
    particle is a member of C_i) is skipped. ``factor`` is phi_i (the planner's schedule).

    >>> cooperative_force(np.array([[0.0, 0.0]]), np.array([[0.0, 0.0], [2.0, 0.0]]), 1.0, 0.0)
    array([[0.25, 0.  ]])
    """
    positions = _as_points(particles, "particles")
    beliefs = _as_points(common_beliefs, "common_beliefs")
    terms = _inverse_cube_terms(beliefs[None, :, :] - positions[:, None, :], softening)
    return factor * terms.sum(axis=1)


def obstacle_repulsion(
    particles: np.ndarray,
    obstacle_points: np.ndarray,
    influence_radius: float = 1.5,
    softening: float = SOFTENING,
) -> np.ndarray:
    """F3: the mean of (p - s_o)/||s_o - p||^3 over known obstacle cells within the radius.

    eq:avoidobstacles as printed, (s_o - p)/||s_o - p||^3, points toward the obstacle; an
    avoidance force must point away, so this is its negative (repulsion). The set O is the
    commonly known occupied cells ``(M, 2)`` (cell centres) within ``influence_radius`` of the
    particle, and the mean divides by that set's size; a particle with none near feels no F3.

    >>> obstacle_repulsion(np.array([[0.0, 0.0]]), np.array([[1.0, 0.0], [9.0, 0.0]]),
    ...                    influence_radius=2.0, softening=0.0).tolist()
    [[-1.0, 0.0]]
    """
    positions = _as_points(particles, "particles")
    obstacles = _as_points(obstacle_points, "obstacle_points")
    offsets = obstacles[None, :, :] - positions[:, None, :]
    distances = np.hypot(offsets[..., 0], offsets[..., 1])
    near = distances <= influence_radius
    terms = _inverse_cube_terms(offsets, softening) * near[..., None]
    return 0.0 - terms.sum(axis=1) / np.maximum(near.sum(axis=1), 1)[:, None]


def task_attraction(
    particles: np.ndarray, task_targets: np.ndarray, has_task: np.ndarray
) -> np.ndarray:
    """F4 = Q_ij,b[1] - p_ij,b: pull toward the first queued task; zero without a queued task.

    ``task_targets`` ``(P, 2)`` holds each particle's first queued task (any finite value where
    ``has_task`` is false). Section "Obstacle Avoidance & Task Completion".

    >>> task_attraction(np.array([[1.0, 1.0], [0.0, 0.0]]), np.array([[4.0, 5.0], [0.0, 0.0]]),
    ...                 np.array([True, False])).tolist()
    [[3.0, 4.0], [0.0, 0.0]]
    """
    positions = _as_points(particles, "particles")
    targets = _as_points(task_targets, "task_targets")
    mask = _as_mask(has_task, positions.shape[0], "has_task")
    if targets.shape != positions.shape:
        raise FieldError(f"task_attraction: targets {targets.shape}, particles {positions.shape}")
    return (targets - positions) * mask[:, None]


def unit_directions(vectors: np.ndarray) -> np.ndarray:
    """Each row of ``vectors`` ``(P, 2)`` scaled to length 1 (zero where it is shorter than
    1e-12: no direction).

    >>> unit_directions(np.array([[3.0, 4.0], [0.0, 0.0]])).tolist()
    [[0.6, 0.8], [0.0, 0.0]]
    """
    norms = np.hypot(vectors[:, 0], vectors[:, 1])
    return np.divide(vectors, norms[:, None], out=np.zeros_like(vectors),
                     where=norms[:, None] > _FORCE_FLOOR)


def force_weights(has_task: np.ndarray, frontier_weight: float, teammate_weight: float,
                  obstacle_weight: float, task_weight: float) -> np.ndarray:
    """The betas ``(P, 4)`` of eq:taskTotalForce with the task switching rule.

    beta_1 = 0 and beta_4 > 0 for a particle whose queue is non-empty, beta_1 > 0 and
    beta_4 = 0 otherwise (section "Obstacle Avoidance & Task Completion"); beta_2 (phi_i's
    weight, negative for repulsion) and beta_3 are the same for every particle.

    >>> force_weights(np.array([True, False]), 3.0, -1.0, 10.0, 3.0).tolist()
    [[0.0, -1.0, 10.0, 3.0], [3.0, -1.0, 10.0, 0.0]]
    """
    mask = np.asarray(has_task, dtype=bool).reshape(-1)
    weights = np.empty((mask.size, 4))
    weights[:, 0] = np.where(mask, 0.0, frontier_weight)
    weights[:, 1] = teammate_weight
    weights[:, 2] = obstacle_weight
    weights[:, 3] = np.where(mask, task_weight, 0.0)
    return weights


def total_force(directions: Sequence[np.ndarray], weights: np.ndarray) -> np.ndarray:
    """eq:taskTotalForce: sum_n beta_n F_n over the four unit directions ``(F1, F2, F3, F4)``,
    each ``(P, 2)``, with the betas ``weights`` ``(P, 4)`` (:func:`force_weights`).

    >>> total_force([np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]]), np.zeros((1, 2)),
    ...              np.zeros((1, 2))], np.array([[3.0, -1.0, 10.0, 0.0]])).tolist()
    [[3.0, -1.0]]
    """
    if len(directions) != 4:
        raise FieldError(f"total_force: four forces F1 .. F4, got {len(directions)}")
    frontier, teammates, obstacles, task = directions
    return (weights[:, 0:1] * frontier + weights[:, 1:2] * teammates
            + weights[:, 2:3] * obstacles + weights[:, 3:4] * task)


def propagate_particles(
    particles: np.ndarray, forces: np.ndarray, speeds: np.ndarray | float, dt: float
) -> np.ndarray:
    """Next particle positions: a step of speed * dt along the direction of the total force.

    Only the direction of the force is used, at the particle's behaviour speed. The step is not
    capped by the force magnitude: the inverse-square terms make that magnitude depend on the
    scale of the map (a frontier 10 m away pulls with 0.01), so a cap would stall particles far
    from their frontier. A particle in a vanishing field (|F| below 1e-12) stays put.

    >>> propagate_particles(np.zeros((2, 2)), np.array([[0.0, 3.0], [0.0, 0.0]]), 2.0, 0.5)
    array([[0., 1.],
           [0., 0.]])
    """
    positions = _as_points(particles, "particles")
    force_array = _as_points(forces, "forces")
    if force_array.shape != positions.shape:
        raise FieldError(f"propagate_particles: forces {force_array.shape}, "
                         f"particles {positions.shape}")
    speed_array = as_speeds(speeds, positions.shape[0], "propagate_particles", FieldError)
    if not (np.isfinite(dt) and dt >= 0):
        raise FieldError(f"propagate_particles: dt must be finite and >= 0, got {dt}")
    magnitude = np.hypot(force_array[:, 0], force_array[:, 1])
    moving = magnitude > _FORCE_FLOOR
    direction = np.zeros_like(force_array)
    direction[moving] = force_array[moving] / magnitude[moving, None]
    return positions + (speed_array * dt)[:, None] * direction


def _inverse_cube_terms(offsets: np.ndarray, softening: float) -> np.ndarray:
    """d / (||d||^3 + epsilon) for each offset d ``(..., 2)``, zero where d is (nearly) zero."""
    distances = np.hypot(offsets[..., 0], offsets[..., 1])
    scale = np.divide(
        1.0, distances**3 + softening, out=np.zeros_like(distances), where=distances > _COINCIDENT
    )
    return offsets * scale[..., None]


def _as_points(points: np.ndarray, name: str) -> np.ndarray:
    return as_points(points, name, FieldError)


def _as_mask(mask: np.ndarray, count: int, name: str) -> np.ndarray:
    array = np.asarray(mask, dtype=bool).reshape(-1)
    if array.shape[0] != count:
        raise FieldError(f"{name}: expected {count} flags, got {array.shape[0]}")
    return array
