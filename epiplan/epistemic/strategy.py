"""Strategies: which event models a meeting and an anchor advance are, how plausible each world
is when a belief must be revised, and how a robot reads its decisions off its model.

The paper's consensus strategy (eq. ``eq:strategy``, f_{b+1} = f_b ⊗ a_s with a_s = a_0 ⊗ a_1)
is :data:`PAPER_STRATEGY`. A user can verify a strategy of their own by passing another object
with the same four members to :class:`~epiplan.epistemic.team.Team` and running the properties
of :mod:`epiplan.testing` on it.

>>> from epiplan.epistemic.names import TeamShape
>>> PAPER_STRATEGY.advance_event(TeamShape(2), 1).event_names
('advance_1',)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Protocol, runtime_checkable

import numpy as np

from del_core import Believes, Checker, EventModel, Formula, Knows, KripkeModel
from epiplan.epistemic.events import advance_event, meeting_event
from epiplan.epistemic.names import TeamShape

__all__ = ["PAPER_STRATEGY", "Decisions", "PaperStrategy", "Queries", "RobotModel", "Strategy",
           "queries"]


@dataclass(frozen=True)
class Decisions:
    """What a robot decides from its model, each the answer to a formula query on it.

    ``track``: the b with ``K_Ai track(Ai, pii_b)``; ``anchor``: the b with
    ``K_Ai anchor(Ai, pi1_b, ..., piN_b)`` (None if it knows none); ``common_belief_set``: C_i,
    the particles of that anchor; ``believed[j]``: the b with ``B_Ai track(Aj, pij_b)``;
    ``believed_by[j]``: the b with ``B_Ai B_Aj track(Ai, pji_b)``, what robot i believes j
    believes it tracks (None where no single b is believed)."""

    robot: int
    track: int
    anchor: int | None
    common_belief_set: tuple[str, ...]
    believed: Mapping[int, int | None]
    believed_by: Mapping[int, int | None]

    @property
    def misjudged_by(self) -> tuple[int, ...]:
        """The teammates believed to hold a false belief about this robot's particle
        (``B_Ai B_Aj track(Ai, pji_b)`` for a b other than the one it tracks)."""
        return tuple(j for j, b in self.believed_by.items() if b is not None and b != self.track)


@dataclass(frozen=True)
class Queries:
    """The decision formulas of one robot of one team shape, built once: ``own[b]`` is
    ``K_Ai track(Ai, pii_b)``, ``anchor[b]`` is ``K_Ai anchor(...)``, ``believed[j][b]`` is
    ``B_Ai track(Aj, pij_b)`` and ``believed_by[j][b]`` is ``B_Ai B_Aj track(Ai, pji_b)``."""

    own: Mapping[int, Formula]
    anchor: Mapping[int, Formula]
    believed: Mapping[int, Mapping[int, Formula]]
    believed_by: Mapping[int, Mapping[int, Formula]]


@lru_cache(maxsize=256)
def queries(shape: TeamShape, robot: int) -> Queries:
    """The decision formulas of robot ``robot`` (cached per team shape)."""
    me = shape.robot(robot)
    teammates = [j for j in shape.robots if j != robot]
    return Queries(
        own={b: Knows(me, shape.track(robot, b)) for b in shape.behaviours},
        anchor={b: Knows(me, shape.anchor(robot, b)) for b in shape.behaviours},
        believed={j: {b: Believes(me, shape.track(j, b, owner=robot)) for b in shape.behaviours}
                  for j in teammates},
        believed_by={j: {b: Believes(me, Believes(shape.robot(j),
                                                  shape.track(robot, b, owner=j)))
                         for b in shape.behaviours} for j in teammates},
    )


def _the_one(checker: Checker, formulas: Mapping[int, Formula]) -> int | None:
    """The single key whose formula holds, or None when none or several do."""
    holding = [b for b, formula in formulas.items() if checker.check(formula)]
    return holding[0] if len(holding) == 1 else None


def tracked_behaviours(shape: TeamShape, model: KripkeModel) -> np.ndarray:
    """For every world, the behaviour each robot tracks there: an array worlds x robots (0
    where a world makes a robot track nothing, which no model of the strategy has)."""
    tracks = np.zeros((model.n_worlds, shape.n_robots), dtype=np.int64)
    for column, j in enumerate(shape.robots):
        for b in shape.behaviours:
            tracks[model.atom_extension(shape.track(j, b).key), column] = b
    return tracks


class RobotModel(Protocol):
    """What a strategy reads of a robot's epistemic state (an
    :class:`~epiplan.epistemic.state.EpistemicState` is one): the team's shape, the robot, and
    a checker over the robot's own model."""

    @property
    def shape(self) -> TeamShape: ...

    @property
    def robot(self) -> int: ...

    @property
    def checker(self) -> Checker: ...


