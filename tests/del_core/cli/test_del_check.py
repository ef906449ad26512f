"""End-to-end tests of ``del-check`` through its in-process main function."""

from __future__ import annotations

import io
import json
import shutil
from pathlib import Path

import pytest

from del_core.cli import main

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
MUDDY = str(EXAMPLES / "muddy3.json")
FATHER = "m0 | m1 | m2"
NOBODY = "!Kw_c0 m0 & !Kw_c1 m1 & !Kw_c2 m2"
SALLY_UPDATES = [
    arg
    for name in ("sally_put", "sally_leaves", "anne_moves", "sally_returns")
    for arg in ("--update", str(EXAMPLES / f"{name}.json"))
]


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


# -- the worked examples of the spec, exactly ---------------------------------------------------


def test_muddy_static(capsys):
    status, out, err = run(capsys, MUDDY, FATHER, "K_c0 m0", NOBODY)
    assert (status, out, err) == (1, "true\nfalse\ntrue\n", "")


def test_muddy_after_one_round(capsys):
    status, out, _ = run(capsys, MUDDY, "--announce", FATHER, "--announce", NOBODY,
                         "K_c0 m0 & K_c1 m1", "K_c2 m2")
    assert (status, out) == (1, "true\nfalse\n")


def test_muddy_worlds(capsys):
    status, out, _ = run(capsys, MUDDY, "--announce", FATHER, "--announce", NOBODY, "--worlds",
                         "K_c0 m0 & K_c1 m1", "K_c2 m2")
    assert out == "K_c0 m0 & K_c1 m1\tw110\nK_c2 m2\tw011 w101\n"
    assert status == 1


def test_sally_anne(capsys):
    status, out, _ = run(capsys, str(EXAMPLES / "sally_start.json"), *SALLY_UPDATES,
                         "!t", "B_S t", "B_A !t", "B_A B_S t", "B_S !t")
    assert (status, out) == (1, "true\ntrue\ntrue\ntrue\nfalse\n")


# -- options ------------------------------------------------------------------------------------


def test_all_hold_exits_zero(capsys):
    assert run(capsys, MUDDY, FATHER, "m0 & m1") == (0, "true\ntrue\n", "")


def test_zero_formulas_allowed(capsys):
    """The model is loaded and validated (exit 0, nothing on standard output), and standard
    error says that no formula was given and what the command expects."""
    status, out, err = run(capsys, MUDDY)
    assert (status, out) == (0, "")
    assert err == ("del-check: the model is valid; no formula to check (give FORMULA "
                   "arguments, or --save-model or --render to write the model)\n")
    assert run(capsys, MUDDY, "--json") == (0, "[]\n", "")


def test_world_option(capsys):
    status, out, _ = run(capsys, MUDDY, "--world", "w000", FATHER, "!m0")
    assert (status, out) == (1, "false\ntrue\n")


def test_worlds_empty_list_has_nothing_after_tab(capsys):
    _, out, _ = run(capsys, MUDDY, "--worlds", "false", "m0 & m1 & m2")
    assert out == "false\t\nm0 & m1 & m2\tw111\n"


def test_worlds_in_plain_string_order_and_canonical_form(capsys):
    _, out, _ = run(capsys, MUDDY, "--worlds", "(m2)", "m0 ∧ ¬m1")
    assert out == "m2\tw001 w011 w101 w111\nm0 & !m1\tw100 w101\n"


def test_json_output(capsys):
    status, out, _ = run(capsys, MUDDY, "--json", FATHER, "K_c0 m0")
    assert status == 1
    records = json.loads(out)
    assert records[0] == {"formula": FATHER, "holds": True,
                          "worlds": ["w001", "w010", "w011", "w100", "w101", "w110", "w111"]}
    assert records[1]["formula"] == "K_c0 m0" and records[1]["holds"] is False
    assert records[1]["worlds"] == []


def test_explain_prints_witness_after_false_line(capsys):
    status, out, _ = run(capsys, MUDDY, "--explain", "m0", "K_c0 m0")
    lines = out.splitlines()
    assert status == 1 and lines[0] == "true" and lines[1] == "false"
    witness = "\n".join(lines[2:])
    assert "w010" in witness  # c0 cannot tell w110 from w010, where m0 is false


