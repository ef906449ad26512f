"""Pictures of a mission: snapshots at its events, the methods side by side, coverage curves
and animations.

Every picture is drawn from :class:`~epiplan.missions.records.StepRecord` values (collect them
with ``run_mission(..., on_step=records.append)``) and the mission's scenario. A snapshot
(:mod:`epiplan.missions.snapshot`) shows what the paper's "Snapshots of example simulations"
show; the panels are chosen at the mission's moments (:mod:`epiplan.missions.moments`): its
failures, the meetings of the anchor particles, the anchor moves, the reunions, its end.

The figures are plain :class:`matplotlib.figure.Figure` objects rendered by Agg, never pyplot
windows: saving a picture neither needs a display nor changes the backend a user has chosen.
matplotlib comes with the ``render`` extra (part of ``planner``).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from epiplan.config import TeamConfig
from epiplan.errors import EpiplanError, counted
from epiplan.extras import require
from epiplan.missions.moments import Moment, chosen_moments, failed_by, mission_moments
from epiplan.missions.records import StepRecord
from epiplan.missions.snapshot import (
    CONNECTED_COLOUR,
    DISCONNECTED_COLOUR,
    add_legend,
    draw_snapshot,
    map_image,
)
from epiplan.sim.scenarios import MissionScenario

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["CONNECTED_COLOUR", "DISCONNECTED_COLOUR", "PlotError", "draw_snapshot",
           "map_image", "mission_title", "save_animation", "save_comparison",
           "save_coverage_plot", "save_snapshots"]

_DPI = 110
_PANEL_INCHES = 4.2
_GIF_INCHES, _GIF_DPI = (8.4, 8.4), 100  # 840 px wide


class PlotError(EpiplanError):
    """A picture cannot be made: no records, a bad panel count or an unsupported file suffix."""


def _matplotlib() -> Any:
    """matplotlib, or the error naming the extra that installs it."""
    return require("matplotlib", "render", "epiplan.missions.plots")


def _figure(width: float, height: float, layout: str | None = "constrained") -> Figure:
    """A figure outside pyplot (no window, no backend switch), laid out by ``layout``."""
    _matplotlib()
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout=layout)


def _suffix(path: str | os.PathLike[str], allowed: tuple[str, ...]) -> str:
    """The file format of ``path`` by its suffix, refused unless in ``allowed``."""
    suffix = Path(path).suffix.lower()
    if suffix not in allowed:
        raise PlotError(f"{os.fspath(path)}: cannot draw to {suffix or 'a file without suffix'!r};"
                        f" use {' or '.join(allowed)}")
    return suffix[1:]


def _evenly_spaced(count: int, panels: int) -> list[int]:
    """``panels`` indices spread evenly from the first record to the last (fewer if there are
    fewer records)."""
    return sorted(set(np.rint(np.linspace(0, count - 1, min(panels, count))).astype(int).tolist()))


def mission_title(method: str, scenario: MissionScenario) -> str:
    """The title of a mission's figure: method, seed, team and failures."""
    robots = len(scenario.starts)
    failures = "no failure" if not scenario.failures else ", ".join(
        f"A{f.robot} fails at {f.time:g} s ({f.speed_cap:g} m/s)" for f in scenario.failures)
    return (f"{method} method, seed {scenario.seed}, {counted(robots, 'robot')}, "
            f"{failures}")


def _trail(records: Sequence[StepRecord], index: int) -> np.ndarray:
    """The robots' positions ``(K, N, 2)`` in the records before ``index``."""
    if index == 0:
        return np.zeros((0, len(records[0].poses), 2))
    return np.array([np.asarray(r.poses)[:, :2] for r in records[:index]])


def _panels(records: Sequence[StepRecord], panels: int, times: Sequence[float] | None,
            titles: Sequence[str] | None) -> list[tuple[int, str]]:
    """(record index, title) of every panel: at the given times, or at the mission's moments."""
    if times is not None:
        stamps = np.array([record.time for record in records])
        chosen = [int(np.argmin(np.abs(stamps - time))) for time in times]
        if titles is not None and len(titles) != len(chosen):
            raise PlotError(f"save_snapshots: {len(chosen)} panels but {len(titles)} titles")
        return [(at, titles[k] if titles is not None else
                 f"t = {round(records[at].time, 2):g} s") for k, at in enumerate(chosen)]
    if titles is not None:
        raise PlotError("save_snapshots: titles go with times")
    return [(m.index, _moment_title(m)) for m in chosen_moments(mission_moments(records),
                                                                  panels)]


