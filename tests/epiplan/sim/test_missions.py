"""End-to-end missions on small maps: every method and failure scenario completes, with every
task done, a rendezvous, no collision and no consensus violation; runs are reproducible."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest

from epiplan.planner import RobotPlanner, TeamConfig
from epiplan.missions.mission import StepRecord, run_mission
from epiplan.sim.scenarios import MapSettings, MissionScenario, Scenario, mission_scenario
from epiplan.sim.world import World

SMALL = MapSettings(width=20.0, height=20.0, min_obstacles=2, max_obstacles=3, min_tasks=1,
                    max_tasks=2, max_obstacle_size=2.0, start_margin=3.0)
CONFIG = TeamConfig(time_limit=300.0)


def small(seed: int, failures: int, robots: int = 2) -> MissionScenario:
    return mission_scenario(seed, robots, failures, settings=SMALL, window=(2.0, 12.0))


def run(scenario: MissionScenario, method: str, config: TeamConfig = CONFIG, **options):
    records: list[StepRecord] = []
    result = run_mission(config, scenario, method, on_step=records.append, **options)
    return result, tuple(records)


@functools.cache
def small_run(seed: int, failures: int, method: str, use_cache: bool = True):
    """One run of ``small(seed, failures)`` with CONFIG, shared by the tests that read it."""
    return run(small(seed, failures), method, use_cache=use_cache)


@pytest.mark.parametrize("failures", [0, 1, 2])
@pytest.mark.parametrize("method", ["epistemic", "connected", "ideal"])
def test_every_method_completes_the_mission(method, failures):
    # The epistemic team runs without the particle cache, as the tests of its particles below
    # do, so that they share these runs; with the cache the results are the same (tested
    # below) and the other tests run with it.
    result, records = small_run(0, failures, method, use_cache=method != "epistemic")
    assert result.complete, result
    assert result.tasks_done == result.tasks_total >= 1
    assert result.coverage >= CONFIG.coverage_goal
    assert result.collisions == 0
    assert result.consensus_violations == 0
    assert result.failures == failures
    if method == "epistemic":
        assert result.rendezvous >= 1  # the team left range on purpose and met again
    if method == "connected":
        assert all(record.connected for record in records)  # the filter never lets go


def test_three_robots_with_a_failure():
    config = dataclasses.replace(CONFIG, robots=3)
    result, _ = run(small(1, 1, robots=3), "epistemic", config)
    assert result.complete and result.collisions == 0 and result.consensus_violations == 0


def test_same_seed_same_result_with_or_without_the_particle_cache():
    first, records = small_run(1, 1, "epistemic")
    again, _ = run(small(1, 1), "epistemic")
    uncached, plain = small_run(1, 1, "epistemic", use_cache=False)
    strip = {"wall_seconds": 0.0}
    assert dataclasses.replace(first, **strip) == dataclasses.replace(again, **strip)
    assert dataclasses.replace(first, **strip) == dataclasses.replace(uncached, **strip)
    assert all(np.array_equal(a.poses, b.poses) for a, b in zip(records, plain, strict=True))


def test_every_robot_computes_the_same_particles_without_a_cache():
    _, records = small_run(0, 2, "epistemic", use_cache=False)
    for record in records:
        for copy in record.particles[1:]:
            assert np.abs(copy - record.particles[0]).max() <= 1e-9
        assert len(set(record.anchors)) == 1


def test_robots_stay_near_their_particle_except_on_detours():
    """The empathy guarantee, measured: each robot is near every teammate's copy of the
    particle it tracks (the copies agree) except during task detours and while it catches up
    after going round an obstacle the particles do not know."""
    distances = []
    for seed in (0, 1):
        _, records = small_run(seed, 1, "epistemic", use_cache=False)
        for record in records:
            for i, track in enumerate(record.tracks):
                if record.detouring[i]:
                    continue
                for copy in record.particles:
                    distances.append(np.linalg.norm(record.poses[i, :2] - copy[i, track - 1]))
    assert np.median(distances) <= 1.0
    assert np.percentile(distances, 90) <= CONFIG.presence_distance


def test_the_planner_never_holds_the_ground_truth():
    """A planner is built without the world and holds no reference to it: the simulator may
    even swap its world after the start, and a planner sees only what the scans say."""
    scenario = small(0, 0)
    planner = RobotPlanner(CONFIG, 1, scenario.starts[0], 20.0, 20.0)
    truths = (World, Scenario, MissionScenario)

    def reaches_truth(value, depth=0) -> bool:
        if isinstance(value, truths):
            return True
        if depth > 3:
            return False
        children = (value.values() if isinstance(value, dict) else value
                    if isinstance(value, list | tuple | set | frozenset) else
                    vars(value).values() if hasattr(value, "__dict__") else ())
        return any(reaches_truth(child, depth + 1) for child in children)

    assert not reaches_truth(planner)
    swapped = MissionScenario(Scenario(World(20.0, 20.0), scenario.starts, scenario.tasks,
                                       scenario.seed), ())
    original, _ = run(scenario, "epistemic", dataclasses.replace(CONFIG, time_limit=10.0))
    emptied, _ = run(swapped, "epistemic", dataclasses.replace(CONFIG, time_limit=10.0))
    assert original.coverage != emptied.coverage  # what the planners do follows their scans


def test_a_mission_that_cannot_finish_is_incomplete_at_the_time_limit():
    result, _ = run(small(0, 0), "epistemic", dataclasses.replace(CONFIG, time_limit=5.0))
    assert not result.complete and result.mission_time == 5.0 and result.coverage < 0.99


def test_particles_do_not_meet_where_their_robots_cannot_hear_each_other():
    """At a 5 m range the authors' 7.5 m meeting distance fired at the very separation, robots
    present but out of range: the team concluded failures that never happened and spent every
    anchor within a second. Meetings are now within 3/4 of the range."""
    config = dataclasses.replace(CONFIG, communication_range=5.0, time_limit=8.0)
    _, records = run(small(0, 1), "epistemic", config)
    separated = [r.time for r in records if any("separation" in e for e in r.events)]
    meetings = [r.time for r in records if any("meeting" in e for e in r.events)]
    assert separated and meetings == []
    assert config.meeting_distance == 3.75 and CONFIG.meeting_distance == 7.5
