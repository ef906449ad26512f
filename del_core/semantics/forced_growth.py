"""A chain of nested updates ``[E1][E2]...φ`` refused before its first product is built when
the events whose precondition is ``true`` alone grow the model past the size budget.

Those events keep every world, and their part of a product is the full product of the model
with them: ``|W| x t`` worlds and, for each agent, the model's knowledge entries times the
event model's entries among them (the largest agent's count is a lower bound on the entries a
product counts, which shares a relation between agents). So that part, followed down the
chain, is a lower bound on every product's size, and a chain whose bound passes the budget at
some depth would be refused there anyway; it is refused at once, without building the legal
products before it.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.models.events import EventModel
>>> from del_core.syntax.parser import parse
>>> model = KripkeModel(("a",), ("w",), (), np.zeros((1, 0)), {"a": Partition.total(1)}, (0,))
>>> split = EventModel(("a",), ("e", "f"), (parse("true"), parse("true")), ({}, {}),
...                    {"a": Partition.identity(2)}, (0,))
>>> [size[2:] for size in forced_sizes(model, parse("[E]" * 3 + "p"), {"E": split}.get)]
[(2, 2), (4, 4), (8, 8)]
"""

from __future__ import annotations

from collections.abc import Callable

from del_core.budget import Budget
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.syntax.formula import EventUpdate, EventUpdateDual, Formula, Top

__all__ = ["check_forced_chain", "forced_sizes"]


def forced_sizes(model: KripkeModel, node: Formula,
                 event_model: Callable[[str], EventModel | None]
                 ) -> list[tuple[str, bool, int, int]]:
    """(event model, exact, worlds, relation entries) that the ``true``-precondition events
    force at each depth of the chain of updates ``node`` starts (the update directly nested in
    the last one's operand), as far as every step has such events and the same agents;
    ``exact`` when every event so far had precondition ``true`` (the bound is then the size)."""
    worlds = model.n_worlds
    entries = {agent: _entries(model.knowledge_relation(agent)) for agent in model.agents}
    sizes = []
    exact = True
    current = node
    while isinstance(current, EventUpdate | EventUpdateDual):
        events = event_model(current.model)
        if events is None or set(events.agents) != set(model.agents):
            break
        kept = [e for e, pre in enumerate(events.preconditions) if isinstance(pre, Top)]
        if not kept:
            break
        exact = exact and len(kept) == events.n_events
        worlds *= len(kept)
        for agent in entries:
            entries[agent] *= _entries(events.knowledge_relation(agent), kept)
        sizes.append((current.model, exact, worlds, max(entries.values(), default=0)))
        current = current.operand
    return sizes


def check_forced_chain(model: KripkeModel, node: Formula,
                       event_model: Callable[[str], EventModel | None], budget: Budget,
                       depth: int) -> None:
    """Raise the budget's error for the first product of the chain ``node`` starts (at nesting
    depth ``depth``) whose forced size is over ``budget``, before any product is built; the
    step is named as the product itself would name it."""
    chain = forced_sizes(model, node, event_model)
    for level, (name, exact, worlds, relation_entries) in enumerate(chain):
        counted = "" if exact else ", counting only its events with precondition true"
        budget.check(f"[{name}] at nesting depth {depth + level + 1} (the product with event "
                     f"model {name!r}{counted})", worlds=worlds,
                     relation_entries=relation_entries)


def _entries(relation, kept: list[int] | None = None) -> int:
    """The relation's entries (pairs), among the worlds or events ``kept`` if given."""
    matrix = relation.to_csr()
    if kept is not None:
        matrix = matrix[kept][:, kept]
    return int(matrix.nnz)
