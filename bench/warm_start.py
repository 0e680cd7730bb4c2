"""Benchmark: where a warm sweep step starts, and what it costs (bench/newton_step.md, "Release 0.14").

``--factorizations`` (this tree, one process): Newton factorisations

* along the 100 loads of the d = 5, mu = 0.35 line of Fig. 15
  (``co.sweep(np.geomspace(1e-4, 1e-1, 100), 5, 0.35, error=False)``) with the predictor through 1
  to 4 points (``route_sweeps.PREDICTOR_POINTS``), and with the step's start read as the
  collocation polynomial instead of piecewise-linear;
* along 100 values of mu and of d (f0 = 0.02) with the predictor off and on;
* over 12 cold solves (f0 = 1e-4 to 0.5) with the fine rung's start read as the collocation
  polynomial (the default) and piecewise-linear.

``--residuals``: the residual ``||G||_inf`` at the start of the sweep's step to load 80 of that
line, from the last point alone and from the parabola; and of load 79's answer at its own load on
the widths graded from it, read piecewise-linear and as the polynomial (the resampling's own
error).

``--interp``: ``layout.interp_columns`` on one arm (4 rows, 81 nodes), piecewise-linear and as
the degree-5 polynomial (median of 5 x 5000 calls).

``--parts``: where a warm point's time goes on the design map's lines (six of bench_speed's d = 1
to 20, 250 loads to 0.3), each part timed by a ``time.perf_counter`` wrapper.

``--predictor``: the predictor along f0 on the design map's lines, 0.15's against this tree's and
each change alone (factorisations, ms a point, fl/f0).

``--kept``: the mesh kept while its grading is within ``route_sweeps.GRADING_KEPT``: fl/f0 against
regrading at every step and against the reference, along f0, mu and d, and the steps that kept it.

``--tree A --tree B [--rounds 3] [--compiled CACHE]``: each tree in its own interpreter (``python -P`` from an empty
directory, so that ``PYTHONPATH`` alone decides which tree is imported), the trees in turns: the
warm sweep point (the median over 5 sweeps of the per-point median wall time) along f0, mu and d,
12 cold solves with the estimate (median and worst of the per-load medians over 5 rounds), and the
factorisations along each line (counted from ``Newton.stats``, which 0.13 has too); with
``--compiled CACHE``, each with compiled evaluation (``CAPSTAN_OCP_COMPILE=1``) from that cache.

Run: ``python bench/warm_start.py --factorizations --residuals --interp --parts --kept --predictor`` or
``python bench/warm_start.py --tree DIR --tree DIR``
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ONE_RUN = f"""
import json, statistics, sys, time, warnings
sys.path.insert(0, {os.path.dirname(os.path.abspath(__file__))!r})
""" + """
import numpy as np
import capstan_ocp as co
from warm_start import _counter  # (this file, the bench's own; capstan_ocp is the tree's)
warnings.simplefilter("ignore")
count = _counter()
LINES = {"f0": ((np.geomspace(1e-4, 1e-1, 100), 5.0, 0.35), {}),
         "mu": ((np.linspace(0.05, 0.6, 100), 5.0), dict(f0=0.02, vary="mu")),
         "d": ((np.geomspace(1.0, 20.0, 100),), dict(mu=0.35, f0=0.02, vary="d"))}
out = {}
for name, (args, kw) in LINES.items():
    co.sweep(*args, error=False, **kw)
    count["n"] = 0
    co.sweep(*args, error=False, **kw)
    out[name + "_factorizations"] = count["n"]
    per = []
    for _ in range(5):
        r = co.sweep(*args, error=False, **kw)
        per.append(statistics.median(x.stats["wall_time"] for x in r.solutions[1:]))
    out[name + "_ms"] = 1e3 * statistics.median(per)
F = np.geomspace(1e-4, 0.5, 12)
for f0 in F:
    co.solve(f0, 5.0, 0.35)
per = {f0: [] for f0 in F}
for _ in range(5):
    for f0 in F:
        t = time.perf_counter(); co.solve(f0, 5.0, 0.35); per[f0].append(time.perf_counter() - t)
