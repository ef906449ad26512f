"""Boolean functions (BDDs) as structure files write them: a formula when it is short, else a
reference ``{"bdd": k}`` into the file's node table, so a law of any size is written in space
linear in its BDD and read back as the same function.

The node table is a list of ``[variable, low, high]`` rows: the function "if variable then high
else low", where ``low`` and ``high`` are ``true``, ``false`` or the index of an earlier row.
Variables are named as in the file: vocabulary atoms, hidden labels, and ``x'`` for the primed
twin of x in relations.

>>> from del_core.symbolic.manager import declare, manager
>>> declare(["p", "q"])
>>> writer = FunctionWriter({"p": "p", "q": "q"})
>>> law = manager().add_expr("p | ~q")
>>> writer.entry(law)
'p | !q'
>>> read_function(writer.entry(law), writer.nodes, {"p": "p", "q": "q"}) == law
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from del_core.errors import ModelError
from del_core.symbolic.manager import manager

if TYPE_CHECKING:
    from dd.cudd import Function

__all__ = ["TEXT_LIMIT", "FunctionWriter", "read_function", "read_nodes"]

TEXT_LIMIT = 400
"""The longest formula a function is written as; a longer one goes into the node table."""


def _cofactors(function: Function) -> tuple[Function, Function]:
    """(low, high) of a non-constant function, through CUDD's complemented edges."""
    regular = ~function if function.negated else function
    low, high = regular.low, regular.high
    return (~low, ~high) if function.negated else (low, high)


class FunctionWriter:
    """Writes functions of one file: each as text or a node reference, with one node table
    (``nodes``) that every function of the file shares."""

    def __init__(self, names: Mapping[str, str]) -> None:
        self._names = dict(names)
        self.nodes: list[list[Any]] = []
        self._rows: dict[Function, int] = {}
        self._texts: dict[Function, tuple[str, str] | None] = {}

    def entry(self, function: Function) -> str | dict[str, int]:
        """The function as a formula when one of at most ``TEXT_LIMIT`` characters says it
        over names the parser reads back, else ``{"bdd": row}``."""
        text = self._text(function)
        if text is not None:
            return text
        return {"bdd": self._row(function)}

    def _name(self, function: Function) -> str:
        return self._names[function.var]

    def _text(self, function: Function) -> str | None:
        """The formula of a function (None when too long or a name is not plain), by an
        explicit post-order walk over its distinct sub-functions."""
        from del_core.syntax.formula import is_name

        bdd = manager()
        stack = [function]
        while stack:
            node = stack[-1]
            if node in self._texts:
                stack.pop()
                continue
            if node == bdd.true or node == bdd.false:
                self._texts[node] = ("true" if node == bdd.true else "false", "atom")
                stack.pop()
                continue
            low, high = _cofactors(node)
            missing = [child for child in (low, high) if child not in self._texts]
            if missing:
                stack.extend(missing)
                continue
            stack.pop()
            name = self._name(node)
            parts = (self._texts[low], self._texts[high])
            plain = name[:-1] if name.endswith("'") else name  # a twin x' of a plain name
            if None in parts or not is_name(plain) or "'" in plain:
                self._texts[node] = None
                continue
            text = _ite_text(name, high=parts[1], low=parts[0])  # type: ignore[arg-type]
            self._texts[node] = text if len(text[0]) <= TEXT_LIMIT else None
        found = self._texts[function]
        return None if found is None else found[0]

    def _row(self, function: Function) -> int:
        """The row of a function in the node table, its children's rows written first."""
        bdd = manager()
        stack = [function]
        while stack:
            node = stack[-1]
            if node in self._rows:
                stack.pop()
                continue
            low, high = _cofactors(node)
            missing = [child for child in (low, high)
                       if child != bdd.true and child != bdd.false and child not in self._rows]
            if missing:
                stack.extend(missing)
                continue
            stack.pop()
            self._rows[node] = len(self.nodes)
            self.nodes.append([self._name(node), self._reference(low), self._reference(high)])
        return self._rows[function]

    def _reference(self, function: Function) -> bool | int:
        bdd = manager()
        if function == bdd.true:
            return True
        if function == bdd.false:
            return False
        return self._rows[function]


