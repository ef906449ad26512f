"""The product kernel of M ⊗ E, unchecked: the surviving pairs, their relations, names and
valuation, given which pairs survive and how to evaluate a postcondition.

It checks nothing and evaluates nothing itself; :mod:`del_core.semantics.update` (product update,
announcements) and :class:`~del_core.semantics.checker.Checker` (``[E:e]ψ``) check the agents
and the event models first and pass the precondition matrix ``P[w, e]`` (M, w ⊨ pre(e)) and
an evaluator of formulas on M. Vectorised: no Python loop over worlds.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.models.event_builders import semi_private_announcement_event
>>> from del_core.syntax.formula import Atom
>>> coin = KripkeModel(("a", "b"), ("h", "t"), ("p",), np.array([[True], [False]]),
...                    {"a": Partition.total(2), "b": Partition.total(2)}, designated=(0,))
>>> peek = semi_private_announcement_event(Atom("p"), ("a",), ("a", "b"))
>>> surviving = np.array([[True, False], [False, True]])  # h: yes, t: no
>>> product, world_of, event_of = product_model(coin, peek, surviving, lambda formula: None)
>>> product.world_names, product.knowledge["a"]
(('h.yes', 't.no'), Partition(blocks=[[0], [1]]))
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from del_core.errors import UpdateError
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.syntax.formula import Bottom, Formula, Top

__all__ = ["pair_names", "product_model", "relation_product", "updated_valuation"]

Evaluate = Callable[[Formula], np.ndarray]
"""The extension over M's worlds of a formula (a postcondition), evaluated before the update."""


def product_model(
    model: KripkeModel, event_model: EventModel, preconditions: np.ndarray, evaluate: Evaluate
) -> tuple[KripkeModel, np.ndarray, np.ndarray]:
    """M ⊗ E over the pairs (w, e) where ``preconditions[w, e]``, and each new world's origin
    (``world_of[k]`` in M, ``event_of[k]`` in E), pairs in row-major order.

    Relations: (w, e) R_a (v, f) iff w R_a v and e R_a f; an agent has a belief relation in the
    product when it has one in M or in E. Designated: the surviving pairs of designated worlds
    and designated events (possibly none). The agents must already agree (not checked here).
    """
    world_of, event_of = np.nonzero(preconditions)

    def multiply(world_relation: Relation, event_relation: Relation) -> Relation:
        return relation_product(world_relation, event_relation, world_of, event_of)

    knowledge = {
        agent: multiply(model.knowledge[agent], event_model.knowledge[agent])
        for agent in model.agents
    }
    belief = {
        agent: multiply(model.belief_relation(agent), event_model.belief_relation(agent))
        for agent in model.agents
        if agent in model.belief or agent in event_model.belief
    }
    atoms, valuation = updated_valuation(model, event_model, evaluate, world_of, event_of)
    event_designated = np.zeros(event_model.n_events, dtype=bool)
    event_designated[list(event_model.designated)] = True
    designated = np.flatnonzero(model.designated_mask[world_of] & event_designated[event_of])
    product = KripkeModel(
        agents=model.agents,
        world_names=pair_names(model, event_model, world_of, event_of),
        atoms=atoms,
        valuation=valuation,
        knowledge=knowledge,
        designated=tuple(designated.tolist()),
        belief=belief,
    )
    return product, world_of, event_of


