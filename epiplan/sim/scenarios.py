"""Mission scenarios: a map, the robots' starts, the tasks and a failure schedule, as values and
as JSON files.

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
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from epiplan.errors import EpiplanError
from epiplan.sim.world import MapSettings, Scenario, World, WorldError, random_scenario

__all__ = ["MissionScenario", "ScenarioError", "ScheduledFailure", "load_scenario",
           "mission_scenario", "save_scenario", "scenario_to_dict"]

FAILURE_WINDOW = (10.0, 150.0)  # s: failures happen within this window of mission time


class ScenarioError(EpiplanError):
    """A scenario file or value is malformed; the message names the file and the item."""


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
    """Write the scenario file (all or nothing: a temporary file renamed into place)."""
    target = Path(path)
    text = json.dumps(scenario_to_dict(scenario), indent=1) + "\n"
    handle, temporary = tempfile.mkstemp(dir=target.parent or ".", prefix=f".{target.name}.")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.replace(temporary, target)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _numbers(value: Any, shape: tuple[int | None, ...], where: str) -> np.ndarray:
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


def scenario_from_dict(data: Any, where: str = "scenario") -> MissionScenario:
    """A scenario from the JSON file's object, each mistake named with its key."""
    if not isinstance(data, dict):
        raise ScenarioError(f"{where}: the scenario must be a JSON object")
    known = {"width", "height", "seed", "circles", "polygons", "starts", "tasks", "failures"}
    for key in data:
        if key not in known:
            raise ScenarioError(f"{where}: unknown key {key!r} (known: {', '.join(sorted(known))})")
    for key in ("starts",):
        if key not in data:
            raise ScenarioError(f"{where}: missing key {key!r}")
    width = data.get("width", 50.0)
    height = data.get("height", 50.0)
    for key, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and value > 0):
            raise ScenarioError(f"{where}: {key}: a positive number, not {value!r}")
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
    try:
        world = World(float(width), float(height), shapes, circles)
    except WorldError as error:
        raise ScenarioError(f"{where}: {error}") from None
    inside = (starts[:, :2] > 0).all(axis=1) & (starts[:, 0] < width) & (starts[:, 1] < height)
    if not inside.all() or world.in_obstacle(starts[:, :2]).any():
        bad = int(np.flatnonzero(~inside | world.in_obstacle(starts[:, :2]))[0])
        raise ScenarioError(f"{where}: starts[{bad}]: outside the map or inside an obstacle")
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


def load_scenario(path: str | Path) -> MissionScenario:
    """Read a scenario file (module docstring); a mistake raises :class:`ScenarioError`
    naming the file and the key."""
    source = Path(path)
    try:
        text = source.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise ScenarioError(f"{source}: cannot read the scenario ({error})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise ScenarioError(f"{source}: not valid JSON ({error})") from None
    return scenario_from_dict(data, str(source))
