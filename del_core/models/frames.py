"""Frame properties of accessibility relations, so users can see which logic their model obeys.

Each property is answered without a Python loop over worlds: a ``Partition`` is an equivalence
relation by construction (reflexive, symmetric, transitive, euclidean and serial), and a
sparse relation R is tested with sparse matrix algebra:

- reflexive: every diagonal entry of R is set (axiom T: K φ → φ);
- symmetric: R = Rᵀ (axiom B: φ → K ¬K ¬φ);
- transitive: R·R ⊆ R (axiom 4: K φ → K K φ);
- euclidean: Rᵀ·R ⊆ R, i.e. w R v and w R u imply v R u (axiom 5: ¬K φ → K ¬K φ);
- serial: every row of R has an entry (axiom D: K φ → ¬K ¬φ).

>>> from del_core.models.relations import Partition, SparseRelation
>>> believes = SparseRelation.from_edges([(0, 1), (1, 1)], 2)
>>> is_kd45(believes), is_s5(believes), is_s5(Partition.total(2))
(True, False, True)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, as_relation

if TYPE_CHECKING:
    import scipy.sparse as sp

    RelationLike = Relation | sp.spmatrix | np.ndarray
    """What the frame tests accept: a relation, a scipy sparse matrix or a dense matrix."""

__all__ = [
    "is_reflexive",
    "is_symmetric",
    "is_transitive",
    "is_euclidean",
    "is_serial",
    "is_equivalence",
    "is_s5",
    "is_kd45",
    "equivalence_partition",
    "frame_name",
    "frame_report",
]

def _matrix(relation: RelationLike) -> sp.csr_matrix | None:
    """The relation's boolean CSR matrix, or None for a partition (which needs no algebra)."""
    relation = as_relation(relation)
    return None if isinstance(relation, Partition) else relation.to_csr()


def _contained(inner: sp.csr_matrix, outer: sp.csr_matrix) -> bool:
    """Whether every pair of ``inner`` is a pair of ``outer``."""
    return (inner.astype(bool) > outer).nnz == 0


def is_reflexive(relation: RelationLike) -> bool:
    """Whether w R w for every world w (the frames of axiom T).

    >>> from del_core.models.relations import SparseRelation
    >>> is_reflexive(SparseRelation.from_edges([(0, 0), (1, 1), (0, 1)], 2))
    True
    """
    matrix = _matrix(relation)
    return matrix is None or bool(matrix.diagonal().all())


def is_symmetric(relation: RelationLike) -> bool:
    """Whether w R v implies v R w (the frames of axiom B).

    >>> from del_core.models.relations import SparseRelation
    >>> is_symmetric(SparseRelation.from_edges([(0, 1)], 2))
    False
    """
    matrix = _matrix(relation)
    return matrix is None or (matrix != matrix.T).nnz == 0


def is_transitive(relation: RelationLike) -> bool:
    """Whether w R v and v R u imply w R u, i.e. R·R ⊆ R (the frames of axiom 4).

    >>> from del_core.models.relations import SparseRelation
    >>> is_transitive(SparseRelation.from_edges([(0, 1), (1, 2)], 3))
    False
    """
    matrix = _matrix(relation)
    return matrix is None or _contained(matrix @ matrix, matrix)


def is_euclidean(relation: RelationLike) -> bool:
    """Whether w R v and w R u imply v R u, i.e. Rᵀ·R ⊆ R (the frames of axiom 5).

    >>> from del_core.models.relations import SparseRelation
    >>> is_euclidean(SparseRelation.from_edges([(0, 1), (1, 1)], 2))
    True
    """
    matrix = _matrix(relation)
    return matrix is None or _contained(matrix.T @ matrix, matrix)


def is_serial(relation: RelationLike) -> bool:
    """Whether every world has a successor (the frames of axiom D: no belief in ⊥).

    >>> from del_core.models.relations import SparseRelation
    >>> is_serial(SparseRelation.from_edges([(0, 1)], 2))
    False
    """
    matrix = _matrix(relation)
    return matrix is None or bool(np.all(np.diff(matrix.indptr) > 0))


def is_equivalence(relation: RelationLike) -> bool:
    """Whether the relation is reflexive, symmetric and transitive (an S5 frame).

    >>> from del_core.models.relations import SparseRelation
    >>> is_equivalence(SparseRelation.from_edges([(0, 0), (1, 1), (0, 1), (1, 0)], 2))
    True
    """
    return is_reflexive(relation) and is_symmetric(relation) and is_transitive(relation)


def equivalence_partition(relation: RelationLike) -> Partition | None:
    """The partition of an equivalence relation (its blocks are the connected components), or
    None when the relation is not an equivalence. Builders use it to store S5 relations in the
    fast form.

    >>> from del_core.models.relations import SparseRelation
    >>> equivalence_partition(SparseRelation.from_edges([(0, 0), (1, 1), (0, 1), (1, 0),
    ...                                                  (2, 2)], 3))
    Partition(blocks=[[0, 1], [2]])
    >>> equivalence_partition(SparseRelation.from_edges([(0, 1)], 2)) is None
    True
    """
    relation = as_relation(relation)
    if isinstance(relation, Partition):
        return relation
    if not is_equivalence(relation):
        return None
    from scipy.sparse import csgraph  # imported when first needed
    _, labels = csgraph.connected_components(relation.to_csr(), directed=False)
    return Partition(labels)


