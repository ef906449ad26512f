"""The symbolic backend: knowledge structures and belief structures on BDDs (``dd.cudd``).

It needs the ``symbolic`` extra (``pip install 'epiplan[symbolic]'``, which installs ``dd``
with its CUDD bindings); without it, importing this package raises
:class:`~del_core.extras.MissingExtraError` naming the extra.

>>> from del_core.symbolic import KnowledgeStructure, announce
>>> muddy = KnowledgeStructure(["m0", "m1"], "true", {"c0": ["m1"], "c1": ["m0"]},
...                            actual=["m0", "m1"])
>>> after = announce(muddy, "m0 | m1")
>>> after.check("!Kw_c0 m0 & !Kw_c1 m1"), announce(after, "!Kw_c0 m0 & !Kw_c1 m1").check("K_c0 m0")
(True, True)
"""

from del_core.extras import require

require("dd.cudd", "symbolic", "del_core.symbolic")

from typing import TYPE_CHECKING  # noqa: E402

from del_core.lazy import lazy_attributes  # noqa: E402

# Each public name and its module, imported on first use: checking a structure file does not
# load the translations to and from Kripke models (numpy).
_EXPORTS = {
    "BeliefStructure": "structures",
    "KnowledgeStructure": "structures",
    "Structure": "structures",
    "SymbolicChecker": "checker",
    "announce": "transformers",
    "same_structure": "comparison",
    "to_explicit": "translation",
    "to_symbolic": "translation",
    "transform": "transformers",
    "translate": "translation",
    "update": "transformers",
}

if TYPE_CHECKING:
    from del_core.symbolic.checker import SymbolicChecker
    from del_core.symbolic.comparison import same_structure
    from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure, Structure
    from del_core.symbolic.transformers import announce, transform, update
    from del_core.symbolic.translation import to_explicit, to_symbolic, translate

__all__ = [
    "BeliefStructure",
    "KnowledgeStructure",
    "Structure",
    "SymbolicChecker",
    "announce",
    "same_structure",
    "to_explicit",
    "to_symbolic",
    "transform",
    "translate",
    "update",
]

__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS, globals())
