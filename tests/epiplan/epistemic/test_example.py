"""The paper's worked example: every statement of the text, at its frame."""

from __future__ import annotations

import pytest

from del_core import is_kd45, is_s5
from epiplan.epistemic.example import FRAMES, PAPER_CLAIMS, SHAPE, paper_example
from epiplan.epistemic.team import Failure, Meeting, Separation, Team
from epiplan.errors import EpiplanError

EXAMPLE = paper_example()


@pytest.mark.parametrize("claim", PAPER_CLAIMS, ids=[c.formula for c in PAPER_CLAIMS])
def test_the_text_s_claims_hold(claim):
    assert EXAMPLE.frame(claim.frame).check(claim.formula) is claim.holds, claim.says


@pytest.mark.parametrize("name", FRAMES)
def test_every_frame_is_s5_knowledge_and_kd45_belief(name):
    assert is_s5(EXAMPLE.frame(name)) and is_kd45(EXAMPLE.frame(name))


def test_each_robot_holds_the_frame_seen_from_it():
    a3 = EXAMPLE.seen_by("f0_prime", 3)
    assert a3.check("K_A3 track(A3, p33_2) & B_A1 track(A3, p13_1)")
    assert not a3.check("track(A1, p31_1)") and not a3.check("!track(A1, p31_1)")
    a1 = EXAMPLE.seen_by("f0_prime", 1)
    assert not a1.check("track(A3, p13_1)") and not a1.check("!track(A3, p13_1)")


def test_the_team_driver_reaches_the_same_consensus():
    team = Team.start(3, (2.0, 1.0, 0.5, 0.25))
    assert team.shape == SHAPE
    team = team.apply(Separation()).apply(Failure(3, speed_cap=1.0))
    assert team.state(3).decisions().track == 2
    assert team.state(1).decisions().believed[3] == 1
    assert team.state(3).decisions().misjudged_by == (1, 2)
    team = team.apply(Meeting())
    assert {team.state(i).decisions().anchor for i in SHAPE.robots} == {2}
    assert team.true_tracks() == {1: 2, 2: 2, 3: 2}
    assert team.state(1).decisions().believed[3] == 2


def test_an_unknown_frame_is_named():
    with pytest.raises(EpiplanError, match="no frame 'f2'"):
        EXAMPLE.frame("f2")
