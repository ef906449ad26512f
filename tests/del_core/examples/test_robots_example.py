"""The paper's three-robot example: every claim of its text, the model's invariants, other
teams and failures, and agreement with the reference evaluator."""

from __future__ import annotations

import numpy as np
import pytest
from reference_semantics import evaluate

from del_core.errors import ModelError, UpdateError
from del_core.examples import robots
from del_core.models.frames import is_kd45, is_s5, is_serial
from del_core.semantics.bisimulation import bisimilar_models, contract
from del_core.semantics.revision import revise_beliefs
from del_core.semantics.update import product_update
from del_core.syntax.parser import parse


@pytest.fixture(scope="module")
def example() -> robots.Example:
    return robots.paper_example()


def actual_name(model) -> str:
    return model.world_names[model.designated[0]]


@pytest.mark.parametrize("claim", robots.PAPER_CLAIMS, ids=lambda c: f"{c.stage}: {c.formula}")
def test_every_claim_of_the_text(example, claim: robots.Claim) -> None:
    assert example.stage(claim.stage).check(claim.formula) is claim.holds, claim.says


def test_the_claims_agree_with_the_reference_evaluator(example) -> None:
    for claim in robots.PAPER_CLAIMS:
        model = example.stage(claim.stage)
        assert evaluate(model, model.designated[0], parse(claim.formula)) is claim.holds, claim


def test_stage_sizes_and_the_texts_worlds(example) -> None:
    assert [example.stage(name).n_worlds for name in robots.STAGES] == [1, 64, 64, 64, 64, 63]
    assert actual_name(example.after_failure) == "w0.skip.skip.fail_2"  # the text's w1
    assert actual_name(example.after_reconsidering) == "w0.skip.skip.fail_2.reconsider"  # w2
    assert actual_name(example.after_advance) == (
        "w0.skip.skip.fail_2.reconsider.meet_A1_A2.advance")
    # What A1 and A2 believe after the failure: nothing happened (the text's w0).
    believed = example.after_failure.belief_relation("A1").successors(
        example.after_failure.designated[0])
    assert [example.after_failure.world_names[w] for w in believed] == ["w0.skip.skip.skip"]


def test_every_world_tracks_one_particle_per_robot_under_every_name(example) -> None:
    for name in robots.STAGES:
        model = example.stage(name)
        for tracker in range(1, 4):
            per_behaviour = []
            for behaviour in range(1, 5):
                copies = np.column_stack([model.atom_extension(robots.track(tracker, owner,
                                                                            behaviour).key)
                                          for owner in range(1, 4)])
                assert (copies.all(axis=1) | ~copies.any(axis=1)).all(), (name, tracker)
                per_behaviour.append(copies[:, 0])
            assert (np.sum(per_behaviour, axis=0) == 1).all(), (name, tracker)
            anchors = [key for key in model.atoms if key.startswith(f"anchor(A{tracker},")]
            counts = np.sum([model.atom_extension(key) for key in anchors], axis=0)
            assert (counts == 1).all(), (name, tracker)


def test_knowledge_stays_s5_and_revised_beliefs_are_kd45(example) -> None:
    for name in robots.STAGES:
        model = example.stage(name)
        assert is_s5(model)
        serial = all(is_serial(model.belief_relation(a)) for a in model.agents)
        assert serial is (name != "after_meeting_unrevised"), name
        if serial:
            assert is_kd45(model), name


def test_revision_only_fills_empty_beliefs(example) -> None:
    before, after = example.after_meeting_unrevised, example.after_meeting
    assert after.world_names == before.world_names and after.knowledge == before.knowledge
    for agent in before.agents:
        old, new = before.belief_relation(agent), after.belief_relation(agent)
        for world in range(before.n_worlds):
            if old.successors(world).size:
                assert new.successors(world).tolist() == old.successors(world).tolist()
            else:
                assert new.successors(world).tolist() == (
                    before.knowledge[agent].successors(world).tolist())


def test_consensus_step_reaches_consensus_with_consistent_beliefs(example) -> None:
    stepped = robots.consensus_step(example.after_reconsidering, 1)
    assert stepped.check(f"C_{{A1,A2,A3}} ({robots.anchored_on(2, 3)})")
    assert stepped.check("!B_A1 false & !B_A2 false & !B_A3 false")
    assert is_kd45(stepped) and is_s5(stepped)
    assert not stepped.check(f"C_{{A1,A2,A3}} ({robots.anchored_on(1, 3)})")


