"""Occupancy grid of the map M, kept as log-odds so that one observation is one addition.

The paper (Preliminaries, "Notation & Communication") partitions the environment into cells and
updates the occupancy map M by recursive Bayesian estimation as the robots observe unexplored
cells. This module is that map; its coordinates are ``epiplan.geometry.grid``'s, the cells a scan
observed come from ``epiplan.geometry.raycast`` and the frontier set F from
``epiplan.geometry.frontiers``.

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

import numpy as np

from epiplan.geometry.frontiers import frontier_mask
from epiplan.geometry.grid import (
    CellState,
    GridError,
    as_cells,
    cell_centers,
    grid_shape,
    inside_grid,
    points_to_cells,
)
from epiplan.geometry.raycast import scan_cells

__all__ = ["OccupancyGrid", "OccupancySettings", "apply_observations", "classify_cells",
           "log_odds", "probability"]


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
        rows = as_cells(cells, "apply_observations: cells")
        if not inside_grid(rows, result.shape).all():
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
