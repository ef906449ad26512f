"""Pictures of a mission: snapshots of the team's state, coverage curves and animations.

Every picture is drawn from :class:`~epiplan.missions.mission.StepRecord` values (collect them with
``run_mission(..., on_step=records.append)``) and the mission's scenario. A snapshot shows what
the paper's "Snapshots of example simulations" show: the map the team has built (unknown light
grey, free white, occupied dark), the true obstacles as thin outlines, the robots, every robot's
particles in its colour (behaviour 1 filled, slower behaviours hollow and smaller), the line
between the anchor particles (green while the team is connected, red otherwise), the frontier
cells and the tasks (unseen faint grey, known blue, done green).

The figures are plain :class:`matplotlib.figure.Figure` objects rendered by Agg, never pyplot
windows: saving a picture neither needs a display nor changes the backend a user has chosen.
matplotlib comes with the ``render`` extra (part of ``planner``).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from epiplan.config import TeamConfig
from epiplan.errors import EpiplanError
from epiplan.extras import require
from epiplan.geometry.frontiers import frontier_mask
from epiplan.geometry.grid import CellState, cell_centers
from epiplan.missions.mission import StepRecord
from epiplan.sim.scenarios import MissionScenario

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["PlotError", "draw_snapshot", "save_animation", "save_coverage_plot",
           "save_snapshots"]

CONNECTED_COLOUR = "#2ca02c"  # tab:green: the anchor line while the team is connected
DISCONNECTED_COLOUR = "#d62728"  # tab:red: the anchor line while it is not
_MAP_COLOURS = {CellState.UNKNOWN: (0.86, 0.86, 0.86), CellState.FREE: (1.0, 1.0, 1.0),
                CellState.OCCUPIED: (0.22, 0.22, 0.22)}
_FRONTIER_COLOUR = "#ff8c00"
_TASK_COLOURS = {"known": "#1f5fd6", "done": CONNECTED_COLOUR, "unseen": "#9a9a9a"}
_DPI = 110
_PANEL_INCHES = 3.8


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


def _robot_colours(count: int) -> list[tuple[float, ...]]:
    """One tab10 colour per robot (repeating after ten)."""
    tab10 = _matplotlib().colormaps["tab10"]
    return [tab10(i % 10) for i in range(count)]


def _map_image(team_map: np.ndarray) -> np.ndarray:
    """The RGB image of a grid of ``CellState`` codes (rows are y, row 0 at the bottom)."""
    states = np.asarray(team_map)
    image = np.empty((*states.shape, 3))
    image[...] = _MAP_COLOURS[CellState.UNKNOWN]
    for state, colour in _MAP_COLOURS.items():
        image[states == state] = colour
    return image


def draw_snapshot(ax: Axes, record: StepRecord, scenario: MissionScenario, config: TeamConfig,
                  title: str | None = None) -> None:
    """Draw one step of a mission on ``ax`` (map, obstacles, robots, particles, anchor line,
    frontier, tasks), so a reader sees what the team knows and plans at that moment."""
    _matplotlib()
    from matplotlib.patches import Circle, Polygon

    world = scenario.world
    resolution = config.map_resolution
    team_map = np.asarray(record.team_map)
    rows, cols = team_map.shape
    ax.imshow(_map_image(team_map), origin="lower", interpolation="nearest", zorder=0,
              extent=(0.0, cols * resolution, 0.0, rows * resolution))
    for polygon in world.polygons:
        ax.add_patch(Polygon(np.asarray(polygon), closed=True, fill=False, edgecolor="black",
                             linewidth=0.7, zorder=2))
    for x, y, r in np.asarray(world.circles).reshape(-1, 3):
        ax.add_patch(Circle((x, y), r, fill=False, edgecolor="black", linewidth=0.7, zorder=2))

    frontier = cell_centers(frontier_mask(team_map), resolution)
    if len(frontier):
        ax.scatter(frontier[:, 0], frontier[:, 1], s=1.5, color=_FRONTIER_COLOUR, linewidths=0,
                   zorder=3)

    tasks = np.asarray(scenario.tasks, dtype=float).reshape(-1, 2)
    kinds = ["done" if i in record.tasks_done else "known" if i in record.tasks_known
             else "unseen" for i in range(len(tasks))]
    for kind, alpha in (("unseen", 0.45), ("known", 1.0), ("done", 1.0)):
        chosen = [i for i, k in enumerate(kinds) if k == kind]
        if chosen:
            ax.plot(tasks[chosen, 0], tasks[chosen, 1], linestyle="none", marker="*",
                    markersize=9, color=_TASK_COLOURS[kind], markeredgecolor="black",
                    markeredgewidth=0.4, alpha=alpha, zorder=4)

    poses = np.asarray(record.poses, dtype=float).reshape(-1, 3)
    colours = _robot_colours(len(poses))
    particles = np.asarray(record.particles[0], dtype=float) if record.particles else None
    if particles is not None:
        for j in range(min(len(particles), len(colours))):
            for b in range(particles.shape[1]):
                filled = b == 0
                ax.plot(particles[j, b, 0], particles[j, b, 1], linestyle="none", marker="o",
                        markersize=4.5 if filled else max(2.5, 7.5 - 1.5 * b),
                        markerfacecolor=colours[j] if filled else "none",
                        markeredgecolor=colours[j], markeredgewidth=0.9, zorder=5)
    anchor = record.anchors[0] if record.anchors else None
    connected_colour = CONNECTED_COLOUR if record.connected else DISCONNECTED_COLOUR
    if particles is not None and anchor is not None and 1 <= anchor <= particles.shape[1]:
        ends = particles[:, anchor - 1]
        ax.plot(ends[:, 0], ends[:, 1], color=connected_colour, linewidth=1.3, zorder=4.5,
                gid="anchor-line")

    for i, (x, y, _) in enumerate(poses):
        ax.add_patch(Circle((x, y), config.robot_radius, facecolor=colours[i],
                            edgecolor="black", linewidth=0.6, zorder=6))
        ax.annotate(f"A{i + 1}", (x, y), xytext=(4, 4), textcoords="offset points",
                    fontsize=7, color=colours[i], fontweight="bold", zorder=7)

    ax.set_xlim(0.0, world.width)
    ax.set_ylim(0.0, world.height)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)
    ax.set_xlabel("x (m)", fontsize=7)
    ax.set_ylabel("y (m)", fontsize=7)
    ax.set_title(f"t = {round(record.time, 2):g} s" if title is None else title, fontsize=9)

    _legend(ax, colours[:len(poses)])


def _legend(ax: Axes, colours: Sequence[Any]) -> None:
    """The snapshot's legend, below the axes so that it hides nothing of the map."""
    from matplotlib.lines import Line2D

    def marker(label: str, **style: Any) -> Line2D:
        return Line2D([], [], linestyle="none", label=label, **style)

    handles = [marker(f"A{i + 1}", marker="o", markersize=5, color=colour,
                      markeredgecolor="black", markeredgewidth=0.5)
               for i, colour in enumerate(colours)]
    handles += [
        marker("particle, behaviour 1", marker="o", markersize=4.5, color="0.3"),
        marker("slower behaviours", marker="o", markersize=5, markerfacecolor="none",
               markeredgecolor="0.3"),
        Line2D([], [], color=CONNECTED_COLOUR, linewidth=1.3, label="anchors, connected"),
        Line2D([], [], color=DISCONNECTED_COLOUR, linewidth=1.3, label="anchors, apart"),
        marker("frontier", marker="s", markersize=3, color=_FRONTIER_COLOUR),
        marker("task: known", marker="*", markersize=7, color=_TASK_COLOURS["known"]),
        marker("task: done", marker="*", markersize=7, color=_TASK_COLOURS["done"]),
        marker("task: unseen", marker="*", markersize=7, color=_TASK_COLOURS["unseen"]),
    ]
    # below the axes, so that it hides nothing of the map
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=6,
              frameon=False, handlelength=1.2, borderpad=0.2, labelspacing=0.25, ncol=3,
              columnspacing=0.8)


