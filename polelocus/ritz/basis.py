"""Ritz basis functions of the pole model: the sine basis (E6) and its enrichment with the
wires' point-load responses (docs/theory.rst, "Enriched basis").

``poles.basis = "sine"`` is the design paper's method: both wires on ``sin(n pi x / Lt)``,
``n = 1 .. N``. A stiff point element (the MW supports, 500 kN/m on the reference line, and
the droppers, about 200 kN/m) puts a kink in the wire's slope that a sine series resolves
only as about 1/N.
``poles.basis = "enriched"`` adds, for each kink point ``xi`` of a wire (every interior
support and every dropper: :func:`kink_points`), the part of that wire's static response
to a unit point load at ``xi`` that the N sines miss::

    h_xi(x) = G(x, xi) - sum_{n <= N} g_n(xi) sin(k_n x) = sum_{n > N} g_n(xi) sin(k_n x),
    g_n(xi) = 2 sin(k_n xi) / (Lt d_n),  d_n = T k_n^2 + EI k_n^4,  k_n = n pi / Lt,

with ``G`` the closed-form Green's function of the tensioned beam ``EI w'''' - T w'' = delta``
pinned at both line ends (:func:`green_function`). The sines are the eigenfunctions of that
operator, so each ``h_xi`` holds sine content above N only: it is orthogonal to every sine
both in the mass (``int h sin_m dx = 0``) and in the distributed stiffness
(``int T h' sin_m' + EI h'' sin_m'' dx = 0``). The distributed matrices stay block
diagonal: the sine block as in E6, plus a small dense block of the extra shapes, whose
integrals are closed forms (:func:`tail_stiffness`, :func:`tail_mass`). The extra shapes
are normalised, combined into mirror-symmetric and antisymmetric pairs and orthonormalised
in ``L2`` (their distributed mass block is ``rhoA Lt/2 I``, as for the sines).
"""

from dataclasses import dataclass

import numpy as np

from polelocus.errors import ParameterError

__all__ = ["BASIS_KINDS", "sine_values", "green_function", "green_function_squared",
           "tail_stiffness", "tail_mass", "WireBasis", "wire_basis", "RitzBasis", "ritz_basis",
           "MIN_STRING_NUMBER", "TAIL_WORK", "kink_points"]

BASIS_KINDS = ("sine", "enriched")
"""Values of ``poles.basis``."""

MIN_STRING_NUMBER = 10.0
"""Smallest ``sqrt(T / EI) Lt`` of a wire the enriched basis takes. Below it the wire is
a beam over the whole line: its point-load response has no kink (the sine series already
converges fast), and the closed forms lose digits as ``eps / (sqrt(T / EI) Lt)^2``."""

TAIL_WORK = 2e8
"""Most multiply-adds (and sines) :func:`tail_mass` spends on a direct sum of the tail
(about 0.3 s); beyond it the closed form is used."""

_CHUNK = 2 ** 15

_DROP = 1e-12
"""Relative eigenvalue of the normalised tail Gram matrix below which a combination of
extra shapes is dropped as linearly dependent (coincident kink points)."""


def sine_values(x, n_terms, length):
    """The sine functions (E6) at positions ``x`` (m): shape ``(len(x), n_terms)``.

    Parameters
    ----------
    x : array_like, shape (k,)
        Global positions in m along the line.
    n_terms : int
        Number N of sine terms.
    length : float
        Line length Lt in m.

    Returns
    -------
    ndarray, shape (k, n_terms)
        ``sin(n pi x / Lt)`` for ``n = 1 .. N`` (dimensionless).
    """
    k = np.arange(1, n_terms + 1) * (np.pi / length)
    return np.sin(np.outer(np.asarray(x, dtype=float), k))


def _mu(tension, bending_stiffness):
    return np.inf if bending_stiffness == 0 else float(np.sqrt(tension / bending_stiffness))


def _pairs(x, xi, length):
    """``(lo, a, b, d)`` of every pair: ``min``, ``min`` and ``Lt - max`` (distances to the
    line ends) and ``|x - xi|``, each shape ``(len(x), len(xi))``."""
    X = np.asarray(x, dtype=float)[:, None]
    XI = np.asarray(xi, dtype=float)[None, :]
    lo, hi = np.minimum(X, XI), np.maximum(X, XI)
    return lo, lo, length - hi, hi - lo


