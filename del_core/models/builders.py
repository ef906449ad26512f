"""Builders for the Kripke models users otherwise write by hand.

- ``from_observations``: the interpreted-systems style. Worlds are valuations over a list of
  atoms (all 2^n of them, or a given subset) and agent a cannot tell two worlds apart when they
  agree on every atom a observes: ``w ~_a v`` iff ``V(w)(p) = V(v)(p)`` for every observed p.
  Vectorised (one ``np.unique`` over packed observed bits per agent), so 2^16 or 2^18 worlds
  build in a fraction of a second.
- ``from_indistinguishability``: a small hand-made model from a list of worlds, their true atoms
  and a function saying whether an agent can tell two worlds apart. It calls the function for
  every ordered pair of worlds and agent, so it is meant for models of up to a few hundred
  worlds.

Muddy children with three children, child i seeing every forehead but its own:

>>> atoms = ["m0", "m1", "m2"]
>>> sees = {f"c{i}": [m for j, m in enumerate(atoms) if j != i] for i in range(3)}
>>> model = from_observations(sees, atoms, actual="w110")
>>> model.world_names[:3], model.designated
(('w000', 'w001', 'w010'), (6,))
>>> model.knowledge["c0"]
Partition(blocks=[[0, 4], [1, 5], [2, 6], [3, 7]])
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence

import numpy as np

from del_core.budget import MAX_WORLDS, check_worlds
from del_core.errors import DelError, ModelError
from del_core.models.frames import equivalence_partition
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.syntax.formula import is_name
from del_core.syntax.parser import atom_key

__all__ = ["from_observations", "from_indistinguishability", "MAX_OBSERVATION_ATOMS"]

#: ``from_observations`` enumerates at most 2^MAX_OBSERVATION_ATOMS worlds by itself (the world
#: budget of ``del_core.budget``); beyond that, pass the worlds wanted.
MAX_OBSERVATION_ATOMS = MAX_WORLDS.bit_length() - 1


def _atom_key(text: str, where: str) -> str:
    """The valuation key of an atom's text (``A2 @ A1`` -> ``A1@A2``), errors naming ``where``."""
    if not isinstance(text, str):
        raise ModelError(f"{where}: expected an atom (a string), got {text!r}")
    try:
        return atom_key(text)
    except DelError as error:
        raise ModelError(f"{where}: {text!r} is not an atom: {error}") from None


def _check_agents(agents: Iterable[str]) -> tuple[str, ...]:
    result = tuple(agents)
    for agent in result:
        if not (isinstance(agent, str) and is_name(agent)):
            raise ModelError(f"invalid agent name {agent!r} (names are [A-Za-z][A-Za-z0-9_]*)")
    if len(set(result)) != len(result):
        raise ModelError(f"duplicate agents in {list(result)}")
    return result


def _all_valuations(n_atoms: int) -> np.ndarray:
    """Every valuation over n atoms, in binary order with the first atom as the highest bit."""
    check_worlds(2 ** n_atoms, f"from_observations over {n_atoms} atoms (pass worlds= "
                 "explicitly)")
    shifts = np.arange(n_atoms - 1, -1, -1, dtype=np.int64)
    return ((np.arange(2 ** n_atoms, dtype=np.int64)[:, None] >> shifts) & 1).astype(bool)


def _given_valuations(worlds: np.ndarray | Iterable[Iterable[str]], atoms: Sequence[str]
                      ) -> np.ndarray:
    """A boolean matrix (worlds x atoms) from a matrix or from collections of true atoms."""
    if isinstance(worlds, np.ndarray):
        matrix = np.asarray(worlds)
        if matrix.ndim != 2 or matrix.shape[1] != len(atoms):
            raise ModelError(f"worlds: expected a boolean matrix with {len(atoms)} columns (one "
                             f"per atom), got shape {matrix.shape}")
        return matrix.astype(bool)
    column = {atom: k for k, atom in enumerate(atoms)}
    rows: list[np.ndarray] = []
    for position, true_atoms in enumerate(worlds):
        if isinstance(true_atoms, str):
            raise ModelError(f"worlds[{position}]: expected a collection of atoms, got the "
                             f"string {true_atoms!r}")
        row = np.zeros(len(atoms), dtype=bool)
        for atom in true_atoms:
            key = _atom_key(atom, f"worlds[{position}]")
            if key not in column:
                raise ModelError(f"worlds[{position}]: {atom!r} is not one of the atoms")
            row[column[key]] = True
        rows.append(row)
    return np.array(rows, dtype=bool).reshape(len(rows), len(atoms))


