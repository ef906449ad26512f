"""Paper-scale missions: wall time per method, steps per second, mission time against the
physical bound, and where the time goes.

For each team size and method, missions on the paper's 50 m x 50 m random maps (seeds 0..N-1,
one failure each): the median wall time, steps per second, the median mission time (simulated
seconds) and that median as a multiple of the physical bound free area / (2 r v N), with r the
lidar range, v the top speed and N the robots (the time to sweep every free cell once with no
overlap). ``--profile`` adds the ten costliest functions of one epistemic mission.

Run: ``python benchmarks/bench_missions.py [--seeds 3] [--robots 2 3 5] [--profile]``.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import statistics
import time

from epiplan.missions.mission import run_mission
from epiplan.planner import TeamConfig
from epiplan.sim.scenarios import mission_scenario
from epiplan.sim.truth import reachable_cells


def physical_bound(config: TeamConfig, free_cells: int) -> float:
    """Seconds for the team to sweep the free area once: area / (2 r v N)."""
    area = free_cells * config.map_resolution ** 2
    return area / (2 * config.lidar_range * config.max_speed * config.robots)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--robots", type=int, nargs="+", default=[2, 3, 5])
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    print(f"{'robots':>6} {'method':<10} {'wall s (median)':>15} {'steps/s':>8} "
          f"{'mission s (median)':>18} {'x bound':>8} {'complete':>8}")
    for robots in args.robots:
        config = TeamConfig(robots=robots)
        for method in ("epistemic", "connected", "ideal"):
            walls, rates, times, ratios, done = [], [], [], [], 0
            for seed in range(args.seeds):
                scenario = mission_scenario(seed, robots, 1, config.behaviour_speeds)
                started = time.perf_counter()
                result = run_mission(config, scenario, method)
                wall = time.perf_counter() - started
                walls.append(wall)
                rates.append(result.steps / wall)
                times.append(result.mission_time)
                bound = physical_bound(config, int(reachable_cells(scenario, config).sum()))
                ratios.append(result.mission_time / bound)
                done += result.complete
            print(f"{robots:>6} {method:<10} {statistics.median(walls):>15.1f} "
                  f"{statistics.median(rates):>8.0f} {statistics.median(times):>18.1f} "
                  f"{statistics.median(ratios):>8.2f} {done:>5}/{args.seeds}", flush=True)
    if args.profile:
        config = TeamConfig()
        profile = cProfile.Profile()
        profile.runcall(run_mission, config, mission_scenario(0, 2, 1), "epistemic")
        stream = io.StringIO()
        pstats.Stats(profile, stream=stream).sort_stats("tottime").print_stats(10)
        print(stream.getvalue())


if __name__ == "__main__":
    main()