def _g_mu(mu, a, b, d, length):
    """``sinh(mu a) sinh(mu b) / (mu sinh(mu Lt))`` without overflow (``a + b + d = Lt``)."""
    return np.exp(-mu * d) * np.expm1(-2 * mu * a) * np.expm1(-2 * mu * b) \
        / (-2 * mu * np.expm1(-2 * mu * length))


def green_function(x, xi, tension, bending_stiffness, length):
    """Static deflection at ``x`` of a wire under a unit point load at ``xi`` (m/N).

    The wire is a tensioned Euler-Bernoulli beam on the whole line, ``EI w'''' - T w'' =
    delta(x - xi)``, pinned at both ends (``w = w'' = 0``, the conditions every sine meets).

    Parameters
    ----------
    x : array_like, shape (k,)
        Positions in m, ``0 <= x <= Lt``.
    xi : array_like, shape (e,)
        Load positions in m.
    tension : float
        T in N.
    bending_stiffness : float
        EI in N m^2 (0: a taut string).
    length : float
        Line length Lt in m.

    Returns
    -------
    ndarray, shape (k, e)
        ``G(x, xi)`` in m/N.

    Notes
    -----
    With ``mu = sqrt(T / EI)``, ``1 / (T k^2 + EI k^4) = (1/T) (1/k^2 - 1/(k^2 + mu^2))``,
    so ``G = (tri - g_mu) / T`` with the string triangle ``tri = x_< (Lt - x_>) / Lt`` and
    ``g_mu = sinh(mu x_<) sinh(mu (Lt - x_>)) / (mu sinh(mu Lt))``, the Green's function of
    ``-w'' + mu^2 w``; ``G = tri / T`` for ``EI = 0``. Its sine series is
    ``sum_n g_n(xi) sin(k_n x)`` (module docstring).
    """
    lo, a, b, d = _pairs(x, xi, length)
    tri = a * b / length
    mu = _mu(tension, bending_stiffness)
    if np.isinf(mu):
        return tri / tension
    return (tri - _g_mu(mu, a, b, d, length)) / tension


def green_function_squared(x, xi, tension, bending_stiffness, length):
    """``int_0^Lt G(s, x) G(s, xi) ds`` in m^3/N^2: the sine series with ``1/d_n^2``.

    Parameters
    ----------
    x : array_like, shape (k,)
        Positions in m.
    xi : array_like, shape (e,)
        Positions in m.
    tension : float
        T in N.
    bending_stiffness : float
        EI in N m^2.
    length : float
        Lt in m.

    Returns
    -------
    ndarray, shape (k, e)
        ``sum_n (2/Lt) sin(k_n x) sin(k_n xi) / d_n^2``.

    Notes
    -----
    ``1/d^2 = (1/T^2) (1/k^4 - (2/mu^2)(1/k^2 - 1/(k^2 + mu^2)) + 1/(k^2 + mu^2)^2)``: the
    pinned beam's ``w'''' = delta`` deflection ``x_< (Lt - x_>) (2 Lt x_> - x_>^2 - x_<^2)
    / (6 Lt)``, the triangle and ``g_mu`` as in :func:`green_function`, and
    ``-d g_mu / d(mu^2)``.
    """
    lo, a, b, d = _pairs(x, xi, length)
    hi = length - b
    q4 = lo * b * (2 * length * hi - hi**2 - lo**2) / (6 * length)
    mu = _mu(tension, bending_stiffness)
    if np.isinf(mu):
        return q4 / tension**2
    tri = a * b / length
    g = _g_mu(mu, a, b, d, length)

    def ratio(y):        # 2 y / (exp(2 mu y) - 1), with its limit 1/mu at y = 0
        with np.errstate(invalid="ignore", divide="ignore"):
            r = 2 * y * np.exp(-2 * mu * y) / -np.expm1(-2 * mu * y)
        return np.where(y > 0, r, 1.0 / mu)
    g2 = g / (2 * mu) * (d + 1 / mu - ratio(a) - ratio(b) + ratio(length))
    return (q4 - 2 / mu**2 * (tri - g) + g2) / tension**2


def _partial(xi, n_terms, tension, bending_stiffness, length, power):
    """``(2/Lt) sin(k_n xi) / d_n^power`` for ``n = 1 .. N``: shape ``(N, e)``."""
    k = np.arange(1, n_terms + 1) * (np.pi / length)
    dn = tension * k**2 + bending_stiffness * k**4
    return (2 / length) * np.sin(np.outer(k, xi)) / dn[:, None] ** power


