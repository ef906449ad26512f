"""The ``Checker``: one Kripke model and the memo of its sub-formulas' extensions, with the
models that announcements and event updates inside formulas derive from it, each built once.

:mod:`del_core.semantics.checker` states the truth conditions and holds the one-shot functions
(``extension``, ``check``, ...); every name is importable from there.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from del_core.budget import Budget
from del_core.errors import DelError, ModelError
from del_core.messages import listed, quoted
from del_core.models.events import EventModel, event_model_cycle
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Relation, readonly
from del_core.semantics.closure import TransitiveClosure
from del_core.semantics.evaluation import evaluate
from del_core.semantics.group_relations import BELIEF, KNOWLEDGE, GroupRelations, RelationKind
from del_core.semantics.operators import (
    boolean_connective,
    box_after_announcement,
    box_after_events,
    common_knowledge,
    diamond_after_announcement,
    diamond_after_events,
    everybody_knows,
    knows,
    knows_whether,
)
from del_core.semantics.product import product_model
from del_core.syntax.formula import (
    Announcement,
    AnnouncementDual,
    AtomicFormula,
    Believes,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Formula,
    Knows,
    KnowsWhether,
    as_formula,
)

__all__ = ["Checker", "Product", "Restriction"]


@dataclass(frozen=True, eq=False)
class Restriction:
    """The model after a public announcement: a checker for the sub-model on the announced
    formula's worlds, and ``kept[k]``, the world of the original model that world k is."""

    checker: Checker
    kept: np.ndarray


@dataclass(frozen=True, eq=False)
class Product:
    """The full product M ⊗ E: a checker for it, the event model, and each new world's origin
    (``world_of[k]`` in M, ``event_of[k]`` in E)."""

    checker: Checker
    event_model: EventModel
    world_of: np.ndarray
    event_of: np.ndarray


