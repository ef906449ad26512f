"""Mission scenarios: a map, the robots' starts, the tasks and a failure schedule, as values and
as JSON files.

:func:`random_scenario` draws a map as the paper's Simulations do: 5-15 obstacles initially
unknown to the robots and at most seven tasks at free positions, from a seed with a numpy
``Generator``.

A mission scenario depends on (seed, robots, failures) only, never on the method, so every
method meets the same map and the same failures. :func:`mission_scenario` draws one (the map by
``random_scenario``; the failures from a numpy ``SeedSequence`` of the same seed: ``failures``
distinct robots, each failing once at a time drawn in the failure window to a slower behaviour);
:func:`save_scenario` and :func:`load_scenario` write and read the file ``epiplan simulate
--scenario`` runs::

    {"width": 50, "height": 50, "seed": 3,
     "circles": [[x, y, r], ...], "polygons": [[[x, y], ...], ...],
     "starts": [[x, y, theta], ...], "tasks": [[x, y], ...],
     "failures": [{"time": 42.0, "robot": 1, "speed_cap": 1.0}, ...]}

>>> scenario = mission_scenario(3, robots=2, failures=1)
>>> len(scenario.starts), len(scenario.failures), scenario.failures[0].robot in (1, 2)
(2, 1, True)
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from epiplan.errors import EpiplanError, shown, unknown_key
from epiplan.sim.world import World, WorldError

__all__ = ["MapSettings", "MissionScenario", "Scenario", "ScenarioError", "ScheduledFailure",
           "load_scenario", "mission_scenario",
           "random_scenario", "save_scenario", "scenario_to_dict"]

FAILURE_WINDOW = (10.0, 150.0)  # s: failures happen within this window of mission time
MAX_MAP_SIDE = 1000.0  # m: a map's width and height at most (4 million cells at 0.5 m)
MAX_ITEMS = 10_000  # starts, tasks, circles or polygon vertices a scenario holds at most


class ScenarioError(EpiplanError):
    """A scenario file or value is malformed; the message names the file and the item."""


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
        for name in ("width", "height"):
            if not 0 < getattr(self, name) <= MAX_MAP_SIDE:
                raise WorldError(f"MapSettings.{name}: a positive number of metres, at most "
                                 f"{MAX_MAP_SIDE:g} (MAX_MAP_SIDE), got {getattr(self, name):g}")
        for name in ("max_obstacles", "max_tasks", "max_vertices"):
            if getattr(self, name) > MAX_ITEMS:
                raise WorldError(f"MapSettings.{name}: at most {MAX_ITEMS:,} (MAX_ITEMS), got "
                                 f"{getattr(self, name):,}")
        centre = self.start_center
        if centre is not None and not (0 < centre[0] < self.width and 0 < centre[1] < self.height):
            raise WorldError(f"MapSettings.start_center: inside the {self.width:g} x "
                             f"{self.height:g} m map, got {list(centre)}")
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


@dataclass(frozen=True)
class ScheduledFailure:
    """Robot ``robot`` (from 1) can go no faster than ``speed_cap`` from ``time`` on."""

    time: float
    robot: int
    speed_cap: float


@dataclass(frozen=True, eq=False)
class MissionScenario:
    """A map with starts and tasks (``Scenario``) and the failures that will happen."""

    map: Scenario
    failures: tuple[ScheduledFailure, ...] = ()

    @property
    def world(self) -> World:
        """The obstacles (ground truth: the simulator's, never a planner's)."""
        return self.map.world

    @property
    def starts(self) -> np.ndarray:
        """Start poses ``(N, 3)``."""
        return self.map.starts

    @property
    def tasks(self) -> np.ndarray:
        """Task positions ``(T, 2)``."""
        return self.map.tasks

    @property
    def seed(self) -> int:
        """The seed the map was drawn from."""
        return self.map.seed


def mission_scenario(seed: int, robots: int = 2, failures: int = 0,
                     speeds: tuple[float, ...] = (2.0, 1.0, 0.5),
                     settings: MapSettings | None = None,
                     window: tuple[float, float] = FAILURE_WINDOW) -> MissionScenario:
    """The scenario of (seed, robots, failures): ``random_scenario(seed, robots)`` and a failure
    schedule drawn from ``SeedSequence([seed, robots, failures])``."""
    if not 0 <= failures <= robots:
        raise ScenarioError(f"failures: between 0 and the {robots} robots, not {failures}")
    if failures and len(speeds) < 2:
        raise ScenarioError("failures: a failure needs a slower behaviour to fall back on")
    drawn = random_scenario(seed, robots, settings or MapSettings())
    rng = np.random.default_rng(np.random.SeedSequence([seed, robots, failures]))
    who = rng.choice(robots, size=failures, replace=False) + 1
    times = np.sort(rng.uniform(*window, size=failures))
    caps = rng.choice(np.array(speeds[1:]), size=failures)
    schedule = tuple(ScheduledFailure(round(float(t), 2), int(r), float(c))
                     for t, r, c in zip(times, who, caps, strict=True))
    return MissionScenario(drawn, schedule)


def scenario_to_dict(scenario: MissionScenario) -> dict[str, Any]:
    """The scenario as the JSON file's object (module docstring)."""
    world = scenario.world
    return {
        "width": world.width, "height": world.height, "seed": scenario.seed,
        "circles": world.circles.tolist(),
        "polygons": [polygon.tolist() for polygon in world.polygons],
        "starts": scenario.starts.tolist(), "tasks": scenario.tasks.tolist(),
        "failures": [{"time": f.time, "robot": f.robot, "speed_cap": f.speed_cap}
                     for f in scenario.failures],
    }


