"""The standard epistemic planning domains as planning problems: Coin in the Box, Grapevine,
Selective Communication, Assembly Line, and a toy of robots agreeing on an anchor.

The first four follow the benchmark files of the EFP 2.0 and deep planners (Fabiano, Burigana,
Dovier and Pontelli, ICAPS 2020; github.com/FrancescoFabiano/deep, folder ``exp/all``), written
in the action language mA*, whose file names state the plan lengths (``Grapevine_4__pl_5``).
Each mA* action becomes one event model:

- an ontic action (``causes``) is one event whose postconditions are the effects; an
  announcement (``announces φ``) one event with precondition φ; a sensing action
  (``determines φ``) two events, φ and ¬φ; the executability condition (``executable ... if``)
  is the action's ``executable`` formula, checked at the designated worlds only;
- every agent is *fully observant* (sees which event happens), *partially observant* (sees
  that the action happens, not its outcome: sensing) or *oblivious* (believes nothing
  happened: it relates every event to an extra event ``skip``, precondition true, no change);
- observability conditions (``b observes open_a if looking_b``) are evaluated at the actual
  world, as mA* does: the action becomes one action per *frame* (the set of agents whose
  conditions hold), ``open_a@b``, ``open_a@b+c``, ``open_a@none``, each executable where its
  frame's conditions hold, with the roles fixed (:func:`framed_actions`). Everyone updates by
  the actual frame: an agent who believes b is not looking still comes to believe that b saw
  the action, exactly as in mA*.

Each agent has one relation, given as ``edges`` (the beliefs of mA*): ``K_a`` and ``B_a`` both
read it. The initial models list every valuation the common knowledge of the mA* file allows;
an agent tells worlds apart only by what the file makes it know.

The robots' problem is the toy of :mod:`del_core.examples.robots` (consensus by common
knowledge, not the paper's example, which is ``epiplan.epistemic.example``): it starts after
A3's unseen failure (:func:`del_core.examples.robots.consensus_round`), its actions are the
meetings at each route and the anchor advances, its goal every anchor on route 2, commonly
known, with A1 and A2 knowing that A3 left route 1.

>>> problem = coin_in_the_box("pl_2")
>>> problem.plan_length, len(problem.actions), str(problem.goal)
(2, 48, 'B_a tail')
>>> sorted(PROBLEMS)[:3]
['assembly_line', 'coin_in_the_box', 'grapevine']
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from itertools import product

import numpy as np

from del_core.errors import ModelError
from del_core.examples import robots
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.planning.actions import Action
from del_core.planning.observed import FULL, PARTIAL, observed_action
from del_core.syntax.formula import And, Formula, Not, Top
from del_core.syntax.parser import parse

__all__ = ["PROBLEMS", "Problem", "assembly_line", "coin_in_the_box", "framed_actions",
           "grapevine", "observed_action", "robots_anchor", "selective_communication"]

_DEEP = "deep / EFP 2.0 benchmarks (github.com/FrancescoFabiano/deep, exp/all)"


@dataclass(frozen=True, eq=False)
class Problem:
    """A planning problem: the initial pointed model, the actions, the goal, the plan length
    the literature states for it (None where it states none) and where it comes from."""

    name: str
    initial: KripkeModel
    actions: tuple[Action, ...]
    goal: Formula
    plan_length: int | None
    source: str


# -- mA* actions as event models ---------------------------------------------------------------

def _conjunction(parts: Sequence[Formula]) -> Formula:
    kept = [part for part in parts if not isinstance(part, Top)]
    return Top() if not kept else kept[0] if len(kept) == 1 else And(tuple(kept))


def framed_actions(name: str, agents: Sequence[str],
                   outcomes: Sequence[tuple[str, Formula, Mapping[str, Formula]]],
                   roles: Mapping[str, str], conditional: Mapping[str, tuple[Formula, str]],
                   *, agent: str, executable: Formula) -> list[Action]:
    """The mA* action with observability conditions, as one action per frame:
    ``conditional[a] = (condition, role)`` makes a observe with ``role`` where the condition
    holds (mA* evaluates it at the actual world), else oblivious. The action for the agents S
    whose conditions hold is named ``name@S`` (``share_a_sa_1@b+c``; ``name@none`` for none)
    and is executable where ``executable`` and exactly those conditions hold.

    >>> from del_core.syntax.formula import Atom
    >>> [action.name for action in framed_actions("shout", ("a", "b"), [("e", Atom("t"), {})],
    ...     {"a": "full"}, {"b": (Atom("looking_b"), "full")}, agent="a", executable=Top())]
    ['shout@none', 'shout@b']
    """
    listed = list(conditional)
    actions = []
    for chosen in product((False, True), repeat=len(listed)):
        observing = [who for who, holds in zip(listed, chosen, strict=True) if holds]
        frame = dict(roles) | {who: conditional[who][1] for who in observing}
        conditions = [conditional[who][0] if holds else Not(conditional[who][0])
                      for who, holds in zip(listed, chosen, strict=True)]
        label = f"{name}@{'+'.join(observing) or 'none'}" if listed else name
        actions.append(Action(label, observed_action(agents, outcomes, frame), agent=agent,
                              executable=_conjunction([executable, *conditions])))
    return actions


def _formula(text: str) -> Formula:
    return parse(text)


def _initial(agents: Sequence[str], facts: Mapping[str, bool], unknown: Sequence[str],
             knows: Mapping[str, Sequence[str]], actual: Mapping[str, bool]) -> KripkeModel:
    """Every valuation of the ``unknown`` atoms (the ``facts`` fixed and commonly known); agent
    a tells two worlds apart exactly when they differ on an atom of ``knows[a]``."""
    valuations = list(product((False, True), repeat=len(unknown)))
    atoms = (*facts, *unknown)
    valuation = np.array([[*facts.values(), *values] for values in valuations], dtype=bool)
    knowledge = {}
    for agent in agents:
        columns = [unknown.index(atom) for atom in knows.get(agent, ())]
        labels = [tuple(values[c] for c in columns) for values in valuations]
        knowledge[agent] = Partition(np.unique(labels, axis=0, return_inverse=True)[1]
                                     .reshape(-1) if columns else np.zeros(len(labels), int))
    names = tuple("w" + "".join("1" if value else "0" for value in values) or "w"
                  for values in valuations)
    point = tuple(actual[atom] for atom in unknown)
    return KripkeModel(tuple(agents), names, atoms, valuation, knowledge,
                       (valuations.index(point),))


# -- Coin in the Box ----------------------------------------------------------------------------

_COIN_GOALS = {
    "pl_2": ("B_a tail", 2),
    "pl_3": ("B_b tail", 3),
    "pl_5": ("C_{a,b,c} tail", 5),
    "pl_6": ("B_b (!B_a tail & !B_a !tail) & !B_a (B_c tail | B_c !tail) & C_{b,c} tail", 6),
    "pl_7": ("B_b (!B_a tail & !B_a !tail) & B_c B_a tail & C_{b,c} tail", 7),
}


def coin_in_the_box(goal: str = "pl_5") -> Problem:
    """Coin in the Box (as collected by Le, Fabiano, Son and Pontelli 2018; deep's
    ``CoinBox``): agents a, b, c; a coin lies in a closed box, tail up, and nobody knows which
    side is up; a has the key and is looking, b and c are not. Actions: ``open_i`` (with the
    key), ``peek_i`` (the box open and i looking: i learns the coin, agents looking see that i
    peeks), ``signal_i_j`` (j starts looking), ``distract_i_j`` (j stops looking),
    ``shout_tail_i`` (i announces tail; heard by agents looking). ``goal`` names the deep
    file's goal (``pl_2``, ``pl_3``, ``pl_5``, ``pl_6``, ``pl_7``, by the plan length stated).
    """
    text, length = _goal(_COIN_GOALS, goal, "coin_in_the_box")
    agents = ("a", "b", "c")
    facts = {"has_key_a": True, "has_key_b": False, "has_key_c": False, "opened": False,
             "looking_a": True, "looking_b": False, "looking_c": False}
    initial = _initial(agents, facts, ["tail"], {}, {"tail": True})
    actions: list[Action] = []

    def others_looking(i: str, role: str) -> dict[str, tuple[Formula, str]]:
        return {j: (_formula(f"looking_{j}"), role) for j in agents if j != i}

    for i in agents:
        actions += framed_actions(f"open_{i}", agents, [("open", Top(), {"opened": Top()})],
                                  {i: FULL}, others_looking(i, FULL), agent=i,
                                  executable=_formula(f"B_{i} has_key_{i} & has_key_{i}"))
    for i in agents:
        actions += framed_actions(
            f"peek_{i}", agents, [("tail", _formula("tail"), {}), ("head", _formula("!tail"), {})],
            {i: FULL}, others_looking(i, PARTIAL), agent=i,
            executable=_formula(f"B_{i} opened & B_{i} looking_{i} & looking_{i} & opened"))
    for kind, before, after in (("signal", "!", "true"), ("distract", "", "false")):
        for i in agents:
            for j in agents:
                if i != j:
                    actions += framed_actions(
                        f"{kind}_{i}_{j}", agents,
                        [(kind, Top(), {f"looking_{j}": _formula(after)})],
                        {i: FULL, j: FULL}, {}, agent=i,
                        executable=_formula(f"B_{i} looking_{i} & B_{i} {before}looking_{j} & "
                                            f"looking_{i} & {before}looking_{j}"))
    for i in agents:
        actions += framed_actions(f"shout_tail_{i}", agents, [("shout", _formula("tail"), {})],
                                  {i: FULL}, others_looking(i, FULL), agent=i,
                                  executable=_formula(f"B_{i} tail & tail"))
    return Problem(f"coin_in_the_box_{goal}", initial, tuple(actions), _formula(text), length,
                   f"{_DEEP}: CoinBox/Coin_in_the_Box__{goal}.txt")


def _goal(goals: Mapping[str, tuple[str, int]], goal: str, domain: str) -> tuple[str, int]:
    if goal not in goals:
        raise ModelError(f"{domain}: no goal {goal!r} (goals: {', '.join(goals)})")
    return goals[goal]


# -- Grapevine ----------------------------------------------------------------------------------

_GRAPEVINE_GOALS = {
    "pl_2": ("B_a sb & B_b sc", 2),
    "pl_3": ("B_a sb & B_b sc & !B_a sc", 3),
    "pl_4": ("B_a sb & B_b sc & B_c sa & !B_a sc", 4),
    "pl_5": ("B_a sb & B_b sc & B_c sa & !B_a sc & !B_c sb", 5),
    "pl_6": ("B_a sb & B_b sc & B_c sa & !B_a sc & !B_c sb & !B_b (B_c sa | B_c !sa)", 6),
}

_AGENT_NAMES = "abcdefghij"


def grapevine(n_agents: int = 4, goal: str = "pl_5") -> Problem:
    """Grapevine (Muise et al. 2015; deep's ``Grapevine_n``): n agents in two rooms, each with
    a secret (``sa``, ``sb``, ...) it alone knows, all in room 1. Actions: ``right_i`` and
    ``left_i`` (i changes room; seen by the agents in the room i leaves) and ``share_i_sj_r``
    (i, in room r and believing sj, announces it to the agents in room r; the others do not
    notice). ``goal`` names the deep file's goal (``pl_2`` to ``pl_6``; the lengths were
    stated for 3, 4 and 5 agents)."""
    if not isinstance(n_agents, int) or not 3 <= n_agents <= len(_AGENT_NAMES):
        raise ModelError(f"grapevine: 3 to {len(_AGENT_NAMES)} agents, not {n_agents!r}")
    text, length = _goal(_GRAPEVINE_GOALS, goal, "grapevine")
    agents = tuple(_AGENT_NAMES[:n_agents])
    secrets = [f"s{i}" for i in agents]
    facts = {f"at_{i}_{room}": room == 1 for i in agents for room in (1, 2)}
    initial = _initial(agents, facts, secrets, {i: [f"s{i}"] for i in agents},
                       dict.fromkeys(secrets, True))
    actions: list[Action] = []
    for i in agents:
        for name, here, there in (("right", 1, 2), ("left", 2, 1)):
            actions += framed_actions(
                f"{name}_{i}", agents, [("move", Top(), {f"at_{i}_{here}": _formula("false"),
                                                         f"at_{i}_{there}": _formula("true")})],
                {i: FULL}, {j: (_formula(f"at_{j}_{here}"), FULL) for j in agents if j != i},
                agent=i, executable=_formula(f"at_{i}_{here}"))
    for i in agents:
        for secret in secrets:
            for room in (1, 2):
                actions += framed_actions(
                    f"share_{i}_{secret}_{room}", agents, [("share", _formula(secret), {})],
                    {i: FULL}, {j: (_formula(f"at_{j}_{room}"), FULL) for j in agents if j != i},
                    agent=i, executable=_formula(f"B_{i} {secret} & at_{i}_{room}"))
    stated = length if n_agents <= 5 else None
    return Problem(f"grapevine_{n_agents}_{goal}", initial, tuple(actions), _formula(text),
                   stated, f"{_DEEP}: Grapevine/Grapevine_{min(n_agents, 5)}/"
                   f"Grapevine_{min(n_agents, 5)}__{goal}.txt")


# -- Selective Communication -------------------------------------------------------------------

_SC_GOALS = {
    "pl_3": ("B_a q & B_c B_b q", 3),
    "pl_5": ("B_c q & !B_b q", 5),
    "pl_5_nested": ("B_c B_a B_c q & !B_b q", 5),
    "pl_6": ("!B_c at_4 & B_c B_a B_c q & !B_b q", 6),
    "pl_8": ("B_b at_1 & B_c B_a B_c q & !B_b q & !B_b !q", 8),
}

#: Who hears a's shout in each room (deep's SC_4 files).
_SC_HEARERS = {1: ("a", "b"), 2: ("a", "b", "c"), 3: ("a", "b", "c"), 4: ("a", "c")}


def selective_communication(goal: str = "pl_5") -> Problem:
    """Selective Communication (Kominis and Geffner 2015; deep's ``SC_4``): agent a walks a
    corridor of four rooms (``right``, ``left``, seen by all), can learn the secret q in room 2
    (``sense``, unseen by the others) and can announce it (``shout_k`` in room k), heard in
    rooms 1 to 4 by a and b; a, b and c; a, b and c; a and c. ``goal`` names the deep file's
    goal (``pl_3``, ``pl_5`` of SC_4_1; ``pl_5_nested``, ``pl_6``, ``pl_8`` of SC_4_3)."""
    text, length = _goal(_SC_GOALS, goal, "selective_communication")
    agents = ("a", "b", "c")
    facts = {f"at_{k}": k == 1 for k in range(1, 5)}
    initial = _initial(agents, facts, ["q"], {}, {"q": True})
    everyone = dict.fromkeys(agents, FULL)
    right = {f"at_{k}": _formula(f"at_{k - 1}") if k > 1 else _formula("false")
             for k in range(1, 5)}
    left = {f"at_{k}": _formula(f"at_{k + 1}") if k < 4 else _formula("false")
            for k in range(1, 5)}
    actions = [
        Action("right", observed_action(agents, [("right", Top(), right)], everyone),
               agent="a", executable=_formula("!at_4")),
        Action("left", observed_action(agents, [("left", Top(), left)], everyone),
               agent="a", executable=_formula("!at_1")),
        Action("sense", observed_action(agents, [("q", _formula("q"), {}),
                                                 ("not_q", _formula("!q"), {})],
                                        {"a": FULL}), agent="a", executable=_formula("at_2")),
    ]
    for room, hearers in _SC_HEARERS.items():
        actions.append(Action(f"shout_{room}", observed_action(
            agents, [("shout", _formula("q"), {})], dict.fromkeys(hearers, FULL)), agent="a",
            executable=_formula(f"B_a q & at_{room}")))
    source = "SC/SC_4_1/SC_4_1__" if goal in ("pl_3", "pl_5") else "SC/SC_4_3/SC_4_3__"
    return Problem(f"selective_communication_{goal}", initial, tuple(actions), _formula(text),
                   length, f"{_DEEP}: {source}{goal.removesuffix('_nested')}.txt")


# -- Assembly Line --------------------------------------------------------------------------------


def assembly_line() -> Problem:
    """Assembly Line (as collected by Le, Fabiano, Son and Pontelli 2018; deep's
    ``Assemble_B2``): agents a and b each
    check whether their part qualifies (``sense_a``, ``sense_b``, private), tell the other
    (``tell_a``, ``tell_b``, public), and the product is assembled (``act_assemble``) once
    each believes the other believes its part qualifies, or restarted (``act_res``). Nothing is
    known at first; both parts qualify. Goal: both believe it is assembled."""
    agents = ("a", "b")
    atoms = ["qualify_a", "qualify_b", "assemble", "restart"]
    initial = _initial(agents, {}, atoms, {},
                       {"qualify_a": True, "qualify_b": True, "assemble": False,
                        "restart": False})
    both = dict.fromkeys(agents, FULL)
    actions = []
    for agent in agents:
        atom = f"qualify_{agent}"
        actions.append(Action(f"sense_{agent}", observed_action(
            agents, [("yes", _formula(atom), {}), ("no", _formula(f"!{atom}"), {})],
            {agent: FULL}), agent=agent,
            executable=_formula(f"!B_{agent} {atom} & !B_{agent} !{atom}")))
    for teller, told in (("a", "b"), ("b", "a")):
        atom = f"qualify_{teller}"
        actions.append(Action(f"tell_{told}", observed_action(
            agents, [("tell", _formula(atom), {})], both), agent=teller,
            executable=_formula(f"B_{teller} {atom}")))
    actions.append(Action("act_assemble", observed_action(
        agents, [("assemble", Top(), {"assemble": Top()})], both), agent="a",
        executable=_formula("B_b B_a qualify_a & B_a B_b qualify_b")))
    actions.append(Action("act_res", observed_action(
        agents, [("restart", Top(), {"restart": Top()})], both), agent="a",
        executable=_formula("B_a B_b !qualify_a | B_b B_a !qualify_b")))
    return Problem("assembly_line", initial, tuple(actions),
                   _formula("B_a assemble & B_b assemble"), 5,
                   f"{_DEEP}: Assemble/Assemble_B2/Assemble_B2__pl_5.txt")


# -- the robots' toy consensus ------------------------------------------------------------------


def robots_anchor(n_robots: int = 3, n_routes: int = 3) -> Problem:
    """The toy consensus of :mod:`del_core.examples.robots` as planning: from the team after
    the last robot's unseen failure to route 2 (A3's by default), the actions are, for each
    route b, the meeting ``meet_b`` at route b and the advance ``advance_b`` of every anchor to
    b + 1; the goal: every anchor on route 2, commonly known, and every other robot knows the
    last one left route 1. No literature states a plan length; the shortest plan is
    ``meet_1``, ``advance_1``."""
    example = robots.consensus_round(n_robots, n_routes, {n_robots: 2})
    actions = []
    for route in range(1, n_routes):
        actions.append(Action(f"meet_{route}", robots.meeting(route, n_robots)))
        actions.append(Action(f"advance_{route}", robots.anchor_advance(route, n_robots)))
    group = ",".join(robots.robot(i) for i in range(1, n_robots + 1))
    knows_left = " & ".join(f"K_{robots.robot(i)} !{robots.track(n_robots, 1)}"
                            for i in range(1, n_robots))
    goal = _formula(f"C_{{{group}}} ({robots.anchored_on(2, n_robots)}) & {knows_left}")
    return Problem(f"robots_{n_robots}_{n_routes}", example.after_failure, tuple(actions),
                   goal, None, "a toy of consensus by common knowledge "
                   "(del_core.examples.robots), not the paper's example")


PROBLEMS: dict[str, Callable[..., Problem]] = {
    "assembly_line": assembly_line,
    "coin_in_the_box": coin_in_the_box,
    "grapevine": grapevine,
    "robots": robots_anchor,
    "selective_communication": selective_communication,
}
"""Each domain's problem builder by name."""
