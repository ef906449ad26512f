"""Running a sweep: each mission on a local worker process or a Dask cluster, every finished
mission appended to ``results.csv`` at once, so an interrupted sweep keeps what it finished and
``resume`` completes the rest.

An output folder holds one sweep: ``sweep.json`` (what was asked), ``results.csv`` (one row per
finished mission, in the order missions finished) and ``coverage.jsonl`` (each mission's
coverage curve). Results do not depend on where a mission ran: every row is a pure function of
its mission and the sweep's configuration, ``wall_seconds`` aside.
"""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from epiplan.errors import shortened
from epiplan.missions.grid import Mission, Sweep, SweepError, row_key
from epiplan.missions.measures import MEASURES

__all__ = ["COLUMNS", "SweepOutcome", "read_curves", "read_results", "run_mission_row",
           "run_sweep"]

#: The columns of ``results.csv``: the mission's key, its seed, and what it measured;
#: ``bound`` is the physical bound free area / (2 x lidar range x top speed x robots) of its map.
COLUMNS = ("map", "seed", "method", "failures", "robots", "comm_range", "mission_time",
           "complete", "coverage", "tasks_total", "tasks_done", "collisions",
           "consensus_violations", "rendezvous", "steps", "wall_seconds", "bound", *MEASURES)

_RESULTS, _CURVES, _SPEC = "results.csv", "coverage.jsonl", "sweep.json"
_FRACTIONS = ("lag_p90", "time_apart")


def run_mission_row(mission: Mission, sweep: Sweep) -> tuple[dict[str, Any], list[list[float]]]:
    """Run one mission of ``sweep``: its ``results.csv`` row and its coverage curve. A plain
    function of plain values, so that a worker process or a Dask worker can run it."""
    from epiplan.config import config_from_mapping
    from epiplan.missions.mission import run_mission
    from epiplan.sim.scenarios import mission_scenario
    from epiplan.sim.settings import map_settings_from
    from epiplan.sim.truth import reachable_cells

    config = config_from_mapping(sweep.config.to_dict(), "sweep", robots=mission.robots,
                                 communication_range=mission.comm_range)
    settings = map_settings_from(dict(sweep.map_settings), "sweep")
    scenario = mission_scenario(mission.seed, mission.robots, mission.failures,
                                config.behaviour_speeds, settings)
    result = run_mission(config, scenario, mission.method)
    area = float(reachable_cells(scenario, config).sum()) * config.map_resolution ** 2
    bound = area / (2 * config.lidar_range * config.max_speed * mission.robots)
    measured = result.to_dict()
    row = {**asdict(mission), **{c: measured[c] for c in COLUMNS if c in measured},
           "comm_range": mission.comm_range, "bound": round(bound, 3)}
    return row, [list(point) for point in result.coverage_curve]


class SweepOutcome:
    """What a call of :func:`run_sweep` did: the missions it ran now, those found done, and the
    total; ``interrupted`` when it stopped early (Ctrl-C or a lost worker)."""

    def __init__(self, total: int, earlier: int) -> None:
        self.total = total
        self.earlier = earlier
        self.ran = 0
        self.interrupted: str | None = None

    @property
    def finished(self) -> int:
        """Missions in ``results.csv`` now."""
        return self.earlier + self.ran