def tail_stiffness(xi, n_terms, tension, bending_stiffness, length):
    """Distributed stiffness of the tails ``h_xi``: ``int T h_s' h_t' + EI h_s'' h_t'' dx``.

    Parameters
    ----------
    xi : array_like, shape (e,)
        Kink points in m.
    n_terms : int
        N.
    tension, bending_stiffness, length : float
        T (N), EI (N m^2), Lt (m).

    Returns
    -------
    ndarray, shape (e, e)
        ``sum_{n > N} (2/Lt) sin(k_n xi_s) sin(k_n xi_t) / d_n = h_s(xi_t)`` in m/N,
        symmetric.
    """
    xi = np.asarray(xi, dtype=float)
    A = green_function(xi, xi, tension, bending_stiffness, length) \
        - np.sin(np.outer(xi, np.arange(1, n_terms + 1) * (np.pi / length))) \
        @ _partial(xi, n_terms, tension, bending_stiffness, length, 1)
    return 0.5 * (A + A.T)


def tail_mass(xi, n_terms, tension, bending_stiffness, length):
    """``L2`` Gram matrix of the tails ``h_xi``: ``int h_s h_t dx``.

    Parameters
    ----------
    xi : array_like, shape (e,)
        Kink points in m.
    n_terms : int
        N.
    tension, bending_stiffness, length : float
        T (N), EI (N m^2), Lt (m).

    Returns
    -------
    ndarray, shape (e, e)
        ``sum_{n > N} (2/Lt) sin(k_n xi_s) sin(k_n xi_t) / d_n^2`` in m^3/N^2, symmetric.

    Notes
    -----
    :func:`green_function_squared` minus the first N terms. The tail is about
    ``1 / (6 N^3)`` of the whole (string regime), so rounding leaves a relative error of
    about ``10 eps N^3`` in it (3e-8 at N = 300, 1e-5 at N = 2000). The tails carry a share
    of order ``1/N^3`` of a mode's kinetic energy, so this moves the eigenvalues by far
    less than their own rounding. With ``EI > 0`` the terms fall as ``n^-8`` beyond
    ``n_mu = sqrt(T/EI) Lt / pi``, and when it is cheap (at most :data:`TAIL_WORK`
    multiply-adds) the tail is summed directly up to ``n = 32 max(N, n_mu)`` instead,
    leaving less than ``1e-11`` of it.
    """
    xi = np.asarray(xi, dtype=float)
    n_mu = _mu(tension, bending_stiffness) * length / np.pi
    n_cut = 32 * max(n_terms, n_mu)
    if n_cut * xi.size * (xi.size + 8) <= TAIL_WORK:
        P = np.zeros((xi.size, xi.size))
        for start in range(int(n_terms) + 1, int(n_cut) + 1, _CHUNK):
            k = np.arange(start, min(start + _CHUNK, int(n_cut) + 1)) * (np.pi / length)
            dn = tension * k**2 + bending_stiffness * k**4
            S = np.sin(np.outer(k, xi))
            P += (S / dn[:, None] ** 2).T @ S
        P *= 2 / length
    else:
        p1 = _partial(xi, n_terms, tension, bending_stiffness, length, 1)
        P = green_function_squared(xi, xi, tension, bending_stiffness, length) \
            - (length / 2) * (p1.T @ p1)
    return 0.5 * (P + P.T)


