"""Unique integer keys and the inverse map, by a stable sort.

The mesh's edge numbering and the Hessian's sparsity pattern both number pairs (of
vertices, of unknowns) that arrive element by element, with many repeats. Their keys come
in long ascending runs, which the merge sort behind ``kind="stable"`` takes in a fraction
of the time of `numpy.unique`'s default sort.
"""

from __future__ import annotations

import numpy as np


def unique_with_inverse(key: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The sorted unique values of an integer array and where each entry went.

    Same result as ``np.unique(key, return_inverse=True)`` for a 1-D array.

    Parameters
    ----------
    key : ndarray of int, 1-D

    Returns
    -------
    unique : ndarray
        The distinct values, ascending.
    inverse : ndarray of intp
        ``unique[inverse] == key``.

    Example
    -------
    >>> import numpy as np
    >>> unique, inverse = unique_with_inverse(np.array([5, 3, 5, 1]))
    >>> unique.tolist(), inverse.tolist()
    ([1, 3, 5], [2, 1, 2, 0])
    """
    key = np.asarray(key)
    order = np.argsort(key, kind="stable")
    ordered = key[order]
    first = np.empty(ordered.size, bool)
    first[:1] = True
    np.not_equal(ordered[1:], ordered[:-1], out=first[1:])
    starts = np.flatnonzero(first)
    inverse = np.empty(key.size, np.intp)
    inverse[order] = np.repeat(np.arange(starts.size), np.diff(starts, append=key.size))
    return ordered[starts], inverse
