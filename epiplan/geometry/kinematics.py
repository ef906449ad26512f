"""Unicycle kinematics as pure functions: one step, and roll-outs of command sequences.

The robots of the paper's simulations are unicycles, x' = v cos(theta), y' = v sin(theta),
theta' = omega. Under a constant command (v, omega) held for dt seconds the robot follows a
circular arc of radius v / omega (a segment when omega = 0); :func:`unicycle_step` integrates
that arc exactly, so a controller that plans with it and a simulator that moves with it agree to
rounding. Poses are float arrays ``[x, y, theta]`` (metres, radians); every function broadcasts
over leading dimensions.

>>> unicycle_step(np.array([0.0, 0.0, 0.0]), 1.0, 0.0, 2.0).tolist()
[2.0, 0.0, 0.0]
"""

from __future__ import annotations

import numpy as np

from epiplan.errors import EpiplanError

__all__ = ["KinematicsError", "unicycle_rollout", "unicycle_step", "wrap_angle"]


class KinematicsError(EpiplanError):
    """A pose or a command array of the wrong shape."""


def wrap_angle(angle: np.ndarray | float) -> np.ndarray:
    """The angle brought into ``[-pi, pi)``, elementwise.

    >>> float(wrap_angle(3 * np.pi / 2)) == -np.pi / 2
    True
    """
    return (np.asarray(angle, dtype=float) + np.pi) % (2 * np.pi) - np.pi


def unicycle_step(
    pose: np.ndarray, v: np.ndarray | float, omega: np.ndarray | float, dt: np.ndarray | float
) -> np.ndarray:
    """Pose after holding speed ``v`` and turn rate ``omega`` for ``dt`` seconds (exact arc).

    The chord of the arc has length v dt sin(omega dt / 2) / (omega dt / 2) and points along the
    mid-way heading theta + omega dt / 2; ``np.sinc`` evaluates the ratio without a special case
    at omega = 0. The heading is wrapped into ``[-pi, pi)``. ``dt`` may be an array too (poses
    after several durations of one command, as the controller's roll-outs use).

    >>> unicycle_step(np.array([0.0, 0.0, 0.0]), 1.0, np.pi / 2, 1.0).round(6).tolist()
    [0.63662, 0.63662, 1.570796]
    """
    state = np.asarray(pose, dtype=float)
    if state.shape[-1:] != (3,):
        raise KinematicsError(f"unicycle_step: a pose is [x, y, theta], got shape {state.shape}")
    turn = np.asarray(omega, dtype=float) * dt
    chord = np.asarray(v, dtype=float) * dt * np.sinc(turn / (2 * np.pi))
    heading = state[..., 2] + 0.5 * turn
    x = state[..., 0] + chord * np.cos(heading)
    y = state[..., 1] + chord * np.sin(heading)
    theta = wrap_angle(state[..., 2] + turn)
    return np.stack(np.broadcast_arrays(x, y, theta), axis=-1)


def unicycle_rollout(
    pose: np.ndarray, speeds: np.ndarray, turn_rates: np.ndarray, dt: float
) -> np.ndarray:
    """Poses ``(..., H, 3)`` after each of H steps of the command sequences ``(..., H)``.

    Step h holds ``(speeds[..., h], turn_rates[..., h])`` for ``dt`` seconds from the pose
    reached by the previous steps; every sequence starts at ``pose``.

    >>> unicycle_rollout(np.zeros(3), np.ones((1, 3)), np.zeros((1, 3)), 0.5)[0, :, 0].tolist()
    [0.5, 1.0, 1.5]
    """
    speed_array, rate_array = np.broadcast_arrays(
        np.asarray(speeds, dtype=float), np.asarray(turn_rates, dtype=float)
    )
    if speed_array.ndim < 1:
        raise KinematicsError("unicycle_rollout: commands need a last (horizon) axis")
    start = np.asarray(pose, dtype=float)
    if start.shape != (3,):
        raise KinematicsError(f"unicycle_rollout: a pose is [x, y, theta], got {start.shape}")
    poses = np.empty((*speed_array.shape, 3))
    current = np.broadcast_to(start, (*speed_array.shape[:-1], 3))
    for step in range(speed_array.shape[-1]):
        current = unicycle_step(current, speed_array[..., step], rate_array[..., step], dt)
        poses[..., step, :] = current
    return poses
