"""The declarations, actions and goal of an mA* problem: its statements checked against the
declared names and gathered per action into :class:`~del_core.planning.observed.ObservedAction`
objects, as deep gathers them (its ``Action::add_proposition``).

Per action: the ``executable`` conditions are conjoined; ``causes``, ``determines`` and
``announces`` give its kind (one per action) and its effects, each with its ``if`` condition;
``observes`` makes an agent fully observant where its condition holds, ``aware_of`` partially
observant (several statements for one agent: the disjunction of their conditions); every
other agent is oblivious. Every condition is evaluated at the designated worlds of the state
the action is executed in.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from del_core.errors import ModelError
from del_core.mastar.parser import DECLARATIONS, Statement
from del_core.messages import quoted
from del_core.planning.observed import ANNOUNCEMENT, ONTIC, SENSING, Effect, ObservedAction
from del_core.syntax.analysis import agents as agents_of
from del_core.syntax.analysis import atoms as atoms_of
from del_core.syntax.formula import And, Formula, Or, Top

__all__ = ["Declarations", "compile_actions", "declarations", "goal_formula"]

_KINDS = {"causes": ONTIC, "determines": SENSING, "announces": ANNOUNCEMENT}


@dataclass(frozen=True)
class Declarations:
    """The declared ``fluents``, ``actions`` and ``agents``, each in the order declared."""

    fluents: tuple[str, ...]
    actions: tuple[str, ...]
    agents: tuple[str, ...]


def _at(source: str, statement: Statement) -> str:
    return f"{source}: line {statement.line}"


def declarations(statements: Sequence[Statement], source: str) -> Declarations:
    """The names the statements declare, each kind in its own namespace as in deep (a fluent
    and an action may share a name; a name declared again as the same kind counts once); a
    file without fluents or agents is an error."""
    found: dict[str, dict[str, None]] = {kind: {} for kind in DECLARATIONS}
    for statement in statements:
        if statement.kind in DECLARATIONS:
            found[statement.kind].update(dict.fromkeys(statement.names))
    for kind in ("fluent", "agent"):
        if not found[kind]:
            raise ModelError(f"{source}: no {kind} is declared (a '{kind} ...;' statement)")
    return Declarations(tuple(found["fluent"]), tuple(found["action"]), tuple(found["agent"]))


def check_formula(formula: Formula, known: Declarations, where: str) -> None:
    """A ``ModelError`` at ``where`` for a fluent or an agent the file does not declare."""
    for atom in sorted(atoms_of(formula), key=lambda atom: atom.key):
        if atom.key not in known.fluents:
            raise ModelError(f"{where}: {quoted(atom.key)} is not a declared fluent")
    for agent in sorted(agents_of(formula)):
        if agent not in known.agents:
            raise ModelError(f"{where}: {quoted(agent)} is not a declared agent")


def _check_names(statement: Statement, known: Declarations, where: str) -> None:
    if statement.kind in ("observes", "aware_of"):
        agent, action = statement.names
        if agent not in known.agents:
            raise ModelError(f"{where}: {quoted(agent)} is not a declared agent")
    else:
        (action,) = statement.names
    if action not in known.actions:
        raise ModelError(f"{where}: {quoted(action)} is not a declared action")
    for fluent, _ in statement.literals:
        if fluent not in known.fluents:
            raise ModelError(f"{where}: {quoted(fluent)} is not a declared fluent")
    check_formula(statement.formula, known, where)


def _conjunction(parts: Sequence[Formula]) -> Formula:
    kept = [part for part in parts if not isinstance(part, Top)]
    return Top() if not kept else kept[0] if len(kept) == 1 else And(tuple(kept))


def _disjunction(parts: Sequence[Formula]) -> Formula:
    if any(isinstance(part, Top) for part in parts):
        return Top()
    unique = tuple(dict.fromkeys(parts))
    return unique[0] if len(unique) == 1 else Or(unique)


class _Parts:
    """What the statements say of one action."""

    def __init__(self) -> None:
        self.kind: tuple[str, Statement] | None = None
        self.executable: list[Formula] = []
        self.effects: list[Effect] = []
        self.observers: dict[str, dict[str, list[Formula]]] = {"observes": {},
                                                               "aware_of": {}}

    def add(self, statement: Statement, where: str) -> None:
        if statement.kind == "executable":
            self.executable.append(statement.formula)
        elif statement.kind in _KINDS:
            if self.kind is not None and self.kind[0] != statement.kind:
                raise ModelError(f"{where}: {quoted(statement.names[0])} {statement.kind}, "
                                 f"but line {self.kind[1].line} says it {self.kind[0]}: an "
                                 "action has one kind")
            self.kind = self.kind or (statement.kind, statement)
            self.effects.append(Effect(statement.literals, statement.formula))
        else:
            agent = statement.names[0]
            self.observers[statement.kind].setdefault(agent, []).append(statement.formula)

    def action(self, name: str, agents: tuple[str, ...]) -> ObservedAction:
        """The action; one with no causes, determines or announces statement changes nothing
        (deep loads it but refuses to execute it, so it is in none of deep's plans either)."""
        full, partial = ({agent: _disjunction(conditions)
                          for agent, conditions in self.observers[kind].items()}
                         for kind in ("observes", "aware_of"))
        kind = "causes" if self.kind is None else self.kind[0]
        return ObservedAction(name, agents, _KINDS[kind], tuple(self.effects), full,
                              partial, executable=_conjunction(self.executable))


def compile_actions(statements: Sequence[Statement], known: Declarations, source: str
                    ) -> tuple[ObservedAction, ...]:
    """One action per declared action, in the order declared; a statement about an undeclared
    name is an error."""
    parts = {name: _Parts() for name in known.actions}
    for statement in statements:
        if statement.kind in (*DECLARATIONS, "initially", "goal"):
            continue
        where = _at(source, statement)
        _check_names(statement, known, where)
        parts[statement.names[-1]].add(statement, where)
    return tuple(part.action(name, known.agents) for name, part in parts.items())


def goal_formula(statements: Sequence[Statement], known: Declarations, source: str) -> Formula:
    """The conjunction of the ``goal`` statements (at least one)."""
    goals = [statement for statement in statements if statement.kind == "goal"]
    if not goals:
        raise ModelError(f"{source}: no goal (a 'goal ...;' statement)")
    for statement in goals:
        check_formula(statement.formula, known, _at(source, statement))
    formulas = [statement.formula for statement in goals]
    return formulas[0] if len(formulas) == 1 else And(tuple(formulas))
