"""The geometry-free driver: what each robot learns from each event, the lag rule, groups,
resets, and clear errors for events that cannot happen."""

from __future__ import annotations

import pytest

from del_core import is_kd45
from epiplan.epistemic.state import EpistemicState, behaviour_speeds
from epiplan.epistemic.team import (
    Communication,
    Failure,
    Meeting,
    Parting,
    Reunion,
    Separation,
    Team,
)
from epiplan.errors import EpiplanError
from epiplan.testing import consensus_violations, group_knowledge_violations, privacy_violations


def _apart(n: int = 3, speeds=(2.0, 1.0, 0.5)) -> Team:
    return Team.start(n, speeds).apply(Separation())


def test_at_the_start_everything_is_common_knowledge():
    team = Team.start(3)
    state = team.state(2)
    assert state.model.n_worlds == 1
    decisions = state.decisions()
    assert (decisions.track, decisions.anchor) == (1, 1)
    assert decisions.believed == {1: 1, 3: 1} and decisions.believed_by == {1: 1, 3: 1}


def test_apart_a_robot_knows_itself_and_believes_the_others_on_their_anchor():
    state = _apart().state(1)
    assert state.holds("K_A1 track(A1, p11_1) & !K_A1 track(A2, p12_1) & B_A1 track(A2, p12_1)")
    assert state.holds("B_A1 B_A2 track(A1, p21_1) & K_A1 !K_A2 track(A1, p21_1)")


def test_an_unseen_failure_leaves_teammates_models_unchanged_and_exact():
    team = _apart()
    after = team.apply(Failure(2, speed_cap=0.5))
    assert after.state(1).model is team.state(1).model
    assert after.state(2).decisions().track == 3
    assert after.state(2).decisions().misjudged_by == (1, 3)
    assert privacy_violations(after) == []


def test_a_failure_a_robot_can_still_absorb_changes_nothing():
    team = _apart()
    after = team.apply(Failure(1, speed_cap=2.5))
    assert after.state(1) is team.state(1)
    assert after.caps[0] == 2.0


def test_a_robot_absent_from_its_particle_s_meeting_moves_on_to_the_next():
    team = _apart(2).apply(Meeting(absent={2}))
    assert team.true_tracks() == {1: 2, 2: 2} and not team.connected
    # after the advance both are on 2, and anyone may fail unseen again
    assert team.state(1).holds("K_A1 !track(A2, p12_1) & B_A1 track(A2, p12_2)")
    assert not team.state(1).holds("K_A1 track(A2, p12_2)")
    team = team.apply(Meeting())
    assert team.connected and team.reunions == 1


def test_at_the_last_particle_a_missed_meeting_changes_nothing():
    team = _apart(2).apply(Failure(2, 0.5)).apply(Meeting())
    assert team.true_anchor() == 2
    team = team.apply(Meeting())
    assert team.true_anchor() == 3 and team.true_tracks() == {1: 3, 2: 3}
    again = team.apply(Meeting(absent={1}))
    assert again.states == team.states and not again.connected
    assert again.apply(Meeting()).connected


def test_a_connected_group_sees_its_members_fail_and_forgets_them_when_it_parts():
    team = _apart(4).apply(Communication({1, 2}))
    assert group_knowledge_violations(team, [1, 2]) == []
    team = team.apply(Failure(2, speed_cap=1.0))
    assert team.state(1).holds("K_A1 track(A2, p12_2) & C_{A1,A2} track(A2, p12_2)")
    assert team.state(3).holds("B_A3 track(A2, p32_1)")
    team = team.apply(Parting({1, 2}))
    assert team.state(1).holds("!K_A1 track(A2, p12_2) & K_A1 !track(A2, p12_1)")
    assert privacy_violations(team, [1, 2]) == []
    assert consensus_violations(team) == []


def test_a_communication_is_invisible_to_the_others():
    """The documented limit: A3 cannot know that A1 and A2 talked, so its model still says
    they do not know each other's particles; the observer, which saw them talk, disagrees."""
    team = _apart(3).apply(Communication({1, 2}))
    assert team.state(3).holds("K_A3 !K_A1 track(A2, p12_1)")
    assert not team.observer_view(3).check("K_A3 !K_A1 track(A2, p12_1)")
    assert privacy_violations(team, [1, 2]) == []


def test_a_reunion_resets_particles_and_behaviours():
    team = _apart().apply(Failure(3, speed_cap=0.7)).apply(Reunion())
    assert team.connected and all(s.model.n_worlds == 1 for s in team.states)
    assert all(s.speeds[2] == (0.5, 0.5, 0.5) for s in team.states)
    assert team.apply(Separation()).state(1).decisions().believed[3] == 1


