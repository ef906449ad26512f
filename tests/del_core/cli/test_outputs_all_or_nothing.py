"""del-check writes --save-model and --render together or not at all: when one of them cannot
be produced or written, the command fails (exit 2, nothing printed) and leaves no file."""

from __future__ import annotations

from pathlib import Path

import pytest

from del_core.cli import main

MUDDY = str(Path(__file__).resolve().parents[3] / "examples" / "muddy3.json")


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_bad_render_suffix_leaves_no_saved_model(tmp_path, capsys):
    saved = tmp_path / "saved.json"
    status, out, err = _run(capsys, MUDDY, "m0", "--save-model", str(saved),
                            "--render", str(tmp_path / "picture.gif"))
    assert (status, out) == (2, "") and ".gif" in err
    assert not saved.exists()


def test_unwritable_render_folder_leaves_no_saved_model(tmp_path, capsys):
    saved = tmp_path / "saved.json"
    picture = tmp_path / "absent" / "picture.dot"
    status, out, err = _run(capsys, MUDDY, "m0", "--save-model", str(saved),
                            "--render", str(picture))
    assert (status, out) == (2, "")
    assert str(picture) in err and ".tmp" not in err
    assert not saved.exists()
    assert list(tmp_path.iterdir()) == []


def test_unwritable_model_folder_leaves_no_picture(tmp_path, capsys):
    picture = tmp_path / "picture.dot"
    saved = tmp_path / "absent" / "saved.json"
    status, out, err = _run(capsys, MUDDY, "m0", "--render", str(picture),
                            "--save-model", str(saved))
    assert (status, out) == (2, "") and str(saved) in err
    assert list(tmp_path.iterdir()) == []


def test_render_onto_a_folder_leaves_no_saved_model(tmp_path, capsys):
    saved = tmp_path / "saved.json"
    folder = tmp_path / "folder.dot"
    folder.mkdir()
    status, out, err = _run(capsys, MUDDY, "m0", "--save-model", str(saved),
                            "--render", str(folder))
    assert (status, out) == (2, "") and "folder.dot" in err
    assert not saved.exists()
    assert [path.name for path in tmp_path.iterdir()] == ["folder.dot"]


@pytest.mark.parametrize("order", ["save-first", "render-first"])
def test_both_written_when_both_can_be(tmp_path, capsys, order):
    saved, picture = tmp_path / "saved.json", tmp_path / "picture.dot"
    options = [["--save-model", str(saved)], ["--render", str(picture)]]
    if order == "render-first":
        options.reverse()
    status, out, _ = _run(capsys, MUDDY, "m0", *options[0], *options[1])
    assert (status, out) == (0, "true\n")
    assert saved.read_text().startswith("{") and picture.read_text().startswith("digraph")