@dataclass(frozen=True, eq=False)
class WireBasis:
    """The Ritz functions of one wire: N sines, then ``n_extra`` combinations of tails.

    Attributes
    ----------
    n_terms : int
        N.
    length : float
        Lt in m.
    tension, bending_stiffness : float
        T (N) and EI (N m^2) of the wire (the tails are its own point-load responses).
    kinks : ndarray, shape (e,)
        Kink points in m (empty for the sine basis).
    reps : ndarray, shape (r,)
        One kink point per mirror pair ``(xi, Lt - xi)`` (or a point on its own).
    coefficients : ndarray, shape (N, r)
        ``g_n(rep)`` of the representatives, the sine coefficients their tails leave out.
    combo_rep, combo_sign : ndarray of int, shape (c,)
        Combination ``j`` of tails is ``h_rep(x) + sign h_rep(Lt - x)`` with
        ``rep = reps[combo_rep[j]]`` (``sign = 0``: ``h_rep(x)`` alone): mirror-symmetric
        (+1) or antisymmetric (-1) by construction, exactly at mirrored points.
    W : ndarray, shape (c, n_extra)
        Extra function ``i`` is ``sum_j W[j, i]`` (combination ``j``): orthonormalised within
        each parity, so that ``int f_i f_j dx = Lt/2 delta_ij`` like the sines.
    stiffness : ndarray, shape (N,)
        Distributed stiffness ``Lt/2 (T k_n^2 + EI k_n^4)`` of the sines in N/m (E6).
    stiffness_extra : ndarray, shape (n_extra, n_extra)
        Distributed stiffness block ``int T f_i' f_j' + EI f_i'' f_j''`` of the extra
        functions in N/m (symmetric positive definite, zero between the parities; the
        sine-extra block is zero).
    parity : ndarray of int, shape (N + n_extra,)
        Mirror parity of each function: +1 symmetric, -1 antisymmetric, 0 neither.
    gram_condition : float
        2-norm condition number of the tails' ``L2`` Gram matrix scaled to a unit diagonal
        (1 with no extras): how close to dependent the raw shapes are.
    """

    n_terms: int
    length: float
    tension: float
    bending_stiffness: float
    kinks: np.ndarray
    reps: np.ndarray
    coefficients: np.ndarray
    combo_rep: np.ndarray
    combo_sign: np.ndarray
    W: np.ndarray
    stiffness: np.ndarray
    stiffness_extra: np.ndarray
    parity: np.ndarray
    gram_condition: float

    @property
    def n_extra(self):
        """Number of extra functions."""
        return self.W.shape[1]

    @property
    def size(self):
        """Number of functions ``N + n_extra``."""
        return self.n_terms + self.n_extra

    def tails(self, x):
        """The tails ``h_rep`` of the representative kink points at ``x``: ``(k, r)``, m/N.

        Parameters
        ----------
        x : array_like, shape (k,)
            Global positions in m.

        Returns
        -------
        ndarray, shape (k, r)
            ``G(x, rep) - sum_{n <= N} g_n(rep) sin(k_n x)``.
        """
        x = np.asarray(x, dtype=float)
        return green_function(x, self.reps, self.tension, self.bending_stiffness, self.length) \
            - sine_values(x, self.n_terms, self.length) @ self.coefficients

    def values(self, x):
        """The functions at positions ``x`` (m): shape ``(len(x), N + n_extra)``.

        Parameters
        ----------
        x : array_like, shape (k,)
            Global positions in m.

        Returns
        -------
        ndarray, shape (k, N + n_extra)
            The sines (E6), then the extra functions (dimensionless: each scaled like a
            sine, ``int f^2 dx = Lt/2``).
        """
        x = np.asarray(x, dtype=float)
        s = sine_values(x, self.n_terms, self.length)
        if self.n_extra == 0:
            return s
        h, hm = self.tails(x), self.tails(self.length - x)
        r, sg = self.combo_rep, self.combo_sign
        combos = np.where(sg == 0, h[:, r], h[:, r] + sg * hm[:, r])
        return np.hstack([s, combos @ self.W])


def _mirror_pairs(kinks, length):
    """Representatives and combinations of the kink points under ``x -> Lt - x``.

    Returns ``(reps, combo_rep, combo_sign, C)``: ``C`` shape ``(e, c)`` writes each
    combination in the raw tails (``h(Lt - x; xi) = h(x; Lt - xi)``), for their Gram
    matrices. A pair gives a symmetric and an antisymmetric combination, a point on the
    middle of the line a symmetric one (``2 h``), a point without partner itself (sign 0).
    """
    e = kinks.size
    tol = 1e-9 * length
    reps, combo_rep, combo_sign, cols = [], [], [], []
    used = np.zeros(e, bool)
    for i in range(e):
        if used[i]:
            continue
        used[i] = True
        partner = np.flatnonzero(np.abs(kinks - (length - kinks[i])) < tol)
        reps.append(kinks[i])
        r = len(reps) - 1
        if partner.size and partner[0] == i:              # on the middle of the line
            col = np.zeros(e)
            col[i] = 2.0
            combo_rep.append(r)
            combo_sign.append(1)
            cols.append(col)
        elif partner.size and not used[partner[0]]:
            j = partner[0]
            used[j] = True
            for sign in (1, -1):
                col = np.zeros(e)
                col[i], col[j] = 1.0, float(sign)
                combo_rep.append(r)
                combo_sign.append(sign)
                cols.append(col)
        else:
            col = np.zeros(e)
            col[i] = 1.0
            combo_rep.append(r)
            combo_sign.append(0)
            cols.append(col)
    return (np.array(reps), np.array(combo_rep, dtype=int), np.array(combo_sign, dtype=int),
            np.array(cols).T.reshape(e, len(cols)))