def test_a_meeting_with_everyone_present_shares_the_caps_as_a_reunion_does():
    """A2 fails while apart, both move on to the second particles, and meet there with
    everyone present: the team reunites, and every robot then knows A2's behaviours from its
    cap (1 m/s), as after any reunion, so A2 tracks a particle it can follow."""
    team = Team.start(2)
    for event in (Separation(), Failure(2, 1.0), Meeting(), Meeting()):
        team = team.apply(event)
    assert team.connected
    assert all(s.speeds[1] == (1.0, 0.5, 0.5) for s in team.states)
    by_reunion = Team.start(2)
    for event in (Separation(), Failure(2, 1.0), Reunion()):
        by_reunion = by_reunion.apply(event)
    assert [s.speeds for s in team.states] == [s.speeds for s in by_reunion.states]


def test_the_whole_team_talking_is_a_reunion():
    team = _apart(3).apply(Communication({1, 2, 3}))
    assert team.connected and team.reunions == 1


def test_a_failure_while_connected_reaches_everyone_through_the_reset():
    team = Team.start(2).apply(Failure(1, speed_cap=1.0))
    assert all(s.speeds[0] == (1.0, 0.5, 0.5) and s.model.n_worlds == 1 for s in team.states)


def test_behaviours_after_a_reset():
    assert behaviour_speeds((2.0, 1.0, 0.5), 2.0) == (2.0, 1.0, 0.5)
    assert behaviour_speeds((2.0, 1.0, 0.5), 0.1) == (0.5, 0.5, 0.5)


def test_world_names_stay_short_over_many_updates():
    team = _apart(3)
    for _ in range(20):
        team = team.apply(Communication({1, 2})).apply(Failure(1, 2.0)).apply(Parting({1, 2}))
    assert max(len(name) for s in team.states for name in s.model.world_names) <= 4
    assert all(is_kd45(s.model) for s in team.states)


@pytest.mark.parametrize(("events", "message"), [
    ([Meeting()], r"^meeting: the team is connected; meetings happen only while it is apart$"),
    ([Separation(), Separation()], r"^separation: the team is already apart$"),
    ([Reunion()], r"^reunion: the team is already connected$"),
    ([Separation(), Failure(4, 1.0)], r"^failure of A4 .*: failure: no robot 4 in a team of 3"),
    ([Separation(), Failure(1, -1.0)], r"a speed cap is a speed, not -1.0"),
    ([Separation(), Failure(1, 0.1)], r"robot A1: failure: its speed cap 0.1 m/s is below its "
                                      r"slowest behaviour \(0.5 m/s\)"),
    ([Separation(), Communication({1})], r"a group has at least two robots"),
    ([Separation(), Communication({1, 2}), Communication({2, 3})],
     r"\{A1, A2\} is connected already and parts before another group forms"),
    ([Separation(), Parting({1, 2})], r"no connected group \{A1, A2\} to part"),
    ([Separation(), Meeting(absent={5})], r"absent: no robot 5"),
    (["lunch"], r"not a timeline event: 'lunch'"),
])
def test_impossible_events_are_named_with_their_reason(events, message):
    team = Team.start(3)
    with pytest.raises(EpiplanError, match=message):
        team.run(events)


def test_a_robot_refuses_observations_its_model_rules_out():
    state = EpistemicState.start(Team.start(3).shape, 1).separated()
    with pytest.raises(EpiplanError, match="a robot sees teammates there only when present"):
        state.met(False, {2})
    with pytest.raises(EpiplanError, match="not in the group"):
        state.communicated({2, 3}, {2: 1, 3: 1})
    with pytest.raises(EpiplanError, match=r"the messages name robots \[1\], the group is "
                                           r"\[1, 2\]"):
        state.communicated({1, 2}, {1: 1})
    with pytest.raises(EpiplanError, match=r"communication in \[1, 2\]: the model rules this out"):
        state.communicated({1, 2}, {1: 2, 2: 1})
    with pytest.raises(EpiplanError, match="not connected with that robot"):
        state.saw_failure(2, 2)
    with pytest.raises(EpiplanError, match="it is not connected with anyone"):
        state.parted()


def test_speeds_are_checked():
    with pytest.raises(EpiplanError, match="fastest"):
        Team.start(2, (1.0, 2.0))
    with pytest.raises(EpiplanError, match="at least 2 behaviours"):
        Team.start(2, (1.0,))


def test_a_model_over_the_size_budget_is_a_named_error(monkeypatch):
    """A team too big for explicit models stops with the event and the budget named, not a
    traceback from inside del_core."""
    import epiplan.epistemic.state as state_module
    from del_core import BudgetError

    def over_budget(model, event_model):
        raise BudgetError("the product update", "worlds", 40_000_000, 10_000_000)

    team = Team.start(3)
    monkeypatch.setattr(state_module, "product_update", over_budget)
    with pytest.raises(EpiplanError, match=r"robot A1: separation: A1 may fail unseen: the "
                       r"product update would have 40,000,000 worlds.*smaller team"):
        team.state(1).separated()