def save_scenario(scenario: MissionScenario, path: str | Path) -> None:
    """Write the scenario file whole or not at all (``del_core.write_atomically``: a link is
    followed, anything but a regular file there is refused)."""
    from del_core import OutputError, write_atomically

    text = json.dumps(scenario_to_dict(scenario), indent=1) + "\n"
    try:
        write_atomically(path, text.encode("utf-8"))
    except OutputError as error:
        raise ScenarioError(str(error)) from None


def _numbers(value: Any, shape: tuple[int | None, ...], where: str) -> np.ndarray:
    if not _all_numbers(value):
        raise ScenarioError(f"{where}: expected numbers")
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError(f"{where}: expected numbers") from None
    if array.size == 0 and len(shape) == 2:
        array = array.reshape(0, shape[1] or 0)
    if array.ndim != len(shape) or any(s is not None and s != n
                                        for s, n in zip(shape, array.shape, strict=True)):
        wanted = " x ".join("N" if s is None else str(s) for s in shape)
        raise ScenarioError(f"{where}: expected an array of {wanted}, got shape {array.shape}")
    if not np.isfinite(array).all():
        raise ScenarioError(f"{where}: numbers must be finite")
    return array


def _all_numbers(value: Any, depth: int = 0) -> bool:
    """Whether ``value`` is a number or nested lists of numbers (no strings, no booleans)."""
    if isinstance(value, list | tuple):
        return depth < 4 and all(_all_numbers(item, depth + 1) for item in value)
    return isinstance(value, int | float) and not isinstance(value, bool)