def wire_basis(wire, n_terms, length, kinks=()):
    """The Ritz functions of ``wire``: N sines plus its tails at the points ``kinks``.

    Parameters
    ----------
    wire : Wire
        Its tension and bending stiffness.
    n_terms : int
        N.
    length : float
        Line length Lt in m.
    kinks : array_like, shape (e,)
        Kink points in m, inside the line (none: the sine basis).

    Returns
    -------
    WireBasis

    Raises
    ------
    ParameterError
        (``poles.basis``) kink points given for a wire with ``sqrt(T/EI) Lt`` below
        :data:`MIN_STRING_NUMBER`.

    Notes
    -----
    The tails' Gram matrices are :func:`tail_mass` and :func:`tail_stiffness`. Each
    combination is scaled to a unit ``L2`` norm; within each parity the combinations are
    then orthonormalised (Loewdin: ``G^-1/2``), so the extra functions stay close to the
    tails of their own support pair; directions with a Gram eigenvalue below ``1e-12`` of
    the largest (coincident kinks) are dropped.
    """
    N, Lt = int(n_terms), float(length)
    T, EI = float(wire.tension), float(wire.bending_stiffness)
    k = np.arange(1, N + 1) * (np.pi / Lt)
    stiff = Lt / 2 * (T * k**2 + EI * k**4)
    kinks = np.asarray(kinks, dtype=float).ravel()
    n = np.arange(1, N + 1)
    sine_parity = np.where(n % 2 == 1, 1, -1)
    none_i, none_f = np.zeros(0, dtype=int), np.zeros(0)
    if kinks.size == 0:
        return WireBasis(n_terms=N, length=Lt, tension=T, bending_stiffness=EI, kinks=kinks,
                         reps=none_f, coefficients=np.zeros((N, 0)), combo_rep=none_i,
                         combo_sign=none_i, W=np.zeros((0, 0)),
                         stiffness=stiff, stiffness_extra=np.zeros((0, 0)),
                         parity=sine_parity, gram_condition=1.0)
    if np.any((kinks <= 0) | (kinks >= Lt)):
        raise ParameterError("poles.basis", f"kink points {kinks.min():g}..{kinks.max():g} m; "
                             f"allowed: inside the line, 0 < x < {Lt:g} m")
    if _mu(T, EI) * Lt < MIN_STRING_NUMBER:
        raise ParameterError("poles.basis", f"'enriched' needs wires that act as strings over "
                             f"the line: sqrt(T/EI) Lt = {_mu(T, EI) * Lt:.3g} for T = {T:g} N, "
                             f"EI = {EI:g} N m^2, Lt = {Lt:g} m; allowed: >= "
                             f"{MIN_STRING_NUMBER:g} (a wire this stiff in bending has no "
                             "kink to resolve: use 'sine')")
    P = tail_mass(kinks, N, T, EI, Lt) / (Lt / 2)   # in units of a sine's L2 norm
    A = tail_stiffness(kinks, N, T, EI, Lt)
    d = 1 / np.sqrt(np.diag(P))
    lam_all = np.linalg.eigvalsh(P * np.outer(d, d))
    cond = float(lam_all[-1] / lam_all[0]) if lam_all[0] > 0 else np.inf
    reps, combo_rep, combo_sign, C = _mirror_pairs(kinks, Lt)
    par_of = combo_sign                           # +1, -1, or 0 (no mirror partner)
    Ws, Ks, parity = [], [], []
    for p in (1, -1, 0):                          # orthonormalise within each parity
        j = np.flatnonzero(par_of == p)
        if j.size == 0:
            continue
        Cp = C[:, j]
        G = Cp.T @ P @ Cp
        D = 1 / np.sqrt(np.diag(G))
        lam, U = np.linalg.eigh(0.5 * (G + G.T) * np.outer(D, D))
        keep = lam > _DROP * lam.max()
        Wp = U[:, keep] / np.sqrt(lam[keep])
        if keep.all():                            # symmetric (Loewdin): stays near each pair
            Wp = Wp @ U.T
        Wp = D[:, None] * Wp
        Kp = Wp.T @ (Cp.T @ A @ Cp) @ Wp
        Ws.append((j, Wp))
        Ks.append(0.5 * (Kp + Kp.T))
        parity += [p] * Wp.shape[1]
    n_extra = sum(w.shape[1] for _, w in Ws)
    W = np.zeros((C.shape[1], n_extra))
    Ke = np.zeros((n_extra, n_extra))
    col = 0
    for (j, Wp), Kp in zip(Ws, Ks):
        W[j, col:col + Wp.shape[1]] = Wp
        Ke[col:col + Wp.shape[1], col:col + Wp.shape[1]] = Kp
        col += Wp.shape[1]
    return WireBasis(n_terms=N, length=Lt, tension=T, bending_stiffness=EI, kinks=kinks,
                     reps=reps, coefficients=_partial(reps, N, T, EI, Lt, 1),
                     combo_rep=combo_rep, combo_sign=combo_sign, W=W,
                     stiffness=stiff, stiffness_extra=Ke,
                     parity=np.concatenate([sine_parity, parity]).astype(int),
                     gram_condition=cond)


