"""Benchmark: each compiled kernel of a sweep step against the Python and numpy it stands in for.

The kernels are capstan_ocp.kernels' (kernels.c) and the Newton step's max-norm (sparse_lu.c's
norm_inf), timed on a warm sweep's own data.

The data are those of the d = 5, mu = 0.35 line of Fig. 15 (``co.sweep(np.geomspace(1e-4, 1e-1,
100), 5, 0.35, error=False)``), its arc regime at load 80 on the default mesh:

* ``graded_widths``: a default-mesh arm's grading (16 intervals, first width 0.01);
* the self-contact margin of the solution's centre line (323 knots);
* the path's columns (``route_paths._path_of``: the kernel's ``route_path`` and the joins, against
  the phases in numpy);
* ``interp_columns`` of the solution's loaded arm's unknowns and five carried points onto another
  grading (the collocation polynomial's sums: a regraded step's start);
* ``||dx||_inf`` of a Newton step (656 entries).

Each is timed in turns with the Python and with the kernel (median of ``--rounds`` rounds of
``--calls`` calls, us a call), and both give the same doubles (the last column). ``CAPSTAN_OCP_COMPILE=1``
is set for the process, so that ``capstan_ocp.kernels.kernels()`` loads the library, and the sweep
that makes the data is compiled too (all into ``--cache``, or a fresh temporary cache: then the
first run compiles for minutes).

Run: ``python bench/kernels.py [--rounds 7] [--calls 2000] [--cache DIR]``
"""
from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
import warnings


def main(rounds: int, calls: int) -> None:
    import numpy as np

    import capstan_ocp as co
    from capstan_ocp import collocation, kernels, layout, margins, route_paths
    from capstan_ocp.newton import _norm_inf
    from capstan_ocp.sparse_lu import lu_library

    warnings.simplefilter("ignore")
    lib, lu = kernels.kernels(), lu_library()
    if lib is None or lu is None:
        raise SystemExit("the kernels did not compile (no gcc?)")
    kernels._state["lib"] = None  # (the sweep below, and each "numpy" way, run the Python code)
    sol = co.sweep(np.geomspace(1e-4, 1e-1, 100), 5.0, 0.35, error=False).solutions[80]
    line = sol.centre_line()
    unknowns = sol.w.copy()
    stack = np.vstack([unknowns] * 6)
    from capstan_ocp.assembler import route_problem

    blocks = route_problem(sol.nlp_regime, sol.mesh, False, False).unknowns.blocks
    b = next(b for b in blocks if b.phase == 0)
    cols = stack[:, b.start:b.start + b.size].reshape(6, b.cols, b.rows).transpose(0, 2, 1).reshape(6 * b.rows, b.cols)
    x_from = sol.sigma[0]
    x_to = collocation.nodes(collocation.graded_widths(sol.mesh.arm, 0.011, "end"), sol.mesh.degree)
    dx = np.random.default_rng(0).standard_normal(656)
    cases = {
        "graded_widths (16 intervals)": lambda: collocation.graded_widths(16, 0.01, "end"),
        "self-contact margin (323 knots)": lambda: margins.self_contact_margin(line["s"], line["x"], line["y"]),
        f"the path's columns ({line['s'].size} nodes: two arms, an arc)": lambda: route_paths._path_of(sol),
        f"interp_columns ({cols.shape[0]} rows, {x_from.size} onto {x_to.size} nodes)":
            lambda: layout.interp_columns(cols, x_from, x_to, sol.mesh.degree),
    }
    out = {}
    for name, run in cases.items():
        got, times = {}, {False: [], True: []}
        for _ in range(rounds):
            for on in (False, True):
                kernels._state["lib"] = lib if on else None
                t = time.perf_counter()
                for _ in range(calls):
                    r = run()
                times[on].append((time.perf_counter() - t) / calls)
                got[on] = r
        same = (np.array_equal(got[False], got[True]) if isinstance(got[True], np.ndarray) else
                all(np.array_equal(getattr(got[False], k), getattr(got[True], k)) for k in ("s", "x", "y", "th", "kappa", "nx", "ny"))
                if isinstance(got[True], route_paths.Path) else got[False] == got[True])
        out[name] = (statistics.median(times[False]), statistics.median(times[True]), same)
    kernels._state["lib"] = lib
    addr = dx.ctypes.data
    times = {False: [], True: []}
    for _ in range(rounds):
        for on in (False, True):
            t = time.perf_counter()
            for _ in range(calls):
                lu.norm_inf(656, addr) if on else _norm_inf(dx)
            times[on].append((time.perf_counter() - t) / calls)
    out["max-norm of a step (656 entries)"] = (statistics.median(times[False]), statistics.median(times[True]),
                                       lu.norm_inf(656, addr) == _norm_inf(dx))
    print(f"median of {rounds} rounds of {calls} calls, in turns (us a call)\n")
    print("| kernel | Python and numpy | C (kernels.c; the max-norm sparse_lu.c's) | same doubles |\n|---|---|---|---|")
    for name, (py, c, same) in out.items():
        print(f"| {name} | {1e6 * py:.1f} | {1e6 * c:.1f} | {'yes' if same else 'NO'} |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7, help="rounds, each way in turns (median of them)")
    ap.add_argument("--calls", type=int, default=2000, help="calls a round")
    ap.add_argument("--cache", help="the compile cache (default: a fresh temporary one, in which the "
                                    "sweep that makes the data compiles for minutes)")
    args = ap.parse_args()
    os.environ["CAPSTAN_OCP_COMPILE"] = "1"
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["CAPSTAN_OCP_CACHE"] = args.cache or tmp
        main(args.rounds, args.calls)
