"""Calibration of the planner's free choices on seeds kept apart from any reported result.

For each setting tried (the rendezvous pull, the GAP reading, the particle speed factor kappa
and the rendezvous threshold tau), the epistemic method runs the paper's 2-robot missions on the
calibration seeds (100 onward by default; reported results use other seeds) and the script
prints the median mission time, its quartiles, the missions completed and the paired median
difference to the current default (each mission's time is listed first; * marks a mission
incomplete at the time limit). The default is the setting with the lowest median mission time.

Run: ``python benchmarks/calibrate_planner.py [--seeds 10] [--first-seed 100] [--failures 1]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics

import numpy as np

from epiplan.missions.mission import run_mission
from epiplan.planner import TeamConfig
from epiplan.sim.scenarios import mission_scenario

SETTINGS = {
    "rendezvous_pull": ("geodesic", "straight"),
    "gap_reading": ("paper", "behaviour"),
    "particle_speed_factor": (0.8, 0.9, 1.0),
    "rendezvous_threshold": (20.0, 40.0, 80.0),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=100)
    parser.add_argument("--failures", type=int, default=1)
    parser.add_argument("--robots", type=int, default=2)
    parser.add_argument("--method", default="epistemic")
    parser.add_argument("--only", choices=sorted(SETTINGS), help="calibrate one setting")
    args = parser.parse_args()
    base = TeamConfig(robots=args.robots)
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    scenarios = [mission_scenario(s, args.robots, args.failures, base.behaviour_speeds)
                 for s in seeds]
    print(f"seeds {seeds.start}..{seeds.stop - 1}, {args.robots} robots, {args.failures} "
          f"failure(s), method {args.method}")
    print(f"{'setting':<22} {'value':>9} {'median s':>9} {'q1':>7} {'q3':>7} {'complete':>8} "
          f"{'paired diff':>11}")
    runs: dict[TeamConfig, list] = {}  # the default configuration runs once for all settings
    for name, values in SETTINGS.items():
        if args.only and name != args.only:
            continue
        default = getattr(base, name)
        times = {}
        for value in values:
            config = dataclasses.replace(base, **{name: value})
            if config not in runs:
                runs[config] = [run_mission(config, scenario, args.method)
                                for scenario in scenarios]
            results = runs[config]
            print(f"{name} = {value!s}: " + " ".join(
                f"{seed}:{r.mission_time:g}{'' if r.complete else '*'}"
                for seed, r in zip(seeds, results, strict=True)), flush=True)
            times[value] = np.array([r.mission_time for r in results])
            q1, q3 = np.percentile(times[value], [25, 75])
            done = sum(r.complete for r in results)
            diff = "" if value == default or default not in times else \
                f"{statistics.median(times[value] - times[default]):+.2f}"
            print(f"{name:<22} {value!s:>9} {statistics.median(times[value]):>9.2f} {q1:>7.1f} "
                  f"{q3:>7.1f} {done:>5}/{len(results)} {diff:>11}", flush=True)
        if default in times:
            for value in values:
                if value != default and value in times:
                    diff = statistics.median(times[value] - times[default])
                    print(f"{name:<22} {value!s:>9} paired median difference to {default}: "
                          f"{diff:+.2f} s")


if __name__ == "__main__":
    main()
