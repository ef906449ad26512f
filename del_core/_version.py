"""The version of the distribution (``epiplan``) that carries del_core; the package root and
``del-check --version`` read it from here."""

__version__ = "0.1.0"
