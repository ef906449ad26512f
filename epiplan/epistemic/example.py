"""The paper's worked example, run on the epistemic layer: three robots disconnect, A3 fails and
tracks its second particle, the first particles meet without A3, and the anchor moves to the
second particles without a word exchanged with A3.

Source: the paragraph "Example" of the paper's section "Epistemic Planning" and its figure
"Example scenario where A_3 experiences a failure" (frames f_0, f'_0 and f_1). The frames are
the observer's whole models (the true world designated; :data:`WHOLE_MODELS`); each robot's
own model is the observer's re-pointed at what that robot cannot rule out, and every statement
of the text is a formula checked at the frame where the text makes it (:data:`PAPER_CLAIMS`).
The example's robots propagate four particles each, as the text says.

Where the engine differs from a literal reading of the text: a failing robot does not move its
anchor and move it back (the text's worlds w1 and w2); failures never touch anchor atoms, so
the anchor is common knowledge throughout, which is what the text's w2 restores.

>>> example = paper_example()
>>> [example.frame(name).n_worlds for name in FRAMES]
[1, 64, 63, 63]
>>> all(example.frame(claim.frame).check(claim.formula) is claim.holds for claim in PAPER_CLAIMS)
True
"""

from __future__ import annotations

from dataclasses import dataclass

from del_core import KripkeModel
from epiplan.epistemic.events import (
    STAY,
    advance_event,
    failure_event,
    meeting_event,
    meeting_name,
    outcome_name,
)
from epiplan.epistemic.names import TeamShape
from epiplan.epistemic.state import apply_event, initial_model
from epiplan.epistemic.strategy import PaperStrategy
from epiplan.errors import EpiplanError

__all__ = ["FRAMES", "ExampleFrames", "paper_example", "Claim", "PAPER_CLAIMS", "SHAPE"]

#: Three robots with four particles each.
SHAPE = TeamShape(3, 4)

#: The paper's strategy with whole models: the figure's frames, where every claim (common
#: knowledge included) is checked and knowledge is S5.
WHOLE_MODELS = PaperStrategy(bounded_models=False)

#: The frames in story order: f_0, f'_0 after A3's failure, after the meeting a_0 (beliefs
#: revised), and f_1 after the advance a_1.
FRAMES = ("f0", "f0_prime", "after_meeting", "f1")


@dataclass(frozen=True, eq=False)
class ExampleFrames:
    """The observer's model at each frame of the example."""

    f0: KripkeModel
    f0_prime: KripkeModel
    after_meeting: KripkeModel
    f1: KripkeModel

    def frame(self, name: str) -> KripkeModel:
        """The frame called ``name`` (one of :data:`FRAMES`)."""
        if name not in FRAMES:
            raise EpiplanError(f"example: no frame {name!r} (frames: {', '.join(FRAMES)})")
        return getattr(self, name)

    def seen_by(self, name: str, robot: int) -> KripkeModel:
        """Frame ``name`` as robot ``robot`` holds it: pointed at the worlds it cannot rule
        out."""
        model = self.frame(name)
        cell = model.knowledge[SHAPE.robot(SHAPE.check_robot(robot))].successors(
            model.designated[0])
        return model.with_designated(cell.tolist())


def paper_example() -> ExampleFrames:
    """Every frame of the example, built with the layer's event models: the team separates
    (anyone may fail unseen), A3 fails to its second particle, the first particles meet with
    A1 and A2 there and A3 absent, beliefs are revised, and the anchor advances."""

    def update(model: KripkeModel, event, designated) -> KripkeModel:
        return apply_event(model, event, designated, SHAPE, WHOLE_MODELS, what="example")

    f0 = initial_model(SHAPE)
    model = f0
    for j in SHAPE.robots:
        model = update(model, failure_event(SHAPE, j), [STAY])
    f0_prime = update(model, failure_event(SHAPE, 3), [outcome_name(2)])
    after_meeting = update(f0_prime, meeting_event(SHAPE, 1, f0_prime), [meeting_name({1, 2})])
    f1 = update(after_meeting, advance_event(SHAPE, 1), [0])
    return ExampleFrames(f0, f0_prime, after_meeting, f1)


@dataclass(frozen=True)
class Claim:
    """A statement of the text as a formula, the frame where it is checked (at the true
    world), its expected truth value and the text's words."""

    frame: str
    formula: str
    holds: bool
    says: str


