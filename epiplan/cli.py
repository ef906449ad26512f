"""The ``epiplan`` command line: simulate missions, sweep experiments and show a demo.

``epiplan simulate`` runs one mission and prints its summary (``--json``: one JSON object);
``epiplan sweep`` runs a grid of missions and writes their table, summary and figures;
``epiplan demo`` runs one short mission per method and prints a table. Errors are one line on
standard error and exit status 2; nothing is written before the inputs have been read.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from epiplan import __version__
from epiplan.errors import EpiplanError, counted

__all__ = ["build_parser", "main"]

DEMO_MAP = {"width": 24.0, "height": 24.0, "min_obstacles": 3, "max_obstacles": 5,
            "min_tasks": 2, "max_tasks": 3, "max_obstacle_size": 2.5, "start_margin": 4.0}
DEMO_SEED = 7
DEMO_OUT = "epiplan-demo"


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage mistake as one line and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``epiplan``."""
    parser = _Parser(
        prog="epiplan",
        description="Epistemic multi-robot planning: simulate missions and compare methods.",
    )
    parser.add_argument("--version", action="version", version=f"epiplan {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    simulate = commands.add_parser(
        "simulate", help="run one mission and print its summary",
        description="Run one mission on a random map (or --scenario FILE) and print its summary.")
    simulate.add_argument("--config", metavar="FILE", help="team configuration (TOML or JSON)")
    simulate.add_argument("--scenario", metavar="FILE", help="scenario file (JSON) to run")
    simulate.add_argument("--method", choices=("epistemic", "connected", "ideal"),
                          default="epistemic", help="planning method (default: epistemic)")
    simulate.add_argument("--failures", type=_count, default=0, metavar="N",
                          help="robots that fail once each, at random times (default: 0)")
    simulate.add_argument("--robots", type=_positive, metavar="N",
                          help="team size (default: the configuration's, 2)")
    simulate.add_argument("--comm-range", type=_distance, metavar="M",
                          help="communication range in metres (default: 10)")
    simulate.add_argument("--seed", type=int, default=0, metavar="S",
                          help="seed of the random map and failures (default: 0)")
    simulate.add_argument("--out", metavar="DIR", default="epiplan-out",
                          help="folder for pictures and the scenario file (default: epiplan-out)")
    simulate.add_argument("--simulator", choices=("builtin", "irsim"), default="builtin",
                          help="the simulator the planners run in: ours (default), or IR-SIM "
                               "(the irsim extra)")
    simulate.add_argument("--json", action="store_true", help="print one JSON object")
    simulate.add_argument("--no-plots", action="store_true", help="write no pictures")
    simulate.add_argument("--animate", action="store_true", help="also write mission.gif")
    simulate.add_argument("--trace", metavar="FILE", help="write one JSON line per step")
    simulate.add_argument("--record", metavar="FILE",
                          help="write the mission as an MCAP file for Foxglove (the record "
                               "extra)")
    simulate.add_argument("--dump-models", metavar="DIR",
                          help="write each robot's Kripke model at each of its events")
    simulate.add_argument("--max-input-size", metavar="SIZE", type=_size, default=None,
                          help="read no configuration or scenario file larger than SIZE bytes "
                          "(a suffix K, M or G allowed; default 16M)")
    sweep = commands.add_parser(
        "sweep", help="run a grid of missions and compare the methods",
        description="Run maps x methods x failure scenarios x team sizes x communication "
                    "ranges, and write results.csv, summary.md and the comparison figures.")
    sweep.add_argument("--config", metavar="FILE",
                       help="team configuration (TOML or JSON; a [map] table draws the maps)")
    sweep.add_argument("--maps", type=_positive, default=15, metavar="N",
                       help="random maps (default: 15)")
    sweep.add_argument("--seed", type=int, default=0, metavar="S",
                       help="root seed of the maps and failures (default: 0)")
    sweep.add_argument("--methods", nargs="+", choices=("epistemic", "connected", "ideal"),
                       default=["epistemic", "connected", "ideal"], metavar="METHOD",
                       help="methods to compare (default: epistemic connected ideal)")
    sweep.add_argument("--failures", nargs="+", type=_count, default=[0, 1, 2], metavar="N",
                       help="failure scenarios: robots that fail once each (default: 0 1 2)")
    sweep.add_argument("--robots", nargs="+", type=_positive, default=[2], metavar="N",
                       help="team sizes (default: 2)")
    sweep.add_argument("--comm-range", nargs="+", type=_distance, default=[10.0], metavar="M",
                       help="communication ranges in metres (default: 10)")
    sweep.add_argument("--workers", type=_positive, default=os.cpu_count() or 1, metavar="N",
                       help="local worker processes (default: one per CPU)")
    sweep.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on the Dask cluster of this scheduler (tcp://host:port)")
    sweep.add_argument("--out", metavar="DIR", default="epiplan-sweep",
                       help="folder for the results (default: epiplan-sweep)")
    sweep.add_argument("--resume", action="store_true",
                       help="finish the sweep in --out, keeping the missions done")
    sweep.add_argument("--no-plots", action="store_true", help="write no figures")
    sweep.add_argument("--max-input-size", metavar="SIZE", type=_size, default=None,
                       help="read no configuration file larger than SIZE bytes (a suffix K, M "
                       "or G allowed; default 16M)")
    commands.add_parser("demo", help="one short mission per method, with pictures",
                        description="One short mission per method on a small map, a table of "
                                    f"their results and pictures in ./{DEMO_OUT}/.")
    return parser


def _size(text: str) -> int:
    """A size in bytes, with an optional binary suffix K, M or G."""
    scale = {"K": 2**10, "M": 2**20, "G": 2**30}.get(text[-1:].upper(), 1)
    digits = text[:-1] if scale > 1 else text
    if not digits.isdigit() or int(digits) == 0:
        raise argparse.ArgumentTypeError(f"a size in bytes such as 64M, not {text!r}")
    return int(digits) * scale


def _count(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, not {value}")
    return value


def _positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, not {value}")
    return value


def _distance(text: str) -> float:
    value = float(text)
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive distance, not {text}")
    return value


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        if args.command == "simulate":
            return _simulate(args)
        if args.command == "sweep":
            return _sweep(args)
        return _demo()
    except EpiplanError as error:
        sys.stderr.write(f"epiplan {args.command}: {error}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"epiplan {args.command}: interrupted\n")
        return 130
    except BrokenPipeError:  # the reader went away (``epiplan sweep | head -1``): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so the interpreter's last flush cannot fail
        return 141


def _simulate(args: argparse.Namespace) -> int:
    from epiplan.config import TeamConfig, config_from_mapping
    from epiplan.missions.recording import MissionRecorder
    from epiplan.sim.feasibility import check_scenario
    from epiplan.sim.scenarios import MapSettings, load_scenario, mission_scenario
    from epiplan.sim.settings import load_settings

    overrides: dict[str, Any] = {}
    if args.robots is not None:
        overrides["robots"] = args.robots
    if args.comm_range is not None:
        overrides["communication_range"] = args.comm_range
    map_settings = MapSettings()
    if args.config:
        config, map_settings = load_settings(args.config, args.max_input_size, **overrides)
    else:
        config = config_from_mapping({}, "options", **overrides) if overrides else TeamConfig()
    if args.scenario:
        scenario = load_scenario(args.scenario, args.max_input_size)
        if args.robots is None and len(scenario.starts) != config.robots:
            config = config_from_mapping({**config.to_dict(), "robots": len(scenario.starts)})
        check_scenario(scenario, config, args.scenario)  # named, before any output folder
    else:
        scenario = mission_scenario(args.seed, config.robots, args.failures,
                                    config.behaviour_speeds, map_settings)
    recorder = MissionRecorder(scenario, config, out=None if args.no_plots else args.out,
                               animate=args.animate and not args.no_plots, trace=args.trace,
                               dump_models=args.dump_models, record=args.record,
                               simulator=args.simulator)
    result = recorder.run(args.method, progress=not args.json)
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        print(_summary(result, recorder.written, args.simulator))
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from epiplan.config import TeamConfig
    from epiplan.missions.grid import Sweep
    from epiplan.missions.report import claims, write_report
    from epiplan.missions.runner import read_results, run_sweep
    from epiplan.sim.scenarios import MapSettings
    from epiplan.sim.settings import load_settings

    config, table = TeamConfig(), {}
    if args.config:
        config, settings = load_settings(args.config, args.max_input_size)
        defaults = asdict(MapSettings())
        table = {k: v for k, v in asdict(settings).items() if defaults[k] != v}
    sweep = Sweep(maps=args.maps, seed=args.seed, methods=tuple(args.methods),
                  failures=tuple(args.failures), robots=tuple(args.robots),
                  comm_ranges=tuple(args.comm_range), config=config,
                  map_settings=tuple(sorted(table.items())), config_path=args.config)
    total = len(sweep.missions())
    from tqdm import tqdm

    bars: list[Any] = []
    terminal = bool(getattr(sys.stderr, "isatty", None) and sys.stderr.isatty())
    done = [0]

    def start(outcome: Any) -> None:
        done[0] = outcome.earlier
        bars.append(tqdm(total=total, initial=outcome.earlier, unit="mission",
                         dynamic_ncols=True, file=sys.stderr, disable=not terminal))

    def advance(row: dict[str, Any]) -> None:
        done[0] += 1
        mission = (f"map {row['map']} {row['method']} {counted(int(row['failures']), 'failure')}"
                   f": {row['mission_time']:g} s")
        if not terminal:  # a log gets a line per mission, not a bar
            sys.stderr.write(f"epiplan sweep: {done[0]} of {total} missions; {mission}\n")
        bars[0].set_postfix_str(mission, refresh=False)
        bars[0].update()

    try:
        outcome = run_sweep(sweep, args.out, workers=args.workers, scheduler=args.scheduler,
                            resume=args.resume, on_start=start, on_mission=advance)
    finally:
        for bar in bars:
            bar.close()
    out = Path(args.out)
    if outcome.interrupted:
        sys.stderr.write(f"epiplan sweep: {outcome.interrupted}: {outcome.finished} of "
                         f"{total} missions are in {out / 'results.csv'}; run the same command "
                         "with --resume to finish the rest\n")
        return 130 if outcome.interrupted == "interrupted" else 2
    rows = read_results(out / "results.csv")
    print(f"{total} missions ({outcome.ran} run now, {outcome.earlier} found done) in "
          f"{out / 'results.csv'}")
    groups: dict[tuple, list] = {}
    for row in rows:
        groups.setdefault((row["robots"], row["comm_range"], row["failures"]), []).append(row)
    for (robots, comm_range, failures), group in sorted(groups.items()):
        for claim in claims(group):
            if claim.holds is not None:
                verdict = "holds" if claim.holds else "does not hold"
                group = f"{counted(robots, 'robot')}, {comm_range:g} m, " + counted(failures,
                                                                                     "failure")
                print(f"{group}: {claim.text}: {verdict} ({claim.evidence})")
    def making(path: Path) -> None:  # the report takes seconds: say what it is doing
        sys.stderr.write(f"epiplan sweep: writing {path}\n")
        sys.stderr.flush()

    for path in write_report(out, rows, goal=config.coverage_goal, figures=not args.no_plots,
                             on_file=making):
        print(f"wrote {path}")
    return 0


def _summary(result: Any, written: Sequence[Path], simulator: str = "builtin") -> str:
    status = "complete" if result.complete else "incomplete (time limit)"
    team = f"{counted(result.robots, 'robot')}, {counted(result.failures, 'failure')}"
    where = " in IR-SIM" if simulator == "irsim" else ""
    lines = [f"mission: {result.method}{where}, {team}, seed {result.seed}: {status} at "
             f"{result.mission_time:g} s",
             f"coverage {result.coverage:.1%}, tasks {result.tasks_done}/{result.tasks_total}, "
             f"rendezvous {result.rendezvous}, collisions {result.collisions}, "
             f"consensus violations {result.consensus_violations}",
             f"meetings {result.meetings} ({result.meetings_attended} attended), advances "
             f"{result.advances} ({result.advances_unfailed} with no failure), separations "
             f"{result.separations} ({result.reunions_late} reunited late), lag p90 "
             f"{result.lag_p90:.2f} m, apart {result.time_apart:.0%} of the time",
             f"{result.steps} steps in {result.wall_seconds:.1f} s"]
    lines += [f"wrote {path}" for path in written]
    return "\n".join(lines)


def _demo() -> int:
    from epiplan.config import TeamConfig
    from epiplan.missions.recording import MissionRecorder
    from epiplan.sim.scenarios import MapSettings, mission_scenario

    config = TeamConfig(time_limit=600.0)
    scenario = mission_scenario(DEMO_SEED, config.robots, 1, config.behaviour_speeds,
                                MapSettings(**DEMO_MAP), window=(10.0, 40.0))
    out = Path(DEMO_OUT)
    print(f"A {DEMO_MAP['width']:g} m x {DEMO_MAP['height']:g} m map, "
          f"{len(scenario.world.polygons) + len(scenario.world.circles)} obstacles, "
          f"{len(scenario.tasks)} tasks, 2 robots, 1 failure "
          f"(A{scenario.failures[0].robot} slows to {scenario.failures[0].speed_cap:g} m/s "
          f"at {scenario.failures[0].time:g} s):")
    header = f"{'method':<10} {'time (s)':>8} {'complete':>8} {'coverage':>8} {'tasks':>5} " \
             f"{'rendezvous':>10} {'collisions':>10}"
    rows, curves, records = [header], {}, {}
    for method in ("epistemic", "connected", "ideal"):
        recorder = MissionRecorder(scenario, config, out=out / method, animate=False)
        result = recorder.run(method, progress=True)
        curves[method], records[method] = result.coverage_curve, recorder.records
        rows.append(f"{method:<10} {result.mission_time:>8g} {str(result.complete).lower():>8} "
                    f"{result.coverage:>8.1%} {result.tasks_done:>2}/{result.tasks_total:<2} "
                    f"{result.rendezvous:>10} {result.collisions:>10}")
        if method == "epistemic":
            marks = recorder.marks()
    from epiplan.missions.moments import mission_moments
    from epiplan.missions.plots import save_comparison, save_coverage_plot

    moments = mission_moments(records["epistemic"])
    shown = {kind: next((m for m in moments if m.kind == kind), None)
             for kind in ("failure", "meeting", "reunion")}
    columns = sorted((m.time, m.label) for m in shown.values() if m is not None)
    columns.append((max(r[-1].time for r in records.values()), "end"))
    save_comparison(records, scenario, config, out / "comparison.png",
                    [time for time, _ in columns], [label for _, label in columns])
    save_coverage_plot(curves, out / "coverage.png", goal=config.coverage_goal,
                       title=f"Coverage on one map: seed {scenario.seed}, 2 robots, 1 failure",
                       marks=marks)
    print("\n".join(rows))
    print(f"pictures: {out}/comparison.png, {out}/coverage.png, {out}/<method>/snapshots.png")
    return 0
