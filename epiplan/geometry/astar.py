"""Grid path planning on the occupancy map: A*, distance fields and stagnation detection.

The paper's potential field (eq:taskTotalForce) can trap a particle in a local minimum; "local
minima is avoided using an A* path planner" (Approach, Belief & Empathy Propagation). Here a
``StagnationDetector`` tells when a particle has stopped making progress, ``astar_path`` plans
on the grid, and ``next_waypoint`` / ``path_completed`` let the particle follow the path until
the field works again. ``distance_field`` gives grid path lengths (Dijkstra) for traversal-time
costs such as the GAP's (eq:gapProb) when Euclidean distance is too optimistic, and
``grid_path_lengths`` turns it into finite lengths from particles to frontier points.

Moves are 8-connected on the ``traversable`` mask (cost one cell side, or sqrt 2 diagonally); a
diagonal move needs both cells it cuts past to be traversable, so paths never squeeze between
two blocked cells that touch at a corner. Points are metres (x right, y up); cells ``[iy, ix]``.

>>> free = np.ones((3, 4), dtype=bool)
>>> free[0:2, 1] = False
>>> path = astar_path(free, (0.5, 0.5), (3.5, 0.5), resolution=1.0)
>>> path.cells.tolist()  # no diagonal past the blocked corner at (1, 1)
[[0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 3], [0, 3]]
>>> round(path.length, 6)
6.414214
"""

from __future__ import annotations

import heapq
import math
from collections import deque
from dataclasses import dataclass

import numpy as np
from scipy import ndimage, sparse
from scipy.sparse import csgraph

from epiplan.geometry.conventions import as_points
from epiplan.geometry.grid import GridError, cell_centers, points_to_cells

__all__ = [
    "GridPath",
    "StagnationDetector",
    "astar_path",
    "distance_field",
    "grid_graph",
    "grid_path_lengths",
    "nearest_traversable_cell",
    "next_waypoint",
    "path_completed",
    "sample_field",
    "traversable_mask",
]

_SQRT2 = math.sqrt(2.0)
_ORTHOGONAL = ((-1, 0), (1, 0), (0, -1), (0, 1))
_DIAGONAL = ((-1, -1), (-1, 1), (1, -1), (1, 1))


def traversable_mask(
    occupied: np.ndarray,
    unknown: np.ndarray | None = None,
    *,
    clearance: float = 0.5,
    unknown_traversable: bool = True,
    resolution: float = 0.5,
) -> np.ndarray:
    """Cells a path may use: not within ``clearance`` of an occupied cell, and not unknown
    unless ``unknown_traversable``.

    A cell is blocked when its centre lies within ``clearance`` metres (inclusive) of the centre
    of an occupied cell; the default 0.5 m inflates obstacles by one cell at 0.5 m resolution
    (the four edge neighbours). Unknown cells are traversable by default: the robots of the
    paper plan as if the unexplored space were empty.

    >>> occupied = np.zeros((3, 3), dtype=bool)
    >>> occupied[1, 1] = True
    >>> traversable_mask(occupied, clearance=1.0, resolution=1.0).astype(int).tolist()
    [[1, 0, 1], [0, 0, 0], [1, 0, 1]]
    """
    blocked = np.asarray(occupied, dtype=bool)
    if blocked.ndim != 2:
        raise GridError(f"traversable_mask: occupied must be 2-D, got shape {blocked.shape}")
    if clearance < 0:
        raise GridError(f"traversable_mask: clearance must be non-negative, got {clearance}")
    if blocked.any():
        distance = ndimage.distance_transform_edt(~blocked, sampling=resolution)
        traversable = distance > clearance + 1e-9
    else:
        traversable = np.ones(blocked.shape, dtype=bool)
    if unknown is not None and not unknown_traversable:
        traversable &= ~np.asarray(unknown, dtype=bool)
    return traversable


