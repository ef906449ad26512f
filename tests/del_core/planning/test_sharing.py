"""Equal sub-formulas made one object (:func:`del_core.planning.sharing.shared`)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from del_core.planning.sharing import shared
from del_core.syntax.analysis import subformulas
from del_core.testing.formulas import formulas


@given(st.lists(formulas(agents=("a", "b"), atoms=("p", "q")), min_size=1, max_size=5))
def test_shared_formulas_are_equal_and_equal_parts_are_one_object(given_formulas):
    result = shared(given_formulas)
    assert result == given_formulas
    seen: dict = {}
    for formula in result:
        for node in subformulas(formula):
            assert seen.setdefault(node, node) is node
            for child in node.children():
                assert seen[child] is child  # the children of a shared node are shared too
