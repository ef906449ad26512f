"""Writing files all or nothing (del_core.files): regular files only, links followed, the same
file never twice, short temporary names, old contents put back when a later target fails, and
every error naming the caller's path."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from del_core.errors import OutputError
from del_core.files import write_atomically, write_files_atomically


def _names(folder: Path) -> list[str]:
    return sorted(path.name for path in folder.iterdir())


def _failing_replace_onto(target: Path, monkeypatch, errno: int = 1) -> None:
    """Make renaming onto ``target`` fail, as on an immutable file or a busy mount point."""
    real_replace = os.replace

    def replace(source, destination):
        if Path(destination) == target:
            raise OSError(errno, os.strerror(errno))
        real_replace(source, destination)

    monkeypatch.setattr(os, "replace", replace)


@pytest.mark.parametrize("existed", [True, False])
def test_a_failed_rename_restores_the_targets_already_replaced(tmp_path, monkeypatch, existed):
    first, second, third = tmp_path / "a.json", tmp_path / "b.dot", tmp_path / "c.svg"
    if existed:
        first.write_text("old a")
    second.write_text("old b")
    _failing_replace_onto(third, monkeypatch)
    with pytest.raises(OutputError) as caught:
        write_files_atomically([(first, b"new a"), (second, b"new b"), (third, b"new c")])
    assert caught.value.filename == str(third)
    assert str(caught.value) == f"{third}: cannot write the file: Operation not permitted"
    assert second.read_text() == "old b"
    assert first.read_text() == "old a" if existed else not first.exists()
    assert _names(tmp_path) == (["a.json", "b.dot"] if existed else ["b.dot"])


def test_a_target_that_cannot_be_restored_is_named_with_its_old_content(tmp_path, monkeypatch):
    first, second = tmp_path / "a.json", tmp_path / "b.dot"
    first.write_text("old a")
    real_replace = os.replace

    def replace(source, destination):
        if Path(destination) == second or Path(source).suffix == ".old":
            raise OSError(5, "Input/output error")
        real_replace(source, destination)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OutputError) as caught:
        write_files_atomically([(first, b"new a"), (second, b"new b")])
    message = str(caught.value)
    assert message.startswith(f"{second}: cannot write the file: Input/output error; not "
                              f"restored: {first} (its old content is in {tmp_path}/.del-")
    kept = Path(message.split("its old content is in ")[1].rstrip(")"))
    assert kept.read_text() == "old a" and first.read_text() == "new a"


def test_every_target_is_checked_before_any_is_written(tmp_path):
    first = tmp_path / "a.json"
    first.write_text("old a")
    (tmp_path / "folder").mkdir()
    with pytest.raises(OutputError, match=r"folder: cannot write the file: it is a folder, not "
                                          r"a regular file$"):
        write_files_atomically([(first, b"new a"), (tmp_path / "folder", b"b")])
    assert first.read_text() == "old a" and _names(tmp_path) == ["a.json", "folder"]


@pytest.mark.parametrize(("make", "kind"), [
    (lambda path: os.mkfifo(path), "a named pipe"),
    (lambda path: path.symlink_to("/dev/null"), "a character device"),
])
def test_special_files_are_refused_and_left_as_they_are(tmp_path, make, kind):
    target = tmp_path / "out"
    make(target)
    before = os.stat(target)
    with pytest.raises(OutputError, match=f"it is {kind}, not a regular file$"):
        write_atomically(target, b"data")
    assert os.stat(target) == before and _names(tmp_path) == ["out"]


def test_a_link_is_followed_to_the_file_it_names(tmp_path):
    (tmp_path / "real").mkdir()
    real = tmp_path / "real" / "model.json"
    real.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    write_atomically(link, b"new")
    assert link.is_symlink() and real.read_text() == "new"
    assert _names(tmp_path / "real") == ["model.json"]


def test_a_dangling_link_creates_the_file_it_names(tmp_path):
    link = tmp_path / "link.json"
    link.symlink_to("made.json")
    write_atomically(link, b"new")
    assert (tmp_path / "made.json").read_text() == "new" and link.is_symlink()


@pytest.mark.parametrize("second", ["same", "relative", "link", "hard link"])
def test_the_same_file_twice_is_refused(tmp_path, monkeypatch, second):
    monkeypatch.chdir(tmp_path)
    target = tmp_path / "m.json"
    target.write_text("old")
    other = {"same": target, "relative": Path("m.json"), "link": tmp_path / "l.json",
             "hard link": tmp_path / "h.json"}[second]
    if second == "link":
        other.symlink_to(target)
    elif second == "hard link":
        os.link(target, other)
    with pytest.raises(OutputError) as caught:
        write_files_atomically([(target, b"1"), (other, b"2")])
    reason = "it is named twice" if second == "same" else f"it is the same file as {target}"
    assert str(caught.value) == f"{other}: cannot write the file: {reason}"
    assert target.read_text() == "old"


def test_temporary_names_are_short_whatever_the_target(tmp_path, monkeypatch):
    seen: list[str] = []
    real_replace = os.replace

    def replace(source, destination):
        seen.append(Path(source).name)
        real_replace(source, destination)

    monkeypatch.setattr(os, "replace", replace)
    name = "x" * 250 + ".json"  # 255 characters: the longest name most file systems allow
    write_atomically(tmp_path / name, b"data")
    assert _names(tmp_path) == [name] and all(len(temporary) < 20 for temporary in seen)


def test_a_replaced_file_keeps_its_permissions(tmp_path):
    target = tmp_path / "m.json"
    target.write_text("old")
    target.chmod(0o640)
    write_atomically(target, b"new")
    assert stat.S_IMODE(target.stat().st_mode) == 0o640 and target.read_text() == "new"


@pytest.mark.skipif(os.geteuid() == 0, reason="root may replace any file in a sticky folder")
def test_another_users_file_in_a_sticky_folder_is_refused_before_writing(tmp_path):
    shared = Path("/tmp")
    theirs = next((path for path in shared.iterdir() if path.is_file() and not path.is_symlink()
                   and path.stat().st_uid != os.geteuid()), None)
    if theirs is None or not shared.stat().st_mode & stat.S_ISVTX:
        pytest.skip("no file of another user in a sticky /tmp")
    with pytest.raises(OutputError, match="belongs to another user, in a folder with the "
                                          "sticky bit"):
        write_files_atomically([(tmp_path / "mine.json", b"1"), (theirs, b"2")])
    assert _names(tmp_path) == []
