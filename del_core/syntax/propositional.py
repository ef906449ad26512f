"""The formula base class and the propositional nodes: constants, atoms (propositions,
predicates, observability), negation and the binary connectives. :mod:`del_core.syntax.formula`
is where every node is imported from.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, fields
from typing import ClassVar

from del_core.errors import FormulaError, FormulaTypeError
from del_core.syntax.names import check_name, is_name

__all__ = [
    "And",
    "Atom",
    "AtomicFormula",
    "Bottom",
    "Formula",
    "Iff",
    "Implies",
    "Not",
    "Observes",
    "Or",
    "Predicate",
    "Top",
    "as_formula",
]

_INTEGER = re.compile(r"[0-9]+")


def _child_hash(value: object) -> int:
    if isinstance(value, Formula):
        return value._hash
    if isinstance(value, tuple):
        return hash(tuple(_child_hash(item) for item in value))
    return hash(value)


class Formula:
    """Base of every formula node.

    Subclasses are frozen slotted dataclasses whose fields are names (``str``), groups
    (sorted ``tuple[str, ...]``), sub-formulas (``Formula``) or tuples of sub-formulas.
    ``str(f)`` prints canonical ASCII (fewest parentheses, ``parse(str(f)) == f``).
    """

    __slots__ = ("_hash",)
    _field_names: ClassVar[tuple[str, ...]] = ()
    _fields_known: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        cls._field_names = ()
        cls._fields_known = False

    def __post_init__(self) -> None:
        cls = type(self)
        if not cls._fields_known:
            cls._field_names = tuple(f.name for f in fields(cls) if f.init)
            cls._fields_known = True
        self._normalise()
        parts = tuple([_child_hash(getattr(self, name)) for name in cls._field_names])
        object.__setattr__(self, "_hash", hash((cls.__name__, parts)))

    def _normalise(self) -> None:
        """Validate and normalise fields in place (subclasses override)."""

    # -- structure --------------------------------------------------------------------------

    def children(self) -> tuple[Formula, ...]:
        """The immediate sub-formulas, left to right."""
        out: list[Formula] = []
        for name in self._field_names:
            value = getattr(self, name)
            if isinstance(value, Formula):
                out.append(value)
            elif isinstance(value, tuple) and value and isinstance(value[0], Formula):
                out.extend(value)
        return tuple(out)

    def _scalars(self) -> tuple[object, ...]:
        return tuple(
            value
            for name in self._field_names
            if not isinstance(value := getattr(self, name), Formula)
            and not (isinstance(value, tuple) and value and isinstance(value[0], Formula))
        )

    # -- value semantics without recursion --------------------------------------------------

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if not isinstance(other, Formula):
            return NotImplemented
        stack: list[tuple[Formula, Formula]] = [(self, other)]
        while stack:
            left, right = stack.pop()
            if left is right:
                continue
            if type(left) is not type(right) or left._hash != right._hash:
                return False
            if left._scalars() != right._scalars():
                return False
            left_children, right_children = left.children(), right.children()
            if len(left_children) != len(right_children):
                return False
            stack.extend(zip(left_children, right_children, strict=True))
        return True

    def __ne__(self, other: object) -> bool:
        result = self.__eq__(other)
        return result if result is NotImplemented else not result

    def __repr__(self) -> str:
        """Constructor-style text (``Knows('a', Atom('p'))``), built without recursion."""
        pieces: list[str] = []
        # Each stack item is either a node to open or a literal string to emit.
        stack: list[object] = [self]
        while stack:
            item = stack.pop()
            if isinstance(item, str):
                pieces.append(item)
                continue
            node = item
            assert isinstance(node, Formula)
            parts: list[object] = []
            for index, name in enumerate(node._field_names):
                if index:
                    parts.append(", ")
                value = getattr(node, name)
                if isinstance(value, Formula):
                    parts.append(value)
                elif isinstance(value, tuple) and value and isinstance(value[0], Formula):
                    parts.append("(")
                    for position, child in enumerate(value):
                        if position:
                            parts.append(", ")
                        parts.append(child)
                    parts.append(",)" if len(value) == 1 else ")")
                else:
                    parts.append(repr(value))
            pieces.append(type(node).__name__ + "(")
            stack.append(")")
            stack.extend(reversed(parts))
        return "".join(pieces)

    def __str__(self) -> str:
        from del_core.syntax.printer import to_text

        return to_text(self)

    def _repr_latex_(self) -> str:
        from del_core.syntax.latex import to_latex

        return f"${to_latex(self)}$"

    # -- Python operators for building formulas by hand -------------------------------------

    def __and__(self, other: Formula) -> And:
        return And((self, other))

    def __or__(self, other: Formula) -> Or:
        return Or((self, other))

    def __invert__(self) -> Not:
        return Not(self)

    def __rshift__(self, other: Formula) -> Implies:
        return Implies(self, other)

    # -- traversal helpers ------------------------------------------------------------------

    def walk(self) -> Iterator[Formula]:
        """Every node, pre-order, left to right, repeats included (iterative)."""
        stack: list[Formula] = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children()))


class AtomicFormula(Formula):
    """A formula that is an atom of the valuation; ``key`` is its valuation key."""

    __slots__ = ()

    @property
    def key(self) -> str:
        raise NotImplementedError


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Top(Formula):
    """The constant ``true`` (also ``⊤``)."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Bottom(Formula):
    """The constant ``false`` (also ``⊥``)."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Atom(AtomicFormula):
    """A proposition ``p``: true at the worlds whose valuation lists it."""

    name: str

    def _normalise(self) -> None:
        check_name("atom", self.name)

    @property
    def key(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Predicate(AtomicFormula):
    """A predicate atom H(ω) such as ``track(A1, p11_2)``: arguments are names or integers."""

    name: str
    args: tuple[str, ...]

    def _normalise(self) -> None:
        check_name("predicate", self.name)
        args = tuple(str(arg) if isinstance(arg, int) else arg for arg in self.args)
        if not args:
            raise FormulaError(f"predicate {self.name!r} needs at least one argument")
        for arg in args:
            if not (isinstance(arg, str) and (is_name(arg) or _INTEGER.fullmatch(arg))):
                raise FormulaError(f"invalid argument {arg!r} of predicate {self.name!r}")
        object.__setattr__(self, "args", args)

    @property
    def key(self) -> str:
        return f"{self.name}({','.join(self.args)})"


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Observes(AtomicFormula):
    """The observability atom i∢j (``A1 @ A2``): i is within observation range of j.

    Symmetric: the two names are stored sorted, so ``Observes("b", "a") == Observes("a", "b")``.
    """

    left: str
    right: str

    def _normalise(self) -> None:
        check_name("observer", self.left)
        check_name("observer", self.right)
        if self.right < self.left:
            left, right = self.right, self.left
            object.__setattr__(self, "left", left)
            object.__setattr__(self, "right", right)

    @property
    def key(self) -> str:
        return f"{self.left}@{self.right}"


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Not(Formula):
    """Negation ``!φ``: holds where φ does not."""

    operand: Formula


def _operand_tuple(node: Formula, operands: Iterable[Formula]) -> tuple[Formula, ...]:
    items = tuple(operands)
    if len(items) < 2:
        raise FormulaError(f"{type(node).__name__} needs at least two operands, got {len(items)}")
    for item in items:
        if not isinstance(item, Formula):
            raise FormulaTypeError(f"{type(node).__name__} operand {item!r} is not a Formula")
    return items


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class And(Formula):
    """n-ary conjunction ``φ & ψ & ...``: holds where every operand holds."""

    operands: tuple[Formula, ...]

    def _normalise(self) -> None:
        object.__setattr__(self, "operands", _operand_tuple(self, self.operands))


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Or(Formula):
    """n-ary disjunction ``φ | ψ | ...``: holds where some operand holds."""

    operands: tuple[Formula, ...]

    def _normalise(self) -> None:
        object.__setattr__(self, "operands", _operand_tuple(self, self.operands))


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Implies(Formula):
    """Implication ``φ -> ψ`` (right-associative): holds where φ fails or ψ holds."""

    left: Formula
    right: Formula


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Iff(Formula):
    """Equivalence ``φ <-> ψ`` (right-associative): holds where both agree."""

    left: Formula
    right: Formula


def as_formula(formula: Formula | str) -> Formula:
    """A formula node, parsing text with ``del_core.syntax.parser.parse`` (a node is returned
    as it is; the parser is imported on first use of text).

    >>> as_formula(Atom("p")) == as_formula("p") == Atom("p")
    True
    """
    if isinstance(formula, Formula):
        return formula
    if isinstance(formula, str):
        from del_core.syntax.parser import parse

        return parse(formula)
    raise FormulaTypeError(f"expected a Formula or its text, got {type(formula).__name__}")