def _evenly_spaced(count: int, panels: int) -> list[int]:
    """``panels`` indices spread evenly from the first record to the last (fewer if there are
    fewer records)."""
    return sorted(set(np.rint(np.linspace(0, count - 1, min(panels, count))).astype(int).tolist()))


def save_snapshots(records: Sequence[StepRecord], scenario: MissionScenario, config: TeamConfig,
                   path: str | os.PathLike[str], panels: int = 4,
                   times: Sequence[float] | None = None,
                   titles: Sequence[str] | None = None) -> None:
    """Save ``panels`` snapshots side by side, evenly spaced from the first record to the last
    (or the records nearest ``times``, titled ``titles``, to show a mission's events), as a
    PNG or SVG (by the suffix of ``path``), to show how a mission unfolded."""
    fmt = _suffix(path, (".png", ".svg"))
    if not records:
        raise PlotError("save_snapshots: no records to draw")
    if panels < 1:
        raise PlotError(f"save_snapshots: panels must be at least 1, not {panels}")
    if times is None:
        chosen = _evenly_spaced(len(records), panels)
    else:
        stamps = np.array([record.time for record in records])
        chosen = [int(np.argmin(np.abs(stamps - time))) for time in times]
    if titles is not None and len(titles) != len(chosen):
        raise PlotError(f"save_snapshots: {len(chosen)} panels but {len(titles)} titles")
    figure = _figure(_PANEL_INCHES * len(chosen), _PANEL_INCHES + 0.8)
    axes = figure.subplots(1, len(chosen), squeeze=False)[0]
    for index, (ax, at) in enumerate(zip(axes, chosen, strict=True)):
        draw_snapshot(ax, records[at], scenario, config,
                      None if titles is None else titles[index])
        if index and ax.get_legend() is not None:
            ax.get_legend().remove()  # one legend is enough: every panel uses the same marks
    figure.savefig(os.fspath(path), format=fmt, dpi=_DPI, bbox_inches="tight", pad_inches=0.08)


