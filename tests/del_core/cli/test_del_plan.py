"""``del-plan`` end to end: the plan and its statistics, JSON, exit statuses 0 / 1 / 2, error
messages, progress on standard error, implicitly coordinated plans."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from del_core.cli_plan import main

ROOT = Path(__file__).resolve().parents[3]
PLANNING = ROOT / "examples" / "planning"
SC = [str(PLANNING / "selective_communication" / "initial.json"), "--actions",
      str(PLANNING / "selective_communication" / "actions.json")]


def run(capsys, *argv):
    status = main([str(word) for word in argv])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_a_plan_one_action_a_line_then_the_statistics(capsys):
    status, out, err = run(capsys, *SC, "--goal", "B_c q & !B_b q")
    lines = out.splitlines()
    assert status == 0 and err == ""
    assert lines[:5] == ["right", "sense", "right", "right", "shout_4"]
    assert lines[5].startswith("# plan of 5 actions (bfs): ") and "expanded" in lines[5]


def test_json_and_every_search(capsys):
    for name in ("bfs", "astar", "greedy"):
        status, out, _ = run(capsys, *SC, "--goal", "B_a q & B_c B_b q", "--search", name,
                             "--json")
        record = json.loads(out)
        assert status == 0 and record["status"] == "found" and record["search"] == name
        assert record["plan"][-1] == "shout_2" and record["length"] == len(record["plan"])
        assert set(record["statistics"]) == {"expanded", "generated", "duplicates", "states",
                                             "depth", "seconds"}


def test_no_plan_within_the_depth_and_an_exhausted_budget_exit_1(capsys):
    status, out, _ = run(capsys, *SC, "--goal", "B_c q & !B_b q", "--max-depth", "4")
    assert status == 1 and out.startswith("# no plan of at most 4 actions exists: ")
    status, out, _ = run(capsys, *SC, "--goal", "B_c q & !B_b q", "--max-nodes", "2", "--json")
    record = json.loads(out)
    assert status == 1 and record["status"] == "exhausted" and record["plan"] is None
    assert "budget of 2 nodes is used up" in record["reason"]


def test_implicitly_coordinated_plans(capsys):
    coin = [PLANNING / "coin_in_the_box" / "initial.json", "--actions",
            PLANNING / "coin_in_the_box" / "actions.json"]
    status, out, _ = run(capsys, *coin, "--goal", "B_a tail | B_a !tail", "--implicit")
    assert status == 0 and out.splitlines()[:2] == ["open_a@none", "peek_a@none"]
    assert "implicitly coordinated" in out.splitlines()[2]


@pytest.mark.parametrize(("extra", "message"), [
    (["--goal", "B_c q &"], "del-plan: --goal 'B_c q &': line 1, column 8: expected a formula"),
    (["--goal", "q", "--search", "dfs"], "argument --search: invalid choice: 'dfs'"),
    (["--goal", "q", "--max-nodes", "0"], "expected a positive number, not '0'"),
    (["--goal", "K_z q"], "unknown agent 'z'"),
])
def test_errors_exit_2_with_one_message(capsys, extra, message):
    status, out, err = run(capsys, *SC, *extra)
    assert status == 2 and out == "" and message in err and "Traceback" not in err


def test_bad_action_files_name_the_file_and_the_place(capsys, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"actions": {"x": {"agent": "z", "agents": ["a", "b", "c"],
                                                 "events": {"e": {}},
                                                 "relations": {a: {"partition": [["e"]]}
                                                               for a in "abc"},
                                                 "designated": ["e"]}}}))
    status, _, err = run(capsys, SC[0], "--actions", bad, "--goal", "q")
    assert status == 2
    assert err.strip() == (f"del-plan: {bad}: actions.x.agent: unknown agent 'z' (the event "
                           "model's agents: a, b, c)")
    status, _, err = run(capsys, SC[0], "--actions", tmp_path / "missing.json", "--goal", "q")
    assert status == 2 and "missing.json: cannot read the file" in err


def test_the_installed_command_shows_progress_on_long_searches(tmp_path):
    grapevine = PLANNING / "grapevine_3"
    result = subprocess.run(
        [sys.executable, "-c", "import sys; import del_core.cli_plan as c; "
         "c.PROGRESS_INTERVAL = 0.0; sys.exit(c.main(sys.argv[1:]))",
         str(grapevine / "initial.json"), "--actions", str(grapevine / "actions.json"),
         "--goal", "B_a sb & B_b sc", "--progress"], capture_output=True, text=True,
        timeout=300, cwd=tmp_path, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stderr.startswith("del-plan: searching: ")


def test_no_progress_lines_when_standard_error_is_not_a_terminal(tmp_path):
    """Without ``--progress`` a pipe gets no progress line, however long the search takes (here
    reports are due at once), so what a script or a test reads does not depend on the speed
    of the machine."""
    grapevine = PLANNING / "grapevine_3"
    result = subprocess.run(
        [sys.executable, "-c", "import sys; import del_core.cli_plan as c; "
         "c.PROGRESS_INTERVAL = 0.0; sys.exit(c.main(sys.argv[1:]))",
         str(grapevine / "initial.json"), "--actions", str(grapevine / "actions.json"),
         "--goal", "B_a sb & B_b sc"], capture_output=True, text=True, timeout=300,
        cwd=tmp_path, check=False)
    assert result.returncode == 0 and result.stderr == ""
    assert result.stdout.splitlines()[:2] == ["share_b_sb_1@a+c", "share_c_sc_1@a+b"]


COIN = [str(PLANNING / "coin_in_the_box" / "initial.json"), "--actions",
        str(PLANNING / "coin_in_the_box" / "actions.json"), "--goal", "B_a tail"]


def test_validate_a_plan_del_plan_printed(capsys, tmp_path):
    status, found, _ = run(capsys, *COIN)
    assert status == 0
    plan = tmp_path / "plan.txt"
    plan.write_text(found)
    assert run(capsys, *COIN, "--validate", plan) == (
        0, "valid: 2 actions, each applicable, reach the goal\n", "")


@pytest.mark.parametrize(("text", "verdict"), [
    ("peek_a@none\nopen_a@none\n", "line 1: 'peek_a@none': not applicable: its precondition"),
    ("open_a@none\n\n# a comment\nfly  # no such action\n", "line 4: no action is named 'fly'"),
    ("open_a@none\n", "the goal B_a tail does not hold after the plan"),
])
def test_an_invalid_plan_is_named_with_its_line(capsys, tmp_path, text, verdict):
    plan = tmp_path / "plan.txt"
    plan.write_text(text)
    status, out, err = run(capsys, *COIN, "--validate", plan)
    assert (status, err) == (1, "")
    assert out.startswith(f"invalid: {plan}: {verdict}")
    status, out, _ = run(capsys, *COIN, "--validate", plan, "--json")
    record = json.loads(out)
    assert status == 1 and record["valid"] is False and verdict.split(": ", 1)[-1][:20] in (
        record["reason"])


def test_an_implicit_plan_is_checked_from_each_agent_s_view(capsys, tmp_path):
    plan = tmp_path / "plan.txt"
    plan.write_text("open_a@none\npeek_a@none\n")
    status, out, _ = run(capsys, *COIN[:-1], "B_a tail | B_a !tail", "--implicit",
                         "--validate", plan)
    assert (status, out) == (0, "valid: 2 actions, each applicable and known so by its "
                                "agent, reach the goal\n")


def test_validate_refuses_search_options_and_missing_files(capsys, tmp_path):
    status, out, err = run(capsys, *COIN, "--validate", tmp_path / "none.txt")
    assert (status, out) == (2, "") and "none.txt: cannot read the file" in err
    plan = tmp_path / "plan.txt"
    plan.write_text("open_a@none\n")
    status, _, err = run(capsys, *COIN, "--validate", plan, "--max-depth", "3")
    assert status == 2 and "--max-depth does not apply" in err


def test_the_parser_s_names_are_the_planner_s():
    from del_core.cli_plan import HEURISTIC_NAMES, SEARCH_NAMES
    from del_core.planning import HEURISTICS, SEARCHES

    assert tuple(sorted(SEARCHES)) == SEARCH_NAMES
    assert tuple(sorted(HEURISTICS)) == HEURISTIC_NAMES


def _loaded_by(*argv: str) -> set[str]:
    """The modules in sys.modules after ``del-plan argv`` in a fresh interpreter."""
    probe = ("import contextlib, io, sys\nfrom del_core.cli_plan import main\n"
             "with contextlib.redirect_stdout(io.StringIO()):\n"
             f"    status = main({list(argv)!r})\n"
             "print(status, ' '.join(sorted(sys.modules)))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True, cwd=ROOT)
    status, modules = done.stdout.split(" ", 1)
    assert status in ("0", "1"), done.stdout
    return set(modules.split())


def test_help_loads_no_numpy_and_a_plan_without_common_knowledge_no_scipy():
    assert not {"numpy", "scipy", "lark"} & _loaded_by("--help")
    coin = PLANNING / "coin_in_the_box"
    for argv in ([str(coin / "problem.txt")],
                 [str(coin / "initial.json"), "--actions", str(coin / "actions.json"), "--goal",
                  "B_a tail", "--search", "astar", "--heuristic", "planning-graph"]):
        assert "scipy" not in _loaded_by(*argv)
