"""The event models of the consensus strategy, one builder per event of the paper.

Each returns a del_core :class:`~del_core.EventModel` with every event designated; a robot
applies it with the events it cannot tell from what it observed (``with_designated``), and the
observer model with the actual one. Knowledge relations over events are partitions (what each
robot observes); where a robot cannot see an event, its belief goes to "nothing happened", so
belief is KD45, constant on each knowledge cell and inside it.

- :func:`failure_event`: robot j's ontic change from the particle it tracks to a later one
  (the paper's "a failure can cause the robot to track either the second or third particle",
  tracking the most likely particle of the suitable set P^t_j). Private to j and the robots
  that ``observe`` it; the others consider every outcome possible and believe ``stay``. The
  same event with every outcome designated is "j may have failed since last seen".
- :func:`meeting_event`: a_0 = p_ij,b ∢ p_ji,b, the b-th particles meet. A robot is present
  exactly when it tracks its b-th particle; present robots see who else is present (the
  paper's cases i, ii and iv), an absent robot sees nothing (case iii).
- :func:`advance_event`: a_1 = anchor(A_j, p_ij,b+1 ∀ j), public: every anchor moves to the
  (b+1)-th particles and every robot tracking an earlier particle moves onto its (b+1)-th.
- :func:`communication_event`: a connected group shares its members' tracked particles; the
  others do not see it happen and believe it did not.
- :func:`reset_event`: the whole team is connected; particles reset to the robots' states
  (every robot tracks its first particle again) and the anchor returns to the first.

>>> from epiplan.epistemic.names import TeamShape
>>> shape = TeamShape(2)
>>> failure = failure_event(shape, 2)
>>> failure.event_names, failure.knowledge["A1"], failure.knowledge["A2"]
(('stay', 'to_2', 'to_3'), Partition(blocks=[[0, 1, 2]]), Partition(blocks=[[0], [1], [2]]))
>>> meeting_event(shape, 1).event_names
('meet_none', 'meet_A1', 'meet_A2', 'meet_A1_A2')
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from functools import lru_cache
from itertools import combinations

import numpy as np

from del_core import (
    And,
    Bottom,
    EventModel,
    Formula,
    KripkeModel,
    Not,
    Or,
    Partition,
    SparseRelation,
    Top,
)
from epiplan.epistemic.names import TeamShape
from epiplan.errors import EpiplanError

__all__ = [
    "STAY",
    "SILENT",
    "failure_event",
    "outcome_name",
    "meeting_event",
    "meeting_name",
    "present_robots",
    "advance_event",
    "communication_event",
    "sharing_name",
    "reset_event",
]

#: The failure event's "nothing happened" outcome.
STAY = "stay"

#: The communication event's "no communication" alternative, which outsiders believe.
SILENT = "silent"

#: One ``true`` and one ``false`` node for every postcondition (shared nodes make the product's
#: grouping of equal postconditions an identity test).
TOP, BOTTOM = Top(), Bottom()


def _any(formulas: list[Formula]) -> Formula:
    return formulas[0] if len(formulas) == 1 else Or(tuple(formulas))


def _all(formulas: list[Formula]) -> Formula:
    return formulas[0] if len(formulas) == 1 else And(tuple(formulas))


def _seen_by_some(n_events: int, seeing: Iterable[str], agents: tuple[str, ...],
                  believed: int | None) -> tuple[dict[str, Partition], dict[str, SparseRelation]]:
    """Knowledge: the ``seeing`` agents tell every event apart, the others none; belief of the
    others: event ``believed`` from every event (when given)."""
    seeing = set(seeing)
    knowledge = {agent: Partition.identity(n_events) if agent in seeing
                 else Partition.total(n_events) for agent in agents}
    belief = {}
    if believed is not None:
        blind = SparseRelation.from_edges([(e, believed) for e in range(n_events)], n_events)
        belief = {agent: blind for agent in agents if agent not in seeing}
    return knowledge, belief


def outcome_name(behaviour: int) -> str:
    """The name of the failure outcome "now tracking the ``behaviour``-th particle"."""
    return f"to_{behaviour}"


def _move_to(shape: TeamShape, robot: int, behaviour: int) -> dict[str, Formula]:
    post: dict[str, Formula] = {}
    for b in shape.behaviours:
        for key in shape.track_keys(robot, b):
            post[key] = TOP if b == behaviour else BOTTOM
    return post


def failure_event(shape: TeamShape, robot: int, *, observers: Iterable[int] = ()) -> EventModel:
    """Robot ``robot`` may fail: ``stay``, or ``to_u`` (it now tracks its u-th particle,
    possible from any earlier one) for u = 2 .. Nb: the paper's failure after which robot j
    tracks the most likely particle of its suitable set P^t_j. The robot and ``observers``
    (robots connected to it) see which; the others cannot tell and believe ``stay``. Every
    event is designated: applied so, it is "the robot may have failed since last seen".

    >>> from epiplan.epistemic.names import TeamShape
    >>> str(failure_event(TeamShape(2), 1).preconditions[2])
    'track(A1, p11_1) | track(A1, p11_2)'
    """
    shape.check_robot(robot, "failure")
    seeing = frozenset({robot} | {shape.check_robot(o, "failure observer") for o in observers})
    return _failure_event(shape, robot, seeing)


@lru_cache(maxsize=1024)
def _failure_event(shape: TeamShape, robot: int, seeing: frozenset[int]) -> EventModel:
    names = [STAY]
    preconditions: list[Formula] = [TOP]
    postconditions: list[Mapping[str, Formula]] = [{}]
    for u in list(shape.behaviours)[1:]:
        names.append(outcome_name(u))
        preconditions.append(_any([shape.track(robot, t) for t in range(1, u)]))
        postconditions.append(_move_to(shape, robot, u))
    knowledge, belief = _seen_by_some(len(names), {shape.robot(j) for j in seeing},
                                      shape.agents, believed=0)
    return EventModel(shape.agents, tuple(names), tuple(preconditions), tuple(postconditions),
                      knowledge, tuple(range(len(names))), belief)


def meeting_name(present: Iterable[int]) -> str:
    """The name of the meeting event where exactly ``present`` are there."""
    robots = sorted(present)
    return "meet_" + ("_".join(f"A{i}" for i in robots) if robots else "none")


def present_robots(event_name: str) -> frozenset[int]:
    """The robots present in the meeting event called ``event_name`` (see :func:`meeting_name`).

    >>> sorted(present_robots("meet_A1_A3")), present_robots("meet_none")
    ([1, 3], frozenset())
    """
    body = event_name.removeprefix("meet_")
    if body == "none":
        return frozenset()
    return frozenset(int(part[1:]) for part in body.split("_"))


def _presence_patterns(shape: TeamShape, behaviour: int, model: KripkeModel | None
                       ) -> list[frozenset[int]]:
    """The sets of robots tracking their ``behaviour``-th particle: every subset, or (given a
    model) only those some world of it has, so the event model stays as small as the model."""
    if model is None:
        return [frozenset(s) for size in range(shape.n_robots + 1)
                for s in combinations(shape.robots, size)]
    columns = np.column_stack([model.atom_extension(shape.track(j, behaviour).key)
                               for j in shape.robots])
    rows = np.unique(columns, axis=0)
    patterns = [frozenset(j for j, here in zip(shape.robots, row, strict=True) if here)
                for row in rows]
    return sorted(patterns, key=lambda s: (len(s), sorted(s)))


@lru_cache(maxsize=64)
def _meeting_atoms(shape: TeamShape, behaviour: int) -> tuple[
        tuple[Formula, ...], tuple[Formula, ...], tuple[str, ...],
        tuple[tuple[int, str], ...], tuple[tuple[int, int, str], ...]]:
    """What every meeting event of the ``behaviour``-th particles is made of, built once: each
    robot's "tracks it" literal and its negation, the particles' meeting atoms, each robot's
    in-range atoms and each pair's connection atom."""
    tracking = tuple(shape.track(j, behaviour) for j in shape.robots)
    meet = tuple(shape.particles_meet(i, j, behaviour).key for i, j in shape.pairs())
    in_range = tuple((i, shape.in_range_of_particle(i, j, behaviour).key)
                     for i in shape.robots for j in shape.robots if i != j)
    links = tuple((i, j, shape.connected(i, j).key) for i, j in shape.pairs())
    return tracking, tuple(Not(t) for t in tracking), meet, in_range, links


