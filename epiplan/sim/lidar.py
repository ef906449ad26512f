"""The simulated lidar (paper: 5 m range): exact ray casting on the world from a pose.

>>> from epiplan.sim.world import World
>>> world = World(width=10.0, height=10.0, circles=np.array([[5.0, 2.0, 1.0]]))
>>> scan = simulate_lidar(world, np.array([2.0, 2.0, 0.0]), LidarSettings(beam_count=4))
>>> scan.distances.round(6).tolist()  # east hits the circle, north open, west the wall, south
[2.0, 5.0, 2.0, 2.0]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from epiplan.geometry.conventions import as_pose
from epiplan.geometry.kinematics import wrap_angle
from epiplan.sim.world import World, WorldError

__all__ = ["LidarScan", "LidarSettings", "simulate_lidar"]


@dataclass(frozen=True)
class LidarSettings:
    """The simulated lidar (paper: 5 m range).

    Attributes:
        max_range: metres (5.0).
        beam_count: beams per scan, evenly spread over the field of view (360: one per degree,
            0.09 m apart at 5 m, so every 0.5 m cell in range is crossed by some beam).
        field_of_view: radians, centred on the heading (2 pi: all around).
    """

    max_range: float = 5.0
    beam_count: int = 360
    field_of_view: float = 2 * np.pi

    def __post_init__(self) -> None:
        if not self.max_range > 0:
            raise WorldError(f"LidarSettings.max_range: must be positive, got {self.max_range}")
        if self.beam_count < 1:
            raise WorldError(f"LidarSettings.beam_count: must be at least 1, got {self.beam_count}")
        if not 0 < self.field_of_view <= 2 * np.pi:
            raise WorldError(
                f"LidarSettings.field_of_view: must lie in (0, 2 pi], got {self.field_of_view}"
            )

    def beam_angles(self, heading: float) -> np.ndarray:
        """World-frame angle of every beam for a robot with this heading."""
        if np.isclose(self.field_of_view, 2 * np.pi):
            offsets = np.arange(self.beam_count) * (2 * np.pi / self.beam_count)
        else:
            offsets = np.linspace(-0.5, 0.5, self.beam_count) * self.field_of_view
        return wrap_angle(heading + offsets)


@dataclass(frozen=True, eq=False)
class LidarScan:
    """One scan: where each beam went and whether it ended on a surface.

    Attributes:
        origin: ``(2,)`` sensor position.
        angles: ``(B,)`` world-frame beam angles.
        distances: ``(B,)`` distance to the first surface, or the range when none.
        endpoints: ``(B, 2)`` end point of each beam.
        hits: ``(B,)`` whether the beam ended on a surface within range.
    """

    origin: np.ndarray
    angles: np.ndarray
    distances: np.ndarray
    endpoints: np.ndarray
    hits: np.ndarray


def simulate_lidar(
    world: World, pose: np.ndarray, settings: LidarSettings = LidarSettings()
) -> LidarScan:
    """Scan the world from a pose ``[x, y, theta]`` (robots do not see one another)."""
    state = as_pose(pose, "simulate_lidar: pose", WorldError)
    origin = state[:2].copy()
    angles = settings.beam_angles(float(state[2]))
    distances, hits = world.cast_rays(origin, angles, settings.max_range)
    endpoints = origin + distances[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    return LidarScan(origin, angles, distances, endpoints, hits)
