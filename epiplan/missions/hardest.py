"""The failure schedule that hurts a method most on a map, searched by Hypothesis.

Hypothesis draws which robot fails, when (in the failure window) and to which slower behaviour,
runs the mission, and steers its search with ``target(mission_time)`` toward the longest
missions, for at most ``missions`` runs. The map is the sweep's map ``index`` of root seed
``seed``, so the schedule found can be compared with the random ones of ``epiplan sweep``. The
search is seeded with the map's seed: it repeats exactly under the same Hypothesis release.

Run: ``python -m epiplan.missions.hardest [--seed 0] [--maps 5] [--missions 50]
[--method epistemic]`` (needs the ``testing`` extra for Hypothesis).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass

from epiplan.config import TeamConfig
from epiplan.extras import require
from epiplan.missions.grid import map_seed
from epiplan.sim.scenarios import (
    FAILURE_WINDOW,
    MapSettings,
    MissionScenario,
    ScheduledFailure,
    mission_scenario,
)

__all__ = ["Hardest", "hardest_failure"]


@dataclass(frozen=True)
class Hardest:
    """The longest mission found: its failure, its mission time and how many missions ran."""

    failure: ScheduledFailure
    mission_time: float
    complete: bool
    missions: int


def hardest_failure(config: TeamConfig, seed: int, method: str = "epistemic",
                    missions: int = 50, settings: MapSettings | None = None) -> Hardest:
    """Search one failure's robot, time and speed cap for the longest mission of ``method`` on
    the map of ``seed`` (drawn with ``settings``), within ``missions`` runs (Hypothesis,
    targeted at mission time)."""
    hypothesis = require("hypothesis", "testing", "epiplan.missions.hardest")
    strategies = require("hypothesis.strategies", "testing", "epiplan.missions.hardest")
    from epiplan.missions.mission import run_mission

    base = mission_scenario(seed, config.robots, 0, config.behaviour_speeds, settings)
    worst: list[Hardest] = []
    count = [0]

    @hypothesis.seed(seed)  # the same search on the same map, for a given Hypothesis release
    @hypothesis.settings(max_examples=missions, deadline=None, database=None,
                         phases=[hypothesis.Phase.generate, hypothesis.Phase.target],
                         suppress_health_check=list(hypothesis.HealthCheck))
    @hypothesis.given(robot=strategies.integers(1, config.robots),
                      time=strategies.floats(*FAILURE_WINDOW).map(lambda t: round(t, 2)),
                      cap=strategies.sampled_from(config.behaviour_speeds[1:]))
    def run(robot: int, time: float, cap: float) -> None:
        if count[0] >= missions:
            return
        count[0] += 1
        failure = ScheduledFailure(time, robot, cap)
        result = run_mission(config, MissionScenario(base.map, (failure,)), method)
        hypothesis.target(result.mission_time, label="mission time")
        if not worst or result.mission_time > worst[0].mission_time:
            worst[:] = [Hardest(failure, result.mission_time, result.complete, 0)]

    run()
    found = worst[0]
    return Hardest(found.failure, found.mission_time, found.complete, count[0])


def main(argv: Sequence[str] | None = None) -> int:
    """Print the hardest failure found on each of the first ``--maps`` maps, and the other
    methods' mission times under that same failure."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--maps", type=int, default=5)
    parser.add_argument("--missions", type=int, default=50, help="missions per map")
    parser.add_argument("--method", default="epistemic")
    parser.add_argument("--robots", type=int, default=2)
    args = parser.parse_args(argv)
    from epiplan.missions.mission import run_mission

    config = TeamConfig(robots=args.robots)
    others = [m for m in ("epistemic", "connected", "ideal") if m != args.method]
    print(f"map  seed        robot  time s  speed cap  {args.method + ' s':>12}  complete  "
          f"missions  " + "  ".join(f"{m + ' s':>11}" for m in others))
    for index in range(args.maps):
        seed = map_seed(args.seed, index)
        found = hardest_failure(config, seed, args.method, args.missions)
        scenario = mission_scenario(seed, config.robots, 0, config.behaviour_speeds)
        scenario = MissionScenario(scenario.map, (found.failure,))
        times = [run_mission(config, scenario, m).mission_time for m in others]
        print(f"{index:<4} {seed:<11} A{found.failure.robot:<5} {found.failure.time:>6g} "
              f"{found.failure.speed_cap:>10g} {found.mission_time:>12g} "
              f"{str(found.complete).lower():>9} {found.missions:>9}  "
              + "  ".join(f"{t:>11g}" for t in times), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
