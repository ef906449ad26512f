"""The product of a structure with a symbolic event model (SMCDEL's knowledge and belief
transformers), without listing the events: the event atoms become fresh hidden variables.

For a structure F = (V, θ, ...) and a transformer X = (V+, θ+, post, O+ or Ω+, designated):

- the law becomes θ° ∧ θ+° ∧ ∧_{q assigned} (q ↔ post(q)°), where ° renames each assigned
  atom to a fresh hidden copy of its old value and V+ to fresh event variables;
- a knowledge structure with a knowledge transformer gives a knowledge structure: agent a
  observes its old observables (their old values) and the event variables of O+_a; otherwise a
  belief structure with Ω'_a = Ω_a° ∧ R+_a, R+_a the transformer's relation over event
  variables and their twins (∧_{x ∈ O+_a} x ↔ x' for a knowledge transformer); belief relations
  likewise;
- the designated states are the designated states of F, with a designated event, in the law.

The cost is that of the BDDs, not of the 2^|V+| events: 20 event atoms are 20 variables.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING

from del_core.errors import ModelError
from del_core.models.symbolic_events import (
    BeliefTransformer,
    KnowledgeTransformer,
    SymbolicEventModel,
    boolean_skeleton,
)
from del_core.symbolic.boolean import connective
from del_core.symbolic.manager import declare, fresh_names_near, manager, primed
from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure, Structure
from del_core.syntax.formula import AtomicFormula, Formula

if TYPE_CHECKING:
    from dd.cudd import Function

__all__ = ["transform_symbolic"]


def event_function(formula: Formula, events: Mapping[str, str],
                   evaluate: Callable[[Formula], Function]) -> Function:
    """The BDD of a formula whose Boolean skeleton may use event atoms (``events`` maps each
    to its variable); every other sub-formula is evaluated on the structure by ``evaluate``."""
    bdd = manager()
    memo: dict[Formula, Function] = {}
    for node in boolean_skeleton(formula):
        if isinstance(node, AtomicFormula) and node.key in events:
            memo[node] = bdd.var(events[node.key])
            continue
        value = None if isinstance(node, AtomicFormula) else connective(node, memo)
        memo[node] = evaluate(node) if value is None else value
    return memo[formula]


def _relation(formula: Formula, events: Mapping[str, str]) -> Function:
    """A relation over event atoms and their primed copies (``x__primed``) as a BDD over the
    event variables and their twins."""
    from del_core.symbolic.boolean import boolean_function

    names = dict(events) | {f"{atom}__primed": primed(variable)
                            for atom, variable in events.items()}
    return boolean_function(formula, frozenset(names), names)


def _event_relation(transformer: SymbolicEventModel, agent: str, events: Mapping[str, str]
                    ) -> Function:
    if isinstance(transformer, BeliefTransformer):
        return _relation(transformer.relations[agent], events)
    assert isinstance(transformer, KnowledgeTransformer)
    bdd = manager()
    relation = bdd.true
    for atom in transformer.observables[agent]:
        relation &= bdd.var(events[atom]).equiv(bdd.var(primed(events[atom])))
    return relation


def _event_belief(transformer: SymbolicEventModel, agent: str, events: Mapping[str, str]
                  ) -> Function:
    relation = transformer.belief.get(agent)
    if relation is None:
        return _event_relation(transformer, agent, events)
    return _relation(relation, events)


def _anchors(structure: Structure, transformer: SymbolicEventModel) -> list[str | None]:
    """For each event atom, the structure's variable it is placed below: in the smallest part
    of the event law (or of an assignment q := post(q)) where it meets atoms of the structure,
    the one lowest in the variable order; None where it meets none. The parts' atoms are
    gathered bottom up, each sub-formula once."""
    from del_core.syntax.analysis import atom_keys

    bdd = manager()
    variables = set(structure.variables)
    events = set(transformer.event_vocabulary)
    keys: dict[Formula, frozenset[str]] = {}
    for node in boolean_skeleton(transformer.law):  # children before parents
        children = [keys[child] for child in node.children() if child in keys]
        keys[node] = (frozenset().union(*children) if len(children) == len(node.children())
                      and not isinstance(node, AtomicFormula) else atom_keys(node))
    groups = [group for node, group in keys.items() if not isinstance(node, AtomicFormula)]
    groups += [atom_keys(formula) | {atom} for atom, formula
               in transformer.postconditions.items()]
    chosen: dict[str, str] = {}
    for group in sorted(groups, key=len):  # the smallest part first
        met = group & variables
        if not met:
            continue
        for event in group & events:
            if event not in chosen:
                chosen[event] = max(met, key=bdd.level_of_var)
    return [chosen.get(event) for event in transformer.event_vocabulary]


def transform_symbolic(structure: Structure, transformer: SymbolicEventModel,
                       evaluate: Callable[[Formula], Function]) -> Structure:
    """F ⊗ X (designated: designated states with designated events, possibly none);
    ``evaluate`` gives the BDD of a formula on F (a checker's memo)."""
    transformer.check_agents(structure.agents)
    clash = sorted(set(transformer.event_vocabulary) & set(structure.variables))
    if clash:
        raise ModelError(f"event atom {clash[0]!r} is also an atom of the structure (name "
                         "the event atoms apart)")
    bdd = manager()
    atoms = transformer.event_vocabulary
    events = dict(zip(atoms, fresh_names_near("x", _anchors(structure, transformer)),
                      strict=True))
    assigned = sorted(transformer.postconditions)
    kept = [atom for atom in assigned if atom in structure.variables]
    copies = dict(zip(kept, fresh_names_near("old", kept), strict=True))
    rename = dict(copies) | {primed(atom): primed(copy) for atom, copy in copies.items()}

    def before(function: Function) -> Function:
        return bdd.let(rename, function) if rename else function

    law = before(structure.law & event_function(transformer.law, events, evaluate))
    new_atoms = tuple(atom for atom in assigned if atom not in copies)
    declare(new_atoms)
    for atom in assigned:
        post = before(event_function(transformer.postconditions[atom], events, evaluate))
        law &= bdd.var(atom).equiv(post)
    designated = (before(structure.designated)
                  & event_function(transformer.designated, events, evaluate) & law)
    vocabulary = structure.vocabulary + new_atoms
    hidden = structure.hidden + tuple(copies.values()) + tuple(events.values())
    belief = {agent: before(structure.belief_relation(agent))
              & _event_belief(transformer, agent, events)
              for agent in structure.agents
              if agent in structure.belief or agent in transformer.belief}
    if isinstance(structure, KnowledgeStructure) and isinstance(transformer,
                                                                KnowledgeTransformer):
        observables = {agent: tuple(copies.get(name, name)
                                    for name in structure.observables[agent])
                       + tuple(events[atom] for atom in transformer.observables[agent])
                       for agent in structure.agents}
        return KnowledgeStructure(vocabulary, law, observables, hidden=hidden,
                                  designated=designated, belief=belief)
    relations = {agent: before(structure.knowledge_relation(agent))
                 & _event_relation(transformer, agent, events)
                 for agent in structure.agents}
    return BeliefStructure(vocabulary, law, relations, hidden=hidden, designated=designated,
                           belief=belief)
