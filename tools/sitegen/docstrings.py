r"""A Griffe extension that reads this project's docstrings as the site's Markdown should:
doctest sessions become ``pycon`` code blocks (Markdown would take ``>>>`` for quotes), Sphinx
roles such as ``:class:`~a.B``` become code spans, and a reST ``::`` before a literal block
becomes ``:``.

>>> markdown_docstring("Read a formula::\n\n    K_a p\n\n>>> 1 + 1\n2").splitlines()
['Read a formula:', '', '    K_a p', '', '```pycon', '>>> 1 + 1', '2', '```']
>>> markdown_docstring("See :class:`~epiplan.errors.EpiplanError` and :mod:`del_core.io`.")
'See `EpiplanError` and `del_core.io`.'
"""

from __future__ import annotations

import re
from typing import Any

import griffe

__all__ = ["MarkdownDocstrings", "markdown_docstring"]

_ROLE = re.compile(r":(?:py:)?(?:class|func|meth|mod|attr|data|exc|obj|const):`(~?)([^`]+)`")


def _role(match: re.Match[str]) -> str:
    short, target = match.groups()
    return f"`{target.rsplit('.', 1)[-1] if short else target}`"


def markdown_docstring(text: str) -> str:
    """``text`` with its doctest sessions fenced, its roles as code spans and its ``::`` as
    ``:``."""
    lines: list[str] = []
    in_session = in_fence = False
    for line in text.splitlines():
        if line.startswith("```"):
            in_fence = not in_fence
        if not in_fence and not in_session and line.startswith(">>>"):
            lines.append("```pycon")
            in_session = True
        elif in_session and not line.strip():
            lines.append("```")
            in_session = False
        if not in_session and not in_fence:
            line = _ROLE.sub(_role, line)
            if line.endswith("::") and not line.lstrip().startswith(">>>"):
                line = line[:-1]
        lines.append(line)
    if in_session:
        lines.append("```")
    return "\n".join(lines)


class MarkdownDocstrings(griffe.Extension):
    """Rewrites each docstring with :func:`markdown_docstring` as Griffe loads it."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        if obj.docstring is not None:
            obj.docstring.value = markdown_docstring(obj.docstring.value)
