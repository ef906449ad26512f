"""Grid coordinates: the one pair of conversions between cells and points, and the cell codes.

The conventions are those of ``epiplan.geometry.conventions``: metres, x to the right, y up,
origin at the map's lower-left corner; grid arrays indexed ``[iy, ix]``, the cell ``(iy, ix)``
centred at ``((ix + 0.5) * resolution, (iy + 0.5) * resolution)``; cells as ``(N, 2)`` integer
``[iy, ix]`` rows, points as ``(N, 2)`` float ``[x, y]`` rows. This module holds the one pair of
conversions between them, :func:`cell_centers` and :func:`points_to_cells`, and the codes
(:class:`CellState`) that the occupancy map gives its cells and the frontier reads.

>>> grid_shape(2.0, 1.0, 0.5)
(2, 4)
>>> points_to_cells(cell_centers(np.array([[1, 3]]), 0.5), 0.5).tolist()
[[1, 3]]
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points

__all__ = ["CellState", "GridError", "as_cells", "cell_centers", "grid_shape", "inside_grid",
           "points_to_cells"]

_TINY = 1e-9


class GridError(EpiplanError):
    """Bad input to a grid function: a resolution, probability, shape or array out of range."""


class CellState(IntEnum):
    """Classification of a cell by its occupancy probability (``occupancy.classify_cells``)."""

    FREE = 0
    OCCUPIED = 1
    UNKNOWN = 2


def grid_shape(width: float, height: float, resolution: float = 0.5) -> tuple[int, int]:
    """Shape ``(ny, nx)`` of the grid covering a width x height rectangle (cells may overhang).

    >>> grid_shape(50.0, 50.0, 0.5)
    (100, 100)
    """
    if not (width > 0 and height > 0 and resolution > 0):
        raise GridError(
            f"grid_shape: width, height and resolution must be positive, "
            f"got {width}, {height}, {resolution}"
        )
    return int(np.ceil(height / resolution - _TINY)), int(np.ceil(width / resolution - _TINY))


def cell_centers(cells_or_mask: np.ndarray, resolution: float = 0.5) -> np.ndarray:
    """Centres ``(N, 2)`` in metres of cells given as an ``(N, 2)`` ``[iy, ix]`` array or a mask.

    A boolean 2-D mask gives the centres of its true cells in row-major order.

    >>> cell_centers(np.array([[0, 0], [2, 1]]), 0.5).tolist()
    [[0.25, 0.25], [0.75, 1.25]]
    >>> cell_centers(np.array([[False, True], [False, False]]), 1.0).tolist()
    [[1.5, 0.5]]
    """
    array = np.asarray(cells_or_mask)
    if array.dtype == bool:
        if array.ndim != 2:
            raise GridError(f"cell_centers: a mask must be 2-D, got shape {array.shape}")
        cells = np.argwhere(array).astype(float)
    else:
        cells = as_cells(array, "cell_centers: cells")
    return (cells[:, ::-1] + 0.5) * resolution


def points_to_cells(
    points: np.ndarray, resolution: float = 0.5, shape: tuple[int, int] | None = None
) -> np.ndarray:
    """Cells ``(N, 2)`` ``[iy, ix]`` containing the points ``(N, 2)`` ``[x, y]``.

    With ``shape`` the indices are clipped into the grid (a point on the far edge of the map
    belongs to the last cell); without it they may fall outside.

    >>> points_to_cells(np.array([[0.3, 1.2], [50.0, 0.0]]), 0.5, shape=(100, 100)).tolist()
    [[2, 0], [0, 99]]
    """
    xy = as_points(points, "points_to_cells: points", GridError)
    cells = np.floor(xy[:, ::-1] / resolution).astype(np.intp)
    if shape is not None:
        np.clip(cells, 0, np.asarray(shape, dtype=np.intp) - 1, out=cells)
    return cells


def as_cells(cells: np.ndarray, where: str) -> np.ndarray:
    """Validated cells ``(N, 2)`` of whole ``[iy, ix]`` indices (a single ``(2,)`` cell allowed)."""
    values = as_points(cells, f"{where} [iy, ix]", GridError)
    rows = values.astype(np.intp)
    if not np.array_equal(rows, values):
        raise GridError(f"{where}: cell indices [iy, ix] must be whole numbers")
    return rows


def inside_grid(cells: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Mask of the ``[iy, ix]`` rows that index a cell of a grid of this shape."""
    return (
        (cells[:, 0] >= 0)
        & (cells[:, 0] < shape[0])
        & (cells[:, 1] >= 0)
        & (cells[:, 1] < shape[1])
    )
