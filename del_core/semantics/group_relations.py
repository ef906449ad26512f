"""The relations a modality quantifies over, per group of agents, built once per model: each
agent's knowledge or belief relation, their intersection (``D_G``) and the transitive closure of
their union (``C_G``, ``CB_G``)."""

from __future__ import annotations

from collections.abc import Sequence
from enum import Enum

from del_core.models.kripke import KripkeModel
from del_core.models.relations import Relation
from del_core.semantics.closure import TransitiveClosure
from del_core.semantics.operators import intersect_relations

__all__ = ["BELIEF", "KNOWLEDGE", "GroupRelations", "RelationKind"]


class RelationKind(str, Enum):
    """Which relations a modality quantifies over: ``K``, ``E``, ``D``, ``C`` use knowledge;
    ``B`` and ``CB`` use the belief relations (an agent without one believes by knowledge).
    Members equal their text (``RelationKind.BELIEF == "belief"``)."""

    KNOWLEDGE = "knowledge"
    BELIEF = "belief"


#: The knowledge relations (``K``, ``E``, ``D``, ``C``).
KNOWLEDGE = RelationKind.KNOWLEDGE
#: The belief relations (``B``, ``CB``).
BELIEF = RelationKind.BELIEF


class GroupRelations:
    """A model's relations by group and kind, with the intersections and closures kept once
    built, so that every formula checked on the model shares them."""

    def __init__(self, model: KripkeModel) -> None:
        self._model = model
        self._intersections: dict[tuple[str, tuple[str, ...]], Relation] = {}
        self._closures: dict[tuple[str, tuple[str, ...]], TransitiveClosure] = {}

    def relations(self, group: Sequence[str], kind: RelationKind | str = KNOWLEDGE
                  ) -> tuple[Relation, ...]:
        """The knowledge (or belief) relations of the group's agents, in group order; an
        agent the model does not have is an ``UnknownAgentError`` naming it."""
        model = self._model
        if kind not in (KNOWLEDGE, BELIEF):
            raise ValueError(f"relation kind must be {KNOWLEDGE.value!r} or {BELIEF.value!r}, "
                             f"not {kind!r}")
        relation_of = model.knowledge_relation if kind == KNOWLEDGE else model.belief_relation
        return tuple(relation_of(agent) for agent in group)

    def intersection(self, group: tuple[str, ...], kind: RelationKind | str = KNOWLEDGE
                     ) -> Relation:
        """The intersection of the group's relations (``D_G``), built once per group."""
        key = (kind, group)
        if key not in self._intersections:
            self._intersections[key] = intersect_relations(self.relations(group, kind))
        return self._intersections[key]

    def closure(self, group: tuple[str, ...], kind: RelationKind | str = KNOWLEDGE
                ) -> TransitiveClosure:
        """The transitive closure of the union of the group's relations (``C_G``, ``CB_G``)."""
        key = (kind, group)
        if key not in self._closures:
            self._closures[key] = TransitiveClosure(tuple(group), self.relations(group, kind))
        return self._closures[key]
