r"""Pictures drawn when the site is built: a ``picture`` code block in a page is run, and the
value of its last line, a Kripke model, an event model or a matplotlib figure, is drawn as SVG
(models by ``del_core.render``, the project's own renderer) and shown above the code that drew
it. The block's first line is a comment: the picture's caption. Nothing drawn is committed.

A page writes::

    ```picture
    # Two worlds that agent a cannot tell apart
    from del_core import from_observations
    from_observations({"a": []}, atoms=["p"])
    ```

>>> caption, svg = draw('# One world\nfrom del_core import from_observations\n'
...                     'from_observations({"a": ["p"]}, atoms=["p"])')
>>> caption, svg.lstrip().startswith(("<?xml", "<svg"))
('One world', True)
"""

from __future__ import annotations

import ast
import base64
import html
import io
import logging
from typing import Any

__all__ = ["PictureError", "draw", "fence"]

_LOG = logging.getLogger("mkdocs.hooks.pictures")  # mkdocs shows its loggers' INFO lines


class PictureError(ValueError):
    """A picture block that cannot be drawn: no caption, no value to draw, or its code failed."""


def _caption(source: str) -> str:
    first = source.lstrip().splitlines()[0] if source.strip() else ""
    if not first.startswith("#"):
        raise PictureError("a picture block starts with a comment line: its caption")
    return first.lstrip("#").strip()


def _value(source: str, caption: str) -> Any:
    tree = ast.parse(source, filename=f"<picture {caption!r}>")
    if not tree.body or not isinstance(tree.body[-1], ast.Expr):
        raise PictureError(f"picture {caption!r}: its last line must be the value to draw")
    last = ast.Expression(tree.body.pop().value)
    namespace: dict[str, Any] = {"__name__": "__picture__"}
    # The code is the documentation's own, run like its doctests are.
    exec(compile(tree, f"<picture {caption!r}>", "exec"), namespace)
    return eval(compile(last, f"<picture {caption!r}>", "eval"), namespace)


def _svg(value: Any, caption: str) -> str:
    from del_core.models.events import EventModel
    from del_core.models.kripke import KripkeModel
    from del_core.render import picture

    if isinstance(value, KripkeModel | EventModel):
        return picture(value, "picture.svg").decode("utf-8")
    if type(value).__name__ == "Figure" and hasattr(value, "savefig"):
        import matplotlib
        import matplotlib.pyplot as plt

        buffer = io.StringIO()
        with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": caption}):
            value.savefig(buffer, format="svg", bbox_inches="tight")
        plt.close(value)
        return buffer.getvalue()
    raise PictureError(f"picture {caption!r}: cannot draw a {type(value).__name__}; the last "
                       "line must be a KripkeModel, an EventModel or a matplotlib Figure")


def draw(source: str) -> tuple[str, str]:
    """The caption and the SVG text of the picture block ``source``."""
    import matplotlib

    matplotlib.use("Agg")
    caption = _caption(source)
    _LOG.info("drawing the picture %r", caption)
    try:
        value = _value(source, caption)
    except PictureError:
        raise
    except Exception as error:
        raise PictureError(f"picture {caption!r}: {type(error).__name__}: {error}") from error
    return caption, _svg(value, caption)


def fence(src: str, language: str, class_name: str, options: dict, md: Any, **kwargs: Any) -> str:
    """The HTML of one picture block, for ``pymdownx.superfences`` (a custom fence): the
    picture, its caption, and the code that drew it, folded. A block that cannot be drawn
    fails the build."""
    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from pygments.lexers import PythonLexer
    from pymdownx.superfences import SuperFencesException

    try:
        caption, svg = draw(src)
    except PictureError as error:
        raise SuperFencesException(str(error)) from error
    data = base64.b64encode(svg.encode("utf-8")).decode("ascii")
    code = highlight(src, PythonLexer(), HtmlFormatter(cssclass="highlight"))
    return (f'<figure class="picture"><img alt="{html.escape(caption)}" '
            f'src="data:image/svg+xml;base64,{data}"><figcaption>{html.escape(caption)}'
            f'</figcaption></figure>\n<details class="example"><summary>The code that draws '
            f'it</summary>{code}</details>')
