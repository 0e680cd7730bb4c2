"""Benchmark: where a warm sweep step starts, and what it costs (bench/newton_step.md, "Release 0.14").

``--factorizations``: the Newton factorisations along the 100 loads of the d = 5, mu = 0.35 line of
Fig. 15 (``co.sweep(np.geomspace(1e-4, 1e-1, 100), 5, 0.35, error=False)``), with the predictor
through 1 to 4 points (``route_sweeps.PREDICTOR_POINTS``), and along 100 values of mu and of d
with the predictor off and on.

``--tree A --tree B [--rounds 3]``: the warm sweep point (the median over 5 sweeps of the per-point
median wall time) and 12 cold solves with the estimate (f0 = 1e-4 to 0.5; median and worst of the
per-load medians over 5 rounds), each tree in its own process, the trees in turns.

Run: ``python bench/warm_start.py --factorizations`` or ``python bench/warm_start.py --tree DIR --tree DIR``
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

ONE_RUN = """
import json, statistics, time, warnings
import numpy as np
import capstan_ocp as co
warnings.simplefilter("ignore")
F0S = np.geomspace(1e-4, 1e-1, 100)
co.sweep(F0S, 5.0, 0.35, error=False)
warm = []
for _ in range(5):
    r = co.sweep(F0S, 5.0, 0.35, error=False)
    warm.append(statistics.median(x.stats["wall_time"] for x in r.solutions[1:]))
F = np.geomspace(1e-4, 0.5, 12)
for f0 in F:
    co.solve(f0, 5.0, 0.35)
per = {f0: [] for f0 in F}
for _ in range(5):
    for f0 in F:
        t = time.perf_counter(); co.solve(f0, 5.0, 0.35); per[f0].append(time.perf_counter() - t)
cold = [statistics.median(v) for v in per.values()]
print(json.dumps(dict(warm_ms=1e3 * statistics.median(warm), cold_ms=1e3 * statistics.median(cold),
                      worst_ms=1e3 * max(cold))))
"""


def factorizations() -> None:
    import numpy as np

    import capstan_ocp as co
    import capstan_ocp.route_sweeps as rs
    from capstan_ocp.newton import Newton

    count = {"n": 0}
    solve = Newton.solve

    def counting(self, *a, **k):
        out = solve(self, *a, **k)
        count["n"] += self.stats["factorizations"]
        return out

    Newton.solve = counting
    loads = np.geomspace(1e-4, 1e-1, 100)
    kept = rs.PREDICTOR_POINTS
    co.sweep(loads, 5.0, 0.35, error=False)  # the NLPs built, and what a process does once
    print("| predictor points | factorisations |\n|---|---|")
    for points in (1, 2, 3, 4):
        rs.PREDICTOR_POINTS = points
        count["n"] = 0
        co.sweep(loads, 5.0, 0.35, error=False)
        print(f"| {points}{' (kept)' if points == kept else ''} | {count['n']} |")
    # Along mu and d (100 points, f0 = 0.02): each step's first solve from the last point or the parabola.
    lines = {"mu = 0.05 to 0.6, d = 5": (np.linspace(0.05, 0.6, 100), dict(d=5.0, f0=0.02, vary="mu")),
             "d = 1 to 20, mu = 0.35": (np.geomspace(1.0, 20.0, 100), dict(mu=0.35, f0=0.02, vary="d"))}
    print("\n| line | last point | parabola |\n|---|---|---|")
    for label, (values, kw) in lines.items():
        co.sweep(values, error=False, **kw)
        counts = []
        for points in (1, kept):
            rs.PREDICTOR_POINTS = points
            count["n"] = 0
            co.sweep(values, error=False, **kw)
            counts.append(count["n"])
        print(f"| {label} | {counts[0]} | {counts[1]} |")
    rs.PREDICTOR_POINTS = kept


def trees(dirs: list, rounds: int) -> None:
    rows = {d: [] for d in dirs}
    for _ in range(rounds):
        for d in dirs:
            env = dict(os.environ, PYTHONPATH=os.path.abspath(d))
            out = subprocess.run([sys.executable, "-c", ONE_RUN], env=env, capture_output=True, text=True, check=True)
            rows[d].append(json.loads(out.stdout.strip().splitlines()[-1]))
    print("| tree | warm point (ms) | cold median (ms) | cold worst (ms) |\n|---|---|---|---|")
    for d, runs in rows.items():
        cols = [", ".join(f"{r[k]:.3g}" for r in runs) for k in ("warm_ms", "cold_ms", "worst_ms")]
        print(f"| {d} | " + " | ".join(cols) + " |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--factorizations", action="store_true")
    ap.add_argument("--tree", action="append", default=[])
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    if args.factorizations:
        factorizations()
    if args.tree:
        trees(args.tree, args.rounds)
    if not (args.factorizations or args.tree):
        ap.error("give --factorizations or --tree DIR (twice to compare)")


if __name__ == "__main__":
    main()
