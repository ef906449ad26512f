"""epiplan sweep on toy maps: the table, the summary and figures, paired seeds, workers and a
Dask cluster giving the same table, interruption and --resume, and refusals."""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import io
import json
import shlex
import sys
from pathlib import Path

import pytest

from epiplan.cli import main
from epiplan.missions.grid import Sweep, SweepError, map_seed
from epiplan.missions.report import summary_markdown
from epiplan.missions.runner import COLUMNS, read_results, run_sweep
from epiplan.sim.settings import load_settings

TOY = """time_limit = 120.0
[map]
width = 14.0
height = 14.0
min_obstacles = 1
max_obstacles = 2
min_tasks = 1
max_tasks = 1
max_obstacle_size = 1.5
start_margin = 3.0
task_start_distance = 3.0
"""


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    path = tmp_path_factory.mktemp("config") / "toy.toml"
    path.write_text(TOY)
    return path


@pytest.fixture(scope="module")
def cli_sweep(toy, tmp_path_factory) -> tuple[int, str, Path]:
    """``epiplan sweep`` of every method on two toy maps by two workers: its exit status, what
    it printed and its folder. Its table is shared: one worker, a Dask cluster, a resumed
    sweep and a row run again alone are each compared with it."""
    out = tmp_path_factory.mktemp("cli") / "sweep"
    printed, said = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(printed), contextlib.redirect_stderr(said):
        status = main(["sweep", "--config", str(toy), "--maps", "2", "--failures", "0",
                       "--workers", "2", "--out", str(out)])
    sys.stderr.write(said.getvalue())
    return status, printed.getvalue(), out, said.getvalue()


@pytest.fixture(scope="module")
def table(cli_sweep) -> list[dict]:
    return read_results(cli_sweep[2] / "results.csv")


def rows(table: list[dict], sweep: Sweep) -> list[dict]:
    """The rows of ``table`` that are missions of ``sweep``."""
    return [row for row in table if row["map"] < sweep.maps and row["method"] in sweep.methods]


def toy_sweep(path, **changes) -> Sweep:
    config, settings = load_settings(path)
    table = {k: v for k, v in dataclasses.asdict(settings).items()
             if dataclasses.asdict(type(settings)())[k] != v}
    values = {"maps": 2, "failures": (0,), "config": config,
              "map_settings": tuple(sorted(table.items())), "config_path": str(path)}
    return Sweep(**{**values, **changes})


def without_wall(rows):
    return sorted((tuple((k, v) for k, v in row.items() if k != "wall_seconds")
                   for row in rows), key=repr)


def test_a_sweep_in_a_log_says_each_mission_and_each_report_file(cli_sweep):
    """Standard error is no terminal here: a line per mission, no bar, then the report's."""
    *_, out, said = cli_sweep
    lines = said.splitlines()
    missions = [line for line in lines if " of 6 missions; map " in line]
    assert len(missions) == 6 and missions[-1].startswith("epiplan sweep: 6 of 6 missions; ")
    assert "0 failures: " in missions[0] and "\r" not in said
    assert lines[-3:] == [f"epiplan sweep: writing {out / name}"
                          for name in ("summary.md", "comparison.png", "coverage.png")]


def test_the_cli_writes_the_table_the_summary_and_the_figures(cli_sweep):
    status, printed, out, _ = cli_sweep
    assert status == 0
    assert "6 missions (6 run now, 0 found done)" in printed
    assert "epistemic beats connected: " in printed and "epistemic close to ideal" in printed
    with open(out / "results.csv", newline="") as handle:
        reader = csv.DictReader(handle)
        assert tuple(reader.fieldnames) == COLUMNS
        rows = list(reader)
    assert len(rows) == 6 and {r["method"] for r in rows} == {"epistemic", "connected", "ideal"}
    summary = (out / "summary.md").read_text()
    assert "| epistemic | 2 | " in summary and "one-sided Wilcoxon p = " in summary
    assert "Where the time goes:" in summary and "| to coverage goal s (median) |" in summary
    for picture in ("comparison.png", "coverage.png"):
        assert (out / picture).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_methods_share_each_map_and_a_row_runs_again_alone(toy, table, capsys):
    sweep = toy_sweep(toy, maps=1, methods=("epistemic",))
    seeds: dict[int, set[int]] = {}
    for mission in Sweep(maps=3).missions():  # every method, failure scenario: one seed a map
        seeds.setdefault(mission.map, set()).add(mission.seed)
    assert [len(s) for s in seeds.values()] == [1, 1, 1] and len(set.union(*seeds.values())) == 3
    assert seeds[0] == {map_seed(0, 0)} and map_seed(0, 0) != map_seed(1, 0)
    [row] = rows(table, sweep)
    command = sweep.missions()[0].simulate_command(str(toy))
    assert main([*shlex.split(command)[1:], "--json", "--no-plots"]) == 0
    alone = json.loads(capsys.readouterr().out)
    assert alone["mission_time"] == row["mission_time"] and alone["seed"] == row["seed"]