def _moment_title(moment: Moment) -> str:
    """The panel title of a moment, wrapped to two lines where it is long."""
    import textwrap

    return "\n".join(textwrap.wrap(f"t = {round(moment.time, 2):g} s: {moment.label}", 44))


def save_snapshots(records: Sequence[StepRecord], scenario: MissionScenario, config: TeamConfig,
                   path: str | os.PathLike[str], panels: int = 5,
                   times: Sequence[float] | None = None,
                   titles: Sequence[str] | None = None, title: str | None = None) -> None:
    """Save snapshots side by side as a PNG or SVG (by the suffix of ``path``), to show how a
    mission unfolded: at most ``panels`` of them at the mission's moments (its failures,
    meetings, anchor moves, reunions and its end, each named in the panel's title), or the
    records nearest ``times``, titled ``titles``; ``title`` heads the figure
    (:func:`mission_title`), and one legend explains every mark."""
    fmt = _suffix(path, (".png", ".svg"))
    if not records:
        raise PlotError("save_snapshots: no records to draw")
    if panels < 1:
        raise PlotError(f"save_snapshots: panels must be at least 1, not {panels}")
    chosen = _panels(records, panels, times, titles)
    moments = mission_moments(records)
    figure = _figure(_PANEL_INCHES * max(len(chosen), 2), _PANEL_INCHES + 1.6)
    axes = figure.subplots(1, len(chosen), squeeze=False)[0]
    for ax, (at, heading) in zip(axes, chosen, strict=True):
        draw_snapshot(ax, records[at], scenario, config, heading, _trail(records, at),
                      failed_by(moments, records[at].time))
    if title:
        figure.suptitle(title, fontsize=11)
    add_legend(figure, len(records[0].poses))
    figure.savefig(os.fspath(path), format=fmt, dpi=_DPI, bbox_inches="tight", pad_inches=0.08)


def save_comparison(runs: Mapping[str, Sequence[StepRecord]], scenario: MissionScenario,
                    config: TeamConfig, path: str | os.PathLike[str],
                    times: Sequence[float], labels: Sequence[str] | None = None) -> None:
    """Save the methods side by side on one map, as the paper's "snapshots of example
    simulations": a row per method (``runs``: method -> its records), a column per time in
    ``times`` (a method whose mission ended earlier shows its end), named in the first row by
    ``labels`` (what happened then in the first method's mission), under a title naming the
    map."""
    fmt = _suffix(path, (".png", ".svg"))
    if not runs or not all(runs.values()) or not times:
        raise PlotError("save_comparison: every method needs records, and at least one time")
    if labels is not None and len(labels) != len(times):
        raise PlotError(f"save_comparison: {len(times)} times but {len(labels)} labels")
    figure = _figure(_PANEL_INCHES * 0.9 * len(times), _PANEL_INCHES * 0.95 * len(runs) + 1.4)
    axes = figure.subplots(len(runs), len(times), squeeze=False)
    for number, (row, (method, records)) in enumerate(zip(axes, runs.items(), strict=True)):
        stamps = np.array([record.time for record in records])
        moments = mission_moments(records)
        for column, (ax, time) in enumerate(zip(row, times, strict=True)):
            at = int(np.argmin(np.abs(stamps - time)))
            said = f": {labels[column]}" if labels is not None and number == 0 else ""
            if time > stamps[-1] + 1e-9:
                said = ": its end"
            draw_snapshot(ax, records[at], scenario, config,
                          f"{method}, t = {round(records[at].time, 2):g} s{said}",
                          _trail(records, at), failed_by(moments, records[at].time))
    failures = ", ".join(f"A{f.robot} fails at {f.time:g} s" for f in scenario.failures)
    figure.suptitle(f"The methods on one map: seed {scenario.seed}, "
                    f"{counted(len(scenario.starts), 'robot')}"
                    + (f", {failures}" if failures else ""), fontsize=11)
    add_legend(figure, len(scenario.starts))
    figure.savefig(os.fspath(path), format=fmt, dpi=_DPI, bbox_inches="tight", pad_inches=0.08)


