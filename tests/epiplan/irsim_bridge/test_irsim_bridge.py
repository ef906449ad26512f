"""The planner inside IR-SIM: the scenario translated, scans like the builtin lidar's, a mission
with a failure completed with no collision, and no part of the builtin simulator used."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from epiplan.cli import main
from epiplan.config import TeamConfig
from epiplan.errors import MissingExtraError
from epiplan.irsim_bridge import IrsimTeam, irsim_world, run_irsim_mission
from epiplan.missions import run_mission
from epiplan.missions.recording import MissionRecorder
from epiplan.sim.lidar import LidarSettings, simulate_lidar
from epiplan.sim.scenarios import MapSettings, mission_scenario, save_scenario

SMALL = MapSettings(width=20.0, height=20.0, max_obstacles=6)


def small_scenario(seed: int = 2, failures: int = 1):
    return mission_scenario(seed, 2, failures, TeamConfig().behaviour_speeds, SMALL,
                            window=(5.0, 20.0))


def test_the_scenario_becomes_irsim_obstacles_robots_and_lidars():
    scenario, config = small_scenario(), TeamConfig()
    description = irsim_world(scenario, config)
    assert yaml.safe_load(yaml.safe_dump(description)) == description
    world = scenario.world
    assert len(description["obstacle"]) == len(world.circles) + len(world.polygons) + 4
    team = IrsimTeam(config, scenario, "epistemic")
    assert np.allclose(team.poses, scenario.starts)
    assert team.caps.tolist() == [config.max_speed] * 2
    for robot in team.robots:
        lidar = robot.sensors[0]
        assert robot.shape == "circle" and math.isclose(robot.radius, config.robot_radius)
        assert (lidar.range_max, lidar.number) == (config.lidar_range, config.lidar_beams)
        assert np.allclose(np.diff(lidar.angle_list), 2 * math.pi / config.lidar_beams)
    circles = [o for o in team.env.obstacle_list if o.shape == "circle"]
    assert sorted(round(o.geometry.area, 1) for o in circles) == sorted(
        round(math.pi * r * r, 1) for r in world.circles[:, 2])


def test_an_irsim_scan_sees_what_the_builtin_lidar_sees():
    scenario, config = small_scenario(), TeamConfig()
    team = IrsimTeam(config, scenario, "epistemic")
    pose = np.array([1.0, 1.5, 0.3])  # near two walls
    team.robots[0].set_state(pose.reshape(3, 1))
    team.robots[0].sensor_step()
    _, observations = team.sense(0.0)
    ours = simulate_lidar(scenario.world, pose, LidarSettings(config.lidar_range,
                                                              config.lidar_beams))
    assert observations[0].hits.sum() > 100
    assert abs(int(observations[0].hits.sum()) - int(ours.hits.sum())) <= 4
    theirs = np.linalg.norm(observations[0].endpoints - pose[:2], axis=1)
    assert np.isclose(np.median(theirs), np.median(ours.distances), atol=0.05)


def test_a_mission_with_a_failure_completes_in_irsim_without_collision():
    scenario, config = small_scenario(), TeamConfig(time_limit=150.0)
    steps = []
    irsim = run_irsim_mission(config, scenario, on_step=steps.append)
    builtin = run_mission(config, scenario)
    assert irsim.complete and builtin.complete
    assert irsim.collisions == 0 and irsim.consensus_violations == 0
    assert irsim.failures == 1 and irsim.rendezvous >= 1
    failed = scenario.failures[0]
    assert any(f"A{failed.robot} fails" in event for record in steps for event in record.events)
    ratio = irsim.mission_time / builtin.mission_time
    print(f"IR-SIM {irsim.mission_time:g} s, builtin {builtin.mission_time:g} s: {ratio:.2f}")
    assert 0.5 < ratio < 2.0


BLOCKED = ("epiplan.sim.lidar", "epiplan.sim.truth", "epiplan.sim.env",
           "epiplan.missions.mission")


def test_the_bridge_uses_nothing_of_the_builtin_simulator():
    """IR-SIM's mission runs with the builtin lidar, truth, env and driver unimportable and
    every query of the builtin world raising."""
    code = f"""
import sys
for name in {BLOCKED!r}:
    sys.modules[name] = None
from epiplan.config import TeamConfig
from epiplan.sim.scenarios import MapSettings, mission_scenario
from epiplan.sim.world import World
scenario = mission_scenario(2, 2, 1, (2.0, 1.0, 0.5), MapSettings(width=20.0, height=20.0,
                            max_obstacles=6), window=(5.0, 20.0))
def refuse(*args, **kwargs):
    raise AssertionError("the builtin world was queried")
for query in ("in_obstacle", "in_bounds", "clearance", "collides", "cast_rays",
              "line_of_sight", "occupied_cells"):
    setattr(World, query, refuse)
from epiplan.irsim_bridge import run_irsim_mission
result = run_irsim_mission(TeamConfig(time_limit=20.0), scenario)
print(result.steps, result.collisions, sorted(n for n in {BLOCKED!r} if sys.modules[n]))
"""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["80", "0", "[]"]


def test_simulate_runs_in_irsim_from_the_command_line(tmp_path, capsys):
    path = tmp_path / "small.json"
    save_scenario(small_scenario(), path)
    config = tmp_path / "short.toml"
    config.write_text("time_limit = 20.0\n")
    status = main(["simulate", "--simulator", "irsim", "--scenario", str(path), "--config",
                   str(config), "--json"])
    out = capsys.readouterr().out
    assert status == 0
    values = json.loads(out)  # IR-SIM's import chatter kept off standard output
    assert values["steps"] == 80 and values["collisions"] == 0
    status = main(["simulate", "--simulator", "irsim", "--scenario", str(path), "--config",
                   str(config), "--out", str(tmp_path / "pictures")])
    out = capsys.readouterr().out
    assert status == 0 and out.startswith("mission: epistemic in IR-SIM, 2 robots, 1 failure")
    assert (tmp_path / "pictures" / "snapshots.png").exists()


def test_irsim_missing_names_its_extra_before_anything_is_written(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "irsim", None)
    with pytest.raises(MissingExtraError, match=r"pip install 'epiplan\[irsim\]'"):
        MissionRecorder(small_scenario(), TeamConfig(), simulator="irsim")
    out = tmp_path / "out"
    assert main(["simulate", "--simulator", "irsim", "--out", str(out)]) == 2
    assert "epiplan[irsim]" in capsys.readouterr().err and not out.exists()