def meeting_event(shape: TeamShape, behaviour: int, model: KripkeModel | None = None
                  ) -> EventModel:
    """a_0 for the ``behaviour``-th particles: one event per set of robots present (those
    tracking that particle), all designated. Every pair of particles meets
    (``pij_b @ pji_b``); a present robot is in range of its particles (``Ai @ pij_b``), sees
    who else is present and connects with them (``Ai @ Aj``); an absent robot sees nothing.
    Given ``model``, only the presence sets some world of it has become events (the others'
    preconditions hold nowhere), instead of all 2^N.

    >>> from epiplan.epistemic.names import TeamShape
    >>> a0 = meeting_event(TeamShape(3), 1)
    >>> a0.knowledge["A3"]
    Partition(blocks=[[0, 1, 2, 4], [3], [5], [6], [7]])
    """
    shape.check_behaviour(behaviour, "meeting")
    patterns = _presence_patterns(shape, behaviour, model)
    tracking, not_tracking, meet, in_range, links = _meeting_atoms(shape, behaviour)
    met = dict.fromkeys(meet, TOP)
    preconditions: list[Formula] = []
    postconditions: list[Mapping[str, Formula]] = []
    for present in patterns:
        preconditions.append(_all([tracking[j - 1] if j in present else not_tracking[j - 1]
                                   for j in shape.robots]))
        post: dict[str, Formula] = dict(met)
        post.update((key, TOP if i in present else BOTTOM) for i, key in in_range)
        post.update((key, TOP if i in present and j in present else BOTTOM)
                    for i, j, key in links)
        postconditions.append(post)
    knowledge = {
        shape.robot(i): Partition(np.array([k if i in present else -1
                                            for k, present in enumerate(patterns)]))
        for i in shape.robots
    }
    return EventModel(shape.agents, tuple(meeting_name(p) for p in patterns),
                      tuple(preconditions), tuple(postconditions), knowledge,
                      tuple(range(len(patterns))))


