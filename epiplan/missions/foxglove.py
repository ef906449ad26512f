"""Foxglove's well-known message types, JSON-encoded: the JSON Schemas a recording declares and
the message values it writes.

Foxglove recognises a channel by its schema name (``foxglove.SceneUpdate``, ``foxglove.Grid``,
...) with the ``jsonschema`` schema encoding and ``json`` messages; the schemas here describe
the fields this project writes, by Foxglove's documented field names and types (times as
``{"sec", "nsec"}``, byte arrays base64-encoded, enumerations as integers). ``epiplan.Decisions``
is this project's own type: what a robot decided in a step.

>>> sorted(SCHEMAS)[:3]
['epiplan.Decisions', 'foxglove.Grid', 'foxglove.Log']
>>> pose_in_frame(1.25, 2.0, 3.0, 0.0)["timestamp"]
{'sec': 1, 'nsec': 250000000}
"""

from __future__ import annotations

import base64
import math
from typing import Any

import numpy as np

__all__ = ["FRAME", "LINE_LIST", "LINE_STRIP", "LOG_INFO", "LOG_WARNING", "SCHEMAS", "color",
           "cylinder", "grid", "line", "log", "pose", "pose_in_frame", "scene_entity",
           "scene_update", "sphere", "text", "timestamp"]

FRAME = "map"
"""The frame of every message: the mission's map, metres, x right, y up, origin at a corner."""

LOG_INFO = 2
"""foxglove.Log's level INFO (its LogLevel enumeration)."""

LOG_WARNING = 3
"""foxglove.Log's level WARNING."""

LINE_STRIP = 0
"""foxglove.LinePrimitive's type LINE_STRIP: the points joined in order."""

LINE_LIST = 2
"""foxglove.LinePrimitive's type LINE_LIST: the points joined in pairs."""

_UINT8 = 1  # foxglove.PackedElementField's NumericType


def _object(properties: dict[str, Any], title: str | None = None) -> dict[str, Any]:
    """An object with exactly these fields (what this project writes, every one of them)."""
    schema: dict[str, Any] = {"type": "object", "properties": properties,
                              "required": list(properties), "additionalProperties": False}
    if title:
        schema["title"] = title
    return schema


_NUMBER, _INTEGER = {"type": "number"}, {"type": "integer"}
_STRING, _BOOLEAN = {"type": "string"}, {"type": "boolean"}
_TIME = _object({"sec": _INTEGER, "nsec": _INTEGER}, "time")
_VECTOR3 = _object({"x": _NUMBER, "y": _NUMBER, "z": _NUMBER}, "foxglove.Vector3")
_QUATERNION = _object({"x": _NUMBER, "y": _NUMBER, "z": _NUMBER, "w": _NUMBER},
                      "foxglove.Quaternion")
_POSE = _object({"position": _VECTOR3, "orientation": _QUATERNION}, "foxglove.Pose")
_COLOR = _object({"r": _NUMBER, "g": _NUMBER, "b": _NUMBER, "a": _NUMBER}, "foxglove.Color")
_POINT3 = _object({"x": _NUMBER, "y": _NUMBER, "z": _NUMBER}, "foxglove.Point3")


def _array(items: dict[str, Any]) -> dict[str, Any]:
    return {"type": "array", "items": items}


_SPHERE = _object({"pose": _POSE, "size": _VECTOR3, "color": _COLOR},
                  "foxglove.SpherePrimitive")
_CYLINDER = _object({"pose": _POSE, "size": _VECTOR3, "bottom_scale": _NUMBER,
                     "top_scale": _NUMBER, "color": _COLOR}, "foxglove.CylinderPrimitive")
_LINE = _object({"type": _INTEGER, "pose": _POSE, "thickness": _NUMBER,
                 "scale_invariant": _BOOLEAN, "points": _array(_POINT3), "color": _COLOR,
                 "colors": _array(_COLOR), "indices": _array(_INTEGER)},
                "foxglove.LinePrimitive")
_TEXT = _object({"pose": _POSE, "billboard": _BOOLEAN, "font_size": _NUMBER,
                 "scale_invariant": _BOOLEAN, "color": _COLOR, "text": _STRING},
                "foxglove.TextPrimitive")
_ENTITY = _object({
    "timestamp": _TIME, "frame_id": _STRING, "id": _STRING, "lifetime": _TIME,
    "frame_locked": _BOOLEAN, "metadata": _array(_object({"key": _STRING, "value": _STRING})),
    "spheres": _array(_SPHERE), "cylinders": _array(_CYLINDER), "lines": _array(_LINE),
    "texts": _array(_TEXT)}, "foxglove.SceneEntity")

