"""The configuration of a mission: the world's constants and the planner's, with their sources.

:class:`WorldConfig` holds what the simulator and the planners share (the team, sensing,
communication, time, the goal), :class:`PlannerConfig` what only planners read (the potential
field, the consensus, tracking), and :class:`TeamConfig` both, flat, so that a mission is a
function of (configuration, scenario, method, seed) and nothing else. Sources, in the comments
beside each field: "paper" (the Simulations section), "authors" (the authors' MATLAB code,
laurenbramblett/epistemic-planning-mrs-icra23), or "ours" (chosen here, with the reason).
:func:`load_config` reads a TOML or JSON file holding any subset of the fields (flat keys,
the field names below) and names the file and key of any mistake.

>>> TeamConfig().behaviour_speeds, TeamConfig().communication_range
((2.0, 1.0, 0.5), 10.0)
>>> TeamConfig(robots=3, particle_speed_factor=0.9).particle_speeds((2.0, 1.0, 0.5))
(1.8, 0.9, 0.45)
"""

from __future__ import annotations

import math
from dataclasses import MISSING, asdict, dataclass, fields
from itertools import pairwise
from pathlib import Path
from typing import Any

from epiplan.errors import EpiplanError, shown, unknown_key

__all__ = ["LIMITS", "MAX_STEPS", "METHODS", "RESOLUTION_RANGE", "ConfigError", "PlannerConfig",
           "TeamConfig", "WorldConfig", "config_from_mapping", "load_config", "read_config_file"]

METHODS = ("epistemic", "connected", "ideal")
_CHOICES = {"gap_reading": ("paper", "behaviour"), "frontier_pull": ("geodesic", "straight"),
            "group_events": ("auto", "on", "off"), "rendezvous_pull": ("geodesic", "straight")}
_RANGES = {"meeting_grace": (0.0, 10.0)}  # fields with a closed range of their own
GROUP_EVENTS_UP_TO = 5  # robots: "auto" applies group events in teams this small


class ConfigError(EpiplanError):
    """A configuration value or file is malformed; the message names the file and the key."""


@dataclass(frozen=True)
class WorldConfig:
    """The world's constants (the team, its sensing and communication, time, the goal), which
    the simulator and every planner share. Times are in seconds, lengths in metres, speeds in
    m/s. ``behaviour_speeds`` are the speeds robots can run at, nominal first and then after
    each kind of failure: the world's failure modes, which the planners' particles mirror.
    """

    # -- the team -----------------------------------------------------------------------------
    robots: int = 2  # paper: a two-robot team
    behaviour_speeds: tuple[float, ...] = (2.0, 1.0, 0.5)  # paper: particles at 2, 1, 0.5 m/s
    max_speed: float = 2.0  # paper: initial maximum velocity 2 m/s
    max_turn_rate: float = 1.5  # ours: a nimble ground robot (the tracking controller's default)
    robot_radius: float = 0.2  # ours: a small ground robot's body (the paper gives none)
    # -- sensing and communication ---------------------------------------------------------------
    lidar_range: float = 5.0  # paper: simulated lidar range 5 m
    lidar_beams: int = 360  # ours: one beam per degree covers every 0.5 m cell within 5 m
    communication_range: float = 10.0  # paper: 10 m from the centre of the robot
    line_of_sight: bool = False  # paper: range only
    map_resolution: float = 0.5  # ours: 100 x 100 cells on the paper's 50 m map
    task_completion_radius: float = 1.0  # ours: r_t
    # -- time -------------------------------------------------------------------------------
    time_step: float = 0.25  # ours: the controller's step; particles move in the same steps
    time_limit: float = 1200.0  # ours: a mission that has not ended by then is incomplete
    coverage_goal: float = 0.99  # ours: fraction of the reachable free cells to see

    def __post_init__(self) -> None:
        _check_fields(self, WorldConfig)
        _check_world(self)