cold = [statistics.median(v) for v in per.values()]
out.update(cold_ms=1e3 * statistics.median(cold), worst_ms=1e3 * max(cold), version=co.__version__)
print(json.dumps(out))
"""

def _counter():
    from capstan_ocp.newton import Newton

    count = {"n": 0}
    solve = Newton.solve

    def counting(self, *a, **k):
        out = solve(self, *a, **k)
        count["n"] += self.stats["factorizations"]
        return out

    Newton.solve = counting
    return count


def factorizations() -> None:
    import warnings

    import numpy as np

    import capstan_ocp as co
    import capstan_ocp.layout as layout
    import capstan_ocp.route_sweeps as rs

    warnings.simplefilter("ignore")
    count = _counter()
    loads = np.geomspace(1e-4, 1e-1, 100)
    kept = rs.PREDICTOR_POINTS

    def counted(*args, **kw):
        count["n"] = 0
        co.sweep(*args, error=False, **kw)
        return count["n"]

    co.sweep(loads, 5.0, 0.35, error=False)  # the NLPs built, and what a process does once
    print("Along f0 (the Fig. 15 line)\n| predictor points | factorisations |\n|---|---|")
    for points in (1, 2, 3, 4):
        rs.PREDICTOR_POINTS = points
        print(f"| {points}{' (kept)' if points == kept else ''} | {counted(loads, 5.0, 0.35)} |")
    rs.PREDICTOR_POINTS = kept
    relaid = rs.relaid
    rs.relaid = lambda sol, carry=None, polynomial=True, kept=0.0: relaid(sol, carry, False, kept)
    print(f"| {rs.PREDICTOR_POINTS}, the points carried piecewise-linear | {counted(loads, 5.0, 0.35)} |")
    rs.relaid = relaid
    lines = {"mu = 0.05 to 0.6, d = 5": (np.linspace(0.05, 0.6, 100), dict(d=5.0, f0=0.02, vary="mu")),
             "d = 1 to 20, mu = 0.35": (np.geomspace(1.0, 20.0, 100), dict(mu=0.35, f0=0.02, vary="d"))}
    print("\nAlong another parameter (100 points)\n| line | last point | parabola |\n|---|---|---|")
    for label, (values, kw) in lines.items():
        co.sweep(values, error=False, **kw)
        counts = []
        for points in (1, kept):
            rs.PREDICTOR_POINTS = points
            counts.append(counted(values, **kw))
        print(f"| {label} | {counts[0]} | {counts[1]} |")
    rs.PREDICTOR_POINTS = kept
    cold = np.geomspace(1e-4, 0.5, 12)
    print("\n12 cold solves (f0 = 1e-4 to 0.5, with the estimate)\n| fine rung's start | factorisations |\n|---|---|")
    interp = layout.interp_columns
    for label, fun in (("the collocation polynomial (kept)", interp),
                       ("piecewise-linear", lambda A, a, b, degree=None: interp(A, a, b))):
        layout.interp_columns = fun
        for f0 in cold:
            co.solve(f0, 5.0, 0.35)
        count["n"] = 0
        for f0 in cold:
            co.solve(f0, 5.0, 0.35)
        print(f"| {label} | {count['n']} |")
    layout.interp_columns = interp


def residuals() -> None:
    """The start residuals (``||G||_inf`` before the first step), logged from the Newton loop."""
    import warnings

    import numpy as np

    import capstan_ocp as co
    import capstan_ocp.newton as newton
    import capstan_ocp.route_sweeps as rs
    from capstan_ocp.route_continuation import continuation_step
    from capstan_ocp.route_regime_solve import relaid

    warnings.simplefilter("ignore")
    loads = np.geomspace(1e-4, 1e-1, 100)
    line = co.sweep(loads, 5.0, 0.35, error=False).solutions
    i_f0 = _problem(line[80]).param_names.index("f0")
    log = []
    solve = newton.Newton.solve

    def logging(self, w0, params, finish=None):
        self.x[:] = w0
        self.p[:] = params
        self._gj.call()
        log.append((float(params[i_f0]), float(np.max(np.abs(self.g)))))
        return solve(self, w0, params, finish)

    newton.Newton.solve = logging
    kept = rs.PREDICTOR_POINTS
    for label, points in (("the last point alone", 1), ("the parabola through the last three", kept)):
        rs.PREDICTOR_POINTS = points
        log.clear()
        co.sweep(loads, 5.0, 0.35, error=False)
        first = next(r for f, r in log if f == loads[80])
        print(f"the sweep's step to load 80, from {label}: start residual {first:.2g}")
    rs.PREDICTOR_POINTS = kept
    last, args = line[79], (line[79].xi, line[79].ell, line[79].mesh, line[79].extensible, "newton")
    for poly in (False, True):
        log.clear()
        continuation_step(last.route, relaid(last, polynomial=poly), loads[79], *args)
        print(f"load 79's answer on the widths graded from it, at its own load, read "
              f"{'as the polynomial' if poly else 'piecewise-linear'}: start residual {log[0][1]:.2g}")
    newton.Newton.solve = solve


def _problem(sol):
    from capstan_ocp.assembler import route_problem

    return route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible)


def interp() -> None:
    import statistics
    import timeit

    import numpy as np

    from capstan_ocp.collocation import graded_widths, nodes
    from capstan_ocp.layout import interp_columns

    old, new = nodes(graded_widths(16, 0.05), 5), nodes(graded_widths(16, 0.051), 5)
    A = np.random.default_rng(0).random((4, 81))
    for label, degree in (("piecewise-linear", None), ("the degree-5 polynomial", 5)):
        t = statistics.median(timeit.repeat(lambda: interp_columns(A, old, new, degree), number=5000, repeat=5))
        print(f"interp_columns, one arm, {label}: {1e6 * t / 5000:.1f} us")


#: The design map's lines (bench_speed.design_map: d = 1 to 20, mu = 0.35, 250 loads to 0.3), six of them.
MAP_LOADS, MAP_DS = (1e-4, 0.3, 250), (1.0, 20.0, 6)


def parts() -> None:
    """Where a warm point's time goes on the design map's lines: each part timed by a
    ``time.perf_counter`` wrapper (its calls included, the wrapper's ~1 us each too), per point."""
    import collections
    import time
    import warnings

    import numpy as np

    import capstan_ocp as co
    from _timing import timed  # (bench/, the script's directory)
    from capstan_ocp import assembler, newton, route_paths, route_regime_solve as rrs, route_sweeps as rs, solution

    warnings.simplefilter("ignore")
    spent, calls = collections.Counter(), collections.Counter()

    parts = (
            (rs, "continuation_step", "the step (select, solve_route_regime, Newton, Solution)"),
            (rrs, "_solved", "  Newton's method with its checks (Problem.solve)"),
            (newton.Newton, "solve", "    Newton.solve: residual, Jacobian, QR, output function"),
            (assembler.Problem, "evaluate", "      the output function (Problem.evaluate)"),
            (rrs, "route_solution", "  the Solution and its margins (route_solution)"),
            (solution, "self_contact_margin", "    the self-contact margin"),
            (route_paths, "_path_of", "    the rod's path (route_paths.path_of, built once a solution)"),
            (rs, "relaid", "the next mesh (relaid: grading, resampling)"),
            (rrs, "layout_widths", "  the widths graded afresh (layout_widths)"),
            (rs, "predicted", "the predictor (route_continuation.predicted)"))
    for owner, name, label in parts:
        timed(owner, name, label, spent, calls=calls)
    f0s = np.geomspace(*MAP_LOADS)
    ds = np.geomspace(*MAP_DS)
    for d in ds:
        co.sweep(f0s[:50], float(d), 0.35, error=False)
    spent.clear(), calls.clear()
    t = time.perf_counter()
    for d in ds:
        co.sweep(f0s, float(d), 0.35, error=False)
    n = len(ds) * len(f0s)
    print(f"{n} warm points on the design map's lines: {1e3 * (time.perf_counter() - t) / n:.3f} ms a point "
          f"(with the wrappers), of which")
    for label in (label for _, _, label in parts):
        print(f"  {label:62s} {1e3 * spent[label] / n:.3f} ms  ({calls[label] / n:.2f} calls)")


def predictor() -> None:
    """The predictor along f0 on four lines of the design map's kind (d = 1, 2, 5, 20; 250 loads to
    0.3): 0.15's (the parabola in f0, the earlier points carried piecewise-linear where the mesh
    moved) against this tree's (PREDICTOR_POINTS in ln f0, carried as the collocation polynomial),
    and each change alone. Factorisations, points by their factorisations, ms a point (the best of
    3 runs of the four lines), and fl/f0 against this tree's."""
    import collections
    import time
    import warnings

    import numpy as np

    import capstan_ocp as co
    import capstan_ocp.newton as newton
    import capstan_ocp.route_sweeps as rs

    warnings.simplefilter("ignore")
    f0s, ds = np.geomspace(*MAP_LOADS), (1.0, 2.0, 5.0, 20.0)
    counts = []
    solve = newton.Newton.solve

    def counting(self, *a, **k):
        out = solve(self, *a, **k)
        counts.append(self.stats["factorizations"])
        return out

    predicted, relaid, points = rs.predicted, rs.relaid, rs.PREDICTOR_POINTS
    variants = {"0.15: parabola in f0, carried piecewise-linear": (3, False, False),
                "parabola in f0, carried as the polynomial": (3, False, True),
                f"{points} points in ln f0, carried piecewise-linear": (points, True, False),
                f"this tree: {points} points in ln f0, carried as the polynomial": (points, True, True)}
    ours = None
    print("| predictor along f0 | factorisations | points by factorisations | ms a point | max |fl/f0 change| |")
    print("|---|---|---|---|---|")
    for label, (k, logs, poly) in reversed(variants.items()):
        rs.PREDICTOR_POINTS = k
        rs.predicted = lambda pts, at, onto, logs=False, _l=logs: predicted(pts, at, onto, logs=_l)
        rs.relaid = lambda sol, carry=None, polynomial=True, kept=0.0, _p=poly: relaid(sol, carry, _p, kept)
        for d in ds:
            co.sweep(f0s[:50], d, 0.35, error=False)
        newton.Newton.solve = counting
        counts.clear()
        ratios = np.array([[s.ratio for s in co.sweep(f0s, d, 0.35, error=False)] for d in ds])
        newton.Newton.solve = solve
        runs = []
        for _ in range(3):
            t = time.perf_counter()
            for d in ds:
                co.sweep(f0s, d, 0.35, error=False)
            runs.append((time.perf_counter() - t) / ratios.size)
        ours = ratios if ours is None else ours
        by = dict(sorted(collections.Counter(counts).items()))
        print(f"| {label} | {sum(counts)} | {by} | {1e3 * min(runs):.3f} | {np.max(np.abs(ratios / ours - 1)):.1e} |")
    rs.predicted, rs.relaid, rs.PREDICTOR_POINTS = predicted, relaid, points


def kept() -> None:
    """The mesh kept while its grading is within GRADING_KEPT: fl/f0 against regrading at every step,
    and against the reference, along f0, mu and d (100 points each); steps that kept their mesh."""
    import warnings

    import numpy as np

    import capstan_ocp as co
    import capstan_ocp.route_sweeps as rs
    from capstan_ocp.reference import reference

    warnings.simplefilter("ignore")
    tol = rs.GRADING_KEPT
    for vary, (vals, fixed) in {"f0": (np.geomspace(1e-4, 1e-1, 100), dict(d=5.0, mu=0.35)),
                                "mu": (np.linspace(0.05, 0.6, 100), dict(d=5.0, f0=0.02)),
                                "d": (np.geomspace(1.0, 20.0, 100), dict(mu=0.35, f0=0.02))}.items():
        runs = {}
        for k in (tol, 0.0):
            rs.GRADING_KEPT = k
            runs[k] = co.sweep(vals, vary=vary, error=False, **fixed)
        rs.GRADING_KEPT = tol
        a, b = (np.array([s.ratio for s in runs[k].solutions]) for k in (tol, 0.0))
        same = sum(x.widths is y.widths for x, y in zip(runs[tol].solutions[:-1], runs[tol].solutions[1:]))
        err = {k: max(abs(s.ratio / reference(sc.f0, sc.d, sc.mu, s.regime).ratio - 1)
                      for sc, s in list(zip(runs[k].scenes, runs[k].solutions))[::9]) for k in (tol, 0.0)}
        print(f"along {vary}: {same} of 99 steps kept the mesh; max |fl/f0 / regraded - 1| "
              f"{np.max(np.abs(a / b - 1)):.1e}; error against the reference (every 9th point) "
              f"{err[tol]:.1e} kept, {err[0.0]:.1e} regraded at every step")


def trees(dirs: list, rounds: int, cache: str | None = None) -> None:
    rows = {d: [] for d in dirs}
    with tempfile.TemporaryDirectory() as empty:
        for _ in range(rounds):
            for d in dirs:
                env = dict(os.environ, PYTHONPATH=os.path.abspath(d))
                if cache:  # (compiled evaluation, from a cache already filled)
                    env.update(CAPSTAN_OCP_COMPILE="1", CAPSTAN_OCP_CACHE=os.path.abspath(cache))
                out = subprocess.run([sys.executable, "-P", "-c", ONE_RUN], env=env, cwd=empty, capture_output=True,
                                     text=True, check=True)
                rows[d].append(json.loads(out.stdout.strip().splitlines()[-1]))
    keys = ("f0_ms", "mu_ms", "d_ms", "cold_ms", "worst_ms")
    print("| tree (version) | warm point, f0 (ms) | along mu (ms) | along d (ms) | cold median (ms) | cold worst (ms) "
          "| factorisations f0 / mu / d |")
    print("|---|---|---|---|---|---|---|")
    for d, runs in rows.items():
        cols = [", ".join(f"{r[k]:.3g}" for r in runs) for k in keys]
        fact = " / ".join(str(runs[0][f"{n}_factorizations"]) for n in ("f0", "mu", "d"))
        print(f"| {d} ({runs[0]['version']}) | " + " | ".join(cols) + f" | {fact} |")
    if len(dirs) == 2:  # (a noisy host: each round's two runs are neighbours in time)
        first, second = (rows[d] for d in dirs)
        ratios = {k: sorted(b[k] / a[k] for a, b in zip(first, second)) for k in keys}
        print(f"\nThe second tree over the first, round by round (median, and range): " + "; ".join(
            f"{k.removesuffix('_ms')} {statistics.median(v):.3f} ({v[0]:.3f} to {v[-1]:.3f})" for k, v in ratios.items()))


def main() -> None:
    # Each mode is one function of this file, named by its flag (run in this order).
    modes = {"factorizations": (factorizations, None), "residuals": (residuals, None), "interp": (interp, None),
             "parts": (parts, "where a warm point's time goes, on the map's lines"),
             "kept": (kept, "the mesh kept within GRADING_KEPT: answers, steps"),
             "predictor": (predictor, "the predictor along f0 on the map's lines, against 0.15's")}
    ap = argparse.ArgumentParser(description="Where a warm sweep step starts, and what it costs; two "
                                             "trees in turns (--tree). See this file's docstring.")
    for flag, (_, help_) in modes.items():
        ap.add_argument(f"--{flag}", action="store_true", help=help_)
    ap.add_argument("--tree", action="append", default=[], metavar="DIR",
                    help="a source tree to time, each in its own interpreter (twice to compare two)")
    ap.add_argument("--rounds", type=int, default=3, help="--tree's rounds, the trees in turns")
    ap.add_argument("--compiled", metavar="CACHE",
                    help="--tree with compiled evaluation from this cache (a function missing from it "
                         "compiles, unannounced, in the untimed first sweep of its line: fill it first)")
    args = ap.parse_args()
    chosen = [run for flag, (run, _) in modes.items() if getattr(args, flag)]
    if not (chosen or args.tree):
        ap.error(f"give {', '.join('--' + f for f in modes)}, or --tree DIR (twice to compare)")
    for run in chosen:
        run()
    if args.tree:
        trees(args.tree, args.rounds, args.compiled)


if __name__ == "__main__":
    main()
