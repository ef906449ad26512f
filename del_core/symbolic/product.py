"""The product of a structure with an event model (the kernel of SMCDEL's knowledge and belief
transformers), with pre- and postconditions: the structure F ⊗ E and the way back to F.

The product F ⊗ E of a structure F = (V, θ, ...) and an event model E is a structure again:

- each event gets a code on fresh hidden *event bits*; the law becomes
  θ ∧ ∨_e (code(e) ∧ pre(e)): the surviving pairs (s, e) are the states of the new law;
- an atom q that a postcondition assigns keeps its old value in a fresh hidden copy q°, and
  the law adds q ↔ ∨_e (code(e) ∧ post_e(q)), post_e(q) evaluated before the update (on the
  old values); an atom not assigned by e keeps its value;
- from a knowledge structure and an event model whose relations are partitions comes a
  knowledge structure: agent a observes what it observed before (old values: the product
  relation compares the worlds before the update) and the fresh bits that number its block of
  events. Otherwise the result is a belief structure with Ω'_a = Ω_a ∧ R_a(code, code'), R_a
  the event model's relation; belief relations likewise.

:meth:`Product.back` maps the BDD of a formula after the update to the states before it, for
one event: ``[E:e]ψ`` is pre(e) → back(ψ, e).

The updates that check preconditions first are :mod:`del_core.symbolic.transformers`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from del_core.symbolic.manager import fresh_names, manager, primed, state_cube
from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure, Structure
from del_core.syntax.formula import Formula

if TYPE_CHECKING:
    from dd.cudd import Function

    from del_core.models.events import EventModel
    from del_core.models.relations import Partition, Relation

__all__ = ["Product", "transform"]


def _bits_for(count: int) -> int:
    return max(count - 1, 0).bit_length()


def _code(names: tuple[str, ...], number: int) -> dict[str, bool]:
    return {name: bool(number >> (len(names) - 1 - k) & 1) for k, name in enumerate(names)}


@dataclass(frozen=True, eq=False)
class Product:
    """F ⊗ E: the new structure, the event model, each event's precondition on F, and the
    substitution that takes a BDD over the new structure back to F for each event."""

    structure: Structure
    event_model: EventModel
    preconditions: tuple[Function, ...]
    substitutions: tuple[Mapping[str, Function], ...]

    def precondition(self, event: int) -> Function:
        """pre(e) as a BDD over F's states."""
        return self.preconditions[event]

    def back(self, after: Function, event: int) -> Function:
        """The states s of F where ``after`` holds at (s, e): the event's bits set to its
        code, assigned atoms to their postconditions, old copies to the old values."""
        return manager().let(self.substitutions[event], after)


def _event_relation(relation: Relation, codes: list[dict[str, bool]]) -> Function:
    """∨_{e R f} code(e) ∧ code(f)' over the event bits and their twins."""
    bdd = manager()
    primed_codes = [state_cube({primed(name): value for name, value in code.items()})
                    for code in codes]
    plain_codes = [state_cube(code) for code in codes]
    result = bdd.false
    matrix = relation.to_csr()
    for source in range(len(codes)):
        targets = matrix.indices[matrix.indptr[source]:matrix.indptr[source + 1]]
        successors = bdd.false
        for target in targets:
            successors |= primed_codes[int(target)]
        result |= plain_codes[source] & successors
    return result


