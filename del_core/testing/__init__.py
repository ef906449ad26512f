"""Hypothesis strategies for property-testing your own models and formulas.

They need the ``testing`` extra (``pip install 'epiplan[testing]'``, which installs Hypothesis);
without it, importing this package raises :class:`~del_core.extras.MissingExtraError`.

>>> from hypothesis import given
>>> from del_core.testing import formulas, kripke_models
"""

from del_core.extras import require

require("hypothesis", "testing", "del_core.testing")

from del_core.testing.events import event_models  # noqa: E402
from del_core.testing.formulas import formula_texts, formulas  # noqa: E402
from del_core.testing.models import kripke_models, pointed_models  # noqa: E402

__all__ = ["event_models", "formula_texts", "formulas", "kripke_models", "pointed_models"]
