"""What a sweep shows: the comparison figure, the coverage curves and ``summary.md``.

For each group of missions (team size x communication range) and failure scenario:
the median mission time per method with its quartiles, the missions complete, the median as a
multiple of the ideal method's and of the physical bound (free area / (2 x lidar range x top
speed x robots)), and the paper's two claims tested on the paired maps: the epistemic method
*beats* the connected one (a lower median and a one-sided Wilcoxon signed-rank test, scipy.stats,
at 5 %), and it is *close to ideal* (its median within 1.1 x the ideal one). An incomplete
mission counts with the time limit as its time (a lower bound on its true time).

The maps to look at follow: those where the epistemic method is slower than the connected one,
each with the ``epiplan simulate`` command that runs its epistemic mission again with pictures.
Where the coverage curves are at hand, "where the time goes" splits each method's missions
into the time to reach the coverage goal and the time after it (the team finishing its tasks
and meeting), so a gap to the ideal method shows whether exploring or gathering costs it.

>>> rows = [{"map": k, "method": m, "failures": 0, "robots": 2, "comm_range": 10.0,
...          "mission_time": t, "complete": True, "bound": 50.0}
...         for k in range(3) for m, t in (("epistemic", 100 + k), ("ideal", 95 + k))]
>>> print(summary_markdown(rows).splitlines()[6])
| epistemic | 3 | 3/3 | 101 | 100.5 - 101.5 | 1.05 | 2.02 |
"""

from __future__ import annotations

import math
import os
import statistics
from collections import defaultdict
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from epiplan.errors import counted
from epiplan.missions.grid import Mission, row_key

__all__ = ["Claim", "claims", "coverage_split", "save_comparison", "save_coverage_curves",
           "summary_markdown", "write_report"]

SIGNIFICANCE = 0.05  # the paired test's level
CLOSE_TO_IDEAL = 1.1  # "close": the median within this multiple of the ideal median


class Claim:
    """One of the paper's claims in one scenario: what was compared and whether it holds."""

    def __init__(self, text: str, holds: bool | None, evidence: str) -> None:
        self.text = text
        self.holds = holds
        self.evidence = evidence

    def line(self) -> str:
        """The claim as a line of ``summary.md``."""
        verdict = {True: "holds", False: "does not hold", None: "cannot be tested"}[self.holds]
        return f"- {self.text}: **{verdict}** ({self.evidence})"


def _groups(rows: Sequence[Mapping[str, Any]]) -> dict[tuple[int, float, int], list]:
    grouped: dict[tuple[int, float, int], list] = defaultdict(list)
    for row in rows:
        grouped[(int(row["robots"]), float(row["comm_range"]), int(row["failures"]))].append(row)
    return dict(sorted(grouped.items()))


def _times(rows: Sequence[Mapping[str, Any]], method: str) -> dict[int, float]:
    return {int(r["map"]): float(r["mission_time"]) for r in rows if r["method"] == method}


def claims(rows: Sequence[Mapping[str, Any]]) -> list[Claim]:
    """The two claims for one scenario's rows (both methods on the same maps)."""
    from scipy.stats import wilcoxon

    epistemic, connected, ideal = (_times(rows, m) for m in ("epistemic", "connected", "ideal"))
    found = []
    paired = sorted(set(epistemic) & set(connected))
    if paired:
        mine = np.array([epistemic[k] for k in paired])
        theirs = np.array([connected[k] for k in paired])
        lower = float(np.median(mine)) < float(np.median(theirs))
        if np.any(mine != theirs):
            p_value = float(wilcoxon(mine, theirs, alternative="less").pvalue)
        else:
            p_value = 1.0
        found.append(Claim(
            "epistemic beats connected", lower and p_value < SIGNIFICANCE,
            f"medians {np.median(mine):g} s and {np.median(theirs):g} s on {len(paired)} paired "
            f"maps, one-sided Wilcoxon p = {p_value:.3g}"))
    else:
        found.append(Claim("epistemic beats connected", None, "no paired missions"))
    if epistemic and ideal:
        ratio = statistics.median(epistemic.values()) / statistics.median(ideal.values())
        found.append(Claim(
            f"epistemic close to ideal (median within {CLOSE_TO_IDEAL:g}x)",
            ratio <= CLOSE_TO_IDEAL,
            f"medians {statistics.median(epistemic.values()):g} s and "
            f"{statistics.median(ideal.values()):g} s, ratio {ratio:.2f}"))
    else:
        found.append(Claim("epistemic close to ideal", None, "no missions of both methods"))
    return found


def coverage_split(curve: Sequence[Sequence[float]], mission_time: float,
                   goal: float) -> tuple[float, float]:
    """A mission's (time to reach coverage ``goal``, time after it) from its coverage curve of
    ``(time, coverage)`` points; a mission that never reaches the goal spent all its time
    exploring.

    >>> coverage_split([(0.0, 0.1), (10.0, 0.5), (20.0, 0.995), (30.0, 1.0)], 32.5, 0.99)
    (20.0, 12.5)
    """
    reached = next((t for t, covered in curve if covered >= goal), mission_time)
    return float(reached), float(mission_time - reached)