def test_explain_in_json(capsys):
    _, out, _ = run(capsys, MUDDY, "--json", "--explain", "K_c0 m0", "m0")
    records = json.loads(out)
    assert records[0]["explanation"] is not None
    assert records[1]["explanation"] is None


def test_announcements_apply_in_order(capsys):
    # Announcing 'm0' then '!K_c0 m0' is fine; the other order fails at the second step
    # because after learning m0 publicly, c0 knows m0.
    status, out, _ = run(capsys, MUDDY, "--announce", "!K_c0 m0", "--announce", "m0", "K_c0 m0")
    assert (status, out) == (0, "true\n")
    status, out, err = run(capsys, MUDDY, "--announce", "m0", "--announce", "!K_c0 m0", "m0")
    assert status == 2 and out == ""
    assert "step 2" in err and "!K_c0 m0" in err


def test_update_with_named_event(capsys):
    start = str(EXAMPLES / "sally_start.json")
    put = str(EXAMPLES / "sally_put.json")
    moves = str(EXAMPLES / "anne_moves.json")
    status, out, _ = run(capsys, start, "--update", put, "--update", f"{moves}:skip", "t")
    assert (status, out) == (0, "true\n")


def test_update_unknown_event_is_an_error(capsys):
    start = str(EXAMPLES / "sally_start.json")
    moves = str(EXAMPLES / "anne_moves.json")
    status, out, err = run(capsys, start, "--update", f"{moves}:jump", "t")
    assert status == 2 and out == "" and "jump" in err


def test_events_option_makes_event_modalities_available(capsys):
    start = str(EXAMPLES / "sally_start.json")
    put = str(EXAMPLES / "sally_put.json")
    status, out, _ = run(capsys, start, "--events", f"put={put}", "[put:e]t", "<put>t", "t")
    assert (status, out) == (1, "true\ntrue\nfalse\n")


def test_minimize_contracts_after_updates(capsys, tmp_path):
    # Two indistinguishable events with the same (trivial) precondition duplicate every world;
    # the contraction folds the copies back.
    blur = tmp_path / "blur.json"
    agents = ["c0", "c1", "c2"]
    blur.write_text(json.dumps({
        "agents": agents,
        "events": {"e1": {"pre": "true"}, "e2": {"pre": "true"}},
        "relations": {a: {"partition": [["e1", "e2"]]} for a in agents},
        "designated": ["e1"],
    }))
    sizes = {}
    for flags in ([], ["--minimize"]):
        saved = tmp_path / f"out{len(flags)}.json"
        status, _, _ = run(capsys, MUDDY, "--update", str(blur), *flags, "--save-model",
                           str(saved), "m0")
        assert status == 0
        sizes[bool(flags)] = len(json.loads(saved.read_text())["worlds"])
    assert sizes == {False: 16, True: 8}


def test_minimize_warns_about_distributed_knowledge(capsys):
    status, out, err = run(capsys, MUDDY, "--announce", "m0", "--minimize", "D_{c1,c2} m0")
    assert (status, out) == (0, "true\n")
    assert "warning" in err and "D_" in err
    assert run(capsys, MUDDY, "--announce", "m0", "--minimize", "K_c1 m0")[2] == ""


def test_save_model_round_trip(capsys, tmp_path):
    saved = tmp_path / "after.json"
    run(capsys, MUDDY, "--announce", FATHER, "--announce", NOBODY, "--save-model", str(saved))
    status, out, _ = run(capsys, str(saved), "--worlds", "K_c2 m2")
    assert (status, out) == (1, "K_c2 m2\tw011 w101\n")


def test_sally_saved_model_has_two_worlds(capsys, tmp_path):
    saved = tmp_path / "sally.json"
    run(capsys, str(EXAMPLES / "sally_start.json"), *SALLY_UPDATES, "--save-model", str(saved))
    assert len(json.loads(saved.read_text())["worlds"]) == 2


@pytest.mark.parametrize("suffix", [".dot", ".svg", ".png"])
def test_render(capsys, tmp_path, suffix):
    picture = tmp_path / f"model{suffix}"
    status, out, _ = run(capsys, MUDDY, "--render", str(picture))
    assert (status, out) == (0, "")
    data = picture.read_bytes()
    assert data
    if suffix == ".dot":
        assert data.startswith(b"digraph")
    if suffix == ".png":
        assert data.startswith(b"\x89PNG")
    if suffix == ".svg":
        assert b"<svg" in data