def save_coverage_plot(curves: Mapping[str, Sequence[tuple[float, float]]],
                       path: str | os.PathLike[str], goal: float | None = None) -> None:
    """Save coverage (percent of the reachable free cells seen) against time for each label,
    with the goal as a dashed line, as a PNG or SVG, to compare methods or runs."""
    fmt = _suffix(path, (".png", ".svg"))
    figure = _figure(6.0, 3.6)
    ax = figure.add_subplot()
    for label, curve in curves.items():
        points = np.asarray(curve, dtype=float).reshape(-1, 2)
        ax.plot(points[:, 0], 100.0 * points[:, 1], linewidth=1.4, label=label)
    if goal is not None:
        ax.axhline(100.0 * goal, color="black", linestyle="--", linewidth=0.9,
                   label=f"goal {100.0 * goal:g}%")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("coverage (%)")
    ax.set_ylim(0.0, 102.0)
    ax.set_xlim(left=0.0)
    ax.grid(True, linewidth=0.5, alpha=0.6)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower right", fontsize=8)
    figure.savefig(os.fspath(path), format=fmt, dpi=_DPI, bbox_inches="tight", pad_inches=0.08)


def save_animation(records: Sequence[StepRecord], scenario: MissionScenario, config: TeamConfig,
                   path: str | os.PathLike[str], every: int = 4, fps: int = 10) -> None:
    """Save a GIF with one snapshot for every ``every``-th record (and the last), ``fps``
    frames a second, to watch a whole mission."""
    _suffix(path, (".gif",))
    if not records:
        raise PlotError("save_animation: no records to draw")
    if every < 1 or fps < 1:
        raise PlotError(f"save_animation: every and fps must be at least 1, not {every}, {fps}")
    _matplotlib()
    from matplotlib.animation import FuncAnimation, PillowWriter

    frames = list(range(0, len(records), every))
    if frames[-1] != len(records) - 1:
        frames.append(len(records) - 1)
    # a fixed layout: a layout engine would draw every frame twice (once to lay it out)
    figure = _figure(5.0, 5.6, layout=None)
    figure.subplots_adjust(left=0.11, right=0.97, bottom=0.2, top=0.94)
    ax = figure.add_subplot()

    def draw(at: int) -> list[Any]:
        ax.clear()
        draw_snapshot(ax, records[at], scenario, config)
        return []

    animation = FuncAnimation(figure, draw, frames=frames, init_func=lambda: [], blit=False,
                              repeat=False, cache_frame_data=False)
    animation.save(os.fspath(path), writer=PillowWriter(fps=fps), dpi=80)
