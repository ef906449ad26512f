r"""Print formulas as LaTeX math for papers and notebooks (``Formula._repr_latex_`` uses it).

The layout and the parentheses are those of the ASCII printer; only the spelling differs:
``\neg``, ``\land``, ``\lor``, ``\rightarrow``, ``\leftrightarrow``, ``K_{a}``, ``C_{\{a,b\}}``,
``[!\varphi]\psi``, ``\langle !\varphi \rangle \psi``, ``\top``, ``\bot`` and ``\sphericalangle``
(from amssymb) for the observability atom. Names longer than one character are set in
``\mathit`` with underscores escaped.

>>> from del_core.syntax.parser import parse
>>> to_latex(parse("K_a (p & !q) -> C_{a,b} [!p]q"))
'K_{a} (p \\land \\neg q) \\rightarrow C_{\\{a,b\\}} [!p]q'
"""

from __future__ import annotations

from del_core.syntax.formula import Formula
from del_core.syntax.printer import Symbol, render

__all__ = ["latex_name", "to_latex"]

_LATEX = {
    "top": r"\top",
    "bottom": r"\bot",
    "open_arguments": "(",
    "argument_separator": ", ",
    "close_arguments": ")",
    "observes": r" \sphericalangle ",
    "not": r"\neg ",
    "and": r" \land ",
    "or": r" \lor ",
    "implies": r" \rightarrow ",
    "iff": r" \leftrightarrow ",
    "announcement_open": "[!",
    "announcement_close": "]",
    "announcement_dual_open": r"\langle !",
    "announcement_dual_close": r"\rangle ",
    "event_open": "[",
    "event_close": "]",
    "event_dual_open": r"\langle ",
    "event_dual_close": r"\rangle ",
    "event_separator": ":",
    "open_parenthesis": "(",
    "close_parenthesis": ")",
}

_ONE_LETTER_OPERATORS = frozenset({"K", "B", "E", "C", "D"})


def latex_name(name: str) -> str:
    r"""A name as LaTeX math: one character as it is, longer ones in ``\mathit``.

    >>> latex_name("p"), latex_name("muddy_a"), latex_name("12")
    ('p', '\\mathit{muddy\\_a}', '12')
    """
    if len(name) == 1 or name.isdigit():
        return name
    return r"\mathit{" + name.replace("_", r"\_") + "}"


def _operator(prefix: str) -> str:
    return prefix if prefix in _ONE_LETTER_OPERATORS else r"\mathit{" + prefix + "}"


def _spell_latex(symbol: Symbol) -> str:
    kind, value = symbol
    if kind == "name":
        return latex_name(str(value))
    if kind == "agent_modality":
        prefix, agent = value
        return f"{_operator(prefix)}_{{{latex_name(agent)}}} "
    if kind == "group_modality":
        prefix, group = value
        members = ",".join(latex_name(member) for member in group)
        return f"{_operator(prefix)}_{{\\{{{members}\\}}}} "
    return _LATEX[kind]


def to_latex(formula: Formula) -> str:
    r"""The formula as LaTeX math (without the surrounding ``$``), fewest parentheses.

    >>> from del_core.syntax.parser import parse
    >>> print(to_latex(parse("<!Kw_a p>CB_{b} A1 @ A2")))
    \langle !\mathit{Kw}_{a} p\rangle \mathit{CB}_{\{b\}} \mathit{A1} \sphericalangle \mathit{A2}
    """
    return render(formula, _spell_latex)
