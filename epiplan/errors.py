"""The one error tree of epiplan: every failure a caller can cause is an ``EpiplanError``."""

from __future__ import annotations

__all__ = ["EpiplanError"]


class EpiplanError(ValueError):
    """Base of every error epiplan raises on bad input (settings, arrays, scenarios)."""
