"""The simulated world of the paper's Simulations section: a rectangle with obstacles.

A world is a width x height rectangle (50 m x 50 m by default) holding polygon and circle
obstacles; its queries (inside an obstacle, clearance, collision of a disc, exact vectorised ray
casting, line of sight, the ground-truth occupancy grid) are what the lidar
(``epiplan.sim.lidar``) and the mission loop read. Robots never read it: they see it through
their scans. Metres, x right, y up, origin at the lower-left corner.

>>> world = World(width=10.0, height=10.0, circles=np.array([[5.0, 2.0, 1.0]]))
>>> world.in_obstacle(np.array([[5.0, 2.0], [2.0, 2.0]])).tolist()
[True, False]
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points
from epiplan.geometry.grid import cell_centers, grid_shape
from epiplan.geometry.segments import segment_distances

__all__ = ["World", "WorldError"]

_TINY = 1e-12


class WorldError(EpiplanError):
    """A world, its settings or a query on it is malformed; the message names the item."""


def _readonly(array: np.ndarray) -> np.ndarray:
    """A read-only float copy, so a frozen world stays frozen."""
    copy = np.array(array, dtype=float)
    copy.setflags(write=False)
    return copy


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z-component of the cross product of 2-D vectors, broadcast over leading dimensions."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


@dataclass(frozen=True, eq=False)
class World:
    """A rectangle ``[0, width] x [0, height]`` with obstacles; its outer edge is a wall.

    Attributes:
        width, height: size in metres (50 m x 50 m in the paper).
        polygons: simple polygons, each a ``(K, 2)`` array of vertices in order.
        circles: ``(C, 3)`` array of ``[x, y, radius]`` rows.
    """

    width: float = 50.0
    height: float = 50.0
    polygons: tuple[np.ndarray, ...] = ()
    circles: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

    def __post_init__(self) -> None:
        if not (self.width > 0 and self.height > 0):
            raise WorldError(
                f"World: width and height must be positive, got {self.width}, {self.height}"
            )
        polygons = tuple(
            _readonly(as_points(p, f"World.polygons[{index}]", WorldError))
            for index, p in enumerate(self.polygons)
        )
        for index, vertices in enumerate(polygons):
            if len(vertices) < 3:
                raise WorldError(f"World.polygons[{index}]: needs at least 3 vertices")
            if not shapely.Polygon(vertices).is_valid:
                raise WorldError(
                    f"World.polygons[{index}]: not a simple polygon "
                    f"({shapely.is_valid_reason(shapely.Polygon(vertices))})"
                )
        circles = np.asarray(self.circles, dtype=float)
        if circles.size == 0:
            circles = circles.reshape(0, 3)
        if circles.ndim != 2 or circles.shape[1] != 3 or not np.isfinite(circles).all():
            raise WorldError(
                f"World.circles: expected finite (C, 3) rows [x, y, radius], got {circles.shape}"
            )
        circles = _readonly(circles)
        if (circles[:, 2] <= 0).any():
            raise WorldError("World.circles: every radius must be positive")
        corners = np.array(
            [[0.0, 0.0], [self.width, 0.0], [self.width, self.height], [0.0, self.height]]
        )
        edge_starts = [corners] + [vertices for vertices in polygons]
        edge_ends = [np.roll(corners, -1, axis=0)] + [np.roll(v, -1, axis=0) for v in polygons]
        object.__setattr__(self, "polygons", polygons)
        object.__setattr__(self, "circles", circles)
        object.__setattr__(self, "_edge_starts", _readonly(np.concatenate(edge_starts)))
        object.__setattr__(self, "_edge_ends", _readonly(np.concatenate(edge_ends)))
        union = shapely.union_all([shapely.Polygon(v) for v in polygons])
        shapely.prepare(union)
        object.__setattr__(self, "_polygon_union", union)

    def in_obstacle(self, points: np.ndarray) -> np.ndarray:
        """Whether each point ``(N, 2)`` lies inside (or on) an obstacle."""
        xy = as_points(points, "World.in_obstacle: points", WorldError)
        inside = np.zeros(len(xy), dtype=bool)
        if self.polygons:
            inside |= shapely.intersects_xy(self._polygon_union, xy[:, 0], xy[:, 1])
        if len(self.circles):
            gap = np.linalg.norm(xy[:, None, :] - self.circles[None, :, :2], axis=2)
            inside |= (gap <= self.circles[None, :, 2]).any(axis=1)
        return inside

    def in_bounds(self, points: np.ndarray) -> np.ndarray:
        """Whether each point ``(N, 2)`` lies inside the rectangle (edges included)."""
        xy = as_points(points, "World.in_bounds: points", WorldError)
        return (
            (xy[:, 0] >= 0) & (xy[:, 0] <= self.width) & (xy[:, 1] >= 0) & (xy[:, 1] <= self.height)
        )

    def clearance(self, points: np.ndarray) -> np.ndarray:
        """Distance from each point ``(N, 2)`` to the nearest obstacle or wall; 0 inside one."""
        xy = as_points(points, "World.clearance: points", WorldError)
        walls = np.minimum.reduce(
            [xy[:, 0], self.width - xy[:, 0], xy[:, 1], self.height - xy[:, 1]]
        )
        nearest = np.maximum(walls, 0.0)
        starts, ends = self._edge_starts[4:], self._edge_ends[4:]
        if len(starts):
            nearest = np.minimum(nearest, segment_distances(starts, ends, xy).min(axis=0))
        if len(self.circles):
            gap = np.linalg.norm(xy[:, None, :] - self.circles[None, :, :2], axis=2)
            nearest = np.minimum(
                nearest, np.maximum(gap - self.circles[None, :, 2], 0.0).min(axis=1)
            )
        return np.where(self.in_obstacle(xy) | ~self.in_bounds(xy), 0.0, nearest)

    def collides(self, points: np.ndarray, radius: float = 0.0) -> np.ndarray:
        """Whether a disc of this radius at each point ``(N, 2)`` overlaps an obstacle or wall.

        A disc that exactly touches an obstacle does not collide; a point (radius 0) collides
        when it lies inside or on an obstacle or outside the rectangle.
        """
        xy = as_points(points, "World.collides: points", WorldError)
        return self.in_obstacle(xy) | ~self.in_bounds(xy) | (self.clearance(xy) < radius)

    def cast_rays(
        self, origins: np.ndarray, angles: np.ndarray, max_range: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Exact ray casting against every edge, circle and wall, vectorised over rays.

        Returns ``(distances, hits)``: the distance to the first surface along each ray, capped
        at ``max_range``, and whether a surface lay within range. ``origins`` is one point or one
        per ray; angles are in radians from the x axis.
        """
        angle_array = np.asarray(angles, dtype=float).reshape(-1)
        if not np.isfinite(angle_array).all() or np.isnan(max_range):
            raise WorldError("World.cast_rays: angles must be finite and max_range a number")
        directions = np.stack([np.cos(angle_array), np.sin(angle_array)], axis=-1)
        origin_array = as_points(origins, "World.cast_rays: origins", WorldError)
        if len(origin_array) not in (1, len(directions)):
            raise WorldError(
                f"World.cast_rays: {len(origin_array)} origins for {len(directions)} rays"
            )
        starts = np.broadcast_to(origin_array, directions.shape)
        nearest = np.full(len(directions), np.inf)
        # only surfaces whose bounding box comes within range of some origin can be hit
        reach_low = starts.min(axis=0) - max_range
        reach_high = starts.max(axis=0) + max_range
        edge_starts, edge_ends = self._edge_starts, self._edge_ends
        near_edges = (
            (np.minimum(edge_starts, edge_ends) <= reach_high)
            & (np.maximum(edge_starts, edge_ends) >= reach_low)
        ).all(axis=1)
        edge_starts, edge_ends = edge_starts[near_edges], edge_ends[near_edges]
        circles = self.circles[
            (
                (self.circles[:, :2] - self.circles[:, 2:] <= reach_high)
                & (self.circles[:, :2] + self.circles[:, 2:] >= reach_low)
            ).all(axis=1)
        ]
        edge = edge_ends - edge_starts
        offset = edge_starts[None, :, :] - starts[:, None, :]
        denominator = _cross(directions[:, None, :], edge[None, :, :])
        parallel = np.abs(denominator) < _TINY
        safe = np.where(parallel, 1.0, denominator)
        along_ray = _cross(offset, edge[None, :, :]) / safe
        along_edge = _cross(offset, directions[:, None, :]) / safe
        valid = ~parallel & (along_ray >= 0) & (along_edge >= -_TINY) & (along_edge <= 1 + _TINY)
        if len(edge):
            nearest = np.minimum(nearest, np.where(valid, along_ray, np.inf).min(axis=1))
        if len(circles):
            relative = starts[:, None, :] - circles[None, :, :2]
            half_b = np.einsum("rk,rck->rc", directions, relative)
            c = np.einsum("rck,rck->rc", relative, relative) - circles[None, :, 2] ** 2
            discriminant = half_b**2 - c
            root = np.sqrt(np.maximum(discriminant, 0.0))
            near, far = -half_b - root, -half_b + root
            first = np.where(near >= 0, near, far)
            valid = (discriminant >= 0) & (first >= 0)
            nearest = np.minimum(nearest, np.where(valid, first, np.inf).min(axis=1))
        hits = nearest <= max_range
        return np.minimum(nearest, max_range), hits

    def line_of_sight(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Whether each segment from ``starts`` to ``ends`` (``(N, 2)`` each) meets no obstacle."""
        ends_array = as_points(ends, "World.line_of_sight: ends", WorldError)
        start_array = as_points(starts, "World.line_of_sight: starts", WorldError)
        if len(start_array) not in (1, len(ends_array)):
            raise WorldError(
                f"World.line_of_sight: {len(start_array)} starts for {len(ends_array)} ends"
            )
        starts_array = np.broadcast_to(start_array, ends_array.shape)
        delta = ends_array - starts_array
        length = np.linalg.norm(delta, axis=1)
        distances, _ = self.cast_rays(starts_array, np.arctan2(delta[:, 1], delta[:, 0]), np.inf)
        clear = distances >= length - 1e-9
        return clear & ~self.in_obstacle(starts_array) & ~self.in_obstacle(ends_array)

    def occupied_cells(self, resolution: float = 0.5) -> np.ndarray:
        """Ground-truth occupancy grid ``[iy, ix]``: cells whose centre lies in an obstacle."""
        shape = grid_shape(self.width, self.height, resolution)
        centres = cell_centers(np.ones(shape, dtype=bool), resolution)  # row-major: [iy, ix]
        return self.in_obstacle(centres).reshape(shape)
