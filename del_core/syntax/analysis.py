"""What a formula mentions and how big it is: atoms, agents, event models, sub-formulas, depth.

Every function walks the formula with an explicit stack, so any formula the parser accepts can
be analysed.

>>> from del_core.syntax.parser import parse
>>> formula = parse("K_a (p & A1 @ A2) | C_{a,b} [E:e]q")
>>> sorted(atom_keys(formula))
['A1@A2', 'p', 'q']
>>> sorted(agents(formula)), sorted(event_model_names(formula))
(['a', 'b'], ['E'])
>>> modal_depth(formula), depth(formula), size(formula)
(1, 3, 8)
"""

from __future__ import annotations

from collections.abc import Callable

from del_core.syntax.formula import (
    AgentModality,
    Announcement,
    AnnouncementDual,
    AtomicFormula,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    Formula,
    GroupModality,
)

__all__ = [
    "agents",
    "agents_by_level",
    "atom_keys",
    "atoms",
    "bisimulation_depth",
    "depth",
    "event_model_names",
    "modal_depth",
    "size",
    "subformulas",
]


def atoms(formula: Formula) -> frozenset[AtomicFormula]:
    """The atomic sub-formulas: propositions, predicate atoms and observability atoms.

    >>> from del_core.syntax.parser import parse
    >>> sorted(atom.key for atom in atoms(parse("p & track(A1, 2) -> !p")))
    ['p', 'track(A1,2)']
    """
    return frozenset(node for node in formula.walk() if isinstance(node, AtomicFormula))


def atom_keys(formula: Formula) -> frozenset[str]:
    """The valuation keys of the formula's atoms (``p``, ``track(A1,p11_2)``, ``A1@A2``)."""
    return frozenset(atom.key for atom in atoms(formula))


def agents(formula: Formula) -> frozenset[str]:
    """The agents named by the formula's modalities (K, B, Kw and the groups of E, C, D, CB).

    The names on either side of ``@`` are atoms' names, not agents, and are not included.

    >>> from del_core.syntax.parser import parse
    >>> sorted(agents(parse("K_a A1 @ A2 & E_{b,c} p")))
    ['a', 'b', 'c']
    """
    found: set[str] = set()
    for node in formula.walk():
        if isinstance(node, AgentModality):
            found.add(node.agent)
        elif isinstance(node, GroupModality):
            found.update(node.group)
    return frozenset(found)


def event_model_names(formula: Formula) -> frozenset[str]:
    """The event models named by ``[E:e]``, ``[E]``, ``<E:e>`` and ``<E>`` modalities."""
    return frozenset(
        node.model for node in formula.walk() if isinstance(node, EventUpdate | EventUpdateDual)
    )


def subformulas(formula: Formula) -> tuple[Formula, ...]:
    """Every distinct sub-formula, each once, children before their parents (post-order).

    The last item is ``formula`` itself. A model checker can evaluate them in this order and
    find every operand already evaluated.

    >>> from del_core.syntax.parser import parse
    >>> [str(item) for item in subformulas(parse("K_a p & p"))]
    ['p', 'K_a p', 'K_a p & p']
    """
    order: dict[Formula, None] = {}
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, children_done = stack.pop()
        if node in order:
            continue
        if children_done:
            order[node] = None
            continue
        stack.append((node, True))
        stack.extend((child, False) for child in reversed(node.children()) if child not in order)
    return tuple(order)


def size(formula: Formula) -> int:
    """The number of nodes of the formula's syntax tree, repeats counted (``p & p`` has 3)."""
    return sum(1 for _ in formula.walk())


def depth(formula: Formula) -> int:
    """The nesting depth: the length of the longest path from the root down to an atom.

    Atoms and constants have depth 0; every connective and modality adds one, so
    ``depth(!p) == 1`` and ``depth(K_a (p & q)) == 2``.
    """
    return _longest_path(formula, lambda node: 1)


def modal_depth(formula: Formula) -> int:
    """The modal depth: the largest number of nested epistemic modalities.

    K, B, Kw, E, C, D and CB each add one to their operand; connectives and the dynamic
    modalities (announcements and event updates) add nothing, and the announced formula of
    ``[!φ]ψ`` counts like ψ. So ``modal_depth(K_a (p & B_b q)) == 2`` and
    ``modal_depth([!K_a p]q) == 1``.
    """
    return _longest_path(
        formula, lambda node: 1 if isinstance(node, AgentModality | GroupModality) else 0
    )


#: The constructs whose truth k-bisimilarity does not settle for any k: common knowledge and
#: belief look arbitrarily deep, distributed knowledge intersects relations, and the dynamic
#: modalities' updates may have modal preconditions.
_UNBOUNDED = (CommonKnowledge, CommonBelief, DistributedKnowledge, Announcement,
              AnnouncementDual, EventUpdate, EventUpdateDual)


def bisimulation_depth(formula: Formula) -> int | None:
    """The smallest k such that k-bisimilar worlds agree on the formula: its modal depth when
    it is built from atoms, connectives, K, B, Kw and E only; None when it uses C, CB, D or a
    dynamic modality (no finite depth of bisimilarity settles those). 0 means propositional.

    >>> from del_core.syntax.parser import parse
    >>> bisimulation_depth(parse("B_a B_b p | q")), bisimulation_depth(parse("C_{a,b} p"))
    (2, None)
    """
    if any(isinstance(node, _UNBOUNDED) for node in formula.walk()):
        return None
    return modal_depth(formula)


def agents_by_level(formula: Formula) -> tuple[frozenset[str], ...]:
    """The agents whose modalities stand at each nesting level: entry d holds the agents of the
    K, B, Kw, E, C, D and CB operators under d others (level 0 is outermost; a group operator
    counts all its agents). What a bounded contraction along these agents keeps.

    >>> from del_core.syntax.parser import parse
    >>> [sorted(level) for level in agents_by_level(parse("B_a B_b p | K_a q"))]
    [['a'], ['b']]
    """
    levels: list[set[str]] = []
    stack: list[tuple[Formula, int]] = [(formula, 0)]
    while stack:
        node, level = stack.pop()
        below = level
        if isinstance(node, AgentModality | GroupModality):
            while len(levels) <= level:
                levels.append(set())
            levels[level].update((node.agent,) if isinstance(node, AgentModality)
                                 else node.group)
            below = level + 1
        stack.extend((child, below) for child in node.children())
    return tuple(frozenset(level) for level in levels)


def _longest_path(formula: Formula, weight: Callable[[Formula], int]) -> int:
    """The largest sum of ``weight(node)`` over the non-leaf nodes of a root-to-leaf path."""
    best: dict[Formula, int] = {}
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, children_done = stack.pop()
        if node in best:
            continue
        children = node.children()
        if not children:
            best[node] = 0
        elif children_done:
            best[node] = weight(node) + max(best[child] for child in children)
        else:
            stack.append((node, True))
            stack.extend((child, False) for child in children if child not in best)
    return best[formula]
