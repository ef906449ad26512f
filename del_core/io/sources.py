"""Where model files come from: a path, an open file (text or binary) or ``-`` for standard
input, read as text and decoded as JSON (repeated keys marked, large integers kept exact).

Every input is read with a size limit (``MAX_INPUT_SIZE`` unless the caller gives another), so
a link to ``/dev/zero`` or an endless pipe stops at the limit instead of filling memory;
devices and folders are refused before they are opened, and a named pipe is opened without
waiting for a writer, so one that nothing writes to is an error at once instead of a hang."""

from __future__ import annotations

import gc
import json
import os
import stat
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import IO, AnyStr

from del_core.budget import MAX_INPUT_SIZE
from del_core.errors import InputTooLargeError, ModelError
from del_core.io.validation import _object_from_pairs
from del_core.messages import size_text

__all__ = ["MAX_INPUT_SIZE", "Source", "read_text"]

#: Where a model is read from: a path, an open file (text or binary), or ``"-"`` for stdin.
Source = str | os.PathLike | IO[str] | IO[bytes]


# -- reading sources -------------------------------------------------------------------------------

_CHUNK = 2**20

#: What a model cannot be read from (a folder fails as it is read: "Is a directory").
_KINDS = {stat.S_IFCHR: "a character device", stat.S_IFBLK: "a block device",
          stat.S_IFSOCK: "a socket"}


def _source_name(source: Source, name: str | None) -> str:
    if name is not None:
        return name
    if isinstance(source, str) and source == "-":
        return "<stdin>"
    if isinstance(source, (str, os.PathLike)):
        return os.fspath(source)
    stream_name = getattr(source, "name", None)
    return stream_name if isinstance(stream_name, str) else "<stream>"


def _too_large(display: str, limit: int, size: int | None = None) -> InputTooLargeError:
    what = f"{size_text(size)}, more" if size is not None else "more"
    return InputTooLargeError(f"{display}: cannot read the file: {what} than the input size "
                              f"limit of {size_text(limit)}", limit)


def _read_limited(read: Callable[[int], AnyStr], display: str, limit: int) -> AnyStr | bytes:
    """Everything ``read`` gives until the end of the input, in chunks; an error as soon as it
    gives more than ``limit`` bytes (or characters), so an endless input stops there."""
    chunks: list[AnyStr] = []
    total = 0
    while True:
        chunk = read(min(_CHUNK, limit + 1 - total))
        if not chunk:
            break
        chunks.append(chunk)
        total += len(chunk)
        if total > limit:
            raise _too_large(display, limit)
    if not chunks:
        return b""
    return chunks[0][:0].join(chunks)


def _unreadable_kind(mode: int) -> str | None:
    """What a file of this mode is when it is not something to read a model from (a device,
    a socket), else None."""
    return _KINDS.get(stat.S_IFMT(mode))


def _read_path(path: str | os.PathLike, display: str, limit: int) -> bytes:
    """The bytes of a regular file or a pipe; devices and sockets are refused before they are
    opened, and a pipe is opened without waiting for a writer: a named pipe that nothing
    writes to is an error at once, not a hang."""
    try:
        kind = _unreadable_kind(os.stat(path).st_mode)
        if kind is not None:
            raise ModelError(f"{display}: cannot read the file: it is {kind}, not a file or a "
                             "pipe")
        descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as error:
        raise ModelError(f"{display}: cannot read the file: {error.strerror or error}"
                         ) from None
    with open(descriptor, "rb", buffering=0) as stream:
        status = os.fstat(descriptor)
        kind = _unreadable_kind(status.st_mode)
        if kind is not None:  # replaced between the two looks
            raise ModelError(f"{display}: cannot read the file: it is {kind}, not a file or "
                             "a pipe")
        if stat.S_ISREG(status.st_mode) and status.st_size > limit:
            raise _too_large(display, limit, status.st_size)
        pipe = stat.S_ISFIFO(status.st_mode)
        if pipe:
            os.set_blocking(descriptor, True)  # wait for a writer's data; none: end at once
        try:
            raw = _read_limited(stream.read, display, limit)
        except OSError as error:
            raise ModelError(f"{display}: cannot read the file: {error.strerror or error}"
                             ) from None
    if pipe and not raw:
        raise ModelError(f"{display}: cannot read the file: it is a pipe and nothing writes "
                         "to it")
    return raw