def _public(shape: TeamShape, name: str, precondition: Formula, post: Mapping[str, Formula]
            ) -> EventModel:
    return EventModel(shape.agents, (name,), (precondition,), (dict(post),),
                      {agent: Partition.total(1) for agent in shape.agents}, (0,))


def _cleared_observations(shape: TeamShape) -> dict[str, Formula]:
    return {key: BOTTOM for key in shape.observation_keys}


@lru_cache(maxsize=256)
def advance_event(shape: TeamShape, behaviour: int, *, move_tracks: bool = True) -> EventModel:
    """a_1 after the meeting of the ``behaviour``-th particles, public, where not every robot
    was present: every anchor moves to the (b+1)-th particles and (with ``move_tracks``) every
    robot tracking a particle before b+1 moves onto its (b+1)-th; the meeting's observability
    atoms are cleared. At b = Nb the anchor stays and only the atoms are cleared.

    >>> from epiplan.epistemic.names import TeamShape
    >>> a1 = advance_event(TeamShape(2), 1)
    >>> str(a1.preconditions[0])
    '!(track(A1, p11_1) & track(A2, p22_1))'
    >>> str(a1.postconditions[0]["track(A2,p12_2)"])
    'track(A2, p22_1) | track(A2, p22_2)'
    """
    shape.check_behaviour(behaviour, "advance")
    everyone = Not(_all([shape.track(j, behaviour) for j in shape.robots]))
    post = _cleared_observations(shape)
    following = behaviour + 1
    if following <= shape.n_behaviours:
        for i in shape.robots:
            post[shape.anchor(i, behaviour).key] = BOTTOM
            post[shape.anchor(i, following).key] = TOP
        if move_tracks:
            for j in shape.robots:
                reached = _any([shape.track(j, t) for t in range(1, following + 1)])
                for t in range(1, following):
                    post.update(dict.fromkeys(shape.track_keys(j, t), BOTTOM))
                post.update(dict.fromkeys(shape.track_keys(j, following), reached))
    return _public(shape, f"advance_{behaviour}", everyone, post)


