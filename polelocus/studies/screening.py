"""Pole-metric screening: would ranking designs by a cheap pole metric find the best one?

Every design of a grid has a pole metric (cheap: one eigenvalue solve) and an objective
from a transient run (dear). :func:`screening` asks, for a few fractions ``f``: had only
the best ``f`` of the designs by metric been run, how many runs would that take, what
would the best of them be, and would it be the grid's best design? :func:`spearman`
gives the rank correlation of metric and objective over the whole grid.
"""

from dataclasses import dataclass
import math

import numpy as np

from polelocus.contract import Result
from polelocus.errors import ParameterError

__all__ = ["Screening", "screening", "spearman"]


def _vector(name, x):
    try:
        x = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(name, f"must be a one-dimensional array of numbers ({exc})") \
            from None
    if x.ndim != 1:
        raise ParameterError(name, f"must be one-dimensional, got shape {x.shape}")
    return x


def _average_ranks(x):
    """Ranks 1..n of ``x``; tied values share the mean of the ranks they span."""
    _, inverse, counts = np.unique(x, return_inverse=True, return_counts=True)
    last = np.cumsum(counts)                       # rank of the last of each tie group
    return (last - (counts - 1) / 2.0)[inverse]


def spearman(a, b):
    """Spearman rank correlation of ``a`` and ``b``, NaN pairs dropped.

    Parameters
    ----------
    a, b : array_like of float, shape (n,)
        Paired values (any units). A pair with NaN in either is left out.

    Returns
    -------
    float
        Pearson correlation of the ranks of the remaining pairs, in [-1, 1]; tied values
        take the average of the ranks they span. NaN when it is undefined: fewer than
        two pairs remain, or either side is constant over them.

    Raises
    ------
    ParameterError
        ``a`` or ``b`` is not one-dimensional, or their lengths differ.

    Notes
    -----
    ``rho = sum((r - mean r)(s - mean s)) / sqrt(sum((r - mean r)^2) sum((s - mean s)^2))``
    with ``r``, ``s`` the average ranks of ``a`` and ``b`` (as ``scipy.stats.spearmanr``).
    """
    a, b = _vector("a", a), _vector("b", b)
    if a.size != b.size:
        raise ParameterError("b", f"must have the length of a ({a.size}), got {b.size}")
    ok = ~(np.isnan(a) | np.isnan(b))
    if ok.sum() < 2:
        return math.nan
    r = _average_ranks(a[ok]) - (ok.sum() + 1) / 2.0   # the mean rank is (n + 1) / 2
    s = _average_ranks(b[ok]) - (ok.sum() + 1) / 2.0
    den = math.sqrt(float(r @ r) * float(s @ s))
    return math.nan if den == 0.0 else float(np.clip((r @ s) / den, -1.0, 1.0))


@dataclass(frozen=True, eq=False)
class Screening(Result):
    """What keeping the designs best by a pole metric would have found, per fraction.

    Designs are ranked by the metric (lower is better; ties by index); for a fraction
    ``f`` the first ``kept = max(1, ceil(f n_designs))`` are kept. Objectives are
    minimised; failed runs (NaN objective) are left out of every objective figure.

    Attributes
    ----------
    fractions : ndarray of float, shape (k,)
        The fractions ``f`` of the designs kept, each in (0, 1].
    kept : ndarray of int, shape (k,)
        Designs kept at each fraction, ``max(1, ceil(f n_designs))``.
    runs : ndarray of int, shape (k,)
        Transient runs the screening needs at each fraction: one per kept design, so
        equal to ``kept``.
    failed_kept : ndarray of int, shape (k,)
        Kept designs whose run failed (NaN objective).
    best_kept : ndarray of float, shape (k,)
        Best (lowest) objective among the kept designs that ran, in the objective's
        unit; NaN when every kept run failed.
    best_kept_rank : ndarray of int, shape (k,)
        Rank of that design among every design that ran, by objective: 1 for the grid's
        best, ``1 + (designs with a strictly lower objective)`` in general; 0 when every
        kept run failed.
    found_best : ndarray of bool, shape (k,)
        Whether the grid's best objective is among the kept designs (``best_kept_rank``
        is 1; with tied best objectives, any of them counts).
    grid_best : float
        Best objective of the whole grid, in the objective's unit.
    grid_best_index : int
        Index of the design with ``grid_best`` (the first, when tied).
    rho : float
        Spearman correlation of metric and objective over the designs that ran
        (:func:`spearman`); NaN when undefined.
    n_designs : int
        Designs in the grid, failed runs included (the metric ranks them all).
    n_failed : int
        Designs whose run failed (NaN objective).
    """

    fractions: np.ndarray
    kept: np.ndarray
    runs: np.ndarray
    failed_kept: np.ndarray
    best_kept: np.ndarray
    best_kept_rank: np.ndarray
    found_best: np.ndarray
    grid_best: float
    grid_best_index: int
    rho: float
    n_designs: int
    n_failed: int

    def rows(self):
        """One plain dict per fraction, for tables and reports.

        Returns
        -------
        list of dict
            Keys ``fraction``, ``kept``, ``runs``, ``failed_kept``, ``best_kept``,
            ``best_kept_rank``, ``found_best``, ``grid_best`` (floats NaN where the
            fields are).
        """
        return [{"fraction": float(f), "kept": int(k), "runs": int(r),
                 "failed_kept": int(fk), "best_kept": float(b),
                 "best_kept_rank": int(rk), "found_best": bool(fb),
                 "grid_best": float(self.grid_best)}
                for f, k, r, fk, b, rk, fb in zip(
                    self.fractions, self.kept, self.runs, self.failed_kept,
                    self.best_kept, self.best_kept_rank, self.found_best)]


