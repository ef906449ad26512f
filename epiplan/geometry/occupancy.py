"""Occupancy grid of the map M, frontier set F and grid line of sight.

The paper (Preliminaries, "Notation & Communication") partitions the environment into cells,
updates the occupancy map M by recursive Bayesian estimation as the robots observe unexplored
cells, and defines the frontier set F as the explored cells adjacent to unknown cells. This module
is that map, kept as log-odds so that one observation is one addition.

The conventions are those of ``epiplan.geometry.conventions``: metres, x to the right, y up,
origin at the map's lower-left corner; grid arrays indexed ``[iy, ix]``, the cell ``(iy, ix)``
centred at ``((ix + 0.5) * resolution, (iy + 0.5) * resolution)``; cells as ``(N, 2)`` integer
``[iy, ix]`` rows, points as ``(N, 2)`` float ``[x, y]`` rows (frontier points and occupied
points are cell centres). This module holds the one pair of conversions between them,
:func:`cell_centers` and :func:`points_to_cells`.

>>> grid = OccupancyGrid(width=2.0, height=1.0)
>>> grid.shape
(2, 4)
>>> grid.integrate_scan([0.25, 0.25], [[1.6, 0.25]], [True])
>>> grid.states()[0].tolist()  # free, free, free, occupied
[0, 0, 0, 1]
>>> grid.frontier_points().tolist()  # free cells 4-adjacent to the unknown row above
[[0.25, 0.25], [0.75, 0.25], [1.25, 0.25]]
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from scipy import ndimage

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points

__all__ = [
    "CellState",
    "FrontierClusters",
    "GridError",
    "OccupancyGrid",
    "OccupancySettings",
    "apply_observations",
    "cell_centers",
    "classify_cells",
    "cluster_frontiers",
    "frontier_mask",
    "grid_shape",
    "line_of_sight_on_grid",
    "log_odds",
    "points_to_cells",
    "probability",
    "scan_cells",
    "traverse_segments",
]

_TINY = 1e-9
_NUDGE = 1e-6  # fraction of a cell by which a hit point is pushed past the surface


class GridError(EpiplanError):
    """Bad input to a grid function: a resolution, probability, shape or array out of range."""


class CellState(IntEnum):
    """Classification of a cell by its occupancy probability (see ``classify_cells``)."""

    FREE = 0
    OCCUPIED = 1
    UNKNOWN = 2


@dataclass(frozen=True)
class OccupancySettings:
    """Every constant of the occupancy grid, with the defaults of the paper's simulations.

    Attributes:
        resolution: cell side in metres (0.5 m: the paper's 50 m x 50 m map is 100 x 100 cells).
        hit_probability: p(occupied | the beam ended in the cell), 0.86.
        miss_probability: p(occupied | the beam crossed the cell), 0.14.
        prior_probability: p(occupied) before any observation, 0.5.
        min_probability, max_probability: clamp of the posterior (0.12 and 0.97, OctoMap's
            defaults), so a cell can change its class after a bounded number of contrary
            observations (a moving obstacle, a bad beam).
        free_threshold: a cell is free when its probability is at most this (0.35).
        occupied_threshold: a cell is occupied when its probability is at least this (0.65);
            in between it is unknown. With the defaults one observation classifies a cell.
    """

    resolution: float = 0.5
    hit_probability: float = 0.86
    miss_probability: float = 0.14
    prior_probability: float = 0.5
    min_probability: float = 0.12
    max_probability: float = 0.97
    free_threshold: float = 0.35
    occupied_threshold: float = 0.65

    def __post_init__(self) -> None:
        if not self.resolution > 0:
            raise GridError(
                f"OccupancySettings.resolution: must be positive, got {self.resolution}"
            )
        for name in (
            "hit_probability",
            "miss_probability",
            "prior_probability",
            "min_probability",
            "max_probability",
            "free_threshold",
            "occupied_threshold",
        ):
            value = getattr(self, name)
            if not 0.0 < value < 1.0:
                raise GridError(f"OccupancySettings.{name}: must lie in (0, 1), got {value}")
        if not self.miss_probability < self.prior_probability < self.hit_probability:
            raise GridError(
                "OccupancySettings: need miss_probability < prior_probability < hit_probability, "
                f"got {self.miss_probability}, {self.prior_probability}, {self.hit_probability}"
            )
        if not self.min_probability <= self.prior_probability <= self.max_probability:
            raise GridError(
                "OccupancySettings: the prior must lie inside the clamp "
                f"[{self.min_probability}, {self.max_probability}], got {self.prior_probability}"
            )
        if not self.free_threshold < self.occupied_threshold:
            raise GridError(
                "OccupancySettings: need free_threshold < occupied_threshold, "
                f"got {self.free_threshold} and {self.occupied_threshold}"
            )

    @property
    def prior_log_odds(self) -> float:
        """Log-odds of the prior: the value of every cell before it is observed."""
        return float(log_odds(self.prior_probability))

    @property
    def hit_increment(self) -> float:
        """What one hit adds to a cell's log-odds: logit(hit) - logit(prior)."""
        return float(log_odds(self.hit_probability)) - self.prior_log_odds

    @property
    def miss_increment(self) -> float:
        """What one miss adds to a cell's log-odds: logit(miss) - logit(prior) (negative)."""
        return float(log_odds(self.miss_probability)) - self.prior_log_odds

    @property
    def log_odds_bounds(self) -> tuple[float, float]:
        """The clamp of the log-odds, from ``min_probability`` and ``max_probability``."""
        return float(log_odds(self.min_probability)), float(log_odds(self.max_probability))


def log_odds(probability_value: np.ndarray | float) -> np.ndarray:
    """Log-odds ``log(p / (1 - p))`` of a probability, elementwise.

    >>> float(log_odds(0.5))
    0.0
    """
    p = np.asarray(probability_value, dtype=float)
    return np.log(p) - np.log1p(-p)


def probability(log_odds_value: np.ndarray | float) -> np.ndarray:
    """Probability ``1 / (1 + exp(-l))`` of a log-odds value, elementwise (inverse of log_odds).

    >>> round(float(probability(log_odds(0.86))), 12)
    0.86
    """
    value = np.asarray(log_odds_value, dtype=float)
    return 0.5 * (1.0 + np.tanh(0.5 * value))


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
        cells = _as_cells(array, "cell_centers: cells")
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


def _as_cells(cells: np.ndarray, where: str) -> np.ndarray:
    """Cells ``(N, 2)`` of whole ``[iy, ix]`` indices (a single ``(2,)`` cell allowed)."""
    values = as_points(cells, f"{where} [iy, ix]", GridError)
    rows = values.astype(np.intp)
    if not np.array_equal(rows, values):
        raise GridError(f"{where}: cell indices [iy, ix] must be whole numbers")
    return rows


def _segment_points(
    starts: np.ndarray, ends: np.ndarray, where: str
) -> tuple[np.ndarray, np.ndarray]:
    """End points ``(N, 2)`` and start points broadcast to them (one start may serve all)."""
    ends_array = as_points(ends, f"{where}: ends", GridError)
    starts_array = as_points(starts, f"{where}: starts", GridError)
    if len(starts_array) not in (1, len(ends_array)):
        raise GridError(f"{where}: {len(starts_array)} starts for {len(ends_array)} ends")
    return ends_array, np.broadcast_to(starts_array, ends_array.shape)


def _inside(cells: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Mask of the ``[iy, ix]`` rows that index a cell of a grid of this shape."""
    return (
        (cells[:, 0] >= 0)
        & (cells[:, 0] < shape[0])
        & (cells[:, 1] >= 0)
        & (cells[:, 1] < shape[1])
    )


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
    hit[tuple(hit_cells[_inside(hit_cells, shape)].T)] = True
    miss = np.zeros(shape, dtype=bool)
    miss[tuple(crossed[_inside(crossed, shape)].T)] = True
    miss &= ~hit
    return np.argwhere(miss), np.argwhere(hit)


def apply_observations(
    log_odds_grid: np.ndarray,
    hit_cells: np.ndarray,
    miss_cells: np.ndarray,
    settings: OccupancySettings = OccupancySettings(),
    out: np.ndarray | None = None,
) -> np.ndarray:
    """One recursive Bayesian update in log-odds: ``l <- clamp(l + logit(p_z) - logit(prior))``.

    ``p_z`` is ``hit_probability`` for the hit cells and ``miss_probability`` for the miss cells
    (each an ``(N, 2)`` ``[iy, ix]`` array; a cell listed twice in one array counts once). Writes
    into ``out`` when given (it may be ``log_odds_grid`` itself), else returns a new array.

    >>> grid = np.zeros((1, 2))
    >>> updated = apply_observations(grid, np.array([[0, 0]]), np.array([[0, 1]]))
    >>> np.round(updated, 4).tolist()
    [[1.8153, -1.8153]]
    """
    result = np.array(log_odds_grid, dtype=float) if out is None else out
    if out is not None and out is not log_odds_grid:
        result[...] = log_odds_grid
    for cells, increment in (
        (hit_cells, settings.hit_increment),
        (miss_cells, settings.miss_increment),
    ):
        rows = _as_cells(cells, "apply_observations: cells")
        if not _inside(rows, result.shape).all():
            raise GridError(f"apply_observations: a cell lies outside the grid {result.shape}")
        result[rows[:, 0], rows[:, 1]] += increment
    low, high = settings.log_odds_bounds
    np.clip(result, low, high, out=result)
    return result


def classify_cells(
    log_odds_grid: np.ndarray,
    settings: OccupancySettings = OccupancySettings(),
) -> np.ndarray:
    """``CellState`` codes (int8): free at probability <= free_threshold, occupied at >=
    occupied_threshold, unknown in between.

    >>> classify_cells(np.array([[-2.0, 0.0, 2.0]])).tolist()
    [[0, 2, 1]]
    """
    values = np.asarray(log_odds_grid, dtype=float)
    states = np.full(values.shape, CellState.UNKNOWN, dtype=np.int8)
    states[values <= log_odds(settings.free_threshold)] = CellState.FREE
    states[values >= log_odds(settings.occupied_threshold)] = CellState.OCCUPIED
    return states


def _structure(connectivity: int) -> np.ndarray:
    """The 3x3 neighbourhood of 4- or 8-adjacency."""
    if connectivity not in (4, 8):
        raise GridError(f"connectivity: must be 4 or 8, got {connectivity}")
    return ndimage.generate_binary_structure(2, 1 if connectivity == 4 else 2)


def frontier_mask(states: np.ndarray, connectivity: int = 4) -> np.ndarray:
    """The frontier set F: free cells adjacent to an unknown cell (Preliminaries).

    Adjacency is 4 (edge-sharing; the default, so a frontier cell touches the unknown region
    along a side the lidar can see through) or 8 (also corner-sharing). Occupied cells are never
    frontier cells, and the outside of the map is not unknown.

    >>> F, O, U = CellState.FREE, CellState.OCCUPIED, CellState.UNKNOWN
    >>> frontier_mask(np.array([[F, F, U], [F, O, U]])).astype(int).tolist()
    [[0, 1, 0], [0, 0, 0]]
    """
    cells = np.asarray(states)
    if cells.ndim != 2:
        raise GridError(f"frontier_mask: states must be 2-D, got shape {cells.shape}")
    unknown_near = ndimage.binary_dilation(
        cells == CellState.UNKNOWN, structure=_structure(connectivity)
    )
    return (cells == CellState.FREE) & unknown_near


@dataclass(frozen=True, eq=False)
class FrontierClusters:
    """Connected groups of frontier cells.

    Attributes:
        labels: ``(ny, nx)`` int array, 0 off the frontier, cluster ``k`` labelled ``k + 1``.
        sizes: ``(K,)`` number of cells of each cluster.
        centroids: ``(K, 2)`` mean of each cluster's cell centres (may lie off the frontier).
        representatives: ``(K, 2)`` centre of the member cell nearest to each centroid, a goal
            that is always a free frontier cell.
    """

    labels: np.ndarray
    sizes: np.ndarray
    centroids: np.ndarray
    representatives: np.ndarray


def cluster_frontiers(
    frontier: np.ndarray, resolution: float = 0.5, connectivity: int = 8, min_size: int = 1
) -> FrontierClusters:
    """Group frontier cells into connected components (8-adjacent by default) and summarise them.

    Clusters with fewer than ``min_size`` cells are dropped. Clusters are numbered in the order of
    their first cell in row-major order.

    >>> mask = np.array([[1, 1, 0, 0], [0, 0, 0, 1]], dtype=bool)
    >>> clusters = cluster_frontiers(mask, resolution=1.0)
    >>> clusters.sizes.tolist(), clusters.centroids.tolist()
    ([2, 1], [[1.0, 0.5], [3.5, 1.5]])
    """
    mask = np.asarray(frontier, dtype=bool)
    labels, count = ndimage.label(mask, structure=_structure(connectivity))
    sizes = np.bincount(labels.ravel(), minlength=count + 1)[1:]
    kept = np.flatnonzero(sizes >= min_size)
    relabel = np.zeros(count + 1, dtype=labels.dtype)
    relabel[kept + 1] = np.arange(1, len(kept) + 1)
    labels = relabel[labels]
    members = np.argwhere(labels > 0)
    member_labels = labels[members[:, 0], members[:, 1]] - 1
    points = cell_centers(members, resolution)
    sizes = sizes[kept]
    sums = np.stack(
        [np.bincount(member_labels, points[:, axis], minlength=len(kept)) for axis in (0, 1)],
        axis=1,
    )
    centroids = sums / np.maximum(sizes, 1)[:, None]
    distance = np.linalg.norm(points - centroids[member_labels], axis=1)
    order = np.lexsort((distance, member_labels))
    _, first = np.unique(member_labels[order], return_index=True)
    representatives = points[order[first]].reshape(-1, 2)
    return FrontierClusters(labels, sizes, centroids, representatives)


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
    tested = _inside(cells, grid.shape) & (cells != first).any(axis=1) & (cells != last).any(axis=1)
    hit = np.zeros(len(cells), dtype=bool)
    hit[tested] = grid[cells[tested, 0], cells[tested, 1]]
    return np.bincount(segment_ids[hit], minlength=len(ends_array)) == 0


class OccupancyGrid:
    """One robot's occupancy map M: a log-odds array over a width x height rectangle.

    Mutable on purpose: a robot's map changes every control step, so ``integrate_scan`` updates
    it in place; ``copy`` and ``merged_with`` give new grids.
    """

    def __init__(
        self,
        width: float = 50.0,
        height: float = 50.0,
        settings: OccupancySettings = OccupancySettings(),
        log_odds_grid: np.ndarray | None = None,
    ) -> None:
        self.width = float(width)
        self.height = float(height)
        self.settings = settings
        self.shape = grid_shape(self.width, self.height, settings.resolution)
        if log_odds_grid is None:
            self.log_odds = np.full(self.shape, settings.prior_log_odds)
        else:
            values = np.array(log_odds_grid, dtype=float)
            if values.shape != self.shape:
                raise GridError(
                    f"OccupancyGrid: log-odds shape {values.shape} does not match the grid "
                    f"{self.shape} of a {width} x {height} m map at {settings.resolution} m"
                )
            self.log_odds = values

    @property
    def resolution(self) -> float:
        """Cell side in metres."""
        return self.settings.resolution

    def copy(self) -> OccupancyGrid:
        """An independent grid with the same settings and values."""
        return OccupancyGrid(self.width, self.height, self.settings, self.log_odds)

    def integrate_cells(self, hit_cells: np.ndarray, miss_cells: np.ndarray) -> None:
        """Apply one Bayesian observation (see ``apply_observations``) to this grid in place."""
        apply_observations(self.log_odds, hit_cells, miss_cells, self.settings, out=self.log_odds)

    def integrate_scan(self, origins: np.ndarray, endpoints: np.ndarray, hits: np.ndarray) -> None:
        """Integrate one lidar scan (beam origins, end points, hit flags; see ``scan_cells``)."""
        misses, hit_cells = scan_cells(origins, endpoints, hits, self.shape, self.resolution)
        self.integrate_cells(hit_cells, misses)

    def probabilities(self) -> np.ndarray:
        """Occupancy probability of every cell."""
        return probability(self.log_odds)

    def states(self) -> np.ndarray:
        """``CellState`` code of every cell (see ``classify_cells``)."""
        return classify_cells(self.log_odds, self.settings)

    def free_mask(self) -> np.ndarray:
        """Boolean grid of the free cells."""
        return self.states() == CellState.FREE

    def occupied_mask(self) -> np.ndarray:
        """Boolean grid of the occupied cells."""
        return self.states() == CellState.OCCUPIED

    def unknown_mask(self) -> np.ndarray:
        """Boolean grid of the unknown cells (the unexplored cells M_u)."""
        return self.states() == CellState.UNKNOWN

    def frontier_mask(self, connectivity: int = 4) -> np.ndarray:
        """Boolean grid of the frontier set F (see the module function ``frontier_mask``)."""
        return frontier_mask(self.states(), connectivity)

    def frontier_points(self, connectivity: int = 4) -> np.ndarray:
        """Centres ``(N, 2)`` of the frontier cells, the points s_z of eq:gotofront."""
        return cell_centers(self.frontier_mask(connectivity), self.resolution)

    def occupied_points(self) -> np.ndarray:
        """Centres ``(N, 2)`` of the occupied cells: obstacle points s_o of eq:avoidobstacles."""
        return cell_centers(self.occupied_mask(), self.resolution)

    def boundary_points(self) -> np.ndarray:
        """Centres ``(2 (nx + ny) + 4, 2)`` of the ring of cells just outside the map.

        The map's edge is a wall the lidar's hits beyond the grid never mark (``scan_cells``
        drops them); add these points to the known obstacles so the tracking controller keeps
        the robot on the map and F3 (eq:avoidobstacles) keeps particles off the edge.

        >>> OccupancyGrid(1.0, 0.5).boundary_points()[:3].tolist()
        [[-0.25, -0.25], [0.25, -0.25], [0.75, -0.25]]
        """
        rows, cols = self.shape
        ring = np.ones((rows + 2, cols + 2), dtype=bool)
        ring[1:-1, 1:-1] = False
        return cell_centers(np.argwhere(ring) - 1, self.resolution)

    def cell_centers(self, cells_or_mask: np.ndarray) -> np.ndarray:
        """Centres of cells of this grid (see the module function ``cell_centers``)."""
        return cell_centers(cells_or_mask, self.resolution)

    def points_to_cells(self, points: np.ndarray) -> np.ndarray:
        """Cells of this grid holding the points, clipped into the grid."""
        return points_to_cells(points, self.resolution, self.shape)

    def merged_with(self, other: OccupancyGrid) -> OccupancyGrid:
        """The map two robots share when they meet: per cell, the more confident of the two.

        The cell whose log-odds lies further from the prior wins; at equal distance the more
        occupied one (caution). That is the maximum of a total order on the values, so merging
        is commutative, associative and idempotent: robots that exchange maps in any order end
        with the same map (the same commonly known obstacles), and maps exchanged again and
        again never count an observation twice, unlike adding log-odds.
        """
        if other.shape != self.shape or other.settings != self.settings:
            raise GridError(
                f"OccupancyGrid.merged_with: grids differ (shapes {self.shape} and {other.shape})"
            )
        prior = self.settings.prior_log_odds
        mine_weight = np.abs(self.log_odds - prior)
        other_weight = np.abs(other.log_odds - prior)
        mine = (mine_weight > other_weight) | (
            (mine_weight == other_weight) & (self.log_odds >= other.log_odds)
        )
        merged = np.where(mine, self.log_odds, other.log_odds)
        return OccupancyGrid(self.width, self.height, self.settings, merged)