def sharing_name(tracks: Mapping[int, int]) -> str:
    """The name of the communication event in which robot j tells it tracks ``tracks[j]``."""
    return "share_" + "_".join(f"A{j}b{b}" for j, b in sorted(tracks.items()))


def _track_patterns(shape: TeamShape, group: list[int], model: KripkeModel | None
                    ) -> list[dict[int, int]]:
    if model is None:
        combos = np.array(np.meshgrid(*[list(shape.behaviours)] * len(group),
                                      indexing="ij")).reshape(len(group), -1).T
    else:
        index = np.zeros((model.n_worlds, len(group)), dtype=np.int64)
        for column, j in enumerate(group):
            for b in shape.behaviours:
                index[model.atom_extension(shape.track(j, b).key), column] = b
        combos = np.unique(index[(index > 0).all(axis=1)], axis=0)
    return [dict(zip(group, (int(b) for b in row), strict=True)) for row in combos]


@lru_cache(maxsize=65536)
def _sharing_precondition(shape: TeamShape, tracks: tuple[tuple[int, int], ...]) -> Formula:
    """``track(Aj, pjj_b)`` for each (j, b) of ``tracks``, together (built once per pattern:
    a big group's talk has thousands)."""
    return _all([shape.track(j, b) for j, b in tracks])


def communication_event(shape: TeamShape, group: Iterable[int],
                        model: KripkeModel | None = None) -> EventModel:
    """The connected ``group`` shares what each member tracks (the paper's "when connected,
    epistemic planning is reduced to direct communication of states"): one event ``share_...`` per
    combination of the members' tracked particles (given ``model``, only those some world has),
    which the members tell apart, and ``silent``, no communication. The others cannot tell any
    of them apart and believe ``silent``: they learn nothing, not even that it happened. Every
    event is designated; a member applies the one it heard, the others do not apply it.

    >>> from epiplan.epistemic.names import TeamShape
    >>> talk = communication_event(TeamShape(3), {1, 2})
    >>> talk.event_names[:3], talk.n_events
    (('silent', 'share_A1b1_A2b1', 'share_A1b1_A2b2'), 10)
    """
    members = sorted({shape.check_robot(j, "communication") for j in group})
    if len(members) < 2:
        raise EpiplanError(f"communication: a group has at least two robots, not {members}")
    patterns = _track_patterns(shape, members, model)
    names = [SILENT] + [sharing_name(p) for p in patterns]
    preconditions: list[Formula] = [TOP] + [
        _sharing_precondition(shape, tuple(sorted(p.items()))) for p in patterns]
    postconditions: list[Mapping[str, Formula]] = [{} for _ in names]
    knowledge, belief = _seen_by_some(len(names), {shape.robot(j) for j in members},
                                      shape.agents, believed=0)
    return EventModel(shape.agents, tuple(names), tuple(preconditions), tuple(postconditions),
                      knowledge, tuple(range(len(names))), belief)


@lru_cache(maxsize=64)
def reset_event(shape: TeamShape) -> EventModel:
    """The whole team is connected and shares everything: particles reset to the robots'
    states, so every robot tracks its first particle and anchors on the first particles again
    (public; every world then has one valuation and the model contracts to one world).

    >>> from epiplan.epistemic.names import TeamShape
    >>> reset_event(TeamShape(2)).event_names
    ('reset',)
    """
    post = _cleared_observations(shape)
    for j in shape.robots:
        post.update(_move_to(shape, j, 1))
    for i in shape.robots:
        for b in shape.behaviours:
            post[shape.anchor(i, b).key] = TOP if b == 1 else BOTTOM
    return _public(shape, "reset", TOP, post)
