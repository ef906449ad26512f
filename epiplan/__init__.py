"""epiplan: epistemic prediction and planning with implicit coordination for multi-robot teams."""

__version__ = "0.1.0"