def save_coverage_plot(curves: Mapping[str, Sequence[tuple[float, float]]],
                       path: str | os.PathLike[str], goal: float | None = None,
                       title: str | None = None,
                       marks: Mapping[str, Sequence[float]] | None = None) -> None:
    """Save coverage (percent of the reachable free cells seen) against time for each label,
    with the goal as a dashed line, as a PNG or SVG, to compare methods or runs; ``marks``
    draws a vertical line at each time of each kind (``{"failure": [...], "reunion": [...]}``)
    and ``title`` heads it."""
    fmt = _suffix(path, (".png", ".svg"))
    figure = _figure(6.4, 3.8)
    ax = figure.add_subplot()
    for label, curve in curves.items():
        points = np.asarray(curve, dtype=float).reshape(-1, 2)
        ax.plot(points[:, 0], 100.0 * points[:, 1], linewidth=1.4, label=label)
    if goal is not None:
        ax.axhline(100.0 * goal, color="black", linestyle="--", linewidth=0.9,
                   label=f"goal {100.0 * goal:g}%")
    styles = {"failure": ("#d62728", ":"), "reunion": ("#2ca02c", "-.")}
    for kind, stamps in (marks or {}).items():
        colour, style = styles.get(kind, ("0.4", ":"))
        for k, time in enumerate(stamps):
            ax.axvline(time, color=colour, linestyle=style, linewidth=1.0,
                       label=kind if k == 0 else None, gid=f"mark-{kind}")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("coverage (%)")
    ax.set_ylim(0.0, 102.0)
    ax.set_xlim(left=0.0)
    ax.grid(True, linewidth=0.5, alpha=0.6)
    if title:
        ax.set_title(title, fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower right", fontsize=8)
    figure.savefig(os.fspath(path), format=fmt, dpi=_DPI, bbox_inches="tight", pad_inches=0.08)


def save_animation(records: Sequence[StepRecord], scenario: MissionScenario, config: TeamConfig,
                   path: str | os.PathLike[str], seconds_per_frame: float = 1.0,
                   fps: int = 10, title: str | None = None, progress: bool = False) -> None:
    """Save a GIF, 840 px wide, to watch a whole mission: a frame for the first record of every
    ``seconds_per_frame`` of mission time (and the last record), ``fps`` frames a second. Each
    frame's title names the moment since the frame before (if any) and ``title`` heads it;
    ``progress`` shows a bar of the frames written on standard error (when it is a
    terminal)."""
    _suffix(path, (".gif",))
    if not records:
        raise PlotError("save_animation: no records to draw")
    if not seconds_per_frame > 0 or fps < 1:
        raise PlotError(f"save_animation: seconds_per_frame must be positive and fps at least "
                        f"1, not {seconds_per_frame}, {fps}")
    _matplotlib()
    from matplotlib.animation import FuncAnimation, PillowWriter

    buckets = [int(np.floor(r.time / seconds_per_frame + 1e-9)) for r in records]
    frames = [k for k in range(len(records)) if k == 0 or buckets[k] != buckets[k - 1]]
    if frames[-1] != len(records) - 1:
        frames.append(len(records) - 1)
    moments = mission_moments(records)
    labels: dict[int, str] = {}
    for moment in moments:  # a frame names the latest moment since the frame before it
        frame = next(f for f in frames if f >= moment.index)
        if moment.kind not in ("start", "end") or frame not in labels:
            labels[frame] = moment.label
    # a fixed layout: a layout engine would draw every frame twice (once to lay it out)
    figure = _figure(*_GIF_INCHES, layout=None)
    figure.subplots_adjust(left=0.08, right=0.97, bottom=0.21, top=0.93)
    ax = figure.add_subplot()
    if title:
        figure.suptitle(title, fontsize=10)
    add_legend(figure, len(records[0].poses), columns=4, fontsize=9)
    bar = _frames_bar(len(frames), os.fspath(path)) if progress else None

    def draw(at: int) -> list[Any]:
        ax.clear()
        heading = f"t = {round(records[at].time, 2):g} s" + (
            f": {labels[at]}" if at in labels else "")
        draw_snapshot(ax, records[at], scenario, config, heading, _trail(records, at),
                      failed_by(moments, records[at].time))
        if bar is not None:
            bar.update()
        return []

    animation = FuncAnimation(figure, draw, frames=frames, init_func=lambda: [], blit=False,
                              repeat=False, cache_frame_data=False)
    try:
        animation.save(os.fspath(path), writer=PillowWriter(fps=fps), dpi=_GIF_DPI)
    finally:
        if bar is not None:
            bar.close()


def _frames_bar(total: int, name: str) -> Any:
    """A bar of the frames written, on standard error when it is a terminal (a line saying what
    is written, otherwise)."""
    from tqdm import tqdm

    terminal = bool(getattr(sys.stderr, "isatty", None) and sys.stderr.isatty())
    if not terminal:  # a log gets one line
        sys.stderr.write(f"writing {name}: {total} frames\n")
    return tqdm(total=total, unit="frame", desc=f"writing {Path(name).name}", leave=False,
                dynamic_ncols=True, disable=not terminal)