SCHEMAS: dict[str, dict[str, Any]] = {
    "foxglove.SceneUpdate": _object({
        "deletions": _array(_object({"timestamp": _TIME, "type": _INTEGER, "id": _STRING})),
        "entities": _array(_ENTITY)}, "foxglove.SceneUpdate"),
    "foxglove.PoseInFrame": _object({"timestamp": _TIME, "frame_id": _STRING, "pose": _POSE},
                                    "foxglove.PoseInFrame"),
    "foxglove.Grid": _object({
        "timestamp": _TIME, "frame_id": _STRING, "pose": _POSE, "column_count": _INTEGER,
        "cell_size": _object({"x": _NUMBER, "y": _NUMBER}, "foxglove.Vector2"),
        "row_stride": _INTEGER, "cell_stride": _INTEGER,
        "fields": _array(_object({"name": _STRING, "offset": _INTEGER, "type": _INTEGER},
                                 "foxglove.PackedElementField")),
        "data": {"type": "string", "contentEncoding": "base64"}}, "foxglove.Grid"),
    "foxglove.Log": _object({"timestamp": _TIME, "level": _INTEGER, "message": _STRING,
                             "name": _STRING, "file": _STRING, "line": _INTEGER},
                            "foxglove.Log"),
    "epiplan.Decisions": _object({
        "timestamp": _TIME, "robot": _INTEGER, "track": _INTEGER,
        "anchor": {"type": ["integer", "null"]}, "target": _POINT3, "detouring": _BOOLEAN,
        "model_worlds": _INTEGER}, "epiplan.Decisions"),
}
"""The JSON Schema of every type a recording writes, by schema name."""


def timestamp(seconds: float) -> dict[str, int]:
    """A Foxglove time from mission seconds."""
    nanoseconds = round(seconds * 1e9)
    return {"sec": nanoseconds // 1_000_000_000, "nsec": nanoseconds % 1_000_000_000}


def pose(x: float, y: float, heading: float = 0.0, z: float = 0.0) -> dict[str, Any]:
    """A pose in the map's plane: position and a turn of ``heading`` about z."""
    return {"position": {"x": float(x), "y": float(y), "z": float(z)},
            "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(heading / 2),
                            "w": math.cos(heading / 2)}}


def color(r: float, g: float, b: float, a: float = 1.0) -> dict[str, float]:
    """A colour, components in [0, 1]."""
    return {"r": float(r), "g": float(g), "b": float(b), "a": float(a)}


def pose_in_frame(seconds: float, x: float, y: float, heading: float) -> dict[str, Any]:
    """A foxglove.PoseInFrame in the map frame."""
    return {"timestamp": timestamp(seconds), "frame_id": FRAME, "pose": pose(x, y, heading)}


def sphere(x: float, y: float, diameter: float, rgba: dict[str, float]) -> dict[str, Any]:
    """A foxglove.SpherePrimitive on the map's plane."""
    return {"pose": pose(x, y), "size": {"x": diameter, "y": diameter, "z": diameter},
            "color": rgba}


def cylinder(x: float, y: float, diameter: float, height: float,
             rgba: dict[str, float]) -> dict[str, Any]:
    """A foxglove.CylinderPrimitive standing on the map's plane."""
    return {"pose": pose(x, y, z=height / 2),
            "size": {"x": diameter, "y": diameter, "z": height},
            "bottom_scale": 1.0, "top_scale": 1.0, "color": rgba}


def line(points: np.ndarray, rgba: dict[str, float], kind: int = LINE_STRIP,
         thickness: float = 0.1) -> dict[str, Any]:
    """A foxglove.LinePrimitive through ``points`` ``(K, 2)``."""
    return {"type": kind, "pose": pose(0.0, 0.0), "thickness": thickness,
            "scale_invariant": False,
            "points": [{"x": float(x), "y": float(y), "z": 0.05} for x, y in points],
            "color": rgba, "colors": [], "indices": []}


def text(x: float, y: float, words: str, rgba: dict[str, float]) -> dict[str, Any]:
    """A foxglove.TextPrimitive facing the viewer, 14 px."""
    return {"pose": pose(x, y, z=0.6), "billboard": True, "font_size": 14.0,
            "scale_invariant": True, "color": rgba, "text": words}


def scene_entity(seconds: float, identifier: str, **primitives: list[dict[str, Any]]) -> dict[
        str, Any]:
    """A foxglove.SceneEntity of the given primitives (``spheres=...``, ``lines=...``)."""
    entity: dict[str, Any] = {"timestamp": timestamp(seconds), "frame_id": FRAME,
                              "id": identifier, "lifetime": {"sec": 0, "nsec": 0},
                              "frame_locked": False, "metadata": []}
    for kind in ("spheres", "cylinders", "lines", "texts"):
        entity[kind] = primitives.get(kind, [])
    return entity


def scene_update(entities: list[dict[str, Any]]) -> dict[str, Any]:
    """A foxglove.SceneUpdate that replaces the entities of the same ids."""
    return {"deletions": [], "entities": entities}


def grid(seconds: float, rgba: np.ndarray, resolution: float) -> dict[str, Any]:
    """A foxglove.Grid of colours ``(rows, columns, 4)`` uint8, row 0 at y = 0."""
    columns = rgba.shape[1]
    return {"timestamp": timestamp(seconds), "frame_id": FRAME, "pose": pose(0.0, 0.0),
            "column_count": int(columns), "cell_size": {"x": resolution, "y": resolution},
            "row_stride": int(columns) * 4, "cell_stride": 4,
            "fields": [{"name": name, "offset": k, "type": _UINT8}
                       for k, name in enumerate(("red", "green", "blue", "alpha"))],
            "data": base64.b64encode(np.ascontiguousarray(rgba, dtype=np.uint8).tobytes())
            .decode("ascii")}


def log(seconds: float, message: str, name: str, level: int = LOG_INFO) -> dict[str, Any]:
    """A foxglove.Log line."""
    return {"timestamp": timestamp(seconds), "level": level, "message": message,
            "name": name, "file": "", "line": 0}