def _read_standard_input(display: str, limit: int) -> str | bytes:
    """Standard input, up to ``limit`` bytes; a device other than a terminal (``< /dev/zero``)
    is refused."""
    stream = sys.stdin
    if stream is None:  # the process was started with standard input closed
        raise ModelError(f"{display}: cannot read the file: standard input is closed")
    try:
        status = os.fstat(stream.fileno())
    except (AttributeError, OSError, ValueError):
        status = None  # a stream without a descriptor (replaced by a test, an embedding)
    if status is not None:
        kind = _unreadable_kind(status.st_mode)
        if kind is not None and not stream.isatty():
            raise ModelError(f"{display}: cannot read the file: standard input is {kind}, not "
                             "a file, a pipe or a terminal")
        if stat.S_ISREG(status.st_mode) and status.st_size > limit:
            raise _too_large(display, limit, status.st_size)
    binary = getattr(stream, "buffer", None)
    return _read_limited((binary or stream).read, display, limit)


def _read_text(source: Source, display: str, limit: int = MAX_INPUT_SIZE) -> str:
    """The text of the source, decoded as UTF-8 (a leading byte-order mark is allowed), read
    with a size limit of ``limit`` bytes."""
    try:
        if isinstance(source, str) and source == "-":
            raw = _read_standard_input(display, limit)
        elif isinstance(source, (str, os.PathLike)):
            raw = _read_path(source, display, limit)
        else:
            raw = _read_limited(source.read, display, limit)
    except OSError as error:
        raise ModelError(f"{display}: cannot read the file: {error.strerror or error}"
                         ) from None
    except UnicodeDecodeError as error:  # a text stream with a strict decoder
        raise ModelError(f"{display}: not UTF-8 text ({error.reason})") from None
    if isinstance(raw, str):
        return raw
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        column = error.start - (raw.rfind(b"\n", 0, error.start) + 1) + 1
        raise ModelError(f"{display}: line {line}, column {column}: not UTF-8 text (byte "
                         f"0x{raw[error.start]:02x} cannot be decoded)") from None


def read_text(source: Source, name: str | None = None, limit: int = MAX_INPUT_SIZE) -> str:
    """The UTF-8 text of ``source`` (a path, an open file or ``-``), read no further than
    ``limit`` bytes, with devices and sockets refused and a named pipe nobody writes to an
    error at once; any failure is a :class:`~del_core.errors.ModelError` naming ``name`` (the
    source's own name by default). For other programs' inputs too: the same guards as
    del-check's."""
    return _read_text(source, _source_name(source, name), limit)


@contextmanager
def _collection_paused() -> Iterator[None]:
    """Pause the cyclic garbage collector while millions of small lists and strings are made
    (decoding a 2^16-world file is several times faster without its passes)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _integer(text: str) -> int | float:
    """``parse_int`` of the decoder: the integer, or a float for one too long for Python's
    integer conversion limit (4300 digits), which would otherwise escape as a ``ValueError``.
    The format has no numbers, so either is reported as "a number" at its place."""
    try:
        return int(text)
    except ValueError:
        return float(text)


def _decode(text: str, display: str) -> object:
    try:
        with _collection_paused():
            return json.loads(text, object_pairs_hook=_object_from_pairs, parse_int=_integer)
    except json.JSONDecodeError as error:
        raise ModelError(f"{display}: line {error.lineno}, column {error.colno}: "
                         f"malformed JSON: {error.msg}") from None
    except RecursionError:
        raise ModelError(f"{display}: malformed JSON: nested too deeply") from None


def _read_json(source: Source, name: str | None, limit: int) -> tuple[str, object]:
    """How errors name the source, and its JSON decoded (within ``limit`` bytes)."""
    display = _source_name(source, name)
    return display, _decode(_read_text(source, display, limit), display)
