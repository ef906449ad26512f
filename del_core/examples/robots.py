"""A toy of consensus by common knowledge: robots that lose contact agree on where to meet next
without a single message.

This is a small, generic example of dynamic epistemic logic ("implicit coordination"), not a
model of any paper. The project's reference example, the three robots of the paper's section
"Epistemic Planning", lives in ``epiplan.epistemic.example`` (del_core does not depend on
epiplan; see docs/epistemic.md).

The story
---------

n robots A1 .. An set out apart, each on its route 1 of m routes, and each *anchored* on
route 1: the route where the team will look for one another next. That is common knowledge.

- While apart, any robot may fail and switch to another route (:func:`possible_failure`). Only
  the robot itself sees that; the others cannot tell and believe nothing happened. A failure
  never touches an anchor, so the anchors stay common knowledge while the others hold a false
  belief about the robot that failed.
- The team meets at its anchor route b (:func:`meeting`): the robots still on route b are
  there, see exactly who else is and connect with them; a robot elsewhere sees nothing. Every
  robot knows whether the whole team is there (an absent robot knows it is absent).
- Unless the whole team met, every anchor moves on to route b + 1 (:func:`anchor_advance`, a
  public event): each robot applies the same rule to what it knows, so after the meeting the
  new anchors are common knowledge although nobody told anybody anything.

Atoms: ``track(Ai, b)`` (robot i follows its route b), ``anchor(Ai, b)`` (robot i's anchor is
route b) and ``Ai @ Aj`` (robots i and j are connected). ``K_`` reads the knowledge partitions;
``B_`` the belief relations the private failures create. After the meeting the robots present
know a teammate is missing, which contradicts what they believed: their beliefs are empty
until :func:`~del_core.semantics.revision.revise_beliefs` falls back on what they know
(:func:`consensus_step`).

>>> example = consensus_round()
>>> [example.stage(name).n_worlds for name in STAGES]
[1, 27, 27, 27, 26]
>>> example.after_failure.check("!track(A3, 1) & B_A1 track(A3, 1) & C_{A1,A2,A3} anchor(A3, 1)")
True
>>> example.after_advance.check(f"C_{{A1,A2,A3}} ({anchored_on(2, 3)}) & K_A1 !track(A3, 1)")
True
>>> all(example.stage(claim.stage).check(claim.formula) is claim.holds for claim in CLAIMS)
True
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from itertools import combinations

import numpy as np

from del_core.errors import ModelError
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.semantics.revision import revise_beliefs
from del_core.semantics.update import product_update
from del_core.syntax.formula import And, Bottom, Formula, Not, Observes, Predicate, Top

__all__ = [
    "robot",
    "track",
    "anchor",
    "anchored_on",
    "initial_model",
    "possible_failure",
    "meeting",
    "anchor_advance",
    "consensus_step",
    "Example",
    "STAGES",
    "consensus_round",
    "Claim",
    "CLAIMS",
]

#: The stages of :class:`Example`, in story order.
STAGES = ("start", "after_failure", "after_meeting_unrevised", "after_meeting", "after_advance")


def robot(index: int) -> str:
    """The agent name of robot ``index`` (from 1): ``A1``, ``A2``, ..."""
    return f"A{index}"


def track(index: int, route: int) -> Predicate:
    """``track(Ai, b)``: robot ``index`` follows its route ``route``.

    >>> track(3, 2).key
    'track(A3,2)'
    """
    return Predicate("track", (robot(index), str(route)))


def anchor(index: int, route: int) -> Predicate:
    """``anchor(Ai, b)``: robot ``index`` will look for the team on route ``route``."""
    return Predicate("anchor", (robot(index), str(route)))


def _all(formulas: list[Formula]) -> Formula:
    return formulas[0] if len(formulas) == 1 else And(tuple(formulas))


def anchored_on(route: int, n_robots: int) -> Formula:
    """Every robot is anchored on route ``route``: the anchors agree.

    >>> print(anchored_on(2, 3))
    anchor(A1, 2) & anchor(A2, 2) & anchor(A3, 2)
    """
    return _all(_anchors(route, n_robots))


def _anchors(route: int, n_robots: int) -> list[Formula]:
    return [anchor(i, route) for i in range(1, n_robots + 1)]


def _check_team(n_robots: int, n_routes: int = 2) -> None:
    if not isinstance(n_robots, int) or isinstance(n_robots, bool) or n_robots < 2:
        raise ModelError(f"robots: the team has at least 2 robots, not {n_robots!r}")
    if not isinstance(n_routes, int) or isinstance(n_routes, bool) or n_routes < 2:
        raise ModelError(f"robots: each robot needs at least 2 routes, not {n_routes!r}")


def _check_robot(index: object, n_robots: int) -> None:
    if not isinstance(index, int) or isinstance(index, bool) or not 1 <= index <= n_robots:
        raise ModelError(f"robots: no robot {index!r} among A1..A{n_robots}")


def _agents(n_robots: int) -> tuple[str, ...]:
    return tuple(robot(i) for i in range(1, n_robots + 1))


def _links(n_robots: int) -> list[Observes]:
    return [Observes(robot(i), robot(j)) for i, j in combinations(range(1, n_robots + 1), 2)]


def initial_model(n_robots: int = 3, n_routes: int = 3) -> KripkeModel:
    """One world ``w0``: every robot on route 1 and anchored on it, nobody connected, and all of
    it common knowledge.

    >>> initial_model().check("C_{A1,A2,A3} (track(A3, 1) & anchor(A1, 1) & !(A1 @ A2))")
    True
    """
    _check_team(n_robots, n_routes)
    everyone = range(1, n_robots + 1)
    routes = range(1, n_routes + 1)
    atoms = ([track(i, b) for i in everyone for b in routes]
             + [anchor(i, b) for i in everyone for b in routes] + _links(n_robots))
    values = [isinstance(atom, Predicate) and atom.args[1] == "1" for atom in atoms]
    agents = _agents(n_robots)
    return KripkeModel(
        agents=agents,
        world_names=("w0",),
        atoms=tuple(atom.key for atom in atoms),
        valuation=np.array([values], dtype=bool),
        knowledge={agent: Partition.total(1) for agent in agents},
        designated=(0,),
    )


def possible_failure(failing: int, n_robots: int = 3, n_routes: int = 3, *,
                     new_route: int | None = None) -> EventModel:
    """A private event of robot ``failing``: ``skip`` (nothing happens) or ``fail_b`` (it leaves
    route 1 for route b = 2 .. n_routes). Only that robot sees which; the others cannot tell
    the events apart and believe ``skip``. Designated: ``fail_b`` for ``new_route`` b, else
    ``skip``. No anchor changes.

    >>> failure = possible_failure(3, new_route=2)
    >>> failure.event_names, failure.designated
    (('skip', 'fail_2', 'fail_3'), (1,))
    >>> failure.belief["A1"].edges().tolist()
    [[0, 0], [1, 0], [2, 0]]
    """
    _check_team(n_robots, n_routes)
    _check_robot(failing, n_robots)
    if new_route is not None and not (isinstance(new_route, int)
                                      and 2 <= new_route <= n_routes):
        raise ModelError(f"robots: a failure moves a robot to one of its routes 2..{n_routes},"
                         f" not {new_route!r}")
    names = ("skip", *(f"fail_{b}" for b in range(2, n_routes + 1)))
    preconditions = (Top(), *(track(failing, 1) for _ in names[1:]))
    postconditions = ({}, *({track(failing, 1).key: Bottom(), track(failing, b).key: Top()}
                            for b in range(2, n_routes + 1)))
    knowledge: dict[str, Relation] = {}
    belief: dict[str, Relation] = {}
    for index, agent in enumerate(_agents(n_robots), start=1):
        if index == failing:
            knowledge[agent] = Partition.identity(len(names))
        else:
            knowledge[agent] = Partition.total(len(names))
            belief[agent] = SparseRelation.from_edges([(e, 0) for e in range(len(names))],
                                                      len(names))
    designated = 0 if new_route is None else new_route - 1
    return EventModel(
        agents=_agents(n_robots),
        event_names=names,
        preconditions=preconditions,
        postconditions=postconditions,
        knowledge=knowledge,
        designated=(designated,),
        belief=belief,
    )


def meeting(route: int = 1, n_robots: int = 3) -> EventModel:
    """The team meets at its anchor route ``route``: one event per set of robots present (those
    on that route), precondition "anchored on ``route`` and exactly these present". A robot
    present tells every event apart and connects with the others present; a robot absent
    confuses every event where it is absent. Every event is designated (the world decides).

    >>> a0 = meeting()
    >>> a0.event_names[:3], len(a0.event_names)
    (('meet_none', 'meet_A1', 'meet_A2'), 8)
    >>> a0.knowledge["A3"]
    Partition(blocks=[[0, 1, 2, 4], [3], [5], [6], [7]])
    """
    _check_team(n_robots)
    everyone = range(1, n_robots + 1)
    patterns = [present for size in range(n_robots + 1)
                for present in combinations(everyone, size)]
    preconditions = []
    postconditions = []
    for present in patterns:
        where = [track(j, route) if j in present else Not(track(j, route)) for j in everyone]
        preconditions.append(And((*_anchors(route, n_robots), *where)))
        postconditions.append({Observes(robot(i), robot(j)).key:
                               Top() if i in present and j in present else Bottom()
                               for i, j in combinations(everyone, 2)})
    knowledge = {robot(i): Partition(np.array([k if i in present else -1
                                               for k, present in enumerate(patterns)]))
                 for i in everyone}
    return EventModel(
        agents=_agents(n_robots),
        event_names=tuple("meet_" + ("_".join(map(robot, present)) or "none")
                          for present in patterns),
        preconditions=tuple(preconditions),
        postconditions=tuple(postconditions),
        knowledge=knowledge,
        designated=tuple(range(len(patterns))),
    )


def anchor_advance(route: int = 1, n_robots: int = 3) -> EventModel:
    """One public event ``advance``: every anchor moves from route ``route`` to ``route + 1``,
    where the team is anchored on ``route`` and not all connected (a team that met in full
    needs no anchor).

    >>> str(anchor_advance(1, 2).preconditions[0])
    'anchor(A1, 1) & anchor(A2, 1) & !A1 @ A2'
    """
    _check_team(n_robots)
    agents = _agents(n_robots)
    post: dict[str, Formula] = {}
    for i in range(1, n_robots + 1):
        post[anchor(i, route).key] = Bottom()
        post[anchor(i, route + 1).key] = Top()
    return EventModel(
        agents=agents,
        event_names=("advance",),
        preconditions=(And((*_anchors(route, n_robots), Not(_all(_links(n_robots))))),),
        postconditions=(post,),
        knowledge={agent: Partition.total(1) for agent in agents},
        designated=(0,),
    )


def consensus_step(model: KripkeModel, route: int = 1) -> KripkeModel:
    """The meeting at route ``route``, belief revision, then the anchor advance."""
    n_robots = len(model.agents)
    met = revise_beliefs(product_update(model, meeting(route, n_robots)))
    return product_update(met, anchor_advance(route, n_robots))


@dataclass(frozen=True, eq=False)
class Example:
    """The models of one round of the toy, stage by stage (see the module's docstring)."""

    start: KripkeModel
    after_failure: KripkeModel
    after_meeting_unrevised: KripkeModel
    after_meeting: KripkeModel
    after_advance: KripkeModel

    def stage(self, name: str) -> KripkeModel:
        """The model of the stage called ``name`` (one of :data:`STAGES`)."""
        if name not in STAGES:
            raise ModelError(f"robots: no stage {name!r} (stages: {', '.join(STAGES)})")
        return getattr(self, name)


def consensus_round(n_robots: int = 3, n_routes: int = 3,
                    failures: Mapping[int, int] | Iterable[tuple[int, int]] = ((3, 2),)
                    ) -> Example:
    """One round: the start, the possible failures of every robot in turn (``failures`` maps a
    robot to the route it fails to; by default A3 to route 2), the meeting at route 1 (before
    and after belief revision) and the anchor advance. Without any failure the whole team
    meets and the advance raises ``UpdateError``: nothing is left to agree on.

    >>> small = consensus_round(2, 2, {2: 2})
    >>> [small.stage(name).n_worlds for name in STAGES]
    [1, 4, 4, 4, 3]
    """
    failed = dict(failures)
    for index in failed:
        _check_robot(index, n_robots)
    start = initial_model(n_robots, n_routes)
    model = start
    for index in range(1, n_robots + 1):
        model = product_update(model, possible_failure(index, n_robots, n_routes,
                                                       new_route=failed.get(index)))
    unrevised = product_update(model, meeting(1, n_robots))
    after_meeting = revise_beliefs(unrevised)
    after_advance = product_update(after_meeting, anchor_advance(1, n_robots))
    return Example(start, model, unrevised, after_meeting, after_advance)


@dataclass(frozen=True)
class Claim:
    """A statement about :func:`consensus_round`'s default round: the stage where it is
    checked, the formula, its expected truth value and what it says."""

    stage: str
    formula: str
    holds: bool
    says: str


_TEAM = "{A1,A2,A3}"

#: What the default round (three robots, three routes, A3 fails to route 2) shows.
CLAIMS: tuple[Claim, ...] = (
    Claim("start", f"C_{_TEAM} (track(A3, 1) & {anchored_on(1, 3)})", True,
          "at the start the routes and the anchors are common knowledge"),
    Claim("after_failure", "K_A3 track(A3, 2)", True, "A3 knows it failed to route 2"),
    Claim("after_failure", "!track(A3, 1) & B_A1 track(A3, 1) & B_A2 track(A3, 1)", True,
          "A1 and A2 hold a false belief: A3 is still on route 1"),
    Claim("after_failure", "K_A1 track(A3, 1)", False, "a false belief is not knowledge"),
    Claim("after_failure", "B_A3 (B_A1 track(A3, 1) & B_A2 track(A3, 1))", True,
          "A3 knows what the others wrongly believe"),
    Claim("after_failure", f"C_{_TEAM} ({anchored_on(1, 3)})", True,
          "a failure touches no anchor: the anchors stay common knowledge"),
    Claim("after_meeting", "A1 @ A2 & !(A1 @ A3) & K_A1 !track(A3, 1) & K_A2 !track(A3, 1)",
          True, "A1 and A2 meet, and see that A3 is missing"),
    Claim("after_meeting", "!Kw_A1 track(A3, 2)", True,
          "they learn that A3 failed, not which route it took"),
    Claim("after_meeting", "!Kw_A3 track(A1, 1) & B_A3 K_A1 !track(A3, 1)", True,
          "A3, away, sees nothing, but believes the others saw it missing"),
    Claim("after_meeting_unrevised", "B_A1 false", True,
          "the meeting contradicts A1's belief, which the update leaves empty"),
    Claim("after_meeting", "!B_A1 false & B_A1 !track(A3, 1)", True,
          "revised, A1 believes what it knows"),
    Claim("after_advance", f"C_{_TEAM} ({anchored_on(2, 3)})", True,
          "every anchor moved to route 2, and that is common knowledge without a message"),
    Claim("after_advance", f"C_{_TEAM} ({anchored_on(1, 3)})", False,
          "no robot holds on to route 1"),
)