@dataclass(frozen=True)
class PlannerConfig:
    """The planner's own constants (the potential field, the consensus, tracking), which only
    planners read."""

    # -- the potential field (eq:taskTotalForce); every term is a unit direction (authors) -----
    frontier_weight: float = 3.0  # authors: beta_1
    obstacle_weight: float = 10.0  # authors: beta_3
    obstacle_influence_radius: float = 0.6  # ours: the known obstacles within this act (F3) ...
    particle_clearance: float = 0.75  # ours: ... and particles' paths keep this from them
    teammate_weight: float = 1.0  # authors: |beta_2| before tau (repulsion, sign from phi_i)
    rendezvous_weight_max: float = 5.0  # authors: the teammates' weight grows to this after tau
    rendezvous_growth: float = 1.01  # authors: weight (k - tau) * 1.01^(k - tau), k in ramp steps
    frontier_decay: float = 0.99  # authors: frontier weight 3 * 0.99^(k - tau) after tau
    ramp_step: float = 0.1  # authors: their step, 0.1 s, in which k counts
    task_weight: float = 3.0  # ours: beta_4 while a task is queued (beta_1 = 0 then), as beta_1
    rendezvous_threshold: float = 40.0  # ours: tau; the authors' 5 s suits their 15 m maps only
    # -- particles and consensus ------------------------------------------------------------------
    particle_speed_factor: float = 1.0  # ours: kappa; calibrated (1.0 beat 0.9 and 0.8)
    meeting_distance_factor: float = 1.5  # authors: anchor particles meet within 1.5 x lidar
    meeting_range_fraction: float = 0.75  # ours: and within 3/4 of the communication range, the
    # authors' 7.5 m of 10 m: particles see each other as robots would (paper), so a meeting
    # puts robots at their particles within range (at 5 m, 7.5 m meetings passed unheard)
    presence_fraction: float = 0.25  # ours: present within a quarter of the communication range
    meeting_grace: float = 8.0  # ours: a meeting is judged this long after the anchor particles
    # meet (at most 10 s; 0: at once), and they wait there meanwhile, so robots behind them
    # catch up and come into range first; calibrated on seeds 100-109 (0 / 1 failures):
    # 4 s left 3 missions with an advance no failure explains, 8 s one, with 6 / 10 and
    # 17 / 21 meetings attended
    gap_reading: str = "paper"  # ours: "paper" (one GAP per particle) or "behaviour"
    frontier_pull: str = "geodesic"  # ours: F1 along grid paths ("straight": eq:gotofront)
    rendezvous_pull: str = "geodesic"  # ours: F2 after tau along grid paths to the cell C reaches
    # ("straight": eq:cooperativeBehavior, whose nearest teammate dominates: clusters can form)
    assignment_period: int = 4  # ours: the GAP is solved every 4 steps (1 s), held between
    frontier_sample: int = 200  # ours: at most this many frontier cells enter a GAP
    group_events: str = "auto"  # ours: part of the team in range is an epistemic event ("on"),
    # or shares maps only ("off"); "auto": on up to 5 robots. Bounded models keep every size
    # small, but a talk in a group of g robots has up to 3^g events over models of 3^N worlds:
    # a 5-robot mission took 12.5 s with them, 10.8 s without; an 8-robot one was stopped after
    # 250 s (19 s without)
    # -- the robot ------------------------------------------------------------------------------
    tracking_horizon: int = 6  # ours: steps the controller looks ahead (1.5 s) ...
    tracking_follow_turns: int = 3  # ... and turn rates it tries after the first command
    stagnation_window: int = 24  # ours: 6 s of 0.25 s steps ...
    stagnation_threshold: float = 0.5  # ... within half a metre: stuck, so take an A* path

    def __post_init__(self) -> None:
        _check_fields(self, PlannerConfig)

    def particle_speeds(self, speeds: tuple[float, ...]) -> tuple[float, ...]:
        """The speeds particles move at for a robot with behaviours ``speeds``: kappa v_b."""
        return tuple(round(self.particle_speed_factor * s, 12) for s in speeds)


@dataclass(frozen=True)
class TeamConfig(PlannerConfig, WorldConfig):
    """Every constant of a mission: the :class:`WorldConfig` fields, then the
    :class:`PlannerConfig` fields, flat, as configuration files write them. A planner reads
    the world's constants too (its robot's speed, sensing and range); a simulator needs only
    the :class:`WorldConfig` part, which a ``TeamConfig`` is.
    """

    def __post_init__(self) -> None:
        _check_fields(self, TeamConfig)
        _check_world(self)

    @property
    def uses_group_events(self) -> bool:
        """Whether a connected part of the team (not all of it) is an epistemic event: it
        shares tracks, sees its members' failures and parts (``group_events``)."""
        if self.group_events == "auto":
            return self.robots <= GROUP_EVENTS_UP_TO
        return self.group_events == "on"

    @property
    def meeting_distance(self) -> float:
        """How close the anchor particles must all be for a meeting a_0: 1.5 x lidar range, at
        most 3/4 of the communication range."""
        return min(self.meeting_distance_factor * self.lidar_range,
                   self.meeting_range_fraction * self.communication_range)

    @property
    def presence_distance(self) -> float:
        """How close a robot must be to its particle to count as present at a meeting."""
        return self.presence_fraction * self.communication_range

    def to_dict(self) -> dict[str, Any]:
        """The configuration as plain values (tuples as lists), as :func:`load_config` reads."""
        values = asdict(self)
        values["behaviour_speeds"] = list(self.behaviour_speeds)
        return values


