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

from del_core.symbolic.checker import SymbolicChecker  # noqa: E402
from del_core.symbolic.comparison import same_structure  # noqa: E402
from del_core.symbolic.structures import (  # noqa: E402
    BeliefStructure,
    KnowledgeStructure,
    Structure,
)
from del_core.symbolic.transformers import announce, transform, update  # noqa: E402
from del_core.symbolic.translation import to_explicit, to_symbolic, translate  # noqa: E402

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
