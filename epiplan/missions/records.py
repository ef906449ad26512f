"""What a mission driver produces, whichever simulator stands under the planners: the
mission's :class:`MissionResult`, a :class:`StepRecord` per step for traces and pictures, the
consensus check between the planners' copies, and the progress bar.

Nothing here reads a simulator: the drivers (``epiplan.missions.mission`` on the builtin
simulator, ``epiplan.irsim_bridge`` on IR-SIM) hand in the true poses and what they measured.
"""

from __future__ import annotations

import math
import sys
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from del_core import KripkeModel
from epiplan.geometry.grid import CellState
from epiplan.planner.robot import RobotPlanner

__all__ = ["MissionResult", "StepRecord", "planners_disagree", "progress_bar", "show_progress",
           "step_record"]

_CONSENSUS_TOLERANCE = 1e-9


@dataclass(frozen=True)
class MissionResult:
    """What a mission measured (the fields of ``epiplan simulate --json``)."""

    method: str
    robots: int
    failures: int
    comm_range: float
    seed: int
    mission_time: float
    complete: bool
    coverage: float
    tasks_total: int
    tasks_done: int
    collisions: int
    consensus_violations: int
    rendezvous: int
    steps: int
    wall_seconds: float
    meetings: int = 0
    meetings_attended: int = 0
    advances: int = 0
    advances_unfailed: int = 0
    separations: int = 0
    reunions_late: int = 0
    lag_p90: float = math.nan
    time_apart: float = 0.0
    coverage_curve: tuple[tuple[float, float], ...] = field(default=(), repr=False)

    def to_dict(self, curve: bool = False) -> dict[str, Any]:
        """The result as plain values (the coverage curve only when asked)."""
        values = asdict(self)
        values.pop("coverage_curve")
        if math.isnan(values["lag_p90"]):
            values["lag_p90"] = None  # the team never parted: JSON has no NaN
        if curve:
            values["coverage_curve"] = [list(point) for point in self.coverage_curve]
        return values


@dataclass(frozen=True, eq=False)
class StepRecord:
    """The state after a step, for traces and pictures (values, not references to planners).

    ``poses`` ``(N, 3)`` true poses; ``particles[i]`` robot i + 1's copy of the team's particles
    ``(N, B, 2)``; ``anchors``, ``tracks``: each robot's anchor and tracked behaviour (its own
    decisions); ``targets`` ``(N, 2)``: where each robot steers; ``detouring``: off its particle
    for a task; ``connected``: the whole team is connected; ``team_map``: the ``CellState`` of
    every cell on the team's maps merged; ``seen``: cells any lidar has seen; ``tasks_known``
    and ``tasks_done`` by identifier; ``events``: what happened in the step; ``links``: the
    pairs of robots (indices from 0) the true communication graph joins; ``waiting``: per robot,
    the anchor of the meeting in its grace period (its anchor particles met and wait), or None;
    ``models``: each
    robot's Kripke model (immutable, so held by reference)."""

    time: float
    poses: np.ndarray
    particles: tuple[np.ndarray, ...]
    anchors: tuple[int | None, ...]
    tracks: tuple[int, ...]
    targets: np.ndarray
    detouring: tuple[bool, ...]
    connected: bool
    team_map: np.ndarray
    seen: np.ndarray
    tasks_known: frozenset[int]
    tasks_done: frozenset[int]
    events: tuple[str, ...]
    models: tuple[KripkeModel, ...]
    links: tuple[tuple[int, int], ...] = ()
    waiting: tuple[int | None, ...] = ()


def planners_disagree(planners: list[RobotPlanner]) -> bool:
    """Two robots' copies of the team's particles differ (by more than 1e-9 m), or their
    anchors differ."""
    first = planners[0]
    if first.particles is None:
        return False
    for other in planners[1:]:
        if other.particles is None or other.decisions().anchor != first.decisions().anchor:
            return True
        if np.abs(other.particles.positions - first.particles.positions).max() > (
                _CONSENSUS_TOLERANCE):
            return True
    return False


def step_record(now: float, poses: np.ndarray, planners: list[RobotPlanner], connected: bool,
                seen: np.ndarray, done: set[int], events: list[str],
                links: tuple[tuple[int, int], ...] = ()) -> StepRecord:
    """The record of a step: the true state handed in, and what each planner decided."""
    team = planners[0].grid
    for planner in planners[1:]:
        team = team.merged_with(planner.grid)
    states = team.states().astype(np.int8)
    states[np.logical_or.reduce([p.hits for p in planners])] = CellState.OCCUPIED
    return StepRecord(
        time=now, poses=poses.copy(),
        particles=tuple(p.particles.positions for p in planners if p.particles is not None),
        anchors=tuple(p.decisions().anchor for p in planners),
        tracks=tuple(p.decisions().track for p in planners),
        targets=np.array([p.target for p in planners]),
        detouring=tuple(p.detouring for p in planners), connected=connected,
        team_map=states, seen=seen.copy(),
        tasks_known=frozenset().union(*(p.tasks for p in planners)),
        tasks_done=frozenset(done),
        events=tuple(events) + tuple(f"A{p.robot}: {entry}" for p in planners for entry in p.log),
        models=tuple(p.epistemic.model for p in planners),
        links=tuple(sorted((min(a, b), max(a, b)) for a, b in links)),
        waiting=tuple(None if (pending := p.report().pending) is None else pending.anchor
                      for p in planners))


def progress_bar() -> Any:
    """A bar of the coverage toward the goal (the mission's time is not known in advance),
    on standard error when it is a terminal (a log gets no bar)."""
    from tqdm import tqdm

    terminal = bool(getattr(sys.stderr, "isatty", None) and sys.stderr.isatty())
    return tqdm(total=100.0, leave=False, dynamic_ncols=True, disable=not terminal,
                bar_format="{percentage:3.0f}% of the coverage goal |{bar}| {desc}")


def show_progress(bar: Any, now: float, coverage: float, goal: float) -> None:
    """Move the bar to the coverage reached toward the goal, the mission time beside it."""
    bar.set_description_str(f"mission time {now:.0f} s, coverage {coverage:.0%}",
                            refresh=False)
    bar.update(min(100.0, 100.0 * coverage / goal) - bar.n)
