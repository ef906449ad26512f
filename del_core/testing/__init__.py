"""Hypothesis strategies for property-testing your own models and formulas.

>>> from hypothesis import given
>>> from del_core.testing import formulas, kripke_models
"""

from del_core.testing.events import event_models
from del_core.testing.formulas import formula_texts, formulas
from del_core.testing.models import kripke_models, pointed_models

__all__ = ["event_models", "formula_texts", "formulas", "kripke_models", "pointed_models"]
