"""mA* problem files: the initial state is deep's, observers and effects are decided per state,
and bad files or options are errors naming the line, exit status 2, with nothing written to
standard output. The plan lengths against the compiled encodings: test_standard_domains.py."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from del_core.cli_plan import main
from del_core.errors import PlanningError
from del_core.mastar import load_problem, problem_from_text
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.planning.observed import ONTIC, Effect, ObservedAction
from del_core.semantics.checker import Checker
from del_core.syntax.formula import Atom

PLANNING = Path(__file__).resolve().parents[3] / "examples" / "planning"

SMALL = """fluent p, q;
action tell;
agent a, b;
executable tell if p;
tell announces p;
a observes tell;
initially p, q;
initially C([a, b], q);
goal B(b, p);
"""


def test_the_initial_state_is_deeps_finitary_s5_model():
    problem = load_problem(PLANNING / "grapevine_3" / "problem.txt")
    initial = problem.initial
    assert len(initial.world_names) == 8 and len(initial.designated) == 1
    assert len(problem.actions) == 24
    assert initial.check("B_a sa & !B_a sb & !B_a !sb & C_{a,b,c} at_a_1")
    assert problem_from_text(SMALL).initial.check("!B_b p & !B_b !p & C_{a,b} q")


def test_observers_decided_per_state_and_event_models_cached():
    flip = ObservedAction("flip", ("a", "b"), ONTIC, (Effect((("p", True),), Atom("q")),),
                          full={"a": Atom("q")})
    model = KripkeModel(("a", "b"), ("w0", "w1"), ("p", "q"), np.array([[0, 1], [0, 0]], bool),
                        {"a": Partition.total(2), "b": Partition.total(2)}, (0,))
    first = flip.event_model_at(Checker(model))
    assert first is flip.event_model_at(Checker(model))
    assert first.knowledge["a"].successors(0).tolist() == [0]
    assert first.knowledge["b"].successors(0).tolist() == [1]
    unmoved = flip.event_model_at(Checker(model.with_designated([1])))
    assert unmoved.knowledge["a"].successors(0).tolist() == [1] and not unmoved.postconditions[0]
    assert flip.event_model_at(Checker(model.with_designated([0, 1]))) is None
    with pytest.raises(PlanningError, match="both true and false"):
        ObservedAction("x", ("a",), ONTIC, (Effect((("p", True),)), Effect((("p", False),)))
                       ).event_model_at(Checker(model))


def run(capsys, *argv):
    status = main([str(word) for word in argv])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


@pytest.mark.parametrize(("text", "message"), [
    (SMALL.replace("tell announces p;", "tell announces p"),
     "line 6: expected ';' after 'p', found 'a'"),
    (SMALL.replace("a observes tell;", "c observes tell;"), "line 6: 'c' is not a declared agent"),
    (SMALL + "goal B(a, r);\n", "line 10: 'r' is not a declared fluent"),
    (SMALL.replace("initially p, q;", "initially -q;"),
     "line 7: the actual world's fluents hold at none of the 2 initial worlds"),
    (SMALL + "initially B(a, p);\n", "line 10: deep builds no initial state from B_a p"),
    (SMALL.replace("tell announces p;", "tell announces p;\ntell causes q;"),
     "line 6: 'tell' causes, but line 5 says it announces"),
    (SMALL + "#\n", "line 10: unexpected character '#'"),
])
def test_a_bad_file_is_an_error_naming_its_line(capsys, tmp_path, text, message):
    path = tmp_path / "bad.txt"
    path.write_text(text)
    status, out, err = run(capsys, path)
    assert status == 2 and out == ""
    assert err.startswith(f"del-plan: {path}: ") and message in err


def test_actions_or_goal_with_an_mastar_problem_exit_2(capsys):
    problem = PLANNING / "coin_in_the_box" / "problem.txt"
    for option in (["--actions", PLANNING / "coin_in_the_box" / "actions.json"],
                   ["--goal", "B_a tail"]):
        status, out, err = run(capsys, problem, *option)
        assert status == 2 and out == "" and f"{option[0]} does not apply" in err
    status, _, err = run(capsys, PLANNING / "coin_in_the_box" / "initial.json")
    assert status == 2 and "--actions and --goal needed" in err


def test_budgets_apply_and_plans_validate(capsys):
    problem = PLANNING / "grapevine_3" / "problem.txt"
    status, out, err = run(capsys, problem, "--max-worlds", "4")
    assert status == 2 and out == "" and "over the size budget of 4 worlds" in err
    status, out, _ = run(capsys, problem, "--max-nodes", "1")
    assert status == 1 and "budget of 1 nodes is used up" in out
    coin = PLANNING / "coin_in_the_box"
    status, out, _ = run(capsys, coin / "problem.txt", "--validate", coin / "plan_mastar.txt")
    assert status == 0 and out.startswith("valid: 2 actions")


@pytest.mark.parametrize("actual", ["initially q;\n", "initially -p;\n", ""])
def test_fluents_the_initially_statements_leave_open_are_false_in_the_actual_world(actual):
    # deep points at the last world it generates: false first, in the fluents' alphabetical order
    problem = problem_from_text(SMALL.replace("initially p, q;\n", actual))
    model = problem.initial
    world = model.designated[0]
    assert len(model.designated) == 1 and model.world_names == ("w0", "w1")
    assert not model.valuation[world, model.atoms.index("p")]
    assert model.valuation[world, model.atoms.index("q")]


def test_a_name_declared_twice_counts_once_and_an_action_without_effects_changes_nothing():
    text = SMALL.replace("fluent p, q;", "fluent p, q;\nfluent q;").replace(
        "action tell;", "action tell, wait, q;")  # an action may share a fluent's name
    problem = problem_from_text(text)
    assert problem.initial.atoms == ("p", "q")
    assert [action.name for action in problem.actions] == ["tell", "wait", "q"]
    wait = next(action for action in problem.actions if action.name == "wait")
    assert wait.kind == ONTIC and wait.effects == ()