@runtime_checkable
class Strategy(Protocol):
    """What a consensus strategy decides: the meeting and advance event models, the
    plausibility of worlds for belief revision, and the reading of decisions."""

    name: str

    def meeting_event(self, shape: TeamShape, behaviour: int, model: KripkeModel
                      ) -> EventModel:
        """a_0 for the ``behaviour``-th particles, for a robot whose model is ``model``."""
        ...

    def advance_event(self, shape: TeamShape, behaviour: int) -> EventModel:
        """a_1 after the meeting of the ``behaviour``-th particles."""
        ...

    def plausibility(self, shape: TeamShape, model: KripkeModel) -> np.ndarray:
        """A rank per world, lower is more likely: what a contradicted robot comes to believe."""
        ...

    def decisions(self, state: RobotModel) -> Decisions:
        """What the robot of ``state`` decides from its model."""
        ...


@dataclass(frozen=True)
class PaperStrategy:
    """The paper's consensus strategy: a_0 as :func:`~epiplan.epistemic.events.meeting_event`,
    a_1 as :func:`~epiplan.epistemic.events.advance_event`, and revision to the most likely
    behaviours still consistent with knowledge (a world's rank is how many behaviours past the
    first its robots are, summed: fewest failures first).

    ``bounded_models``: each robot's model is kept only as deep as its decisions look
    (:mod:`epiplan.epistemic.depth`: exact for every decision, small at any team size and
    history); False keeps whole models (exact for every formula, common knowledge included,
    with S5 knowledge and KD45 belief, but growing with every group talk)."""

    name: str = "paper"
    bounded_models: bool = True

    def meeting_event(self, shape: TeamShape, behaviour: int, model: KripkeModel
                      ) -> EventModel:
        return meeting_event(shape, behaviour, model)

    def advance_event(self, shape: TeamShape, behaviour: int) -> EventModel:
        return advance_event(shape, behaviour)

    def plausibility(self, shape: TeamShape, model: KripkeModel) -> np.ndarray:
        return tracked_behaviours(shape, model).sum(axis=1)

    def decision_formulas(self, shape: TeamShape, robot: int) -> tuple[Formula, ...]:
        """Every formula :meth:`decisions` asks of robot ``robot``'s model (their deepest
        modal depth is how deep the models stay exact: :mod:`epiplan.epistemic.depth`)."""
        asked = queries(shape, robot)
        return (*asked.own.values(), *asked.anchor.values(),
                *(f for by_b in asked.believed.values() for f in by_b.values()),
                *(f for by_b in asked.believed_by.values() for f in by_b.values()))

    def decisions(self, state: RobotModel) -> Decisions:
        asked = queries(state.shape, state.robot)
        checker = state.checker
        track = _the_one(checker, asked.own)
        if track is None:
            from epiplan.errors import EpiplanError

            raise EpiplanError(f"robot {state.shape.robot(state.robot)} does not know which "
                               "particle it tracks: the strategy's events hid the robot's own "
                               "state from it")
        anchor = _the_one(checker, asked.anchor)
        cbs = () if anchor is None else state.shape.common_belief_set(state.robot, anchor)
        return Decisions(
            robot=state.robot,
            track=track,
            anchor=anchor,
            common_belief_set=cbs,
            believed={j: _the_one(checker, f) for j, f in asked.believed.items()},
            believed_by={j: _the_one(checker, f) for j, f in asked.believed_by.items()},
        )


#: The paper's strategy, the default everywhere.
PAPER_STRATEGY = PaperStrategy()
