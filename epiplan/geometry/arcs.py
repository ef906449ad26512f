"""Lower bounds on the distance from unicycle arcs to points, exact up to rounding: the
tracking controller's safety filter rests on them.

For a turning arc, the distance from a point to its turning circle where the point's bearing
from the circle's centre falls within the arc's angular span, else to the nearer end of the arc,
less 1 nm for rounding; for a straight or nearly straight one (a turn below 1 microradian), the
distance to its chord less its sagitta.

>>> import numpy as np
>>> swept_distances(np.array([[0.0, 0.0, 0.0]]), np.array([1.0]), np.array([0.0]), 1.0,
...                 np.array([[0.5, 1.0]])).round(6).tolist()
[[1.0]]
"""

from __future__ import annotations

import numpy as np

from epiplan.geometry.kinematics import unicycle_step
from epiplan.geometry.segments import segment_distances

__all__ = ["ROUNDING", "STRAIGHT_TURN", "swept_distances"]

STRAIGHT_TURN = 1e-6  # rad: below this turn an arc is bounded by its chord (sagitta < 1e-7 L)
ROUNDING = 1e-9  # m taken off the exact arc distances, so rounding never makes them too large


def swept_distances(
    starts: np.ndarray, speeds: np.ndarray, rates: np.ndarray, duration: float, points: np.ndarray
) -> np.ndarray:
    """Lower bounds ``(K, M)`` on the distance from each arc to each point (the module docstring).

    Arc k starts at pose ``starts[k]`` and holds ``(speeds[k], rates[k])`` for ``duration``.
    """
    origins = starts[:, :2]
    ends = unicycle_step(starts, speeds, rates, duration)[:, :2]
    chords = ends - origins
    lengths = np.hypot(chords[:, 0], chords[:, 1])
    turns = rates * duration
    curved = (np.abs(turns) > STRAIGHT_TURN) & (speeds != 0)
    distances = np.empty((speeds.size, points.shape[0]))
    straight = ~curved
    if straight.any():
        sagitta = 0.5 * lengths[straight] * np.tan(0.25 * np.abs(turns[straight]))
        distances[straight] = (
            segment_distances(origins[straight], ends[straight], points) - sagitta[:, None]
        )
    if curved.any():
        headings = starts[curved, 2]
        radii = speeds[curved] / rates[curved]  # signed: the centre lies to the left when > 0
        centres = origins[curved] + radii[:, None] * np.stack(
            [-np.sin(headings), np.cos(headings)], axis=1
        )
        from_centre = origins[curved] - centres
        to_points = points[None, :, :] - centres[:, None, :]
        cross = from_centre[:, None, 0] * to_points[..., 1] - from_centre[:, None, 1] * to_points[
            ..., 0
        ]
        dot = from_centre[:, None, 0] * to_points[..., 0] + from_centre[:, None, 1] * to_points[
            ..., 1
        ]
        # bearing of each point from the centre, measured from the start in the turning direction
        bearing = np.arctan2(np.sign(rates[curved])[:, None] * cross, dot) % (2 * np.pi)
        within = bearing <= np.abs(turns[curved])[:, None]
        to_circle = np.abs(np.hypot(to_points[..., 0], to_points[..., 1]) - np.abs(radii)[:, None])
        to_ends = np.minimum(
            np.linalg.norm(points[None, :, :] - origins[curved, None, :], axis=2),
            np.linalg.norm(points[None, :, :] - ends[curved, None, :], axis=2),
        )
        distances[curved] = np.where(within, to_circle, to_ends) - ROUNDING
    return distances