def _bit_names(valuation: np.ndarray) -> tuple[str, ...]:
    """World names ``w`` followed by one bit per atom (``w110``)."""
    n_worlds, n_atoms = valuation.shape
    if n_atoms == 0:
        return ("w",) * n_worlds
    digits = np.where(valuation, ord("1"), ord("0")).astype(np.uint8)
    bits = digits.view(f"S{n_atoms}").reshape(n_worlds).astype(str)
    return tuple(np.char.add("w", bits).tolist())


def _observation_labels(valuation: np.ndarray, columns: np.ndarray) -> np.ndarray:
    """One label per world, equal exactly when the worlds agree on the given columns."""
    observed = valuation[:, columns]
    if columns.size == 0:
        return np.zeros(valuation.shape[0], dtype=np.int64)
    if columns.size <= 62:
        return observed.astype(np.int64) @ (np.int64(1) << np.arange(columns.size,
                                                                        dtype=np.int64))
    return np.unique(observed, axis=0, return_inverse=True)[1].reshape(-1)


def from_observations(
    agents_observe: Mapping[str, Iterable[str]],
    atoms: Sequence[str],
    *,
    worlds: np.ndarray | Iterable[Iterable[str]] | None = None,
    actual: str | Iterable[str] | None = None,
    names: Sequence[str] | None = None,
) -> KripkeModel:
    """The S5 model in which each agent knows exactly the atoms it observes.

    Worlds are valuations over ``atoms`` (the keys of any atom form: ``p``,
    ``track(A1,p11_2)``, ``A1@A2``): all 2^n of them in binary order (the first atom is the
    highest bit), or the given ``worlds``, a boolean matrix (worlds x atoms) or collections of
    the atoms true in each world. Agent a's relation is the partition ``w ~_a v`` iff w and v
    agree on every atom in ``agents_observe[a]``. Worlds are named ``w`` and their bits
    (``w110``) unless ``names`` are given. ``actual`` is the designated world, by name or as
    the collection of atoms true there; without it every world is designated.

    >>> model = from_observations({"a": ["p"], "b": []}, ["p", "q"], actual={"p"})
    >>> model.world_names, model.designated
    (('w00', 'w01', 'w10', 'w11'), (2,))
    >>> model.knowledge["a"], model.knowledge["b"].n_blocks
    (Partition(blocks=[[0, 1], [2, 3]]), 1)
    """
    agents = _check_agents(agents_observe)
    keys = tuple(_atom_key(atom, f"atoms[{k}]") for k, atom in enumerate(atoms))
    if len(set(keys)) != len(keys):
        raise ModelError(f"duplicate atoms in {list(keys)}")
    column = {atom: k for k, atom in enumerate(keys)}
    valuation = _all_valuations(len(keys)) if worlds is None else _given_valuations(worlds, keys)
    if worlds is not None and np.unique(valuation, axis=0).shape[0] != valuation.shape[0]:
        raise ModelError("worlds: two worlds have the same valuation")
    world_names = _bit_names(valuation) if names is None else tuple(names)
    if len(world_names) != valuation.shape[0]:
        raise ModelError(f"names: {len(world_names)} names for {valuation.shape[0]} worlds")
    knowledge: dict[str, Relation] = {}
    for agent in agents:
        observed = []
        for atom in agents_observe[agent]:
            key = _atom_key(atom, f"agent {agent!r}")
            if key not in column:
                raise ModelError(f"agent {agent!r} observes {atom!r}, which is not one of the "
                                 f"atoms {list(keys)}")
            observed.append(column[key])
        knowledge[agent] = Partition(_observation_labels(valuation, np.array(observed,
                                                                              dtype=np.int64)))
    if actual is None:
        designated = tuple(range(len(world_names)))
    elif isinstance(actual, str):
        if actual not in world_names:
            raise ModelError(f"actual: unknown world {actual!r}")
        designated = (world_names.index(actual),)
    else:
        wanted = _given_valuations([actual], keys)[0]
        found = np.flatnonzero((valuation == wanted).all(axis=1))
        if found.size == 0:
            raise ModelError(f"actual: no world has exactly the atoms {sorted(actual)} true")
        designated = (int(found[0]),)
    return KripkeModel(agents=agents, world_names=world_names, atoms=keys, valuation=valuation,
                       knowledge=knowledge, designated=designated)


