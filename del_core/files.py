"""Writing files whole or not at all: the one place del_core puts bytes on disk.

A target is followed through symbolic links to the file it names and must be a regular file
or not exist yet: a device, a pipe or a folder is refused, so ``/dev/full`` is never replaced
by a regular file. Each file's data goes to a temporary file beside its target (a short name,
whatever the target's length), which replaces the target only when complete; several targets
are replaced together or not at all.
"""

from __future__ import annotations

import os
import secrets
import shutil
import stat
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from del_core.errors import OutputError

__all__ = ["write_atomically", "write_files_atomically"]

#: How many random names to try for a temporary file before giving up.
_NAME_ATTEMPTS = 8

_KINDS = {stat.S_IFCHR: "a character device", stat.S_IFBLK: "a block device",
          stat.S_IFIFO: "a named pipe", stat.S_IFSOCK: "a socket", stat.S_IFDIR: "a folder"}


def write_atomically(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder that replaces it
    only when complete, so an error never leaves a half-written file (a new file's permissions
    follow the umask, a replaced file keeps its own). Raises ``OutputError`` naming ``path``."""
    write_files_atomically([(path, data)])


@dataclass
class _Target:
    """One file being written: the path as the caller gave it, the file it names (links
    followed), its status when it exists, and the temporary and backup files beside it."""

    shown: str
    real: Path
    status: os.stat_result | None
    temporary: Path | None = None
    backup: Path | None = None

    def error(self, reason: str) -> OutputError:
        return OutputError(self.shown, reason)


def write_files_atomically(files: Sequence[tuple[str | os.PathLike[str], bytes]]) -> None:
    """Write several files all or none.

    Every target is checked first (a regular file or nothing, not named twice, replaceable by
    this user); then each one's data goes to a temporary file beside it; the targets are
    replaced only once every temporary file is complete; and should a replacement still fail,
    the targets already replaced get their old content back (or go, if they did not exist).

    Raises ``OutputError`` whose ``filename`` is the target as given (never the temporary
    file) and which says what is wrong.

    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> write_files_atomically([(folder / "a.txt", b"a"), (folder / "b.txt", b"b")])
    >>> sorted(path.name for path in folder.iterdir())
    ['a.txt', 'b.txt']
    >>> try:
    ...     write_files_atomically([(folder / "c.txt", b"c"), (folder / "no" / "d.txt", b"d")])
    ... except OutputError as error:
    ...     print(Path(error.filename).relative_to(folder), "-", error.reason)
    no/d.txt - No such file or directory
    >>> write_files_atomically([(folder / "a.txt", b"1"), (folder / "a.txt", b"2")])
    Traceback (most recent call last):
        ...
    del_core.errors.OutputError: .../a.txt: cannot write the file: it is named twice
    >>> sorted(path.name for path in folder.iterdir()), (folder / "a.txt").read_text()
    (['a.txt', 'b.txt'], 'a')
    """
    targets = [_checked_target(path) for path, _ in files]
    _refuse_repeats(targets)
    try:
        for target, (_, data) in zip(targets, files, strict=True):
            _write_temporary(target, data)
        for target in targets[:-1]:  # the last one replaced needs no way back
            _keep_backup(target)
        _replace_all(targets)
    finally:
        for target in targets:
            for leftover in (target.temporary, target.backup):
                if leftover is not None:
                    leftover.unlink(missing_ok=True)


def _checked_target(path: str | os.PathLike[str]) -> _Target:
    """The target of ``path``: links followed; a regular file or nothing; replaceable."""
    shown = os.fspath(path)
    real = Path(os.path.realpath(path))
    try:
        status: os.stat_result | None = real.stat()
    except FileNotFoundError:
        status = None
    except OSError as error:
        raise OutputError(shown, error.strerror or str(error)) from None
    target = _Target(shown, real, status)
    if status is not None and not stat.S_ISREG(status.st_mode):
        kind = _KINDS.get(stat.S_IFMT(status.st_mode), "not a regular file")
        raise target.error(f"it is {kind}, not a regular file")
    _check_replaceable(target)
    return target


def _check_replaceable(target: _Target) -> None:
    """Refuse what the final rename would fail on: a file of another user in a folder with
    the sticky bit (``/tmp``), which only that user, the folder's owner or root may replace."""
    if target.status is None or os.geteuid() == 0:
        return
    try:
        folder = target.real.parent.stat()
    except OSError:
        return  # writing the temporary file there names the problem
    user = os.geteuid()
    if folder.st_mode & stat.S_ISVTX and user not in (folder.st_uid, target.status.st_uid):
        raise target.error("it belongs to another user, in a folder with the sticky bit "
                           "(only its owner may replace it)")


def _refuse_repeats(targets: Sequence[_Target]) -> None:
    """Refuse two targets that name the same file (the same path, a link to it, a hard link)."""
    seen: dict[object, _Target] = {}
    for target in targets:
        keys: list[object] = [target.real]
        if target.status is not None:
            keys.append((target.status.st_dev, target.status.st_ino))
        for key in keys:
            if key in seen:
                first = seen[key]
                raise target.error("it is named twice" if first.shown == target.shown
                                   else f"it is the same file as {first.shown}")
        for key in keys:
            seen[key] = target


def _write_temporary(target: _Target, data: bytes) -> None:
    """Write ``data`` to a new file with a short random name beside the target (with the
    target's permissions when it exists)."""
    mode = 0o666 if target.status is None else stat.S_IMODE(target.status.st_mode)
    for _ in range(_NAME_ATTEMPTS):
        temporary = target.real.with_name(f".del-{secrets.token_hex(4)}.tmp")
        try:
            descriptor = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, mode)
            break
        except FileExistsError:
            continue
        except OSError as error:
            raise target.error(error.strerror or str(error)) from None
    else:
        raise target.error("no free name for a temporary file in its folder")
    target.temporary = temporary
    try:
        with open(descriptor, "wb") as stream:
            if target.status is not None:
                os.fchmod(stream.fileno(), mode)  # exactly the old permissions, umask aside
            stream.write(data)
    except OSError as error:
        raise target.error(error.strerror or str(error)) from None


