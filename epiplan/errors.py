"""The one error tree of epiplan: every failure a caller can cause is an ``EpiplanError``."""

from __future__ import annotations

__all__ = ["AssignmentError", "EpiplanError", "MissingExtraError"]


class EpiplanError(ValueError):
    """Base of every error epiplan raises on bad input (settings, arrays, scenarios)."""


class MissingExtraError(EpiplanError, ModuleNotFoundError):
    """An optional library is not installed; the message names the extra that installs it
    (``pip install 'epiplan[planner]'``)."""


class AssignmentError(EpiplanError):
    """Bad input to the frontier assignment: shapes, bounds, costs, or a solver failure
    (``epiplan.geometry.assignment`` and ``epiplan.geometry.costs``)."""
