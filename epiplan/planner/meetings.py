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
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from epiplan.config import TeamConfig
    from epiplan.planner.particles import Particles

__all__ = ["PendingMeeting", "catch_up_time", "meeting_opens"]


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


def meeting_opens(particles: Particles, anchor: int, time: float, earliest: float,
                  config: TeamConfig, distance: float | None = None) -> bool:
    """Whether a meeting of the anchor particles starts at ``time``: they are pairwise within
    ``distance`` (the meeting distance by default), the particles seek each other (t_r >= tau)
    and ``time`` is no earlier than ``earliest`` (the robots could have reached them since the
    last advance). A reunion is the meeting itself (case iv) when the particles are within the
    range and twice the presence distance: robots present at them could be in contact."""
    beliefs = particles.common_beliefs(anchor)
    gaps = np.linalg.norm(beliefs[:, None, :] - beliefs[None, :, :], axis=2)
    too_soon = time < max(earliest, particles.contact.time + config.rendezvous_threshold)
    limit = config.meeting_distance if distance is None else distance
    return bool(gaps.max() <= limit and not too_soon)