def _keep_backup(target: _Target) -> None:
    """Keep the target's present content beside it (a hard link, else a copy), so that it can
    be put back if a later target cannot be replaced."""
    if target.status is None:
        return
    backup = target.real.with_name(f".del-{secrets.token_hex(4)}.old")
    try:
        try:
            os.link(target.real, backup)
        except OSError:
            shutil.copy2(target.real, backup)
    except OSError as error:
        raise target.error(f"cannot keep its present content while the others are written "
                           f"({error.strerror or error})") from None
    target.backup = backup


def _replace_all(targets: Sequence[_Target]) -> None:
    """Rename every temporary file onto its target; on a failure, undo the renames done."""
    done: list[_Target] = []
    for target in targets:
        assert target.temporary is not None
        try:
            os.replace(target.temporary, target.real)
        except OSError as error:
            unrestored = _undo(done)
            note = f"; not restored: {', '.join(unrestored)}" if unrestored else ""
            raise target.error(f"{error.strerror or error}{note}") from None
        target.temporary = None
        done.append(target)


def _undo(replaced: Sequence[_Target]) -> list[str]:
    """Put back what the replaced targets held; the targets that could not be restored, each
    with where its old content still is."""
    unrestored = []
    for target in reversed(replaced):
        try:
            if target.backup is None:
                target.real.unlink()
            else:
                os.replace(target.backup, target.real)
                target.backup = None
        except OSError:
            kept = f" (its old content is in {target.backup})" if target.backup else ""
            unrestored.append(target.shown + kept)
            target.backup = None  # keep the old content where the message says it is
    return unrestored
