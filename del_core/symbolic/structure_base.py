"""What knowledge and belief structures share (:class:`Structure`): the variables, the law, the
designated states and the separate belief relations, the states and their names, and the boxes
the symbolic checker asks for. The two kinds are :mod:`del_core.symbolic.structures`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from del_core.errors import ModelError, UnknownAgentError
from del_core.symbolic.manager import manager, primed
from del_core.syntax.formula import Formula

if TYPE_CHECKING:
    from dd.cudd import Function

__all__ = ["State", "Structure", "atom_keys_of", "unique_names"]

State = Mapping[str, bool]
"""A state: each variable of a structure and its value."""


def unique_names(names: Iterable[str], what: str) -> tuple[str, ...]:
    """The names, each a string listed once (else a ``ModelError`` that ``what`` begins)."""
    items = tuple(names)
    seen: set[str] = set()
    for name in items:
        if not isinstance(name, str):
            raise ModelError(f"{what}: {name!r} is not a string")
        if name in seen:
            raise ModelError(f"{what}: {name!r} listed twice")
        seen.add(name)
    return items


def atom_keys_of(atoms: Iterable[str], what: str) -> tuple[str, ...]:
    """The atoms' keys (``track(A1,p)`` in canonical form), each once (else a ``ModelError``)."""
    from del_core.syntax.parser import atom_key

    return unique_names((atom_key(atom) for atom in atoms), what)


