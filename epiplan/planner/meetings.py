"""The timing of a meeting of the anchor particles: its grace period and the catch-up after an
advance, both computed from what every robot shares (the particles, the behaviours' speeds),
so every robot judges the same meeting at the same step.

>>> import numpy as np
>>> positions = np.array([[[0.0, 0.0], [4.0, 0.0]], [[10.0, 0.0], [10.0, 3.0]]])
>>> catch_up_time(positions, np.array([[2.0, 1.0], [2.0, 1.0]]), before=1, after=2)
2.0
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PendingMeeting", "catch_up_time"]


@dataclass(frozen=True)
class PendingMeeting:
    """A meeting of the anchor particles in its grace period: its key (contact, anchor), when
    it started, whether the robot has been at its particle, and each teammate's latest word in
    it on being at theirs."""

    key: tuple[bytes, int]
    anchor: int
    start: float
    present: bool = False
    heard: tuple[tuple[int, bool], ...] = ()


def catch_up_time(positions: np.ndarray, speeds: np.ndarray, before: int, after: int) -> float:
    """After the anchor moved from ``before`` to ``after``: the longest any robot needs to go
    from its ``before`` particle to its ``after`` particle at the ``before`` behaviour's speed
    (``positions`` ``(N, B, 2)``, ``speeds`` ``(N, B)``), so that the next meeting does not
    start before the robots could be there."""
    gaps = np.linalg.norm(positions[:, before - 1] - positions[:, after - 1], axis=1)
    return float((gaps / np.maximum(speeds[:, before - 1], 1e-9)).max())
