"""Particle tracking: a receding-horizon controller with a safety filter (section "Particle
Tracking").

A robot tracks its empathy particle (or, while a task is queued, the task) with unicycle
dynamics. Each control step, :func:`track_particle` rolls out a fixed set of candidate command
sequences over a short horizon (a first command from a fine grid, then a second command from a
coarse grid held to the end of the horizon), scores each by its discounted mean distance to the
target, plus a soft penalty for coming within the clearance of a known obstacle and a hard one
when the whole swept path of the sequence (checked continuously, not only at its sampled poses)
enters a known obstacle, and applies the first command of the best sequence whose first step is
admissible. The discount favours progress now over the same progress later, so the controller
does not keep postponing a move that its coarse later commands can only make in full; where
standing now and moving later still scores best (beside an obstacle, where every move now
overshoots toward it, a fixed point of the receding horizon), a robot farther than
``arrival_tolerance`` from its target turns in place to face it instead.

Known obstacles are occupied-cell centres ``(N, 2)``; each blocks the disc of radius
``obstacle_radius`` around it (by default half a 0.5 m cell's diagonal, so the disc covers the
cell). The safety filter (:func:`first_step_clearance`) bounds the distance from the whole swept
arc of the first step to every known obstacle: for a turning arc, the distance from a point to
its turning circle where the point's bearing from the circle's centre falls within the arc's
angular span, else to the nearer end of the arc (exact, less 1 nm for rounding); for a straight
or nearly straight one (a turn below 1 microradian), the distance to its chord less its sagitta.
A first command is admissible when that bound is at least min(obstacle_radius, current
clearance). A zero-speed command (stop or turn in place) sweeps no area and is always
admissible, and the speed grid always contains 0, so a command is always found; hence a robot
that starts clear of the known obstacles never enters one, and a robot that finds itself inside
a newly discovered one never moves deeper (by more than 10 nm: every arc starts at the current
clearance, and one that moves away must not lose that tie to rounding, or the robot could only
turn in place). The guarantee is for a robot that holds each command for ``time_step``
seconds and moves by the same exact arcs (``kinematics.unicycle_step``).

>>> command = track_particle(np.array([0.0, 0.0, 0.0]), np.array([5.0, 0.0]), np.zeros((0, 2)))
>>> command.linear_speed, command.turn_rate
(2.0, 0.0)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from epiplan.errors import EpiplanError
from epiplan.geometry.arcs import swept_distances
from epiplan.geometry.conventions import as_points, as_pose
from epiplan.geometry.kinematics import unicycle_step

__all__ = [
    "TrackingCommand",
    "TrackingError",
    "TrackingSettings",
    "filter_command",
    "first_step_clearance",
    "track_particle",
]

_HARD_PENALTY = 1e3  # added to a sequence whose swept path enters an obstacle disc
_TIE = 1e-8  # m: an arc that starts at the current clearance ties with it (arcs.ROUNDING)


class TrackingError(EpiplanError):
    """Bad input to the tracking controller: a shape or a setting out of range."""


@dataclass(frozen=True)
class TrackingSettings:
    """Limits, horizon and sampling of the controller, with documented defaults.

    - ``time_step`` 0.25 s: control period, the time each command is held.
    - ``horizon_steps`` 8: steps per rolled-out sequence (2 s ahead).
    - ``max_speed`` 2.0 m/s (the paper's robots; its fastest particle moves at 2 m/s) and
      ``max_turn_rate`` 1.5 rad/s: the unicycle's limits; speeds range over [0, max_speed] (no
      reversing), turn rates over [-max, max].
    - ``speed_samples`` 5, ``turn_samples`` 11: grid of first commands (55 candidates).
    - ``follow_speed_samples`` 3, ``follow_turn_samples`` 5: grid of the command held for the
      rest of the horizon (15 per first command, 825 sequences in all).
    - ``obstacle_radius`` 0.3536 m: radius of the disc each known occupied-cell centre blocks
      (half a 0.5 m cell's diagonal; add the robot's body radius for a robot of some size).
    - ``clearance`` 0.3 m: desired margin beyond that disc, enforced softly over the horizon
      with weight ``clearance_weight`` 10.0 (per m^2 of intrusion, per pose).
    - ``discount`` 0.8: weight gamma^h of the distance after step h + 1 in the tracking cost.
    - ``arrival_tolerance`` 0.25 m: farther than this from the target the robot never stands
      still (it turns in place instead; see :func:`track_particle`).

    >>> TrackingSettings(max_speed=1.0).max_speed
    1.0
    """

    time_step: float = 0.25
    horizon_steps: int = 8
    max_speed: float = 2.0
    max_turn_rate: float = 1.5
    speed_samples: int = 5
    turn_samples: int = 11
    follow_speed_samples: int = 3
    follow_turn_samples: int = 5
    obstacle_radius: float = 0.5 * 0.5 * np.sqrt(2.0)
    clearance: float = 0.3
    clearance_weight: float = 10.0
    discount: float = 0.8
    arrival_tolerance: float = 0.25

    def __post_init__(self) -> None:
        for name in ("time_step", "max_speed", "obstacle_radius"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise TrackingError(f"TrackingSettings.{name}: must be finite and > 0, got {value}")
        for name in ("max_turn_rate", "clearance", "clearance_weight", "arrival_tolerance"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0):
                raise TrackingError(f"TrackingSettings.{name}: must be finite and >= 0, "
                                    f"got {value}")
        if not 0 < self.discount <= 1:
            raise TrackingError(
                f"TrackingSettings.discount: must lie in (0, 1], got {self.discount}"
            )
        for name in ("horizon_steps", "speed_samples", "turn_samples", "follow_speed_samples",
                     "follow_turn_samples"):
            value = getattr(self, name)
            if not (isinstance(value, int) and value >= 1):
                raise TrackingError(f"TrackingSettings.{name}: must be an integer >= 1, "
                                    f"got {value}")
        if self.speed_samples < 2:
            raise TrackingError("TrackingSettings.speed_samples: need at least 2 (0 and max)")


@dataclass(frozen=True, eq=False)
class TrackingCommand:
    """The command to apply now, and what the controller expects from its sequence.

    ``predicted_poses`` ``(H, 3)`` are the poses of the chosen sequence; ``cost`` its score;
    ``filtered`` is true when the safety filter ruled out a better-scoring first command.
    """

    linear_speed: float
    turn_rate: float
    predicted_poses: np.ndarray
    cost: float
    filtered: bool


def first_step_clearance(
    pose: np.ndarray,
    speeds: np.ndarray | float,
    turn_rates: np.ndarray | float,
    dt: float,
    obstacles: np.ndarray | cKDTree,
    search_radius: float,
) -> np.ndarray:
    """Lower bound on the distance from the arc swept by each command to the known obstacles.

    Each command ``(speeds[c], turn_rates[c])`` is held ``dt`` seconds from ``pose``, any speed
    (reversing included) and any turn rate (loops of more than a full circle included); see the
    module docstring for the bound, exact for turning arcs and for a zero-speed command.
    Obstacles farther than ``search_radius`` from every swept point are ignored, so the bound is
    ``inf`` when none is near.

    >>> first_step_clearance(np.zeros(3), [0.0, 1.0], [0.0, 0.0], 1.0, np.array([[2.0, 0.0]]), 5.0)
    array([2., 1.])
    >>> # a full loop of radius 1 / (2 pi) round (0, 0.159): it comes within 0.68 m of (0, 1)
    >>> first_step_clearance(np.zeros(3), [1.0], [2 * np.pi], 1.0, np.array([[0.0, 1.0]]), 5.0)
    array([0.68169011])
    """
    start = _as_pose(pose)
    speed_array, rate_array = _as_commands(speeds, turn_rates)
    if not (np.isfinite(dt) and dt >= 0):
        raise TrackingError(f"first_step_clearance: dt must be finite and >= 0, got {dt}")
    tree = _as_tree(obstacles)
    # every point of an arc lies within its length |v| dt of its start
    reach = float(np.max(np.abs(speed_array), initial=0.0)) * dt + search_radius
    nearby = _points_near(tree, start[:2], reach)
    if nearby.shape[0] == 0:
        return np.full(speed_array.shape, np.inf)
    starts = np.broadcast_to(start, (speed_array.size, 3))
    return swept_distances(starts, speed_array, rate_array, dt, nearby).min(axis=1)


def filter_command(
    pose: np.ndarray,
    linear_speed: float,
    turn_rate: float,
    obstacles: np.ndarray | cKDTree,
    settings: TrackingSettings | None = None,
) -> tuple[float, float]:
    """The command if its first step is admissible, else a turn in place at the same rate.

    Admissible: the arc swept in ``settings.time_step`` keeps at least min(obstacle_radius,
    current clearance) from every known obstacle centre (:func:`first_step_clearance`), for any
    speed (reversing included) and any turn rate. Turning in place is always admissible. Use
    this on commands from any other source (a path follower, a user); the guarantee holds when
    the robot then holds the command for ``time_step`` seconds, not longer. The command is not
    clipped to the settings' limits.

    >>> filter_command(np.zeros(3), 1.0, 0.5, np.array([[0.5, 0.0]]))
    (0.0, 0.5)
    """
    config = settings or TrackingSettings()
    tree = _as_tree(obstacles)
    start = _as_pose(pose)
    _as_commands(linear_speed, turn_rate)
    clearances = first_step_clearance(
        start, [0.0, linear_speed], [0.0, turn_rate], config.time_step, tree,
        config.obstacle_radius,
    )
    if clearances[1] >= min(config.obstacle_radius, clearances[0] - _TIE):
        return float(linear_speed), float(turn_rate)
    return 0.0, float(turn_rate)


def track_particle(
    pose: np.ndarray,
    target: np.ndarray,
    obstacles: np.ndarray | cKDTree,
    settings: TrackingSettings | None = None,
    constraint: Callable[[np.ndarray], np.ndarray] | None = None,
) -> TrackingCommand:
    """One receding-horizon step toward ``target``, the tracked particle (or queued task).

    ``target`` is a point ``(2,)`` or its predicted positions ``(H, 2)`` over the horizon.
    ``obstacles`` are the known occupied-cell centres ``(N, 2)`` or a ``cKDTree`` of them.
    The command returned is always admissible for the safety filter (module docstring).
    ``constraint``, if given, maps the poses ``(C, 3)`` after each first command to a violation
    ``(C,)`` (at most 0 where the command is acceptable, as for the connectivity filter of the
    connected baseline): the best admissible command with no violation is chosen, else the
    admissible one of least violation.

    >>> settings = TrackingSettings()
    >>> wall = np.array([[1.0, y] for y in np.arange(-2.0, 2.1, 0.5)])
    >>> command = track_particle(np.array([0.2, 0.0, 0.0]), np.array([3.0, 0.0]), wall, settings)
    >>> command.linear_speed < settings.max_speed  # the wall blocks full speed ahead
    True
    """
    config = settings or TrackingSettings()
    start = _as_pose(pose)
    goals = _as_targets(target, config.horizon_steps)
    tree = _as_tree(obstacles)
    first_speeds, first_rates = _command_grid(config.speed_samples, config.turn_samples, config)
    follow_speeds, follow_rates = _command_grid(
        config.follow_speed_samples, config.follow_turn_samples, config
    )
    dt = config.time_step
    first_poses = unicycle_step(start, first_speeds, first_rates, dt)
    elapsed = dt * np.arange(1, config.horizon_steps)
    later_poses = unicycle_step(
        first_poses[:, None, None, :],
        follow_speeds[None, :, None],
        follow_rates[None, :, None],
        elapsed[None, None, :],
    )
    first_count, follow_count = first_speeds.size, follow_speeds.size
    poses = np.concatenate(
        (np.broadcast_to(first_poses[:, None, None, :], (first_count, follow_count, 1, 3)),
         later_poses),
        axis=2,
    )
    # the known obstacles any sequence can reach: every swept point is within the path length
    nearby = _points_near(
        tree, start[:2], config.max_speed * dt * config.horizon_steps + config.obstacle_radius
    )
    current = float(np.min(np.linalg.norm(nearby - start[:2], axis=1), initial=np.inf))
    # no entering, or no going deeper (an arc that starts at the current clearance ties with it)
    threshold = min(config.obstacle_radius, current - _TIE)
    if nearby.shape[0]:
        starts = np.broadcast_to(start, (first_count, 3))
        clearances = swept_distances(starts, first_speeds, first_rates, dt, nearby).min(axis=1)
    else:
        clearances = np.full(first_count, np.inf)
    costs = _sequence_costs(poses, follow_speeds, follow_rates, goals, tree, nearby, threshold,
                            config)
    best_follow = np.argmin(costs, axis=1)
    best_costs = costs[np.arange(first_count), best_follow]
    admissible = clearances >= threshold  # zero-speed commands always are
    if constraint is not None:
        violation = np.asarray(constraint(first_poses), dtype=float)
        satisfied = admissible & (violation <= 0)
        if satisfied.any():
            admissible = satisfied
        else:
            least = np.min(np.where(admissible, violation, np.inf))
            admissible &= violation <= least
    chosen = int(np.argmin(np.where(admissible, best_costs, np.inf)))
    filtered = bool(best_costs[chosen] > best_costs.min())
    if first_speeds[chosen] == 0 and first_rates[chosen] == 0 and (
            facing := _facing(start, goals[0], float(best_costs[chosen]), filtered, config)):
        return facing
    return TrackingCommand(float(first_speeds[chosen]), float(first_rates[chosen]),
                           poses[chosen, best_follow[chosen]].copy(), float(best_costs[chosen]),
                           filtered)


def _facing(start: np.ndarray, goal: np.ndarray, cost: float, filtered: bool,
            settings: TrackingSettings) -> TrackingCommand | None:
    """A turn in place toward ``goal`` for a robot whose best command is to stand, unless it
    is within the arrival tolerance: standing is a fixed point of the receding horizon (beside
    an obstacle each step would postpone the move its later commands make)."""
    offset = goal - start[:2]
    if np.hypot(*offset) <= settings.arrival_tolerance:
        return None
    error = np.angle(np.exp(1j * (np.arctan2(offset[1], offset[0]) - start[2])))
    rate = float(np.clip(error / settings.time_step, -settings.max_turn_rate,
                         settings.max_turn_rate))
    steps = settings.horizon_steps
    turned = unicycle_step(np.broadcast_to(start, (steps, 3)), np.zeros(steps),
                           np.full(steps, rate), settings.time_step * np.arange(1, steps + 1))
    return TrackingCommand(0.0, rate, turned, cost, filtered)


def _command_grid(
    speed_count: int, turn_count: int, settings: TrackingSettings
) -> tuple[np.ndarray, np.ndarray]:
    """Flattened grid of (speed, turn rate), speeds from 0 upward, 0 rad/s included when odd."""
    speeds = np.linspace(0.0, settings.max_speed, speed_count)
    rates = np.linspace(-settings.max_turn_rate, settings.max_turn_rate, turn_count)
    speed_grid, rate_grid = np.meshgrid(speeds, rates, indexing="ij")
    return speed_grid.ravel(), rate_grid.ravel()


def _sequence_costs(
    poses: np.ndarray,
    follow_speeds: np.ndarray,
    follow_rates: np.ndarray,
    goals: np.ndarray,
    tree: cKDTree,
    nearby: np.ndarray,
    threshold: float,
    settings: TrackingSettings,
) -> np.ndarray:
    """Cost ``(C1, C2)`` of each sequence, poses ``(C1, C2, H, 3)`` (first command, then follow).

    Discounted mean distance to the goals; a soft penalty per pose within the clearance margin;
    the hard penalty when the follow arc, swept continuously from the first pose, comes closer
    than ``threshold`` to a known obstacle. Sampled poses settle most arcs cheaply (a sampled
    pose too close condemns an arc; any point of an arc lies within half a step's length of a
    sampled pose, so poses that far clear certify it); the rest are checked exactly.
    """
    positions = poses[..., :2]
    offsets = positions - goals
    weights = settings.discount ** np.arange(positions.shape[-2])
    distances = np.hypot(offsets[..., 0], offsets[..., 1])
    costs = distances @ (weights / weights.sum())
    if tree.n == 0:
        return costs
    margin = settings.obstacle_radius + settings.clearance
    half_steps = 0.5 * np.abs(follow_speeds) * settings.time_step
    bound = max(margin, settings.obstacle_radius + float(half_steps.max()))
    nearest, _ = tree.query(positions.reshape(-1, 2), distance_upper_bound=bound)
    nearest = nearest.reshape(positions.shape[:-1])
    costs = costs + settings.clearance_weight * ((margin - np.minimum(nearest, margin)) ** 2).sum(
        axis=-1
    )
    if positions.shape[-2] < 2 or nearby.shape[0] == 0:
        return costs
    closest = nearest.min(axis=-1)
    entering = closest < threshold  # a sampled pose itself is too close
    uncertain = ~entering & (closest - half_steps[None, :] < threshold)
    if uncertain.any():
        first, follow = np.nonzero(uncertain)
        duration = settings.time_step * (positions.shape[-2] - 1)
        swept = swept_distances(poses[first, follow, 0], follow_speeds[follow],
                                 follow_rates[follow], duration, nearby).min(axis=1)
        entering[first, follow] = swept < threshold
    return costs + _HARD_PENALTY * entering


def _points_near(tree: cKDTree, centre: np.ndarray, radius: float) -> np.ndarray:
    """The tree's points within ``radius`` of ``centre``, ``(M, 2)``."""
    if tree.n == 0:
        return np.zeros((0, 2))
    return tree.data[tree.query_ball_point(centre, radius)].reshape(-1, 2)