class Checker:
    """A model and the memo of its sub-formulas' extensions.

    Every distinct sub-formula is evaluated once per checker; models derived by announcements
    and event updates inside formulas get checkers of their own, built once and kept.
    Extensions are read-only arrays owned by the memo, which keeps one byte per world for each
    distinct sub-formula seen as long as the checker lives. ``event_models`` names the event
    models that ``[E:e]ψ`` formulas refer to; ``budget`` (default ``Budget()``) bounds the
    products they build: one over budget is a ``BudgetError`` naming the modality and its
    nesting depth, raised before the product is built.

    >>> import numpy as np
    >>> from del_core.models.kripke import KripkeModel
    >>> from del_core.models.relations import Partition
    >>> from del_core.syntax.formula import Atom, Knows
    >>> coin = KripkeModel(("a",), ("heads", "tails"), ("p",), np.array([[True], [False]]),
    ...                    {"a": Partition.total(2)}, designated=(0,))
    >>> checker = Checker(coin)
    >>> checker.check(Atom("p")), checker.check(Knows("a", Atom("p"))), checker.computed
    (True, False, 2)
    """

    def __init__(self, model: KripkeModel,
                 event_models: Mapping[str, EventModel] | None = None, *,
                 budget: Budget | None = None) -> None:
        if not isinstance(model, KripkeModel):
            raise TypeError(f"expected a KripkeModel, got {type(model).__name__}")
        self._model = model
        self._event_models: Mapping[str, EventModel] = MappingProxyType(dict(event_models or {}))
        self._budget = budget or Budget()
        self._depth = 0  # how many announcements and updates inside a formula led here
        self._memo: dict[Formula, np.ndarray] = {}
        self._groups = GroupRelations(model)
        self._restrictions: dict[Formula, Restriction] = {}
        self._products: dict[str, Product] = {}
        self._computed = 0

    @property
    def model(self) -> KripkeModel:
        """The model this checker evaluates formulas on."""
        return self._model

    @property
    def event_models(self) -> Mapping[str, EventModel]:
        """The event models ``[E:e]ψ`` can name, by name (read-only)."""
        return self._event_models

    @property
    def budget(self) -> Budget:
        """The size budget the products of ``[E:e]ψ`` are checked against before they are
        built (and that the checkers of derived models share)."""
        return self._budget

    def _derived(self, model: KripkeModel) -> Checker:
        """A checker of a model derived inside a formula: same event models, same budget."""
        derived = Checker(model, self._event_models, budget=self._budget)
        derived._depth = self._depth + 1
        return derived

    @property
    def computed(self) -> int:
        """How many extensions this checker has computed (one per distinct sub-formula)."""
        return self._computed

    # -- queries ----------------------------------------------------------------------------

    def extension(self, formula: Formula | str) -> np.ndarray:
        """The read-only boolean array over worlds: where the formula holds.

        >>> import numpy as np
        >>> from del_core.models.kripke import KripkeModel
        >>> from del_core.models.relations import Partition
        >>> from del_core.syntax.formula import Atom
        >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
        ...                     {"a": Partition.identity(2)}, designated=(0,))
        >>> Checker(model).extension(~Atom("p")).tolist()
        [False, True]
        """
        return evaluate(self, as_formula(formula))

    def check(self, formula: Formula | str) -> bool:
        """Whether the formula holds at every designated world (a ``ModelError`` if none)."""
        designated = self._model.designated
        if not designated:
            raise ModelError("the model has no designated world: check a formula at a world "
                             "(holds_at) or get its extension instead")
        extension = self._memo.get(formula) if isinstance(formula, Formula) else None
        if extension is None:
            extension = self.extension(formula)
        if len(designated) == 1:
            return bool(extension[designated[0]])
        return bool(extension[list(designated)].all())

    def holds_at(self, world: int | str, formula: Formula | str) -> bool:
        """Whether the formula holds at one world, given by index or by name."""
        return bool(self.extension(formula)[self._model.world(world)])

    def worlds_where(self, formula: Formula | str) -> tuple[str, ...]:
        """The names of the worlds where the formula holds, in world order."""
        names = self._model.world_names
        return tuple(names[w] for w in np.flatnonzero(self.extension(formula)))

    # -- derived structure, each built once ---------------------------------------------------

    def relations(self, group: Sequence[str], kind: RelationKind | str = KNOWLEDGE
                  ) -> tuple[Relation, ...]:
        """The group's knowledge (or belief) relations (:meth:`GroupRelations.relations`)."""
        return self._groups.relations(group, kind)

    def intersection(self, group: tuple[str, ...], kind: RelationKind | str = KNOWLEDGE
                     ) -> Relation:
        """The intersection of the group's relations (``D_G``), built once per group."""
        return self._groups.intersection(group, kind)

    def closure(self, group: tuple[str, ...], kind: RelationKind | str = KNOWLEDGE
                ) -> TransitiveClosure:
        """The transitive closure of the union of the group's relations (``C_G``, ``CB_G``)."""
        return self._groups.closure(group, kind)

    def after_announcement(self, announced: Formula | str) -> Restriction:
        """The model restricted to the worlds where ``announced`` holds, names kept (built
        once per announced formula; ``[!φ]ψ`` evaluates ψ with its checker).

        >>> import numpy as np
        >>> from del_core.models.kripke import KripkeModel
        >>> from del_core.models.relations import Partition
        >>> from del_core.syntax.formula import Atom
        >>> model = KripkeModel(("a",), ("w0", "w1", "w2"), ("p",),
        ...                     np.array([[True], [False], [True]]), {"a": Partition.total(3)},
        ...                     designated=(0,))
        >>> after = Checker(model).after_announcement(Atom("p"))
        >>> after.checker.model.world_names, after.kept.tolist()
        (('w0', 'w2'), [0, 2])
        """
        announced = as_formula(announced)
        if announced not in self._restrictions:
            kept = np.flatnonzero(self.extension(announced))
            restricted = self._model.restrict(kept)
            self._restrictions[announced] = Restriction(self._derived(restricted),
                                                        readonly(kept))
        return self._restrictions[announced]

    def event_model(self, name: str) -> EventModel:
        """The event model called ``name`` (a ``ModelError`` naming it if unknown)."""
        try:
            return self._event_models[name]
        except KeyError:
            known = listed(sorted(self._event_models)) or "none given"
            raise ModelError(f"unknown event model {quoted(name)} (known event models: {known})"
                             ) from None

    def preconditions(self, event_model: EventModel) -> np.ndarray:
        """The matrix P[w, e]: M, w ⊨ pre(e), over this model's worlds and the events."""
        return np.column_stack(
            [self.extension(pre) for pre in event_model.preconditions]
        ).reshape(self._model.n_worlds, event_model.n_events)

    def after_update(self, name: str) -> Product:
        """The full product of the model with the event model called ``name`` (built once per
        event model; ``[E:e]ψ`` evaluates ψ with its checker).

        >>> import numpy as np
        >>> from del_core.models.event_builders import factual_change_event
        >>> from del_core.models.kripke import KripkeModel
        >>> from del_core.models.relations import Partition
        >>> from del_core.syntax.formula import Atom, Not
        >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
        ...                     {"a": Partition.total(2)}, designated=(0,))
        >>> flip = {"F": factual_change_event({"p": Not(Atom("p"))}, ("a",))}
        >>> product = Checker(model, flip).after_update("F")
        >>> product.checker.model.world_names, product.world_of.tolist()
        (('w0.e', 'w1.e'), [0, 1])
        """
        if name not in self._products:
            event_model = self.event_model(name)
            cycle = event_model_cycle(name, self._event_models)
            if cycle is not None:
                raise ModelError(
                    f"event model {name!r} is defined in terms of itself "
                    f"({' -> '.join(cycle)}): the pre- and postconditions of an event model "
                    "cannot use [E:e] of that event model, directly or through others")
            event_model.check_agents(self._model.agents)
            product, world_of, event_of = product_model(
                self._model, event_model, self.preconditions(event_model), self.extension,
                budget=self._budget, step=f"[{name}] at nesting depth {self._depth + 1} (the "
                f"product with event model {name!r})")
            self._products[name] = Product(
                self._derived(product), event_model,
                readonly(np.asarray(world_of, dtype=np.int64)),
                readonly(np.asarray(event_of, dtype=np.int64)))
        return self._products[name]

    def chosen_events(self, node: EventUpdate | EventUpdateDual) -> np.ndarray:
        """Over the product's worlds: whether a world's event is the one ``[E:e]`` names, or
        for ``[E]``, one of E's designated events."""
        event_model = self.event_model(node.model)
        wanted = self._event_index(event_model, node)
        product = self.after_update(node.model)
        if wanted is not None:
            return product.event_of == wanted
        designated = np.zeros(event_model.n_events, dtype=bool)
        designated[list(event_model.designated)] = True
        return designated[product.event_of]

    @staticmethod
    def _event_index(event_model: EventModel, node: EventUpdate | EventUpdateDual) -> int | None:
        if node.event is None:
            return None
        try:
            return event_model.event(node.event)
        except ModelError:
            raise ModelError(f"unknown event {quoted(node.event)} of event model "
                             f"{quoted(node.model)} (its events: "
                             f"{listed(event_model.event_names)})") from None

    # -- evaluation steps ---------------------------------------------------------------------

    def _inner(self, node: Formula) -> Checker | None:
        """The checker a dynamic modality evaluates its operand in (None for static nodes)."""
        if isinstance(node, (Announcement, AnnouncementDual)):
            return self.after_announcement(node.announced).checker
        if isinstance(node, (EventUpdate, EventUpdateDual)):
            self._event_index(self.event_model(node.model), node)
            if node.model not in self._products:
                from del_core.semantics.forced_growth import check_forced_chain

                check_forced_chain(self._model, node, self._event_models.get, self._budget,
                                   self._depth)
            return self.after_update(node.model).checker
        return None

    def _store(self, node: Formula, inner: Checker | None) -> None:
        """Compute the extension of ``node`` and keep it, read-only, in the memo."""
        self._memo[node] = readonly(self._compute(node, inner))
        self._computed += 1

    def _compute(self, node: Formula, inner: Checker | None) -> np.ndarray:
        """The extension of ``node`` from its operands' (already in the memo)."""
        memo = self._memo
        n = self._model.n_worlds
        value = boolean_connective(node, memo, n)
        if value is not None:
            return value
        match node:
            case AtomicFormula():
                return np.array(self._model.atom_extension(node.key), dtype=bool)
            case Knows(agent=agent, operand=operand):
                return knows(self._model.knowledge_relation(agent), memo[operand])
            case Believes(agent=agent, operand=operand):
                return knows(self._model.belief_relation(agent), memo[operand])
            case KnowsWhether(agent=agent, operand=operand):
                return knows_whether(self._model.knowledge_relation(agent), memo[operand])
            case EverybodyKnows(group=group, operand=operand):
                return everybody_knows(self.relations(group), memo[operand])
            case DistributedKnowledge(group=group, operand=operand):
                return self.intersection(group).box(memo[operand])
            case CommonKnowledge(group=group, operand=operand):
                return common_knowledge(self.closure(group), memo[operand])
            case CommonBelief(group=group, operand=operand):
                return common_knowledge(self.closure(group, BELIEF), memo[operand])
            case Announcement(announced=announced, operand=operand):
                assert inner is not None
                return box_after_announcement(memo[announced], inner._memo[operand])
            case AnnouncementDual(announced=announced, operand=operand):
                assert inner is not None
                return diamond_after_announcement(memo[announced], inner._memo[operand])
            case EventUpdate(operand=operand):
                assert inner is not None
                product = self.after_update(node.model)
                return box_after_events(n, product.world_of, self.chosen_events(node),
                                        inner._memo[operand])
            case EventUpdateDual(operand=operand):
                assert inner is not None
                product = self.after_update(node.model)
                return diamond_after_events(n, product.world_of, self.chosen_events(node),
                                            inner._memo[operand])
        raise DelError(f"the model checker cannot evaluate a {type(node).__name__} formula")
