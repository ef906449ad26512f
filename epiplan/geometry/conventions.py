"""The array conventions every geometry, world and task function shares, and their checks.

- Metres, x to the right, y up, origin at the map's lower-left corner; angles in radians from
  the x axis, counter-clockwise.
- Points travel as ``(N, 2)`` float arrays of ``[x, y]`` rows; a single point may be given as
  ``(2,)``. Poses are ``[x, y, theta]`` arrays ``(3,)``.
- Grid arrays are indexed ``[iy, ix]``; cells travel as ``(N, 2)`` integer arrays of
  ``[iy, ix]`` rows, and cell ``(iy, ix)`` has centre ``((ix + 0.5) r, (iy + 0.5) r)`` at
  resolution r (``occupancy.cell_centers`` and ``occupancy.points_to_cells`` convert).

The checks turn a malformed array into the calling module's own error with a message naming
the function and the argument, instead of a numpy error or a silently reshaped array (a pose
array ``(N, 3)`` is not ``3N / 2`` points).

>>> as_points([1.0, 2.0], "demo: point").tolist()
[[1.0, 2.0]]
>>> as_points(np.zeros((2, 3)), "demo: positions")
Traceback (most recent call last):
...
epiplan.errors.EpiplanError: demo: positions: expected (N, 2) points [x, y], got shape (2, 3)
"""

from __future__ import annotations

import numpy as np

from epiplan.errors import EpiplanError

__all__ = ["as_pose", "as_points", "as_speeds"]


def as_points(
    values: np.ndarray, where: str, error: type[EpiplanError] = EpiplanError
) -> np.ndarray:
    """Finite float points ``(N, 2)`` from ``(N, 2)`` rows, one ``(2,)`` point, or an empty array.

    Raises ``error`` naming ``where`` for any other shape or a NaN or infinite coordinate.

    >>> as_points(np.zeros(0), "demo").shape
    (0, 2)
    """
    array = np.asarray(values, dtype=float)
    if array.shape in ((0,), (0, 2)):
        return array.reshape(0, 2)
    if array.shape == (2,):
        array = array.reshape(1, 2)
    if array.ndim != 2 or array.shape[1] != 2:
        raise error(f"{where}: expected (N, 2) points [x, y], got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise error(f"{where}: coordinates must be finite")
    return array


def as_pose(values: np.ndarray, where: str, error: type[EpiplanError] = EpiplanError) -> np.ndarray:
    """A finite float pose ``[x, y, theta]`` of shape ``(3,)``, else ``error`` naming ``where``.

    >>> as_pose([1, 2, 0.5], "demo").tolist()
    [1.0, 2.0, 0.5]
    """
    array = np.asarray(values, dtype=float)
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise error(f"{where}: expected a finite pose [x, y, theta], got {values!r}")
    return array


def as_speeds(
    values: np.ndarray | float, count: int, where: str, error: type[EpiplanError] = EpiplanError
) -> np.ndarray:
    """Speeds ``(count,)``: one value for all or one each, finite and non-negative.

    >>> as_speeds(2.0, 3, "demo").tolist()
    [2.0, 2.0, 2.0]
    """
    array = np.asarray(values, dtype=float)
    if array.ndim > 1 or array.size not in (1, count):
        raise error(f"{where}: expected one speed or {count}, got shape {array.shape}")
    if not (np.all(np.isfinite(array)) and np.all(array >= 0)):
        raise error(f"{where}: speeds must be finite and >= 0, got {values!r}")
    return np.broadcast_to(array.reshape(-1), (count,))