def _ranges(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The concatenation of ``arange(start, start + count)`` for each pair, without a loop."""
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    offsets = np.repeat(np.cumsum(counts) - counts, counts)
    return np.repeat(starts, counts) + (np.arange(total) - offsets)


def relation_product(
    world_relation: Relation,
    event_relation: Relation,
    world_of: np.ndarray,
    event_of: np.ndarray,
) -> Relation:
    """The relation (w, e) R (v, f) iff w R v and e R f over the surviving pairs.

    Two partitions give the partition of (block of w, block of e) pairs. Otherwise each new
    world k = (w, e) takes every successor v of w, every new world l = (v, f) (the new worlds
    of one old world are contiguous, since the pairs are ordered by world), and keeps l where
    the (small, dense) event relation relates e to f: a few array operations over the edges,
    rows and columns coming out sorted."""
    if isinstance(world_relation, Partition) and isinstance(event_relation, Partition):
        # One key per (block of w, block of e) pair; Partition numbers the distinct keys by
        # np.unique(..., return_inverse=True), in order of their first world.
        return Partition(world_relation.labels[world_of] * event_relation.n_blocks
                         + event_relation.labels[event_of])
    import scipy.sparse as sp

    matrix = world_relation.to_csr()
    n_new = len(world_of)
    first = np.searchsorted(world_of, np.arange(matrix.shape[0] + 1))
    starts = matrix.indptr[world_of].astype(np.int64)
    counts = matrix.indptr[world_of + 1].astype(np.int64) - starts
    sources = np.repeat(np.arange(n_new), counts)
    successors = matrix.indices[_ranges(starts, counts)].astype(np.int64)
    spans = first[successors + 1] - first[successors]
    rows = np.repeat(sources, spans)
    columns = _ranges(first[successors], spans)
    kept = event_relation.to_csr().toarray()[event_of[rows], event_of[columns]]
    rows, columns = rows[kept], columns[kept]
    indptr = np.zeros(n_new + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=n_new), out=indptr[1:])
    return SparseRelation(sp.csr_matrix((np.ones(rows.size, dtype=bool), columns, indptr),
                                        shape=(n_new, n_new)))


def updated_valuation(
    model: KripkeModel,
    event_model: EventModel,
    evaluate: Evaluate,
    world_of: np.ndarray,
    event_of: np.ndarray,
) -> tuple[tuple[str, ...], np.ndarray]:
    """The atoms and valuation matrix of the product: row k is world_of[k]'s row, each assigned
    atom rewritten to its postcondition under event_of[k], evaluated before the update (an atom
    the model never mentions becomes a new column).

    Every assigned atom gets a code per event: keep, ``true``, ``false``, or one of its distinct
    other postconditions, evaluated once each. The codes of all assigned atoms are read at the
    surviving pairs in one step, so the cost grows with pairs times assigned atoms, never with
    worlds times events, and constant postconditions cost no evaluation at all."""
    changed = sorted(event_model.changed_atoms())
    atoms = model.atoms + tuple(atom for atom in changed if atom not in model.atoms)
    valuation = np.zeros((len(world_of), len(atoms)), dtype=bool)
    valuation[:, : len(model.atoms)] = model.valuation[world_of]
    if not changed:
        return atoms, valuation
    position = {atom: j for j, atom in enumerate(changed)}
    keep, true, false, first_formula = 0, 1, 2, 3
    codes = np.zeros((event_model.n_events, len(changed)), dtype=np.int64)
    formulas: list[dict[Formula, int]] = [{} for _ in changed]
    for event, post in enumerate(event_model.postconditions):
        for atom, assigned in post.items():
            j = position[atom]
            if isinstance(assigned, Top):
                codes[event, j] = true
            elif isinstance(assigned, Bottom):
                codes[event, j] = false
            else:
                known = formulas[j]
                codes[event, j] = first_formula + known.setdefault(assigned, len(known))
    column_of = {atom: k for k, atom in enumerate(atoms)}
    columns = np.array([column_of[atom] for atom in changed])
    at_pairs = codes[event_of]
    block = np.where(at_pairs == keep, valuation[:, columns], at_pairs == true)
    for j, known in enumerate(formulas):
        if not known:
            continue
        extensions = np.column_stack([evaluate(formula) for formula in known])
        rows = np.flatnonzero(at_pairs[:, j] >= first_formula)
        block[rows, j] = extensions[world_of[rows], at_pairs[rows, j] - first_formula]
    valuation[:, columns] = block
    return atoms, valuation


def pair_names(
    model: KripkeModel, event_model: EventModel, world_of: np.ndarray, event_of: np.ndarray
) -> tuple[str, ...]:
    """The names ``w.e`` of the surviving pairs (an error if two pairs would share a name)."""
    world_names = np.array(model.world_names, dtype=object)
    suffixes = np.array(["." + name for name in event_model.event_names], dtype=object)
    names = tuple((world_names[world_of] + suffixes[event_of]).tolist())
    if len(set(names)) != len(names):
        seen: set[str] = set()
        duplicate = next(name for name in names if name in seen or seen.add(name))
        raise UpdateError(f"the product names two worlds {duplicate!r}: world and event names "
                          "containing '.' collide")
    return names
