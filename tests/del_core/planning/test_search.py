"""The planner against enumeration: plans replay to the goal, breadth-first plans are
shortest, no plan is missed, and contraction never changes the answer; the standard domains'
plan lengths against the literature; budgets, heuristics and implicit coordination."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.errors import PlanningError, SearchBudgetError, UpdateError
from del_core.examples.planning_domains import (
    assembly_line,
    coin_in_the_box,
    grapevine,
    robots_anchor,
    selective_communication,
)
from del_core.models.event_builders import announcement_event, factual_change_event
from del_core.planning import (
    Action,
    SearchBudget,
    Status,
    perspective,
    plan,
    replay,
    search,
)
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_update
from del_core.syntax.formula import DistributedKnowledge
from del_core.testing import event_models, formulas, kripke_models

AGENTS = ("a", "b")


def shortest_by_enumeration(initial, actions, goal, max_length, coordinated=False):
    """The length of a shortest plan of at most ``max_length`` actions, by trying every
    sequence of applicable actions with plain product updates (no contraction), or None."""
    level = [initial]
    if initial.check(goal):
        return 0
    for length in range(1, max_length + 1):
        following = []
        for model in level:
            for action in actions:
                view = perspective(model, action.agent) if coordinated else model
                if not view.designated or not Checker(view).check(action.precondition):
                    continue
                successor = product_update(view, action.event_model)
                if successor.check(goal):
                    return length
                following.append(successor)
        level = following
    return None


def _static(formula):
    return not any(isinstance(node, DistributedKnowledge) for node in formula.walk())


GOALS = formulas(agents=AGENTS, atoms=("p", "q"), max_depth=2).filter(_static)
PRECONDITIONS = formulas(agents=AGENTS, atoms=("p", "q"), max_depth=2).filter(_static)


@st.composite
def problems(draw):
    initial = draw(kripke_models(agents=AGENTS, atoms=("p", "q"), max_worlds=4,
                                 frames=draw(st.sampled_from(["s5", "any"]))))
    count = draw(st.integers(1, 3))
    actions = tuple(
        Action(f"act{k}", draw(event_models(agents=AGENTS, atoms=("p", "q"), max_events=2,
                                            with_beliefs=False, formulas=PRECONDITIONS)),
               agent=draw(st.sampled_from(AGENTS)))
        for k in range(count))
    return initial, actions, draw(GOALS)


@settings(max_examples=40)
@given(problems(), st.sampled_from([False, True]))
def test_breadth_first_plans_are_shortest_valid_and_never_missed(problem, coordinated):
    initial, actions, goal = problem
    expected = shortest_by_enumeration(initial, actions, goal, 2, coordinated)
    found = plan(initial, actions, goal, max_depth=2, coordinated=coordinated)
    assert (None if found is None else len(found)) == expected
    if found is not None:
        assert found.replay(initial).check(goal)
    uniform = plan(initial, actions, goal, search="astar", heuristic="zero", max_depth=2,
                   coordinated=coordinated)
    assert (None if uniform is None else len(uniform)) == expected


@settings(max_examples=30)
@given(problems(), st.sampled_from(["astar", "greedy"]))
def test_best_first_plans_are_valid_and_exist_when_some_plan_does(problem, name):
    initial, actions, goal = problem
    expected = shortest_by_enumeration(initial, actions, goal, 2)
    found = plan(initial, actions, goal, search=name, max_depth=2)
    assert (found is None) == (expected is None)
    if found is not None:
        assert len(found) >= expected
        assert found.replay(initial).check(goal)


SMALL = [
    coin_in_the_box("pl_2"), coin_in_the_box("pl_3"),
    selective_communication("pl_3"), selective_communication("pl_5"), assembly_line(),
    grapevine(3, "pl_2"), robots_anchor(),
]


@pytest.mark.parametrize("problem", SMALL, ids=lambda problem: problem.name)
def test_the_domains_plan_lengths_against_enumeration_and_the_literature(problem):
    found = plan(problem.initial, problem.actions, problem.goal)
    assert found.replay(problem.initial).check(problem.goal)
    if problem.plan_length is not None:
        assert len(found) == problem.plan_length
    bound = len(found) if len(found) <= 3 else 3
    shorter = shortest_by_enumeration(problem.initial, problem.actions, problem.goal,
                                      min(bound, len(found) - 1)) if len(found) else None
    assert shorter is None  # nothing shorter exists (enumerated up to 3 actions)


def test_the_robots_plan_is_the_meeting_then_the_advance():
    problem = robots_anchor()
    assert plan(problem.initial, problem.actions, problem.goal).names == ("meet_1", "advance_1")
    # Advancing blindly agrees on the anchor but leaves A1 and A2 ignorant of the failure.
    blind = plan(problem.initial, problem.actions, "C_{A1,A2,A3} (anchor(A1, 2) & anchor(A2, 2)"
                 " & anchor(A3, 2))")
    assert blind.names == ("advance_1",)


def _lamp():
    """The lamp is off; a sees it, b does not."""
    from del_core.examples.planning_domains import _initial

    initial = _initial(AGENTS, {}, ["on"], {"a": ["on"]}, {"on": False})
    switch = Action("switch", factual_change_event({"on": True}, AGENTS), agent="b")
    tell = Action("tell", announcement_event("!on", AGENTS), agent="a", executable="K_a !on")
    guess = Action("guess", announcement_event("!on", AGENTS), agent="b")
    return initial, (switch, tell, guess)


def test_implicit_coordination_needs_the_agent_to_know():
    initial, (switch, tell, guess) = _lamp()
    # b's truthful "it is off" is applicable, but b cannot know it: only a can say it.
    assert plan(initial, (guess,), "K_b !on").names == ("guess",)
    assert plan(initial, (guess,), "K_b !on", coordinated=True) is None
    coordinated = plan(initial, (guess, tell), "K_b !on", coordinated=True)
    assert coordinated.names == ("tell",) and coordinated.coordinated
    assert coordinated.replay(initial).check("K_b !on")
    assert plan(initial, (switch, tell), "K_a K_b on", coordinated=True).names == ("switch",)
    # a peeking coin: a cannot know beforehand that it will learn tail, only whether.
    coin = coin_in_the_box("pl_2")
    assert plan(coin.initial, coin.actions, "B_a tail", coordinated=True, max_depth=2) is None
    knows = plan(coin.initial, coin.actions, "B_a tail | B_a !tail", coordinated=True)
    assert knows.names == ("open_a@none", "peek_a@none")


def test_budgets_and_their_results():
    problem = selective_communication("pl_5")
    result = search(problem.initial, problem.actions, problem.goal,
                    budget=SearchBudget(max_nodes=3))
    assert result.status is Status.EXHAUSTED and result.plan is None
    assert result.statistics.expanded == 3 and result.exhausted.measure == "nodes"
    with pytest.raises(SearchBudgetError, match="budget of 3 nodes is used up"):
        plan(problem.initial, problem.actions, problem.goal, budget=SearchBudget(max_nodes=3))
    none = search(problem.initial, problem.actions, problem.goal, max_depth=4)
    assert none.status is Status.NO_PLAN and none.statistics.depth == 3
    reports = []
    search(problem.initial, problem.actions, problem.goal, progress=reports.append,
           progress_interval=0.0)
    assert reports and reports[-1].expanded >= reports[0].expanded


def test_bad_problems_are_planning_errors():
    initial, (switch, _, _) = _lamp()
    with pytest.raises(PlanningError, match="unknown search 'dfs'"):
        plan(initial, (switch,), "on", search="dfs")
    with pytest.raises(PlanningError, match="two actions are named 'switch'"):
        plan(initial, (switch, switch), "on")
    anonymous = Action("nobody", switch.event_model)
    with pytest.raises(PlanningError, match="has no agent"):
        plan(initial, (anonymous,), "on", coordinated=True)
    other = Action("other", factual_change_event({"on": True}, ("a", "c")))
    with pytest.raises(PlanningError, match="missing agents 'b'"):
        plan(initial, (other,), "on")
    with pytest.raises(PlanningError, match="agent 'c' is not among"):
        Action("x", switch.event_model, agent="c")


def test_replay_names_the_step_that_fails():
    initial, (switch, tell, _) = _lamp()
    with pytest.raises(UpdateError, match=r"step 2 \(tell\): not applicable"):
        replay(initial, (switch, tell))
    assert replay(initial, (tell, switch)).check("K_b on & K_b K_a on")
