"""Timing helpers shared by the benchmark scripts (run them as ``python benchmarks/NAME.py``)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

__all__ = ["median_milliseconds", "median_seconds", "timed"]


def timed(action: Callable[[], object]) -> float:
    """The wall time of one run of ``action``, in seconds."""
    start = time.perf_counter()
    action()
    return time.perf_counter() - start


def median_seconds(action: Callable[[], object], repeats: int) -> float:
    """The median wall time of ``action`` over ``repeats`` runs, in seconds (medians, because
    the machines are shared and noisy)."""
    return statistics.median(timed(action) for _ in range(repeats))


def median_milliseconds(action: Callable[[], object], repeats: int) -> float:
    """As :func:`median_seconds`, in milliseconds."""
    return 1e3 * median_seconds(action, repeats)
