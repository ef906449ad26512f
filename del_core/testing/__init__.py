"""Hypothesis strategies for property-testing your own models and formulas.

They need the ``testing`` extra (``pip install 'epiplan[testing]'``, which installs Hypothesis);
without it, importing this package raises :class:`~del_core.extras.MissingExtraError`.

>>> import del_core.testing
>>> from del_core.testing import formulas, kripke_models
>>> from del_core.syntax.parser import parse
>>> from hypothesis import given, settings
>>> @settings(max_examples=20)
... @given(del_core.testing.formulas.spellings(parse("K_a p")))
... def test_spellings_parse_back(text):
...     assert parse(text) == parse("K_a p")
>>> test_spellings_parse_back()
"""

from del_core.extras import require

require("hypothesis", "testing", "del_core.testing")

from del_core.testing.events import event_models  # noqa: E402
from del_core.testing.formulas import formula_texts, formulas, spellings  # noqa: E402
from del_core.testing.models import kripke_models, pointed_models  # noqa: E402
from del_core.testing.symbolic_events import symbolic_event_models  # noqa: E402

# The strategy ``formulas`` hides its module as the attribute del_core.testing.formulas, so it
# carries the module's other strategies too: del_core.testing.formulas.spellings(f) works.
formulas.spellings = spellings  # type: ignore[attr-defined]
formulas.formula_texts = formula_texts  # type: ignore[attr-defined]

__all__ = [
    "event_models",
    "formula_texts",
    "formulas",
    "kripke_models",
    "pointed_models",
    "spellings",
    "symbolic_event_models",
]
