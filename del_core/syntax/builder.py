"""The Lark transformer that builds formula nodes while the LALR parser of
:mod:`del_core.syntax.parser` parses (one method per named grammar alternative), and the
checks of the names it meets. Only this module and the parser's error reports import Lark, and
the parser imports this module on its first formula: a program that never parses formula text
loads no Lark.
"""

from __future__ import annotations

from lark import Token, Transformer

from del_core.syntax.formula import (
    KEYWORDS,
    And,
    Announcement,
    AnnouncementDual,
    Atom,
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
    Observes,
    Or,
    Predicate,
    Top,
)
from del_core.syntax.names import AGENT_PREFIXES, MODAL_PREFIX

__all__ = ["FormulaBuilder", "InvalidName"]

_AGENT_MODALITIES = dict(zip(AGENT_PREFIXES, (Knows, Believes, KnowsWhether), strict=True))
_GROUP_MODALITIES = {
    "E": EverybodyKnows,
    "C": CommonKnowledge,
    "D": DistributedKnowledge,
    "CB": CommonBelief,
}


class InvalidName(Exception):
    """Raised while building nodes: a name at ``offset`` is a keyword or has a modal prefix."""

    def __init__(self, reason: str, offset: int) -> None:
        super().__init__(reason)
        self.reason = reason
        self.offset = offset


def _checked_name(text: str, offset: int, kind: str) -> str:
    """``text`` as a name of the given kind, or :class:`InvalidName` saying why it is not one."""
    if text in KEYWORDS:
        raise InvalidName(f"'{text}' is a keyword and cannot be {kind}", offset)
    prefix = MODAL_PREFIX.match(text)
    if prefix:
        raise InvalidName(
            f"'{text}' cannot be {kind}: names may not begin with the modal prefix "
            f"'{prefix.group()}'",
            offset,
        )
    return text


def _name(token: Token, kind: str) -> str:
    return _checked_name(str(token), token.start_pos, kind)


def _modal_agent(token: Token) -> tuple[str, str]:
    """Split a modal token such as ``Kw_robot_2`` into its prefix and its checked agent."""
    prefix, agent = str(token).split("_", 1)
    return prefix, _checked_name(agent, token.start_pos + len(prefix) + 1, "an agent name")


class FormulaBuilder(Transformer):
    """Builds formula nodes during the LALR parse (one method per named grammar alternative)."""

    def equivalence(self, children: list[Formula]) -> Formula:
        return Iff(children[0], children[1])

    def implication(self, children: list[Formula]) -> Formula:
        return Implies(children[0], children[1])

    def disjunction(self, children: list[Formula]) -> Formula:
        return Or(tuple(children))

    def conjunction(self, children: list[Formula]) -> Formula:
        return And(tuple(children))

    def negation(self, children: list[Formula]) -> Formula:
        return Not(children[0])

    def agent_modality(self, children: list) -> Formula:
        token, operand = children
        prefix, agent = _modal_agent(token)
        return _AGENT_MODALITIES[prefix](agent, operand)

    def group_modality(self, children: list) -> Formula:
        token, *members, operand = children
        if members:
            prefix = str(token)[:-2]
            group = tuple(_name(member, "an agent name") for member in members)
        else:
            prefix, agent = _modal_agent(token)
            group = (agent,)
        return _GROUP_MODALITIES[prefix](group, operand)

    def announcement(self, children: list[Formula]) -> Formula:
        return Announcement(children[0], children[1])

    def announcement_dual(self, children: list[Formula]) -> Formula:
        return AnnouncementDual(children[0], children[1])

    def event_update(self, children: list) -> Formula:
        return EventUpdate(*_event_fields(children))

    def event_update_dual(self, children: list) -> Formula:
        return EventUpdateDual(*_event_fields(children))

    def top(self, children: list) -> Formula:
        return Top()

    def bottom(self, children: list) -> Formula:
        return Bottom()

    def atom(self, children: list[Token]) -> Formula:
        return Atom(_name(children[0], "an atom name"))

    def predicate(self, children: list[Token]) -> Formula:
        name, *arguments = children
        return Predicate(
            _name(name, "a predicate name"),
            tuple(
                str(argument) if argument.type == "INTEGER" else _name(argument, "an argument")
                for argument in arguments
            ),
        )

    def observes(self, children: list[Token]) -> Formula:
        return Observes(_name(children[0], "a name"), _name(children[1], "a name"))


def _event_fields(children: list) -> tuple[str, str | None, Formula]:
    *names, operand = children
    model = _name(names[0], "an event model name")
    event = _name(names[1], "an event name") if len(names) == 2 else None
    return model, event, operand
