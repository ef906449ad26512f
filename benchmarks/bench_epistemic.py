"""The epistemic layer's costs, per robot: each event of a typical period apart, and each
decision query, for teams of 2, 3, 5 and 8 robots with 3 behaviours.

The timeline: the team separates (every robot applies "anyone may fail unseen"), the last robot
fails to its second particle (only that robot updates), the first particles meet without it
(every robot applies the meeting a_0, revision, the advance a_1 and "anyone may fail unseen"
again), the first robot fails to its third particle, and two more meetings bring the team
together (the last one resets). For each event: the worlds of a robot's model after it
(contracted), and the median wall time of one robot's update (product, revision, submodel,
contraction and renaming included). For decisions: the median time of ``decisions()`` on a
fresh checker (every K/B query of one robot: its particle, its anchor, its beliefs about each
teammate and what it believes each believes about it), and of one ``K_Ai`` query; and the
meeting a_0 alone (its event model built from the robot's model, the update and settling), the
part the paper's meeting is.

Then group events, bounded models (the default) against whole ones: the worlds of the largest
robot model after a group talk and a meeting its outsider misses (the yardstick of 4 Nb^N), and
the median time of one member's update for the talk and for the parting; and three robots
through ten cycles (a cycle: talk, then part, for each of the pairs {1,2}, {2,3}, {1,3}), the
models' sizes after each cycle.

Run: ``python benchmarks/bench_epistemic.py [--repeats N] [--robots 2 3 5 8] [--groups 3 4 5]
[--cycles 10]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_milliseconds

from epiplan.epistemic import (
    Communication,
    Failure,
    Meeting,
    PaperStrategy,
    Parting,
    Separation,
    Team,
    meeting_event,
)
from epiplan.epistemic.events import meeting_name
from epiplan.epistemic.state import apply_event
from epiplan.epistemic.strategy import PAPER_STRATEGY, queries
from epiplan.errors import EpiplanError


def timeline(n_robots: int) -> list:
    """The benchmark's events for a team of ``n_robots``."""
    return [Separation(), Failure(n_robots, 1.0), Meeting(), Failure(1, 0.5), Meeting(),
            Meeting()]


def robot_update(team: Team, event):
    """One robot's update for ``event`` (robot 1's, or the failing robot's) as a callable, the
    team after the event, and the worlds of that robot's model after it."""
    robot = event.robot if isinstance(event, Failure) else 1
    state = team.state(robot)
    after = team.apply(event)
    if isinstance(event, Failure):
        def act():
            return state.failed(event.speed_cap)
    elif isinstance(event, Separation):
        def act():
            return state.separated()
    else:
        tracks, anchor = team.true_tracks(), team.true_anchor()
        present = {j for j in team.shape.robots if tracks[j] == anchor} - set(event.absent)

        def act():
            if robot in present:
                return state.met(True, present - {robot})
            return state.met(False)
    return act, after, after.state(robot).model.n_worlds


WHOLE = PaperStrategy(bounded_models=False)


def group_talk(n_robots: int, repeats: int) -> None:
    """A talk of {1, 2}, then a meeting robot 3 misses: sizes and member update times, for
    bounded and whole models."""
    talk = Communication({1, 2})
    for strategy in (PAPER_STRATEGY, WHOLE):
        team = Team.start(n_robots, strategy=strategy).apply(Separation())
        member = team.state(1)
        tracks = {j: team.state(j).tracked for j in (1, 2)}
        talk_ms = median_milliseconds(lambda m=member, t=tracks: m.communicated({1, 2}, t),
                                      repeats)
        talked = team.apply(talk)
        in_group = talked.state(1)
        part_ms = median_milliseconds(lambda m=in_group: m.parted(), repeats)
        met = talked.apply(Meeting({3}))
        largest = max(size for who, size in met.model_sizes().items() if who != "observer")
        kind = "bounded" if strategy is PAPER_STRATEGY else "whole"
        print(f"{n_robots:>6} {'talk {1,2}, meeting without A3 (' + kind + ')':<44} "
              f"{largest:>7} {largest / 3 ** n_robots:>6.2f} x Nb^N  talk {talk_ms:7.2f} ms, "
              f"parting {part_ms:7.2f} ms")


def cycles(count: int) -> None:
    """Three robots through ``count`` talk-and-part cycles: model sizes after each."""
    for strategy in (PAPER_STRATEGY, WHOLE):
        team = Team.start(3, strategy=strategy).apply(Separation())
        sizes: list[int | str] = []
        for _ in range(count):
            try:
                for pair in ({1, 2}, {2, 3}, {1, 3}):
                    team = team.apply(Communication(pair)).apply(Parting(pair))
            except EpiplanError:  # whole models outgrow del_core's size budget
                sizes.append("over the size budget")
                break
            sizes.append(max(team.state(j).model.size for j in (1, 2, 3)))
        kind = "bounded" if strategy is PAPER_STRATEGY else "whole"
        print(f"{3:>6} {kind + ' models, largest after each cycle':<44} {sizes}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--robots", type=int, nargs="+", default=[2, 3, 5, 8])
    parser.add_argument("--groups", type=int, nargs="*", default=[3, 4, 5])
    parser.add_argument("--cycles", type=int, default=10)
    args = parser.parse_args(argv)
    print(f"{'robots':>6} {'event':<34} {'worlds':>7} {'ms/robot':>9}")
    for n in args.robots:
        team = Team.start(n)
        per_event = []
        first_meeting = team.apply(Separation()).apply(Failure(n, 1.0))
        before = first_meeting.state(1)
        seen = set(range(1, n))

        def meeting_alone(before=before, seen=seen):
            event = meeting_event(before.shape, 1, before.model)
            return apply_event(before.model, event, [meeting_name(seen)], before.shape,
                               PAPER_STRATEGY, what="a_0")
        for event in timeline(n):
            act, after, worlds = robot_update(team, event)
            repeats = args.repeats if n < 8 or not isinstance(event, Meeting) else 1
            ms = median_milliseconds(act, repeats)
            per_event.append(ms)
            print(f"{n:>6} {event!s:<34} {worlds:>7} {ms:>9.2f}")
            if isinstance(event, Meeting) and worlds > 1:
                decided = after
            team = after
        state = decided.state(1)

        def decide(state=state):
            return replace(state).decisions()

        decision_ms = median_milliseconds(decide, args.repeats * 4)
        one = queries(state.shape, 1).own[2]

        def query(state=state, one=one):
            return replace(state).holds(one)

        print(f"{n:>6} {'decisions() (all queries, fresh)':<34} {state.model.n_worlds:>7} "
              f"{decision_ms:>9.3f}")
        print(f"{n:>6} {'one K_A1 query (fresh checker)':<34} {state.model.n_worlds:>7} "
              f"{median_milliseconds(query, args.repeats * 4):>9.3f}")
        print(f"{n:>6} {'a_0 alone (first meeting)':<34} {before.model.n_worlds:>7} "
              f"{median_milliseconds(meeting_alone, args.repeats):>9.2f}")
        print(f"{n:>6} {'median over the events':<34} {'':>7} "
              f"{statistics.median(per_event):>9.2f}")
    print(f"\n{'robots':>6} {'group events':<44} {'worlds':>7}")
    for n in args.groups:
        group_talk(n, args.repeats)
    if args.cycles:
        cycles(args.cycles)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
