"""Reading the user's configuration and scenario files: bounded, refusing devices and silent
pipes, and decoding JSON or TOML into plain values with every failure a one-line message.

The bytes are read by del_core's reader (``del_core.read_text``), so a link to
``/dev/zero``, a FIFO nobody writes to, or a huge file stops at once with the file named, as in
del-check. Decoding turns what would escape as a traceback (a 5,000-digit integer, 100,000
nested brackets) into the caller's error type.

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> (folder / "a.json").write_text('{"robots": 3}')
13
>>> read_table(folder / "a.json", ValueError)
{'robots': 3}
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from epiplan.errors import shortened

if sys.version_info >= (3, 11):
    import tomllib
else:  # tomllib is in the standard library from 3.11; tomli is the same parser before it
    import tomli as tomllib

__all__ = ["MAX_INPUT_BYTES", "read_table"]

MAX_INPUT_BYTES = 16 * 2**20
"""Bytes read at most from a configuration or scenario file: 16 MiB, thousands of times the
largest scenario a sweep writes (``--max-input-size`` raises it on the command line)."""


def read_table(path: str | Path, error: type[Exception], limit: int = MAX_INPUT_BYTES,
               toml: bool | None = None) -> Any:
    """The decoded contents of a TOML or JSON file (``toml``; by default TOML for a ``.toml``
    file, else JSON); ``error`` is raised with the file named for an unreadable, oversized or
    malformed one."""
    from del_core import InputTooLargeError, ModelError, read_text

    source = Path(path)
    try:
        text = read_text(source, str(source), limit)
    except InputTooLargeError as failure:
        raise error(f"{failure} (--max-input-size raises it)") from None
    except ModelError as failure:
        raise error(str(failure)) from None
    kind = "TOML" if (source.suffix == ".toml" if toml is None else toml) else "JSON"
    try:
        return tomllib.loads(text) if kind == "TOML" else json.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as failure:
        raise error(f"{source}: not valid {kind} ({shortened(str(failure), 160)})") from None
    except RecursionError:
        raise error(f"{source}: not valid {kind} (nested too deeply)") from None
    except ValueError as failure:  # an integer past Python's 4,300-digit conversion limit
        raise error(f"{source}: not valid {kind} ({shortened(str(failure), 160)})") from None