@dataclass(frozen=True, eq=False)
class RitzBasis:
    """The Ritz functions of both wires: ``z = [q; p]``, MW coefficients first.

    Attributes
    ----------
    kind : str
        ``"sine"`` or ``"enriched"`` (``poles.basis``).
    mw, cw : WireBasis
        The functions of the messenger and the contact wire.
    """

    kind: str
    mw: WireBasis
    cw: WireBasis

    @property
    def n_dof(self):
        """Unknowns of the model: ``2N + n_extra(MW) + n_extra(CW)``."""
        return self.mw.size + self.cw.size

    @property
    def parity(self):
        """Mirror parity of every coordinate of ``z``: shape ``(n_dof,)`` (+1, -1 or 0)."""
        return np.concatenate([self.mw.parity, self.cw.parity])

    def damper_columns(self, x):
        """Columns ``[f_MW(x_d); -f_CW(x_d)]`` of dampers between the wires at ``x`` (m).

        Parameters
        ----------
        x : array_like, shape (D,)
            Global damper positions in m.

        Returns
        -------
        ndarray, shape (n_dof, D)
        """
        pm = self.mw.values(x)
        pc = pm if self.cw.n_extra == self.mw.n_extra == 0 else self.cw.values(x)
        return np.vstack([pm.T, -pc.T])


def kink_points(line):
    """Where the wires of ``line`` carry point forces: the kink points of the enrichment.

    Parameters
    ----------
    line : Catenary

    Returns
    -------
    ndarray, shape (n_spans - 1 + n_spans * n_droppers,)
        The interior supports (MW support springs, steady arms), then every dropper, in m;
        the same points for both wires (a dropper pulls on both).
    """
    return np.concatenate([line.support_x(interior_only=True), line.dropper_x()])


def ritz_basis(kind, line, n_terms):
    """The Ritz functions of ``line`` for ``poles.basis = kind``.

    Parameters
    ----------
    kind : {"sine", "enriched"}
        ``"sine"``: N sines per wire (E6). ``"enriched"``: each wire also gets its tails at
        every point where it carries a point force (:func:`kink_points`: the interior
        supports and the droppers, ``n_spans - 1 + n_spans n_droppers`` extra functions per
        wire).
    line : Catenary
    n_terms : int
        N.

    Returns
    -------
    RitzBasis

    Raises
    ------
    ParameterError
        An unknown ``kind``, or a wire too stiff in bending for the enrichment
        (:func:`wire_basis`).
    """
    if kind not in BASIS_KINDS:
        raise ParameterError("poles.basis", f"{kind!r}; allowed: {list(BASIS_KINDS)}")
    Lt = line.length
    xk = kink_points(line) if kind == "enriched" else ()
    return RitzBasis(kind=kind, mw=wire_basis(line.messenger_wire, n_terms, Lt, xk),
                     cw=wire_basis(line.contact_wire, n_terms, Lt, xk))