def nearest_traversable_cell(traversable: np.ndarray, cell: tuple[int, int]) -> tuple[int, int]:
    """The traversable cell nearest (Euclidean, in cells) to ``cell``, itself when traversable.

    >>> nearest_traversable_cell(np.array([[True, False, False]]), (0, 2))
    (0, 0)
    """
    mask = np.asarray(traversable, dtype=bool)
    if not mask.any():
        raise GridError("nearest_traversable_cell: no cell of the grid is traversable")
    iy, ix = int(cell[0]), int(cell[1])
    if mask[iy, ix]:
        return iy, ix
    _, (rows, cols) = ndimage.distance_transform_edt(~mask, return_indices=True)
    return int(rows[iy, ix]), int(cols[iy, ix])


@dataclass(frozen=True, eq=False)
class GridPath:
    """A path on the grid.

    Attributes:
        cells: ``(N, 2)`` ``[iy, ix]`` from start cell to goal cell.
        points: ``(N, 2)`` their centres in metres.
        length: path length in metres (sum of the moves).
    """

    cells: np.ndarray
    points: np.ndarray
    length: float


def _grid_cell(
    traversable: np.ndarray, point: np.ndarray, resolution: float, snap: bool, where: str
) -> tuple[int, int]:
    """The cell holding ``point``, moved to the nearest traversable one when ``snap``."""
    cell = points_to_cells(_one_point(point, where), resolution, traversable.shape)[0]
    if snap:
        return nearest_traversable_cell(traversable, cell)
    return int(cell[0]), int(cell[1])


