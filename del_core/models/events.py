"""Event models: events 0..m-1 with names, preconditions, postconditions (factual change),
per-agent knowledge and belief relations over events, and designated events.

>>> from del_core.syntax.formula import Atom, Bottom, Top
>>> from del_core.models.relations import Partition
>>> flip = EventModel(
...     agents=("a",),
...     event_names=("e0",),
...     preconditions=(Atom("p"),),
...     postconditions=({"q": Bottom()},),
...     knowledge={"a": Partition.total(1)},
...     designated=(0,),
... )
>>> flip.event("e0"), sorted(flip.changed_atoms())
(0, ['q'])
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from del_core.errors import ModelError, UnknownAgentError, UpdateError
from del_core.messages import agents_difference, listed, quoted
from del_core.models.relations import Relation, as_relation, check_relations
from del_core.syntax.formula import EventUpdate, EventUpdateDual, Formula

__all__ = ["EventModel", "agents_difference", "event_model_cycle"]


@dataclass(frozen=True, eq=False)
class EventModel:
    """A (multi-)pointed event model.

    ``preconditions[e]`` must hold at a world for event e to happen there;
    ``postconditions[e]`` maps atom keys to formulas evaluated in the world before the update
    (atoms not mentioned keep their value). Relations are over events, as in Kripke models.
    """

    agents: tuple[str, ...]
    event_names: tuple[str, ...]
    preconditions: tuple[Formula, ...]
    postconditions: tuple[Mapping[str, Formula], ...]
    knowledge: Mapping[str, Relation]
    designated: tuple[int, ...]
    belief: Mapping[str, Relation] = field(default_factory=dict)
    _event_index: Mapping[str, int] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        agents = tuple(self.agents)
        names = tuple(self.event_names)
        pre = tuple(self.preconditions)
        post = tuple(MappingProxyType(dict(p)) for p in self.postconditions)
        knowledge = MappingProxyType({a: as_relation(r) for a, r in self.knowledge.items()})
        belief = MappingProxyType({a: as_relation(r) for a, r in (self.belief or {}).items()})
        designated = tuple(sorted({int(e) for e in self.designated}))
        m = len(names)
        if len(set(names)) != m:
            raise ModelError("duplicate event names")
        if len(set(agents)) != len(agents):
            raise ModelError("duplicate agent names")
        if len(pre) != m or len(post) != m:
            raise ModelError("one precondition and one postcondition map are needed per event")
        check_relations(agents, knowledge, belief, m, "events")
        if not designated:
            raise ModelError("an event model needs at least one designated event")
        if any(not 0 <= e < m for e in designated):
            raise ModelError("designated event out of range")
        object.__setattr__(self, "agents", agents)
        object.__setattr__(self, "event_names", names)
        object.__setattr__(self, "preconditions", pre)
        object.__setattr__(self, "postconditions", post)
        object.__setattr__(self, "knowledge", knowledge)
        object.__setattr__(self, "belief", belief)
        object.__setattr__(self, "designated", designated)
        event_index = {e: k for k, e in enumerate(names)}
        object.__setattr__(self, "_event_index", MappingProxyType(event_index))

    @property
    def n_events(self) -> int:
        return len(self.event_names)

    def event(self, name: str) -> int:
        """The index of the event called ``name``."""
        try:
            return self._event_index[name]
        except KeyError:
            raise ModelError(f"unknown event {quoted(name)} (events: "
                             f"{listed(self.event_names)})") from None

    def changed_atoms(self) -> set[str]:
        """Every atom some postcondition assigns."""
        return {atom for post in self.postconditions for atom in post}

    def event_models_used(self) -> frozenset[str]:
        """The names of the event models that the pre- and postconditions use in ``[E:e]``
        and ``<E:e>``."""
        formulas = [*self.preconditions,
                    *(formula for post in self.postconditions for formula in post.values())]
        return frozenset(node.model for formula in formulas for node in formula.walk()
                         if isinstance(node, (EventUpdate, EventUpdateDual)))

    def agents_difference(self, agents: Iterable[str]) -> str:
        """How the event model's agents differ from ``agents`` (a model's), in words ("" when
        they agree): :func:`agents_difference`."""
        return agents_difference(self.agents, agents)

    def check_agents(self, agents: Iterable[str]) -> None:
        """Raise ``UpdateError`` unless the event model's agents are ``agents`` (a model's):
        the check before any product."""
        difference = self.agents_difference(agents)
        if difference:
            raise UpdateError(difference)

    def knowledge_relation(self, agent: str) -> Relation:
        """The relation over events for ``K_agent``."""
        try:
            return self.knowledge[agent]
        except KeyError:
            raise UnknownAgentError(f"unknown agent {quoted(agent)} in event model") from None

    def belief_relation(self, agent: str) -> Relation:
        """The relation over events for ``B_agent`` (its knowledge relation unless given)."""
        relation = self.belief.get(agent)
        return relation if relation is not None else self.knowledge_relation(agent)

    def with_designated(self, designated: Iterable[int | str]) -> EventModel:
        """The same event model with other designated events (indices or names)."""
        events = tuple(self.event(e) if isinstance(e, str) else int(e) for e in designated)
        return EventModel(self.agents, self.event_names, self.preconditions,
                          self.postconditions, self.knowledge, events, self.belief)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, EventModel):
            return NotImplemented
        return (
            self.agents == other.agents
            and self.event_names == other.event_names
            and self.preconditions == other.preconditions
            and tuple(dict(p) for p in self.postconditions)
            == tuple(dict(p) for p in other.postconditions)
            and self.designated == other.designated
            and all(self.knowledge[a] == other.knowledge[a] for a in self.agents)
            and all(self.belief_relation(a) == other.belief_relation(a) for a in self.agents)
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (f"EventModel(agents={list(self.agents)}, events={list(self.event_names)}, "
                f"designated={[self.event_names[e] for e in self.designated]})")

    def _repr_svg_(self) -> str | None:
        """The picture a notebook shows (``del_core.render.svg``; None when it cannot be
        drawn here, and the notebook shows the text instead)."""
        from del_core.render import svg

        return svg(self)

    def _repr_mimebundle_(self, include: object = None, exclude: object = None
                          ) -> dict[str, str]:
        """The picture and the text, for notebooks and other rich displays."""
        bundle = {"text/plain": repr(self)}
        picture = self._repr_svg_()
        if picture is not None:
            bundle["image/svg+xml"] = picture
        return bundle


def event_model_cycle(name: str, event_models: Mapping[str, EventModel]) -> tuple[str, ...] | None:
    """A chain ``name -> ... -> name`` of event models each using the next in a pre- or
    postcondition, or None: the product with such an event model would need itself first.

    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom, EventUpdate, Top
    >>> def uses(other):
    ...     return EventModel(("a",), ("e",), (EventUpdate(other, "e", Atom("p")),), ({},),
    ...                       {"a": Partition.total(1)}, (0,))
    >>> event_model_cycle("E", {"E": uses("F"), "F": uses("E")})
    ('E', 'F', 'E')
    >>> event_model_cycle("E", {"E": uses("F")}) is None
    True
    """
    parent: dict[str, str] = {}
    stack = [name]
    while stack:
        current = stack.pop()
        event_model = event_models.get(current)
        if event_model is None:
            continue
        for used in sorted(event_model.event_models_used()):
            if used == name:
                chain = [current]
                while chain[-1] != name:
                    chain.append(parent[chain[-1]])
                return (*reversed(chain), name)
            if used not in parent:
                parent[used] = current
                stack.append(used)
    return None
