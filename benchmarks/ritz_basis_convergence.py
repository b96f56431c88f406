"""N-convergence of the pole model in the sine and the enriched Ritz basis (issue 8, item 6).

Run: ``python benchmarks/ritz_basis_convergence.py [--quick] [--repeat R] [--threads T]``
(``--quick``: N = 250 and 500 only, reference the enriched N = 500; ``--threads``: BLAS
threads, default 1, which makes timings on a shared machine repeatable; 0 leaves BLAS
alone).

For the EN 50318 preset (25 spans, 8 groups, fast method), with dampers at the supports
(``x_l = L = 55 m``, ``c_l = 50 N s/m``) and without, and for each basis and each N:

* ``f1``: the first natural frequency (Hz, ``|s_1| / 2 pi`` of the bare line: with
  proportional damping only, ``|s|`` is the undamped angular frequency);
* ``dG1``, ``dG2``: the mean damper-added ``Gamma`` of groups 1 and 2 (1/s), the damped
  minus the bare line;
* the wall time of the whole pole computation of one N: both assemblies, the undamped
  modes (once: dampers change neither M nor K) and the two solves (best of ``--repeat``,
  the two bases interleaved so that both see the same load), and of the two assemblies
  alone;
* the relative change of each figure against the finest enriched result.

Then the finite-element line's f1 (:func:`polelocus.fe.modes.fe_modes`, its own static
dropper lengths) for element lengths 0.5, 0.25 and 0.125 m, and the verdict at equal
time: each sine result against the enriched result closest to it in wall time.
"""

import argparse
import time
import warnings

import numpy as np

from polelocus.fe.modes import fe_modes
from polelocus.model.params import DamperLayout
from polelocus.model.presets import preset
from polelocus.ritz.assembly import assemble
from polelocus.ritz.solve import solver_for

DAMPER = (55.0, 50.0)
SMALL_N = 125
"""An enriched N below its rule for 8 groups (n_spans (K + 1) = 225), for the equal-time
comparison with the cheapest sine runs; it resolves groups 1 to 4."""


def solve(model, basis, N):
    """Figures of one (basis, N): ``dict(f1, g1, g2, n, t_asm)``."""
    m = model.replace(poles=model.poles.replace(n_terms=N, basis=basis))
    t = time.perf_counter()
    bare_sys = assemble(m.line, DamperLayout(), N, basis=basis)
    damped_sys = assemble(m.line, m.with_damper(DAMPER).dampers, N, basis=basis)
    t_asm = time.perf_counter() - t
    solver = solver_for(m, bare_sys)
    bare = solver.solve()
    damped = solver.solve(damped_sys)
    added = damped.gamma - bare.gamma
    return dict(f1=float(np.abs(bare.s[0]) / (2 * np.pi)),
                g1=float(added[bare.group == 1].mean()),
                g2=float(added[bare.group == 2].mean()), n=bare_sys.M.shape[0], t_asm=t_asm)


def blas_threads(n):
    """A context limiting BLAS to ``n`` threads (``n = 0``: no limit)."""
    import contextlib
    if n <= 0:
        return contextlib.nullcontext()
    from threadpoolctl import threadpool_limits
    return threadpool_limits(n, user_api="blas")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)
    with blas_threads(args.threads):
        run(args)


