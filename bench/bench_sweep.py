"""Benchmark: the Fig. 15 sweep (4 diameters x 100 loads, mu = 0.35, both regimes).

Measured in one process, medians over repeats, side by side:

* ``continuation``: :func:`capstan_ocp.sweeps.sweep` per diameter, serial;
* ``cold``: the baseline, an independent cold :func:`capstan_ocp.solve` per load, serial;
* ``processes``: :func:`capstan_ocp.sweeps.sweep_many`, the four lines on a 2-process pool
  (includes starting the processes and their NLP builds);
* ``build``: the first solve in a fresh interpreter, split into NLP build and solve;
* per-load costs: a warm sweep point on the 8/16-interval mesh of degree 5 (error in fl/f0
  checked against the quadrature reference), and a cold ``solve`` at loads across the range
  (NLPs already built, default mesh, with its error estimate).

Run: ``python bench/bench_sweep.py [--repeats 5]``
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

import numpy as np

import capstan_ocp as co
from capstan_ocp.sweeps import sweep, sweep_many

DIAMETERS = (1.0, 2.0, 5.0, 10.0)
F0S = np.geomspace(1e-4, 1e-1, 100)

BUILD_SNIPPET = """
import time, json
t = time.perf_counter()
import capstan_ocp as co
t_imp = time.perf_counter() - t
t = time.perf_counter(); sol = co.solve(0.02, 5.0, 0.35); t_first = time.perf_counter() - t
t = time.perf_counter(); co.solve(0.021, 5.0, 0.35); t_second = time.perf_counter() - t
print(json.dumps(dict(import_s=t_imp, first_s=t_first, second_s=t_second)))
"""


def _timed(fn, repeats):
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return statistics.median(out)


def main(repeats: int = 5) -> dict:
    for d in DIAMETERS:  # build and cache every NLP this process needs
        co.solve(2e-2, d, 0.35)
        co.solve(1e-4, d, 0.35)

    def continuation(error=False):
        for d in DIAMETERS:
            r = sweep(F0S, d, 0.35, progress=False, error=error)
            assert r.ok.all()

    def cold():
        for d in DIAMETERS:
            for f0 in F0S:
                co.solve(f0, d, 0.35)

    def cold_no_error():
        for d in DIAMETERS:
            for f0 in F0S:
                co.solve(f0, d, 0.35, error=False)

    def processes(error=False):
        rs = sweep_many(F0S, [dict(d=d, mu=0.35) for d in DIAMETERS], max_workers=2, error=error)
        assert all(r.ok.all() for r in rs)

    res = {
        "continuation_s": _timed(continuation, repeats),
        "continuation_error_s": _timed(lambda: continuation(True), repeats),
        "cold_s": _timed(cold_no_error, max(1, repeats // 2)),
        "processes_s": _timed(processes, repeats),
        "processes_error_s": _timed(lambda: processes(True), repeats),
    }
    # Per-load costs.
    from capstan_ocp.reference import reference

    light = co.Mesh(8, 16, 5)
    line = sweep(F0S, 5.0, 0.35, mesh=light, progress=False, error=False)
    line = sweep(F0S, 5.0, 0.35, mesh=light, progress=False, error=False)  # NLPs built: time the second
    warm = [s.stats["wall_time"] for s in line.solutions[1:]]
    errs = [abs(line.solutions[i].ratio / reference(F0S[i], 5.0, 0.35, line.solutions[i].regime).ratio - 1)
            for i in range(0, len(F0S), 11)]
    res["warm_light_ms"] = 1e3 * statistics.median(warm)
    res["warm_light_max_err"] = max(errs)
    cold_times = []
    for f0 in np.geomspace(1e-4, 0.5, 12):
        t = time.perf_counter()
        co.solve(f0, 5.0, 0.35)
        cold_times.append(time.perf_counter() - t)
    res["cold_median_ms"], res["cold_max_ms"] = 1e3 * statistics.median(cold_times), 1e3 * max(cold_times)
    import json

    builds = [json.loads(subprocess.run([sys.executable, "-c", BUILD_SNIPPET], capture_output=True, text=True,
                                        check=True).stdout) for _ in range(3)]
    res["first_solve_s"] = statistics.median(b["first_s"] for b in builds)
    res["second_solve_s"] = statistics.median(b["second_s"] for b in builds)
    n = len(DIAMETERS) * len(F0S)
    print(f"Fig. 15 sweep: {len(DIAMETERS)} diameters x {len(F0S)} loads = {n} solves, mu = 0.35; "
          f"medians of {repeats} runs")
    per_load = 1e3 * res["continuation_s"] / n
    print(f"  continuation, serial        {res['continuation_s']:.2f} s  ({per_load:.1f} ms/load)")
    print(f"  cold solves, serial (base)  {res['cold_s']:.2f} s  ({1e3 * res['cold_s'] / n:.1f} ms/load)  "
          f"ratio base/continuation = {res['cold_s'] / res['continuation_s']:.2f}")
    print(f"  sweep_many, 2 processes     {res['processes_s']:.2f} s  (with process start and NLP builds)")
    print(f"  with error estimates: continuation {res['continuation_error_s']:.2f} s, "
          f"2 processes {res['processes_error_s']:.2f} s")
    print(f"  warm sweep point, Mesh(8, 16, 5): median {res['warm_light_ms']:.1f} ms, "
          f"max error in fl/f0 {res['warm_light_max_err']:.1e} (10 loads vs reference)")
    print(f"  cold solve at 12 loads 1e-4..0.5 (default mesh, with error estimate): median "
          f"{res['cold_median_ms']:.1f} ms, max {res['cold_max_ms']:.1f} ms")
    print(f"  fresh interpreter: first solve (builds f0* and arc NLPs) {res['first_solve_s']:.3f} s, "
          f"next solve {1e3 * res['second_solve_s']:.1f} ms")
    return res


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    main(ap.parse_args().repeats)
