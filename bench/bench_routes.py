"""Benchmark: routes of one, two and three pulleys, cold and in a sweep, and the cost per pulley.

All in one process, side by side, medians over repeats:

* a cold ``solve_route`` (with its error estimate) at 6 loads from 1e-3 to 0.3, NLPs built beforehand;
* a sweep point (``sweep_route``, each step warm-started from the last, Newton's method) along 40
  loads from 0.3 to 1e-4, with the transition loads located on the way, without the error
  estimate (``error=False``, as bench_speed.py's warm point; the default estimates it);
* the one-pulley route beside ``co.solve`` on the same scene (the single cylinder's own path),
  and its cold solve load by load;
* the unknowns of each route's arc regime, the cost of one Newton iteration on it (a Newton solve
  started at its root: one residual, Jacobian and factorisation), and each time over
  the one-pulley route's (the baseline, measured in the same run).

Routes: the one-pulley route (d = 5, mu = 0.35, phi = pi, ell = 40); the two-pulley belt and the
three-pulley serpentine of problems/routes.py.

Run: ``python bench/bench_routes.py [--repeats 5]``
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

import capstan_ocp as co
from capstan_ocp.assembler import route_problem
from capstan_ocp.regimes import route_regime

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # problems/ is the repository's, not installed
from problems.routes import BELT, BELT_ELL, SERPENTINE, SERPENTINE_ELL  # noqa: E402

ROUTES = {"one pulley": (co.Route.single(5.0, 0.35), 40.0), "two-pulley belt": (BELT, BELT_ELL),
          "serpentine (3)": (SERPENTINE, SERPENTINE_ELL)}
COLD_LOADS = np.geomspace(1e-3, 0.3, 6)
SWEEP_LOADS = np.geomspace(0.3, 1e-4, 40)


def _median(fn, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def measure(repeats: int) -> dict:
    out = {}
    for name, (route, ell) in ROUTES.items():
        n = len(route.pulleys)
        co.sweep_route(SWEEP_LOADS, route, ell=ell, error=False)  # builds every regime the runs meet
        for f in COLD_LOADS:
            co.solve_route(f, route, ell=ell)
        cold = _median(lambda: [co.solve_route(f, route, ell=ell) for f in COLD_LOADS], repeats) / COLD_LOADS.size
        sweep = _median(lambda: co.sweep_route(SWEEP_LOADS, route, ell=ell, error=False), repeats) / SWEEP_LOADS.size
        prob = route_problem(route_regime(("arc",) * n, tuple(q.mu > 0 for q in route.pulleys)))
        sol = co.solve_route(0.3, route, ell=ell, error=False)
        newton = _median(lambda: prob.solve(sol.params, sol.w, "newton"), repeats * 5)
        out[name] = dict(pulleys=n, cold=cold, sweep=sweep, unknowns=prob.n_eq, newton=newton)
    single = _median(lambda: [co.solve(f, 5.0, 0.35) for f in COLD_LOADS], repeats) / COLD_LOADS.size
    out["co.solve, one cylinder"] = dict(pulleys=1, cold=single)
    route, ell = ROUTES["one pulley"]
    out["per load"] = {float(f): _median(lambda: co.solve_route(float(f), route, ell=ell), repeats) for f in COLD_LOADS}
    return out


def table(res: dict) -> list:
    base = res["one pulley"]
    lines = ["| route | pulleys | arc-regime unknowns | one Newton iteration | cold solve (mean of 6 loads) | per pulley | sweep point "
             "| per pulley | cold / one pulley | sweep / one pulley |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in res.items():
        if name == "per load":
            continue
        if "sweep" not in r:
            lines.append(f"| {name} | 1 | | | {1e3 * r['cold']:.1f} ms | | | | "
                         f"{r['cold'] / base['cold']:.2f} | |")
            continue
        n = r["pulleys"]
        lines.append(f"| {name} | {n} | {r['unknowns']} | {1e3 * r['newton']:.2f} ms | {1e3 * r['cold']:.1f} ms | "
                     f"{1e3 * r['cold'] / n:.1f} ms | {1e3 * r['sweep']:.1f} ms | {1e3 * r['sweep'] / n:.1f} ms | "
                     f"{r['cold'] / base['cold']:.2f} | {r['sweep'] / base['sweep']:.2f} |")
    return lines


def main(repeats: int = 5) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", (co.StrainWarning, co.MultipleEquilibriaWarning))
        res = measure(repeats)
    print(f"Routes, medians of {repeats} runs (cold: {COLD_LOADS.size} loads 1e-3..0.3; sweep: "
          f"{SWEEP_LOADS.size} loads 0.3..1e-4)")
    print("\n".join(table(res)))
    print("one-pulley route, cold solve by load: " + ", ".join(f"{f:.3g}: {1e3 * t:.1f} ms"
                                                            for f, t in res["per load"].items()))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    main(ap.parse_args().repeats)
