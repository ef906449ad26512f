"""Distances from points to line segments, vectorised: the one implementation behind the
controller's swept-chord bound (``tracking``) and the world's clearance (``sim.world``).

>>> segment_distances(np.array([[0.0, 0.0]]), np.array([[2.0, 0.0]]), np.array([[1.0, 1.0]]))
array([[1.]])
"""

from __future__ import annotations

import numpy as np

__all__ = ["segment_distances"]


def segment_distances(starts: np.ndarray, ends: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distances ``(S, M)`` from each segment ``starts[s] -> ends[s]`` to each point ``points[m]``.

    The nearest point of a segment is the projection clipped to its ends; a segment of zero
    length is its start point (no division by zero). Arrays are ``(S, 2)``, ``(S, 2)``,
    ``(M, 2)``, unchecked (callers hold checked arrays).

    >>> segment_distances(np.zeros((2, 2)), np.array([[0.0, 0.0], [0.0, 3.0]]),
    ...                   np.array([[4.0, 0.0], [0.0, 5.0]])).tolist()
    [[4.0, 5.0], [4.0, 2.0]]
    """
    chords = ends - starts
    squared = np.einsum("sk,sk->s", chords, chords)
    offsets = points[None, :, :] - starts[:, None, :]
    along = np.einsum("smk,sk->sm", offsets, chords)
    fraction = np.divide(along, squared[:, None], out=np.zeros_like(along),
                         where=squared[:, None] > 0)
    gaps = offsets - np.clip(fraction, 0.0, 1.0)[..., None] * chords[:, None, :]
    return np.hypot(gaps[..., 0], gaps[..., 1])
