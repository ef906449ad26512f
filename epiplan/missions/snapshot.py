"""One snapshot of a mission on a matplotlib axes, and the legend that explains it.

A snapshot shows what the paper's "Snapshots of example simulations" show, so that a reader sees
at a glance what the team knows and plans: the map the team has built (unknown light grey, free
white, occupied dark), the true obstacles as thin outlines where the map is known, the path
each robot has driven, the robots (a failed robot ringed in red), the particles, the line
between the anchor particles (green while the team is connected, red otherwise), the frontier
cells and the tasks (unseen faint grey, known blue, done green).

Particles show the paper's central distinction: robot j's own particle p_jj (empathy: where
j believes its teammates believe it is) is a filled diamond in j's colour; a teammate i's belief
of it, p_ij, is a hollow circle around it (the same place while the consensus holds). The
fastest behaviour's marks are the largest; slower behaviours' are smaller.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from epiplan.config import TeamConfig
from epiplan.extras import require
from epiplan.geometry.frontiers import frontier_mask
from epiplan.geometry.grid import CellState, cell_centers
from epiplan.missions.records import StepRecord
from epiplan.sim.scenarios import MissionScenario

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["CONNECTED_COLOUR", "DISCONNECTED_COLOUR", "FAILED_COLOUR", "add_legend",
           "draw_snapshot", "legend_handles", "map_image", "robot_colours"]

CONNECTED_COLOUR = "#2ca02c"
"""tab:green: the anchor line while the team is connected."""

DISCONNECTED_COLOUR = "#d62728"
"""tab:red: the anchor line while it is not."""

FAILED_COLOUR = "#e00000"
"""The ring around a robot that has failed."""

_MAP_COLOURS = {CellState.UNKNOWN: (0.86, 0.86, 0.86), CellState.FREE: (1.0, 1.0, 1.0),
                CellState.OCCUPIED: (0.22, 0.22, 0.22)}
_FRONTIER_COLOUR = "#ff8c00"
_TASK_COLOURS = {"known": "#1f5fd6", "done": CONNECTED_COLOUR, "unseen": "#9a9a9a"}


def _matplotlib() -> Any:
    """matplotlib, or the error naming the extra that installs it."""
    return require("matplotlib", "render", "epiplan.missions.plots")


def robot_colours(count: int) -> list[tuple[float, ...]]:
    """One tab10 colour per robot (repeating after ten)."""
    tab10 = _matplotlib().colormaps["tab10"]
    return [tab10(i % 10) for i in range(count)]


def map_image(team_map: np.ndarray) -> np.ndarray:
    """The RGB image of a grid of ``CellState`` codes (rows are y, row 0 at the bottom)."""
    states = np.asarray(team_map)
    image = np.empty((*states.shape, 3))
    image[...] = _MAP_COLOURS[CellState.UNKNOWN]
    for state, colour in _MAP_COLOURS.items():
        image[states == state] = colour
    return image


def draw_snapshot(ax: Axes, record: StepRecord, scenario: MissionScenario, config: TeamConfig,
                  title: str | None = None, trail: np.ndarray | None = None,
                  failed: Collection[int] = ()) -> None:
    """Draw one step of a mission on ``ax`` (module docstring). ``trail`` ``(K, N, 2)``: the
    robots' positions before this step, drawn as their paths; ``failed``: the robots (from 1)
    that have failed by now, ringed in red; ``title``: the panel's title (the time without)."""
    _matplotlib()
    from matplotlib.patches import Circle, Polygon

    world, resolution = scenario.world, config.map_resolution
    team_map = np.asarray(record.team_map)
    rows, cols = team_map.shape
    extent = (0.0, cols * resolution, 0.0, rows * resolution)
    ax.imshow(map_image(team_map), origin="lower", interpolation="nearest", zorder=0,
              extent=extent)
    for polygon in world.polygons:
        ax.add_patch(Polygon(np.asarray(polygon), closed=True, fill=False, edgecolor="black",
                             linewidth=0.7, zorder=1))
    for x, y, r in np.asarray(world.circles).reshape(-1, 3):
        ax.add_patch(Circle((x, y), r, fill=False, edgecolor="black", linewidth=0.7, zorder=1))
    unknown = np.zeros((rows, cols, 4))  # hides the true outlines where the map is unknown
    unknown[team_map == CellState.UNKNOWN] = (*_MAP_COLOURS[CellState.UNKNOWN], 1.0)
    ax.imshow(unknown, origin="lower", interpolation="nearest", zorder=1.5, extent=extent)

    frontier = cell_centers(frontier_mask(team_map), resolution)
    if len(frontier):
        ax.scatter(frontier[:, 0], frontier[:, 1], s=2.0, color=_FRONTIER_COLOUR, linewidths=0,
                   zorder=3)
    _draw_tasks(ax, record, scenario)
    poses = np.asarray(record.poses, dtype=float).reshape(-1, 3)
    colours = robot_colours(len(poses))
    if trail is not None and len(trail):
        path = np.concatenate([np.asarray(trail, dtype=float).reshape(-1, len(poses), 2),
                               poses[None, :, :2]])
        for i, colour in enumerate(colours):
            ax.plot(path[:, i, 0], path[:, i, 1], color=colour, linewidth=1.0, alpha=0.75,
                    zorder=3.5, gid=f"trail-A{i + 1}")
    _draw_particles(ax, record, colours)
    for i, (x, y, _) in enumerate(poses):
        broken = i + 1 in failed
        ax.plot(x, y, linestyle="none", marker="o", markersize=10, color=colours[i],
                markeredgecolor=FAILED_COLOUR if broken else "black",
                markeredgewidth=2.2 if broken else 0.8, zorder=6, gid=f"robot-A{i + 1}")
        ax.annotate(f"A{i + 1}", (x, y), xytext=(6, 5), textcoords="offset points", fontsize=8,
                    color=colours[i], fontweight="bold", zorder=7)
    ax.set_xlim(0.0, world.width)
    ax.set_ylim(0.0, world.height)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)
    ax.set_xlabel("x (m)", fontsize=7)
    ax.set_ylabel("y (m)", fontsize=7)
    ax.set_title(f"t = {round(record.time, 2):g} s" if title is None else title, fontsize=9)


