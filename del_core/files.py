"""Writing files whole or not at all: the one place del_core puts bytes on disk."""

from __future__ import annotations

import errno
import os
import uuid
from collections.abc import Sequence
from pathlib import Path

__all__ = ["write_atomically", "write_files_atomically"]


def write_atomically(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder that replaces it
    only when complete, so an error never leaves a half-written file (permissions follow the
    umask, as for any new file). Raises ``OSError`` when the folder cannot be written."""
    write_files_atomically([(path, data)])


def write_files_atomically(files: Sequence[tuple[str | os.PathLike[str], bytes]]) -> None:
    """Write several files all or none: each one's data goes to a temporary file beside it
    first, and the targets are replaced only once every temporary file is complete (and no
    target is a folder), so an error leaves none of them written or changed.

    Raises ``OSError`` whose ``filename`` is the target that cannot be written (never the
    temporary file).

    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> write_files_atomically([(folder / "a.txt", b"a"), (folder / "b.txt", b"b")])
    >>> sorted(path.name for path in folder.iterdir())
    ['a.txt', 'b.txt']
    >>> try:
    ...     write_files_atomically([(folder / "c.txt", b"c"), (folder / "no" / "d.txt", b"d")])
    ... except FileNotFoundError as error:
    ...     print(Path(error.filename).relative_to(folder))
    no/d.txt
    >>> sorted(path.name for path in folder.iterdir())
    ['a.txt', 'b.txt']
    """
    pending: list[tuple[Path, Path]] = []
    try:
        for path, data in files:
            target = Path(path)
            temporary = target.with_name(f".{target.name}.{uuid.uuid4().hex}.tmp")
            try:
                descriptor = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
            except OSError as error:
                raise type(error)(error.errno, error.strerror, os.fspath(target)) from None
            pending.append((temporary, target))
            with open(descriptor, "wb") as stream:
                stream.write(data)
        for _, target in pending:
            if target.is_dir():
                raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR),
                                        os.fspath(target))
        for temporary, target in pending:
            os.replace(temporary, target)
    except BaseException:
        for temporary, _ in pending:
            temporary.unlink(missing_ok=True)
        raise
