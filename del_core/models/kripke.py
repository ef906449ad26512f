"""Pointed Kripke models: worlds 0..n-1 with names, a read-only valuation matrix, per-agent
knowledge and belief relations, and designated worlds.

>>> import numpy as np
>>> from del_core.models.relations import Partition
>>> model = KripkeModel(
...     agents=("a",),
...     world_names=("w0", "w1"),
...     atoms=("p",),
...     valuation=np.array([[True], [False]]),
...     knowledge={"a": Partition.total(2)},
...     designated=(0,),
... )
>>> model.atom_extension("p").tolist(), model.atom_extension("q").tolist()
([True, False], [False, False])
>>> model.belief_relation("a") is model.knowledge["a"]
True
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from del_core.errors import ModelError, UnknownAgentError
from del_core.messages import listed, quoted
from del_core.models.relations import Relation, as_relation, check_relations, readonly

__all__ = ["KripkeModel"]


def _frozen_mapping(mapping: Mapping[str, Relation] | None) -> Mapping[str, Relation]:
    return MappingProxyType({agent: as_relation(rel) for agent, rel in (mapping or {}).items()})


@dataclass(frozen=True, eq=False)
class KripkeModel:
    """A (multi-)pointed Kripke model.

    A model with no designated world is allowed as an intermediate value (the full product of an
    update, for example); checking a formula "at the designated worlds" of it is an error.

    ``valuation[w, k]`` is whether atom ``atoms[k]`` (a valuation key such as ``p``,
    ``track(A1,p11_2)`` or ``A1@A2``) holds at world w. ``knowledge[a]`` is the relation ``K_a``
    quantifies over; ``belief[a]``, where given, the one ``B_a`` and ``CB`` quantify over (an
    agent missing there believes by its knowledge relation). The model is immutable: arrays are
    read-only and updates build new models.
    """

    agents: tuple[str, ...]
    world_names: tuple[str, ...]
    atoms: tuple[str, ...]
    valuation: np.ndarray
    knowledge: Mapping[str, Relation]
    designated: tuple[int, ...]
    belief: Mapping[str, Relation] = field(default_factory=dict)
    _atom_index: Mapping[str, int] = field(init=False, repr=False)
    _world_index: Mapping[str, int] | None = field(init=False, repr=False)

    def __post_init__(self) -> None:
        agents = tuple(self.agents)
        names = tuple(self.world_names)
        atoms = tuple(self.atoms)
        raw = np.asarray(self.valuation)
        if raw.dtype.kind not in "biuf":
            raise ModelError(f"valuation: truth values (booleans or 0/1), not {raw.dtype}")
        if raw.size != len(names) * len(atoms):
            raise ModelError(f"valuation: {len(names)} worlds x {len(atoms)} atoms, not shape "
                             f"{raw.shape}")
        valuation = readonly(np.array(raw, dtype=bool, copy=True).reshape(len(names), len(atoms)))
        knowledge = _frozen_mapping(self.knowledge)
        belief = _frozen_mapping(self.belief)
        designated = tuple(int(w) for w in self.designated)
        n = len(names)
        if len(set(agents)) != len(agents):
            raise ModelError("duplicate agent names")
        if len(set(names)) != n:
            raise ModelError("duplicate world names")
        if len(set(atoms)) != len(atoms):
            raise ModelError("duplicate atoms")
        check_relations(agents, knowledge, belief, n, "worlds")
        if any(not 0 <= w < n for w in designated):
            raise ModelError("designated world out of range")
        object.__setattr__(self, "agents", agents)
        object.__setattr__(self, "world_names", names)
        object.__setattr__(self, "atoms", atoms)
        object.__setattr__(self, "valuation", valuation)
        object.__setattr__(self, "knowledge", knowledge)
        object.__setattr__(self, "belief", belief)
        object.__setattr__(self, "designated", tuple(sorted(set(designated))))
        atom_index = {a: k for k, a in enumerate(atoms)}
        object.__setattr__(self, "_atom_index", MappingProxyType(atom_index))
        object.__setattr__(self, "_world_index", None)  # built on first lookup by name

    # -- sizes and lookups ------------------------------------------------------------------

    @property
    def n_worlds(self) -> int:
        return len(self.world_names)

    @property
    def size(self) -> int:
        """The model's size as every representation reports it: here its worlds (a knowledge
        or belief structure reports the states its law allows)."""
        return self.n_worlds

    def world(self, world: int | str) -> int:
        """The index of a world given by name or by index (a ``ModelError`` if there is none).

        >>> import numpy as np
        >>> from del_core.models.relations import Partition
        >>> model = KripkeModel(("a",), ("w0", "w1"), (), np.zeros((2, 0)),
        ...                     {"a": Partition.total(2)}, designated=(0,))
        >>> model.world("w1"), model.world(0)
        (1, 0)
        """
        if isinstance(world, str):
            if self._world_index is None:
                index = {w: k for k, w in enumerate(self.world_names)}
                object.__setattr__(self, "_world_index", MappingProxyType(index))
            try:
                return self._world_index[world]
            except KeyError:
                raise ModelError(f"unknown world {quoted(world)}") from None
        if isinstance(world, numbers.Integral) and not isinstance(world, bool):
            if 0 <= int(world) < self.n_worlds:
                return int(world)
            raise ModelError(f"world index {int(world)} out of range: the model has "
                             f"{self.n_worlds} worlds")
        raise TypeError(f"a world is an index or a name, not {type(world).__name__}")

    def atom_extension(self, key: str) -> np.ndarray:
        """The worlds where the atom with valuation key ``key`` holds (false everywhere if the
        model never mentions it)."""
        column = self._atom_index.get(key)
        if column is None:
            return np.zeros(self.n_worlds, dtype=bool)
        return self.valuation[:, column]

    def true_atoms(self, world: int) -> tuple[str, ...]:
        """The atoms true at ``world``, in the model's atom order."""
        return tuple(a for a, v in zip(self.atoms, self.valuation[world], strict=True) if v)

    def knowledge_relation(self, agent: str) -> Relation:
        """The relation ``K_agent`` quantifies over."""
        try:
            return self.knowledge[agent]
        except KeyError:
            raise UnknownAgentError(f"unknown agent {quoted(agent)} (the model's agents: "
                                    f"{listed(self.agents)})") from None

    def belief_relation(self, agent: str) -> Relation:
        """The relation ``B_agent`` quantifies over (its knowledge relation unless given)."""
        relation = self.belief.get(agent)
        return relation if relation is not None else self.knowledge_relation(agent)

    @property
    def designated_mask(self) -> np.ndarray:
        """A boolean array over worlds marking the designated ones."""
        mask = np.zeros(self.n_worlds, dtype=bool)
        mask[list(self.designated)] = True
        return mask

    # -- derived models ---------------------------------------------------------------------

    def restrict(self, keep: np.ndarray | Iterable[int], designated: Iterable[int] | None = None
                 ) -> KripkeModel:
        """The sub-model on the worlds ``keep`` (indices or a boolean mask), keeping names.

        Designated worlds outside ``keep`` are dropped unless ``designated`` (old indices) is
        given; the result may be left with no designated world."""
        keep_array = np.asarray(list(keep) if not isinstance(keep, np.ndarray) else keep)
        index = np.flatnonzero(keep_array) if keep_array.dtype == bool else keep_array.astype(
            np.int64)
        position = np.full(self.n_worlds, -1, dtype=np.int64)
        position[index] = np.arange(len(index))
        wanted = self.designated if designated is None else tuple(designated)
        new_designated = tuple(int(position[w]) for w in wanted if position[w] >= 0)
        return KripkeModel(
            agents=self.agents,
            world_names=tuple(self.world_names[w] for w in index),
            atoms=self.atoms,
            valuation=self.valuation[index],
            knowledge={a: r.restrict(index) for a, r in self.knowledge.items()},
            belief={a: r.restrict(index) for a, r in self.belief.items()},
            designated=new_designated,
        )

    def with_designated(self, designated: Iterable[int | str]) -> KripkeModel:
        """The same model pointed at other worlds (indices or names)."""
        worlds = tuple(self.world(w) if isinstance(w, str) else int(w) for w in designated)
        return KripkeModel(self.agents, self.world_names, self.atoms, self.valuation,
                           self.knowledge, worlds, self.belief)

    # -- checking (facades over del_core.semantics) -----------------------------------------

    def check(self, formula: object) -> bool:
        """Whether the formula (a Formula or its text) holds at every designated world."""
        from del_core.semantics.checker import check

        return check(self, formula)

    def holds_at(self, world: int | str, formula: object) -> bool:
        """Whether the formula holds at one world (index or name)."""
        from del_core.semantics.checker import holds_at

        return holds_at(self, world, formula)

    def worlds_where(self, formula: object) -> tuple[str, ...]:
        """The names of the worlds where the formula holds, in world order."""
        from del_core.semantics.checker import worlds_where

        return worlds_where(self, formula)

    # -- value semantics --------------------------------------------------------------------

    def _canonical_valuation(self) -> dict[str, bytes]:
        return {a: np.packbits(self.valuation[:, k]).tobytes() for k, a in enumerate(self.atoms)
                if self.valuation[:, k].any()}

    def __eq__(self, other: object) -> bool:
        """Equal when agents, world names (in order), true atoms per world, every relation and
        the designated worlds agree; atom order and never-true atoms do not matter."""
        if not isinstance(other, KripkeModel):
            return NotImplemented
        return (
            self.agents == other.agents
            and self.world_names == other.world_names
            and self.designated == other.designated
            and self._canonical_valuation() == other._canonical_valuation()
            and all(self.knowledge[a] == other.knowledge[a] for a in self.agents)
            and all(self.belief_relation(a) == other.belief_relation(a) for a in self.agents)
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        pointed = [self.world_names[w] for w in self.designated]
        return (f"KripkeModel(agents={list(self.agents)}, worlds={self.n_worlds}, "
                f"atoms={len(self.atoms)}, designated={pointed})")

    def _repr_svg_(self) -> str | None:
        """The picture a notebook shows (``del_core.render.svg``; None when it cannot be
        drawn here, and the notebook shows the text instead)."""
        from del_core.render import svg

        return svg(self)

    def _repr_mimebundle_(self, include: object = None, exclude: object = None
                          ) -> dict[str, str]:
        """The picture and the text, for notebooks and other rich displays."""
        bundle = {"text/plain": repr(self)}
        picture = self._repr_svg_()
        if picture is not None:
            bundle["image/svg+xml"] = picture
        return bundle
