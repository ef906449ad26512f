"""The frontier set F of the paper's Preliminaries: free cells next to unknown ones, and their
connected clusters.

>>> F, U = CellState.FREE, CellState.UNKNOWN
>>> frontier_mask(np.array([[F, F, U]])).astype(int).tolist()
[[0, 1, 0]]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from epiplan.geometry.grid import CellState, GridError, cell_centers

__all__ = ["FrontierClusters", "cluster_frontiers", "frontier_mask"]


def _structure(connectivity: int) -> np.ndarray:
    """The 3x3 neighbourhood of 4- or 8-adjacency."""
    if connectivity not in (4, 8):
        raise GridError(f"connectivity: must be 4 or 8, got {connectivity}")
    return ndimage.generate_binary_structure(2, 1 if connectivity == 4 else 2)


def frontier_mask(states: np.ndarray, connectivity: int = 4) -> np.ndarray:
    """The frontier set F: free cells adjacent to an unknown cell (Preliminaries).

    Adjacency is 4 (edge-sharing; the default, so a frontier cell touches the unknown region
    along a side the lidar can see through) or 8 (also corner-sharing). Occupied cells are never
    frontier cells, and the outside of the map is not unknown.

    >>> F, O, U = CellState.FREE, CellState.OCCUPIED, CellState.UNKNOWN
    >>> frontier_mask(np.array([[F, F, U], [F, O, U]])).astype(int).tolist()
    [[0, 1, 0], [0, 0, 0]]
    """
    cells = np.asarray(states)
    if cells.ndim != 2:
        raise GridError(f"frontier_mask: states must be 2-D, got shape {cells.shape}")
    unknown_near = ndimage.binary_dilation(
        cells == CellState.UNKNOWN, structure=_structure(connectivity)
    )
    return (cells == CellState.FREE) & unknown_near


@dataclass(frozen=True, eq=False)
class FrontierClusters:
    """Connected groups of frontier cells.

    Attributes:
        labels: ``(ny, nx)`` int array, 0 off the frontier, cluster ``k`` labelled ``k + 1``.
        sizes: ``(K,)`` number of cells of each cluster.
        centroids: ``(K, 2)`` mean of each cluster's cell centres (may lie off the frontier).
        representatives: ``(K, 2)`` centre of the member cell nearest to each centroid, a goal
            that is always a free frontier cell.
    """

    labels: np.ndarray
    sizes: np.ndarray
    centroids: np.ndarray
    representatives: np.ndarray


def cluster_frontiers(
    frontier: np.ndarray, resolution: float = 0.5, connectivity: int = 8, min_size: int = 1
) -> FrontierClusters:
    """Group frontier cells into connected components (8-adjacent by default) and summarise them.

    Clusters with fewer than ``min_size`` cells are dropped. Clusters are numbered in the order of
    their first cell in row-major order.

    >>> mask = np.array([[1, 1, 0, 0], [0, 0, 0, 1]], dtype=bool)
    >>> clusters = cluster_frontiers(mask, resolution=1.0)
    >>> clusters.sizes.tolist(), clusters.centroids.tolist()
    ([2, 1], [[1.0, 0.5], [3.5, 1.5]])
    """
    mask = np.asarray(frontier, dtype=bool)
    labels, count = ndimage.label(mask, structure=_structure(connectivity))
    sizes = np.bincount(labels.ravel(), minlength=count + 1)[1:]
    kept = np.flatnonzero(sizes >= min_size)
    relabel = np.zeros(count + 1, dtype=labels.dtype)
    relabel[kept + 1] = np.arange(1, len(kept) + 1)
    labels = relabel[labels]
    members = np.argwhere(labels > 0)
    member_labels = labels[members[:, 0], members[:, 1]] - 1
    points = cell_centers(members, resolution)
    sizes = sizes[kept]
    sums = np.stack(
        [np.bincount(member_labels, points[:, axis], minlength=len(kept)) for axis in (0, 1)],
        axis=1,
    )
    centroids = sums / np.maximum(sizes, 1)[:, None]
    distance = np.linalg.norm(points - centroids[member_labels], axis=1)
    order = np.lexsort((distance, member_labels))
    _, first = np.unique(member_labels[order], return_index=True)
    representatives = points[order[first]].reshape(-1, 2)
    return FrontierClusters(labels, sizes, centroids, representatives)