def test_what_a3_believes_after_the_meeting(example) -> None:
    met = example.after_meeting
    # A3 believes A1 came to the meeting and saw it missing, but does not know it.
    assert met.check("B_A3 K_A1 !track(A3, p13_1)")
    assert not met.check("K_A3 K_A1 !track(A3, p13_1)")
    # A1 learns that A3 failed, not which particle it follows now.
    assert not met.check("Kw_A1 track(A3, p13_2)")


def test_every_stage_is_bisimulation_minimal_and_the_claims_hold_on_its_contraction(
        example) -> None:
    # No two worlds of a stage are bisimilar (each differs in a fact or in what some robot
    # knows or believes), so contraction keeps every world.
    for name in robots.STAGES:
        model = example.stage(name)
        smaller = contract(model)
        assert smaller.n_worlds == model.n_worlds and bisimilar_models(model, smaller), name
        for claim in robots.PAPER_CLAIMS:
            if claim.stage == name:
                assert smaller.check(claim.formula) is claim.holds, claim


def test_a_two_robot_team() -> None:
    small = robots.paper_example(2, 2, {2: 2})
    assert small.after_failure.check("!track(A2, p12_1) & B_A1 track(A2, p12_1)")
    assert small.after_reconsidering.check(
        "anchor(A2, p21_1, p22_1)"
        " & C_{A1,A2} (anchor(A1, p11_1, p12_1) & anchor(A2, p21_1, p22_1))")
    assert small.after_meeting.check("A1 @ p12_1 & !(A1 @ A2) & K_A1 track(A2, p12_2)")
    assert small.after_advance.check(robots.anchored_on(2, 2))
    assert small.after_advance.check(
        parse("C_{A1,A2} (anchor(A1, p11_2, p12_2) & anchor(A2, p21_2, p22_2))"))


def test_another_robot_failing_elsewhere() -> None:
    other = robots.paper_example(3, 4, {1: 3})
    assert other.after_failure.check("K_A1 track(A1, p11_3) & B_A2 track(A1, p21_1)")
    assert other.after_meeting.check("A2 @ A3 & K_A3 !track(A1, p31_1) & !(A2 @ A1)")
    assert other.after_advance.check(f"C_{{A1,A2,A3}} ({robots.anchored_on(2, 3)})")


def test_two_failures() -> None:
    both = robots.paper_example(3, 4, {2: 2, 3: 4})
    met = both.after_meeting
    assert met.check("!(A1 @ A2) & !(A1 @ A3) & K_A1 (!track(A2, p12_1) & !track(A3, p13_1))")
    # A2 and A3 are both away: neither sees anybody.
    assert met.check("!K_A2 track(A1, p21_1) & !Kw_A3 track(A1, p31_1)")
    assert both.after_advance.check(f"C_{{A1,A2,A3}} ({robots.anchored_on(2, 3)})")


def test_without_a_failure_the_team_reunites_and_the_strategy_stops() -> None:
    model = robots.initial_model(3)
    for index in (1, 2, 3):
        model = product_update(model, robots.possible_failure(index))
    assert actual_name(model) == "w0.skip.skip.skip"
    model = product_update(model, robots.reconsider_anchors())
    met = revise_beliefs(product_update(model, robots.meeting(1, 3)))
    assert met.check("A1 @ A2 & A1 @ A3 & A2 @ A3 & C_{A1,A2,A3} (A1 @ A2 & A1 @ A3 & A2 @ A3)")
    with pytest.raises(UpdateError, match="'advance'"):
        product_update(met, robots.anchor_advance(1, 3))
    with pytest.raises(UpdateError, match="'advance'"):
        robots.paper_example(3, 4, {})


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: robots.initial_model(1), "2 to 9 robots"),
        (lambda: robots.possible_failure(4), "no robot 4"),
        (lambda: robots.possible_failure(3, new_particle=1), "particles 2..4"),
        (lambda: robots.possible_failure(3, 3, 1), "at least 2 particles"),
        (lambda: robots.paper_example(3, 4, {5: 2}), "no robot 5"),
        (lambda: robots.paper_example().stage("f7"), "no stage 'f7'"),
    ],
)
def test_bad_parameters(call, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        call()
