"""Hypothesis strategies for formulas and for the many ways of writing them.

Use them to property-test your own models and tools:

>>> from hypothesis import given
>>> from del_core.syntax.parser import parse
>>> @given(formulas(agents=("a", "b"), atoms=("p", "q")))
... def test_round_trip(formula):
...     assert parse(str(formula)) == formula
>>> test_round_trip()

``formulas`` draws formula nodes; ``spellings(formula)`` draws texts that parse to a given formula
(random aliases, white space, redundant parentheses, unsorted groups); ``formula_texts`` draws
such texts directly.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument

from del_core.syntax.formula import (
    And,
    Announcement,
    AnnouncementDual,
    AtomicFormula,
    Believes,
    Bottom,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
    Top,
    is_name,
)
from del_core.syntax.parser import parse_atom
from del_core.syntax.printer import Symbol, render

__all__ = ["formula_texts", "formulas", "spellings"]


def _atomic(atom: str | AtomicFormula) -> AtomicFormula:
    if isinstance(atom, AtomicFormula):
        return atom
    if isinstance(atom, str):
        return parse_atom(atom)
    raise InvalidArgument(f"atoms must be atom texts or AtomicFormula nodes, not {atom!r}")


def _names(kind: str, names: Iterable[str]) -> tuple[str, ...]:
    if isinstance(names, str):
        raise InvalidArgument(f"{kind} must be a collection of names, not the string {names!r}")
    checked = tuple(dict.fromkeys(names))
    for name in checked:
        if not isinstance(name, str) or not is_name(name):
            raise InvalidArgument(f"invalid name {name!r} in {kind}")
    return checked


def _compounds(
    below: st.SearchStrategy[Formula],
    agents: tuple[str, ...],
    dynamic: bool,
    events: tuple[tuple[str, str | None], ...],
) -> list[st.SearchStrategy[Formula]]:
    """The strategies for one construct over operands drawn from ``below``."""
    operands = st.lists(below, min_size=2, max_size=3).map(tuple)
    built: list[st.SearchStrategy[Formula]] = [
        st.builds(Not, below),
        operands.map(And),
        operands.map(Or),
        st.builds(Implies, below, below),
        st.builds(Iff, below, below),
    ]
    if agents:
        agent = st.sampled_from(agents)
        group = st.lists(agent, min_size=1, max_size=len(agents), unique=True).map(tuple)
        built += [st.builds(kind, agent, below) for kind in (Knows, Believes, KnowsWhether)]
        built += [
            st.builds(kind, group, below)
            for kind in (EverybodyKnows, CommonKnowledge, DistributedKnowledge, CommonBelief)
        ]
    if dynamic:
        built += [st.builds(Announcement, below, below), st.builds(AnnouncementDual, below, below)]
    if events:
        pair = st.sampled_from(events)
        built += [
            st.builds(lambda chosen, operand, kind=kind: kind(*chosen, operand), pair, below)
            for kind in (EventUpdate, EventUpdateDual)
        ]
    return built


def formulas(
    agents: Iterable[str] = ("a", "b"),
    atoms: Iterable[str | AtomicFormula] = ("p", "q"),
    max_depth: int = 4,
    dynamic: bool = False,
    event_models: Mapping[str, Iterable[str]] | None = None,
) -> st.SearchStrategy[Formula]:
    """Formulas over the given agents and atoms, at most ``max_depth`` deep.

    Every static construct is drawn: ``true``, ``false``, the atoms (names such as ``p`` or
    valuation keys such as ``track(A1,p11_2)`` and ``A1@A2``), negation, n-ary ``&`` and ``|``,
    ``->``, ``<->``, K, B and Kw of each agent and E, C, D and CB of each non-empty group. With
    ``dynamic=True`` also public announcements ``[!φ]ψ`` and ``<!φ>ψ``; with ``event_models``
    (a mapping from event model name to its event names) also ``[E:e]ψ``, ``[E]ψ``, ``<E:e>ψ`` and
    ``<E>ψ``. ``max_depth`` bounds :func:`del_core.syntax.analysis.depth`.
    """
    agent_names = _names("agents", agents)
    if isinstance(atoms, str):
        raise InvalidArgument(f"atoms must be a collection, not the string {atoms!r}")
    atom_nodes = tuple(dict.fromkeys(_atomic(atom) for atom in atoms))
    if not isinstance(max_depth, int) or max_depth < 0:
        raise InvalidArgument(f"max_depth must be a non-negative integer, not {max_depth!r}")
    events: list[tuple[str, str | None]] = []
    for model, model_events in (event_models or {}).items():
        _names("event_models", (model,))
        events.append((model, None))
        events.extend((model, event) for event in _names(f"the events of {model!r}", model_events))
    leaves = st.sampled_from((*atom_nodes, Top(), Bottom()))
    level: st.SearchStrategy[Formula] = leaves
    for _ in range(max_depth):
        level = st.one_of(leaves, *_compounds(level, agent_names, dynamic, tuple(events)))
    return level


_ALIASES = {
    "top": ("true", "⊤"),
    "bottom": ("false", "⊥"),
    "observes": ("@", "∢"),
    "not": ("!", "~", "¬", "not"),
    "and": ("&", "∧", "&&", "and"),
    "or": ("|", "∨", "||", "or"),
    "implies": ("->", "→", "=>", "⇒"),
    "iff": ("<->", "↔", "<=>", "⇔"),
    "open_arguments": ("(",),
    "argument_separator": (",",),
    "close_arguments": (")",),
    "announcement_open": ("[!",),
    "announcement_close": ("]",),
    "announcement_dual_open": ("<!",),
    "announcement_dual_close": (">",),
    "event_open": ("[",),
    "event_close": ("]",),
    "event_dual_open": ("<",),
    "event_dual_close": (">",),
    "event_separator": (":",),
    "open_parenthesis": ("(",),
    "close_parenthesis": (")",),
}
_OPTIONAL_SPACE = st.sampled_from(("", "", " ", "  ", "\t", "\n"))
_REQUIRED_SPACE = st.sampled_from((" ", "  ", "\t", "\n", " \n "))


@st.composite
def spellings(draw: st.DrawFn, formula: Formula) -> str:
    """Texts that parse to ``formula``: every alias, free white space, redundant parentheses,
    groups unsorted and with repeats, single-agent groups written ``E_a``."""

    def space(required: bool = False) -> str:
        return draw(_REQUIRED_SPACE if required else _OPTIONAL_SPACE)

    def spell(symbol: Symbol) -> str:
        kind, value = symbol
        if kind == "name":
            return str(value)
        if kind == "agent_modality":
            prefix, agent = value
            return f"{prefix}_{agent}{space(required=True)}"
        if kind == "group_modality":
            prefix, group = value
            if len(group) == 1 and draw(st.booleans()):
                return f"{prefix}_{group[0]}{space(required=True)}"
            members = draw(st.permutations(group))
            members += draw(st.lists(st.sampled_from(group), max_size=2))
            inner = ",".join(f"{space()}{member}{space()}" for member in members)
            return f"{prefix}_{{{inner}}}{space()}"
        written = draw(st.sampled_from(_ALIASES[kind]))
        if kind.endswith("_open") and written[0] in "[<" and len(written) == 2:
            written = written[0] + space() + written[1]  # "[ !" and "< !" are fine
        word = written[-1].isalpha()
        return f"{space(required=word)}{written}{space(required=word)}"

    def extra_parentheses(node: Formula) -> bool:
        return draw(st.integers(min_value=0, max_value=5)) == 0

    return space() + render(formula, spell, extra_parentheses) + space()


def formula_texts(**options: object) -> st.SearchStrategy[str]:
    """Texts of formulas drawn by :func:`formulas` (same options), spelled by :func:`spellings`."""
    return formulas(**options).flatmap(spellings)