def _check_fractions(fractions):
    try:
        f = np.asarray(fractions, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ParameterError("fractions", f"must be numbers in (0, 1], "
                             f"got {fractions!r}") from None
    if f.size == 0 or not np.all((f > 0.0) & (f <= 1.0)):
        raise ParameterError("fractions", f"must be one or more numbers in (0, 1], "
                             f"got {fractions!r}")
    return f


def screening(metric, objective, fractions=(0.1, 0.2, 0.3, 0.5)):
    """Keep the designs best by ``metric`` and see what their objectives would have found.

    Parameters
    ----------
    metric : array_like of float, shape (n,)
        Pole metric of each design, lower is better (negate the added damping, 1/s, to
        rank the most damped first). NaN is not allowed: every design needs a metric.
    objective : array_like of float, shape (n,)
        Objective of each design from its transient run, lower is better (e.g. the
        contact-force standard deviation, N); NaN for a failed run.
    fractions : sequence of float, optional
        Fractions of the designs to keep, each in (0, 1].

    Returns
    -------
    Screening
        Per fraction: designs kept (= runs needed), failed among them, the best
        objective among them and its rank, whether the grid's best is among them; and
        the Spearman correlation of metric and objective.

    Raises
    ------
    ParameterError
        ``metric`` and ``objective`` are not one-dimensional of the same length ``n >=
        1``, ``metric`` has NaN, every objective is NaN, or a fraction is outside
        (0, 1].

    Notes
    -----
    The kept set at fraction ``f`` is the first ``max(1, ceil(f n))`` designs in order of
    ascending metric (a stable sort: tied metrics keep their index order). A failed
    design is ranked and kept like any other (its metric was known before its run), so
    it counts in ``kept`` and ``runs``, but never gives ``best_kept``.
    """
    metric, objective = _vector("metric", metric), _vector("objective", objective)
    n = metric.size
    if n == 0:
        raise ParameterError("metric", "must hold at least one design, got none")
    if objective.size != n:
        raise ParameterError("objective", f"must have the length of metric ({n}), "
                             f"got {objective.size}")
    if np.isnan(metric).any():
        where = np.flatnonzero(np.isnan(metric))[:10].tolist()
        raise ParameterError("metric", f"NaN at designs {where}; every design needs a metric")
    failed = np.isnan(objective)
    if failed.all():
        raise ParameterError("objective", "every objective is NaN: no run succeeded")
    f = _check_fractions(fractions)

    order = np.argsort(metric, kind="stable")
    ran = objective[~failed]
    best_index = int(np.flatnonzero(~failed)[np.argmin(ran)])
    grid_best = float(objective[best_index])
    # ceil of f n, with f n rounded first so that 0.3 * 10 = 3.0000000000000004 keeps 3
    kept = np.maximum(1, np.ceil(np.round(f * n, 9))).astype(np.int64)
    best_kept = np.full(f.size, np.nan)
    rank = np.zeros(f.size, dtype=np.int64)
    failed_kept = np.zeros(f.size, dtype=np.int64)
    for j, k in enumerate(kept):
        chosen = objective[order[:k]]
        failed_kept[j] = int(np.isnan(chosen).sum())
        if failed_kept[j] < k:
            best_kept[j] = np.nanmin(chosen)
            rank[j] = 1 + int((ran < best_kept[j]).sum())
    return Screening(fractions=f, kept=kept, runs=kept.copy(), failed_kept=failed_kept,
                     best_kept=best_kept, best_kept_rank=rank, found_best=rank == 1,
                     grid_best=grid_best, grid_best_index=best_index,
                     rho=spearman(metric, objective), n_designs=int(n),
                     n_failed=int(failed.sum()))
