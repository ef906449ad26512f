"""del-check errors name where they happened: the formula (by number and text), the step of
--announce / --update (with its file), and for a --world that is not in the final model, the
step that removed or renamed it."""

from __future__ import annotations

from pathlib import Path

from del_core.cli import main

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
MUDDY = str(EXAMPLES / "muddy3.json")
START = str(EXAMPLES / "sally_start.json")
MOVES = str(EXAMPLES / "anne_moves.json")


def _error(capsys, *argv: str) -> str:
    status = main(list(argv))
    captured = capsys.readouterr()
    assert (status, captured.out) == (2, ""), captured
    assert captured.err.startswith("del-check: ") and "Traceback" not in captured.err
    return captured.err


def test_unknown_agent_names_the_formula(capsys):
    err = _error(capsys, MUDDY, "m0", "K_zz m0")
    assert err.startswith("del-check: formula 2 ('K_zz m0'): unknown agent 'zz'")


def test_unknown_event_model_names_the_formula(capsys):
    err = _error(capsys, MUDDY, "[nothing:e]m0")
    assert err.startswith("del-check: formula 1 ('[nothing:e]m0'): unknown event model 'nothing'")


def test_event_model_with_other_agents_names_the_option(capsys):
    err = _error(capsys, MUDDY, "--events", f"S={MOVES}", "m0", "<S>m0")
    assert err.startswith(f"del-check: --events 'S={MOVES}': the event model's agents")


def test_unknown_event_of_an_update_names_the_step_and_file(capsys):
    err = _error(capsys, START, "--update", f"{MOVES}:jump", "t")
    assert err.startswith(f"del-check: --update {MOVES}:jump (step 1): unknown event 'jump'")


def test_announcement_syntax_error_names_the_step_and_text(capsys):
    err = _error(capsys, MUDDY, "--announce", "m0", "--announce", "m1 &", "m0")
    assert err.startswith("del-check: --announce 'm1 &' (step 2): line 1, column 5:")


def test_world_removed_by_an_announcement_names_the_step(capsys):
    err = _error(capsys, MUDDY, "--announce", "m0 | m1 | m2", "--world", "w000", "m0")
    assert err.startswith("del-check: --world 'w000': not in the final model")
    assert "--announce 'm0 | m1 | m2' (step 1) removed it" in err


def test_world_renamed_by_an_update_names_the_step_and_new_names(capsys):
    err = _error(capsys, START, "--update", MOVES + ":skip", "--world", "w", "t")
    assert f"--update {MOVES}:skip (step 1)" in err and "'w.skip'" in err


def test_world_that_never_existed(capsys):
    err = _error(capsys, MUDDY, "--world", "w999", "m0")
    assert err.startswith("del-check: --world 'w999': no such world in the model")


def test_world_after_an_update_is_found_by_its_new_name(capsys):
    status = main([START, "--update", MOVES + ":skip", "--world", "w.skip", "p"])
    assert (status, capsys.readouterr().out) == (0, "true\n")