def _as_pose(pose: np.ndarray) -> np.ndarray:
    return as_pose(pose, "pose", TrackingError)


def _as_commands(
    speeds: np.ndarray | float, turn_rates: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray]:
    try:
        speed_array, rate_array = np.broadcast_arrays(
            np.atleast_1d(np.asarray(speeds, dtype=float)),
            np.atleast_1d(np.asarray(turn_rates, dtype=float)),
        )
    except ValueError as error:
        raise TrackingError(f"command: speeds and turn rates do not broadcast ({error})") from None
    if not (np.all(np.isfinite(speed_array)) and np.all(np.isfinite(rate_array))):
        raise TrackingError(
            f"command: speeds and turn rates must be finite, got {speeds!r}, {turn_rates!r}"
        )
    return speed_array, rate_array


def _as_targets(target: np.ndarray, horizon: int) -> np.ndarray:
    array = np.asarray(target, dtype=float)
    if array.shape == (2,):
        array = np.broadcast_to(array, (horizon, 2))
    if array.shape != (horizon, 2) or not np.all(np.isfinite(array)):
        raise TrackingError(
            f"target: expected a finite point (2,) or positions ({horizon}, 2), got {array.shape}"
        )
    return array


def _as_tree(obstacles: np.ndarray | cKDTree) -> cKDTree:
    if isinstance(obstacles, cKDTree):
        if obstacles.m != 2:
            raise TrackingError(f"obstacles: a tree of {obstacles.m}-D points, expected 2-D")
        return obstacles
    return cKDTree(as_points(obstacles, "obstacles", TrackingError))
