"""The paper's own example: three robots disconnect, A3 fails, and the consensus strategy brings
their common belief back together without a word being exchanged.

Source: Bramblett, Gao and Bezzo, "Epistemic Prediction and Planning with Implicit Coordination
for Multi-Robot Teams in Communication Restricted Environments", section "Epistemic Planning",
the paragraph "Example" and its figure ``fig:example1`` ("Example scenario where A_3 experiences
a failure. The Kripke models are shown in the gray boxes with frame transitions denoted as
a_n"). The figure is missing from the source; this module rebuilds the example from the text
alone, with event models and product updates, and every claim the text makes is a formula
checked in :data:`PAPER_CLAIMS`.

The story in the paper's words, and the formulas that capture it
-----------------------------------------------------------------

- f_0: "each robot initially tracks particles p11_1, p12_1 and p13_1. All robots propagate four
  possible belief states for each teammate and four empathy states of itself." A1 knows its own
  state, ``K_A1 track(A1, p11_1)``, believes its teammates' states,
  ``B_A1 track(A2, p12_1)``, and has empathy, ``B_A1 B_A2 track(A1, p21_1)``; the initial common
  belief is ``anchor(Ai, pi1_1, pi2_1, pi3_1)`` for every i.
- "A3 experiences a failure such that track(A3, p33_2) and updates its common belief (w1)":
  ``K_A3 track(A3, p33_2) & anchor(A3, p31_1, p32_1, p33_2)``, while A1 and A2 hold a false
  belief: ``!track(A3, p13_1) & B_A1 track(A3, p13_1)``, which A3 knows:
  ``B_A3 B_A1 track(A3, p13_1)``.
- "Thus, A3 reverts its common belief in w2 to mirror the initial proposition":
  ``anchor(A3, p31_1, p32_1, p33_1)``, and the anchors are common knowledge again.
- "When A1 ∢ p13_1 ... A1 relays that A1∢p13_1 ∧ A1∢¬A3": ``A1 @ p13_1 & !(A1 @ A3)``, so
  ``K_A1 !track(A3, p13_1)``, "reasoning that A3 does not know that both agents are still
  tracking their respective first particle": ``K_A1 !K_A3 (track(A1, p31_1) & track(A2,
  p32_1))``. "A3 also knows that all three first particles are within communication range, but
  cannot observe any additional information": ``K_A3 (p13_1 @ p31_1 & ...)`` and
  ``!Kw_A3 track(A1, p31_1)``.
- "Thus, all three agents update their common belief such that anchor(Ai, pi1_2, pi2_2,
  pi3_2)": f_1 = f'_0 ⊗ a_s (eq:strategy, f_{b+1} = f_b ⊗ a_s with a_s = a_0 ⊗ a_1), where
  ``C_{A1,A2,A3} (anchor(A1, p11_2, p12_2, p13_2) & ... )``.

The reconstruction and every assumption it makes
------------------------------------------------

Atoms (formulas.md's forms):

1. ``track(Aj, pij_b)``: robot j tracks its b-th behaviour. The paper names the particle after
   the robot whose copy it is (p_ij,b: robot i's copy of robot j's b-th particle); all copies of
   a particle are propagated by the same deterministic rule from the same data, so they stand
   for the same state. Assumption: ``track(Aj, p1j_b)``, ``track(Aj, p2j_b)`` and
   ``track(Aj, p3j_b)`` are one fact under n names; every world makes them all true or all
   false, so each robot's formulas can use its own copy's name, as the paper's do.
2. ``anchor(Ai, pi1_b1, pi2_b2, pi3_b3)``: robot i's common belief set C_i (the paper's
   ternary-for-two-robots ``anchor(A_i, p_ii,b, p_ij,b)`` extended to one particle per robot).
   Exactly one anchor atom of each robot is true in every world.
3. ``Ai @ pij_b`` (robot i is in range of where its particle of j is), ``Ai @ Aj`` (robots i
   and j are connected) and ``pij_b @ pji_b`` (the b-th particles of i and j meet, a_0).

Models, worlds and relations:

4. f_0 (:func:`initial_model`) is one world ``w0``, taken at the moment of disconnection:
   everyone tracks particle 1 and anchors on particles 1, and that is common knowledge
   (relations: the one-block partition). No observability atom is true (nobody is in range).
5. Knowledge relations are partitions (S5: a robot's knowledge is never wrong); belief
   relations are separate KD45 relations, created by the private events below. ``K_`` reads the
   first, ``B_`` the second.
6. "After disconnection ... the robots can no longer assume to have knowledge about the true
   state of the system": while disconnected, any robot may fail without the others seeing it.
   Each robot's possible failure is a private event (:func:`possible_failure`): events ``skip``
   and ``fail_b`` for b = 2 .. N_b (the robot now tracks its b-th particle; the text's "A3
   experiences a failure such that track(A3, p33_2)" is ``fail_2`` of A3). The robot itself
   sees which event happened; the others cannot tell any of them apart (knowledge: one block)
   and believe nothing happened (belief: every event to ``skip``). f'_0 applies this event for
   every robot in turn, ``skip`` actual for A1 and A2: N_b^N_a = 64 worlds. The figure
   probably drew only the few worlds of the actual failure (w0 as A1 and A2 believe it, w1,
   w2); the others are needed because the text says what A3 does *not* know about A1 and A2,
   which requires A3 to consider their failures possible. Assumptions: a robot fails at most
   once, from its first particle (precondition ``track(Ar, prr_1)``), before the meeting; the
   three private events touch disjoint atoms, so their order does not matter.
7. "updates its common belief (w1)": a failing robot anchors at once on its new particle and
   keeps the others' (``anchor(A3, p31_1, p32_1, p33_2)``): part of the failure event's
   postconditions. The text's w1 is world ``w0.skip.skip.fail_2`` of the model after the
   failures. (Reading "updates its common belief" as moving all of A3's anchor to particles 2
   would change only this intermediate stage: the rule of 8 undoes either.)
8. "A3 subsequently reasons that A1 and A2 hold a false belief ... Thus, A3 reverts its common
   belief in w2": the anchor rule (:func:`reconsider_anchors`). A robot whose anchor moved
   returns to the common one when it believes that each teammate still believes it tracks its
   first particle, ``B_A3 (B_A1 track(A3, p13_1) & B_A2 track(A3, p23_1))``, a postcondition
   evaluated before the event. The rule is part of the shared strategy and a deterministic
   function of each robot's beliefs, so the event is public (it changes nothing in worlds where
   no anchor moved). The text's w2 is ``w0.skip.skip.fail_2.reconsider``.
9. The meeting a_0 = ``p_ij,b ∢ p_ji,b`` (:func:`meeting`): the b-th particles of all robots
   meet, which everyone computes, so it is public (``pij_b @ pji_b`` becomes true everywhere).
   A robot is at the meeting exactly when it tracks its b-th particle (assumption: tracking a
   particle means being where it is). The robots present see exactly which teammates are
   present and connect with them (``Ai @ Aj``, the paper's case iv); a robot present sees an
   absent teammate missing (cases i and ii); an absent robot sees nothing (case iii). One event
   per set of present robots (``meet_A1_A2``, ``meet_none``), precondition "exactly these track
   their b-th particle", every event designated; robot i tells apart the events where it is
   present, and confuses all those where it is not. "A1 relays that A1∢p13_1 ∧ A1∢¬A3" is read
   as ``A1 @ p13_1 & !(A1 @ A3)``; A2, present too, sees what A1 sees, so the relay is part of
   their shared observation and no separate communication event is needed.
10. The meeting contradicts A1's and A2's beliefs (they believed A3 on particle 1), and the
    product update leaves them believing nothing (``B_A1 false``). Assumption: a robot whose
    beliefs became empty falls back on what it knows (del_core's
    :func:`~del_core.semantics.revision.revise_beliefs` with equal ranks); the paper's
    "updating its belief after observing" is no more specific. In this example the revised
    beliefs are KD45 again. (epiplan's epistemic layer revises to the most likely behaviours
    instead, with ranks.)
11. a_1 = ``anchor(A_j, p_ij,b+1 ∀ j)`` (:func:`anchor_advance`): a public factual change,
    every robot's anchor moves from particles b to particles b + 1. Its precondition is that
    the meeting did not reconnect the whole team ("This strategy is used until all robots
    communicate", after which particles are reset, outside this model).
12. eq:strategy, f_{b+1} = f_b ⊗ a_s with a_s = a_0 ⊗ a_1 (:func:`consensus_step`): the two
    updates are applied in sequence (updating with the composition of two event models gives
    the same model up to bisimulation), with the belief revision of 10 between them, which no
    single event model expresses. Only the first step, b = 1, is in the text; for later b the
    meeting of 9 takes "present" to mean "tracking the b-th particle", an assumption the text
    does not test.

>>> example = paper_example()
>>> example.after_failure.world_names[example.after_failure.designated[0]]
'w0.skip.skip.fail_2'
>>> example.after_failure.check("!track(A3, p13_1) & B_A1 track(A3, p13_1)")
True
>>> example.after_advance.check(
...     "C_{A1,A2,A3} (anchor(A1, p11_2, p12_2, p13_2) & anchor(A2, p21_2, p22_2, p23_2)"
...     " & anchor(A3, p31_2, p32_2, p33_2))")
True
>>> all(example.stage(claim.stage).check(claim.formula) is claim.holds for claim in PAPER_CLAIMS)
True
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from itertools import combinations

import numpy as np

from del_core.errors import ModelError
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.semantics.revision import revise_beliefs
from del_core.semantics.update import product_update
from del_core.syntax.formula import (
    And,
    Believes,
    Bottom,
    Formula,
    Not,
    Observes,
    Or,
    Predicate,
    Top,
)

__all__ = [
    "robot",
    "particle",
    "track",
    "anchor",
    "anchored_on",
    "initial_model",
    "possible_failure",
    "reconsider_anchors",
    "meeting",
    "anchor_advance",
    "consensus_step",
    "Example",
    "STAGES",
    "paper_example",
    "Claim",
    "PAPER_CLAIMS",
]

#: Particle names p{i}{j}_{b} stay unambiguous up to nine robots.
MAX_ROBOTS = 9

#: The stages of :class:`Example`, in story order.
STAGES = ("start", "after_failure", "after_reconsidering", "after_meeting_unrevised",
          "after_meeting", "after_advance")


def robot(index: int) -> str:
    """The agent name of robot ``index`` (from 1): ``A1``, ``A2``, ..."""
    return f"A{index}"


def particle(owner: int, about: int, behaviour: int) -> str:
    """The name of robot ``owner``'s particle of robot ``about`` under behaviour ``behaviour``:
    the paper's p_{owner about, behaviour}.

    >>> particle(1, 3, 2)
    'p13_2'
    """
    return f"p{owner}{about}_{behaviour}"


def track(tracker: int, owner: int, behaviour: int) -> Predicate:
    """``track(A{tracker}, p{owner}{tracker}_{behaviour})``: robot ``tracker`` tracks its
    ``behaviour``-th particle, named as robot ``owner``'s copy.

    >>> track(3, 1, 1).key
    'track(A3,p13_1)'
    """
    return Predicate("track", (robot(tracker), particle(owner, tracker, behaviour)))


def anchor(owner: int, behaviours: Sequence[int]) -> Predicate:
    """``anchor(A{owner}, p{owner}1_b1, p{owner}2_b2, ...)``: robot ``owner``'s common belief
    set is its particles b1 of robot 1, b2 of robot 2, ...

    >>> str(anchor(3, [1, 1, 2]))
    'anchor(A3, p31_1, p32_1, p33_2)'
    """
    return Predicate("anchor", (robot(owner), *(particle(owner, j, b)
                                                for j, b in enumerate(behaviours, start=1))))


def anchored_on(behaviour: int, n_robots: int) -> Formula:
    """Every robot anchors on its ``behaviour``-th particles: the consensus C_i ≡ C_j."""
    return And(tuple(anchor(i, [behaviour] * n_robots) for i in range(1, n_robots + 1)))


def _check_team(n_robots: int, n_particles: int) -> None:
    if not isinstance(n_robots, int) or not 2 <= n_robots <= MAX_ROBOTS:
        raise ModelError(f"robots: the team has 2 to {MAX_ROBOTS} robots, not {n_robots!r}")
    if not isinstance(n_particles, int) or n_particles < 2:
        raise ModelError(f"robots: each robot needs at least 2 particles, not {n_particles!r}")


def _robots(n_robots: int) -> tuple[str, ...]:
    return tuple(robot(i) for i in range(1, n_robots + 1))


def _all_copies(tracker: int, behaviour: int, n_robots: int) -> list[str]:
    return [track(tracker, owner, behaviour).key for owner in range(1, n_robots + 1)]


def initial_model(n_robots: int = 3) -> KripkeModel:
    """f_0: one world ``w0`` at disconnection, everyone tracking and anchoring on particle 1,
    common knowledge.

    >>> initial_model().check("C_{A1,A2,A3} (track(A3, p13_1) & anchor(A1, p11_1, p12_1, p13_1))")
    True
    """
    _check_team(n_robots, 2)
    atoms = [key for j in range(1, n_robots + 1) for key in _all_copies(j, 1, n_robots)]
    atoms += [anchor(i, [1] * n_robots).key for i in range(1, n_robots + 1)]
    agents = _robots(n_robots)
    return KripkeModel(
        agents=agents,
        world_names=("w0",),
        atoms=tuple(atoms),
        valuation=np.ones((1, len(atoms)), dtype=bool),
        knowledge={agent: Partition.total(1) for agent in agents},
        designated=(0,),
    )


def possible_failure(failing: int, n_robots: int = 3, n_particles: int = 4, *,
                     new_particle: int | None = None) -> EventModel:
    """A private event for robot ``failing``: ``skip`` (nothing happens) or ``fail_b`` (it now
    tracks its b-th particle, b = 2 .. n_particles, and anchors on it: the text's w1). Only the
    robot sees which; the others cannot tell and believe ``skip``. Designated: ``fail_b`` for
    ``new_particle`` b, else ``skip``.

    >>> failure = possible_failure(3, new_particle=2)
    >>> failure.event_names, failure.designated
    (('skip', 'fail_2', 'fail_3', 'fail_4'), (1,))
    >>> failure.belief["A1"].edges().tolist()
    [[0, 0], [1, 0], [2, 0], [3, 0]]
    """
    _check_team(n_robots, n_particles)
    if not isinstance(failing, int) or not 1 <= failing <= n_robots:
        raise ModelError(f"robots: no robot {failing!r} among A1..A{n_robots}")
    if new_particle is not None and not (isinstance(new_particle, int)
                                         and 2 <= new_particle <= n_particles):
        raise ModelError(f"robots: a failure makes a robot track one of its particles 2.."
                         f"{n_particles}, not {new_particle!r}")
    behaviours = list(range(2, n_particles + 1))
    names = ("skip", *(f"fail_{b}" for b in behaviours))
    staying = [1] * n_robots
    preconditions: list[Formula] = [Top()]
    postconditions: list[dict[str, Formula]] = [{}]
    for b in behaviours:
        moved = list(staying)
        moved[failing - 1] = b
        post: dict[str, Formula] = {key: Bottom() for key in _all_copies(failing, 1, n_robots)}
        post |= {key: Top() for key in _all_copies(failing, b, n_robots)}
        post[anchor(failing, staying).key] = Bottom()
        post[anchor(failing, moved).key] = Top()
        preconditions.append(track(failing, failing, 1))
        postconditions.append(post)
    n_events = len(names)
    knowledge: dict[str, Relation] = {}
    belief: dict[str, Relation] = {}
    for index, agent in enumerate(_robots(n_robots), start=1):
        if index == failing:
            knowledge[agent] = Partition.identity(n_events)
        else:
            knowledge[agent] = Partition.total(n_events)
            belief[agent] = SparseRelation.from_edges([(e, 0) for e in range(n_events)],
                                                      n_events)
    designated = 0 if new_particle is None else names.index(f"fail_{new_particle}")
    return EventModel(
        agents=_robots(n_robots),
        event_names=names,
        preconditions=tuple(preconditions),
        postconditions=tuple(postconditions),
        knowledge=knowledge,
        designated=(designated,),
        belief=belief,
    )


def _public(name: str, precondition: Formula, post: Mapping[str, Formula], n_robots: int
            ) -> EventModel:
    agents = _robots(n_robots)
    return EventModel(
        agents=agents,
        event_names=(name,),
        preconditions=(precondition,),
        postconditions=(dict(post),),
        knowledge={agent: Partition.total(1) for agent in agents},
        designated=(0,),
    )


def reconsider_anchors(n_robots: int = 3, n_particles: int = 4) -> EventModel:
    """The anchor rule, one public event ``reconsider``: a robot i anchored on its own new
    particle b returns to the common anchor when it believes every teammate still believes it
    on its first particle, ``B_Ai (B_Aj track(Ai, pji_1) & ...)`` (the text's w2).

    >>> rule = reconsider_anchors()
    >>> str(rule.postconditions[0]["anchor(A3,p31_1,p32_1,p33_2)"])
    'anchor(A3, p31_1, p32_1, p33_2) & !B_A3 (B_A1 track(A3, p13_1) & B_A2 track(A3, p23_1))'
    """
    _check_team(n_robots, n_particles)
    post: dict[str, Formula] = {}
    for i in range(1, n_robots + 1):
        teammates = [j for j in range(1, n_robots + 1) if j != i]
        beliefs = [Believes(robot(j), track(i, j, 1)) for j in teammates]
        still_believed = Believes(robot(i), beliefs[0] if len(beliefs) == 1
                                  else And(tuple(beliefs)))
        common = [1] * n_robots
        moved_anchors = []
        for b in range(2, n_particles + 1):
            moved = list(common)
            moved[i - 1] = b
            moved_anchors.append(anchor(i, moved))
            post[anchor(i, moved).key] = And((anchor(i, moved), Not(still_believed)))
        any_moved = moved_anchors[0] if len(moved_anchors) == 1 else Or(tuple(moved_anchors))
        post[anchor(i, common).key] = Or((anchor(i, common), And((any_moved, still_believed))))
    return _public("reconsider", Top(), post, n_robots)


def _present_set_name(present: Sequence[int]) -> str:
    return "meet_" + ("_".join(robot(i) for i in present) if present else "none")


def meeting(behaviour: int = 1, n_robots: int = 3) -> EventModel:
    """a_0 = p_ij,b ∢ p_ji,b: the ``behaviour``-th particles of all robots meet. One event per
    set of robots present (those tracking that particle); a present robot sees who else is
    present and connects with them; an absent one sees nothing. Every event is designated (the
    world decides which happens).

    >>> a0 = meeting()
    >>> a0.event_names[:3], len(a0.event_names)
    (('meet_none', 'meet_A1', 'meet_A2'), 8)
    >>> a0.knowledge["A3"]
    Partition(blocks=[[0, 1, 2, 4], [3], [5], [6], [7]])
    """
    _check_team(n_robots, 2)
    everyone = range(1, n_robots + 1)
    patterns = [subset for size in range(n_robots + 1)
                for subset in combinations(everyone, size)]
    preconditions: list[Formula] = []
    postconditions: list[dict[str, Formula]] = []
    met = {Observes(particle(i, j, behaviour), particle(j, i, behaviour)).key: Top()
           for i, j in combinations(everyone, 2)}
    for present in patterns:
        literals = [track(j, j, behaviour) if j in present else Not(track(j, j, behaviour))
                    for j in everyone]
        preconditions.append(And(tuple(literals)))
        post: dict[str, Formula] = dict(met)
        for i in everyone:
            for j in everyone:
                if i == j:
                    continue
                post[Observes(robot(i), particle(i, j, behaviour)).key] = (
                    Top() if i in present else Bottom())
                if i < j:
                    post[Observes(robot(i), robot(j)).key] = (
                        Top() if i in present and j in present else Bottom())
        postconditions.append(post)
    knowledge = {}
    for i in everyone:
        labels = np.array([k if i in present else -1 for k, present in enumerate(patterns)])
        knowledge[robot(i)] = Partition(labels)
    return EventModel(
        agents=_robots(n_robots),
        event_names=tuple(_present_set_name(present) for present in patterns),
        preconditions=tuple(preconditions),
        postconditions=tuple(postconditions),
        knowledge=knowledge,
        designated=tuple(range(len(patterns))),
    )


def anchor_advance(behaviour: int = 1, n_robots: int = 3) -> EventModel:
    """a_1 = anchor(A_j, p_ij,b+1 ∀ j): one public event ``advance`` moving every robot's anchor
    from its particles ``behaviour`` to ``behaviour + 1``, where the meeting did not reconnect
    the whole team.

    >>> str(anchor_advance(1, 2).preconditions[0])
    '!A1 @ A2'
    """
    _check_team(n_robots, 2)
    everyone = range(1, n_robots + 1)
    links = [Observes(robot(i), robot(j)) for i, j in combinations(everyone, 2)]
    reunited = links[0] if len(links) == 1 else And(tuple(links))
    post: dict[str, Formula] = {}
    for i in everyone:
        current = anchor(i, [behaviour] * n_robots)
        post[anchor(i, [behaviour + 1] * n_robots).key] = current
        post[current.key] = Bottom()
    return _public("advance", Not(reunited), post, n_robots)


def consensus_step(model: KripkeModel, behaviour: int = 1) -> KripkeModel:
    """eq:strategy, f_{b+1} = f_b ⊗ a_s with a_s = a_0 ⊗ a_1: the meeting of the b-th particles,
    belief revision, then the anchor advance to b + 1."""
    n_robots = len(model.agents)
    met = revise_beliefs(product_update(model, meeting(behaviour, n_robots)))
    return product_update(met, anchor_advance(behaviour, n_robots))


@dataclass(frozen=True, eq=False)
class Example:
    """The models of the example, stage by stage (see the module's docstring)."""

    start: KripkeModel
    after_failure: KripkeModel
    after_reconsidering: KripkeModel
    after_meeting_unrevised: KripkeModel
    after_meeting: KripkeModel
    after_advance: KripkeModel

    def stage(self, name: str) -> KripkeModel:
        """The model of the stage called ``name`` (a field name)."""
        if name not in STAGES:
            raise ModelError(f"robots: no stage {name!r} (stages: {', '.join(STAGES)})")
        return getattr(self, name)


def paper_example(n_robots: int = 3, n_particles: int = 4,
                  failures: Mapping[int, int] | Iterable[tuple[int, int]] = ((3, 2),)
                  ) -> Example:
    """Every stage of the example: f_0, the failures (``failures`` maps a robot to the particle
    it tracks after failing; by default A3 to particle 2; every robot may fail unseen), the
    anchor rule (f'_0), the meeting of the first particles (before and after belief revision)
    and the anchor advance (f_1 = f'_0 ⊗ a_s). Without any failure the meeting reunites the
    team and the advance raises ``UpdateError``: the strategy stops there.

    >>> small = paper_example(2, 2, {2: 2})
    >>> [small.stage(name).n_worlds for name in STAGES]
    [1, 4, 4, 4, 4, 3]
    """
    failed = dict(failures)
    for index in failed:
        if not isinstance(index, int) or not 1 <= index <= n_robots:
            raise ModelError(f"robots: no robot {index!r} among A1..A{n_robots}")
    start = initial_model(n_robots)
    model = start
    for index in range(1, n_robots + 1):
        model = product_update(model, possible_failure(index, n_robots, n_particles,
                                                       new_particle=failed.get(index)))
    after_failure = model
    after_reconsidering = product_update(after_failure, reconsider_anchors(n_robots,
                                                                           n_particles))
    unrevised = product_update(after_reconsidering, meeting(1, n_robots))
    after_meeting = revise_beliefs(unrevised)
    after_advance = product_update(after_meeting, anchor_advance(1, n_robots))
    return Example(start, after_failure, after_reconsidering, unrevised, after_meeting,
                   after_advance)


@dataclass(frozen=True)
class Claim:
    """A statement of the paper's text (or a direct consequence of it) as a formula, the stage
    of :class:`Example` where it is checked, and its expected truth value."""

    stage: str
    formula: str
    holds: bool
    says: str


_ANCHORS_1 = ("anchor(A1, p11_1, p12_1, p13_1) & anchor(A2, p21_1, p22_1, p23_1)"
              " & anchor(A3, p31_1, p32_1, p33_1)")
_ANCHORS_2 = ("anchor(A1, p11_2, p12_2, p13_2) & anchor(A2, p21_2, p22_2, p23_2)"
              " & anchor(A3, p31_2, p32_2, p33_2)")
_MET = "p12_1 @ p21_1 & p13_1 @ p31_1 & p23_1 @ p32_1"

#: The text's claims about its example, for ``paper_example()``.
PAPER_CLAIMS: tuple[Claim, ...] = (
    Claim("start", "K_A1 track(A1, p11_1)", True,
          "robot A1's knowledge and belief of his own state as K_1 track(A1, p11,1)"),
    Claim("start", "B_A1 track(A2, p12_1) & B_A1 track(A3, p13_1)", True,
          "A1's belief about his teammate's state: B_1 track(A_j, p1j,1), j in {2,3}"),
    Claim("start", "B_A1 B_A2 track(A1, p21_1) & B_A1 B_A3 track(A1, p31_1)", True,
          "empathy: B_1 B_j track(A1, p_j1,1), j in {2,3}"),
    Claim("start", f"C_{{A1,A2,A3}} ({_ANCHORS_1})", True,
          "the initial common belief propositions anchor(A_i, p_i1,1, p_i2,1, p_i3,1)"),
    Claim("after_failure", "K_A3 track(A3, p33_2)", True,
          "A3 experiences a failure such that track(A3, p33,2)"),
    Claim("after_failure", "anchor(A3, p31_1, p32_1, p33_2)", True,
          "and updates its common belief (w1)"),
    Claim("after_failure", "!track(A3, p13_1) & B_A1 track(A3, p13_1)", True,
          "A1 holds a false belief that A3 is still tracking the first particle"),
    Claim("after_failure", "!track(A3, p23_1) & B_A2 track(A3, p23_1)", True,
          "so does A2"),
    Claim("after_failure", "K_A1 track(A3, p13_1)", False,
          "a false belief is not knowledge: A1 only believes it"),
    Claim("after_failure", "B_A3 (B_A1 track(A3, p13_1) & B_A2 track(A3, p23_1))", True,
          "A3 subsequently reasons that A1 and A2 hold a false belief"),
    Claim("after_failure", "B_A1 anchor(A3, p31_1, p32_1, p33_1)", True,
          "the consensus is broken: A1 believes A3 still anchors on the first particles"),
    Claim("after_failure", f"CB_{{A1,A2,A3}} ({_ANCHORS_1})", False,
          "so the common belief set is not commonly believed"),
    Claim("after_reconsidering", "anchor(A3, p31_1, p32_1, p33_1) & track(A3, p33_2)", True,
          "A3 reverts its common belief in w2 to mirror the initial proposition"),
    Claim("after_reconsidering", f"C_{{A1,A2,A3}} ({_ANCHORS_1})", True,
          "the anchors agree again, and everyone knows the rule that made them agree"),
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
    Claim("after_meeting_unrevised", "B_A1 false", True,
          "without revision, the observation leaves A1 believing nothing (assumption 10)"),
    Claim("after_meeting", "B_A1 !track(A3, p13_1) & !B_A1 false", True,
          "after revision A1 believes what it now knows"),
    Claim("after_advance", f"C_{{A1,A2,A3}} ({_ANCHORS_2})", True,
          "all three agents update their common belief such that anchor(A_i, p_i1,2, p_i2,2, "
          "p_i3,2)"),
    Claim("after_advance", "track(A3, p33_2) & anchor(A3, p31_2, p32_2, p33_2)", True,
          "A3's new anchor is the particle it tracks: the team converges on it"),
)