def _operand(text: tuple[str, str], operator: str) -> str:
    """A sub-formula as an operand of ``operator``: bare when it is an atom, a negated atom
    or a chain of the same operator, else in parentheses."""
    body, kind = text
    return body if kind in ("atom", operator) else f"({body})"


def _ite_text(name: str, *, high: tuple[str, str], low: tuple[str, str]) -> tuple[str, str]:
    """"if name then high else low" as (formula, kind), simplified where a branch is
    constant; kind is ``atom``, ``&``, ``|`` or ``mixed`` (what decides parentheses)."""
    constants = {"true", "false"}
    if (high[0], low[0]) == ("true", "false"):
        return name, "atom"
    if (high[0], low[0]) == ("false", "true"):
        return f"!{name}", "atom"
    if high[0] == "true":
        return f"{name} | {_operand(low, '|')}", "|"
    if high[0] == "false":
        return f"!{name} & {_operand(low, '&')}", "&"
    if low[0] == "true":
        return f"!{name} | {_operand(high, '|')}", "|"
    if low[0] == "false":
        return f"{name} & {_operand(high, '&')}", "&"
    assert high[0] not in constants and low[0] not in constants
    return (f"{name} & {_operand(high, '&')} | !{name} & {_operand(low, '&')}", "mixed")


def read_nodes(rows: object, variables: Mapping[str, str], where: str = "bdd"
               ) -> list[Function]:
    """The functions of a node table; ``variables`` maps each name the file may use to the
    manager's variable. A ``ModelError`` names the row and what is wrong."""
    bdd = manager()
    if not isinstance(rows, list):
        raise ModelError(f"{where}: expected an array of [variable, low, high] rows")
    functions: list[Function] = []
    for index, row in enumerate(rows):
        place = f"{where}[{index}]"
        if not (isinstance(row, list) and len(row) == 3 and isinstance(row[0], str)):
            raise ModelError(f"{place}: expected [variable, low, high]")
        if row[0] not in variables:
            raise ModelError(f"{place}: {row[0]!r} is not a variable of the structure")
        low, high = (_child(row[k], functions, f"{place}[{k}]") for k in (1, 2))
        functions.append(bdd.ite(bdd.var(variables[row[0]]), high, low))
    return functions


def _child(value: object, functions: Sequence[Function], place: str) -> Function:
    bdd = manager()
    if value is True:
        return bdd.true
    if value is False:
        return bdd.false
    if isinstance(value, int) and not isinstance(value, bool) and 0 <= value < len(functions):
        return functions[value]
    raise ModelError(f"{place}: expected true, false or the index of an earlier row "
                     f"(0 to {len(functions) - 1}), got {value!r}")


def read_function(entry: object, nodes: Sequence[Function], variables: Mapping[str, str],
                  where: str = "function") -> Function:
    """A function written by :class:`FunctionWriter`: a Boolean formula over the file's
    names (``x'`` for a twin where ``variables`` has one), or ``{"bdd": row}`` (``nodes``
    from :func:`read_nodes`). A ``ModelError`` begins with ``where``."""
    if isinstance(entry, dict):
        row = entry.get("bdd")
        if set(entry) != {"bdd"} or not isinstance(row, int) or isinstance(row, bool):
            raise ModelError(f'{where}: expected a formula or {{"bdd": row}}')
        if not 0 <= row < len(nodes):
            raise ModelError(f"{where}: no row {row} in bdd (it has {len(nodes)})")
        return nodes[row]
    if not isinstance(entry, str):
        raise ModelError(f'{where}: expected a formula or {{"bdd": row}}, got {entry!r}')
    from del_core.errors import DelError
    from del_core.symbolic.boolean import boolean_function
    from del_core.syntax.analysis import atom_keys
    from del_core.syntax.primed import parse_primed

    plain = {name.replace("'", "__primed"): variable for name, variable in variables.items()}
    try:
        formula = parse_primed(entry)
    except DelError as error:
        raise ModelError(f"{where}: {entry!r} does not parse: {error}") from None
    for key in sorted(atom_keys(formula)):
        if key not in plain:
            shown = key.replace("__primed", "'")
            raise ModelError(f"{where}: atom {shown!r} is not a variable of the structure")
    try:
        return boolean_function(formula, frozenset(plain), plain)
    except ModelError as error:
        raise ModelError(f"{where}: {error}") from None
