"""Knowledge structures and belief structures: models described by a vocabulary, a state law
and, per agent, what it observes or a relation between states (SMCDEL's KnS and BelStruct).

A *state* is an assignment of truth values to the structure's variables: its vocabulary (atoms
of the language) and its hidden variables (the event bits and old values that updates add,
named ``#...``). The worlds of the structure are the states that satisfy the law θ.

- :class:`KnowledgeStructure` (S5): agent a cannot tell two states apart when they agree on
  a's observables O_a, so ``K_a φ`` is ∀(V \\ O_a)(θ → φ).
- :class:`BeliefStructure` (any frame: K, KD45, ...): agent a's relation Ω_a is a BDD over the
  variables and their primed twins, and ``K_a φ`` is ∀V'(θ' ∧ Ω_a → φ').

Either may give some agents a separate belief relation (over primed twins) that ``B_a`` and
``CB`` use; an agent without one believes by its knowledge. Structures are immutable; each keeps
the quantified laws it derives per agent (¬θ and the quantified variables of K_a, θ' ∧ Ω_a),
built once on first use.

World names follow ``from_observations``: ``w`` and one bit per vocabulary atom (``w110``),
then, when the structure has hidden variables, ``.`` and one bit per hidden variable.

>>> from del_core.syntax.parser import parse
>>> muddy = KnowledgeStructure(["m0", "m1"], "m0 | m1", {"c0": ["m1"], "c1": ["m0"]},
...                            actual=["m0", "m1"])
>>> muddy.n_worlds, muddy.agents, muddy.world_name({"m0": True, "m1": False})
(3, ('c0', 'c1'), 'w10')
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from del_core.errors import ModelError, UnknownAgentError
from del_core.symbolic.boolean import boolean_function
from del_core.symbolic.manager import declare, manager, primed, state_cube
from del_core.syntax.formula import Formula, as_formula

if TYPE_CHECKING:
    from dd.cudd import Function

__all__ = ["BeliefStructure", "KnowledgeStructure", "Structure", "atom_function"]

State = Mapping[str, bool]
"""A state: each variable of a structure and its value."""


def atom_function(formula: Formula | str, variables: Iterable[str]) -> Function:
    """The BDD of a Boolean formula over ``variables`` (an atom outside them is false); modal
    and dynamic formulas need a structure: use ``SymbolicChecker``."""
    return boolean_function(as_formula(formula), frozenset(variables))


def _unique(names: Iterable[str], what: str) -> tuple[str, ...]:
    items = tuple(names)
    seen: set[str] = set()
    for name in items:
        if not isinstance(name, str):
            raise ModelError(f"{what}: {name!r} is not a string")
        if name in seen:
            raise ModelError(f"{what}: {name!r} listed twice")
        seen.add(name)
    return items


def _atom_keys(atoms: Iterable[str], what: str) -> tuple[str, ...]:
    from del_core.syntax.parser import atom_key

    return _unique((atom_key(atom) for atom in atoms), what)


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
        """How many states satisfy the law (exact below 2^53)."""
        return int(manager().count(self.law, len(self.variables)))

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
            true = set(_atom_keys(world, "state"))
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
                f"worlds={manager().count(self.law, len(self.variables)):.6g})")


def _law_function(law: Formula | str | Function, variables: tuple[str, ...]) -> Function:
    """The law's BDD; a law written as a formula must be satisfiable (one given as a BDD, as
    products build them, may be empty, like the full product of an explicit update)."""
    if not isinstance(law, (Formula, str)):
        return law
    theta = atom_function(law, variables)
    if theta == manager().false:
        raise ModelError(f"law: {law} is unsatisfiable (the structure would have no world)")
    return theta


def _belief_relations(belief: Mapping[str, Function] | None, agents: tuple[str, ...]
                      ) -> Mapping[str, Function]:
    relations = dict(belief or {})
    for agent in relations:
        if agent not in agents:
            raise ModelError(f"belief: unknown agent {agent!r}")
    return MappingProxyType(relations)


def _designated(actual: Iterable[str] | None, designated: Function | None,
                variables: tuple[str, ...], law: Function) -> Function:
    if designated is not None:
        return designated & law
    if actual is None:
        return law
    true = set(_atom_keys(actual, "actual"))
    unknown = [atom for atom in sorted(true) if atom not in variables]
    if unknown:
        raise ModelError(f"actual: {unknown[0]!r} is not in the vocabulary")
    state = {name: name in true for name in variables}
    cube = state_cube(state)
    if (cube & law) == manager().false:
        raise ModelError(f"actual: the state where exactly {sorted(true)} hold does not "
                         "satisfy the law")
    return cube


@dataclass(frozen=True, eq=False, init=False, repr=False)
class KnowledgeStructure(Structure):
    """An S5 knowledge structure F = (V, θ, O_1, ..., O_n) with designated states.

    ``vocabulary`` lists the atoms (valuation keys: ``p``, ``track(A1,p11_2)``, ``A1@A2``),
    ``law`` is a Boolean formula over them (or a BDD), ``observables`` maps each agent to the
    atoms it observes, and ``actual`` lists the atoms true in the designated state (default:
    every state is designated). ``belief`` optionally gives agents a relation for ``B_a``, as
    for :class:`BeliefStructure`. ``hidden`` and ``designated`` are for structures that
    updates and translations build.

    >>> coin = KnowledgeStructure(["p"], "true", {"a": [], "b": ["p"]}, actual=["p"])
    >>> coin.check("K_b p & !K_a p & K_a (K_b p | K_b !p)")
    True
    """

    observables: Mapping[str, tuple[str, ...]]

    def __init__(self, vocabulary: Iterable[str], law: Formula | str | Function,
                 observables: Mapping[str, Iterable[str]],
                 actual: Iterable[str] | None = None, *, hidden: Iterable[str] = (),
                 designated: Function | None = None,
                 belief: Mapping[str, Formula | str | Function] | None = None) -> None:
        atoms = _atom_keys(vocabulary, "vocabulary")
        secret = _unique(hidden, "hidden")
        variables = atoms + secret
        declare(variables)
        agents = _unique(observables, "observables")
        seen = set(variables)
        observed: dict[str, tuple[str, ...]] = {}
        for agent in agents:
            names = (_unique(observables[agent], f"observables.{agent}") if secret
                     else _atom_keys(observables[agent], f"observables.{agent}"))
            for name in names:
                if name not in seen:
                    raise ModelError(f"observables.{agent}: {name!r} is not in the vocabulary")
            observed[agent] = names
        theta = _law_function(law, variables)
        object.__setattr__(self, "agents", agents)
        object.__setattr__(self, "vocabulary", atoms)
        object.__setattr__(self, "hidden", secret)
        object.__setattr__(self, "law", theta)
        object.__setattr__(self, "observables", MappingProxyType(observed))
        object.__setattr__(self, "designated", _designated(actual, designated, variables, theta))
        twins = variables + tuple(primed(name) for name in variables)
        beliefs = {agent: _relation_function(value, twins, f"belief.{agent}")
                   for agent, value in (belief or {}).items()}
        object.__setattr__(self, "belief", _belief_relations(beliefs, agents))
        object.__setattr__(self, "_cache", {})
        object.__setattr__(self, "_frame", {})

    def _unobserved(self, agents: Iterable[str]) -> frozenset[str]:
        seen: set[str] = set()
        for agent in agents:
            seen.update(self.observables[agent])
        return frozenset(name for name in self.variables if name not in seen)

    def knows(self, agent: str, operand: Function) -> Function:
        """``K_a φ`` = ∀(V \\ O_a)(¬θ ∨ φ): one fused CUDD call over a cached ¬θ and cube."""
        from dd.cudd import or_forall

        self.check_agent(agent)
        outside = self._framed(("unobserved", agent), lambda: self._unobserved([agent]))
        if not outside:
            return operand
        return or_forall(self._cached("not law", lambda: ~self.law), operand, outside)

    def knows_whether_variable(self, agent: str, name: str) -> Function:
        """``Kw_a p`` for a variable p: true where a observes p, else ¬∀p ∃Y θ with Y the
        other variables a does not observe (¬K_a p is ∃Y θ|p=0, ¬K_a ¬p is ∃Y θ|p=1), one
        quantification instead of two and a disjunction."""
        self.check_agent(agent)
        bdd = manager()
        outside = self._framed(("unobserved", agent), lambda: self._unobserved([agent]))
        if name not in outside:
            return bdd.true
        rest = outside - {name}
        seen = bdd.exist(rest, self.law) if rest else self.law
        return ~bdd.forall([name], seen)

    def distributed(self, group: tuple[str, ...], operand: Function) -> Function:
        """``D_G φ`` = ∀(V \\ ∪_{a∈G} O_a)(¬θ ∨ φ): the group observes the union."""
        from dd.cudd import or_forall

        for agent in group:
            self.check_agent(agent)
        outside = self._framed(("unobserved", group), lambda: self._unobserved(group))
        if not outside:
            return operand
        return or_forall(self._cached("not law", lambda: ~self.law), operand, outside)

    def knowledge_relation(self, agent: str) -> Function:
        """∧_{p ∈ O_a} (p ↔ p'): the states agree on what a observes."""
        self.check_agent(agent)

        def build() -> Function:
            bdd = manager()
            relation = bdd.true
            for name in self.observables[agent]:
                relation &= bdd.var(name).equiv(bdd.var(primed(name)))
            return relation

        return self._framed(("relation", agent), build)


@dataclass(frozen=True, eq=False, init=False, repr=False)
class BeliefStructure(Structure):
    """A structure with a relation per agent: Ω_a over the variables and their primed twins
    (SMCDEL's belief structures), for K, KD45 or any other frame.

    ``relations`` maps each agent to Ω_a: a formula over the vocabulary and primed atoms
    (``p'`` is the successor state's p) or a BDD. Other arguments as for
    :class:`KnowledgeStructure`.

    >>> dream = BeliefStructure(["p"], "true", {"a": "p'", "b": "p <-> p'"}, actual=[])
    >>> dream.check("!p & K_a p & K_a K_a p"), dream.check("K_b p")
    (True, False)
    """

    relations: Mapping[str, Function]

    def __init__(self, vocabulary: Iterable[str], law: Formula | str | Function,
                 relations: Mapping[str, Formula | str | Function],
                 actual: Iterable[str] | None = None, *, hidden: Iterable[str] = (),
                 designated: Function | None = None,
                 belief: Mapping[str, Formula | str | Function] | None = None) -> None:
        atoms = _atom_keys(vocabulary, "vocabulary")
        secret = _unique(hidden, "hidden")
        variables = atoms + secret
        declare(variables)
        agents = _unique(relations, "relations")
        twins = variables + tuple(primed(name) for name in variables)
        theta = _law_function(law, variables)
        omega = {agent: _relation_function(relations[agent], twins, f"relations.{agent}")
                 for agent in agents}
        beliefs = {agent: _relation_function(value, twins, f"belief.{agent}")
                   for agent, value in (belief or {}).items()}
        object.__setattr__(self, "agents", agents)
        object.__setattr__(self, "vocabulary", atoms)
        object.__setattr__(self, "hidden", secret)
        object.__setattr__(self, "law", theta)
        object.__setattr__(self, "relations", MappingProxyType(omega))
        object.__setattr__(self, "designated", _designated(actual, designated, variables, theta))
        object.__setattr__(self, "belief", _belief_relations(beliefs, agents))
        object.__setattr__(self, "_cache", {})
        object.__setattr__(self, "_frame", {})

    def knows(self, agent: str, operand: Function) -> Function:
        """``K_a φ`` = ∀V'(θ' ∧ Ω_a → φ')."""
        self.check_agent(agent)
        return self.relation_box(self.relations[agent], ("knowledge", agent), operand)

    def distributed(self, group: tuple[str, ...], operand: Function) -> Function:
        """``D_G φ`` over ∧_{a∈G} Ω_a."""
        for agent in group:
            self.check_agent(agent)

        def build() -> Function:
            relation = manager().true
            for agent in group:
                relation &= self.relations[agent]
            return relation

        meet = self._framed(("meet", group), build)
        return self.relation_box(meet, ("distributed", group), operand)

    def knowledge_relation(self, agent: str) -> Function:
        self.check_agent(agent)
        return self.relations[agent]


def _relation_function(value: Formula | str | Function, twins: tuple[str, ...],
                       what: str) -> Function:
    if not isinstance(value, (Formula, str)):
        return value
    from del_core.syntax.parser import parse

    text = value if isinstance(value, str) else str(value)
    # primed atoms p' are not in the language: spell them as atoms first
    formula = parse(text.replace("'", "__primed")) if "'" in text else as_formula(value)
    renamed = {name.replace("'", "__primed"): name for name in twins}
    try:
        return boolean_function(formula, frozenset(renamed), renamed)
    except ModelError as error:
        raise ModelError(f"{what}: {error}") from None
