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

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from del_core.budget import Budget
from del_core.errors import UpdateError
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.syntax.formula import Bottom, Formula, Top

__all__ = ["pair_names", "product_atoms", "product_model", "relation_product",
           "updated_valuation"]

Evaluate = Callable[[Formula], np.ndarray]
"""The extension over M's worlds of a formula (a postcondition), evaluated before the update."""


def product_model(
    model: KripkeModel, event_model: EventModel, preconditions: np.ndarray, evaluate: Evaluate,
    *, budget: Budget | None = None, step: str = "the product update",
) -> tuple[KripkeModel, np.ndarray, np.ndarray]:
    """M ⊗ E over the pairs (w, e) where ``preconditions[w, e]``, and each new world's origin
    (``world_of[k]`` in M, ``event_of[k]`` in E), pairs in row-major order.

    Relations: (w, e) R_a (v, f) iff w R_a v and e R_a f; an agent has a belief relation in the
    product when it has one in M or in E. Designated: the surviving pairs of designated worlds
    and designated events (possibly none). The agents must already agree (not checked here).

    Before anything is built, the product's worlds, valuation entries and relation entries are
    counted (from the precondition matrix, the blocks' sizes and the relations' row lengths)
    and checked against ``budget`` (default ``Budget()``): a ``BudgetError`` names ``step``
    and the size the product would have reached.
    """
    budget = budget or Budget()
    n_new = int(np.count_nonzero(preconditions))
    atoms = product_atoms(model, event_model)
    budget.check(step, worlds=n_new, atoms=len(atoms))
    world_of, event_of = np.nonzero(preconditions)
    pairs = {("knowledge", agent): (model.knowledge[agent], event_model.knowledge[agent])
             for agent in model.agents}
    pairs |= {("belief", agent): (model.belief_relation(agent), event_model.belief_relation(agent))
              for agent in model.agents if agent in model.belief or agent in event_model.belief}
    plans: dict[tuple[int, int], _RelationProduct] = {}  # one per distinct pair of relations
    runs: dict[int, _SuccessorRuns] = {}
    for world_relation, event_relation in pairs.values():
        key = (id(world_relation), id(event_relation))
        if key not in plans:
            plans[key] = _RelationProduct(world_relation, event_relation, world_of, event_of,
                                          runs)
    budget.check(step, worlds=n_new, atoms=len(atoms),
                 relation_entries=sum(plan.entries for plan in plans.values()))
    built = {key: plan.build() for key, plan in plans.items()}
    relation = {name: built[id(world_relation), id(event_relation)]
                for name, (world_relation, event_relation) in pairs.items()}
    valuation = updated_valuation(model, event_model, evaluate, world_of, event_of)[1]
    event_designated = np.zeros(event_model.n_events, dtype=bool)
    event_designated[list(event_model.designated)] = True
    designated = np.flatnonzero(model.designated_mask[world_of] & event_designated[event_of])
    product = KripkeModel(
        agents=model.agents,
        world_names=pair_names(model, event_model, world_of, event_of),
        atoms=atoms,
        valuation=valuation,
        knowledge={agent: relation["knowledge", agent] for agent in model.agents},
        designated=tuple(designated.tolist()),
        belief={agent: relation["belief", agent] for agent in model.agents
                if ("belief", agent) in relation},
    )
    return product, world_of, event_of


