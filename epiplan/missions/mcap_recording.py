"""A mission as an MCAP file that Foxglove opens: ``epiplan simulate --record FILE.mcap``.

:class:`McapRecording` turns each step's :class:`~epiplan.missions.records.StepRecord` into
JSON messages of Foxglove's well-known types (:mod:`epiplan.missions.foxglove`), written by the
``mcap`` package, in the ``map`` frame, stamped with mission time:

========================== ===================== ==============================================
topic                      schema                what
========================== ===================== ==============================================
``/obstacles``             foxglove.SceneUpdate  the true obstacles and the map's edge (once)
``/map``                   foxglove.Grid         the team's maps merged, once a second:
                                                 unknown grey, free white, occupied black
``/robots``                foxglove.SceneUpdate  every robot, its name, track and anchor
``/paths``                 foxglove.SceneUpdate  the paths driven, one entity per robot and
                                                 second (new ids add to the scene)
``/A<i>/pose``             foxglove.PoseInFrame  robot i's true pose
``/A<i>/particles``        foxglove.SceneUpdate  robot i's copy of the particles: its own
                                                 (empathy, p_ii) and its beliefs of each
                                                 teammate's (p_ij); the anchor's larger
``/communication``         foxglove.SceneUpdate  the true communication graph's links
``/tasks``                 foxglove.SceneUpdate  tasks: unknown, known to the team, done
``/events``                foxglove.Log          failures, meetings, anchors, reunions
``/A<i>/decisions``        epiplan.Decisions     robot i's track, anchor, target, model size
========================== ===================== ==============================================

Needs the ``record`` extra (``pip install 'epiplan[record]'``).
"""

from __future__ import annotations

import io
import json
from typing import Any

import numpy as np

from epiplan.config import TeamConfig
from epiplan.extras import require
from epiplan.geometry.grid import CellState
from epiplan.missions import foxglove as fx
from epiplan.missions.records import StepRecord
from epiplan.sim.scenarios import MissionScenario

__all__ = ["PALETTE", "McapRecording"]

PALETTE = ((0.12, 0.47, 0.71), (1.0, 0.5, 0.05), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16),
           (0.58, 0.4, 0.74), (0.55, 0.34, 0.29), (0.89, 0.47, 0.76), (0.5, 0.5, 0.5),
           (0.74, 0.74, 0.13), (0.09, 0.75, 0.81))
"""Robot i's colour is ``PALETTE[i % 10]`` (matplotlib's tab10, as in the pictures)."""

_MAP_COLOURS = np.zeros((len(CellState), 4), dtype=np.uint8)
_MAP_COLOURS[CellState.FREE] = (255, 255, 255, 255)
_MAP_COLOURS[CellState.OCCUPIED] = (25, 25, 25, 255)
_MAP_COLOURS[CellState.UNKNOWN] = (170, 170, 170, 255)
_MAP_EVERY = 1.0  # seconds between two /map messages