def transform(structure: Structure, event_model: EventModel,
              evaluate: Callable[[Formula], Function]) -> Product:
    """The full product F ⊗ E (designated: designated states with designated events, possibly
    none); ``evaluate`` gives the BDD of a pre- or postcondition on F (a checker's memo)."""
    event_model.check_agents(structure.agents)
    bdd = manager()
    m = event_model.n_events
    preconditions = tuple(evaluate(formula) for formula in event_model.preconditions)
    assigned = sorted(event_model.changed_atoms())
    kept = [atom for atom in assigned if atom in structure.variables]
    copies = dict(zip(kept, fresh_names("old", len(kept)), strict=True))
    rename = dict(copies) | {primed(atom): primed(copy) for atom, copy in copies.items()}
    bits = fresh_names("e", _bits_for(m))
    codes = [_code(bits, e) for e in range(m)]
    cubes = [state_cube(code) for code in codes]

    def before(function: Function) -> Function:
        return bdd.let(rename, function) if rename else function

    postconditions = {atom: [evaluate(event_model.postconditions[e][atom])
                             if atom in event_model.postconditions[e] else None
                             for e in range(m)] for atom in assigned}
    happening = bdd.false
    for e in range(m):
        happening |= cubes[e] & before(preconditions[e])
    law = before(structure.law) & happening
    for atom in assigned:
        value = bdd.false
        unchanged = bdd.var(copies[atom]) if atom in copies else bdd.false
        for e in range(m):
            post = postconditions[atom][e]
            value |= cubes[e] & (before(post) if post is not None else unchanged)
        law &= bdd.var(atom).equiv(value) if atom in copies else _new_atom(atom).equiv(value)
    new_atoms = tuple(atom for atom in assigned if atom not in copies)
    vocabulary = structure.vocabulary + new_atoms
    hidden = structure.hidden + tuple(copies.values()) + bits
    designated_events = bdd.false
    for e in event_model.designated:
        designated_events |= cubes[e]
    designated = before(structure.designated) & designated_events & law
    substitutions = []
    for e in range(m):
        substitution: dict[str, Function] = {
            name: bdd.true if value else bdd.false for name, value in codes[e].items()}
        for atom in assigned:
            post = postconditions[atom][e]
            if post is not None:
                substitution[atom] = post
            elif atom not in copies:
                substitution[atom] = bdd.false
        for atom, copy in copies.items():
            substitution[copy] = bdd.var(atom)
        substitutions.append(substitution)
    from del_core.models.relations import Partition

    partitions = all(isinstance(event_model.knowledge_relation(a), Partition)
                     for a in structure.agents)
    if isinstance(structure, KnowledgeStructure) and partitions:
        new = _knowledge_product(structure, event_model, copies, rename, codes, bits, law,
                                 vocabulary, hidden, designated, substitutions)
    else:
        new = _belief_product(structure, event_model, rename, codes, law, vocabulary, hidden,
                              designated)
    return Product(new, event_model, preconditions, tuple(substitutions))


def _new_atom(atom: str) -> Function:
    from del_core.symbolic.manager import declare

    declare([atom])
    return manager().var(atom)


def _knowledge_product(structure: KnowledgeStructure, event_model: EventModel,
                       copies: Mapping[str, str], rename: Mapping[str, str],
                       codes: list[dict[str, bool]], bits: tuple[str, ...], law: Function,
                       vocabulary: tuple[str, ...], hidden: tuple[str, ...],
                       designated: Function, substitutions: list[dict[str, Function]]
                       ) -> KnowledgeStructure:
    """Agent a observes its old observables (old values) and the number of its event block."""
    bdd = manager()
    observables: dict[str, tuple[str, ...]] = {}
    labels_added: list[str] = []
    for agent in structure.agents:
        partition: Partition = event_model.knowledge_relation(agent)  # type: ignore[assignment]
        old = tuple(copies.get(name, name) for name in structure.observables[agent])
        if partition.n_blocks == 1:
            observables[agent] = old
        elif partition.n_blocks == event_model.n_events:
            observables[agent] = old + bits
        else:
            labels = fresh_names(f"{agent}_", _bits_for(partition.n_blocks))
            for e, code in enumerate(codes):
                label = _code(labels, int(partition.labels[e]))
                law &= ~state_cube(code) | state_cube(label)
                substitutions[e].update({name: bdd.true if value else bdd.false
                                         for name, value in label.items()})
            labels_added.extend(labels)
            observables[agent] = old + labels
    belief = {}
    for agent in structure.agents:
        if agent in structure.belief or agent in event_model.belief:
            relation = bdd.let(rename, structure.belief_relation(agent)) if rename else (
                structure.belief_relation(agent))
            belief[agent] = relation & _event_relation(event_model.belief_relation(agent),
                                                       codes)
    return KnowledgeStructure(vocabulary, law, observables, hidden=hidden + tuple(labels_added),
                              designated=designated & law, belief=belief)


def _belief_product(structure: Structure, event_model: EventModel, rename: Mapping[str, str],
                    codes: list[dict[str, bool]], law: Function, vocabulary: tuple[str, ...],
                    hidden: tuple[str, ...], designated: Function) -> BeliefStructure:
    """Ω'_a = Ω_a (over old values) ∧ R_a(code, code'), for knowledge and belief."""
    bdd = manager()

    def before(function: Function) -> Function:
        return bdd.let(dict(rename), function) if rename else function

    relations = {agent: before(structure.knowledge_relation(agent))
                 & _event_relation(event_model.knowledge_relation(agent), codes)
                 for agent in structure.agents}
    belief = {agent: before(structure.belief_relation(agent))
              & _event_relation(event_model.belief_relation(agent), codes)
              for agent in structure.agents
              if agent in structure.belief or agent in event_model.belief}
    return BeliefStructure(vocabulary, law, relations, hidden=hidden, designated=designated,
                           belief=belief)