def _ranges(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The concatenation of ``arange(start, start + count)`` for each pair, without a loop."""
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    ranges = np.repeat(np.asarray(starts, dtype=np.int64) - (np.cumsum(counts) - counts), counts)
    ranges += np.arange(total)
    return ranges


#: How many relation entries (and successor look-ups) the kernel builds at a time: its working
#: memory stays near 50 MB however large the product's relations are.
_CHUNK = 2**21

#: Products whose relations (of the model, of the event model and of the product) have at most
#: this many pairs of worlds are made as one dense boolean matrix: on the small models of a
#: plan search the batches' bookkeeping costs more than the whole matrix.
_DENSE = 2**16


def _chunks(items: np.ndarray, weights: np.ndarray) -> list[np.ndarray]:
    """``items`` cut into consecutive runs of about ``_CHUNK`` total weight each."""
    if items.size == 0:
        return []
    cumulative = np.cumsum(weights)
    if cumulative[-1] <= _CHUNK:
        return [items]
    cuts = np.searchsorted(cumulative, np.arange(_CHUNK, int(cumulative[-1]), _CHUNK),
                           side="right")
    return [run for run in np.split(items, np.unique(cuts)) if run.size]


@dataclass(frozen=True)
class _SuccessorRuns:
    """A relation as each world's successors in runs of consecutive worlds: world w's runs are
    ``first[r]``, ..., ``first[r] + size[r] - 1`` for r in ``low[w]:high[w]``. A partition's
    blocks and a product's rows are few long runs, so sums over successors and the product's
    entries cost per run and per entry, never per successor looked up one by one."""

    low: np.ndarray
    high: np.ndarray
    first: np.ndarray
    size: np.ndarray

    @classmethod
    def of(cls, relation: Relation) -> _SuccessorRuns:
        if isinstance(relation, Partition):  # the rows are the blocks, shared by their worlds
            members = np.argsort(relation.labels, kind="stable")
            sizes = np.bincount(relation.labels)
            starts = np.cumsum(sizes) - sizes
            runs = cls._runs(members, starts, sizes)
            return cls(runs.low[relation.labels], runs.high[relation.labels], runs.first,
                       runs.size)
        indptr, indices = relation.compressed()
        return cls._runs(indices, indptr[:-1].astype(np.int64),
                         np.diff(indptr).astype(np.int64))

    @classmethod
    def _runs(cls, indices: np.ndarray, starts: np.ndarray, counts: np.ndarray
              ) -> _SuccessorRuns:
        """The runs of rows given as sorted ``indices[starts[i]:][:counts[i]]`` (a chunk at a
        time: the relation may have hundreds of millions of entries)."""
        opens = np.ones(indices.size, dtype=bool)
        for low in range(1, indices.size, _CHUNK):
            high = min(low + _CHUNK, indices.size)
            np.not_equal(indices[low:high], indices[low - 1:high - 1] + 1, out=opens[low:high])
        opens[starts[counts > 0]] = True
        positions = np.flatnonzero(opens)
        size = np.diff(np.append(positions, indices.size))
        return cls(np.searchsorted(positions, starts), np.searchsorted(positions, starts + counts),
                   indices[positions], size)


@dataclass(frozen=True)
class _Batch:
    """Some groups of events that share their successors (a block of E's partition, or one
    event of a sparse relation), numbered j = 0, 1, ... in the batch: the new worlds of their
    events (``sources``, group by group, each in order), each one's group and its number of
    runs of successors; the new worlds of each group's successor events, sorted, laid end to
    end (``targets``); and for each target of group j at old world v, the key j * n_old + v
    (``keys``, ascending), where a run of old worlds finds its targets: by binary search, or
    in ``table`` (how many keys lie below each key value) when that is cheaper."""

    sources: np.ndarray
    group: np.ndarray
    runs: np.ndarray
    targets: np.ndarray
    keys: np.ndarray
    table: np.ndarray | None

    def below(self, keys: np.ndarray) -> np.ndarray:
        """How many target keys lie below each of ``keys``: where its targets begin."""
        return self.table[keys] if self.table is not None else np.searchsorted(self.keys, keys)


#: A chunk of a batch's sources (positions in ``_Batch.sources``), each one's number of runs,
#: and where each run's entries begin and end in the batch's targets.
_Visit = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


class _RelationProduct:
    """The relation (w, e) R (v, f) iff w R v and e R f over the surviving pairs: its size
    (``entries``) first, computed from block sizes and row lengths, then, when asked, the
    relation itself.

    Two partitions give the partition of (block of w, block of e) pairs (one entry per world).
    Otherwise a new world k = (w, e) relates to the new worlds (v, f) of each run of
    consecutive successors v of w whose event f is a successor of e; those of one run are
    consecutive among e's targets, so a row's length is a few differences of positions, known
    before any entry is made, and its entries are then slices written straight into place.
    The events go in batches of groups and the rows in chunks, so the working memory stays
    bounded whatever the sizes. ``runs`` shares the successor runs of world relations between
    the products of one update."""

    def __init__(self, world_relation: Relation, event_relation: Relation,
                 world_of: np.ndarray, event_of: np.ndarray,
                 runs: dict[int, _SuccessorRuns] | None = None) -> None:
        self._world_of = np.asarray(world_of, dtype=np.int64)
        self._event_of = np.asarray(event_of, dtype=np.int64)
        if isinstance(world_relation, Partition) and isinstance(event_relation, Partition):
            # One key per (block of w, block of e) pair; Partition numbers the distinct keys by
            # np.unique(..., return_inverse=True), in order of their first world.
            self._keys: np.ndarray | None = (world_relation.labels[self._world_of]
                                             * event_relation.n_blocks
                                             + event_relation.labels[self._event_of])
            self.entries = len(self._world_of)
            return
        self._keys = None
        self._dense: np.ndarray | None = None
        if max(world_relation.n_worlds, event_relation.n_worlds, len(self._world_of)) ** 2 \
                <= min(_CHUNK, _DENSE):  # a few kilobytes: one matrix, no batches
            self._dense = (_dense_between(world_relation, self._world_of)
                           & _dense_between(event_relation, self._event_of))
            self.entries = int(np.count_nonzero(self._dense))
            return
        self._n_old = world_relation.n_worlds
        runs = {} if runs is None else runs
        if id(world_relation) not in runs:
            runs[id(world_relation)] = _SuccessorRuns.of(world_relation)
        self._successors = runs[id(world_relation)]
        self._event_relation = event_relation
        self._row_counts = np.zeros(len(self._world_of), dtype=np.int64)
        # A small product keeps its batches and visits for build, a large one makes them again.
        small = len(self._world_of) <= _CHUNK
        self._kept: list[tuple[_Batch, list[_Visit]]] | None = [] if small else None
        kept_visits = 0
        for batch in self._batches():
            visits: Iterable[_Visit] = self._visits(batch, batch.runs)
            kept_visits += int(batch.runs.sum())
            if self._kept is not None and kept_visits <= _CHUNK:
                visits = list(visits)
                self._kept.append((batch, visits))
            else:
                self._kept = None
            for positions, counts, begin, end in visits:
                self._row_counts[batch.sources[positions]] = _segment_sums(end - begin, counts)
        self.entries = int(self._row_counts.sum())

    def _batches(self) -> Iterator[_Batch]:
        world_of, event_of = self._world_of, self._event_of
        n_new, n_old, relation = len(world_of), self._n_old, self._event_relation
        partition = isinstance(relation, Partition)
        group_of = relation.labels[event_of] if partition else event_of
        n_groups = relation.n_blocks if partition else relation.n_worlds
        by_group = np.argsort(group_of, kind="stable")  # each group's new worlds, in order
        per_group = np.bincount(group_of, minlength=n_groups)
        group_start = np.cumsum(per_group) - per_group
        if partition:  # a block's targets are its own new worlds
            target_sizes = per_group
        else:
            indptr, indices = relation.compressed()
            degrees = np.diff(indptr)
            target_sizes = _segment_sums(per_group[indices], degrees)
        active = np.flatnonzero(per_group)
        for groups in _chunks(active, per_group[active] + target_sizes[active]):
            counts = per_group[groups]
            sources = by_group[_ranges(group_start[groups], counts)]
            group = np.repeat(np.arange(groups.size), counts)
            if partition:
                targets, owner = sources, group
            else:
                successor = indices[_ranges(indptr[groups], degrees[groups])]
                found = by_group[_ranges(group_start[successor], per_group[successor])]
                pair_group = np.repeat(np.arange(groups.size), degrees[groups])
                merged = np.repeat(pair_group, per_group[successor]) * n_new + found
                merged.sort()
                owner = np.repeat(np.arange(groups.size), target_sizes[groups])
                targets = merged - owner * n_new
            keys = owner * n_old + world_of[targets]
            runs = self._runs_of(sources)
            table = None
            if groups.size * n_old <= min(16 * int(runs.sum()), _CHUNK):  # cheaper than search
                table = np.zeros(groups.size * n_old + 1, dtype=np.int64)
                np.cumsum(np.bincount(keys, minlength=groups.size * n_old), out=table[1:])
            yield _Batch(sources, group, runs, targets, keys, table)

    def _runs_of(self, sources: np.ndarray) -> np.ndarray:
        """How many runs of successors each of the new worlds ``sources`` has."""
        worlds = self._world_of[sources]
        return self._successors.high[worlds] - self._successors.low[worlds]

    def _visits(self, batch: _Batch, weights: np.ndarray) -> Iterator[_Visit]:
        """The batch's sources chunk by chunk of about ``_CHUNK`` total weight (``_Visit``)."""
        successors = self._successors
        for positions in _chunks(np.arange(batch.sources.size), weights):
            worlds = self._world_of[batch.sources[positions]]
            runs = batch.runs[positions]
            visited = _ranges(successors.low[worlds], runs)
            first = np.repeat(batch.group[positions], runs) * self._n_old
            first += successors.first[visited]
            yield (positions, runs, batch.below(first),
                   batch.below(first + successors.size[visited]))

    def build(self) -> Relation:
        if self._keys is not None:
            return Partition(self._keys)
        if self._dense is not None:
            indptr = np.zeros(len(self._world_of) + 1, dtype=np.int64)
            np.cumsum(np.count_nonzero(self._dense, axis=1), out=indptr[1:])
            return SparseRelation.from_canonical_rows(indptr, np.nonzero(self._dense)[1],
                                                      len(self._world_of))
        n_new = len(self._world_of)
        rows = self._row_counts
        indptr = np.zeros(n_new + 1, dtype=np.int64)
        np.cumsum(rows, out=indptr[1:])
        index_type = np.int32 if max(n_new, self.entries) < 2**31 else np.int64
        columns = np.empty(self.entries, dtype=index_type)
        work: Iterable[tuple[_Batch, Iterable[_Visit]]] = self._kept or []
        if self._kept is None or self.entries > _CHUNK:  # chunks bounded by entries as well
            work = ((batch, self._visits(batch, batch.runs + rows[batch.sources]))
                    for batch in self._batches())
        for batch, visits in work:
            for positions, _, begin, end in visits:
                picked = batch.targets[_ranges(begin, end - begin)]
                sources = batch.sources[positions]
                if np.all(np.diff(sources) == 1):  # consecutive rows: one slice
                    columns[indptr[sources[0]]:indptr[sources[-1] + 1]] = picked
                else:
                    columns[_ranges(indptr[sources], rows[sources])] = picked
        return SparseRelation.from_rows(indptr, columns, n_new)


def _dense_between(relation: Relation, index: np.ndarray) -> np.ndarray:
    """The boolean matrix ``M[k, j]``: ``index[k]`` relates to ``index[j]``."""
    if isinstance(relation, Partition):
        labels = relation.labels[index]
        return labels[:, None] == labels[None, :]
    return relation.to_dense()[index[:, None], index]  # (np.ix_ costs more on small arrays)


def _segment_sums(values: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """The sums of consecutive segments of ``values``, ``lengths`` long each (empty ones 0)."""
    running = np.zeros(values.size + 1, dtype=np.int64)
    np.cumsum(values, out=running[1:])
    ends = np.cumsum(lengths)
    return running[ends] - running[ends - lengths]


def relation_product(
    world_relation: Relation,
    event_relation: Relation,
    world_of: np.ndarray,
    event_of: np.ndarray,
) -> Relation:
    """The relation (w, e) R (v, f) iff w R v and e R f over the surviving pairs (w, e) =
    (``world_of[k]``, ``event_of[k]``), ordered by world: the partition of (block of w, block
    of e) pairs for two partitions, else a sparse relation with sorted rows."""
    return _RelationProduct(world_relation, event_relation, world_of, event_of).build()


def product_atoms(model: KripkeModel, event_model: EventModel) -> tuple[str, ...]:
    """The product's atoms: the model's, then the atoms only postconditions assign, sorted."""
    return model.atoms + tuple(atom for atom in sorted(event_model.changed_atoms())
                               if atom not in model.atoms)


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
    atoms = product_atoms(model, event_model)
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
