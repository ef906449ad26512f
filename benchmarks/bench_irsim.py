"""The planner inside IR-SIM against the builtin simulator on the same scenarios: mission time,
completion, collisions, consensus violations and wall time of each, and the ratio of the mission
times (IR-SIM / builtin). The lidar and motion models differ (IR-SIM integrates the unicycle by
Euler steps and casts its own rays), so the missions part ways; a broken mission would show as
incomplete, colliding or disagreeing.

Run: ``python benchmarks/bench_irsim.py [--seeds 0 1 2 3 4] [--failures 1] [--robots 2]``
(default 50 m maps of the paper's sweep; needs the ``irsim`` extra).
"""

from __future__ import annotations

import argparse
import statistics
import sys

from epiplan.config import TeamConfig
from epiplan.irsim_bridge import run_irsim_mission
from epiplan.missions import run_mission
from epiplan.sim.scenarios import mission_scenario


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--failures", type=int, default=1)
    parser.add_argument("--robots", type=int, default=2)
    parser.add_argument("--method", default="epistemic")
    args = parser.parse_args()
    config = TeamConfig(robots=args.robots)
    print("| seed | builtin (s) | IR-SIM (s) | ratio | complete | collisions | violations | "
          "wall builtin / IR-SIM (s) |")
    print("|---|---|---|---|---|---|---|---|")
    ratios = []
    for seed in args.seeds:
        scenario = mission_scenario(seed, args.robots, args.failures, config.behaviour_speeds)
        ours = run_mission(config, scenario, args.method, seed)
        theirs = run_irsim_mission(config, scenario, args.method, seed)
        ratio = theirs.mission_time / ours.mission_time
        ratios.append(ratio)
        print(f"| {seed} | {ours.mission_time:g} | {theirs.mission_time:g} | {ratio:.2f} | "
              f"{ours.complete} / {theirs.complete} | {ours.collisions} / {theirs.collisions} "
              f"| {ours.consensus_violations} / {theirs.consensus_violations} | "
              f"{ours.wall_seconds:.1f} / {theirs.wall_seconds:.1f} |", flush=True)
    print(f"median ratio IR-SIM / builtin: {statistics.median(ratios):.2f} "
          f"(range {min(ratios):.2f}-{max(ratios):.2f}, {len(ratios)} maps)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
