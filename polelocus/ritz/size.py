"""Memory guard of the pole solve: its peak memory estimated from N, checked against the
machine's memory before anything is allocated.

The pole model is dense: with ``n = 2N`` unknowns, the assembly holds M, K and ``C_p``
(``n x n`` float64 each) and its temporaries; the undamped modes (``scipy.linalg.eigh``)
copy M and K and return the mode shapes, ``M Phi`` and the Cholesky factor of K; the exact
method then builds the ``2n x 2n`` state matrix and its complex eigenvectors. Counted in
units of one ``n x n`` float64 matrix (``8 n^2`` bytes), the peaks measured with
``tracemalloc`` are about 5.3 units for the fast method and 24 for the exact method (a layout
that is not mirror-symmetric; a symmetric one solves two halves, about 11 units), plus the
point elements (``(n_points, N)`` basis values). :func:`check_pole_size` refuses an N
whose estimate exceeds :data:`MEMORY_FRACTION` of the machine's memory, instead of dying
with a ``MemoryError`` (or being killed) after minutes of work.
"""

import math
import os

from polelocus.errors import ParameterError

__all__ = ["pole_solve_bytes", "machine_memory", "memory_budget", "largest_n_terms",
           "check_pole_size", "MEMORY_FRACTION", "UNITS"]

MEMORY_FRACTION = 0.5
"""Share of the machine's memory the pole solves of a process may use; the environment
variable ``POLELOCUS_MEMORY_FRACTION`` (a number in (0, 1]) overrides it. A worker of the
process pool of :mod:`polelocus.runtime.executor` gets its share of it (the pool sets
``POLELOCUS_CONCURRENT_SOLVES`` to the number of workers there)."""

UNITS = {"fast": 5.5, "exact": 24.5}
"""Peak of each method in units of one dense ``2N x 2N`` float64 matrix (``8 (2N)^2``
bytes): assembly (M, K, ``C_p``), the undamped modes with their copies in ``eigh``, and, for
the exact method, the ``4N x 4N`` state matrix with its complex eigenvectors."""

_GIB = 2.0 ** 30


def pole_solve_bytes(n_terms, method="exact", n_points=0, n_dampers=0, n_extra=0):
    """Estimated peak memory in bytes of the arrays of one pole solve.

    Parameters
    ----------
    n_terms : int
        Number N of sine terms per wire.
    method : {"fast", "exact"}
        Eigen-solver (see :class:`polelocus.ritz.eigen.PoleSolver`).
    n_points : int
        Point elements along the whole line (droppers and supports), each a row of N basis
        values in the assembly.
    n_dampers : int
        Localised dampers (columns of the ``2N x D`` damper operator and, for the fast
        method, of the Krylov blocks of attachment shapes).
    n_extra : int
        Extra functions of an enriched basis (``poles.basis = "enriched"``): the model has
        ``2N + n_extra`` unknowns.

    Returns
    -------
    float
        Bytes.

    Raises
    ------
    ParameterError
        An unknown ``method``.
    """
    if method not in UNITS:
        raise ParameterError("poles.method", f"{method!r}; allowed: {sorted(UNITS)}")
    n = 2.0 * n_terms + n_extra
    dense = UNITS[method] * 8.0 * n * n
    points = 3 * 8.0 * n_points * n / 2                # basis rows, weighted copy, product
    dampers = 8 * 8.0 * n * n_dampers                  # B, its Krylov blocks and products
    return dense + points + dampers


def _cgroup_limit():
    """The memory limit of this process's cgroup in bytes (v2 or v1), or None."""
    for path in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            with open(path) as fh:
                text = fh.read().strip()
        except OSError:
            continue
        if text.isdigit():
            return int(text)
    return None


def machine_memory():
    """Physical memory of this machine in bytes, or the cgroup limit when lower.

    Returns
    -------
    int or None
        ``os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES')`` (None where sysconf
        does not tell), capped by the memory limit of the process's cgroup.
    """
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        total = None
    if total is not None and total <= 0:
        total = None
    limit = _cgroup_limit()
    if limit is not None and limit > 0 and (total is None or limit < total):
        total = limit
    return total


def _env_number(name):
    try:
        return float(os.environ.get(name, ""))
    except ValueError:
        return math.nan


def _fraction():
    """Share of the machine for one solve: the fraction over the concurrent solves."""
    f = _env_number("POLELOCUS_MEMORY_FRACTION")
    f = f if 0 < f <= 1 else MEMORY_FRACTION
    n = _env_number("POLELOCUS_CONCURRENT_SOLVES")
    return f / n if 1 <= n < 1e6 else f


def memory_budget():
    """Bytes one pole solve may use: :data:`MEMORY_FRACTION` of :func:`machine_memory`.

    Returns
    -------
    float or None
        None when the machine's memory is unknown (then nothing is refused).
    """
    total = machine_memory()
    return None if total is None else _fraction() * total


def largest_n_terms(budget, method="exact", n_points=0, n_dampers=0, n_extra=0):
    """Largest N whose :func:`pole_solve_bytes` fits in ``budget`` bytes.

    Parameters
    ----------
    budget : float
        Bytes available.
    method : {"fast", "exact"}
    n_points : int
        Point elements along the line.
    n_dampers : int
        Localised dampers.
    n_extra : int
        Extra functions of an enriched basis.

    Returns
    -------
    int
        0 when not even N = 1 fits.
    """
    lo, hi = 0, 1
    while pole_solve_bytes(hi, method, n_points, n_dampers, n_extra) <= budget:
        lo, hi = hi, 2 * hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if pole_solve_bytes(mid, method, n_points, n_dampers, n_extra) <= budget:
            lo = mid
        else:
            hi = mid
    return lo


def check_pole_size(n_terms, method="exact", line=None, field="poles.n_terms", n_extra=0):
    """Refuse a pole solve whose memory estimate exceeds the budget, before any allocation.

    Parameters
    ----------
    n_terms : int
        Number N of sine terms per wire.
    method : {"fast", "exact"}
        The eigen-solver; ``"fast"`` is the least any pole solve needs (assembly and
        undamped modes).
    line : Catenary, optional
        Its droppers and supports (the point elements) and one damper per span are
        counted; default none.
    field : str
        The field named by the error.
    n_extra : int
        Extra functions of an enriched basis (``2N + n_extra`` unknowns).

    Returns
    -------
    float
        The estimate in bytes.

    Raises
    ------
    ParameterError
        Naming ``field``: the estimate (GiB), the machine's memory and the largest N
        allowed.
    """
    n_points = n_dampers = 0
    if line is not None:
        n_points = line.n_spans * len(line.droppers.positions) + line.n_spans + 1
        n_dampers = line.n_spans
    need = pole_solve_bytes(n_terms, method, n_points, n_dampers, n_extra)
    budget = memory_budget()
    if budget is None or need <= budget:
        return need
    total = machine_memory()
    n_max = largest_n_terms(budget, method, n_points, n_dampers, n_extra)
    extra = f" (and {n_extra} extra functions)" if n_extra else ""
    raise ParameterError(
        field, f"N = {n_terms} sine terms{extra} need about {need / _GIB:.3g} GiB for the pole "
        "solve "
        f"(method {method}: dense 2N x 2N matrices M, K, C_p, their copies and the modes"
        + (", the 4N x 4N state matrix and its complex eigenvectors" if method == "exact"
           else "") + f"); this machine has {total / _GIB:.3g} GiB and one solve may use "
        f"{budget / total:.0%} of it ({budget / _GIB:.3g} GiB); allowed: N <= {n_max} "
        f"(method {method})")
