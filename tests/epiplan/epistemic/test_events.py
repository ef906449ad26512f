"""The strategy's event models: structure, the factored meeting, and the facts the layer's
exactness rests on (a failure event applied twice is the same as once)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core import bisimilar_models, is_kd45, product_update
from epiplan.epistemic.events import (
    STAY,
    advance_event,
    communication_event,
    failure_event,
    meeting_event,
    present_robots,
    reset_event,
)
from epiplan.epistemic.names import TeamShape
from epiplan.epistemic.state import EpistemicState, apply_event, initial_model, settle
from epiplan.epistemic.strategy import PAPER_STRATEGY
from epiplan.errors import EpiplanError
from epiplan.testing import runs


def test_a_failure_is_private_to_the_robot_and_its_observers():
    shape = TeamShape(3)
    seen = failure_event(shape, 2, observers=[3])
    assert seen.knowledge["A1"].n_blocks == 1
    assert seen.knowledge["A2"].n_blocks == seen.knowledge["A3"].n_blocks == seen.n_events
    assert set(seen.belief) == {"A1"}
    assert seen.belief["A1"].edges().tolist() == [[e, 0] for e in range(seen.n_events)]
    assert seen.event_names[0] == STAY


def test_a_failure_moves_every_copy_of_the_track_atom():
    shape = TeamShape(2)
    model = settle(product_update(initial_model(shape),
                                  failure_event(shape, 2).with_designated(["to_3"])), shape)
    assert model.check("track(A2, p12_3) & track(A2, p22_3) & !track(A2, p12_1)")
    assert model.check("K_A2 track(A2, p22_3) & B_A1 track(A2, p12_1) & !K_A1 track(A2, p12_3)")


def test_the_meeting_has_one_event_per_presence_set_the_model_holds():
    shape = TeamShape(8)
    model = initial_model(shape)
    assert meeting_event(shape, 1).n_events == 2 ** 8
    assert meeting_event(shape, 1, model).event_names == ("meet_A1_A2_A3_A4_A5_A6_A7_A8",)
    state = EpistemicState.start(TeamShape(3), 1).separated()
    # A1 knows it is on particle 1, but A2 cannot rule out that A1 failed: all 8 sets occur.
    assert meeting_event(state.shape, 1, state.model).n_events == 8
    met = state.met(False)  # after the advance everyone is on 2 or 3
    assert meeting_event(met.shape, 2, met.model).n_events == 8
    assert meeting_event(met.shape, 3, met.model).n_events == 8
    assert present_robots("meet_A2_A3") == {2, 3}


def test_the_advance_moves_anchors_and_late_particles_only():
    shape = TeamShape(2)
    a1 = advance_event(shape, 1)
    post = a1.postconditions[0]
    assert str(post["anchor(A1,p11_2,p12_2)"]) == "true"
    assert str(post["anchor(A1,p11_1,p12_1)"]) == "false"
    assert "track(A1,p11_3)" not in post
    assert advance_event(shape, 3).postconditions[0].keys() == set(shape.observation_keys)
    assert "track(A1,p11_2)" not in advance_event(shape, 1, move_tracks=False).postconditions[0]


def test_the_reset_leaves_one_world():
    state = EpistemicState.start(TeamShape(3), 2).separated()
    assert state.model.n_worlds == 27
    after = apply_event(state.model, reset_event(state.shape), [0], state.shape, PAPER_STRATEGY,
                        what="reset")
    assert after.n_worlds == 1 and after.check("C_{A1,A2,A3} track(A1, p21_1)")


def test_communication_needs_a_group_and_keeps_outsiders_unaware():
    shape = TeamShape(3)
    with pytest.raises(EpiplanError, match="at least two robots"):
        communication_event(shape, [1])
    talk = communication_event(shape, [1, 2], initial_model(shape))
    assert talk.event_names == ("silent", "share_A1b1_A2b1")
    assert talk.belief["A3"].edges().tolist() == [[0, 0], [1, 0]]


@settings(max_examples=15)
@given(runs(max_robots=3, max_events=8, communications=False), st.data())
def test_may_fail_unseen_is_idempotent(run, data):
    """Why a robot need not apply a teammate's unseen failure: its model already holds every
    later particle possible, and applying the failure event again changes nothing up to
    bisimulation."""
    team = run.teams[-1]
    if team.connected:
        return
    state = data.draw(st.sampled_from(team.states))
    teammate = data.draw(st.sampled_from([j for j in team.shape.robots if j != state.robot]))
    event = failure_event(team.shape, teammate)
    again = apply_event(state.model, event, event.event_names, team.shape, PAPER_STRATEGY,
                        what="again")
    assert bisimilar_models(again, state.model)
    assert is_kd45(again)


def test_only_the_advance_and_the_reset_touch_anchor_atoms():
    shape = TeamShape(3)
    anchors = {shape.anchor(i, b).key for i in shape.robots for b in shape.behaviours}
    for event in (failure_event(shape, 1, observers=[2]), meeting_event(shape, 1),
                  communication_event(shape, [1, 3])):
        assert not event.changed_atoms() & anchors, event
    assert advance_event(shape, 1).changed_atoms() & anchors
    assert reset_event(shape).changed_atoms() >= anchors
