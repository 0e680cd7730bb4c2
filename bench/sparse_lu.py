"""Benchmark: the sparse LU of a Newton step (capstan_ocp.sparse_lu) against CasADi's sparse QR.

Default mode, in this process, on the Jacobians of the point and arc regimes of Fig. 15's line
(d = 5, mu = 0.35, the default mesh), each at a solution of its own:

* the fill: L and U against the QR's V and R (both with AMD's column order), and J's nonzeros;
* one QR factorisation and solve (the ``"qr"`` Linsol through its buffers, as
  :class:`capstan_ocp.newton.Newton` calls it), one LU factorisation (pivots chosen), one
  refactorisation on those pivots, one LU solve; each the median over 15 rounds, the four in
  turns, of the mean of 500 calls (ctypes' call included);
* the relative error of each against numpy's dense solve.

``--warm``: the warm sweep point of bench_speed.py (the median of the per-point wall times of a
100-load sweep of that line, median of 5 sweeps a process), each way in a fresh process, the
four in turns for ``--rounds``: CasADi's evaluation and QR (the default), CasADi's evaluation
with the LU, compiled evaluation with the QR, and compiled evaluation with the LU
(``CAPSTAN_OCP_COMPILE=1``'s default since 0.17);
and the largest difference in fl/f0 from the first. Needs gcc, or ``--cache`` filled by an
earlier compiled run (bench/compiled_speed.py's).

``--orderings``: L and U's entries and the refactorisation's multiply-adds on the arc regime's
Jacobian, for AMD's column order (the one used) and for others (natural, and SuperLU's COLAMD,
MMD on J^T J and on J^T + J, through SciPy).

Run: ``python bench/sparse_lu.py``, ``python bench/sparse_lu.py --warm [--rounds 3] [--cache DIR]``
or ``python bench/sparse_lu.py --orderings``
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import timeit

from compiled_speed import WARM_SWEEP  # (the warm point measured as compiled_speed.py measures it)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

WARM = """
import json, statistics, sys, warnings
warnings.simplefilter("ignore")
import capstan_ocp.newton as nw
if sys.argv[1] in ("qr", "interpreted-lu"):
    # (the factorisation's default only: the evaluation stays as the environment says)
    nw.enabled = lambda: sys.argv[1] == "interpreted-lu"
""" + WARM_SWEEP + """
from capstan_ocp.assembler import route_problem
lu = route_problem(res.solutions[-1].nlp_regime, res.solutions[-1].mesh).newton_loop.lu
print(json.dumps(dict(ms=1e3 * statistics.median(per), ratios=[s.ratio for s in res.solutions],
                      counts=None if lu is None else lu.counts)))
