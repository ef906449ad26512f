"""A mission run with its outputs: pictures, the scenario file, a trace and the robots' models.

:class:`MissionRecorder` runs :func:`~epiplan.missions.mission.run_mission` (or, with
``simulator="irsim"``, :func:`~epiplan.irsim_bridge.run_irsim_mission`) and, as asked, writes
into its output folder the snapshots (``snapshots.png``), the coverage over time
(``coverage.png``), an animation (``mission.gif``) and the scenario (``scenario.json``, which
``epiplan simulate --scenario`` runs again); a trace file of one JSON object per step (time,
poses, particles, anchors, tracks, events); a recording for Foxglove (an MCAP file,
:mod:`epiplan.missions.mcap_recording`); and each robot's Kripke model at each of its events
as a model file ``del-check`` reads (``A1_0003.json``, listed in ``index.tsv``).
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import IO, Any

from del_core import KripkeModel, OutputError, save_model, write_files_atomically
from epiplan.config import TeamConfig
from epiplan.errors import EpiplanError
from epiplan.extras import require
from epiplan.missions.mission import MissionResult, StepRecord, run_mission
from epiplan.sim.scenarios import MissionScenario, save_scenario

__all__ = ["SIMULATORS", "MissionRecorder"]

SIMULATORS = ("builtin", "irsim")
"""The simulators a mission runs in: ours (``epiplan.sim``), or IR-SIM through the bridge."""


class MissionRecorder:
    """Runs one mission of ``scenario`` and writes what was asked (module docstring).

    ``out``: folder for pictures and the scenario file (None: none); ``animate``: also the GIF;
    ``trace``: path of the JSON-lines trace; ``dump_models``: folder for the models;
    ``record``: path of the MCAP recording (the ``record`` extra);
    ``simulator``: one of :data:`SIMULATORS` (``"irsim"`` needs the ``irsim`` extra).
    ``written`` lists the files written, in order."""

    def __init__(self, scenario: MissionScenario, config: TeamConfig, *,
                 out: str | Path | None = None, animate: bool = False,
                 trace: str | Path | None = None, dump_models: str | Path | None = None,
                 record: str | Path | None = None, simulator: str = "builtin") -> None:
        if simulator not in SIMULATORS:
            raise EpiplanError(f"simulator: one of {', '.join(SIMULATORS)}, not {simulator!r}")
        if simulator == "irsim":  # a missing extra is refused before anything is written
            from epiplan.irsim_bridge import load_irsim

            load_irsim()
        self.simulator = simulator
        self.record = None if record is None else Path(record)
        if self.record is not None:  # the extra is asked for before anything is written
            require("mcap", "record", "epiplan simulate --record")
        self.scenario = scenario
        self.config = config
        self.out = None if out is None else Path(out)
        self.animate = animate
        self.trace = None if trace is None else Path(trace)
        self.dump_models = None if dump_models is None else Path(dump_models)
        self.written: list[Path] = []
        self.records: list[StepRecord] = []

    def run(self, method: str, *, progress: bool = False) -> MissionResult:
        """Run the mission with ``method`` and write the outputs; returns its result."""
        for folder in (self.out, self.dump_models):
            if folder is not None:
                try:
                    folder.mkdir(parents=True, exist_ok=True)
                except OSError as error:
                    raise EpiplanError(f"{folder}: cannot create the folder ({error})") from None
        trace = io.StringIO() if self.trace is not None else None
        index = io.StringIO() if self.dump_models is not None else None
        last_models: list[KripkeModel | None] = [None] * len(self.scenario.starts)
        counts = [0] * len(self.scenario.starts)
        if index is not None:
            index.write("file\trobot\ttime\tevents\n")
        recording = None
        if self.record is not None:
            from epiplan.missions.mcap_recording import McapRecording

            recording = McapRecording(self.scenario, self.config)
        every = max(1, round(1.0 / self.config.time_step))
        latest: list[StepRecord] = []

        def on_step(record: StepRecord) -> None:
            latest[:] = [record]
            if self.out is not None and (
                    not self.records or record.events or record.connected != self.records[
                        -1].connected or record.anchors != self.records[-1].anchors
                    or round(record.time / self.config.time_step) % every == 0):
                self.records.append(record)  # a second apart, and every step with an event
            if trace is not None:
                trace.write(json.dumps(_trace_line(record)) + "\n")
            if index is not None:
                self._dump(record, last_models, counts, index)
            if recording is not None:
                recording.add(record)

        runner = run_mission
        if self.simulator == "irsim":
            from epiplan.irsim_bridge import run_irsim_mission as runner
        wanted = self.out or trace or index or recording
        result = runner(self.config, self.scenario, method, self.scenario.seed,
                        on_step=on_step if wanted else None, progress=progress)
        if self.out is not None and latest and (not self.records
                                                or self.records[-1] is not latest[0]):
            self.records.append(latest[0])  # the pictures end where the mission ended
        files = [(path, stream.getvalue().encode("utf-8")) for path, stream in (
            (self.trace, trace), (self.dump_models and self.dump_models / "index.tsv", index))
            if stream is not None]
        if recording is not None and self.record is not None:
            files.append((self.record, recording.finish()))
        try:  # all or nothing, after the mission: a failed one leaves earlier files intact
            write_files_atomically(files)
        except OutputError as error:
            raise EpiplanError(str(error)) from None
        if self.trace is not None:
            self.written.append(self.trace)
        if self.dump_models is not None:
            self.written.append(self.dump_models / "index.tsv")
        if self.record is not None:
            self.written.append(self.record)
        if self.out is not None:
            self._pictures(result, progress)
        return result

    def _dump(self, record: StepRecord, last: list[KripkeModel | None], counts: list[int],
              index: IO[str]) -> None:
        """Save each robot's model when it changed (the first one too)."""
        assert self.dump_models is not None
        for i, model in enumerate(record.models):
            if model is last[i]:
                continue
            last[i] = model
            name = f"A{i + 1}_{counts[i]:04d}.json"
            counts[i] += 1
            save_model(model, self.dump_models / name)
            events = "; ".join(e for e in record.events if e.startswith(f"A{i + 1}: "))
            index.write(f"{name}\tA{i + 1}\t{record.time:g}\t{events or 'start'}\n")

    def _pictures(self, result: MissionResult, progress: bool) -> None:
        from epiplan.missions.plots import (
            mission_title,
            save_animation,
            save_coverage_plot,
            save_snapshots,
        )

        assert self.out is not None
        scenario_path = self.out / "scenario.json"
        save_scenario(self.scenario, scenario_path)
        self.written.append(scenario_path)
        title = mission_title(result.method, self.scenario)
        if self.simulator == "irsim":
            title += " (IR-SIM)"
        if self.records:
            snapshots = self.out / "snapshots.png"
            save_snapshots(self.records, self.scenario, self.config, snapshots, title=title)
            self.written.append(snapshots)
        coverage = self.out / "coverage.png"
        save_coverage_plot({result.method: result.coverage_curve}, coverage,
                           goal=self.config.coverage_goal, title=title,
                           marks=self.marks())
        self.written.append(coverage)
        if self.animate and self.records:
            animation = self.out / "mission.gif"
            save_animation(self.records, self.scenario, self.config, animation, title=title,
                           progress=progress)
            self.written.append(animation)

    def marks(self) -> dict[str, list[float]]:
        """The times of the failures and the reunions in the records kept (for coverage)."""
        from epiplan.missions.moments import mission_moments

        moments = mission_moments(self.records)
        return {kind: [m.time for m in moments if m.kind == kind]
                for kind in ("failure", "reunion")}


def _trace_line(record: StepRecord) -> dict[str, Any]:
    return {
        "time": round(record.time, 6),
        "poses": [[round(float(v), 6) for v in pose] for pose in record.poses],
        "particles": record.particles[0].round(6).tolist() if record.particles else [],
        "anchors": list(record.anchors), "tracks": list(record.tracks),
        "connected": record.connected, "tasks_done": sorted(record.tasks_done),
        "events": list(record.events),
    }