@dataclass(frozen=True, eq=False)
class Structure:
    """What knowledge and belief structures share: the variables, the law, the designated
    states and the separate belief relations; the base of both, not built directly."""

    agents: tuple[str, ...]
    vocabulary: tuple[str, ...]
    hidden: tuple[str, ...]
    law: Function
    designated: Function
    belief: Mapping[str, Function]
    _cache: dict[Any, Any] = field(init=False, repr=False, default_factory=dict)
    _frame: dict[Any, Any] = field(init=False, repr=False, default_factory=dict)

    # -- sizes and states -------------------------------------------------------------------

    @property
    def atoms(self) -> tuple[str, ...]:
        """The vocabulary (the name Kripke models give their atoms)."""
        return self.vocabulary

    @property
    def variables(self) -> tuple[str, ...]:
        """The vocabulary, then the hidden variables."""
        return self.vocabulary + self.hidden

    @property
    def n_worlds(self) -> int:
        """How many states satisfy the law (exactly, however many variables)."""
        from del_core.symbolic.counting import count_states

        return count_states(self.law, self.variables)

    @property
    def size(self) -> int:
        """The structure's size as every representation reports it: the states its law allows
        (an explicit model reports its worlds)."""
        return self.n_worlds

    def states(self, function: Function | None = None) -> Iterator[dict[str, bool]]:
        """The states where ``function`` (default: the law) and the law hold, in binary order
        of their bits (vocabulary first); every state is listed, so keep it for small sets."""
        bdd = manager()
        chosen = self.law if function is None else self.law & function
        care = set(self.variables)
        order = self.variables
        found = sorted((tuple(state[name] for name in order), state)
                       for state in bdd.pick_iter(chosen, care_vars=care))
        for _, state in found:
            yield state

    def world_name(self, state: State) -> str:
        """``w`` and the vocabulary's bits, then ``.`` and the hidden bits if there are any."""
        name = "w" + "".join("1" if state.get(atom, False) else "0" for atom in self.vocabulary)
        if self.hidden:
            name += "." + "".join("1" if state.get(v, False) else "0" for v in self.hidden)
        return name

    def state_of(self, world: str | State | Iterable[str]) -> dict[str, bool]:
        """The state of a world given by name (``w110``), as a mapping, or as the atoms true
        there; a ``ModelError`` unless it satisfies the law."""
        if isinstance(world, str):
            state = self._state_from_name(world)
        elif isinstance(world, Mapping):
            state = {name: bool(world.get(name, False)) for name in self.variables}
        else:
            true = set(atom_keys_of(world, "state"))
            unknown = sorted(true - set(self.variables))
            if unknown:
                raise ModelError(f"state: {unknown[0]!r} is not in the vocabulary")
            state = {name: name in true for name in self.variables}
        if manager().let(state, self.law) != manager().true:
            raise ModelError(f"state {self.world_name(state)} does not satisfy the law")
        return state

    def _state_from_name(self, name: str) -> dict[str, bool]:
        visible, _, hidden = name[1:].partition(".")
        bits = visible + hidden
        wanted = len(self.vocabulary) + len(self.hidden)
        if (not name.startswith("w") or len(bits) != wanted or set(bits) - {"0", "1"}
                or bool(hidden) != bool(self.hidden)):
            shape = "w" + "b" * len(self.vocabulary) + ("." + "b" * len(self.hidden)
                                                        if self.hidden else "")
            raise ModelError(f"no such world {name!r}: worlds are named {shape} (one bit b per "
                             "variable)")
        return {variable: bit == "1" for variable, bit in zip(self.variables, bits, strict=True)}

    def designated_states(self) -> Iterator[dict[str, bool]]:
        """The designated states, in binary order (for small sets)."""
        return self.states(self.designated)

    # -- what the checker asks ---------------------------------------------------------------

    def _primes(self) -> dict[str, str]:
        return self._framed("primes", lambda: {v: primed(v) for v in self.variables})

    def _cached(self, key: object, build: Any) -> Any:
        """What this structure derives from its law (¬θ, θ' ∧ Ω_a), built once."""
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    def _framed(self, key: object, build: Any) -> Any:
        """What does not depend on the law (quantified variables, relations), built once and
        shared with the structures that announcements make from this one."""
        if key not in self._frame:
            self._frame[key] = build()
        return self._frame[key]

    def _with_law(self, law: Function, designated: Function) -> Structure:
        """This structure with another law and designated states (nothing re-validated: the
        law only shrinks), sharing the law-independent derivations."""
        copy = object.__new__(type(self))
        for name in self.__dataclass_fields__:
            object.__setattr__(copy, name, getattr(self, name))
        object.__setattr__(copy, "law", law)
        object.__setattr__(copy, "designated", designated)
        object.__setattr__(copy, "_cache", {})
        return copy

    def restricted(self, holds: Function) -> Structure:
        """The structure after publicly announcing a formula with extension ``holds``: the law
        becomes θ ∧ φ, the designated states those where φ holds (possibly none)."""
        return self._with_law(self.law & holds, self.designated & holds)

    def check_agent(self, agent: str) -> None:
        """An ``UnknownAgentError`` naming the agent unless the structure has it."""
        if agent not in self.agents:
            raise UnknownAgentError(f"unknown agent {agent!r} (the structure's agents: "
                                    f"{', '.join(self.agents)})")

    def relation_box(self, relation: Function, key: object, operand: Function) -> Function:
        """□φ over a relation Ω (BDD over the variables and their twins): ∀V'(θ' ∧ Ω → φ'),
        computed as ¬∃V'(θ' ∧ Ω ∧ ¬φ') with θ' ∧ Ω built once per ``key``."""
        from dd.cudd import and_exists

        bdd = manager()
        reach = self._cached(("reach", key),
                             lambda: bdd.let(self._primes(), self.law) & relation)
        twins = self._framed("twins", lambda: set(self._primes().values()))
        return ~and_exists(reach, bdd.let(self._primes(), ~operand), twins)

    def knows(self, agent: str, operand: Function) -> Function:
        """``K_a φ`` over the knowledge relation."""
        raise NotImplementedError

    def knows_whether(self, agent: str, operand: Function) -> Function:
        """``Kw_a φ`` = ``K_a φ | K_a !φ``."""
        return self.knows(agent, operand) | self.knows(agent, ~operand)

    def knows_whether_variable(self, agent: str, name: str) -> Function:
        """``Kw_a p`` for a variable p of the structure (``knows_whether`` unless a subclass
        knows a shortcut)."""
        return self.knows_whether(agent, manager().var(name))

    def believes(self, agent: str, operand: Function) -> Function:
        """``B_a φ``: over a's belief relation where it has one, else ``K_a φ``."""
        self.check_agent(agent)
        relation = self.belief.get(agent)
        if relation is None:
            return self.knows(agent, operand)
        return self.relation_box(relation, ("belief", agent), operand)

    def distributed(self, group: tuple[str, ...], operand: Function) -> Function:
        """``D_G φ``: over the intersection of the group's knowledge relations."""
        raise NotImplementedError

    def knowledge_relation(self, agent: str) -> Function:
        """Agent a's knowledge relation as a BDD over the variables and their twins."""
        raise NotImplementedError

    def belief_relation(self, agent: str) -> Function:
        """Agent a's belief relation over twins (its knowledge relation unless given)."""
        self.check_agent(agent)
        relation = self.belief.get(agent)
        return relation if relation is not None else self.knowledge_relation(agent)

    # -- checking (facades over del_core.symbolic.checker) -----------------------------------

    def check(self, formula: Formula | str) -> bool:
        """Whether the formula holds at every designated state."""
        from del_core.symbolic.checker import SymbolicChecker

        return SymbolicChecker(self).check(formula)

    def valid(self, formula: Formula | str) -> bool:
        """Whether the formula holds at every state of the law."""
        from del_core.symbolic.checker import SymbolicChecker

        return SymbolicChecker(self).valid(formula)

    def holds_at(self, world: str | State | Iterable[str], formula: Formula | str) -> bool:
        """Whether the formula holds at one world (a name, a state, or the atoms true there)."""
        from del_core.symbolic.checker import SymbolicChecker

        return SymbolicChecker(self).holds_at(world, formula)

    def __repr__(self) -> str:
        return (f"{type(self).__name__}(agents={list(self.agents)}, "
                f"vocabulary={len(self.vocabulary)} atoms, hidden={len(self.hidden)}, "
                f"worlds={_shown_count(self.n_worlds)})")


def _shown_count(count: int) -> str:
    """A count for a repr: whole below a trillion, else its power of two."""
    if count < 10**12:
        return str(count)
    return f"about 2^{count.bit_length() - 1}"
