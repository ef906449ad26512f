"""Whether two structures are the same up to the names of their hidden variables: a structure
read back from its file gets fresh hidden variables, and is still the structure written.

>>> from del_core.symbolic.structures import KnowledgeStructure
>>> one = KnowledgeStructure(["p"], "true", {"a": ["p"]}, actual=["p"])
>>> two = KnowledgeStructure(["p"], "p | !p", {"a": ["p"]}, actual=["p"])
>>> same_structure(one, two), same_structure(one, KnowledgeStructure(["p"], "p", {"a": []}))
(True, False)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from del_core.symbolic.manager import manager, primed
from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure, Structure

if TYPE_CHECKING:
    from dd.cudd import Function

__all__ = ["same_structure"]


def same_structure(first: Structure, second: Structure) -> bool:
    """Same kind, agents and vocabulary, and, with the second's hidden variables renamed to
    the first's in order, the same law, designated states, observables or relations, and
    belief relations."""
    if (type(first) is not type(second) or first.agents != second.agents
            or first.vocabulary != second.vocabulary
            or len(first.hidden) != len(second.hidden)):
        return False
    names = dict(zip(second.hidden, first.hidden, strict=True))
    rename = names | {primed(old): primed(new) for old, new in names.items()}
    bdd = manager()

    def moved(function: Function) -> Function:
        return bdd.let(rename, function) if rename else function

    if moved(second.law) != first.law or moved(second.designated) != first.designated:
        return False
    if set(first.belief) != set(second.belief) or any(
            moved(second.belief[agent]) != first.belief[agent] for agent in first.belief):
        return False
    if isinstance(first, KnowledgeStructure) and isinstance(second, KnowledgeStructure):
        return all(set(first.observables[agent])
                   == {names.get(name, name) for name in second.observables[agent]}
                   for agent in first.agents)
    assert isinstance(first, BeliefStructure) and isinstance(second, BeliefStructure)
    return all(moved(second.relations[agent]) == first.relations[agent]
               for agent in first.agents)
