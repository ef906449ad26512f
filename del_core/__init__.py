"""del_core: dynamic epistemic logic — formulas, Kripke and event models, product update,
bisimulation contraction and a vectorised model checker.

>>> from del_core import load_model, parse
>>> model = load_model("examples/muddy3.json")          # doctest: +SKIP
>>> model.check("K_c0 m0")                               # doctest: +SKIP
False
>>> str(parse("(p & q) | r"))
'p & q | r'
"""

from del_core.convert import from_networkx, to_networkx
from del_core.errors import (
    DelError,
    FormulaSyntaxError,
    ModelError,
    UnknownAgentError,
    UpdateError,
)
from del_core.io import (
    ModelFile,
    dumps_event_model,
    dumps_model,
    event_model_from_dict,
    event_model_to_dict,
    load_event_model,
    load_model,
    load_model_file,
    model_from_dict,
    model_to_dict,
    save_event_model,
    save_model,
)
from del_core.models.builders import from_indistinguishability, from_observations
from del_core.models.event_builders import (
    announcement_event,
    factual_change_event,
    observed_action_event,
    private_announcement_event,
    semi_private_announcement_event,
)
from del_core.models.events import EventModel
from del_core.models.frames import (
    frame_report,
    is_equivalence,
    is_euclidean,
    is_kd45,
    is_reflexive,
    is_s5,
    is_serial,
    is_symmetric,
    is_transitive,
)
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.models.renaming import rename_worlds
from del_core.models.submodels import generated_submodel, reachable_worlds, without_false_atoms
from del_core.semantics.bisimulation import (
    bisimilar,
    bisimilar_models,
    bisimulation_classes,
    contract,
)
from del_core.semantics.checker import Checker, check, extension, holds_at, worlds_where
from del_core.semantics.explain import Explanation, explain
from del_core.semantics.revision import contradicted_agents, revise_beliefs
from del_core.semantics.update import announce, product_update, product_with_origins
from del_core.syntax.analysis import (
    agents,
    atom_keys,
    atoms,
    depth,
    event_model_names,
    modal_depth,
    size,
    subformulas,
)
from del_core.syntax.formula import (
    And,
    Announcement,
    AnnouncementDual,
    Atom,
    AtomicFormula,
    Believes,
    Bottom,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Observes,
    Or,
    Predicate,
    Top,
)
from del_core.syntax.latex import to_latex
from del_core.syntax.parser import parse
from del_core.syntax.printer import to_text

__version__ = "0.1.0"

__all__ = [
    "And", "Announcement", "AnnouncementDual", "Atom", "AtomicFormula", "Believes", "Bottom",
    "Checker", "CommonBelief", "CommonKnowledge", "DelError", "DistributedKnowledge",
    "EventModel", "EventUpdate", "EventUpdateDual", "EverybodyKnows", "Explanation", "Formula",
    "FormulaSyntaxError", "Iff", "Implies", "KripkeModel", "Knows", "KnowsWhether", "ModelError",
    "ModelFile", "Not", "Observes", "Or", "Partition", "Predicate", "Relation",
    "SparseRelation", "Top", "UnknownAgentError", "UpdateError",
    "agents", "announce", "announcement_event", "atom_keys", "atoms", "bisimilar",
    "bisimilar_models", "contradicted_agents", "generated_submodel", "reachable_worlds",
    "rename_worlds", "revise_beliefs", "without_false_atoms",
    "bisimulation_classes", "check", "contract", "depth", "dumps_event_model", "dumps_model",
    "event_model_from_dict", "event_model_names", "event_model_to_dict", "explain",
    "extension", "factual_change_event", "frame_report", "from_indistinguishability",
    "from_networkx", "from_observations", "holds_at", "is_equivalence", "is_euclidean",
    "is_kd45", "is_reflexive", "is_s5", "is_serial", "is_symmetric", "is_transitive",
    "load_event_model", "load_model", "load_model_file", "modal_depth", "model_from_dict",
    "model_to_dict", "observed_action_event", "parse", "private_announcement_event",
    "product_update", "product_with_origins", "save_event_model", "save_model",
    "semi_private_announcement_event", "size", "subformulas", "to_latex", "to_networkx",
    "to_text", "worlds_where",
]
