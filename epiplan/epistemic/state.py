"""One robot's epistemic state: a del_core pointed model seen from that robot, updated only by
what the robot itself observes, and the decisions it reads off it.

The model's designated worlds are those the robot cannot rule out, never the ground truth.
Knowledge relations are partitions (what each robot has observed), belief relations KD45
(teammates follow the common belief unless observed otherwise). After every update the model is
revised where an observation contradicted a belief, cut down to what the robot's decisions read
(:mod:`epiplan.epistemic.depth`: its own relations, then its teammates', two levels deep; whole
models with ``PaperStrategy(bounded_models=False)``) and given short names (``w0``, ...).

When each robot applies what:

- at the start (:func:`initial_model`, the paper's f_0): everyone tracks and anchors on its
  first particles, common knowledge;
- :meth:`EpistemicState.separated`, when the whole team stops being connected, and after each
  anchor advance: every robot may fail unseen from now on (for each robot the failure event,
  its own outcome ``stay`` designated, every outcome for teammates). Every robot sees the team
  fall apart and every robot computes the meetings, so all apply it at the same moment;
- :meth:`EpistemicState.failed`: the robot's own failure, at once, with the outcome it
  observed. Teammates apply nothing: they already consider every later particle possible, and
  the failure event is idempotent up to bisimulation, so their models stay exact;
- :meth:`EpistemicState.met`: the meeting a_0 of the anchor particles, with what the robot
  saw there, belief revision, then the reset (everyone was there) or the advance a_1;
- :meth:`EpistemicState.communicated`: a connected group shares its members' particles; while
  it stays connected its members see each other's failures (:meth:`EpistemicState.saw_failure`)
  until it parts (:meth:`EpistemicState.parted`: they may fail unseen by each other again);
- :meth:`EpistemicState.reunited`: the whole team is connected: particles reset.

>>> state = EpistemicState.start(TeamShape(2), robot=1)
>>> state.decisions().track, state.decisions().anchor, state.decisions().common_belief_set
(1, 1, ('p11_1', 'p12_1'))
>>> apart = state.separated()
>>> apart.holds("K_A1 track(A1, p11_1) & B_A1 track(A2, p12_1) & !K_A1 track(A2, p12_1)")
True
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from itertools import pairwise

import numpy as np

from del_core import (
    BudgetError,
    Checker,
    EventModel,
    Formula,
    KripkeModel,
    Partition,
    UpdateError,
    bounded_contraction,
    contract,
    contradicted_agents,
    generated_submodel,
    product_update,
    rename_worlds,
    revise_beliefs,
    without_false_atoms,
)
from epiplan.epistemic.depth import contraction_levels
from epiplan.epistemic.events import (
    STAY,
    communication_event,
    failure_event,
    meeting_name,
    outcome_name,
    present_robots,
    reset_event,
    sharing_name,
)
from epiplan.epistemic.names import PAPER_SPEEDS, TeamShape
from epiplan.epistemic.strategy import PAPER_STRATEGY, Decisions, Strategy
from epiplan.errors import EpiplanError

__all__ = ["EpistemicState", "initial_model", "settle", "apply_events", "apply_event",
           "may_fail_unseen", "behaviour_speeds", "Step"]


def initial_model(shape: TeamShape) -> KripkeModel:
    """f_0: one world ``w0``, everyone tracking and anchoring on its first particles, common
    knowledge (the team is connected and has shared everything).

    >>> initial_model(TeamShape(3)).check("C_{A1,A2,A3} anchor(A3, p31_1, p32_1, p33_1)")
    True
    """
    atoms = shape.initial_atoms
    return KripkeModel(shape.agents, ("w0",), atoms, np.ones((1, len(atoms)), dtype=bool),
                       {agent: Partition.total(1) for agent in shape.agents}, (0,))


def settle(model: KripkeModel, shape: TeamShape, strategy: Strategy = PAPER_STRATEGY
           ) -> KripkeModel:
    """The model after an update, made ready for the next: contradicted beliefs revised by the
    strategy's plausibility, worlds no designated world reaches and atoms false everywhere
    dropped, contracted to what the strategy's decisions need (as the observer's), renamed."""
    return _compact(_revised(model, shape, strategy), contraction_levels(shape, strategy, None))


def _revised(model: KripkeModel, shape: TeamShape, strategy: Strategy) -> KripkeModel:
    if not contradicted_agents(model):
        return model  # the usual case: no plausibility ranks to compute
    return revise_beliefs(model, strategy.plausibility(shape, model))


def _compact(model: KripkeModel, levels: tuple[tuple[str, ...], ...] | None) -> KripkeModel:
    """The model cut to what its designated worlds see along ``levels`` (the agents of each
    nesting level; None: every world they reach, contracted by bisimulation), renamed."""
    if levels is None:
        return rename_worlds(contract(without_false_atoms(generated_submodel(model))))
    return rename_worlds(bounded_contraction(without_false_atoms(model), len(levels), levels))


#: One step of an update: an event model, its events the robot cannot rule out, and what it is
#: (for error messages).
Step = tuple[EventModel, Sequence[int | str], str]


def apply_events(model: KripkeModel, steps: Iterable[Step], shape: TeamShape,
                 strategy: Strategy, *, robot: int | None = None) -> KripkeModel:
    """``model`` updated by each step in turn (contradicted beliefs revised after each; cut to
    what the designated worlds reach and contracted whenever the model has doubled since it was
    last contracted, which bounds the growth without contracting after every step, and after a
    public event, which leaves fewer valuations to tell apart before the next steps), then
    compacted and renamed; an ``EpiplanError`` naming the step when an update is impossible or
    would outgrow del_core's size budget.
    The result keeps what ``robot``'s decisions read (the observer's views of every robot
    when ``robot`` is None: :mod:`epiplan.epistemic.depth`)."""
    steps = list(steps)
    levels = contraction_levels(shape, strategy, robot)
    contracted = model.n_worlds
    for index, (event_model, designated, what) in enumerate(steps):
        chosen = tuple(designated)
        if not chosen:
            raise EpiplanError(f"{what}: no event of the model matches what was observed")
        try:
            updated = product_update(model, event_model.with_designated(chosen))
        except UpdateError as error:
            raise EpiplanError(f"{what}: the model rules this out ({error})") from None
        except BudgetError as error:  # a team too big for explicit models at this event
            raise EpiplanError(f"{what}: {error} (explicit models of this team outgrow it; a "
                               "smaller team keeps them within it)") from None
        model = _revised(updated, shape, strategy)
        grown = model.n_worlds > 2 * contracted
        public = event_model.n_events == 1  # an advance or a reset: fewer valuations after it
        if (grown or public) and index < len(steps) - 1:
            model = _compact(model, levels)
            contracted = model.n_worlds
    return _compact(model, levels)


def apply_event(model: KripkeModel, event_model: EventModel, designated: Iterable[int | str],
                shape: TeamShape, strategy: Strategy, *, what: str, robot: int | None = None
                ) -> KripkeModel:
    """``model`` updated with ``event_model`` pointed at ``designated``, then settled (one step
    of :func:`apply_events`)."""
    return apply_events(model, [(event_model, tuple(designated), what)], shape, strategy,
                        robot=robot)


def may_fail_unseen(robots: Iterable[int], viewer: int | None, shape: TeamShape, what: str
                    ) -> list[Step]:
    """The steps "from now on each of ``robots`` may fail unseen": each one's failure event,
    seen by ``viewer`` (a robot, or None for the observer, who sees the truth): outcome
    ``stay`` for the viewer itself and for the observer, every outcome for the viewer's
    teammates."""
    steps: list[Step] = []
    for j in robots:
        event = failure_event(shape, j)
        designated = event.event_names if viewer is not None and j != viewer else (STAY,)
        steps.append((event, designated, f"{what}: A{j} may fail unseen"))
    return steps


def behaviour_speeds(speeds: Sequence[float], cap: float) -> tuple[float, ...]:
    """A robot's behaviours after a reset, given its speed cap: the speeds at or below the cap,
    padded with the slowest so that the number of behaviours stays fixed.

    >>> behaviour_speeds((2.0, 1.0, 0.5), 1.2)
    (1.0, 0.5, 0.5)
    """
    kept = [s for s in speeds if s <= cap] or [min(speeds)]
    return tuple(kept + [kept[-1]] * (len(speeds) - len(kept)))


@dataclass(frozen=True, eq=False)
class EpistemicState:
    """Robot ``robot``'s model and what it knows of the team's behaviours: ``speeds[j - 1]`` is
    robot j's behaviours (speeds, most likely first) as the team last shared them.
    ``connected``: the whole team is connected; ``group``: the teammates it is connected with
    while the team is apart (after a communication, until they part). Immutable: every update
    returns a new state."""

    shape: TeamShape
    robot: int
    model: KripkeModel
    speeds: tuple[tuple[float, ...], ...]
    strategy: Strategy = PAPER_STRATEGY
    connected: bool = True
    group: frozenset[int] = frozenset()

    @classmethod
    def start(cls, shape: TeamShape, robot: int, speeds: Sequence[float] = PAPER_SPEEDS,
              strategy: Strategy = PAPER_STRATEGY) -> EpistemicState:
        """Robot ``robot`` of a connected team at f_0, every robot with behaviours ``speeds``."""
        shape.check_robot(robot)
        nominal = tuple(float(s) for s in speeds)
        if len(nominal) != shape.n_behaviours:
            raise EpiplanError(f"speeds: {len(nominal)} speeds for {shape.n_behaviours} "
                               "behaviours")
        if any(not np.isfinite(s) or s <= 0 for s in nominal) or any(
                a < b for a, b in pairwise(nominal)):
            raise EpiplanError(f"speeds: behaviours need positive speeds, most likely (fastest) "
                               f"first, not {nominal}")
        return cls(shape, robot, initial_model(shape), (nominal,) * shape.n_robots, strategy)

    # -- reading the model ------------------------------------------------------------------

    @property
    def name(self) -> str:
        """The robot's agent name."""
        return self.shape.robot(self.robot)

    @cached_property
    def checker(self) -> Checker:
        """One checker of the current model (its memo serves every query of this state)."""
        return Checker(self.model)

    def holds(self, formula: Formula | str) -> bool:
        """Whether the formula holds at every world the robot cannot rule out."""
        return self.checker.check(formula)

    def decisions(self) -> Decisions:
        """What the robot decides now (the strategy's reading of the model, read once per
        state)."""
        return self._decisions

    @cached_property
    def _decisions(self) -> Decisions:
        return self.strategy.decisions(self)

    @property
    def tracked(self) -> int:
        """The particle index the robot knows it tracks."""
        return self.decisions().track

    def _updated(self, event_model: EventModel, designated: Iterable[int | str], what: str
                 ) -> EpistemicState:
        model = apply_event(self.model, event_model, designated, self.shape, self.strategy,
                            robot=self.robot,
                            what=f"robot {self.name}: {what}")
        return replace(self, model=model)

    # -- events ----------------------------------------------------------------------------

    def separated(self) -> EpistemicState:
        """The whole team is no longer connected: from now on any robot may fail unseen."""
        if not self.connected:
            raise EpiplanError(f"robot {self.name}: separation: the team is already apart")
        return replace(self._may_fail_unseen(self.shape.robots, "separation"), connected=False)

    def _may_fail_unseen(self, robots: Iterable[int], what: str) -> EpistemicState:
        """From now on each of ``robots`` may fail unseen (:func:`may_fail_unseen`)."""
        steps = may_fail_unseen(robots, self.robot, self.shape, f"robot {self.name}: {what}")
        return replace(self, model=apply_events(self.model, steps, self.shape, self.strategy,
                                                robot=self.robot))

    def failed(self, speed_cap: float) -> EpistemicState:
        """The robot can no longer exceed ``speed_cap``: it tracks the most likely particle it
        can still follow (the first whose speed is at most the cap; a faster robot can always
        emulate a slower particle). Unchanged if it can still follow its particle. While the
        team is connected the model stays f_0 and only the robot's own behaviours change; the
        team learns them at its next reset (:meth:`reunited` with the shared caps), which a
        connected team performs at every step."""
        cap = float(speed_cap)
        mine = self.speeds[self.robot - 1]
        if not np.isfinite(cap) or cap < 0:
            raise EpiplanError(f"robot {self.name}: failure: a speed cap is a speed, not {cap}")
        if self.connected:
            speeds = list(self.speeds)
            speeds[self.robot - 1] = behaviour_speeds(mine, cap)
            return replace(self, speeds=tuple(speeds))
        current = self.tracked
        if cap >= mine[current - 1]:
            return self
        suitable = [b for b in self.shape.behaviours if mine[b - 1] <= cap]
        if not suitable:
            raise EpiplanError(f"robot {self.name}: failure: its speed cap {cap:g} m/s is below "
                               f"its slowest behaviour ({mine[-1]:g} m/s): no particle left to "
                               "track")
        return self._moved_to(suitable[0], f"failure to particle {suitable[0]}")

    def _moved_to(self, behaviour: int, what: str) -> EpistemicState:
        event = failure_event(self.shape, self.robot, observers=self.group)
        return self._updated(event, [outcome_name(behaviour)], what)

    def saw_failure(self, teammate: int, behaviour: int) -> EpistemicState:
        """A teammate of the robot's connected group failed and now tracks its
        ``behaviour``-th particle: the group sees it (the same failure event the teammate
        applies, with the outcome seen)."""
        self.shape.check_robot(teammate, f"robot {self.name}: failure seen")
        if teammate not in self.group:
            raise EpiplanError(f"robot {self.name}: failure of A{teammate}: it is not connected "
                               "with that robot, so it cannot see it")
        observers = (self.group | {self.robot}) - {teammate}
        event = failure_event(self.shape, teammate, observers=observers)
        return self._updated(event, [outcome_name(behaviour)],
                             f"failure of A{teammate} to particle {behaviour}, seen")

    def parted(self) -> EpistemicState:
        """The robot's connected group parts: its members may fail unseen by each other again
        (for each member the failure event, the robot's own outcome ``stay``, every outcome of
        the others)."""
        if not self.group:
            raise EpiplanError(f"robot {self.name}: parting: it is not connected with anyone")
        state = self._may_fail_unseen(sorted(self.group | {self.robot}), "parting")
        return replace(state, group=frozenset())

    def met(self, present: bool, seen: Iterable[int] = ()) -> EpistemicState:
        """The anchor particles meet (a_0). ``present``: the robot is at its anchor particle;
        ``seen``: the teammates it saw there. A robot absent from its own particle's meeting is
        treated as failing to its next particle just before a_0 (it lagged or detoured). Then
        belief revision, and the reset if everyone was there, else the advance a_1 after which
        anyone may fail unseen again. At the last particle, a meeting someone misses changes
        nothing (the anchor stays and meetings repeat). A connected group parts first: the
        meeting starts from everyone apart."""
        if self.connected:
            raise EpiplanError(f"robot {self.name}: meeting: the team is connected; meetings "
                               "happen only while it is apart")
        if self.group:
            return self.parted().met(present, seen)
        decisions = self.decisions()
        anchor = decisions.anchor
        if anchor is None:
            raise EpiplanError(f"robot {self.name}: meeting: it does not know its anchor")
        seen_set = frozenset(seen)
        for j in seen_set:
            self.shape.check_robot(j, f"robot {self.name}: meeting: seen")
        if self.robot in seen_set or (seen_set and not present):
            raise EpiplanError(f"robot {self.name}: meeting: a robot sees teammates there only "
                               "when present, and not itself")
        here = present and decisions.track == anchor
        everyone = here and len(seen_set) == self.shape.n_robots - 1
        if anchor == self.shape.n_behaviours and not everyone:
            return self
        state = self
        if decisions.track == anchor and not present:
            state = state._moved_to(anchor + 1, f"meeting of particles {anchor}: absent, "
                                    f"so on to particle {anchor + 1}")
        elif decisions.track != anchor and seen_set:
            raise EpiplanError(f"robot {self.name}: meeting: it tracks particle "
                               f"{decisions.track}, not the anchor {anchor}, so it is not there")
        event = self.strategy.meeting_event(self.shape, anchor, state.model)
        if here:
            designated = [meeting_name(seen_set | {self.robot})]
            if designated[0] not in event.event_names:
                raise EpiplanError(f"robot {self.name}: meeting of particles {anchor}: seeing "
                                   f"{sorted(seen_set)} there is impossible in its model")
        else:
            designated = [name for name in event.event_names
                          if self.robot not in present_robots(name)]
        steps: list[Step] = [(event, tuple(designated),
                              f"robot {self.name}: meeting of particles {anchor}")]
        if everyone:
            steps.append((reset_event(self.shape), (0,), f"robot {self.name}: reset"))
        else:
            steps.append((self.strategy.advance_event(self.shape, anchor), (0,),
                          f"robot {self.name}: anchor advance from particles {anchor}"))
            steps += may_fail_unseen(self.shape.robots, self.robot, self.shape,
                                     f"robot {self.name}: after the advance")
        model = apply_events(state.model, steps, self.shape, self.strategy, robot=self.robot)
        return replace(state, model=model, connected=everyone)

    def communicated(self, group: Iterable[int], tracks: Mapping[int, int]) -> EpistemicState:
        """The robot's connected ``group`` shared what each member tracks (``tracks[j]``, from
        their messages): it becomes common knowledge in the group; the others learn nothing.
        The group stays connected, seeing its members' failures, until it parts."""
        members = frozenset(group)
        if self.robot not in members:
            raise EpiplanError(f"robot {self.name}: communication: it is not in the group "
                               f"{sorted(members)}")
        if set(tracks) != set(members):
            raise EpiplanError(f"robot {self.name}: communication: the messages name robots "
                               f"{sorted(tracks)}, the group is {sorted(members)}")
        if self.group and self.group | {self.robot} != members:
            raise EpiplanError(f"robot {self.name}: communication: it is connected with "
                               f"{sorted(self.group)}; that group parts before another forms")
        event = communication_event(self.shape, members, self.model)
        name = sharing_name(tracks)
        if name not in event.event_names:
            raise EpiplanError(f"robot {self.name}: communication: the tracks "
                               f"{dict(sorted(tracks.items()))} are impossible in its model")
        state = self._updated(event, [name], f"communication in {sorted(members)}")
        return replace(state, group=members - {self.robot})

    def reunited(self, speed_caps: Sequence[float] | None = None) -> EpistemicState:
        """The whole team is connected and shares everything: particles reset (every robot on
        its first particle, anchor 1), and each robot's behaviours become those its speed cap
        (``speed_caps[j - 1]``, shared by messages) allows."""
        state = self._updated(reset_event(self.shape), [0], "reset")
        speeds = self.speeds if speed_caps is None else tuple(
            behaviour_speeds(own, cap) for own, cap in zip(self.speeds, speed_caps, strict=True))
        return replace(state, speeds=speeds, connected=True, group=frozenset())
