"""Links from the pages to files of the repository outside ``docs/`` (the grammar, an example
script): the site carries a copy of each such file under ``repository/``, and the links are
pointed at the copies, so they work on the site as they do in the repository.

>>> relinked("[grammar](../grammar/del.lark), [cli](cli.md)", "formulas.md")
'[grammar](repository/grammar/del.lark), [cli](cli.md)'
>>> relinked("[up](../../grammar/del.lark)", "api/del_core.md")
'[up](../repository/grammar/del.lark)'
"""

from __future__ import annotations

import posixpath
import re
from collections.abc import Iterable
from pathlib import Path

__all__ = ["FOLDER", "linked_files", "relinked"]

FOLDER = "repository"
"""Where the site keeps its copies of repository files."""

_LINK = re.compile(r"\]\(([^)\s#]+)(#[^)\s]*)?\)")


def _outside(target: str, page: str) -> str | None:
    """The repository path a link from ``page`` (a path under docs/) leads to, when it leaves
    docs/; else None."""
    if "://" in target or target.startswith(("/", "mailto:")):
        return None
    resolved = posixpath.normpath(posixpath.join(posixpath.dirname(page), target))
    return resolved[3:] if resolved.startswith("../") and not resolved.startswith("../../") \
        else None


def linked_files(docs: Path, pages: Iterable[Path]) -> set[str]:
    """The repository paths (posix, relative to its root) that ``pages`` link to outside
    ``docs``, and that exist."""
    root = docs.parent
    found = set()
    for page in pages:
        page_uri = page.relative_to(docs).as_posix()
        for target, _ in _LINK.findall(page.read_text(encoding="utf-8")):
            path = _outside(target, page_uri)
            if path is not None and (root / path).is_file():
                found.add(path)
    return found


def relinked(markdown: str, page: str) -> str:
    """``markdown`` of the page at ``page`` with its links out of docs/ pointed at the site's
    copies."""
    def replace(match: re.Match[str]) -> str:
        target, anchor = match.group(1), match.group(2) or ""
        path = _outside(target, page)
        if path is None:
            return match.group(0)
        copy = posixpath.relpath(f"{FOLDER}/{path}", posixpath.dirname(page) or ".")
        return f"]({copy}{anchor})"

    return _LINK.sub(replace, markdown)
