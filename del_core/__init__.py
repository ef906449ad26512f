"""del_core: dynamic epistemic logic — formulas, Kripke and event models, product update,
bisimulation contraction and a vectorised model checker.

Every public name is importable from here; each is loaded on first use (PEP 562), so
``import del_core`` and the ``del-check`` command start quickly.

>>> from del_core import load_model, parse
>>> model = load_model("examples/muddy3.json")          # doctest: +SKIP
>>> model.check("K_c0 m0")                               # doctest: +SKIP
False
>>> str(parse("(p & q) | r"))
'p & q | r'
"""

from __future__ import annotations

import importlib
import importlib.util

from del_core._version import __version__ as __version__

# Each public name and the module that defines it, one a line: the lazy imports of __getattr__
# and __all__ (the names whose extras are installed) both come from this table.
_EXPORTS = {
    "Budget": "del_core.budget",
    "from_networkx": "del_core.convert",
    "write_atomically": "del_core.files",
    "write_files_atomically": "del_core.files",
    "to_networkx": "del_core.convert",
    "BudgetError": "del_core.errors",
    "DelError": "del_core.errors",
    "FormulaError": "del_core.errors",
    "FormulaSyntaxError": "del_core.errors",
    "FormulaTypeError": "del_core.errors",
    "InputTooLargeError": "del_core.errors",
    "ModelError": "del_core.errors",
    "NotAnAtomError": "del_core.errors",
    "OutputError": "del_core.errors",
    "PlanningError": "del_core.errors",
    "SearchBudgetError": "del_core.errors",
    "UnknownAgentError": "del_core.errors",
    "UpdateError": "del_core.errors",
    "ModelFile": "del_core.io",
    "load_actions": "del_core.io",
    "save_actions": "del_core.io",
    "dumps_event_model": "del_core.io",
    "dumps_model": "del_core.io",
    "event_model_from_dict": "del_core.io",
    "event_model_to_dict": "del_core.io",
    "load_event_model": "del_core.io",
    "load_model": "del_core.io",
    "load_model_file": "del_core.io",
    "model_from_dict": "del_core.io",
    "model_to_dict": "del_core.io",
    "read_text": "del_core.io.sources",
    "save_event_model": "del_core.io",
    "save_model": "del_core.io",
    "load_structure": "del_core.io",
    "save_structure": "del_core.io",
    "from_indistinguishability": "del_core.models.builders",
    "from_observations": "del_core.models.builders",
    "announcement_event": "del_core.models.event_builders",
    "factual_change_event": "del_core.models.event_builders",
    "observed_action_event": "del_core.models.event_builders",
    "private_announcement_event": "del_core.models.event_builders",
    "semi_private_announcement_event": "del_core.models.event_builders",
    "EventModel": "del_core.models.events",
    "frame_report": "del_core.models.frames",
    "is_equivalence": "del_core.models.frames",
    "is_euclidean": "del_core.models.frames",
    "is_kd45": "del_core.models.frames",
    "is_reflexive": "del_core.models.frames",
    "is_s5": "del_core.models.frames",
    "is_serial": "del_core.models.frames",
    "is_symmetric": "del_core.models.frames",
    "is_transitive": "del_core.models.frames",
    "KripkeModel": "del_core.models.kripke",
    "rename_worlds": "del_core.models.renaming",
    "generated_submodel": "del_core.models.submodels",
    "reachable_worlds": "del_core.models.submodels",
    "without_false_atoms": "del_core.models.submodels",
    "Partition": "del_core.models.relations",
    "Relation": "del_core.models.relations",
    "SparseRelation": "del_core.models.relations",
    "bisimilar": "del_core.semantics.bisimilarity",
    "bisimilar_models": "del_core.semantics.bisimilarity",
    "bisimulation_classes": "del_core.semantics.bisimulation",
    "bounded_contraction": "del_core.semantics.bounded",
    "contract": "del_core.semantics.bisimulation",
    "Checker": "del_core.semantics.checker",
    "check": "del_core.semantics.checker",
    "extension": "del_core.semantics.checker",
    "holds_at": "del_core.semantics.checker",
    "worlds_where": "del_core.semantics.checker",
    "Explanation": "del_core.semantics.explain",
    "explain": "del_core.semantics.explain",
    "contradicted_agents": "del_core.semantics.revision",
    "revise_beliefs": "del_core.semantics.revision",
    "Action": "del_core.planning.actions",
    "Plan": "del_core.planning.plans",
    "SearchBudget": "del_core.planning.search",
    "plan": "del_core.planning.search",
    "announce": "del_core.semantics.update",
    "product_update": "del_core.semantics.update",
    "product_with_origins": "del_core.semantics.update",
    "agents": "del_core.syntax.analysis",
    "agents_by_level": "del_core.syntax.analysis",
    "atom_keys": "del_core.syntax.analysis",
    "atoms": "del_core.syntax.analysis",
    "bisimulation_depth": "del_core.syntax.analysis",
    "depth": "del_core.syntax.analysis",
    "event_model_names": "del_core.syntax.analysis",
    "modal_depth": "del_core.syntax.analysis",
    "size": "del_core.syntax.analysis",
    "subformulas": "del_core.syntax.analysis",
    "And": "del_core.syntax.formula",
    "Announcement": "del_core.syntax.formula",
    "AnnouncementDual": "del_core.syntax.formula",
    "Atom": "del_core.syntax.formula",
    "AtomicFormula": "del_core.syntax.formula",
    "Believes": "del_core.syntax.formula",
    "Bottom": "del_core.syntax.formula",
    "CommonBelief": "del_core.syntax.formula",
    "CommonKnowledge": "del_core.syntax.formula",
    "DistributedKnowledge": "del_core.syntax.formula",
    "EventUpdate": "del_core.syntax.formula",
    "EventUpdateDual": "del_core.syntax.formula",
    "EverybodyKnows": "del_core.syntax.formula",
    "Formula": "del_core.syntax.formula",
    "Iff": "del_core.syntax.formula",
    "Implies": "del_core.syntax.formula",
    "Knows": "del_core.syntax.formula",
    "KnowsWhether": "del_core.syntax.formula",
    "Not": "del_core.syntax.formula",
    "Observes": "del_core.syntax.formula",
    "Or": "del_core.syntax.formula",
    "Predicate": "del_core.syntax.formula",
    "Top": "del_core.syntax.formula",
    "to_latex": "del_core.syntax.latex",
    "parse": "del_core.syntax.parser",
    "to_text": "del_core.syntax.printer",
    "MAX_WORLDS": "del_core.budget",
    "ModelTooLargeError": "del_core.budget",
    "BeliefStructure": "del_core.symbolic",
    "KnowledgeStructure": "del_core.symbolic",
    "SymbolicChecker": "del_core.symbolic",
    "to_explicit": "del_core.symbolic.translation",
    "to_symbolic": "del_core.symbolic.translation",
}

#: The modules whose names need an optional library, and that library (its extra installs it).
_NEEDS = {"del_core.symbolic": "dd.cudd"}


def _installed(library: str) -> bool:
    """Whether ``library`` can be imported (found, not imported; a parent package is)."""
    try:
        return importlib.util.find_spec(library) is not None
    except (ImportError, ValueError):  # its parent package is missing or blocked
        return False


def _public_names() -> list[str]:
    """The names of the table whose modules can be imported here: without the symbolic extra
    the symbolic backend's names are not offered to ``from del_core import *``."""
    missing = tuple(package for package, library in _NEEDS.items() if not _installed(library))
    return [name for name, module in _EXPORTS.items()
            if not any(module == package or module.startswith(package + ".")
                       for package in missing)]


def __getattr__(name: str) -> object:
    """Import a public name (or a submodule such as ``del_core.io``) on first use; ``__all__``
    is the table's names that the installed extras allow."""
    if name == "__all__":
        value: object = _public_names()
        globals()[name] = value
        return value
    module = _EXPORTS.get(name)
    if module is not None:
        value = getattr(importlib.import_module(module), name)
    elif not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        value = importlib.import_module(f"{__name__}.{name}")
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