def run(args):
    """Measure and print the tables (see the module docstring)."""
    model = preset("en50318-ac-simple")
    ns = (250, 500) if args.quick else (250, 500, 1000, 2000)
    bases = {N: ("sine", "enriched") for N in ns}
    bases = {SMALL_N: ("enriched",), **bases}
    print(f"# Ritz basis convergence: {model.name}, {model.poles.n_groups} groups, method "
          f"{model.poles.method}, damper x_l = {DAMPER[0]:g} m, c_l = {DAMPER[1]:g} N s/m, "
          f"BLAS threads {args.threads or 'unlimited'}, best of {args.repeat} "
          "(1 at N = 2000)")
    rows = {}
    for N, which in bases.items():
        for _ in range(1 if N >= 2000 else args.repeat):
            for basis in which:                      # interleaved: the same machine load
                t = time.perf_counter()
                with warnings.catch_warnings():      # SMALL_N: below the rule, said below
                    warnings.simplefilter("ignore", UserWarning)
                    r = solve(model, basis, N)
                r["t"] = time.perf_counter() - t
                old = rows.get((basis, N))
                if old is not None:
                    r["t"], r["t_asm"] = min(r["t"], old["t"]), min(r["t_asm"], old["t_asm"])
                rows[basis, N] = r
        for basis in which:
            r = rows[basis, N]
            print(f"  {basis:8s} N = {N:4d}: {r['n']} unknowns, {r['t']:6.2f} s "
                  f"(assembly {r['t_asm']:.2f} s)", flush=True)
    rows = {k: rows[k] for k in sorted(rows, key=lambda k: (k[0] != "sine", k[1]))}
    ref = rows["enriched", ns[-1]]

    def rel(r, key):
        return 100 * (r[key] - ref[key]) / ref[key]
    print()
    print(f"Reference: enriched N = {ns[-1]}: f1 = {ref['f1']:.7f} Hz, dG1 = {ref['g1']:.6e} "
          f"1/s, dG2 = {ref['g2']:.6e} 1/s")
    print()
    print("| basis | N | unknowns | f1 (Hz) | f1 vs ref (%) | dG1 (1/s) | dG1 vs ref (%) | "
          "dG2 (1/s) | dG2 vs ref (%) | time (s) | assembly (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (basis, N), r in rows.items():
        print(f"| {basis} | {N} | {r['n']} | {r['f1']:.7f} | {rel(r, 'f1'):+.2e} | "
              f"{r['g1']:.6e} | {rel(r, 'g1'):+.2e} | {r['g2']:.6e} | {rel(r, 'g2'):+.2e} | "
              f"{r['t']:.2f} | {r['t_asm']:.2f} |")

    print(f"\nenriched N = {SMALL_N} is below the enriched rule for 8 groups (N >= n_spans (K + 1) "
          f"= 225): groups 5 to 8 are not resolved there, groups 1 and 2 are.")
    print()
    print("| FE element length (m) | FE f1 (Hz) | vs Ritz ref (%) | time (s) |")
    print("|---|---|---|---|")
    for h in (0.5, 0.25, 0.125):
        t = time.perf_counter()
        fm = fe_modes(model.replace(simulation=model.simulation.replace(element_length=h)),
                      k=1)
        t = time.perf_counter() - t
        f = float(fm.freq_hz[0])
        print(f"| {h:g} | {f:.7f} | {100 * (f - ref['f1']) / ref['f1']:+.2e} | {t:.2f} |")

    print()
    print("Equal size: each enriched result (the reference left out) against the sine result "
          "with the nearest number of unknowns (the dense eigensolves set the cost)")
    for N in (SMALL_N,) + ns[:-1]:                     # the reference itself left out
        e = rows["enriched", N]
        (_, ns_), s = min(((k, r) for k, r in rows.items() if k[0] == "sine"),
                          key=lambda kr: abs(kr[1]["n"] - e["n"]))
        print(f"  enriched N = {N} ({e['n']} unknowns, {e['t']:.2f} s) vs sine N = {ns_} "
              f"({s['n']} unknowns, {s['t']:.2f} s): |error| f1 {abs(rel(e, 'f1')):.2e} vs "
              f"{abs(rel(s, 'f1')):.2e} %, dG1 {abs(rel(e, 'g1')):.2e} vs "
              f"{abs(rel(s, 'g1')):.2e} %, dG2 {abs(rel(e, 'g2')):.2e} vs "
              f"{abs(rel(s, 'g2')):.2e} %")
    print()
    print("Equal time: each sine result against the enriched result closest to it in wall "
          "time (the reference left out)")
    for N in ns:
        s = rows["sine", N]
        (_, ne), e = min(((k, r) for k, r in rows.items()
                          if k[0] == "enriched" and k[1] != ns[-1]),
                         key=lambda kr: abs(np.log(kr[1]["t"] / s["t"])))
        better = all(abs(rel(e, q)) < abs(rel(s, q)) for q in ("f1", "g1", "g2"))
        print(f"  sine N = {N} ({s['t']:.2f} s) vs enriched N = {ne} ({e['t']:.2f} s, "
              f"x{e['t'] / s['t']:.2f}): |error| f1 {abs(rel(s, 'f1')):.2e} vs "
              f"{abs(rel(e, 'f1')):.2e} %, dG1 {abs(rel(s, 'g1')):.2e} vs "
              f"{abs(rel(e, 'g1')):.2e} %, dG2 {abs(rel(s, 'g2')):.2e} vs "
              f"{abs(rel(e, 'g2')):.2e} %: enriched "
              + ("more accurate in all three" if better else "NOT more accurate in all three"))


if __name__ == "__main__":
    main()
