"""The planning-graph heuristic: its levels on hand-made problems, 0 exactly at goal states
(on random problems and on states the standard domains reach), and A* and greedy search with
it on the standard domains: valid plans, as long as breadth-first search's for A*."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.cli_plan import main
from del_core.examples.planning_domains import (
    FULL,
    PARTIAL,
    assembly_line,
    coin_in_the_box,
    grapevine,
    observed_action,
    robots_anchor,
    selective_communication,
)
from del_core.models.event_builders import factual_change_event
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.planning import Action, plan
from del_core.planning.heuristics import HEURISTICS
from del_core.planning.planning_graph import PlanningGraph
from del_core.planning.relaxation import relax
from del_core.planning.validation import validate_plan
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_update
from del_core.syntax.formula import Atom, DistributedKnowledge
from del_core.syntax.parser import parse
from del_core.testing import event_models, formulas, kripke_models

AGENTS = ("a", "b", "c")


def _coin() -> KripkeModel:
    """p holds; nobody knows whether."""
    return KripkeModel(AGENTS, ("p", "not_p"), ("p",), np.array([[True], [False]]),
                       {agent: Partition.total(2) for agent in AGENTS}, (0,))


def _peek(roles: dict[str, str]) -> Action:
    return Action("peek", observed_action(AGENTS, [("p", Atom("p"), {}),
                                                   ("not_p", parse("!p"), {})], roles))


def _tell(hearers: str) -> Action:
    return Action(f"tell_{hearers}", observed_action(
        AGENTS, [("tell", Atom("p"), {})], dict.fromkeys(hearers, FULL)), executable="B_a p")


def _levels(goal: str, actions: list[Action], model: KripkeModel | None = None):
    return PlanningGraph(parse(goal), actions).levels(Checker(model or _coin()))


def test_a_full_observer_learns_a_partial_one_learns_only_whether():
    assert _levels("B_a p", [_peek({"a": FULL})]) == (1,)
    assert _levels("B_b p | B_b !p", [_peek({"a": FULL, "b": PARTIAL})]) == (1,)
    # b, partially observant, never learns p itself: the graph never grows (last layer + 1)
    assert _levels("B_b p", [_peek({"a": FULL, "b": PARTIAL})]) == (1,)
    assert _levels("B_b p & B_a p", [_peek({"a": FULL, "b": PARTIAL})]) == (2, 1)


def test_levels_grow_with_the_steps_a_literal_needs():
    actions = [_peek({"a": FULL}), _tell("ab"), _tell("abc")]
    assert _levels("B_a p & B_b p & B_c B_b p & p", actions) == (1, 2, 2, 0)
    assert sum(_levels("B_a p & B_b p & C_{a,b,c} p", actions)) == 5


def test_a_protected_goal_literal_keeps_its_spoilers_out():
    actions = [_peek({"a": FULL}), _tell("ab"), _tell("abc")]

    def spoilers(relaxed):
        return [sorted(str(relaxed.literals[relaxed.operators[index][1]]) for index in found)
                for _, found in relaxed.protected]

    relaxed = relax(parse("B_b p & !B_c p"), actions)
    assert [str(relaxed.literals[number]) for number, _ in relaxed.protected] == ["!B_c p"]
    assert spoilers(relaxed) == [["B_c p"]]  # B_b p: tell_ab adds it too, c unaware
    assert _levels("B_b p & !B_c p", actions) == (2, 0)
    # with everyone hearing every telling, B_b p is out of reach while !B_c p holds
    assert spoilers(relax(parse("B_b p & !B_c p"), actions[::2])) == [["B_b p", "B_c p"]]
    assert _levels("B_b p & !B_c p & B_a p", actions[::2]) == (2, 0, 1)


def test_ontic_effects_and_their_conditions():
    room = KripkeModel(AGENTS, ("w",), ("dark",), np.array([[True]]),
                       {agent: Partition.total(1) for agent in AGENTS}, (0,))
    on = Action("on", factual_change_event({"light": True, "dark": False}, AGENTS))
    relay = Action("relay", factual_change_event({"bell": parse("light")}, AGENTS))
    assert _levels("light & !dark & bell & K_b light", [on, relay], room) == (1, 1, 2, 1)
    assert _levels("!light", [on, relay], room) == (0,)


def test_every_name_builds_from_the_goal_and_the_actions():
    problem = selective_communication("pl_3")
    checker = Checker(problem.initial)
    values = {name: factory(problem.goal, problem.actions)(checker)
              for name, factory in HEURISTICS.items()}
    assert values == {"goal-count": 2, "planning-graph": 5, "zero": 0}


def _static(formula):
    return not any(isinstance(node, DistributedKnowledge) for node in formula.walk())


@st.composite
def problems(draw):
    agents = ("a", "b")
    initial = draw(kripke_models(agents=agents, atoms=("p", "q"), max_worlds=4,
                                 frames=draw(st.sampled_from(["s5", "any"]))))
    shapes = formulas(agents=agents, atoms=("p", "q"), max_depth=2).filter(_static)
    actions = tuple(
        Action(f"act{k}", draw(event_models(agents=agents, atoms=("p", "q"), max_events=2,
                                            with_beliefs=False, formulas=shapes)))
        for k in range(draw(st.integers(1, 3))))
    return initial, actions, draw(shapes)


@settings(max_examples=40)
@given(problems(), st.lists(st.integers(0, 2), max_size=2))
def test_zero_exactly_at_goal_states_and_at_least_the_goal_count(problem, walk):
    initial, actions, goal = problem
    estimate = HEURISTICS["planning-graph"](goal, actions)
    count = HEURISTICS["goal-count"](goal, actions)
    model = initial
    for step in walk:  # a state a few steps away, when the actions apply
        action = actions[step % len(actions)]
        if not Checker(model).check(action.precondition):
            break
        model = product_update(model, action.event_model)
    checker = Checker(model)
    assert (estimate(checker) == 0) == checker.check(goal)
    assert estimate(checker) >= count(checker)


@settings(max_examples=30)
@given(problems(), st.sampled_from(["astar", "greedy"]))
def test_plans_exist_exactly_when_breadth_first_search_finds_one(problem, name):
    initial, actions, goal = problem
    shortest = plan(initial, actions, goal, max_depth=2)
    found = plan(initial, actions, goal, search=name, heuristic="planning-graph", max_depth=2)
    assert (found is None) == (shortest is None)
    if found is not None:
        assert len(found) >= len(shortest)
        assert found.replay(initial).check(goal)


DOMAINS = [
    coin_in_the_box("pl_2"), coin_in_the_box("pl_3"), coin_in_the_box("pl_5"),
    coin_in_the_box("pl_7"), *(grapevine(3, goal) for goal in ("pl_2", "pl_4", "pl_6")),
    grapevine(4, "pl_5"), selective_communication("pl_5_nested"),
    selective_communication("pl_8"), assembly_line(), robots_anchor(),
]


@pytest.mark.parametrize("problem", DOMAINS, ids=lambda problem: problem.name)
def test_the_domains_plans_with_the_planning_graph(problem):
    """Every plan valid; A*'s as short as breadth-first search's (the stated lengths, which
    breadth-first search confirms: docs/planning.md), greedy's never shorter."""
    shortest = problem.plan_length or len(plan(problem.initial, problem.actions, problem.goal))
    for name in ("astar", "greedy"):
        found = plan(problem.initial, problem.actions, problem.goal, search=name,
                     heuristic="planning-graph")
        steps = tuple(enumerate(found.names, start=1))
        assert validate_plan(problem.initial, problem.actions, steps, problem.goal).valid
        assert len(found) == shortest if name == "astar" else len(found) >= shortest
        assert found.statistics.expanded <= 3 * shortest


def test_del_plan_takes_the_heuristic_by_name(capsys):
    folder = Path(__file__).resolve().parents[3] / "examples" / "planning" / "coin_in_the_box"
    status = main([str(folder / "initial.json"), "--actions", str(folder / "actions.json"),
                   "--goal", "C_{a,b,c} tail", "--search", "astar", "--heuristic",
                   "planning-graph", "--json"])
    record = json.loads(capsys.readouterr().out)
    assert status == 0 and record["length"] == 5 and record["statistics"]["expanded"] <= 15


@pytest.mark.parametrize("problem", ["coin_in_the_box", "selective_communication"])
def test_mastar_problems_with_observer_conditions(capsys, problem):
    """Actions whose observers and effects depend on the state are read frame by frame."""
    folder = Path(__file__).resolve().parents[3] / "examples" / "planning" / problem
    status = main([str(folder / "problem.txt"), "--search", "greedy", "--heuristic",
                   "planning-graph", "--json"])
    record = json.loads(capsys.readouterr().out)
    assert status == 0 and record["status"] == "found"
    assert record["statistics"]["expanded"] <= record["length"]