_ANCHORS_1 = ("anchor(A1, p11_1, p12_1, p13_1) & anchor(A2, p21_1, p22_1, p23_1)"
              " & anchor(A3, p31_1, p32_1, p33_1)")
_ANCHORS_2 = ("anchor(A1, p11_2, p12_2, p13_2) & anchor(A2, p21_2, p22_2, p23_2)"
              " & anchor(A3, p31_2, p32_2, p33_2)")
_MET = "p12_1 @ p21_1 & p13_1 @ p31_1 & p23_1 @ p32_1"

#: The text's claims about its example, checked on :func:`paper_example`'s frames.
PAPER_CLAIMS: tuple[Claim, ...] = (
    Claim("f0", "K_A1 track(A1, p11_1)", True,
          "robot A1's knowledge and belief of his own state as K_1 track(A1, p11,1)"),
    Claim("f0", "B_A1 track(A2, p12_1) & B_A1 track(A3, p13_1)", True,
          "A1's belief about his teammate's state: B_1 track(A_j, p1j,1), j in {2,3}"),
    Claim("f0", "B_A1 B_A2 track(A1, p21_1) & B_A1 B_A3 track(A1, p31_1)", True,
          "empathy: B_1 B_j track(A1, p_j1,1), j in {2,3}"),
    Claim("f0", f"C_{{A1,A2,A3}} ({_ANCHORS_1})", True,
          "the initial common belief propositions anchor(A_i, p_i1,1, p_i2,1, p_i3,1)"),
    Claim("f0_prime", "K_A3 track(A3, p33_2)", True,
          "A3 experiences a failure such that track(A3, p33,2)"),
    Claim("f0_prime", "!track(A3, p13_1) & B_A1 track(A3, p13_1) & B_A2 track(A3, p23_1)",
          True, "A1 and A2 hold a false belief that A3 is still tracking the first particle"),
    Claim("f0_prime", "K_A1 track(A3, p13_1)", False,
          "a false belief is not knowledge: A1 only believes it"),
    Claim("f0_prime", "B_A3 (B_A1 track(A3, p13_1) & B_A2 track(A3, p23_1))", True,
          "A3 subsequently reasons that A1 and A2 hold a false belief"),
    Claim("f0_prime", f"C_{{A1,A2,A3}} ({_ANCHORS_1})", True,
          "A3's common belief mirrors the initial proposition anchor(A_i, p_i1,1, ...)"),
    Claim("f0_prime", "B_A1 B_A3 track(A1, p31_1) & B_A1 K_A1 track(A1, p11_1)", True,
          "empathy survives A3's failure: A1 believes A3 believes it on particle 1"),
    Claim("after_meeting", "A1 @ p13_1 & !(A1 @ A3) & A1 @ A2", True,
          "A1 ∢ p13,1 ... A1 and A2 are connected ... A1∢p13,1 ∧ A1∢¬A3"),
    Claim("after_meeting", "K_A1 !track(A3, p13_1) & K_A2 !track(A3, p23_1)", True,
          "A1 relays that A3 is not where its first particle is"),
    Claim("after_meeting", "K_A2 (A1 @ p13_1 & !(A1 @ A3))", True,
          "A1 relays A1∢p13,1 ∧ A1∢¬A3 to A2"),
    Claim("after_meeting", "K_A1 !K_A3 (track(A1, p31_1) & track(A2, p32_1))", True,
          "reasoning that A3 does not know that both agents are still tracking their first "
          "particle"),
    Claim("after_meeting", f"K_A3 ({_MET})", True,
          "A3 also knows that all three first particles are within communication range"),
    Claim("after_meeting", "!Kw_A3 track(A1, p31_1) & !Kw_A3 track(A2, p32_1)", True,
          "but cannot observe any additional information"),
    Claim("after_meeting", "B_A1 track(A3, p13_2) & !B_A1 false", True,
          "A1 updates its belief after observing A3 missing: the most likely particle left"),
    Claim("f1", f"C_{{A1,A2,A3}} ({_ANCHORS_2})", True,
          "all three agents update their common belief such that anchor(A_i, p_i1,2, p_i2,2, "
          "p_i3,2)"),
    Claim("f1", "track(A3, p33_2) & K_A3 anchor(A3, p31_2, p32_2, p33_2)", True,
          "A3's new anchor is the particle it tracks: the team converges on it"),
    Claim("f1", "B_A1 track(A3, p13_2) & K_A1 track(A1, p11_2)", True,
          "A1 moved onto its second particle and believes A3 is on its second too"),
)
