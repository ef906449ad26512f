"""The configuration file's two parts for missions drawn at random: the ``TeamConfig`` keys
and the optional ``[map]`` table of :class:`~epiplan.sim.scenarios.MapSettings` keys, each
mistake named with the file and the key."""

from __future__ import annotations

import math
from dataclasses import fields
from pathlib import Path
from typing import Any

from epiplan.config import TeamConfig, config_from_mapping, read_config_file
from epiplan.errors import unknown_key
from epiplan.sim.scenarios import MapSettings, ScenarioError
from epiplan.sim.world import WorldError

__all__ = ["load_settings", "map_settings_from"]


def map_settings_from(table: Any, where: str) -> MapSettings:
    """``MapSettings`` from a mapping of its field names (a configuration file's ``[map]``
    table); a mistake raises :class:`ScenarioError` naming ``where`` and the key."""
    if not isinstance(table, dict):
        raise ScenarioError(f"{where}: map: a table of map settings, not {table!r}")
    known = {f.name: f for f in fields(MapSettings)}
    values = {}
    for key, value in table.items():
        if key not in known:
            raise ScenarioError(f"{where}: map: {unknown_key(key, known)}")
        default = known[key].default
        if key == "start_center":
            ok = value is None or (isinstance(value, list | tuple) and len(value) == 2 and all(
                isinstance(v, int | float) and not isinstance(v, bool) for v in value))
            value = None if value is None else tuple(float(v) for v in value) if ok else value
        elif isinstance(default, int):
            ok = isinstance(value, int) and not isinstance(value, bool)
        else:
            ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(
                value)
            value = float(value) if ok else value
        if not ok:
            raise ScenarioError(f"{where}: map: {key}: not a valid value: {value!r}")
        values[key] = value
    try:
        return MapSettings(**values)
    except WorldError as error:
        raise ScenarioError(f"{where}: map: {error}") from None


def load_settings(path: str | Path, limit: int | None = None,
                  **overrides: Any) -> tuple[TeamConfig, MapSettings]:
    """The team configuration (then ``overrides``) and the map settings of a configuration file
    (read up to ``limit`` bytes): its flat keys are ``TeamConfig`` fields, its optional
    ``[map]`` table ``MapSettings`` fields (the maps ``epiplan simulate`` and ``epiplan sweep``
    draw)."""
    values = read_config_file(path, limit)
    table = values.pop("map", {})
    return config_from_mapping(values, str(path), **overrides), map_settings_from(table, str(path))
