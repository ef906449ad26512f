"""The building blocks of relations as plain numpy arrays: read-only arrays, compressed rows
made from pairs of worlds, and the checks of their shape and range. :mod:`del_core.models.relations`
builds partitions and sparse relations from them.

>>> import numpy as np
>>> indptr, indices = compressed_rows(np.array([1, 0, 1]), np.array([0, 1, 0]), 2)
>>> indptr.tolist(), indices.tolist()
([0, 1, 2], [1, 0])
"""

from __future__ import annotations

import numpy as np

from del_core.errors import ModelError

__all__ = ["DENSE_WORLDS", "check_range", "check_square", "compressed_rows", "readonly",
           "truth"]


def readonly(array: np.ndarray) -> np.ndarray:
    """``array`` itself, made read-only: the one contract for every array del_core hands out
    (labels, valuations, extensions, origins). Pass an array no caller can still write: a new
    one or a private copy; it is not copied here.

    >>> readonly(np.zeros(2)).flags.writeable
    False
    """
    array.setflags(write=False)
    return array


DENSE_WORLDS = 64
"""Relations over at most this many worlds keep their boolean matrix (4 kB at most) and take
boxes and diamonds as one matrix product: on the small models of a plan search that is a few
times faster than the sums over blocks or rows, which larger relations use."""


def truth(extension: np.ndarray) -> np.ndarray:
    """``extension`` as booleans (it usually is one already)."""
    return extension if extension.dtype == bool else extension.astype(bool)


def check_square(n_rows: int, n_columns: int) -> None:
    """A ``ModelError`` unless a relation's matrix is square."""
    if n_rows != n_columns:
        raise ModelError(f"SparseRelation: the matrix must be square, not {n_rows} x "
                         f"{n_columns}")


def check_range(worlds: np.ndarray, n_worlds: int) -> None:
    """A ``ModelError`` naming the first of ``worlds`` outside 0..n_worlds-1, if any."""
    if worlds.size and (worlds.min() < 0 or worlds.max() >= n_worlds):
        bad = int(worlds[(worlds < 0) | (worlds >= n_worlds)][0])
        raise ModelError(f"SparseRelation: world {bad} out of range 0..{n_worlds - 1}")


def compressed_rows(rows: np.ndarray, columns: np.ndarray, n_worlds: int
                    ) -> tuple[np.ndarray, np.ndarray]:
    """``(indptr, indices)`` of the pairs (``rows[k]``, ``columns[k]``): rows sorted, repeats
    dropped."""
    rows, columns = rows.astype(np.int64, copy=False), columns.astype(np.int64, copy=False)
    check_range(rows, n_worlds)
    check_range(columns, n_worlds)
    order = np.lexsort((columns, rows))
    rows, columns = rows[order], columns[order]
    if rows.size > 1:
        fresh = np.ones(rows.size, dtype=bool)
        fresh[1:] = (rows[1:] != rows[:-1]) | (columns[1:] != columns[:-1])
        rows, columns = rows[fresh], columns[fresh]
    indptr = np.zeros(n_worlds + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=n_worlds), out=indptr[1:])
    return indptr, columns
