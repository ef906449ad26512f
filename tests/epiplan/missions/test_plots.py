"""Pictures of a mission: snapshots, coverage curves and animations are complete files of the
right kind, and a snapshot shows the anchor line green while the team is connected, red not."""

import dataclasses
import sys

import numpy as np
import pytest
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

from epiplan.errors import MissingExtraError
from epiplan.missions import plots
from epiplan.missions.mission import run_mission
from epiplan.planner import TeamConfig
from epiplan.sim.scenarios import mission_scenario

CONFIG = TeamConfig(time_limit=8.0)


@pytest.fixture(scope="module")
def mission():
    """A short mission (8 s, 32 steps) of seed 1: its step records, scenario and result."""
    records = []
    result = run_mission(CONFIG, None, "epistemic", seed=1, on_step=records.append)
    return records, mission_scenario(1, 2, 0), result


def anchor_colour(ax):
    (line,) = [line for line in ax.lines if line.get_gid() == "anchor-line"]
    return to_hex(line.get_color())


def test_the_short_mission_has_records_with_particles_and_anchors(mission):
    records, _, _ = mission
    assert len(records) > 8
    assert records[-1].particles and records[-1].anchors[0] is not None


def test_draw_snapshot_adds_artists_and_colours_the_anchor_line(mission):
    records, scenario, _ = mission
    record = records[len(records) // 2]
    for connected, colour in ((True, plots.CONNECTED_COLOUR), (False, plots.DISCONNECTED_COLOUR)):
        ax = Figure().add_subplot()
        plots.draw_snapshot(ax, dataclasses.replace(record, connected=connected), scenario, CONFIG)
        assert len(ax.patches) + len(ax.lines) + len(ax.collections) > 0
        assert len(ax.images) == 2  # the map, and the unknown cells over the true outlines
        assert anchor_colour(ax) == colour
        assert ax.get_xlim() == (0.0, scenario.world.width)
        assert ax.get_ylim() == (0.0, scenario.world.height)
        assert ax.get_title() == f"t = {round(record.time, 2):g} s"
    assert plots.CONNECTED_COLOUR != plots.DISCONNECTED_COLOUR


def test_draw_snapshot_without_anchor_draws_no_anchor_line_and_keeps_a_given_title(mission):
    records, scenario, _ = mission
    record = dataclasses.replace(records[0], anchors=(None,) * len(records[0].anchors))
    ax = Figure().add_subplot()
    plots.draw_snapshot(ax, record, scenario, CONFIG, title="start")
    assert not [line for line in ax.lines if line.get_gid() == "anchor-line"]
    assert ax.get_title() == "start"


def test_save_snapshots_writes_png_and_svg(mission, tmp_path):
    records, scenario, _ = mission
    plots.save_snapshots(records, scenario, CONFIG, tmp_path / "snapshots.png")
    assert (tmp_path / "snapshots.png").read_bytes().startswith(b"\x89PNG")
    plots.save_snapshots(records, scenario, CONFIG, str(tmp_path / "snapshots.svg"), panels=2)
    assert "<svg" in (tmp_path / "snapshots.svg").read_text(encoding="utf-8")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["snapshots.png", "snapshots.svg"]


def test_snapshots_at_given_times_show_the_nearest_records_with_their_titles(mission, tmp_path,
                                                                            monkeypatch):
    records, scenario, _ = mission
    drawn = []
    monkeypatch.setattr(plots, "draw_snapshot",
                        lambda ax, record, *rest: drawn.append((record.time, rest[2])))
    wanted = (records[1].time + 0.01, records[-1].time)
    plots.save_snapshots(records, scenario, CONFIG, tmp_path / "events.png", times=wanted,
                         titles=("a meeting", "the end"))
    assert drawn == [(records[1].time, "a meeting"), (records[-1].time, "the end")]
    with pytest.raises(plots.PlotError, match="2 panels but 1 titles"):
        plots.save_snapshots(records, scenario, CONFIG, tmp_path / "x.png", times=wanted,
                             titles=("one",))


def test_save_snapshots_refuses_bad_requests_before_writing(mission, tmp_path):
    records, scenario, _ = mission
    for path, given, panels in ((tmp_path / "a.jpeg", records, 4),
                                (tmp_path / "a", records, 4),
                                (tmp_path / "a.png", [], 4),
                                (tmp_path / "a.png", records, 0)):
        with pytest.raises(plots.PlotError):
            plots.save_snapshots(given, scenario, CONFIG, path, panels=panels)
    assert not list(tmp_path.iterdir())


def test_evenly_spaced_panels_run_from_the_first_record_to_the_last():
    assert plots._evenly_spaced(32, 4) == [0, 10, 21, 31]
    assert plots._evenly_spaced(3, 4) == [0, 1, 2]
    assert plots._evenly_spaced(1, 4) == [0]


def test_save_coverage_plot_with_two_curves_and_a_goal(mission, tmp_path):
    _, _, result = mission
    curves = {"epistemic": result.coverage_curve, "straight line": [(0.0, 0.0), (8.0, 0.5)]}
    plots.save_coverage_plot(curves, tmp_path / "coverage.png", goal=CONFIG.coverage_goal)
    assert (tmp_path / "coverage.png").read_bytes().startswith(b"\x89PNG")
    plots.save_coverage_plot(curves, tmp_path / "coverage.svg")
    assert "<svg" in (tmp_path / "coverage.svg").read_text(encoding="utf-8")


def test_save_animation_writes_a_gif_840_px_wide_with_a_frame_a_second(mission, tmp_path,
                                                                         capsys):
    records, scenario, _ = mission
    short = records[:9]  # 0.25 s to 2.25 s
    plots.save_animation(short, scenario, CONFIG, tmp_path / "mission.gif", fps=5,
                         title="a title", progress=True)
    data = (tmp_path / "mission.gif").read_bytes()
    assert data.startswith(b"GIF8")
    from PIL import Image

    with Image.open(tmp_path / "mission.gif") as image:
        assert image.n_frames == 4  # 0.25 s, 1 s, 2 s and the last record
        assert image.size[0] >= 800
    # no bar when standard error is not a terminal: one line
    assert capsys.readouterr().err == f"writing {tmp_path / 'mission.gif'}: 4 frames\n"
    with pytest.raises(plots.PlotError):
        plots.save_animation(short, scenario, CONFIG, tmp_path / "mission.png")


def test_saving_leaves_pyplot_alone(mission, tmp_path):
    import matplotlib
    import matplotlib.pyplot as plt

    backend, figures = matplotlib.get_backend(), plt.get_fignums()
    records, scenario, _ = mission
    plots.save_snapshots(records[:2], scenario, CONFIG, tmp_path / "s.png", panels=2)
    assert matplotlib.get_backend() == backend
    assert plt.get_fignums() == figures


def test_without_matplotlib_the_error_names_the_render_extra(mission, monkeypatch):
    records, scenario, _ = mission
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(MissingExtraError, match=r"epiplan\[render\]"):
        plots.draw_snapshot(None, records[0], scenario, CONFIG)


def test_map_image_colours_the_cell_states():
    image = plots.map_image(np.array([[0, 1, 2]], dtype=np.int8))
    free, occupied, unknown = image[0]
    assert free.tolist() == [1.0, 1.0, 1.0]
    assert occupied.max() < unknown.min() < free.min()
