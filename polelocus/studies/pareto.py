"""Pareto dominance of evaluated designs (every objective minimised).

:func:`non_dominated` marks the rows of an objective table that no other row dominates.
Row ``j`` dominates row ``i`` when it is no worse in every objective and better in at
least one: ``all(F[j] <= F[i]) and any(F[j] < F[i])``. A row with any NaN (a failed
evaluation) is never in the front and never dominates another row; rows equal to each
other do not dominate each other, so every copy of a non-dominated row is kept.
"""

import numpy as np

from polelocus.errors import ParameterError

__all__ = ["non_dominated"]

_BLOCK = 256  # rows compared at once: a (256, n, m) boolean block per step


def non_dominated(F):
    """Mask of the rows of ``F`` that no other row dominates (minimisation).

    Parameters
    ----------
    F : array_like of float, shape (n, m)
        Objectives of ``n`` designs, ``m >= 1`` objectives each, in the objectives'
        own units; every objective is minimised. A row with any NaN marks a failed
        evaluation. Infinities are ordinary values (``+inf`` is worse than any number).

    Returns
    -------
    ndarray of bool, shape (n,)
        True for the rows in the Pareto front: rows without NaN that no row without NaN
        dominates. Duplicates of a non-dominated row are all True.

    Raises
    ------
    ParameterError
        ``F`` is not a two-dimensional array of numbers with at least one column.

    Notes
    -----
    Row ``j`` dominates row ``i`` when ``all(F[j] <= F[i])`` and ``any(F[j] < F[i])``.
    Every pair is compared, vectorised in blocks of rows: O(n^2 m) time and O(n m)
    memory per row of a block, fine for ``n`` up to a few thousand.
    """
    try:
        F = np.asarray(F, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError("F", f"must be an array of numbers ({exc})") from None
    if F.ndim != 2 or F.shape[1] < 1:
        raise ParameterError("F", f"must have shape (n, m) with m >= 1, got shape {F.shape}")
    valid = ~np.isnan(F).any(axis=1)
    G = F[valid]
    keep = np.ones(G.shape[0], dtype=bool)
    for start in range(0, G.shape[0], _BLOCK):
        rows = G[start:start + _BLOCK, None, :]          # (b, 1, m): the rows judged
        no_worse = (G[None, :, :] <= rows).all(axis=2)   # (b, n): G[j] <= row everywhere
        better = (G[None, :, :] < rows).any(axis=2)      # (b, n): G[j] < row somewhere
        keep[start:start + _BLOCK] = ~(no_worse & better).any(axis=1)
    mask = np.zeros(F.shape[0], dtype=bool)
    mask[valid] = keep
    return mask
