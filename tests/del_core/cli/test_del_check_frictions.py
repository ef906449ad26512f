"""Small frictions of del-check: a warning for atoms the model never mentions, and a clear word
when a Kripke model and an event model change places."""

from __future__ import annotations

from pathlib import Path

import pytest

from del_core.cli import main
from del_core.errors import UpdateError
from del_core.io import load_model
from del_core.semantics.update import announce

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
MUDDY = str(EXAMPLES / "muddy3.json")
SALLY_START = str(EXAMPLES / "sally_start.json")
SALLY_PUT = str(EXAMPLES / "sally_put.json")


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_an_unknown_atom_is_answered_with_a_warning_on_stderr(capsys):
    status, out, err = run(capsys, MUDDY, "m0", "K_c0 a_0")
    assert (status, out) == (1, "true\nfalse\n")
    assert err == ("del-check: warning: formula 2 ('K_c0 a_0'): atom 'a_0' does not occur in "
                   "the model, so it is false everywhere\n")


def test_several_unknown_atoms_and_announcements_are_named(capsys):
    status, out, err = run(capsys, MUDDY, "--announce", "m0 | x", "y & z | m1")
    assert status == 0 and out == "true\n"
    assert err.splitlines() == [
        "del-check: warning: --announce 'm0 | x' (step 1): atom 'x' does not occur in the "
        "model, so it is false everywhere",
        "del-check: warning: formula 1 ('y & z | m1'): atoms 'y', 'z' do not occur in the "
        "model, so they are false everywhere",
    ]


def test_atoms_that_an_update_assigns_are_known(capsys):
    # sally_start has only p; sally_put assigns t (the marble is in the basket)
    assert run(capsys, SALLY_START, "--update", SALLY_PUT, "t") == (0, "true\n", "")


def test_known_atoms_give_no_warning(capsys):
    assert run(capsys, MUDDY, "m0 | m1 | m2", "K_c0 m0") == (1, "true\nfalse\n", "")


def test_announcing_an_unknown_atom_says_the_model_never_mentions_it():
    with pytest.raises(UpdateError, match=r"false at every designated world \(w110\); the model "
                       r"never mentions atom 'a_0'$"):
        announce(load_model(MUDDY), "a_0")


def test_an_event_model_given_as_model_says_to_use_update(capsys):
    status, out, err = run(capsys, SALLY_PUT, "t")
    assert (status, out) == (2, "")
    assert err == (f"del-check: {SALLY_PUT}: this is an event model, not a Kripke model (it has "
                   "'events' and no 'worlds'): give it to del-check with --update, or read it "
                   "with load_event_model\n")


def test_a_kripke_model_given_to_update_says_to_give_it_as_model(capsys):
    status, out, err = run(capsys, MUDDY, "--update", MUDDY, "m0")
    assert (status, out) == (2, "")
    assert "this is a Kripke model, not an event model (it has 'worlds' and no 'events'): " \
           "give it to del-check as MODEL" in err