def _check_fields(config: Any, kind: type) -> None:
    """Every field of ``kind`` in ``config`` has a value of its kind and range."""
    for field in fields(kind):
        value = getattr(config, field.name)
        if field.name == "behaviour_speeds":
            _check_speeds(value)
        elif field.name in _CHOICES:
            if value not in _CHOICES[field.name]:
                options = " or ".join(repr(c) for c in _CHOICES[field.name])
                raise ConfigError(f"{field.name}: {options}, not {shown(value)}")
        elif field.name in _RANGES:
            low, high = _RANGES[field.name]
            if isinstance(value, bool) or not isinstance(value, int | float) or not (
                    low <= value <= high):
                raise ConfigError(f"{field.name}: a number from {low:g} to {high:g} s, not "
                                  f"{shown(value)}")
        elif field.name == "line_of_sight":
            if not isinstance(value, bool):
                raise ConfigError(f"line_of_sight: true or false, not {shown(value)}")
        elif field.type == "int" or isinstance(field.default, int):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ConfigError(f"{field.name}: a whole number >= 1, not {shown(value)}")
        elif isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and value > 0):
            raise ConfigError(f"{field.name}: a finite number > 0, not {shown(value)}")


LIMITS = {"robots": 64, "lidar_beams": 4096, "lidar_range": 1000.0,
          "communication_range": 10_000.0, "time_limit": 100_000.0}
"""The largest value of each field a mission accepts (a sanity bound on its work and memory,
far beyond any experiment here); ``MAX_STEPS`` bounds time_limit / time_step, and
``map_resolution`` lies within ``RESOLUTION_RANGE``."""
MAX_STEPS = 1_000_000
RESOLUTION_RANGE = (0.05, 5.0)


def _check_world(config: WorldConfig) -> None:
    for name, limit in LIMITS.items():
        if getattr(config, name) > limit:
            raise ConfigError(f"{name}: at most {limit:g} (epiplan.config.LIMITS), not "
                              f"{shown(getattr(config, name))}")
    low, high = RESOLUTION_RANGE
    if not low <= config.map_resolution <= high:
        raise ConfigError(f"map_resolution: from {low:g} to {high:g} m, not "
                          f"{shown(config.map_resolution)}")
    if config.time_step > config.time_limit:
        raise ConfigError(f"time_step: at most time_limit ({config.time_limit:g} s), not "
                          f"{config.time_step:g}")
    steps = config.time_limit / config.time_step
    if steps > MAX_STEPS:
        raise ConfigError(f"time_step: time_limit / time_step is at most {MAX_STEPS:,} steps "
                          f"(epiplan.config.MAX_STEPS), not {steps:,.0f}")
    if not 0 < config.coverage_goal <= 1:
        raise ConfigError(f"coverage_goal: in (0, 1], not {config.coverage_goal}")
    if config.max_speed < config.behaviour_speeds[0]:
        raise ConfigError(f"max_speed: {config.max_speed} is below the fastest behaviour "
                          f"({config.behaviour_speeds[0]}): no robot could track it")


def _check_speeds(value: Any) -> None:
    if not isinstance(value, tuple) or not value or any(
            isinstance(s, bool) or not isinstance(s, int | float) or not math.isfinite(s)
            or s <= 0 for s in value):
        raise ConfigError(f"behaviour_speeds: positive speeds, not {shown(value)}")
    if any(a < b for a, b in pairwise(value)):
        raise ConfigError(f"behaviour_speeds: fastest (most likely) first, not {shown(value)}")


def _defaults() -> dict[str, Any]:
    return {f.name: f.default for f in fields(TeamConfig) if f.default is not MISSING}


def load_config(path: str | Path, **overrides: Any) -> TeamConfig:
    """A configuration from a TOML (``.toml``) or JSON file of flat keys, then ``overrides``.

    Unknown keys, values of the wrong kind and unreadable files raise :class:`ConfigError`
    naming the file (and the key)."""
    return config_from_mapping(read_config_file(path), str(path), **overrides)


def read_config_file(path: str | Path, limit: int | None = None) -> dict[str, Any]:
    """The table of a TOML (``.toml``) or JSON configuration file, unchecked; an unreadable,
    oversized (``limit`` bytes, default ``epiplan.inputs.MAX_INPUT_BYTES``) or malformed file
    raises :class:`ConfigError` naming it."""
    from epiplan.inputs import MAX_INPUT_BYTES, read_table

    values = read_table(path, ConfigError, MAX_INPUT_BYTES if limit is None else limit)
    if not isinstance(values, dict):
        raise ConfigError(f"{path}: the configuration must be a table of keys")
    return values


def config_from_mapping(values: dict[str, Any], where: str = "configuration",
                        **overrides: Any) -> TeamConfig:
    """A configuration from a mapping of field names to values (then ``overrides``)."""
    known = _defaults()
    merged = {**values, **overrides}
    for key in merged:
        if key not in known:
            raise ConfigError(f"{where}: {unknown_key(key, known)}")
    if isinstance(merged.get("behaviour_speeds"), list):
        merged["behaviour_speeds"] = tuple(merged["behaviour_speeds"])
    for key, value in merged.items():
        if isinstance(known[key], float) and isinstance(value, int) and not isinstance(value,
                                                                                       bool):
            merged[key] = float(value)
    try:
        return TeamConfig(**merged)
    except ConfigError as error:
        raise ConfigError(f"{where}: {error}") from None