def read_results(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The rows of a ``results.csv``, with numbers and flags as numbers and flags; a damaged
    file (no header, a row with too many or too few fields, a last row cut short, a repeated
    mission, text that is not UTF-8) raises :class:`SweepError` saying what is wrong."""
    shown = os.fspath(path)
    if Path(path).exists() and not Path(path).is_file():
        raise SweepError(f"{shown}: cannot read it: not a regular file (a device, a folder or "
                         "a pipe)")
    try:
        with open(path, newline="", encoding="utf-8") as handle:
            text = handle.read()
    except (OSError, UnicodeDecodeError) as error:
        raise SweepError(f"{shown}: cannot read it ({shortened(str(error))})") from None
    if not text:
        raise SweepError(f"{shown}: empty, without even its header")
    reader = csv.DictReader(text.splitlines(keepends=True))
    header = tuple(reader.fieldnames or ())
    required = [c for c in COLUMNS if c not in MEASURES]
    if any(c not in header for c in required) or any(c not in COLUMNS for c in header):
        raise SweepError(f"{shown}: its first line is not the header of a results.csv")
    if not text.endswith("\n"):
        raise SweepError(f"{shown}: its last row is cut short (no end of line)")
    rows: list[dict[str, Any]] = []
    seen: set[tuple[int, str, int, int, float]] = set()
    try:
        for line, row in enumerate(reader, start=2):
            _row(row, line, shown, rows, seen)
    except csv.Error as error:
        raise SweepError(f"{shown}: a row is malformed ({shortened(str(error))})") from None
    return rows


def _row(row: dict[str, Any], line: int, shown: str, rows: list[dict[str, Any]],
         seen: set[tuple[int, str, int, int, float]]) -> None:
    """Check one row of a results.csv and add it, typed, to ``rows``."""
    if None in row or None in row.values():
        raise SweepError(f"{shown}: line {line} has {'more' if None in row else 'fewer'} "
                         f"fields than the header")
    typed = _typed(row, f"{shown}: line {line}")
    if row_key(typed) in seen:
        raise SweepError(f"{shown}: line {line} repeats a mission done already")
    seen.add(row_key(typed))
    rows.append(typed)


def read_curves(path: str | os.PathLike[str]) -> dict[tuple, list]:
    """The coverage curves of a ``coverage.jsonl`` by mission key (none if it does not exist);
    a line that is not a curve (cut short, edited) raises :class:`SweepError` naming it."""
    shown = os.fspath(path)
    if not Path(path).exists():
        return {}
    if not Path(path).is_file():
        raise SweepError(f"{shown}: cannot read it: not a regular file")
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as error:
        raise SweepError(f"{shown}: cannot read it ({shortened(str(error))})") from None
    curves: dict[tuple, list] = {}
    for number, line in enumerate(lines, start=1):
        try:
            entry = json.loads(line)
            key, curve = tuple(entry["key"]), entry["curve"]
            if len(key) != 5 or not isinstance(curve, list):
                raise ValueError("not a key and a curve")
        except (ValueError, KeyError, TypeError, RecursionError):
            raise SweepError(f"{shown}: line {number} is not a mission's curve (cut short?)"
                             ) from None
        curves[key] = curve
    return curves


def _typed(row: dict[str, str], path: Any) -> dict[str, Any]:
    try:
        values: dict[str, Any] = dict(row)
        for name in ("map", "seed", "failures", "robots", "tasks_total", "tasks_done",
                     "collisions", "consensus_violations", "rendezvous", "steps"):
            values[name] = int(row[name])
        for name in ("comm_range", "mission_time", "coverage", "wall_seconds", "bound"):
            values[name] = float(row[name])
        values["complete"] = {"true": True, "false": False}[row["complete"]]
        for name in MEASURES:  # absent from sweeps written before they were measured
            text = row.get(name)
            values[name] = None if text in (None, "") else (
                float(text) if name in _FRACTIONS else int(text))
        return values
    except (KeyError, ValueError, TypeError) as error:
        raise SweepError(f"{path}: a row is malformed ({shortened(str(error))})") from None


def _prepare(sweep: Sweep, out: Path, resume: bool) -> list[dict[str, Any]]:
    """Check the output folder and return the rows already done (resume) or none."""
    spec = out / _SPEC
    results = out / _RESULTS
    described = json.loads(json.dumps(sweep.describe()))
    if resume:
        if not spec.exists():
            raise SweepError(f"{out}: no sweep to resume here (no {_SPEC})")
        try:
            stored = json.loads(spec.read_text(encoding="utf-8"))
        except (OSError, ValueError, RecursionError) as error:
            raise SweepError(f"{spec}: cannot read it ({shortened(str(error))})") from None
        if not isinstance(stored, dict):
            raise SweepError(f"{spec}: not a sweep's description (a JSON object)")
        if stored != described:
            changed = sorted(k for k in set(stored) | set(described)
                             if stored.get(k) != described.get(k))
            raise SweepError(f"{out}: holds a different sweep (it differs in "
                             f"{', '.join(changed)}); resume it with the same options, or "
                             "choose another --out")
        rows = read_results(results) if results.exists() else []
        read_curves(out / _CURVES)
        if rows and results.read_text(encoding="utf-8").split("\n", 1)[0] != ",".join(COLUMNS):
            raise SweepError(f"{results}: written with other columns (an older release); "
                             "run the sweep again in another --out")
        keys = {m.key for m in sweep.missions()}
        for row in rows:
            if row_key(row) not in keys:
                raise SweepError(f"{results}: holds a mission outside this sweep ({row_key(row)})")
        return rows
    if results.exists() or spec.exists():
        raise SweepError(f"{out}: holds a sweep already; --resume finishes it, or choose "
                         "another --out")
    try:
        out.mkdir(parents=True, exist_ok=True)
        spec.write_text(json.dumps(described, indent=1) + "\n", encoding="utf-8")
    except OSError as error:
        raise SweepError(f"{out}: cannot write there ({error})") from None
    return []


def _format(row: dict[str, Any]) -> dict[str, str]:
    return {c: ("" if row[c] is None else str(row[c]).lower() if isinstance(row[c], bool) else
                f"{row[c]:g}" if isinstance(row[c], float) else str(row[c])) for c in COLUMNS}


def _completed_local(todo: Sequence[Mission], sweep: Sweep, workers: int
                     ) -> Iterator[tuple[dict[str, Any], list[list[float]]]]:
    if workers == 1:
        for mission in todo:
            yield run_mission_row(mission, sweep)
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed

    pool = ProcessPoolExecutor(max_workers=workers)
    try:
        futures = [pool.submit(run_mission_row, mission, sweep) for mission in todo]
        for future in as_completed(futures):
            yield future.result()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def _completed_dask(todo: Sequence[Mission], sweep: Sweep, address: str
                    ) -> Iterator[tuple[dict[str, Any], list[list[float]]]]:
    from epiplan.extras import require

    distributed = require("distributed", "cluster", "epiplan sweep --scheduler")
    try:
        client = distributed.Client(address, timeout=10)
    except (OSError, TimeoutError, ValueError) as error:
        raise SweepError(f"--scheduler {address}: cannot reach the cluster ({error})") from None
    try:
        futures = [client.submit(run_mission_row, mission, sweep, pure=False)
                   for mission in todo]
        for future in distributed.as_completed(futures):
            yield future.result()
    finally:
        client.close()


def run_sweep(sweep: Sweep, out: str | os.PathLike[str], *, workers: int = 1,
              scheduler: str | None = None, resume: bool = False,
              on_start: Callable[[SweepOutcome], None] | None = None,
              on_mission: Callable[[dict[str, Any]], None] | None = None) -> SweepOutcome:
    """Run every mission of ``sweep`` not yet in ``out`` (with ``resume``), on ``workers``
    local processes or on the Dask scheduler at ``scheduler``, appending each finished row to
    ``results.csv``. ``on_start`` sees the outcome before the first mission (the folder
    checked, the missions found done counted) and ``on_mission`` each row: a progress bar. A
    Ctrl-C or a lost worker stops the sweep with the rows finished so far kept: the outcome
    says so."""
    folder = Path(out)
    if workers < 1:
        raise SweepError(f"workers: at least 1, not {workers}")
    done = _prepare(sweep, folder, resume)
    finished = {row_key(row) for row in done}
    todo = [m for m in sweep.missions() if m.key not in finished]
    outcome = SweepOutcome(len(sweep.missions()), len(sweep.missions()) - len(todo))
    if on_start is not None:
        on_start(outcome)
    results_path = folder / _RESULTS
    new_file = not results_path.exists()
    completed = (_completed_dask(todo, sweep, scheduler) if scheduler else
                 _completed_local(todo, sweep, workers))
    with open(results_path, "a", newline="", encoding="utf-8") as results, \
            open(folder / _CURVES, "a", encoding="utf-8") as curves:
        writer = csv.DictWriter(results, fieldnames=COLUMNS, lineterminator="\n")
        if new_file:
            writer.writeheader()
            results.flush()
        try:
            for row, curve in completed:
                writer.writerow(_format(row))
                results.flush()
                curves.write(json.dumps({"key": list(row_key(row)), "curve": curve}) + "\n")
                curves.flush()
                outcome.ran += 1
                if on_mission is not None:
                    on_mission(row)
        except KeyboardInterrupt:
            outcome.interrupted = "interrupted"
        except Exception as error:
            if type(error).__name__ not in ("BrokenProcessPool", "KilledWorker",
                                            "CommClosedError"):
                if not resume and outcome.ran == 0:  # nothing done: leave no sweep behind
                    results.close()
                    for name in (_RESULTS, _CURVES, _SPEC):
                        (folder / name).unlink(missing_ok=True)
                raise
            outcome.interrupted = f"a worker was lost ({type(error).__name__})"
        finally:
            if hasattr(completed, "close"):
                completed.close()
    return outcome