def _relation_from_test(test: Callable[[str, str, str], object], agent: str,
                        worlds: Sequence[str]) -> Relation:
    """The relation {(w, v) | test(agent, w, v)}, as a partition when it is an equivalence."""
    pairs = [(i, j) for i, w in enumerate(worlds) for j, v in enumerate(worlds)
             if test(agent, w, v)]
    relation = SparseRelation.from_edges(pairs, len(worlds))
    partition = equivalence_partition(relation)
    return relation if partition is None else partition


def from_indistinguishability(
    worlds: Sequence[str],
    valuation: Mapping[str, Iterable[str]],
    agents: Sequence[str],
    same: Callable[[str, str, str], object],
    *,
    believes: Callable[[str, str, str], object] | None = None,
    designated: str | Iterable[str] | None = None,
) -> KripkeModel:
    """A small model from its worlds, their true atoms and who can tell which worlds apart.

    ``same(agent, w, v)`` says whether, at world w, the agent considers v possible (w R_a v);
    the knowledge relation is stored as a partition when it comes out an equivalence, else as
    a sparse relation. ``believes(agent, w, v)``, if given, defines the belief relations the
    same way. ``valuation[w]`` lists the atoms true at w (worlds missing from it have none).
    ``designated`` names the actual world(s); without it every world is designated. The
    functions are called for every ordered pair of worlds and every agent (|W|² calls each):
    use this for hand-made models, ``from_observations`` or the relation classes for large
    ones.

    >>> model = from_indistinguishability(
    ...     ["sun", "rain"], {"sun": ["dry"]}, ["a", "b"],
    ...     same=lambda agent, w, v: agent == "b" or w == v,
    ...     designated="sun")
    >>> model.knowledge["a"], model.knowledge["b"]
    (Partition(blocks=[[0], [1]]), Partition(blocks=[[0, 1]]))
    """
    names = tuple(worlds)
    for name in names:
        if not (isinstance(name, str) and name and not any(c.isspace() for c in name)):
            raise ModelError(f"invalid world name {name!r} (a world name is any non-empty "
                             "string without white space)")
    if len(set(names)) != len(names):
        raise ModelError(f"duplicate world names in {list(names)}")
    unknown = sorted(set(valuation) - set(names))
    if unknown:
        raise ModelError(f"valuation: unknown worlds {unknown}")
    members = _check_agents(agents)
    true_keys = {name: {_atom_key(atom, f"valuation[{name!r}]")
                        for atom in valuation.get(name, ())} for name in names}
    keys = tuple(sorted(set().union(*true_keys.values())))
    matrix = np.array([[key in true_keys[name] for key in keys] for name in names],
                      dtype=bool).reshape(len(names), len(keys))
    knowledge = {agent: _relation_from_test(same, agent, names) for agent in members}
    belief = {} if believes is None else {agent: _relation_from_test(believes, agent, names)
                                          for agent in members}
    if designated is None:
        chosen = tuple(range(len(names)))
    else:
        wanted = (designated,) if isinstance(designated, str) else tuple(designated)
        missing = [name for name in wanted if name not in names]
        if missing:
            raise ModelError(f"designated: unknown worlds {missing}")
        chosen = tuple(names.index(name) for name in wanted)
    return KripkeModel(agents=members, world_names=names, atoms=keys, valuation=matrix,
                       knowledge=knowledge, designated=chosen, belief=belief)