def _split_lines(group: Sequence[Mapping[str, Any]], curves: Mapping[tuple, Sequence],
                 goal: float, methods: Sequence[str]) -> list[str]:
    """The "where the time goes" table of one scenario (module docstring)."""
    lines = ["| method | to coverage goal s (median) | after it s (median) |",
             "| --- | --- | --- |"]
    for method in methods:
        splits = [coverage_split(curve, float(r["mission_time"]), goal) for r in group
                  if r["method"] == method and (curve := curves.get(row_key(r))) is not None]
        if splits:
            lines.append(f"| {method} | {statistics.median(s[0] for s in splits):g} | "
                         f"{statistics.median(s[1] for s in splits):g} |")
    return lines if len(lines) > 2 else []


def _losses(group: Sequence[Mapping[str, Any]]) -> list[str]:
    """The maps of one scenario where epistemic is slower than connected (module docstring)."""
    epistemic = {int(r["map"]): r for r in group if r["method"] == "epistemic"}
    connected, ideal = _times(group, "connected"), _times(group, "ideal")
    lost = sorted(k for k, r in epistemic.items()
                  if k in connected and float(r["mission_time"]) > connected[k])
    if not lost:
        return []
    lines = ["Maps where epistemic is slower than connected:", "",
             "| map | epistemic s | connected s | ideal s | run it again |",
             "| --- | --- | --- | --- | --- |"]
    for k in lost:
        row = epistemic[k]
        command = Mission(k, int(row["seed"]), "epistemic", int(row["failures"]),
                          int(row["robots"]), float(row["comm_range"])).simulate_command()
        lines.append(f"| {k} | {float(row['mission_time']):g} | {connected[k]:g} | "
                     f"{ideal.get(k, float('nan')):g} | `{command}` |")
    return [*lines, ""]


