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

Every inverse-cube term divides by ||d||^3 + epsilon (``FieldSettings.softening``) instead of
||d||^3, so coincident points give a zero term and near-coincident ones a bounded term: no NaN
or infinity for any finite input. Terms whose two points coincide (a particle and itself as a
member of C_i) are skipped. All functions are vectorised over P particles, arrays ``(P, 2)``.

>>> settings = FieldSettings()
>>> particles = np.array([[0.0, 0.0]])
>>> forces = total_force(particles, settings, frontier_points=np.array([[2.0, 0.0]]),
...                      frontier_owners=np.array([0]))
>>> forces.total.round(4).tolist()
[[0.25, 0.0]]
>>> propagate_particles(particles, forces.total, speeds=np.array([1.0]), dt=0.5).tolist()
[[0.5, 0.0]]
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points, as_speeds

__all__ = [
    "FieldError",
    "FieldSettings",
    "ParticleForces",
    "cooperative_force",
    "force_weights",
    "frontier_attraction",
    "obstacle_repulsion",
    "propagate_particles",
    "rendezvous_factor",
    "rendezvous_shaping",
    "task_attraction",
    "total_force",
]

_COINCIDENT = 1e-9  # m: closer than this, two points are the same point and the term is skipped
_FORCE_FLOOR = 1e-12  # a total force weaker than this leaves the particle where it is


class FieldError(EpiplanError):
    """Bad input to a potential field function: a shape, a setting or a mismatched index."""


@dataclass(frozen=True)
class FieldSettings:
    """Weights and shapes of the potential field, with the defaults used by the planner.

    - ``frontier_weight`` beta_1 (while no task is queued), 1.0.
    - ``rendezvous_weight`` beta_2, 1.0.
    - ``obstacle_weight`` beta_3, 10.0: well above the frontier weight, so that a particle near a
      known obstacle is pushed off it before it is pulled on (as in the authors' code).
    - ``task_weight`` beta_4 (while a task is queued), 0.1: F4 grows linearly with the distance
      to the task, so the weight is small; an obstacle cell at the edge of the influence radius
      (10 / 1.5^2 = 4.4) still outweighs a task 20 m away (0.1 x 20 = 2).
    - ``obstacle_influence_radius`` 1.5 m: only obstacle cells this close act on a particle.
    - ``rendezvous_threshold`` tau, 5.0 s (the authors' code).
    - ``rendezvous_gain`` 1.0, the bound of h; ``rendezvous_time_scale`` 30.0 s, how fast h
      saturates; ``rendezvous_neutral_band`` 0.0 s, half-width of the interval around tau on
      which h is zero (see :func:`rendezvous_shaping`).
    - ``softening`` epsilon = 1e-3 m^3 in ||d||^3 + epsilon: changes a term by less than 0.1 %
      beyond 1 m and caps it near 53 (at about 8 cm).

    >>> FieldSettings(obstacle_weight=20.0).obstacle_weight
    20.0
    """

    frontier_weight: float = 1.0
    rendezvous_weight: float = 1.0
    obstacle_weight: float = 10.0
    task_weight: float = 0.1
    obstacle_influence_radius: float = 1.5
    rendezvous_threshold: float = 5.0
    rendezvous_gain: float = 1.0
    rendezvous_time_scale: float = 30.0
    rendezvous_neutral_band: float = 0.0
    softening: float = 1e-3

    def __post_init__(self) -> None:
        for field in fields(self):
            value = getattr(self, field.name)
            if not np.isfinite(value) or value < 0:
                raise FieldError(f"FieldSettings.{field.name}: must be finite and >= 0, "
                                 f"got {value}")
        for name in ("frontier_weight", "task_weight", "obstacle_influence_radius",
                     "rendezvous_time_scale", "softening"):
            if getattr(self, name) <= 0:
                raise FieldError(f"FieldSettings.{name}: must be > 0, got {getattr(self, name)}")


@dataclass(frozen=True, eq=False)
class ParticleForces:
    """The four forces ``(P, 2)`` on each particle, their weights ``(P, 4)`` and the total.

    ``total = sum_n weights[:, n] * F_n`` (eq:taskTotalForce).
    """

    frontier: np.ndarray
    rendezvous: np.ndarray
    obstacle: np.ndarray
    task: np.ndarray
    weights: np.ndarray
    total: np.ndarray