def _relations(subject: KripkeModel | RelationLike,
               pick: Callable[[KripkeModel, str], Relation]) -> list[Relation]:
    if isinstance(subject, KripkeModel):
        return [pick(subject, agent) for agent in subject.agents]
    return [as_relation(subject)]


def is_s5(subject: KripkeModel | RelationLike) -> bool:
    """Whether every knowledge relation of the model (or the one relation given) is an
    equivalence: K obeys S5 (K, T, 4, 5).

    >>> from del_core.models.relations import SparseRelation
    >>> is_s5(SparseRelation.from_edges([(0, 0), (0, 1), (1, 1)], 2))
    False
    """
    return all(is_equivalence(relation)
               for relation in _relations(subject, KripkeModel.knowledge_relation))


def is_kd45(subject: KripkeModel | RelationLike) -> bool:
    """Whether every belief relation of the model (each agent's explicit one, else its
    knowledge relation), or the one relation given, is serial, transitive and euclidean: B
    obeys KD45 (consistent, positively and negatively introspective belief).

    >>> from del_core.models.relations import SparseRelation
    >>> is_kd45(SparseRelation.from_edges([(0, 1)], 2))
    False
    """
    return all(is_serial(relation) and is_transitive(relation) and is_euclidean(relation)
               for relation in _relations(subject, KripkeModel.belief_relation))


# The standard systems from strongest to weakest, each with the frame properties that make it
# sound; a relation is named after the first whose properties it has.
_FRAMES: tuple[tuple[str, frozenset[str]], ...] = (
    ("S5", frozenset({"reflexive", "symmetric", "transitive"})),
    ("KD45", frozenset({"serial", "transitive", "euclidean"})),
    ("S4", frozenset({"reflexive", "transitive"})),
    ("K45", frozenset({"transitive", "euclidean"})),
    ("KD4", frozenset({"serial", "transitive"})),
    ("K4", frozenset({"transitive"})),
    ("T", frozenset({"reflexive"})),
    ("KD", frozenset({"serial"})),
    ("K", frozenset()),
)

_PROPERTIES: tuple[tuple[str, Callable[[RelationLike], bool]], ...] = (
    ("reflexive", is_reflexive),
    ("symmetric", is_symmetric),
    ("transitive", is_transitive),
    ("euclidean", is_euclidean),
    ("serial", is_serial),
)


def _properties(relation: Relation) -> dict[str, bool]:
    return {name: test(relation) for name, test in _PROPERTIES}


def _frame_of(properties: dict[str, bool]) -> str:
    held = {name for name, value in properties.items() if value}
    return next(name for name, needed in _FRAMES if needed <= held)


def frame_name(relation: RelationLike) -> str:
    """The strongest of S5, KD45, S4, K45, KD4, K4, T, KD, K whose frame conditions the
    relation meets.

    >>> from del_core.models.relations import SparseRelation
    >>> frame_name(SparseRelation.from_edges([(0, 0), (0, 1), (1, 1)], 2))
    'S4'
    """
    return _frame_of(_properties(as_relation(relation)))


def _describe(relation: Relation) -> dict[str, object]:
    properties = _properties(relation)
    return {
        "representation": "partition" if isinstance(relation, Partition) else "edges",
        **properties,
        "frame": _frame_of(properties),
    }


def frame_report(model: KripkeModel) -> dict[str, dict[str, dict[str, object]]]:
    """Per agent, the frame properties of its knowledge and belief relations.

    ``report[agent]["knowledge"]`` and ``report[agent]["belief"]`` hold the representation
    (``partition`` or ``edges``), the five properties and the frame name (``frame_name``);
    the belief entry also says whether the relation is ``explicit`` (else it is the knowledge
    relation).

    >>> import numpy as np
    >>> from del_core.models.relations import Partition, SparseRelation
    >>> model = KripkeModel(("a",), ("w0", "w1"), (), np.zeros((2, 0)),
    ...                     {"a": Partition.total(2)}, (0,),
    ...                     belief={"a": SparseRelation.from_edges([(0, 1), (1, 1)], 2)})
    >>> report = frame_report(model)["a"]
    >>> report["knowledge"]["frame"], report["belief"]["frame"], report["belief"]["explicit"]
    ('S5', 'KD45', True)
    """
    report: dict[str, dict[str, dict[str, object]]] = {}
    for agent in model.agents:
        belief = _describe(model.belief_relation(agent))
        belief["explicit"] = agent in model.belief
        report[agent] = {"knowledge": _describe(model.knowledge[agent]), "belief": belief}
    return report