def test_workers_do_not_change_the_table(toy, table, tmp_path):
    sweep = toy_sweep(toy, maps=1)
    run_sweep(sweep, tmp_path / "one", workers=1)
    assert without_wall(read_results(tmp_path / "one" / "results.csv")) == without_wall(
        rows(table, sweep))


def test_an_interrupted_sweep_keeps_its_missions_and_resume_finishes_it(toy, table, tmp_path,
                                                                       capsys):
    sweep = toy_sweep(toy, methods=("epistemic", "ideal"))
    out = tmp_path / "sweep"
    seen = []

    def interrupt_after_two(row):
        seen.append(row)
        if len(seen) == 2:
            raise KeyboardInterrupt

    outcome = run_sweep(sweep, out, workers=1, on_mission=interrupt_after_two)
    assert outcome.interrupted == "interrupted" and outcome.finished == 2
    assert len(read_results(out / "results.csv")) == 2
    assert main(["sweep", "--config", str(toy), "--maps", "2", "--failures", "0", "--methods",
                 "epistemic", "ideal", "--out", str(out), "--workers", "1"]) == 2
    assert "holds a sweep already; --resume finishes it" in capsys.readouterr().err
    again = run_sweep(sweep, out, workers=1, resume=True)
    assert (again.earlier, again.ran, again.interrupted) == (2, 2, None)
    assert without_wall(read_results(out / "results.csv")) == without_wall(rows(table, sweep))
    with pytest.raises(SweepError, match=r"holds a different sweep .*seed"):
        run_sweep(dataclasses.replace(sweep, seed=5), out, resume=True)


def test_a_local_dask_cluster_gives_the_local_table(toy, table, tmp_path):
    distributed = pytest.importorskip("distributed")
    sweep = toy_sweep(toy, maps=1, methods=("epistemic", "ideal"))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        outcome = run_sweep(sweep, tmp_path / "dask", scheduler=cluster.scheduler_address)
    assert outcome.ran == 2
    assert without_wall(rows(table, sweep)) == without_wall(
        read_results(tmp_path / "dask" / "results.csv"))


def exit_status(arguments) -> int:
    try:
        return main(arguments)
    except SystemExit as stop:  # a usage mistake, reported by argparse
        return int(stop.code)


@pytest.mark.parametrize(("arguments", "message"), [
    (["--failures", "3"], "failures: 3 robots cannot fail in a team of 2"),
    (["--maps", "0"], "argument --maps: must be >= 1"),
    (["--resume"], "no sweep to resume here"),
])
def test_bad_sweeps_get_one_line_and_exit_2(tmp_path, capsys, arguments, message):
    assert exit_status(["sweep", "--out", str(tmp_path / "x"), *arguments]) == 2
    error = capsys.readouterr().err
    assert message in error and len(error.strip().splitlines()) == 1
    assert not (tmp_path / "x" / "results.csv").exists()


def test_the_hardest_failure_search_reports_a_mission_it_ran(toy):
    pytest.importorskip("hypothesis")
    from epiplan.missions.hardest import hardest_failure
    from epiplan.missions.mission import run_mission
    from epiplan.sim.scenarios import MissionScenario, mission_scenario

    config, settings = load_settings(toy)
    found = hardest_failure(config, 3, "epistemic", missions=3, settings=settings)
    assert found.missions == 3 and 10.0 <= found.failure.time <= 150.0
    again = run_mission(config, MissionScenario(
        mission_scenario(3, 2, 0, config.behaviour_speeds, settings).map, (found.failure,)))
    assert again.mission_time == found.mission_time


def test_the_summary_names_the_maps_where_epistemic_loses_with_their_command():
    times = {0: {"epistemic": 100.0, "connected": 120.0, "ideal": 90.0},
             1: {"epistemic": 150.0, "connected": 130.0, "ideal": 95.0}}
    rows = [{"map": k, "seed": 7 + k, "method": m, "failures": 1, "robots": 2, "comm_range": 10.0,
             "mission_time": t, "complete": True, "bound": 50.0}
            for k, by_method in times.items() for m, t in by_method.items()]
    summary = summary_markdown(rows)
    assert ("| 1 | 150 | 130 | 95 | `epiplan simulate --seed 8 --method epistemic --failures 1 "
            "--robots 2 --comm-range 10` |") in summary
    assert "| 0 | 100 |" not in summary


