"""The simulated world of the paper's Simulations section: geometry, unicycle motion and lidar.

A world is a width x height rectangle (50 m x 50 m by default) holding polygon and circle
obstacles. Robots move by unicycle dynamics (``unicycle_step``, the pure function of
``epiplan.geometry.kinematics``, re-exported here so that the simulator moves robots exactly as
the controller predicts them) and sense with a simulated lidar of 5 m range
(``simulate_lidar``, exact vectorised ray casting). Random scenarios follow the paper: 5-15
obstacles that are initially unknown to the robots and at most seven tasks at free positions,
drawn from a seed with a numpy ``Generator``. Metres, x right, y up, origin at the lower-left
corner; poses are float arrays ``[x, y, theta]``.

>>> world = World(width=10.0, height=10.0, circles=np.array([[5.0, 2.0, 1.0]]))
>>> scan = simulate_lidar(world, np.array([2.0, 2.0, 0.0]), LidarSettings(beam_count=4))
>>> scan.distances.round(6).tolist()  # east hits the circle, north open, west the wall, south
[2.0, 5.0, 2.0, 2.0]
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points, as_pose
from epiplan.geometry.kinematics import unicycle_step, wrap_angle
from epiplan.geometry.occupancy import cell_centers, grid_shape, scan_cells
from epiplan.geometry.segments import segment_distances

__all__ = [
    "LidarScan",
    "LidarSettings",
    "MapSettings",
    "Scenario",
    "World",
    "WorldError",
    "random_scenario",
    "simulate_lidar",
    "unicycle_step",
    "wrap_angle",
]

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


@dataclass(frozen=True)
class LidarSettings:
    """The simulated lidar (paper: 5 m range).

    Attributes:
        max_range: metres (5.0).
        beam_count: beams per scan, evenly spread over the field of view (360: one per degree,
            0.09 m apart at 5 m, so every 0.5 m cell in range is crossed by some beam).
        field_of_view: radians, centred on the heading (2 pi: all around).
    """

    max_range: float = 5.0
    beam_count: int = 360
    field_of_view: float = 2 * np.pi

    def __post_init__(self) -> None:
        if not self.max_range > 0:
            raise WorldError(f"LidarSettings.max_range: must be positive, got {self.max_range}")
        if self.beam_count < 1:
            raise WorldError(f"LidarSettings.beam_count: must be at least 1, got {self.beam_count}")
        if not 0 < self.field_of_view <= 2 * np.pi:
            raise WorldError(
                f"LidarSettings.field_of_view: must lie in (0, 2 pi], got {self.field_of_view}"
            )

    def beam_angles(self, heading: float) -> np.ndarray:
        """World-frame angle of every beam for a robot with this heading."""
        if np.isclose(self.field_of_view, 2 * np.pi):
            offsets = np.arange(self.beam_count) * (2 * np.pi / self.beam_count)
        else:
            offsets = np.linspace(-0.5, 0.5, self.beam_count) * self.field_of_view
        return wrap_angle(heading + offsets)


@dataclass(frozen=True, eq=False)
class LidarScan:
    """One scan: where each beam went and whether it ended on a surface.

    Attributes:
        origin: ``(2,)`` sensor position.
        angles: ``(B,)`` world-frame beam angles.
        distances: ``(B,)`` distance to the first surface, or the range when none.
        endpoints: ``(B, 2)`` end point of each beam.
        hits: ``(B,)`` whether the beam ended on a surface within range.
    """

    origin: np.ndarray
    angles: np.ndarray
    distances: np.ndarray
    endpoints: np.ndarray
    hits: np.ndarray

    def observed_cells(
        self, shape: tuple[int, int], resolution: float = 0.5
    ) -> tuple[np.ndarray, np.ndarray]:
        """The cells this scan saw, ``(miss_cells, hit_cells)``: see ``occupancy.scan_cells``."""
        return scan_cells(self.origin, self.endpoints, self.hits, shape, resolution)


def simulate_lidar(
    world: World, pose: np.ndarray, settings: LidarSettings = LidarSettings()
) -> LidarScan:
    """Scan the world from a pose ``[x, y, theta]`` (robots do not see one another)."""
    state = as_pose(pose, "simulate_lidar: pose", WorldError)
    origin = state[:2].copy()
    angles = settings.beam_angles(float(state[2]))
    distances, hits = world.cast_rays(origin, angles, settings.max_range)
    endpoints = origin + distances[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    return LidarScan(origin, angles, distances, endpoints, hits)


@dataclass(frozen=True)
class MapSettings:
    """How ``random_scenario`` draws a map (paper: 50 m x 50 m, 5-15 obstacles, <= 7 tasks).

    Attributes:
        width, height: map size in metres (50, 50).
        min_obstacles, max_obstacles: obstacle count, drawn uniformly (5, 15).
        min_tasks, max_tasks: task count, drawn uniformly (1, 7).
        min_obstacle_size, max_obstacle_size: circle radius, or polygon circumradius, in metres
            (1.0, 4.0).
        circle_fraction: probability that an obstacle is a circle rather than a polygon (0.3).
        min_vertices, max_vertices: polygon vertex count (3, 8); polygons are star-shaped about
            their centre, so always simple.
        obstacle_gap: least distance between two obstacles and between an obstacle and the outer
            wall (2.0 m). Obstacles are disjoint, so the free space is connected and every gap is
            wide enough for a robot.
        start_center: ``(x, y)`` of the robots' start row, or None to draw it (None).
        start_margin: least distance from a drawn start centre to the wall (5.0 m).
        robot_spacing: distance between neighbouring robots of the start row along x (1.0 m);
            the team starts within communication range, as in the paper's experiments.
        start_clearance: least distance from any start to any obstacle (2.0 m).
        task_clearance: least distance from a task to any obstacle or wall (1.0 m).
        task_start_distance: least distance from a task to any start (5.0 m).
        max_attempts: draws allowed per obstacle or task batch before giving up (1000).
    """

    width: float = 50.0
    height: float = 50.0
    min_obstacles: int = 5
    max_obstacles: int = 15
    min_tasks: int = 1
    max_tasks: int = 7
    min_obstacle_size: float = 1.0
    max_obstacle_size: float = 4.0
    circle_fraction: float = 0.3
    min_vertices: int = 3
    max_vertices: int = 8
    obstacle_gap: float = 2.0
    start_center: tuple[float, float] | None = None
    start_margin: float = 5.0
    robot_spacing: float = 1.0
    start_clearance: float = 2.0
    task_clearance: float = 1.0
    task_start_distance: float = 5.0
    max_attempts: int = 1000

    def __post_init__(self) -> None:
        pairs = (
            ("obstacles", self.min_obstacles, self.max_obstacles),
            ("tasks", self.min_tasks, self.max_tasks),
            ("vertices", self.min_vertices, self.max_vertices),
            ("obstacle_size", self.min_obstacle_size, self.max_obstacle_size),
        )
        for name, low, high in pairs:
            if not 0 <= low <= high:
                raise WorldError(
                    f"MapSettings.min_{name}/max_{name}: need 0 <= min <= max, got {low}, {high}"
                )
        if self.min_vertices < 3:
            raise WorldError(f"MapSettings.min_vertices: at least 3, got {self.min_vertices}")
        if not 0 <= self.circle_fraction <= 1:
            raise WorldError(
                f"MapSettings.circle_fraction: must lie in [0, 1], got {self.circle_fraction}"
            )


@dataclass(frozen=True, eq=False)
class Scenario:
    """A world with the robots' start poses and the (initially unknown) task positions.

    Attributes:
        world: the obstacles.
        starts: ``(N, 3)`` start poses ``[x, y, theta]``.
        tasks: ``(T, 2)`` task positions.
        seed: the seed it was drawn from.
    """

    world: World
    starts: np.ndarray
    tasks: np.ndarray
    seed: int


def _draw_obstacle(
    rng: np.random.Generator, settings: MapSettings
) -> tuple[str, np.ndarray, shapely.Geometry, float] | None:
    """One random obstacle: (kind, data, shapely core, inflation) with the core inflated by the
    inflation radius being the obstacle (a circle is a point inflated by its radius); None when
    the drawn size does not fit inside the walls' gap."""
    size = rng.uniform(settings.min_obstacle_size, settings.max_obstacle_size)
    low = settings.obstacle_gap + size
    high = np.array([settings.width, settings.height]) - low
    if (high < low).any():
        return None
    center = rng.uniform(low, high)
    if rng.random() < settings.circle_fraction:
        return "circle", np.array([*center, size]), shapely.Point(center), size
    count = int(rng.integers(settings.min_vertices, settings.max_vertices + 1))
    angles = rng.uniform(0, 2 * np.pi) + (np.arange(count) + rng.uniform(-0.3, 0.3, count)) * (
        2 * np.pi / count
    )
    radii = size * rng.uniform(0.6, 1.0, count)
    vertices = center + radii[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    return "polygon", vertices, shapely.Polygon(vertices), 0.0


def random_scenario(
    seed: int, robot_count: int = 2, settings: MapSettings = MapSettings()
) -> Scenario:
    """Draw a map as the paper's Simulations do: obstacles, start poses, tasks, from one seed.

    The same seed and settings always give the same scenario (numpy ``default_rng(seed)``).
    Obstacles keep ``obstacle_gap`` from one another and from the wall and ``start_clearance``
    from every start; tasks lie at free positions (``task_clearance`` from obstacles and walls).
    Raises ``WorldError`` when the settings leave no room after ``max_attempts`` draws.
    """
    if robot_count < 1:
        raise WorldError(f"random_scenario: robot_count must be at least 1, got {robot_count}")
    rng = np.random.default_rng(seed)
    row = (np.arange(robot_count) - (robot_count - 1) / 2) * settings.robot_spacing
    if settings.start_center is None:
        low = np.array([settings.start_margin + row[-1], settings.start_margin])
        high = np.array([settings.width, settings.height]) - low
        if (high < low).any():
            raise WorldError("random_scenario: the start row does not fit inside start_margin")
        center = rng.uniform(low, high)
    else:
        center = np.asarray(settings.start_center, dtype=float)
    starts = np.stack([center[0] + row, np.full(robot_count, center[1]), np.zeros(robot_count)], 1)
    start_points = shapely.points(starts[:, :2])
    cores: list[shapely.Geometry] = []
    inflations: list[float] = []
    polygons: list[np.ndarray] = []
    circles: list[np.ndarray] = []
    for index in range(int(rng.integers(settings.min_obstacles, settings.max_obstacles + 1))):
        for _ in range(settings.max_attempts):
            drawn = _draw_obstacle(rng, settings)
            if drawn is None:
                continue
            kind, data, core, inflation = drawn
            to_starts = shapely.distance(core, start_points) - inflation
            to_others = (
                shapely.distance(core, np.array(cores, dtype=object))
                - inflation
                - np.array(inflations, dtype=float)
            )
            if to_starts.min() >= settings.start_clearance and (
                to_others.size == 0 or to_others.min() >= settings.obstacle_gap
            ):
                break
        else:
            raise WorldError(f"random_scenario(seed={seed}): no room for obstacle {index}")
        cores.append(core)
        inflations.append(inflation)
        (circles if kind == "circle" else polygons).append(data)
    world = World(
        settings.width, settings.height, tuple(polygons), np.array(circles).reshape(-1, 3)
    )
    task_count = int(rng.integers(settings.min_tasks, settings.max_tasks + 1))
    tasks = np.zeros((0, 2))
    for _ in range(settings.max_attempts):
        if len(tasks) >= task_count:
            break
        candidates = rng.uniform([0.0, 0.0], [settings.width, settings.height], size=(64, 2))
        far = np.linalg.norm(candidates[:, None] - starts[None, :, :2], axis=2).min(axis=1)
        good = (world.clearance(candidates) >= settings.task_clearance) & (
            far >= settings.task_start_distance
        )
        tasks = np.concatenate([tasks, candidates[good]])
    if len(tasks) < task_count:
        raise WorldError(f"random_scenario(seed={seed}): no room for {task_count} tasks")
    return Scenario(world, starts, tasks[:task_count], seed)