def summary_markdown(rows: Sequence[Mapping[str, Any]], title: str = "Sweep summary",
                     curves: Mapping[tuple, Sequence] | None = None,
                     goal: float | None = None) -> str:
    """``summary.md``: a table per scenario and the claims tested on it, and with ``curves``
    (keyed as in ``coverage.jsonl``) and ``goal`` where the time goes (module docstring)."""
    lines = [f"# {title}", ""]
    for (robots, comm_range, failures), group in _groups(rows).items():
        heading = f"{counted(robots, 'robot')}, {comm_range:g} m range, " + counted(failures,
                                                                                    "failure")
        lines += [f"## {heading}", "",
                  "| method | missions | complete | median s | quartiles s | x ideal | x bound |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        ideal = _times(group, "ideal")
        ideal_median = statistics.median(ideal.values()) if ideal else None
        methods = sorted({r["method"] for r in group},
                         key=lambda m: ("epistemic", "connected", "ideal").index(m))
        for method in methods:
            mine = [r for r in group if r["method"] == method]
            times = np.array([float(r["mission_time"]) for r in mine])
            q1, median, q3 = np.percentile(times, [25, 50, 75])
            bound = statistics.median(float(r["mission_time"]) / float(r["bound"]) for r in mine)
            to_ideal = f"{median / ideal_median:.2f}" if ideal_median else "-"
            lines.append(f"| {method} | {len(mine)} | {sum(bool(r['complete']) for r in mine)}/"
                         f"{len(mine)} | {median:g} | {q1:g} - {q3:g} | {to_ideal} | "
                         f"{bound:.2f} |")
        lines.append("")
        lines += _rendezvous_table(group, methods)
        lines += [claim.line() for claim in claims(group)]
        lines.append("")
        lines += _losses(group)
        if curves and goal is not None and (split := _split_lines(group, curves, goal, methods)):
            lines += ["Where the time goes:", "", *split, ""]
    return "\n".join(lines)


def _rendezvous_table(group: Sequence[Mapping[str, Any]], methods: Sequence[str]) -> list[str]:
    """What happened to the rendezvous, per method (``epiplan.missions.measures``): counts
    summed over the missions, attendance pooled, lag and time apart as medians."""
    if any(row.get("meetings") is None for row in group):
        return []  # a sweep written before these were measured
    lines = ["| method | meetings | attended | advances | unfailed advances | separations | "
             "late reunions | lag p90 m | time apart |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for method in methods:
        mine = [r for r in group if r["method"] == method]
        total = {name: sum(int(r[name]) for r in mine) for name in (
            "meetings", "meetings_attended", "advances", "advances_unfailed", "separations",
            "reunions_late")}
        lags = [float(r["lag_p90"]) for r in mine
                if r["lag_p90"] is not None and not math.isnan(float(r["lag_p90"]))]
        lag = f"{statistics.median(lags):.2f}" if lags else "-"
        apart = statistics.median(float(r["time_apart"]) for r in mine)
        met, came = total["meetings"], total["meetings_attended"]
        attended = f"{came} ({came / met:.0%})" if met else "0"
        lines.append(f"| {method} | {total['meetings']} | {attended} | {total['advances']} | "
                     f"{total['advances_unfailed']} | {total['separations']} | "
                     f"{total['reunions_late']} | {lag} | {apart:.0%} |")
    return [*lines, ""]


def _figure(width: float, height: float) -> Any:
    from epiplan.extras import require

    require("matplotlib", "render", "epiplan.missions.report")
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def save_comparison(rows: Sequence[Mapping[str, Any]], path: str | os.PathLike[str]) -> None:
    """Box plots of mission time per method, one panel per failure scenario, like the paper's
    "Comparison between methods given 0, 1, and 2 failures" (one row of panels per team size
    and communication range)."""
    groups = _groups(rows)
    settings = sorted({(r, c) for r, c, _ in groups})
    scenarios = sorted({f for _, _, f in groups})
    figure = _figure(3.2 * len(scenarios), 3.0 * len(settings))
    axes = np.asarray(figure.subplots(len(settings), len(scenarios), squeeze=False))
    for i, (robots, comm_range) in enumerate(settings):
        for j, failures in enumerate(scenarios):
            ax = axes[i, j]
            group = groups.get((robots, comm_range, failures), [])
            methods = [m for m in ("epistemic", "connected", "ideal")
                       if any(r["method"] == m for r in group)]
            data = [[float(r["mission_time"]) for r in group if r["method"] == m]
                    for m in methods]
            if data:
                ax.boxplot(data, tick_labels=methods, widths=0.6)
            team = f", {counted(robots, 'robot')}, {comm_range:g} m" if len(settings) > 1 else ""
            ax.set_title(counted(failures, "failure") + team, fontsize=9)
            ax.set_ylabel("mission time (s)" if j == 0 else "")
            ax.grid(True, axis="y", linewidth=0.5, alpha=0.6)
            ax.tick_params(labelsize=8)
    maps = len({int(r["map"]) for r in rows})
    figure.suptitle(f"Mission time by method: {counted(maps, 'map')} "
                    f"(box: quartiles, line: median)", fontsize=10)
    figure.savefig(os.fspath(path), dpi=110)


def save_coverage_curves(curves: Mapping[tuple, Sequence[Sequence[float]]],
                         path: str | os.PathLike[str], goal: float | None = None) -> None:
    """The median coverage over time of each method (its missions' curves, each held at its
    last value after it ended), one panel per failure scenario."""
    scenarios = sorted({key[2] for key in curves})
    figure = _figure(3.4 * len(scenarios), 3.0)
    axes = np.asarray(figure.subplots(1, len(scenarios), squeeze=False))[0]
    for ax, failures in zip(axes, scenarios, strict=True):
        for method in ("epistemic", "connected", "ideal"):
            mine = [np.asarray(c, dtype=float).reshape(-1, 2) for key, c in curves.items()
                    if key[1] == method and key[2] == failures and len(c)]
            if not mine:
                continue
            end = max(c[-1, 0] for c in mine)
            grid = np.arange(0.0, end + 1.0, 1.0)
            held = np.array([np.interp(grid, c[:, 0], c[:, 1], right=c[-1, 1]) for c in mine])
            ax.plot(grid, 100.0 * np.median(held, axis=0), label=method, linewidth=1.3)
        if goal is not None:
            ax.axhline(100.0 * goal, color="black", linestyle="--", linewidth=0.8)
        ax.set_title(counted(failures, "failure"), fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("median coverage (%)")
        ax.set_ylim(0.0, 102.0)
        ax.grid(True, linewidth=0.5, alpha=0.6)
        ax.legend(fontsize=7, loc="lower right")
    maps = len({key[0] for key in curves})
    figure.suptitle(f"Median coverage over time: {counted(maps, 'map')}", fontsize=10)
    figure.savefig(os.fspath(path), dpi=110)


def write_report(out: str | os.PathLike[str], rows: Sequence[Mapping[str, Any]],
                 goal: float | None = None, figures: bool = True,
                 on_file: Callable[[Path], None] | None = None) -> list[Path]:
    """Write ``summary.md`` and (with ``figures``) ``comparison.png`` and ``coverage.png`` into
    ``out`` from the rows of ``results.csv`` and the curves of ``coverage.jsonl``; the files
    written. ``on_file`` hears of each file before it is made (for progress messages)."""
    folder = Path(out)
    written = []
    from epiplan.missions.runner import read_curves

    def starting(path: Path) -> Path:
        if on_file is not None:
            on_file(path)
        return path

    curves = read_curves(folder / "coverage.jsonl")
    summary = starting(folder / "summary.md")
    summary.write_text(summary_markdown(rows, curves=curves, goal=goal) + "\n",
                       encoding="utf-8")
    written.append(summary)
    if not figures:
        return written
    save_comparison(rows, starting(folder / "comparison.png"))
    written.append(folder / "comparison.png")
    if curves:
        save_coverage_curves(curves, starting(folder / "coverage.png"), goal)
        written.append(folder / "coverage.png")
    return written
