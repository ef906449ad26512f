"""Product update M ⊗ E and public announcements, vectorised.

The product of a Kripke model M and an event model E (models.md, "Product update"):

- worlds: the pairs (w, e) with M, w ⊨ pre(e), named ``w.e``, ordered by w, then e;
- (w, e) R_a (v, f) iff w R_a v and e R_a f, for the knowledge relations and, separately, for
  the belief relations (an agent with a belief relation in M or in E gets one in the product);
- the valuation at (w, e) follows post(e) evaluated at w (atoms not in post(e) keep their value;
  an assigned atom the model never mentions becomes a new column);
- designated: the surviving pairs of designated worlds and designated events.

Nothing loops over worlds or edges in Python: preconditions form a boolean matrix P[w, e] (one
extension per distinct formula, by one ``Checker`` whose memo the postconditions share), the
surviving pairs are ``np.nonzero(P)``, two partitions multiply into the partition of (block of
w, block of e) pairs, and any other pair of relations into their Kronecker product restricted
to the surviving pairs, built row by row from runs of successors. The product's size is counted
before it is built and checked against a size budget (``del_core.Budget``), so an update that
would exhaust memory is a ``BudgetError`` at once.

A public announcement of φ restricts the model to the φ-worlds and keeps their names; it is the
update with the one-event model whose precondition is φ (``announcement_event``), up to names.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.syntax.formula import Atom
>>> coin = KripkeModel(agents=("a",), world_names=("h", "t"), atoms=("p",),
...                    valuation=np.array([[True], [False]]),
...                    knowledge={"a": Partition.total(2)}, designated=(0,))
>>> updated = product_update(coin, announcement_event(Atom("p"), ("a",)))
>>> updated.world_names, updated.designated
(('h.e',), (0,))
>>> announce(coin, Atom("p")).world_names
('h',)
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from del_core.budget import Budget
from del_core.errors import UpdateError
from del_core.messages import quoted, quoted_list, shortened
from del_core.models.event_builders import announcement_event
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.semantics import checker as checking
from del_core.semantics.product import product_model
from del_core.syntax.formula import Formula, as_formula

__all__ = ["product_with_origins", "product_update", "announce", "announcement_event"]

#: How many world names an error message lists before it says "...".
_NAMES_SHOWN = 5


def product_with_origins(
    model: KripkeModel,
    event_model: EventModel,
    *,
    event_models: Mapping[str, EventModel] | None = None,
    checker: checking.Checker | None = None,
    budget: Budget | None = None,
) -> tuple[KripkeModel, np.ndarray, np.ndarray]:
    """The full product M ⊗ E over every pair (w, e) with M, w ⊨ pre(e), and each new world's
    origin: ``world_of[k]``, ``event_of[k]`` are the world of M and the event of E that new world
    k comes from.

    The product is designated at the surviving pairs of designated worlds and designated events
    and may have none (the model checker evaluates ``[E:e]ψ`` on it). ``event_models`` names the
    event models that dynamic sub-formulas of pre- and postconditions refer to. ``checker``, a
    :class:`~del_core.semantics.checker.Checker` of ``model``, lends its memo (and its event
    models) to the pre- and postconditions, so what the caller has already evaluated is not
    evaluated again; it excludes ``event_models``. A product larger than ``budget`` (default:
    the checker's, else ``Budget()``) is a ``BudgetError``, raised before it is built.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.models.event_builders import semi_private_announcement_event
    >>> from del_core.syntax.formula import Atom
    >>> coin = KripkeModel(agents=("a", "b"), world_names=("h", "t"), atoms=("p",),
    ...                    valuation=np.array([[True], [False]]),
    ...                    knowledge={"a": Partition.total(2), "b": Partition.total(2)},
    ...                    designated=(0,))
    >>> peek = semi_private_announcement_event(Atom("p"), ("a",), ("a", "b"))
    >>> product, world_of, event_of = product_with_origins(coin, peek)
    >>> product.world_names, world_of.tolist(), event_of.tolist()
    (('h.yes', 't.no'), [0, 1], [0, 1])
    >>> product.knowledge["a"], product.knowledge["b"]
    (Partition(blocks=[[0], [1]]), Partition(blocks=[[0, 1]]))
    """
    event_model.check_agents(model.agents)
    if checker is None:
        before = checking.Checker(model, event_models, budget=budget)
    elif checker.model is not model or event_models is not None:
        raise ValueError("the checker must be one of this model, and comes with its own "
                         "event models")
    else:
        before = checker
    return product_model(model, event_model, before.preconditions(event_model),
                         before.extension, budget=budget or before.budget)


def product_update(
    model: KripkeModel,
    event_model: EventModel,
    *,
    event: str | None = None,
    event_models: Mapping[str, EventModel] | None = None,
    budget: Budget | None = None,
) -> KripkeModel:
    """The public update M ⊗ E with every designated event of E, or with the one named
    ``event``: the full product, pointed at the surviving designated pairs.

    Raises ``UpdateError`` when no designated world survives (every designated event's
    precondition is false at every designated world) or when the agents differ, and
    ``BudgetError`` before building a product larger than ``budget`` (default ``Budget()``).

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.models.event_builders import factual_change_event
    >>> from del_core.syntax.formula import Top
    >>> room = KripkeModel(agents=("a",), world_names=("w",), atoms=(), valuation=np.zeros((1, 0)),
    ...                    knowledge={"a": Partition.total(1)}, designated=(0,))
    >>> lit = product_update(room, factual_change_event({"light": Top()}, ("a",)))
    >>> lit.world_names, lit.true_atoms(0)
    (('w.e',), ('light',))
    """
    if event is not None:
        event_model = event_model.with_designated([event])
    product, _, _ = product_with_origins(model, event_model, event_models=event_models,
                                         budget=budget)
    if not product.designated:
        events = ", ".join(f"{quoted(event_model.event_names[e])} "
                           f"({shortened(str(event_model.preconditions[e]))})"
                           for e in event_model.designated[:_NAMES_SHOWN])
        events += ", ..." if len(event_model.designated) > _NAMES_SHOWN else ""
        which = events if len(event_model.designated) == 1 else f"each of {events}"
        raise UpdateError(f"no designated world survives: the precondition of {which} is false "
                          f"at every designated world ({_designated_names(model)})")
    return product


def announce(
    model: KripkeModel,
    formula: Formula | str,
    *,
    event_models: Mapping[str, EventModel] | None = None,
    budget: Budget | None = None,
) -> KripkeModel:
    """The public announcement of φ: the sub-model on the worlds where φ holds, names kept
    (designated: the designated worlds where φ holds).

    Raises ``UpdateError`` when φ is false at every designated world; ``budget`` bounds the
    products that ``[E:e]`` inside φ builds (default ``Budget()``).

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> coin = KripkeModel(agents=("a",), world_names=("h", "t"), atoms=("p",),
    ...                    valuation=np.array([[True], [False]]),
    ...                    knowledge={"a": Partition.total(2)}, designated=(0,))
    >>> announce(coin, "p").check("K_a p")
    True
    """
    announced = as_formula(formula)
    holds = checking.Checker(model, event_models, budget=budget).extension(announced)
    if not holds[list(model.designated)].any():
        raise UpdateError(f"cannot announce {shortened(str(announced))}: it is false at every "
                          "designated world "
                          f"({_designated_names(model)}){_unknown_atoms_note(model, announced)}")
    return model.restrict(holds)


# -- helpers -------------------------------------------------------------------------------


def _unknown_atoms_note(model: KripkeModel, formula: Formula) -> str:
    """``; the model never mentions atom 'a_0'`` when the formula names atoms the model does
    not have (false everywhere: usually a typo), else nothing."""
    from del_core.syntax.analysis import atom_keys

    unknown = sorted(atom_keys(formula) - set(model.atoms))
    if not unknown:
        return ""
    return (f"; the model never mentions {'atom' if len(unknown) == 1 else 'atoms'} "
            f"{quoted_list(unknown)}")


def _designated_names(model: KripkeModel) -> str:
    names = [shortened(model.world_names[w]) for w in model.designated[:_NAMES_SHOWN]]
    more = ", ..." if len(model.designated) > _NAMES_SHOWN else ""
    return (", ".join(names) + more) if names else "none"