def _damaged(cli_sweep, tmp_path, change) -> Path:
    """A copy of the CLI sweep's folder with its results.csv changed by ``change(text)``."""
    import shutil

    out = tmp_path / "damaged"
    shutil.copytree(cli_sweep[2], out)
    results = out / "results.csv"
    changed = change(results.read_bytes())
    results.write_bytes(changed)
    return out


_ROW_CHANGES = {
    "empty": (lambda raw: b"", "empty, without even its header"),
    "no header": (lambda raw: raw.split(b"\n", 1)[1], "first line is not the header"),
    "last row cut short": (lambda raw: raw[:-3], "last row is cut short"),
    "a repeated row": (lambda raw: raw + raw.split(b"\n")[1] + b"\n",
                       "repeats a mission done already"),
    "an extra column": (lambda raw: raw.replace(b"\n", b",9\n", 2).replace(b",9\n", b"\n", 1),
                        "more fields than the header"),
    "invalid UTF-8": (lambda raw: raw[:-2] + b"\xff\n", "cannot read it"),
    "a 2 MB field": (lambda raw: raw.rstrip(b"\n") + b"x" * 2_000_000 + b"\n",
                     "a row is malformed"),
}


@pytest.mark.parametrize("damage", sorted(_ROW_CHANGES))
def test_resume_refuses_a_damaged_results_csv_and_leaves_it_untouched(cli_sweep, toy, tmp_path,
                                                                      capsys, damage):
    change, message = _ROW_CHANGES[damage]
    out = _damaged(cli_sweep, tmp_path, change)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert exit_status(["sweep", "--config", str(toy), "--maps", "2", "--failures", "0",
                        "--workers", "1", "--out", str(out), "--resume"]) == 2
    error = capsys.readouterr().err
    assert message in error and error.count("\n") == 1 and len(error) < 400
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.parametrize("text", ["[]", '"maps"', "[[1]]", "[" * 100_000])
def test_resume_refuses_a_sweep_json_that_describes_no_sweep(cli_sweep, toy, tmp_path, capsys,
                                                            text):
    out = _damaged(cli_sweep, tmp_path, lambda raw: raw)
    (out / "sweep.json").write_text(text)
    assert exit_status(["sweep", "--config", str(toy), "--maps", "2", "--failures", "0",
                        "--out", str(out), "--resume"]) == 2
    assert "sweep.json: " in capsys.readouterr().err


def test_resume_refuses_a_row_of_a_map_outside_the_sweep(cli_sweep, toy, tmp_path, capsys):
    out = _damaged(cli_sweep, tmp_path, lambda raw: raw + b"7" + raw.split(b"\n")[1][1:] + b"\n")
    assert exit_status(["sweep", "--config", str(toy), "--maps", "2", "--failures", "0",
                        "--out", str(out), "--resume"]) == 2
    assert "holds a mission outside this sweep" in capsys.readouterr().err


def test_a_sweep_whose_first_mission_fails_leaves_no_sweep_behind(toy, tmp_path, monkeypatch):
    from epiplan.missions import runner

    def failing(*_args, **_kwargs):
        raise SweepError("the first mission failed")
        yield  # a generator, as the runners are

    monkeypatch.setattr(runner, "_completed_local", failing)
    out = tmp_path / "sweep"
    with pytest.raises(SweepError, match="the first mission failed"):
        run_sweep(toy_sweep(toy, maps=1), out, workers=1)
    assert list(out.iterdir()) == []
    monkeypatch.undo()
    run_sweep(toy_sweep(toy, maps=1, methods=("ideal",)), out, workers=1)  # the folder is free


def test_resume_refuses_a_results_csv_that_is_a_device_or_a_folder(cli_sweep, toy, tmp_path,
                                                                   capsys):
    import os

    out = _damaged(cli_sweep, tmp_path, lambda raw: raw)
    (out / "results.csv").unlink()
    if os.path.exists("/dev/full"):
        (out / "results.csv").symlink_to("/dev/full")
    else:
        (out / "results.csv").mkdir()
    assert exit_status(["sweep", "--config", str(toy), "--maps", "2", "--failures", "0",
                        "--out", str(out), "--resume"]) == 2
    assert "results.csv: cannot read it: not a regular file" in capsys.readouterr().err


def test_resume_refuses_a_truncated_coverage_jsonl_and_leaves_it_untouched(cli_sweep, toy,
                                                                          tmp_path, capsys):
    out = _damaged(cli_sweep, tmp_path, lambda raw: raw)
    curves = out / "coverage.jsonl"
    curves.write_bytes(curves.read_bytes()[:-20])
    before = curves.read_bytes()
    assert exit_status(["sweep", "--config", str(toy), "--maps", "2", "--failures", "0",
                        "--out", str(out), "--resume"]) == 2
    assert "coverage.jsonl: line " in capsys.readouterr().err
    assert curves.read_bytes() == before
