"""Formula nodes of the epistemic language: frozen, slotted, hashable values.

The language is the paper's BNF ``φ ::= H(ω) | i∢j | φ∧φ | ¬φ | K_i φ | B_i φ`` extended with the
derived connectives, group modalities and dynamic modalities listed in ``docs/formulas.md``.

Every node is immutable and compares structurally. Hashes are computed once, from the children's
cached hashes, when a node is built, and equality and ``repr`` walk the tree with an explicit
stack: formulas thousands of levels deep never reach Python's recursion limit. Constructors never
simplify; they only normalise what the language says is the same (the operands of ``@`` and the
members of a group are sets).

>>> p, q = Atom("p"), Atom("q")
>>> Knows("a", p & ~q) == Knows("a", And((p, Not(q))))
True
>>> Observes("A2", "A1").key
'A1@A2'
"""

from del_core.syntax.modalities import (
    AgentModality,
    Announcement,
    AnnouncementDual,
    Believes,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    GroupModality,
    Knows,
    KnowsWhether,
)
from del_core.syntax.names import KEYWORDS, NAME_PATTERN, is_name
from del_core.syntax.propositional import (
    And,
    Atom,
    AtomicFormula,
    Bottom,
    Formula,
    Iff,
    Implies,
    Not,
    Observes,
    Or,
    Predicate,
    Top,
    as_formula,
)

__all__ = [
    "KEYWORDS",
    "NAME_PATTERN",
    "as_formula",
    "Formula",
    "AtomicFormula",
    "Top",
    "Bottom",
    "Atom",
    "Predicate",
    "Observes",
    "Not",
    "And",
    "Or",
    "Implies",
    "Iff",
    "Knows",
    "Believes",
    "KnowsWhether",
    "EverybodyKnows",
    "CommonKnowledge",
    "DistributedKnowledge",
    "CommonBelief",
    "Announcement",
    "AnnouncementDual",
    "EventUpdate",
    "EventUpdateDual",
    "AgentModality",
    "GroupModality",
    "is_name",
]
