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

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

from del_core.errors import ModelError
from del_core.symbolic.boolean import boolean_function
from del_core.symbolic.manager import declare, manager, primed, state_cube
from del_core.symbolic.structure_base import Structure, atom_keys_of, unique_names
from del_core.syntax.formula import Formula, as_formula

if TYPE_CHECKING:
    from dd.cudd import Function

__all__ = ["BeliefStructure", "KnowledgeStructure", "Structure", "atom_function"]

def atom_function(formula: Formula | str, variables: Iterable[str]) -> Function:
    """The BDD of a Boolean formula over ``variables`` (an atom outside them is false); modal
    and dynamic formulas need a structure: use ``SymbolicChecker``."""
    return boolean_function(as_formula(formula), frozenset(variables))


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
    true = set(atom_keys_of(actual, "actual"))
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
        atoms = atom_keys_of(vocabulary, "vocabulary")
        secret = unique_names(hidden, "hidden")
        variables = atoms + secret
        declare(variables)
        agents = unique_names(observables, "observables")
        seen = set(variables)
        observed: dict[str, tuple[str, ...]] = {}
        for agent in agents:
            names = (unique_names(observables[agent], f"observables.{agent}") if secret
                     else atom_keys_of(observables[agent], f"observables.{agent}"))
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
        atoms = atom_keys_of(vocabulary, "vocabulary")
        secret = unique_names(hidden, "hidden")
        variables = atoms + secret
        declare(variables)
        agents = unique_names(relations, "relations")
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
    from del_core.syntax.primed import parse_primed

    text = value if isinstance(value, str) else str(value)
    # primed atoms p' are not in the language: spell them as atoms first
    formula = parse_primed(text) if "'" in text else as_formula(value)
    renamed = {name.replace("'", "__primed"): name for name in twins}
    try:
        return boolean_function(formula, frozenset(renamed), renamed)
    except ModelError as error:
        raise ModelError(f"{what}: {error}") from None
