"""The toy of consensus by common knowledge (del_core.examples.robots): a private failure leaves
the others with a false belief, the anchors stay common knowledge, and a meeting followed by the
public anchor advance makes the new anchors common knowledge without a message."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference_semantics import evaluate

from del_core.errors import ModelError, UpdateError
from del_core.examples import robots
from del_core.models.frames import is_kd45, is_s5, is_serial
from del_core.semantics.bisimilarity import bisimilar_models
from del_core.semantics.bisimulation import contract
from del_core.semantics.update import product_update
from del_core.syntax.parser import parse


@pytest.fixture(scope="module")
def example() -> robots.Example:
    return robots.consensus_round()


def actual_name(model) -> str:
    return model.world_names[model.designated[0]]


def team(n_robots: int) -> str:
    return "{" + ",".join(robots.robot(i) for i in range(1, n_robots + 1)) + "}"


@pytest.mark.parametrize("claim", robots.CLAIMS, ids=lambda c: f"{c.stage}: {c.formula}")
def test_every_claim(example, claim: robots.Claim) -> None:
    assert example.stage(claim.stage).check(claim.formula) is claim.holds, claim.says


def test_the_claims_agree_with_the_reference_evaluator(example) -> None:
    for claim in robots.CLAIMS:
        model = example.stage(claim.stage)
        assert evaluate(model, model.designated[0], parse(claim.formula)) is claim.holds, claim


def test_stage_sizes_and_worlds(example) -> None:
    # Three robots, three routes each: 3^3 possible failures; the advance drops the one world
    # where nobody failed (the whole team met there).
    assert [example.stage(name).n_worlds for name in robots.STAGES] == [1, 27, 27, 27, 26]
    assert actual_name(example.after_failure) == "w0.skip.skip.fail_2"
    assert actual_name(example.after_advance) == "w0.skip.skip.fail_2.meet_A1_A2.advance"
    after = example.after_failure
    believed = after.belief_relation("A1").successors(after.designated[0])
    assert [after.world_names[w] for w in believed] == ["w0.skip.skip.skip"]
    assert "w0.skip.skip.skip.meet_A1_A2_A3" in example.after_meeting.world_names
    assert "w0.skip.skip.skip.meet_A1_A2_A3.advance" not in example.after_advance.world_names


def test_every_world_has_one_route_and_one_anchor_per_robot(example) -> None:
    for name in robots.STAGES:
        model = example.stage(name)
        for index in range(1, 4):
            for kind in (robots.track, robots.anchor):
                counts = np.sum([model.atom_extension(kind(index, b).key) for b in (1, 2, 3)],
                                axis=0)
                assert (counts == 1).all(), (name, index, kind.__name__)


@pytest.mark.parametrize("failing", [1, 2, 3])
def test_after_a_private_failure_the_others_hold_a_false_belief(failing: int) -> None:
    model = robots.initial_model(3, 3)
    for index in (1, 2, 3):
        model = product_update(model, robots.possible_failure(
            index, new_route=3 if index == failing else None))
    me = robots.robot(failing)
    assert model.check(f"K_{me} track({me}, 3) & !track({me}, 1)")
    for other in {1, 2, 3} - {failing}:
        them = robots.robot(other)
        assert model.check(f"B_{them} track({me}, 1) & !K_{them} track({me}, 1)")
        assert model.check(f"!Kw_{them} track({me}, 1) & B_{me} B_{them} track({me}, 1)")
        # The robots that did not fail know their own route and believe every other on it.
        assert model.check(f"K_{them} track({them}, 1) & B_{them} track({them}, 1)")
    assert model.check(f"C_{{A1,A2,A3}} ({robots.anchored_on(1, 3)})")


def test_a_failure_changes_no_anchor_atom(example) -> None:
    start, after = example.start, example.after_failure
    for key in start.atoms:
        if key.startswith("anchor("):
            assert (after.atom_extension(key) == start.atom_extension(key)[0]).all(), key


def test_the_meeting_shows_the_present_who_is_missing_and_the_absent_nothing(example) -> None:
    met = example.after_meeting
    assert met.check("C_{A1,A2} (A1 @ A2 & !track(A3, 1))")
    assert not met.check("C_{A1,A2,A3} !track(A3, 1)")
    # A3 cannot tell whether A1 and A2 failed too: each is possible for all it knows.
    seen = {tuple(key for key in met.true_atoms(world) if key.startswith("track("))
            for world in met.knowledge["A3"].successors(met.designated[0])}
    assert len(seen) == 9 and all("track(A3,2)" in routes for routes in seen)
    assert met.check("!K_A3 track(A1, 1) & !K_A3 !track(A1, 1) & K_A3 !(A1 @ A3)")


def test_knowledge_stays_s5_and_revised_beliefs_are_kd45(example) -> None:
    for name in robots.STAGES:
        model = example.stage(name)
        assert is_s5(model), name
        serial = all(is_serial(model.belief_relation(a)) for a in model.agents)
        assert serial is (name != "after_meeting_unrevised"), name
        if serial:
            assert is_kd45(model), name


def test_contraction_keeps_the_claims(example) -> None:
    for name in robots.STAGES:
        model = example.stage(name)
        smaller = contract(model)
        assert bisimilar_models(model, smaller), name
        for claim in robots.CLAIMS:
            if claim.stage == name:
                assert smaller.check(claim.formula) is claim.holds, claim


def test_consensus_step_twice_moves_the_anchor_twice(example) -> None:
    twice = robots.consensus_step(example.after_advance, 2)
    assert twice.check(f"C_{{A1,A2,A3}} ({robots.anchored_on(3, 3)})")
    # At route 2 only A3 was there: it now knows that neither A1 nor A2 is on route 2.
    assert twice.check("K_A3 (!track(A1, 2) & !track(A2, 2)) & !(A1 @ A3)")
    assert twice.check("!B_A1 false & !B_A2 false & !B_A3 false") and is_kd45(twice)


def test_without_a_failure_the_team_meets_and_the_advance_is_refused() -> None:
    model = robots.initial_model()
    for index in (1, 2, 3):
        model = product_update(model, robots.possible_failure(index))
    met = product_update(model, robots.meeting(1, 3))
    assert actual_name(met) == "w0.skip.skip.skip.meet_A1_A2_A3"
    assert met.check("C_{A1,A2,A3} (A1 @ A2 & A1 @ A3 & A2 @ A3)")
    with pytest.raises(UpdateError, match="'advance'"):
        product_update(met, robots.anchor_advance(1, 3))
    with pytest.raises(UpdateError, match="'advance'"):
        robots.consensus_round(3, 3, {})


def test_no_meeting_off_the_anchor() -> None:
    model = robots.consensus_round().after_failure
    with pytest.raises(UpdateError):
        product_update(model, robots.meeting(2, 3))


@settings(max_examples=25, deadline=None)
@given(st.integers(2, 4).flatmap(lambda n: st.tuples(
    st.just(n), st.integers(2, 3),
    st.dictionaries(st.integers(1, n), st.integers(2, 3), min_size=1))))
def test_any_failures_end_in_common_knowledge_of_the_new_anchor(case) -> None:
    n_robots, n_routes, failures = case
    failures = {i: min(b, n_routes) for i, b in failures.items()}
    round_ = robots.consensus_round(n_robots, n_routes, failures)
    assert round_.after_failure.n_worlds == n_routes ** n_robots
    group = team(n_robots)
    assert round_.after_failure.check(f"C_{group} ({robots.anchored_on(1, n_robots)})")
    assert round_.after_advance.check(f"C_{group} ({robots.anchored_on(2, n_robots)})")
    for j, route in failures.items():
        me = robots.robot(j)
        assert round_.after_failure.check(f"track({me}, {route}) & K_{me} track({me}, {route})")
        for i in set(range(1, n_robots + 1)) - {j}:
            them = robots.robot(i)
            assert round_.after_failure.check(f"B_{them} track({me}, 1)")
            # A robot that stayed on route 1 met the others there and saw who was missing.
            knows = round_.after_meeting.check(f"K_{them} !track({me}, 1)")
            assert knows is (i not in failures)
    assert is_kd45(round_.after_advance) and is_s5(round_.after_advance)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: robots.initial_model(1), "at least 2 robots"),
        (lambda: robots.initial_model(3, 1), "at least 2 routes"),
        (lambda: robots.possible_failure(4), "no robot 4"),
        (lambda: robots.possible_failure(3, new_route=1), "routes 2..3"),
        (lambda: robots.consensus_round(3, 3, {5: 2}), "no robot 5"),
        (lambda: robots.consensus_round().stage("f7"), "no stage 'f7'"),
    ],
)
def test_bad_parameters(call, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        call()
