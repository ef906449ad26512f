"""del-check refuses option values that cannot mean anything instead of ignoring them:
``--update FILE:`` (an event name missing after the colon) and ``--events NAME=FILE`` whose
NAME no formula could write."""

from __future__ import annotations

from pathlib import Path

from del_core.cli import main

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
START = str(EXAMPLES / "sally_start.json")
MOVES = str(EXAMPLES / "anne_moves.json")


def _error(capsys, *argv: str) -> str:
    status = main(list(argv))
    captured = capsys.readouterr()
    assert (status, captured.out) == (2, ""), captured
    assert captured.err.startswith("del-check: ") and "Traceback" not in captured.err
    return captured.err


def test_empty_event_name_after_colon_is_an_error(capsys):
    # It used to mean "all designated events", as if the colon were not there.
    err = _error(capsys, START, "--update", f"{MOVES}:", "t")
    assert "event name missing after ':'" in err and "(step 1)" in err


def test_a_file_whose_name_ends_with_a_colon_is_still_a_file(capsys, tmp_path):
    odd = tmp_path / "put.json:"
    odd.write_text((EXAMPLES / "sally_put.json").read_text())
    status = main([START, "--update", f"{odd}", "--worlds", "t"])
    assert (status, capsys.readouterr().out) == (0, "t\tw.e\n")


def test_events_name_must_be_a_name(capsys):
    err = _error(capsys, START, "--events", f"1X={MOVES}", "t")
    assert "--events '1X=" in err and "invalid event model name '1X'" in err
    err = _error(capsys, START, "--events", f"K_a={MOVES}", "t")
    assert "invalid event model name 'K_a'" in err
