"""Where model files come from: a path, an open file (text or binary) or ``-`` for standard
input, read as text and decoded as JSON (repeated keys marked, large integers kept exact)."""

from __future__ import annotations

import gc
import json
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

from del_core.errors import ModelError
from del_core.io.validation import _object_from_pairs

__all__ = ["Source"]

#: Where a model is read from: a path, an open file (text or binary), or ``"-"`` for stdin.
Source = str | os.PathLike | IO[str] | IO[bytes]


# -- reading sources -------------------------------------------------------------------------------


def _source_name(source: Source, name: str | None) -> str:
    if name is not None:
        return name
    if isinstance(source, str) and source == "-":
        return "<stdin>"
    if isinstance(source, (str, os.PathLike)):
        return os.fspath(source)
    stream_name = getattr(source, "name", None)
    return stream_name if isinstance(stream_name, str) else "<stream>"


def _read_text(source: Source, display: str) -> str:
    """The text of the source, decoded as UTF-8 (a leading byte-order mark is allowed)."""
    try:
        if isinstance(source, str) and source == "-":
            stream = sys.stdin
            if stream is None:  # the process was started with standard input closed
                raise ModelError(f"{display}: cannot read the file: standard input is closed")
            raw: str | bytes = stream.buffer.read() if hasattr(stream, "buffer") else stream.read()
        elif isinstance(source, (str, os.PathLike)):
            raw = Path(source).read_bytes()
        else:
            raw = source.read()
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