def scenario_from_dict(data: Any, where: str = "scenario") -> MissionScenario:
    """A scenario from the JSON file's object, each mistake named with its key."""
    if not isinstance(data, dict):
        raise ScenarioError(f"{where}: the scenario must be a JSON object")
    known = {"width", "height", "seed", "circles", "polygons", "starts", "tasks", "failures"}
    for key in data:
        if key not in known:
            raise ScenarioError(f"{where}: {unknown_key(key, known)}")
    for key in ("starts",):
        if key not in data:
            raise ScenarioError(f"{where}: missing key {key!r}")
    width = data.get("width", 50.0)
    height = data.get("height", 50.0)
    for key, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and 0 < value <= MAX_MAP_SIDE):
            raise ScenarioError(f"{where}: {key}: a positive number of metres, at most "
                                f"{MAX_MAP_SIDE:g} (MAX_MAP_SIDE), not {shown(value)}")
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ScenarioError(f"{where}: seed: a whole number, not {seed!r}")
    circles = _numbers(data.get("circles", []), (None, 3), f"{where}: circles")
    polygons = data.get("polygons", [])
    if not isinstance(polygons, list):
        raise ScenarioError(f"{where}: polygons: a list of vertex lists")
    shapes = tuple(_numbers(p, (None, 2), f"{where}: polygons[{i}]")
                   for i, p in enumerate(polygons))
    starts = _numbers(data["starts"], (None, 3), f"{where}: starts")
    tasks = _numbers(data.get("tasks", []), (None, 2), f"{where}: tasks")
    if len(starts) == 0:
        raise ScenarioError(f"{where}: starts: at least one robot")
    counts = {"starts": len(starts), "tasks": len(tasks), "circles": len(circles),
              "polygons' vertices": sum(len(shape) for shape in shapes)}
    for name, count in counts.items():
        if count > MAX_ITEMS:
            raise ScenarioError(f"{where}: {name}: at most {MAX_ITEMS:,} (MAX_ITEMS), not "
                                f"{count:,}")
    try:
        world = World(float(width), float(height), shapes, circles)
    except WorldError as error:
        raise ScenarioError(f"{where}: {error}") from None
    inside = (starts[:, :2] > 0).all(axis=1) & (starts[:, 0] < width) & (starts[:, 1] < height)
    if not inside.all() or world.in_obstacle(starts[:, :2]).any():
        bad = int(np.flatnonzero(~inside | world.in_obstacle(starts[:, :2]))[0])
        raise ScenarioError(f"{where}: starts[{bad}]: outside the map or inside an obstacle")
    if len(tasks):
        inside = (tasks > 0).all(axis=1) & (tasks[:, 0] < width) & (tasks[:, 1] < height)
        blocked = ~inside | world.in_obstacle(tasks)
        if blocked.any():
            bad = int(np.flatnonzero(blocked)[0])
            raise ScenarioError(f"{where}: tasks[{bad}]: {tasks[bad].tolist()} is outside the map "
                                "or inside an obstacle")
    failures = data.get("failures", [])
    if not isinstance(failures, list):
        raise ScenarioError(f"{where}: failures: a list of objects")
    schedule = []
    for index, item in enumerate(failures):
        place = f"{where}: failures[{index}]"
        if not isinstance(item, dict) or set(item) != {"time", "robot", "speed_cap"}:
            raise ScenarioError(f"{place}: an object with exactly time, robot and speed_cap")
        robot = item["robot"]
        if isinstance(robot, bool) or not isinstance(robot, int) or not 1 <= robot <= len(
                starts):
            raise ScenarioError(f"{place}: robot: 1 to {len(starts)}, not {robot!r}")
        for key in ("time", "speed_cap"):
            value = item[key]
            if isinstance(value, bool) or not isinstance(value, int | float) or not (
                    math.isfinite(value) and value >= 0):
                raise ScenarioError(f"{place}: {key}: a number >= 0, not {value!r}")
        schedule.append(ScheduledFailure(float(item["time"]), robot, float(item["speed_cap"])))
    return MissionScenario(Scenario(world, starts, tasks, seed),
                           tuple(sorted(schedule, key=lambda f: (f.time, f.robot))))


def load_scenario(path: str | Path, limit: int | None = None) -> MissionScenario:
    """Read a scenario file (module docstring); a mistake raises :class:`ScenarioError`
    naming the file and the key (an unreadable file, or one over ``limit`` bytes, default
    ``epiplan.inputs.MAX_INPUT_BYTES``, too)."""
    from epiplan.inputs import MAX_INPUT_BYTES, read_table

    data = read_table(path, ScenarioError, MAX_INPUT_BYTES if limit is None else limit,
                      toml=False)
    return scenario_from_dict(data, str(path))
