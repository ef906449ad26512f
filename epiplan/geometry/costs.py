"""Cost matrices Lambda ``(|F|, N)`` of the frontier assignment (eq:gapProb) and of the task
auction: traversal times from each particle or robot to each point.

They need numpy alone (the grid path lengths of ``astar``, and with them scipy.ndimage, are
imported by the function that uses them), so a user of costs, such as ``epiplan.tasks``, never
loads a solver; :mod:`epiplan.geometry.assignment` re-exports them.

>>> import numpy as np
>>> traversal_time_costs(np.array([[3.0, 4.0]]), np.zeros((1, 2)), 5.0)
array([[1.]])
"""

from __future__ import annotations

import numpy as np

from epiplan.errors import AssignmentError
from epiplan.geometry.conventions import as_points, as_speeds

__all__ = ["DEFAULT_SPEED_FLOOR", "grid_traversal_time_costs", "traversal_time_costs"]

DEFAULT_SPEED_FLOOR = 1e-3
"""Speed (m/s) below which a particle counts as this slow when costs are traversal times."""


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
    frontier = as_points(points, "traversal_time_costs: points", AssignmentError)
    particles = as_points(positions, "traversal_time_costs: positions", AssignmentError)
    speed_array = as_speeds(speeds, particles.shape[0], "traversal_time_costs", AssignmentError)
    if not speed_floor > 0:
        raise AssignmentError(f"traversal_time_costs: speed_floor must be > 0, got {speed_floor}")
    offsets = frontier[:, None, :] - particles[None, :, :]
    return np.hypot(offsets[..., 0], offsets[..., 1]) / np.maximum(speed_array, speed_floor)


def grid_traversal_time_costs(
    points: np.ndarray,
    positions: np.ndarray,
    speeds: np.ndarray | float,
    traversable: np.ndarray,
    resolution: float = 0.5,
    speed_floor: float = DEFAULT_SPEED_FLOOR,
) -> np.ndarray:
    """Cost matrix Lambda ``(|F|, N)`` by grid path length: the option to Euclidean distance.

    ``lambda_zk = L(p_k, s_z) / max(v_k, speed_floor)`` with L the grid path length on the
    ``traversable`` mask (``astar.grid_path_lengths``: A*'s moves, finite for points beside
    obstacles and for unreachable points). Pass the result as ``costs`` to
    :func:`assign_frontiers`.

    >>> free = np.ones((2, 2), dtype=bool)
    >>> grid_traversal_time_costs(np.array([[0.75, 0.25]]), np.array([[0.25, 0.25]]), 0.5, free)
    array([[1.]])
    """
    frontier = as_points(points, "grid_traversal_time_costs: points", AssignmentError)
    particles = as_points(positions, "grid_traversal_time_costs: positions", AssignmentError)
    speed_array = as_speeds(speeds, particles.shape[0], "grid_traversal_time_costs",
                            AssignmentError)
    if not speed_floor > 0:
        raise AssignmentError(
            f"grid_traversal_time_costs: speed_floor must be > 0, got {speed_floor}"
        )
    from epiplan.geometry.astar import grid_path_lengths

    lengths = grid_path_lengths(traversable, particles, frontier, resolution=resolution)
    return lengths.T / np.maximum(speed_array, speed_floor)
