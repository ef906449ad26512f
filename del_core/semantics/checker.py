"""The model checker: the extension of a formula, a boolean array over a model's worlds.

``extension(model, φ)[w]`` is whether M, w ⊨ φ (formulas.md gives every truth condition). A
``Checker`` holds one model and a memo: each distinct sub-formula's extension is computed once
and reused by every later formula checked on that model, so checking many formulas on one model
costs little more than checking their distinct sub-formulas.

Evaluation is an iterative post-order walk over the distinct sub-formulas (an explicit stack, no
recursion: formulas ten thousand levels deep are fine), and each operator is one vectorised step
over all worlds at once, never a Python loop over worlds or edges:

- Boolean connectives are numpy operations on the operands' extensions.
- ``K_a``, ``B_a`` are the box of the agent's relation (a per-block reduction for partitions,
  ``(R @ ~ext) == 0`` for sparse relations); ``Kw_a`` two boxes; ``E_G`` their conjunction.
- ``D_G`` is the box of the intersection of the group's relations (computed once per group): the
  meet of the block labels for partitions, the elementwise product for sparse matrices, and for a
  mixed group the sparse pairs that stay inside every partition's blocks.
- ``C_G`` and ``CB_G`` are the box of the transitive closure R⁺ (paths of one step or more) of the
  union of the group's relations. For a group of partitions R⁺ is "same connected component"
  (components computed once per group, then a per-component reduction). Otherwise a world
  satisfies ``C_G φ`` unless it reaches a ¬φ-world in one step or more: one breadth-first search
  backwards from the worlds that have a ¬φ-successor, linear in worlds plus edges
  (``scipy.sparse.csgraph.breadth_first_order``). Partitions in a mixed group enter that graph
  through one auxiliary node per block, so their blocks cost linear, not quadratic, space.
- ``[!φ]ψ`` restricts the model to the φ-worlds once per announced φ, evaluates ψ there (with its
  own memo) and maps the result back; ``[E:e]ψ`` and ``[E]ψ`` build the product M ⊗ E once per
  event model (the kernel ``del_core.semantics.product.product_model``) and map ψ's extension back
  through each new world's origin.

The operators are the functions of :mod:`del_core.semantics.operators`, the closure of ``C_G``
:mod:`del_core.semantics.closure` and the product :mod:`del_core.semantics.product`; their names
are importable from here as well.

Atoms the model never mentions are false everywhere; an agent the model does not have raises
``UnknownAgentError``; an event model or event that is not known raises ``ModelError``.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.syntax.formula import Atom, Knows, Not
>>> coin = KripkeModel(("a",), ("heads", "tails"), ("p",), np.array([[True], [False]]),
...                    {"a": Partition.total(2)}, designated=(0,))
>>> extension(coin, Atom("p")).tolist(), check(coin, Not(Knows("a", Atom("p"))))
([True, False], True)
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.semantics.closure import TransitiveClosure
from del_core.semantics.group_relations import BELIEF, KNOWLEDGE, RelationKind
from del_core.semantics.model_checker import Checker, Product, Restriction
from del_core.semantics.operators import (
    box_after_announcement,
    box_after_events,
    common_knowledge,
    diamond_after_announcement,
    diamond_after_events,
    distributed_knowledge,
    everybody_knows,
    intersect_relations,
    knows,
    knows_whether,
)
from del_core.syntax.formula import Formula, as_formula

__all__ = [
    "KNOWLEDGE",
    "BELIEF",
    "RelationKind",
    "Checker",
    "Restriction",
    "Product",
    "TransitiveClosure",
    "as_formula",
    "world_index",
    "extension",
    "check",
    "holds_at",
    "worlds_where",
    "knows",
    "knows_whether",
    "everybody_knows",
    "intersect_relations",
    "distributed_knowledge",
    "common_knowledge",
    "box_after_announcement",
    "diamond_after_announcement",
    "box_after_events",
    "diamond_after_events",
]

def world_index(model: KripkeModel, world: int | str) -> int:
    """The index of a world given by index or by name: ``model.world(world)``, kept here for
    the callers that import it from this module."""
    return model.world(world)


# -- one-shot facades ---------------------------------------------------------------------------


def extension(model: KripkeModel, formula: Formula | str,
              event_models: Mapping[str, EventModel] | None = None) -> np.ndarray:
    """The boolean array over the model's worlds where the formula holds (read-only).

    Builds a fresh ``Checker``; to check several formulas on one model, keep a ``Checker``.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom, KnowsWhether
    >>> model = KripkeModel(("a",), ("w0", "w1", "w2"), ("p",), np.array([[True], [False], [True]]),
    ...                     {"a": Partition.from_blocks([[0, 1], [2]], 3)}, designated=(0,))
    >>> extension(model, KnowsWhether("a", Atom("p"))).tolist()
    [False, False, True]
    """
    return Checker(model, event_models).extension(formula)


def check(model: KripkeModel, formula: Formula | str,
          event_models: Mapping[str, EventModel] | None = None) -> bool:
    """M ⊨ φ: the formula holds at every designated world. A model with no designated world is
    a ``ModelError``.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom, Knows
    >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [True]]),
    ...                     {"a": Partition.total(2)}, designated=(0, 1))
    >>> check(model, Knows("a", Atom("p")))
    True
    """
    return Checker(model, event_models).check(formula)


def holds_at(model: KripkeModel, world: int | str, formula: Formula | str,
             event_models: Mapping[str, EventModel] | None = None) -> bool:
    """M, w ⊨ φ for one world w, given by index or by name.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom
    >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
    ...                     {"a": Partition.total(2)}, designated=(0,))
    >>> holds_at(model, "w1", Atom("p")), holds_at(model, 0, Atom("p"))
    (False, True)
    """
    return Checker(model, event_models).holds_at(world, formula)


def worlds_where(model: KripkeModel, formula: Formula | str,
                 event_models: Mapping[str, EventModel] | None = None) -> tuple[str, ...]:
    """The names of the worlds where the formula holds, in the model's world order.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom
    >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
    ...                     {"a": Partition.total(2)}, designated=(0,))
    >>> worlds_where(model, ~Atom("p"))
    ('w1',)
    """
    return Checker(model, event_models).worlds_where(formula)
