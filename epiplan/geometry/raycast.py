"""Ray casting on the grid: the cells a segment crosses, what a lidar scan observed, and line of
sight through blocked cells.

Exact (no sampling) and vectorised over segments: a segment is cut where it crosses the grid
lines, and each piece of positive length names the cell holding its midpoint.

>>> misses, hits = scan_cells([0.25, 0.25], [[1.5, 0.25]], [True], (1, 4), 0.5)
>>> misses.tolist(), hits.tolist()
([[0, 0], [0, 1], [0, 2]], [[0, 3]])
"""

from __future__ import annotations

import numpy as np

from epiplan.geometry.conventions import as_points
from epiplan.geometry.grid import GridError, inside_grid, points_to_cells

__all__ = ["line_of_sight_on_grid", "scan_cells", "traverse_segments"]

_TINY = 1e-9
_NUDGE = 1e-6  # fraction of a cell by which a hit point is pushed past the surface


def _segment_points(
    starts: np.ndarray, ends: np.ndarray, where: str
) -> tuple[np.ndarray, np.ndarray]:
    """End points ``(N, 2)`` and start points broadcast to them (one start may serve all)."""
    ends_array = as_points(ends, f"{where}: ends", GridError)
    starts_array = as_points(starts, f"{where}: starts", GridError)
    if len(starts_array) not in (1, len(ends_array)):
        raise GridError(f"{where}: {len(starts_array)} starts for {len(ends_array)} ends")
    return ends_array, np.broadcast_to(starts_array, ends_array.shape)


def traverse_segments(
    starts: np.ndarray, ends: np.ndarray, resolution: float = 0.5
) -> tuple[np.ndarray, np.ndarray]:
    """Every cell that each segment ``[start, end)`` passes through, in order along it.

    Exact (no sampling): the segment is cut where it crosses the grid lines, and each piece of
    positive length names the cell that contains its midpoint. A segment through a grid corner
    does not visit the two cells that it only touches. Vectorised over segments; ``starts`` may
    be one point shared by all segments.

    Returns ``(segment_ids, cells)``: for each visited cell the index of its segment and its
    ``[iy, ix]`` (possibly outside any particular grid), grouped by segment.

    >>> ids, cells = traverse_segments([0.2, 0.2], [[1.2, 0.2]], 0.5)
    >>> ids.tolist(), cells.tolist()
    ([0, 0, 0], [[0, 0], [0, 1], [0, 2]])
    """
    ends_array, starts_array = _segment_points(starts, ends, "traverse_segments")
    count = len(ends_array)
    if count == 0:
        return np.zeros(0, dtype=np.intp), np.zeros((0, 2), dtype=np.intp)
    origin = starts_array / resolution
    delta = (ends_array - starts_array) / resolution
    crossings = []
    for axis in (0, 1):
        o, d = origin[:, axis], delta[:, axis]
        span = int(np.ceil(np.abs(d).max() + _TINY)) + 1
        first = np.where(d > 0, np.floor(o) + 1.0, np.ceil(o) - 1.0)
        lines = first[:, None] + np.sign(d)[:, None] * np.arange(span)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = (lines - o[:, None]) / d[:, None]
        crossings.append(np.where((d[:, None] != 0) & (t > 0) & (t < 1), t, 1.0))
    cuts = np.concatenate([np.zeros((count, 1)), *crossings, np.ones((count, 1))], axis=1)
    cuts.sort(axis=1)
    low, high = cuts[:, :-1], cuts[:, 1:]
    keep = high - low > _TINY
    middle = 0.5 * (low + high)
    segment_ids = np.broadcast_to(np.arange(count)[:, None], keep.shape)[keep]
    points = origin[segment_ids] + middle[keep][:, None] * delta[segment_ids]
    cells = np.floor(points[:, ::-1]).astype(np.intp)
    return segment_ids, cells


def scan_cells(
    origins: np.ndarray,
    endpoints: np.ndarray,
    hits: np.ndarray,
    shape: tuple[int, int],
    resolution: float = 0.5,
) -> tuple[np.ndarray, np.ndarray]:
    """The cells a lidar scan observed: ``(miss_cells, hit_cells)``, unique, inside the grid.

    Every cell a beam crosses before its end point is a miss; for a beam that hit something the
    cell just beyond its end point (the obstacle side of the surface) is a hit. A cell that is a
    hit for any beam of the scan is not also a miss, and each cell counts once per scan, so one
    scan is one Bayesian observation per cell. Hits outside the grid (the world's outer wall)
    are dropped. ``origins`` is one point or one per beam.

    >>> misses, hits = scan_cells([0.25, 0.25], [[1.5, 0.25]], [True], (1, 4), 0.5)
    >>> misses.tolist(), hits.tolist()
    ([[0, 0], [0, 1], [0, 2]], [[0, 3]])
    """
    ends, starts = _segment_points(origins, endpoints, "scan_cells")
    hit_mask = np.asarray(hits, dtype=bool).reshape(-1)
    if hit_mask.shape != (len(ends),):
        raise GridError(f"scan_cells: {len(ends)} endpoints but {hit_mask.size} hit flags")
    _, crossed = traverse_segments(starts, ends, resolution)
    direction = ends[hit_mask] - starts[hit_mask]
    length = np.linalg.norm(direction, axis=1, keepdims=True)
    nudge = np.divide(direction, length, out=np.zeros_like(direction), where=length > 0)
    hit_cells = points_to_cells(ends[hit_mask] + nudge * (_NUDGE * resolution), resolution)
    hit = np.zeros(shape, dtype=bool)
    hit[tuple(hit_cells[inside_grid(hit_cells, shape)].T)] = True
    miss = np.zeros(shape, dtype=bool)
    miss[tuple(crossed[inside_grid(crossed, shape)].T)] = True
    miss &= ~hit
    return np.argwhere(miss), np.argwhere(hit)


def line_of_sight_on_grid(
    starts: np.ndarray, ends: np.ndarray, blocked: np.ndarray, resolution: float = 0.5
) -> np.ndarray:
    """For each segment, whether it crosses no blocked cell (vectorised over segments).

    The cells holding the segment's own two end points are not tested (a robot standing in a
    cell that also holds an obstacle edge still sees out of it), and cells outside the grid are
    not blocked.

    >>> wall = np.array([[False, True, False]])
    >>> line_of_sight_on_grid([[0.5, 0.5], [0.5, 0.5]], [[2.5, 0.5], [0.9, 0.5]], wall, 1.0)
    array([False,  True])
    """
    ends_array, starts_array = _segment_points(starts, ends, "line_of_sight_on_grid")
    grid = np.asarray(blocked, dtype=bool)
    segment_ids, cells = traverse_segments(starts_array, ends_array, resolution)
    first = points_to_cells(starts_array, resolution)[segment_ids]
    last = points_to_cells(ends_array, resolution)[segment_ids]
    tested = (
        inside_grid(cells, grid.shape) & (cells != first).any(axis=1) & (cells != last).any(axis=1)
    )
    hit = np.zeros(len(cells), dtype=bool)
    hit[tested] = grid[cells[tested, 0], cells[tested, 1]]
    return np.bincount(segment_ids[hit], minlength=len(ends_array)) == 0
