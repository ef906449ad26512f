"""Property-based verification of the consensus strategy (the layer's headline use), with the
strategies and properties that :mod:`epiplan.testing` exports for users' own strategies. (The
deliberately wrong strategy whose failure Hypothesis finds and shrinks is docs/verify.md's
example, run by tests/test_docs.py.)"""

from __future__ import annotations

import time

import pytest
from hypothesis import HealthCheck, given, settings

from epiplan.epistemic.strategy import PaperStrategy
from epiplan.epistemic.team import Communication, Team
from epiplan.testing import (
    consensus_violations,
    exact_robots,
    frame_violations,
    group_knowledge_violations,
    privacy_violations,
    rendezvous_violations,
    runs,
)


def all_violations(run) -> list[str]:
    """Every property, after every event of the run."""
    found = rendezvous_violations(run)
    for k, (event, team) in enumerate(zip(run.events, run.teams, strict=True)):
        found += consensus_violations(team) + frame_violations(team)
        found += privacy_violations(team, exact_robots(run, k))
        if isinstance(event, Communication) and not team.connected:
            found += group_knowledge_violations(team, sorted(event.group))
    return found


@settings(max_examples=40, suppress_health_check=[HealthCheck.too_slow])
@given(runs(max_robots=4, max_behaviours=3, max_events=10))
def test_consensus_rendezvous_group_knowledge_and_privacy_hold(run):
    assert all_violations(run) == []


WHOLE = PaperStrategy(bounded_models=False)


@settings(max_examples=25, suppress_health_check=[HealthCheck.too_slow])
@given(runs(max_robots=4, max_behaviours=3, max_events=10, strategy=WHOLE))
def test_whole_models_keep_every_property_and_their_frames(run):
    assert all_violations(run) == []


@settings(max_examples=25, suppress_health_check=[HealthCheck.too_slow])
@given(runs(max_robots=4, max_behaviours=3, max_events=12))
def test_bounded_models_decide_as_whole_models_do(run):
    """The bounded models (the default) and whole models give every robot the same decisions
    after every event: the contraction to the decisions' depth loses nothing they read."""
    whole = Team.start(run.start.shape.n_robots, run.start.states[0].speeds[0], WHOLE)
    for event, team in zip(run.events, run.teams, strict=True):
        whole = whole.apply(event)
        assert [s.decisions() for s in team.states] == [s.decisions() for s in whole.states]
        assert team.true_tracks() == whole.true_tracks()


#: The documented bound on a robot's bounded model (docs/epistemic.md): Nb^N worlds without
#: group talk, 4 Nb^N with it.
def size_bound(shape, talked: bool) -> int:
    return (4 if talked else 1) * shape.n_behaviours ** shape.n_robots


@settings(max_examples=20, suppress_health_check=[HealthCheck.too_slow])
@given(runs(min_robots=2, max_robots=5, max_behaviours=3, max_events=14))
def test_robot_models_stay_within_the_documented_bound(run):
    talked = False
    for event, team in zip(run.events, run.teams, strict=True):
        talked |= isinstance(event, Communication)
        bound = size_bound(team.shape, talked)
        for name, size in team.model_sizes().items():
            assert name == "observer" or size <= bound, (name, size, bound)


@settings(max_examples=25, suppress_health_check=[HealthCheck.too_slow])
@given(runs(max_robots=4, max_behaviours=3, max_events=10, communications=False))
def test_without_communication_every_model_is_the_observer_s_seen_from_its_robot(run):
    for team in run.teams:
        assert privacy_violations(team) == []


@pytest.mark.slow
def test_ten_thousand_timelines(capsys):
    """The slow sweep: 10,000 timelines over 2-4 robots (``pytest -m slow``)."""
    started = time.perf_counter()
    checked = []

    @settings(max_examples=10_000, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(runs(max_robots=4, max_behaviours=3, max_events=10))
    def sweep(run):
        checked.append(len(run.events))
        assert all_violations(run) == []

    sweep()
    with capsys.disabled():
        print(f"\n{len(checked)} timelines, {sum(checked)} events, "
              f"{time.perf_counter() - started:.0f} s")