"""


def step() -> None:
    import warnings

    import casadi as ca
    import numpy as np

    import capstan_ocp as co
    from capstan_ocp.assembler import route_problem
    from capstan_ocp.newton import Newton
    from capstan_ocp.sparse_lu import SparseLU, lu_library

    warnings.simplefilter("ignore")
    lib = lu_library()
    if lib is None:
        sys.exit("no compiler: the LU cannot be built")
    r = co.sweep(np.geomspace(1e-4, 1e-1, 100), 5.0, 0.35, error=False)
    seen = {}
    for sol in r.solutions:
        seen.setdefault(sol.regime, sol)
    print("| regime | unknowns | J nonzeros | L + U | QR's V + R | QR (us) | LU factor (us) | LU refactor (us) "
          "| LU solve (us) | refactor + solve against QR | error QR, LU |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, sol in seen.items():
        prob = route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible)
        nt = Newton(prob.w, prob.p, prob.g, 1e-13, 1e-15, 12, factorization="qr")
        nt.x[:], nt.p[:] = sol.w, sol.params
        nt._gj.call()
        nt.g[:] = np.random.default_rng(0).standard_normal(nt.n)  # (any right-hand side)
        sp = ca.jacobian(prob.g, prob.w).sparsity()
        out = np.zeros(nt.n)
        lu = SparseLU(sp, nt._jnz, nt.g, out, lib)
        lu.factor()
        ref = np.linalg.solve(np.array(ca.DM(sp, nt._jnz)), nt.g)
        nt._qr.call()
        lib.lu_solve(*lu._solve_args)
        errs = [float(np.max(np.abs(v - ref)) / np.max(np.abs(ref))) for v in (nt.dx, out)]
        parts = {"qr": nt._qr.call, "factor": lu.factor, "refactor": lambda: lib.lu_refactor(*lu._refactor_args),
                 "solve": lambda: lib.lu_solve(*lu._solve_args)}
        times = {k: [] for k in parts}
        for _ in range(15):
            for k, f in parts.items():
                times[k].append(timeit.timeit(f, number=500) / 500 * 1e6)
        med = {k: statistics.median(v) for k, v in times.items()}
        V, R = sp.qr_sparse(True)[:2]
        print(f"| {name} | {nt.n} | {sp.nnz()} | {lu.Lp[-1] + lu.Up[-1]} | {V.nnz() + R.nnz()} | {med['qr']:.1f} | "
              f"{med['factor']:.1f} | {med['refactor']:.1f} | {med['solve']:.1f} | "
              f"{(med['refactor'] + med['solve']) / med['qr']:.2f} | {errs[0]:.1e}, {errs[1]:.1e} |")


def _run(how: str, cache: str) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("CAPSTAN_OCP_COMPILE", "CAPSTAN_OCP_CACHE")}
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    env["CAPSTAN_OCP_CACHE"] = cache  # (the LU's library, also where the evaluation is CasADi's)
    if not how.startswith("interpreted"):
        env["CAPSTAN_OCP_COMPILE"] = "1"
    out = subprocess.run([sys.executable, "-c", WARM, how], capture_output=True, text=True, env=env, check=True)
    return json.loads(out.stdout)


def warm(rounds: int, cache: str | None) -> None:
    ways = ("interpreted", "interpreted-lu", "qr", "lu")
    with (tempfile.TemporaryDirectory() if cache is None else contextlib.nullcontext(cache)) as cache:
        _run("lu", cache)  # (fills the cache: compiles what is missing)
        runs = {w: [] for w in ways}
        for _ in range(rounds):
            for w in ways:
                runs[w].append(_run(w, cache))
    base = runs["interpreted"][-1]["ratios"]
    print("| evaluation, factorisation | warm point (ms), each round | median | largest change in fl/f0 from "
          "the first way | LU factorisations, refactorisations (last problem) |")
    print("|---|---|---|---|---|")
    label = {"interpreted": "CasADi's, QR", "interpreted-lu": "CasADi's, LU", "qr": "compiled, QR",
             "lu": "compiled, LU"}
    for w in ways:
        ms = [r["ms"] for r in runs[w]]
        diff = max(abs(a / b - 1) for a, b in zip(runs[w][-1]["ratios"], base))
        c = runs[w][-1]["counts"]
        counts = "" if c is None else f"{c['factor']}, {c['refactor']}"
        print(f"| {label[w]} | {', '.join(f'{m:.3f}' for m in ms)} | {statistics.median(ms):.3f} | {diff:.1e} | "
              f"{counts} |")


def orderings() -> None:
    """The LU's work on each column order: L and U's entries, and the refactorisation's
    multiply-adds (``sum`` over U's off-diagonal entries ``u_Jk`` of L's column J below its pivot),
    at the arc regime's solution of Fig. 15's line."""
    import warnings

    import casadi as ca
    import numpy as np
    import scipy.sparse as sps
    import scipy.sparse.linalg as spl

    import capstan_ocp as co
    from capstan_ocp.assembler import route_problem
    from capstan_ocp.newton import Newton
    from capstan_ocp.sparse_lu import SparseLU, lu_library

    warnings.simplefilter("ignore")
    lib = lu_library()
    if lib is None:
        sys.exit("no compiler: the LU cannot be built")
    sol = co.solve(0.02, 5.0, 0.35)
    prob = route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible)
    nt = Newton(prob.w, prob.p, prob.g, 1e-13, 1e-15, 12, factorization="qr")
    nt.x[:], nt.p[:] = sol.w, sol.params
    nt._gj.call()
    sp = ca.jacobian(prob.g, prob.w).sparsity()
    n = nt.n
    A = sps.csc_matrix((nt._jnz.copy(), np.array(sp.row()), np.array(sp.colind())), shape=(n, n))
    orders = {"AMD of J^T J (CasADi's QR's; the one used)": None, "natural": np.arange(n)}
    for spec in ("COLAMD", "MMD_ATA", "MMD_AT_PLUS_A"):
        perm = spl.splu(A, permc_spec=spec).perm_c  # (column j of A at position perm_c[j])
        orders[f"SuperLU's {spec}"] = np.argsort(perm)
    print(f"The arc regime at f0 = 0.02, d = 5, mu = 0.35 ({n} unknowns, {sp.nnz()} nonzeros):\n")
    print("| column order | L + U entries | refactorisation's multiply-adds |")
    print("|---|---|---|")
    for name, q in orders.items():
        lu = SparseLU(sp, nt._jnz, nt.g, np.zeros(n), lib)
        if q is not None:
            lu.q = np.ascontiguousarray(q, dtype=np.intc)
            lu._storage(lu.cap)  # (the calls' arguments bound again, to the new order)
        lu.factor()
        below = np.diff(lu.Lp) - 1  # (L's entries under each pivot)
        cols = np.repeat(np.arange(n), np.diff(lu.Up))
        off = lu.Ui[:lu.Up[-1]] != cols  # (U's entries off its diagonal)
        print(f"| {name} | {lu.Lp[-1] + lu.Up[-1]} | {int(below[lu.Ui[:lu.Up[-1]][off]].sum())} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--warm", action="store_true", help="the warm sweep point four ways, in fresh processes")
    ap.add_argument("--orderings", action="store_true", help="the LU's entries and work on other column orders")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cache", default=None, help="a compiled cache to reuse (bench/compiled_speed.py's)")
    args = ap.parse_args()
    if args.warm:
        warm(args.rounds, args.cache)
    elif args.orderings:
        orderings()
    else:
        step()


if __name__ == "__main__":
    main()
