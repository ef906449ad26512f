"""The pictures tell the mission: a title naming method, seed, team and failures; panels at
the failure, the parting and the reunion, named in their titles; a legend that explains every
mark; both kinds of particles, the paths and the failed robot drawn (no pixel comparison)."""

from __future__ import annotations

import pytest
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

from epiplan.cli import DEMO_MAP, DEMO_SEED
from epiplan.missions import plots
from epiplan.missions.mission import run_mission
from epiplan.missions.moments import chosen_moments, failed_by, mission_moments
from epiplan.missions.recording import MissionRecorder
from epiplan.missions.report import save_comparison as save_sweep_comparison
from epiplan.missions.snapshot import FAILED_COLOUR, draw_snapshot
from epiplan.planner import TeamConfig
from epiplan.sim.scenarios import MapSettings, mission_scenario

CONFIG = TeamConfig(time_limit=600.0)
LEGEND = {"not yet seen", "seen free", "seen occupied", "true obstacle (where seen)",
          "A1 and its path", "A2 and its path", "failed robot", "own particle p_jj (empathy)",
          "teammate's belief p_ij", "slower behaviours: smaller", "anchors, team connected",
          "anchors, team apart", "frontier", "task unseen", "task known", "task done"}


@pytest.fixture(scope="module")
def demo():
    """The demo's epistemic mission (A1 fails at 13.51 s; the team parts and reunites)."""
    scenario = mission_scenario(DEMO_SEED, 2, 1, CONFIG.behaviour_speeds,
                                MapSettings(**DEMO_MAP), window=(10.0, 40.0))
    records = []
    result = run_mission(CONFIG, scenario, "epistemic", on_step=records.append)
    return scenario, records, result


@pytest.fixture
def saved(monkeypatch):
    """The figures ``savefig`` was called on (the files are still written)."""
    figures = []
    original = Figure.savefig

    def keep(self, *args, **kwargs):
        figures.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", keep)
    return figures


def legend_labels(figure):
    return {text.get_text() for legend in figure.legends for text in legend.get_texts()}


def test_the_moments_of_the_demo_mission(demo):
    scenario, records, _ = demo
    moments = mission_moments(records)
    kinds = [m.kind for m in moments]
    assert kinds[0] == "start" and kinds[-1] == "end"
    failure = next(m for m in moments if m.kind == "failure")
    assert failure.label == "A1 fails (0.5 m/s)"
    # the record of the step the failure is sensed in (time stamps: after the step)
    assert scenario.failures[0].time < failure.time <= scenario.failures[0].time + 0.5
    assert "parting" in kinds and "reunion" in kinds
    chosen = chosen_moments(moments, 4)
    assert len(chosen) == 4 and chosen[-1].kind == "end"
    assert [m.time for m in chosen] == sorted(m.time for m in chosen)
    assert {"failure", "reunion", "parting"} <= {m.kind for m in chosen}
    reunion = next(m for m in chosen if m.kind == "reunion")
    assert reunion.time > failure.time  # the reunion after the story's turn comes first
    assert failed_by(moments, failure.time - 1.0) == set()
    assert failed_by(moments, failure.time) == {1}


def test_snapshots_have_the_title_the_panels_at_the_events_and_the_legend(demo, saved,
                                                                          tmp_path):
    scenario, records, result = demo
    title = plots.mission_title("epistemic", scenario)
    assert title == "epistemic method, seed 7, 2 robots, A1 fails at 13.51 s (0.5 m/s)"
    plots.save_snapshots(records, scenario, CONFIG, tmp_path / "s.png", panels=5, title=title)
    (figure,) = saved
    assert figure._suptitle.get_text() == title
    titles = [ax.get_title() for ax in figure.axes]
    assert len(titles) == 5
    assert any("A1 fails (0.5 m/s)" in t for t in titles)
    assert any("team reunited" in t for t in titles) and any("team parts" in t for t in titles)
    assert titles[-1] == f"t = {result.mission_time:g} s: end"
    assert legend_labels(figure) == LEGEND


def test_a_snapshot_draws_paths_both_kinds_of_particles_and_the_failed_robot(demo):
    scenario, records, _ = demo
    moments = mission_moments(records)
    at = next(m for m in moments if m.kind == "failure").index + 4
    ax = Figure().add_subplot()
    trail = plots._trail(records, at)
    draw_snapshot(ax, records[at], scenario, CONFIG, "t", trail,
                  failed_by(moments, records[at].time))
    gids = [line.get_gid() for line in ax.lines]
    for robot in ("A1", "A2"):
        assert f"trail-{robot}" in gids and f"robot-{robot}" in gids
        assert gids.count(f"empathy-{robot}") == 3 and gids.count(f"belief-{robot}") == 3
    robot = {line.get_gid(): line for line in ax.lines}
    assert to_hex(robot["robot-A1"].get_markeredgecolor()) == FAILED_COLOUR
    assert to_hex(robot["robot-A2"].get_markeredgecolor()) == "#000000"
    (path,) = [line for line in ax.lines if line.get_gid() == "trail-A1"]
    assert len(path.get_xdata()) == at + 1


def test_the_methods_side_by_side_on_one_map(demo, saved, tmp_path):
    scenario, records, _ = demo
    short = records[:80]  # a second "method": the same mission, cut at 20 s
    plots.save_comparison({"epistemic": records, "cut": short}, scenario, CONFIG,
                          tmp_path / "c.png", [13.5, 30.0], ["A1 fails", "later"])
    (figure,) = saved
    titles = [ax.get_title() for ax in figure.axes]
    assert titles == ["epistemic, t = 13.5 s: A1 fails", "epistemic, t = 30 s: later",
                      "cut, t = 13.5 s", "cut, t = 20 s: its end"]
    assert figure._suptitle.get_text().startswith("The methods on one map: seed 7, 2 robots")
    assert legend_labels(figure) == LEGEND


def test_coverage_has_a_title_and_marks_the_failures_and_the_reunions(demo, saved, tmp_path):
    *_, result = demo
    plots.save_coverage_plot({"epistemic": result.coverage_curve}, tmp_path / "c.png",
                             goal=0.99, title="a mission",
                             marks={"failure": [13.5], "reunion": [16.25, 40.0]})
    (figure,) = saved
    (ax,) = figure.axes
    assert ax.get_title() == "a mission"
    gids = [line.get_gid() for line in ax.lines]
    assert gids.count("mark-failure") == 1 and gids.count("mark-reunion") == 2
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert labels == ["epistemic", "goal 99%", "failure", "reunion"]


def test_the_recorder_keeps_the_event_steps_and_the_last_one(tmp_path):
    scenario = mission_scenario(DEMO_SEED, 2, 1, CONFIG.behaviour_speeds,
                                MapSettings(**DEMO_MAP), window=(10.0, 40.0))
    recorder = MissionRecorder(scenario, TeamConfig(time_limit=20.0), out=tmp_path)
    result = recorder.run("epistemic")
    times = [record.time for record in recorder.records]
    assert times[-1] == result.mission_time == 20.0
    assert any(record.events for record in recorder.records)
    assert {1.0, 2.0, 19.0} <= set(times)
    marks = recorder.marks()
    assert marks["failure"] == [14.0]


def test_the_sweep_figure_has_a_title(saved, tmp_path):
    rows = [{"map": k, "method": m, "failures": 0, "robots": 2, "comm_range": 10.0,
             "mission_time": 100.0 + k} for k in range(3) for m in ("epistemic", "ideal")]
    save_sweep_comparison(rows, tmp_path / "comparison.png")
    (figure,) = saved
    assert figure._suptitle.get_text().startswith("Mission time by method: 3 maps")