def astar_path(
    traversable: np.ndarray,
    start: np.ndarray | tuple[float, float],
    goal: np.ndarray | tuple[float, float],
    *,
    resolution: float = 0.5,
    snap: bool = True,
) -> GridPath | None:
    """Shortest 8-connected grid path from the cell of ``start`` to the cell of ``goal`` (points
    in metres) by A* with the octile heuristic; None when the goal cannot be reached.

    The octile distance is exactly the path length on an empty grid, so it is admissible and
    consistent and the path is optimal. With ``snap`` a start or goal in a blocked cell (a robot
    inside the clearance of an obstacle, a frontier beside one) moves to the nearest traversable
    cell; without it such a query has no path. Reachability is checked first on the 4-connected
    components (equivalent here, since a diagonal move needs both side cells free), so an
    unreachable goal costs no search.
    """
    mask = np.asarray(traversable, dtype=bool)
    if mask.ndim != 2:
        raise GridError(f"astar_path: traversable must be 2-D, got shape {mask.shape}")
    _one_point(start, "astar_path: start")
    _one_point(goal, "astar_path: goal")
    if not mask.any():
        return None
    start_cell = _grid_cell(mask, start, resolution, snap, "astar_path: start")
    goal_cell = _grid_cell(mask, goal, resolution, snap, "astar_path: goal")
    if not (mask[start_cell] and mask[goal_cell]):
        return None
    labels, _ = ndimage.label(mask)
    if labels[start_cell] != labels[goal_cell]:
        return None
    rows, cols = mask.shape
    width = cols + 2
    padded = np.zeros((rows + 2, width), dtype=bool)
    padded[1:-1, 1:-1] = mask
    source = (start_cell[0] + 1) * width + start_cell[1] + 1
    target = (goal_cell[0] + 1) * width + goal_cell[1] + 1
    heuristic = _octile_heuristic(padded.shape, (goal_cell[0] + 1, goal_cell[1] + 1),
                                  resolution)
    cost, parent = _search(padded.ravel().tolist(), source, target, heuristic, width,
                           resolution)
    chain = [target]
    while chain[-1] != source:
        chain.append(parent[chain[-1]])
    flat = np.array(chain[::-1])
    cells = np.stack([flat // width - 1, flat % width - 1], axis=1)
    return GridPath(cells, cell_centers(cells, resolution), float(cost[target]))


def _octile_heuristic(shape: tuple[int, int], goal: tuple[int, int], resolution: float
                      ) -> list[float]:
    """The octile distance from every cell of a grid of ``shape`` to ``goal``, flat."""
    across = np.abs(np.arange(shape[1]) - goal[1])
    down = np.abs(np.arange(shape[0]) - goal[0])
    low = np.minimum(down[:, None], across[None, :])
    high = np.maximum(down[:, None], across[None, :])
    return ((high + (_SQRT2 - 1.0) * low) * resolution).ravel().tolist()


def _search(free: list[bool], source: int, target: int, heuristic: list[float], width: int,
            resolution: float) -> tuple[list[float], list[int]]:
    """A* over the flat padded grid ``free`` (rows of ``width``): path costs and parents, the
    search stopping once ``target`` is taken from the queue. A diagonal move needs both side
    cells free."""
    straight_moves = [(dy * width + dx, resolution) for dy, dx in _ORTHOGONAL]
    diagonal_moves = [
        (dy * width + dx, dy * width, dx, resolution * _SQRT2) for dy, dx in _DIAGONAL
    ]
    cost = [math.inf] * len(free)
    parent = [-1] * len(free)
    closed = bytearray(len(free))
    cost[source] = 0.0
    frontier = [(heuristic[source], 0.0, source)]
    while frontier:
        node = heapq.heappop(frontier)[2]
        if closed[node]:
            continue
        if node == target:
            break
        closed[node] = 1
        here = cost[node]
        for offset, step in straight_moves:
            neighbour = node + offset
            if free[neighbour] and not closed[neighbour] and here + step < cost[neighbour]:
                cost[neighbour] = here + step
                parent[neighbour] = node
                heapq.heappush(
                    frontier, (here + step + heuristic[neighbour], -(here + step), neighbour)
                )
        for offset, side_a, side_b, step in diagonal_moves:
            neighbour = node + offset
            if (
                free[neighbour]
                and free[node + side_a]
                and free[node + side_b]
                and not closed[neighbour]
                and here + step < cost[neighbour]
            ):
                cost[neighbour] = here + step
                parent[neighbour] = node
                heapq.heappush(
                    frontier, (here + step + heuristic[neighbour], -(here + step), neighbour)
                )
    return cost, parent


def grid_graph(traversable: np.ndarray, resolution: float = 0.5) -> sparse.csr_matrix:
    """The move graph of ``astar_path`` as a sparse matrix over flat cell indices (row-major).

    Edge weights are metres; the same rules (8-connected, no corner cutting) as A*. Built
    directly in CSR form (the eight neighbour offsets in ascending order), with no sort.
    """
    mask = np.asarray(traversable, dtype=bool)
    rows, cols = mask.shape
    padded = np.zeros((rows + 2, cols + 2), dtype=bool)
    padded[1:-1, 1:-1] = mask
    moves = sorted(_ORTHOGONAL + _DIAGONAL)
    allowed = np.empty((rows * cols, len(moves)), dtype=bool)
    for column, (dy, dx) in enumerate(moves):
        step = mask & padded[1 + dy : rows + 1 + dy, 1 + dx : cols + 1 + dx]
        if dy and dx:
            step &= padded[1 + dy : rows + 1 + dy, 1 : cols + 1]
            step &= padded[1 : rows + 1, 1 + dx : cols + 1 + dx]
        allowed[:, column] = step.ravel()
    offsets = np.array([dy * cols + dx for dy, dx in moves])
    weights = resolution * np.array([_SQRT2 if dy and dx else 1.0 for dy, dx in moves])
    targets = np.arange(rows * cols)[:, None] + offsets[None, :]
    pointers = np.concatenate([[0], np.cumsum(allowed.sum(axis=1))])
    data = np.broadcast_to(weights, allowed.shape)[allowed]
    return sparse.csr_matrix((data, targets[allowed], pointers), shape=(rows * cols, rows * cols))


def distance_field(
    traversable: np.ndarray,
    sources: np.ndarray,
    *,
    resolution: float = 0.5,
    snap: bool = True,
) -> np.ndarray:
    """Grid path length in metres from each source point ``(K, 2)`` to every cell (Dijkstra).

    Returns a ``(K, ny, nx)`` array, ``inf`` at cells the source cannot reach (blocked cells
    included). Sources in blocked cells are snapped as in ``astar_path``; sources sharing a
    cell share one Dijkstra run. The lengths equal ``astar_path(...).length`` for every
    reachable cell.

    >>> field = distance_field(np.ones((1, 3), dtype=bool), np.array([[0.5, 0.5]]), resolution=1.0)
    >>> field.tolist()
    [[[0.0, 1.0, 2.0]]]
    """
    mask = np.asarray(traversable, dtype=bool)
    if mask.ndim != 2:
        raise GridError(f"distance_field: traversable must be 2-D, got shape {mask.shape}")
    points = as_points(sources, "distance_field: sources", GridError)
    field = np.full((len(points), *mask.shape), np.inf)
    if not mask.any() or not len(points):
        return field
    cells = [
        _grid_cell(mask, point, resolution, snap, "distance_field: a source") for point in points
    ]
    usable = np.array([k for k, cell in enumerate(cells) if mask[cell]], dtype=np.intp)
    if len(usable):
        flat = np.array([cells[k][0] * mask.shape[1] + cells[k][1] for k in usable])
        distinct, back = np.unique(flat, return_inverse=True)
        lengths = csgraph.dijkstra(grid_graph(mask, resolution), indices=distinct)
        field[usable] = lengths.reshape(len(distinct), *mask.shape)[back]
    return field


def sample_field(field: np.ndarray, points: np.ndarray, resolution: float = 0.5) -> np.ndarray:
    """Values of a field (``(ny, nx)`` or ``(K, ny, nx)``) at the cells of points ``(N, 2)``.

    With ``distance_field`` this gives the grid path lengths from each source to each frontier
    point, a ``(K, N)`` cost matrix.

    >>> sample_field(np.arange(6.0).reshape(2, 3), np.array([[2.5, 1.5]]), 1.0).tolist()
    [5.0]
    """
    values = np.asarray(field)
    if values.ndim not in (2, 3):
        raise GridError(f"sample_field: a field is (ny, nx) or (K, ny, nx), got {values.shape}")
    cells = points_to_cells(points, resolution, values.shape[-2:])
    return values[..., cells[:, 0], cells[:, 1]]


def grid_path_lengths(
    traversable: np.ndarray,
    sources: np.ndarray,
    points: np.ndarray,
    *,
    resolution: float = 0.5,
) -> np.ndarray:
    """Grid path lengths ``(K, N)`` in metres from each source ``(K, 2)`` to each point ``(N, 2)``,
    finite everywhere, for traversal-time costs (eq:gapProb, task bids).

    Sources are snapped as in ``distance_field``. A point in a blocked cell (a frontier cell
    inside an obstacle's inflation) is reached at the nearest traversable cell, plus the straight
    line from that cell's centre to the point. A point no path reaches costs
    sqrt(2) * (number of cells) * resolution, more than any path on the grid, so it goes to a
    robot that cannot reach it only when the GAP's bounds leave no other choice.

    >>> free = np.ones((1, 4), dtype=bool)
    >>> free[0, 2] = False
    >>> grid_path_lengths(free, np.array([[0.5, 0.5]]), np.array([[1.5, 0.5], [3.5, 0.5]]),
    ...                   resolution=1.0).round(3).tolist()
    [[1.0, 5.657]]
    """
    mask = np.asarray(traversable, dtype=bool)
    if mask.ndim != 2:
        raise GridError(f"grid_path_lengths: traversable must be 2-D, got shape {mask.shape}")
    targets = as_points(points, "grid_path_lengths: points", GridError)
    field = distance_field(mask, sources, resolution=resolution)
    unreachable = math.sqrt(2.0) * mask.size * resolution
    if not mask.any():
        return np.full((field.shape[0], len(targets)), unreachable)
    cells = points_to_cells(targets, resolution, mask.shape)
    _, (rows, cols) = ndimage.distance_transform_edt(~mask, return_indices=True)
    near = np.stack([rows[cells[:, 0], cells[:, 1]], cols[cells[:, 0], cells[:, 1]]], axis=1)
    blocked = ~mask[cells[:, 0], cells[:, 1]]
    extra = np.where(blocked, np.linalg.norm(targets - cell_centers(near, resolution), axis=1), 0.0)
    lengths = field[:, near[:, 0], near[:, 1]] + extra
    lengths[~np.isfinite(lengths)] = unreachable
    return lengths


def next_waypoint(
    path_points: np.ndarray, position: np.ndarray, lookahead: float = 1.0
) -> np.ndarray:
    """The point to steer to when following a path: the first vertex at least ``lookahead``
    metres further along the path than the vertex nearest to ``position`` (else the last one).

    >>> path = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    >>> next_waypoint(path, np.array([0.9, 0.2]), lookahead=1.5).tolist()
    [3.0, 0.0]
    """
    points = as_points(path_points, "next_waypoint: path_points", GridError)
    if not len(points):
        raise GridError("next_waypoint: the path is empty")
    here = _one_point(position, "next_waypoint: position")
    nearest = int(np.argmin(np.linalg.norm(points - here, axis=1)))
    travelled = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    ahead = np.flatnonzero(travelled[nearest:] - travelled[nearest] >= lookahead)
    return points[nearest + ahead[0]] if len(ahead) else points[-1]


def path_completed(path_points: np.ndarray, position: np.ndarray, tolerance: float = 0.5) -> bool:
    """Whether ``position`` is within ``tolerance`` metres of the path's last point.

    >>> path_completed(np.array([[0.0, 0.0], [2.0, 0.0]]), np.array([1.8, 0.1]))
    True
    """
    points = as_points(path_points, "path_completed: path_points", GridError)
    if not len(points):
        raise GridError("path_completed: the path is empty")
    here = _one_point(position, "path_completed: position")
    return bool(np.linalg.norm(points[-1] - here) <= tolerance)


def _one_point(point: np.ndarray, where: str) -> np.ndarray:
    """One finite point ``(2,)``."""
    points = as_points(point, where, GridError)
    if points.shape != (1, 2):
        raise GridError(f"{where}: expected one point [x, y], got shape {np.shape(point)}")
    return points[0]


class StagnationDetector:
    """Says when a particle is stuck: over the last ``window`` positions it never got further
    than ``threshold`` metres from the first of them.

    Fed one position per step; the planner then switches the particle to an A* path until the
    path is done (a local minimum of the field in eq:taskTotalForce, cf. the paper's A* remark).
    Defaults: a window of 20 steps and 0.5 m (one cell), so at 2 m/s and 0.1 s steps a particle
    that should have covered 4 m but stayed within one cell is stuck. Mutable by nature (it
    remembers recent positions); ``reset`` forgets them.

    >>> detector = StagnationDetector(window=3, threshold=0.5)
    >>> [detector.update(np.array([x, 0.0])) for x in (0.0, 0.1, 0.2, 0.3, 1.0)]
    [False, False, True, True, False]
    """

    def __init__(self, window: int = 20, threshold: float = 0.5) -> None:
        if window < 2:
            raise GridError(f"StagnationDetector.window: at least 2 steps, got {window}")
        if threshold < 0:
            raise GridError(f"StagnationDetector.threshold: non-negative, got {threshold}")
        self.window = int(window)
        self.threshold = float(threshold)
        self._positions: deque[np.ndarray] = deque(maxlen=self.window)

    def update(self, position: np.ndarray) -> bool:
        """Record a position; True when the last ``window`` positions show no progress."""
        self._positions.append(_one_point(position, "StagnationDetector.update: position"))
        return self.stagnating

    @property
    def stagnating(self) -> bool:
        """Whether the window is full and every position in it lies within the threshold of
        the window's first position."""
        if len(self._positions) < self.window:
            return False
        recent = np.stack(self._positions)
        return bool(np.linalg.norm(recent - recent[0], axis=1).max() <= self.threshold)

    def reset(self) -> None:
        """Forget the recorded positions (after switching to or back from a path)."""
        self._positions.clear()
