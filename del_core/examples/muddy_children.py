"""Muddy children: n children, some with mud on their foreheads, each seeing every forehead but
their own.

The father announces "at least one of you is muddy" and then asks, round after round, "do you
know whether you are muddy?". As long as nobody knows, the answer "nobody knows" is itself a
public announcement. With k muddy children, nobody knows during the first k - 1 rounds, and after
exactly k - 1 rounds of "nobody knows" every muddy child knows it is muddy.

The model (the interpreted-systems style of the puzzle):

- worlds: the 2^n assignments of mud, named ``w`` + one bit per child (``w110``: c0 and c1 are
  muddy), in binary order (world index i is the number the bits spell);
- agents ``c0`` .. ``c{n-1}``, atoms ``m0`` .. ``m{n-1}`` (``m_i``: child i is muddy);
- child i's knowledge is a partition: two worlds look alike to c_i exactly when they differ at
  most in bit i.

The formulas: the father's announcement ``m0 | m1 | ...`` (:func:`at_least_one_muddy`), "nobody
knows" ``!Kw_c0 m0 & !Kw_c1 m1 & ...`` (:func:`nobody_knows`) and "every muddy child knows"
``K_c0 m0 & K_c1 m1`` (:func:`muddy_children_know`).

>>> rounds = list(protocol(3, muddy="110"))
>>> len(rounds)
2
>>> [model.n_worlds for model in rounds]
[7, 4]
>>> rounds[-1].check(muddy_children_know("110", 3)), rounds[0].check(nobody_knows(3))
(True, True)
>>> str(nobody_knows(3))
'!Kw_c0 m0 & !Kw_c1 m1 & !Kw_c2 m2'

The same puzzle as a knowledge structure (the symbolic backend, ``pip install
'epiplan[symbolic]'``): vocabulary ``m0`` .. ``m{n-1}``, law ``true``, child i observing every
atom but ``m_i`` (:func:`knowledge_structure`, :func:`symbolic_protocol`); it scales to n = 100
children, where the explicit model would need 2^100 worlds.

>>> rounds = list(symbolic_protocol(40, muddy=range(3)))
>>> len(rounds), rounds[-1].check(muddy_children_know(range(3), 40))
(3, True)
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING

import numpy as np

from del_core.budget import check_worlds
from del_core.errors import ModelError, UpdateError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.update import announce
from del_core.syntax.formula import And, Atom, Formula, Knows, KnowsWhether, Not, Or

if TYPE_CHECKING:
    from del_core.symbolic.structures import KnowledgeStructure

__all__ = [
    "child",
    "muddy_atom",
    "world_name",
    "muddy_set",
    "initial_model",
    "at_least_one_muddy",
    "nobody_knows",
    "muddy_children_know",
    "protocol",
    "knowledge_structure",
    "symbolic_protocol",
]

Muddy = Iterable[int] | str | None


def child(index: int) -> str:
    """The agent name of child ``index``: ``c0``, ``c1``, ...

    >>> child(2)
    'c2'
    """
    return f"c{index}"


def muddy_atom(index: int) -> Atom:
    """The atom ``m{index}``: child ``index`` is muddy.

    >>> muddy_atom(0)
    Atom('m0')
    """
    return Atom(f"m{index}")


def _check_size(n: int) -> None:
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ModelError(f"muddy children: the number of children must be a positive integer, "
                         f"got {n!r}")


def muddy_set(muddy: Muddy, n: int) -> frozenset[int]:
    """The muddy children as a set of indices, from indices or a bit string (``"110"``: c0 and
    c1); ``None`` means every child is muddy.

    >>> sorted(muddy_set("011", 3)), sorted(muddy_set([2, 0], 3)), sorted(muddy_set(None, 2))
    ([1, 2], [0, 2], [0, 1])
    """
    _check_size(n)
    if muddy is None:
        return frozenset(range(n))
    if isinstance(muddy, str):
        if len(muddy) != n or set(muddy) - {"0", "1"}:
            raise ModelError(f"muddy children: {muddy!r} is not a string of {n} bits")
        return frozenset(i for i, bit in enumerate(muddy) if bit == "1")
    indices = frozenset(muddy)
    outside = sorted(i for i in indices if not (isinstance(i, int) and 0 <= i < n))
    if outside:
        raise ModelError(f"muddy children: no child {outside[0]!r} among c0..c{n - 1}")
    return indices


def world_name(muddy: Muddy, n: int) -> str:
    """The name of the world where exactly the given children are muddy.

    >>> world_name([0, 1], 3), world_name("001", 3)
    ('w110', 'w001')
    """
    chosen = muddy_set(muddy, n)
    return "w" + "".join("1" if i in chosen else "0" for i in range(n))


def _world_index(chosen: frozenset[int], n: int) -> int:
    return sum(1 << (n - 1 - i) for i in chosen)


def initial_model(n: int, muddy: Muddy = None) -> KripkeModel:
    """The model before the father speaks: 2^n worlds, child i's partition ignores bit i,
    pointed at the world where exactly ``muddy`` are muddy (default: every child).

    Built without a loop over worlds (n = 18, 262,144 worlds, in a fraction of a second).

    >>> model = initial_model(3, muddy="110")
    >>> model.n_worlds, model.world_names[model.designated[0]], model.knowledge["c2"]
    (8, 'w110', Partition(blocks=[[0, 1], [2, 3], [4, 5], [6, 7]]))
    """
    chosen = muddy_set(muddy, n)
    check_worlds(2 ** n, f"muddy children (n = {n})")
    worlds = np.arange(1 << n, dtype=np.int64)
    shifts = n - 1 - np.arange(n)
    valuation = ((worlds[:, None] >> shifts) & 1).astype(bool)
    characters = np.empty((len(worlds), n + 1), dtype=np.uint8)
    characters[:, 0] = ord("w")
    characters[:, 1:] = valuation.view(np.uint8) + ord("0")
    names = characters.view(f"S{n + 1}").ravel().astype(f"U{n + 1}").tolist()
    knowledge = {child(i): Partition(worlds & ~(1 << int(shifts[i]))) for i in range(n)}
    return KripkeModel(
        agents=tuple(child(i) for i in range(n)),
        world_names=tuple(names),
        atoms=tuple(muddy_atom(i).name for i in range(n)),
        valuation=valuation,
        knowledge=knowledge,
        designated=(_world_index(chosen, n),),
    )


def _conjunction(parts: list[Formula]) -> Formula:
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def at_least_one_muddy(n: int) -> Formula:
    """The father's announcement: ``m0 | m1 | ... | m{n-1}``.

    >>> str(at_least_one_muddy(3))
    'm0 | m1 | m2'
    """
    _check_size(n)
    atoms = [muddy_atom(i) for i in range(n)]
    return atoms[0] if n == 1 else Or(tuple(atoms))


def nobody_knows(n: int) -> Formula:
    """No child knows whether it is muddy: ``!Kw_c0 m0 & ... & !Kw_c{n-1} m{n-1}``."""
    _check_size(n)
    return _conjunction([Not(KnowsWhether(child(i), muddy_atom(i))) for i in range(n)])


def muddy_children_know(muddy: Muddy, n: int) -> Formula:
    """Every muddy child knows it is muddy: ``K_ci mi`` for each muddy child i.

    >>> str(muddy_children_know("101", 3))
    'K_c0 m0 & K_c2 m2'
    """
    chosen = sorted(muddy_set(muddy, n))
    if not chosen:
        raise ModelError("muddy children: with no muddy child there is nobody to know")
    return _conjunction([Knows(child(i), muddy_atom(i)) for i in chosen])


def protocol(n: int, muddy: Muddy = None) -> Iterator[KripkeModel]:
    """The models round by round: first the model after the father's announcement (round 0),
    then the model after each public "nobody knows" (rounds 1, 2, ...), as long as nobody
    knows. With k muddy children it yields k models, and in the last one every muddy child
    knows (``muddy_children_know``) while in every earlier one nobody does.

    >>> [sorted(model.world_names) == sorted(set(model.world_names))
    ...  for model in protocol(2, muddy="11")]
    [True, True]
    """
    chosen = muddy_set(muddy, n)
    if not chosen:
        raise ModelError("muddy children: the father's announcement is false when no child "
                         "is muddy")
    nobody = nobody_knows(n)
    model = announce(initial_model(n, chosen), at_least_one_muddy(n))
    while True:
        yield model
        try:
            model = announce(model, nobody)
        except UpdateError:  # somebody knows: "nobody knows" cannot be announced
            return


def knowledge_structure(n: int, muddy: Muddy = None) -> KnowledgeStructure:
    """The model before the father speaks, as a knowledge structure: vocabulary
    ``m0`` .. ``m{n-1}``, law ``true``, child i observing every atom but ``m_i``, the actual
    state the one where exactly ``muddy`` are muddy (default: every child).

    >>> structure = knowledge_structure(3, muddy="110")
    >>> structure.n_worlds, structure.observables["c0"], structure.check("K_c0 m1")
    (8, ('m1', 'm2'), True)
    """
    from del_core.symbolic.structures import KnowledgeStructure

    chosen = muddy_set(muddy, n)
    atoms = [muddy_atom(i).name for i in range(n)]
    observables = {child(i): [a for k, a in enumerate(atoms) if k != i] for i in range(n)}
    return KnowledgeStructure(atoms, "true", observables, actual=[atoms[i] for i in chosen])


def symbolic_protocol(n: int, muddy: Muddy = None) -> Iterator[KnowledgeStructure]:
    """:func:`protocol` on knowledge structures: the structure after the father's
    announcement, then after each public "nobody knows", as long as nobody knows."""
    from del_core.symbolic.transformers import announce as announce_symbolically

    chosen = muddy_set(muddy, n)
    if not chosen:
        raise ModelError("muddy children: the father's announcement is false when no child "
                         "is muddy")
    nobody = nobody_knows(n)
    structure = announce_symbolically(knowledge_structure(n, chosen), at_least_one_muddy(n))
    while True:
        yield structure
        try:
            structure = announce_symbolically(structure, nobody)
        except UpdateError:
            return