def test_stdin_model(capsys, monkeypatch):
    monkeypatch.setattr("sys.stdin", io.StringIO(Path(MUDDY).read_text()))
    assert run(capsys, "-", "m0 & m1 & !m2") == (0, "true\n", "")


def test_formula_after_double_dash(capsys):
    status, out, err = run(capsys, MUDDY, "--", "-m0")
    assert status == 2 and out == "" and "formula 1" in err


def test_options_and_formulas_in_any_order(capsys):
    status, out, _ = run(capsys, "--world", "w111", MUDDY, "m0", "--announce", FATHER, "m2")
    assert (status, out) == (0, "true\ntrue\n")


def test_update_file_name_containing_colon(capsys, tmp_path):
    odd = tmp_path / "put:e.json"
    shutil.copy(EXAMPLES / "sally_put.json", odd)
    status, out, _ = run(capsys, str(EXAMPLES / "sally_start.json"), "--update", str(odd), "t")
    assert (status, out) == (0, "true\n")


# -- errors: message on stderr, exit 2, nothing on stdout, nothing written -----------------------


def assert_error(result: tuple[int, str, str], *fragments: str) -> None:
    status, out, err = result
    assert status == 2, (status, out, err)
    assert out == ""
    assert err.startswith("del-check: ") or err.startswith("usage:")
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in err, err


def test_syntax_error_has_position_and_caret(capsys):
    status, out, err = run(capsys, MUDDY, "m0", "m0 & ")
    assert_error((status, out, err), "formula 2", "line 1, column", "^")


def test_error_prints_no_partial_results(capsys, tmp_path):
    saved = tmp_path / "never.json"
    assert_error(run(capsys, MUDDY, "m0", "K_nobody m0", "--save-model", str(saved)), "nobody")
    assert not saved.exists()


def test_missing_model_file(capsys, tmp_path):
    assert_error(run(capsys, str(tmp_path / "absent.json"), "p"), "absent.json")


def test_malformed_model_file(capsys, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"agents": ["a"],\n "worlds": }')
    assert_error(run(capsys, str(bad), "p"), "bad.json", "line 2")


def test_unknown_world(capsys):
    assert_error(run(capsys, MUDDY, "--world", "w999", "m0"), "w999")


def test_world_not_in_final_model(capsys):
    assert_error(run(capsys, MUDDY, "--announce", "m0", "--world", "w000", "m0"), "w000")


def test_announcement_false_at_designated_world(capsys):
    assert_error(run(capsys, MUDDY, "--announce", "m2", "m0"), "--announce", "step 1")


def test_update_with_other_agents(capsys):
    assert_error(run(capsys, MUDDY, "--update", str(EXAMPLES / "sally_put.json"), "m0"),
                 "sally_put.json")


def test_unknown_event_model_in_formula(capsys):
    assert_error(run(capsys, MUDDY, "[nothing:e]m0"), "nothing")


def test_bad_events_option(capsys):
    assert_error(run(capsys, MUDDY, "--events", "oops", "m0"), "NAME=FILE")


def test_render_bad_suffix(capsys, tmp_path):
    assert_error(run(capsys, MUDDY, "--render", str(tmp_path / "x.gif")), ".gif")


def test_unknown_option_is_usage_error(capsys):
    status, out, err = run(capsys, MUDDY, "--frobnicate")
    assert status == 2 and out == "" and "usage:" in err


def test_missing_model_says_only_model_is_required(capsys):
    status, out, err = run(capsys)
    assert status == 2 and out == ""
    assert "MODEL is required" in err and "FORMULA" not in err.splitlines()[-1]


def test_a_bug_is_reported_without_traceback(capsys, monkeypatch):
    def broken(*args, **kwargs):
        raise TypeError("simulated defect")

    monkeypatch.setattr("del_core.cli.explicit.evaluate", broken)
    status, out, err = run(capsys, MUDDY, "m0")
    assert status == 2 and out == ""
    assert "internal error" in err and "simulated defect" in err and "Traceback" not in err


def test_help_exits_zero(capsys):
    status, out, _ = run(capsys, "--help")
    assert status == 0 and "del-check" in out


def test_version_is_the_distribution_version(capsys):
    import importlib.metadata

    status, out, err = run(capsys, "--version")
    assert (status, out, err) == (0, f"del-check {importlib.metadata.version('epiplan')}\n", "")