def frontier_attraction(
    particles: np.ndarray,
    frontier_points: np.ndarray,
    frontier_owners: np.ndarray,
    softening: float = FieldSettings.softening,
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


def rendezvous_shaping(time_since_communication: float, settings: FieldSettings) -> float:
    """h(t_r, tau) of eq:cooperativeBehavior: gain * tanh(max(|t_r - tau| - band, 0) / scale).

    Continuous, zero at t_r = tau (and on the neutral band around it), increasing in
    |t_r - tau|, bounded by ``settings.rendezvous_gain``.

    >>> rendezvous_shaping(5.0, FieldSettings()), round(rendezvous_shaping(1e6, FieldSettings()), 6)
    (0.0, 1.0)
    """
    gap = abs(time_since_communication - settings.rendezvous_threshold)
    excess = max(gap - settings.rendezvous_neutral_band, 0.0)
    return float(settings.rendezvous_gain * np.tanh(excess / settings.rendezvous_time_scale))


def rendezvous_factor(time_since_communication: float, settings: FieldSettings) -> float:
    """phi_i of eq:cooperativeBehavior: -h(t_r, tau) for t_r < tau, +h(t_r, tau) for t_r >= tau.

    Negative (particles repelled from C_i) before the threshold, zero at it (frontier
    attraction only), positive (rendezvous) after it.

    >>> settings = FieldSettings(rendezvous_threshold=5.0)
    >>> [np.sign(rendezvous_factor(t, settings)) for t in (0.0, 5.0, 60.0)]
    [np.float64(-1.0), np.float64(0.0), np.float64(1.0)]
    """
    if not np.isfinite(time_since_communication) or time_since_communication < 0:
        raise FieldError(
            f"rendezvous_factor: time since communication must be finite and >= 0, "
            f"got {time_since_communication}"
        )
    shaping = rendezvous_shaping(time_since_communication, settings)
    return -shaping if time_since_communication < settings.rendezvous_threshold else shaping


def cooperative_force(
    particles: np.ndarray,
    common_beliefs: np.ndarray,
    factor: float,
    softening: float = FieldSettings.softening,
) -> np.ndarray:
    """F2 of eq:cooperativeBehavior: phi_i * sum_k (c_k - p)/||c_k - p||^3 over C_i.

    ``common_beliefs`` ``(K, 2)`` holds the positions c_k; a c_k at the particle itself (the
    particle is a member of C_i) is skipped. ``factor`` is phi_i (:func:`rendezvous_factor`).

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
    influence_radius: float = FieldSettings.obstacle_influence_radius,
    softening: float = FieldSettings.softening,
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


def force_weights(has_task: np.ndarray, settings: FieldSettings) -> np.ndarray:
    """The betas ``(P, 4)`` of eq:taskTotalForce with the task switching rule.

    beta_1 = 0 and beta_4 > 0 for a particle whose queue is non-empty, beta_1 > 0 and
    beta_4 = 0 otherwise (section "Obstacle Avoidance & Task Completion"); beta_2 and beta_3
    are the settings' weights.

    >>> force_weights(np.array([True, False]), FieldSettings()).tolist()
    [[0.0, 1.0, 10.0, 0.1], [1.0, 1.0, 10.0, 0.0]]
    """
    mask = np.asarray(has_task, dtype=bool).reshape(-1)
    weights = np.empty((mask.size, 4))
    weights[:, 0] = np.where(mask, 0.0, settings.frontier_weight)
    weights[:, 1] = settings.rendezvous_weight
    weights[:, 2] = settings.obstacle_weight
    weights[:, 3] = np.where(mask, settings.task_weight, 0.0)
    return weights


def total_force(
    particles: np.ndarray,
    settings: FieldSettings,
    frontier_points: np.ndarray | None = None,
    frontier_owners: np.ndarray | None = None,
    common_beliefs: np.ndarray | None = None,
    time_since_communication: float = 0.0,
    obstacle_points: np.ndarray | None = None,
    task_targets: np.ndarray | None = None,
    has_task: np.ndarray | None = None,
) -> ParticleForces:
    """Every force of eq:taskTotalForce on the particles ``(P, 2)``, weighted and summed.

    Missing inputs contribute nothing: no frontier (F1 = 0), no common belief set (F2 = 0), no
    known obstacles (F3 = 0), no task queued (F4 = 0 and beta_1 > 0). The rendezvous factor
    phi_i comes from ``time_since_communication`` (:func:`rendezvous_factor`).

    >>> forces = total_force(np.zeros((1, 2)), FieldSettings(),
    ...                      task_targets=np.array([[3.0, 4.0]]), has_task=np.array([True]))
    >>> forces.total.round(6).tolist(), forces.weights[0, 0]
    ([[0.3, 0.4]], np.float64(0.0))
    """
    positions = _as_points(particles, "particles")
    count = positions.shape[0]
    zero = np.zeros_like(positions)
    if frontier_points is None:
        frontier = zero
    else:
        if frontier_owners is None and count != 1:
            raise FieldError(f"total_force: frontier_owners is needed for {count} particles")
        owners = np.zeros(len(frontier_points)) if frontier_owners is None else frontier_owners
        frontier = frontier_attraction(positions, frontier_points, owners, settings.softening)
    if common_beliefs is None:
        rendezvous = zero
    else:
        factor = rendezvous_factor(time_since_communication, settings)
        rendezvous = cooperative_force(positions, common_beliefs, factor, settings.softening)
    if obstacle_points is None:
        obstacle = zero
    else:
        obstacle = obstacle_repulsion(
            positions, obstacle_points, settings.obstacle_influence_radius, settings.softening
        )
    if task_targets is not None and has_task is None:
        raise FieldError("total_force: task_targets needs has_task (which particles have a task)")
    mask = np.zeros(count, dtype=bool)
    if has_task is not None:
        mask = _as_mask(has_task, count, "has_task")
    task = zero if task_targets is None else task_attraction(positions, task_targets, mask)
    weights = force_weights(mask, settings)
    total = (
        weights[:, 0:1] * frontier
        + weights[:, 1:2] * rendezvous
        + weights[:, 2:3] * obstacle
        + weights[:, 3:4] * task
    )
    return ParticleForces(frontier, rendezvous, obstacle, task, weights, total)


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