def _draw_tasks(ax: Axes, record: StepRecord, scenario: MissionScenario) -> None:
    tasks = np.asarray(scenario.tasks, dtype=float).reshape(-1, 2)
    kinds = ["done" if i in record.tasks_done else "known" if i in record.tasks_known
             else "unseen" for i in range(len(tasks))]
    for kind, alpha in (("unseen", 0.45), ("known", 1.0), ("done", 1.0)):
        chosen = [i for i, k in enumerate(kinds) if k == kind]
        if chosen:
            ax.plot(tasks[chosen, 0], tasks[chosen, 1], linestyle="none", marker="*",
                    markersize=10, color=_TASK_COLOURS[kind], markeredgecolor="black",
                    markeredgewidth=0.4, alpha=alpha, zorder=4)


def _draw_particles(ax: Axes, record: StepRecord, colours: Sequence[Any]) -> None:
    """Each robot's own particles p_jj (diamonds) and a teammate's beliefs of them p_ij
    (hollow circles); the anchor line between the anchor particles."""
    copies = [np.asarray(copy, dtype=float) for copy in record.particles]
    if not copies:
        return
    robots, behaviours = copies[0].shape[:2]
    for j in range(min(robots, len(colours))):
        own = copies[j][j] if j < len(copies) else None
        believer = 1 if j == 0 else 0
        belief = copies[believer][j] if believer < len(copies) and robots > 1 else None
        for b in range(behaviours):
            size = max(3.0, 8.0 - 2.0 * b)
            if belief is not None:
                ax.plot(*belief[b], linestyle="none", marker="o", markersize=size + 3.5,
                        markerfacecolor="none", markeredgecolor=colours[j],
                        markeredgewidth=1.0, zorder=5, gid=f"belief-A{j + 1}")
            if own is not None:
                ax.plot(*own[b], linestyle="none", marker="D", markersize=size * 0.75,
                        color=colours[j], markeredgecolor="black", markeredgewidth=0.4,
                        zorder=5.5, gid=f"empathy-A{j + 1}")
    anchor = record.anchors[0] if record.anchors else None
    if anchor is not None and 1 <= anchor <= behaviours:
        ends = copies[0][:, anchor - 1]
        colour = CONNECTED_COLOUR if record.connected else DISCONNECTED_COLOUR
        ax.plot(ends[:, 0], ends[:, 1], color=colour, linewidth=1.4, zorder=4.5,
                gid="anchor-line")


def legend_handles(robots: int) -> list[Any]:
    """The legend of a snapshot: the cells, the outlines, the robots, their paths, the two
    kinds of particles, the anchor line, the frontier and the tasks."""
    _matplotlib()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    def marker(label: str, **style: Any) -> Line2D:
        return Line2D([], [], linestyle="none", label=label, **style)

    handles: list[Any] = [
        Patch(facecolor=_MAP_COLOURS[CellState.UNKNOWN], label="not yet seen"),
        Patch(facecolor=_MAP_COLOURS[CellState.FREE], edgecolor="0.5", linewidth=0.5,
              label="seen free"),
        Patch(facecolor=_MAP_COLOURS[CellState.OCCUPIED], label="seen occupied"),
        Line2D([], [], color="black", linewidth=0.7, label="true obstacle (where seen)"),
    ]
    for i, colour in enumerate(robot_colours(robots)):
        handles.append(marker(f"A{i + 1} and its path", marker="o", markersize=8,
                              color=colour, markeredgecolor="black", markeredgewidth=0.6))
    handles += [
        marker("failed robot", marker="o", markersize=8, color="0.8",
               markeredgecolor=FAILED_COLOUR, markeredgewidth=2.0),
        marker("own particle p_jj (empathy)", marker="D", markersize=5, color="0.3",
               markeredgecolor="black", markeredgewidth=0.4),
        marker("teammate's belief p_ij", marker="o", markersize=9, markerfacecolor="none",
               markeredgecolor="0.3"),
        marker("slower behaviours: smaller", marker="D", markersize=3, color="0.3"),
        Line2D([], [], color=CONNECTED_COLOUR, linewidth=1.4, label="anchors, team connected"),
        Line2D([], [], color=DISCONNECTED_COLOUR, linewidth=1.4, label="anchors, team apart"),
        marker("frontier", marker="s", markersize=3, color=_FRONTIER_COLOUR),
        marker("task unseen", marker="*", markersize=9, color=_TASK_COLOURS["unseen"]),
        marker("task known", marker="*", markersize=9, color=_TASK_COLOURS["known"]),
        marker("task done", marker="*", markersize=9, color=_TASK_COLOURS["done"]),
    ]
    return handles


def add_legend(figure: Figure, robots: int, columns: int = 6, fontsize: float = 8) -> None:
    """The snapshot legend under the figure's panels."""
    figure.legend(handles=legend_handles(robots), loc="outside lower center", ncols=columns,
                  fontsize=fontsize, frameon=False, handlelength=1.6, columnspacing=1.2)
