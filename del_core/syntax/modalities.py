"""The modal nodes: epistemic modalities indexed by one agent (``K_a``, ``B_a``, ``Kw_a``) or a
group (``E_G``, ``C_G``, ``D_G``, ``CB_G``), and the dynamic modalities of announcements and
event updates. :mod:`del_core.syntax.formula` is where every node is imported from.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from del_core.errors import FormulaError
from del_core.syntax.names import check_name
from del_core.syntax.propositional import Formula

__all__ = [
    "AgentModality",
    "Announcement",
    "AnnouncementDual",
    "Believes",
    "CommonBelief",
    "CommonKnowledge",
    "DistributedKnowledge",
    "EventUpdate",
    "EventUpdateDual",
    "EverybodyKnows",
    "GroupModality",
    "Knows",
    "KnowsWhether",
]


class AgentModality(Formula):
    """A modality indexed by one agent: ``agent`` and ``operand`` fields."""

    __slots__ = ()
    agent: str
    operand: Formula

    def _normalise(self) -> None:
        check_name("agent", self.agent)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Knows(AgentModality):
    """``K_a φ``: φ holds in every world agent a considers possible (knowledge relation)."""

    agent: str
    operand: Formula


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Believes(AgentModality):
    """``B_a φ``: φ holds in every world of a's belief relation."""

    agent: str
    operand: Formula


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class KnowsWhether(AgentModality):
    """``Kw_a φ``: ``K_a φ | K_a !φ``."""

    agent: str
    operand: Formula


def _group_tuple(group: Iterable[str] | str) -> tuple[str, ...]:
    members = (group,) if isinstance(group, str) else tuple(group)
    for member in members:
        check_name("agent", member)
    if not members:
        raise FormulaError("a group of agents must not be empty")
    return tuple(sorted(set(members)))


class GroupModality(Formula):
    """A modality indexed by a set of agents: ``group`` (sorted, unique) and ``operand``."""

    __slots__ = ()
    group: tuple[str, ...]
    operand: Formula

    def _normalise(self) -> None:
        object.__setattr__(self, "group", _group_tuple(self.group))


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class EverybodyKnows(GroupModality):
    """``E_{a,b} φ``: every agent of the group knows φ."""

    group: tuple[str, ...]
    operand: Formula


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class CommonKnowledge(GroupModality):
    """``C_{a,b} φ``: φ along every path of one step or more of the group's knowledge relations."""

    group: tuple[str, ...]
    operand: Formula


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class DistributedKnowledge(GroupModality):
    """``D_{a,b} φ``: φ in every world all agents of the group consider possible."""

    group: tuple[str, ...]
    operand: Formula


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class CommonBelief(GroupModality):
    """``CB_{a,b} φ``: as common knowledge, over the belief relations."""

    group: tuple[str, ...]
    operand: Formula


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Announcement(Formula):
    """``[!φ]ψ``: if φ holds, ψ holds after restricting the model to the φ-worlds."""

    announced: Formula
    operand: Formula


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class AnnouncementDual(Formula):
    """``<!φ>ψ``: φ holds and ψ holds after announcing it."""

    announced: Formula
    operand: Formula


def _check_event(node: EventUpdate | EventUpdateDual) -> None:
    check_name("event model", node.model)
    if node.event is not None:
        check_name("event", node.event)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class EventUpdate(Formula):
    """``[E:e]ψ`` / ``[E]ψ``: after the product update with event model E (actual event e, or
    each designated event whose precondition holds), ψ holds."""

    model: str
    event: str | None
    operand: Formula

    def _normalise(self) -> None:
        _check_event(self)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class EventUpdateDual(Formula):
    """``<E:e>ψ`` / ``<E>ψ``: some such event is executable and ψ holds after it."""

    model: str
    event: str | None
    operand: Formula

    def _normalise(self) -> None:
        _check_event(self)