class McapRecording:
    """An MCAP file being written in memory: :meth:`add` each step, then :meth:`finish` for its
    bytes (so that nothing is written to disk before the mission has run)."""

    def __init__(self, scenario: MissionScenario, config: TeamConfig) -> None:
        writer_module = require("mcap.writer", "record", "epiplan simulate --record")
        self.scenario, self.config = scenario, config
        self._buffer = io.BytesIO()
        self._writer = writer_module.Writer(self._buffer)
        self._writer.start(profile="", library="epiplan")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._paths: list[list[tuple[float, float]]] = [[] for _ in scenario.starts]
        self._path_pieces = 0
        self._next_map = 0.0
        self._tasks: tuple[frozenset[int], frozenset[int]] | None = None
        self._publish("/obstacles", "foxglove.SceneUpdate", 0.0, self._obstacles())

    # -- writing ----------------------------------------------------------------------------------

    def _publish(self, topic: str, schema: str, seconds: float, message: dict[str, Any]) -> None:
        if topic not in self._channels:
            if schema not in self._schemas:
                self._schemas[schema] = self._writer.register_schema(
                    name=schema, encoding="jsonschema",
                    data=json.dumps(fx.SCHEMAS[schema]).encode("utf-8"))
            self._channels[topic] = self._writer.register_channel(
                topic=topic, message_encoding="json", schema_id=self._schemas[schema])
        stamp = round(seconds * 1e9)
        self._writer.add_message(self._channels[topic], log_time=stamp, publish_time=stamp,
                                 data=json.dumps(message, separators=(",", ":")).encode())

    def add(self, record: StepRecord) -> None:
        """Write the messages of one step."""
        now = record.time
        for i, (x, y, heading) in enumerate(record.poses):
            self._paths[i].append((float(x), float(y)))
            self._publish(f"/A{i + 1}/pose", "foxglove.PoseInFrame", now,
                          fx.pose_in_frame(now, x, y, heading))
            self._publish(f"/A{i + 1}/decisions", "epiplan.Decisions", now, {
                "timestamp": fx.timestamp(now), "robot": i + 1, "track": record.tracks[i],
                "anchor": record.anchors[i], "detouring": record.detouring[i],
                "target": {"x": float(record.targets[i][0]), "y": float(record.targets[i][1]),
                           "z": 0.0},
                "model_worlds": int(record.models[i].size) if record.models else 0})
        self._publish("/robots", "foxglove.SceneUpdate", now, self._robots(record))
        if len(record.particles) == len(record.poses):
            for i, particles in enumerate(record.particles):
                self._publish(f"/A{i + 1}/particles", "foxglove.SceneUpdate", now,
                              self._particles(now, i, particles, record.anchors[i]))
        links = [fx.line(np.array([record.poses[a][:2], record.poses[b][:2]]),
                         fx.color(0.1, 0.6, 0.1, 0.8), fx.LINE_LIST, 0.08)
                 for a, b in record.links]
        self._publish("/communication", "foxglove.SceneUpdate", now, fx.scene_update(
            [fx.scene_entity(now, "links", lines=links)]))
        if (record.tasks_known, record.tasks_done) != self._tasks:
            self._tasks = (record.tasks_known, record.tasks_done)
            self._publish("/tasks", "foxglove.SceneUpdate", now, self._task_scene(now, record))
        for event in record.events:
            level = fx.LOG_WARNING if "fails" in event else fx.LOG_INFO
            name = event.split(":", 1)[0] if event.startswith("A") else "mission"
            self._publish("/events", "foxglove.Log", now, fx.log(now, event, name, level))
        if now >= self._next_map:
            self._next_map = now + _MAP_EVERY
            self._publish("/paths", "foxglove.SceneUpdate", now, self._path_piece(now))
            rgba = _MAP_COLOURS[record.team_map]
            self._publish("/map", "foxglove.Grid", now,
                          fx.grid(now, rgba, self.config.map_resolution))

    def finish(self) -> bytes:
        """Close the file (summary, indices, statistics) and return its bytes."""
        self._writer.finish()
        return self._buffer.getvalue()

    # -- scenes -----------------------------------------------------------------------------------

    def _obstacles(self) -> dict[str, Any]:
        world, grey = self.scenario.world, fx.color(0.35, 0.35, 0.35)
        cylinders = [fx.cylinder(x, y, 2 * r, 0.5, grey) for x, y, r in world.circles]
        outlines = [fx.line(np.vstack([vertices, vertices[:1]]), grey, fx.LINE_STRIP, 0.15)
                    for vertices in world.polygons]
        edge = np.array([[0, 0], [world.width, 0], [world.width, world.height],
                         [0, world.height], [0, 0]], dtype=float)
        outlines.append(fx.line(edge, fx.color(0, 0, 0), fx.LINE_STRIP, 0.2))
        return fx.scene_update([fx.scene_entity(0.0, "obstacles", cylinders=cylinders,
                                                lines=outlines)])

    def _robots(self, record: StepRecord) -> dict[str, Any]:
        entities = []
        diameter = max(2 * self.config.robot_radius, 0.6)  # visible on a 50 m map
        for i, (x, y, _) in enumerate(record.poses):
            rgba = fx.color(*PALETTE[i % len(PALETTE)])
            anchor = "-" if record.anchors[i] is None else record.anchors[i]
            label = f"A{i + 1} track {record.tracks[i]} anchor {anchor}"
            entities.append(fx.scene_entity(
                record.time, f"A{i + 1}", cylinders=[fx.cylinder(x, y, diameter, 0.4, rgba)],
                texts=[fx.text(x, y, label, rgba)]))
        return fx.scene_update(entities)

    def _path_piece(self, now: float) -> dict[str, Any]:
        """Each robot's path since the last piece (from its last point on), as new entities."""
        entities = []
        for i, path in enumerate(self._paths):
            if len(path) > 1:
                entities.append(fx.scene_entity(now, f"A{i + 1} path {self._path_pieces}", lines=[
                    fx.line(np.array(path), fx.color(*PALETTE[i % 10], 0.7), fx.LINE_STRIP,
                            0.06)]))
            self._paths[i] = path[-1:]
        self._path_pieces += 1
        return fx.scene_update(entities)

    def _particles(self, now: float, robot: int, particles: np.ndarray,
                   anchor: int | None) -> dict[str, Any]:
        """Robot ``robot``'s copy ``(N, B, 2)``: its own particles solid, its beliefs of each
        teammate's faint, in the teammate's colour; the anchor behaviour's larger."""
        spheres = []
        for j, behaviours in enumerate(particles):
            alpha = 0.9 if j == robot else 0.35
            for b, (x, y) in enumerate(behaviours):
                size = 0.7 if anchor is not None and b + 1 == anchor else 0.35
                spheres.append(fx.sphere(x, y, size, fx.color(*PALETTE[j % 10], alpha)))
        return fx.scene_update([fx.scene_entity(now, f"A{robot + 1} particles",
                                                spheres=spheres)])

    def _task_scene(self, now: float, record: StepRecord) -> dict[str, Any]:
        spheres = []
        for identifier, (x, y) in enumerate(np.asarray(self.scenario.tasks).reshape(-1, 2)):
            if identifier in record.tasks_done:
                rgba = fx.color(0.1, 0.7, 0.1)
            elif identifier in record.tasks_known:
                rgba = fx.color(0.95, 0.6, 0.0)
            else:
                rgba = fx.color(0.6, 0.6, 0.6, 0.4)
            spheres.append(fx.sphere(x, y, 0.8, rgba))
        return fx.scene_update([fx.scene_entity(now, "tasks", spheres=spheres)])
