"""Benchmark: compiled evaluation (``CAPSTAN_OCP_COMPILE=1``, capstan_ocp.compiled) against CasADi's
own, on the warm sweep point and the design map of bench_speed.py, each run in a fresh process, the
two in turns.

* The one-time cost: the first process with compiled evaluation, on an empty cache, solving the
  Fig. 15 line (d = 5, mu = 0.35, 100 loads) and so compiling its functions (wall time, whole).
* The warm sweep point: the median of the per-point wall times of that sweep, after one sweep
  that builds the NLPs, median of 5 sweeps a process; the largest difference in fl/f0 between
  the two evaluations over the 100 loads.
* The design map: ``co.sweep_many`` over ``--map-scenes`` scenes on 2 processes (d = 1 to 20,
  mu = 0.35, f0 = 1e-4 to 0.3), timed whole, the cache already filled by an untimed map.

``--fresh``: what a fresh process pays and gains, both ways in turns (the cache filled): its import
and first solve, then one sweep of the Fig. 15 line of 100 and of 1000 loads (``error=False``),
each timed whole, medians of ``--rounds`` processes.

Run: ``python bench/compiled_speed.py [--rounds 3] [--map-scenes 100000] [--cache DIR] [--map-only]``
or ``python bench/compiled_speed.py --fresh --cache DIR``.
Needs gcc (or a cache already filled: ``--cache``).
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
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: The warm sweep point's measurement (after a sweep that builds the NLPs, the median over 5 sweeps
#: of the per-point medians): ``per``, and ``res`` the last sweep. (bench/sparse_lu.py's too.)
WARM_SWEEP = """
import numpy as np, capstan_ocp as co
F0S = np.geomspace(1e-4, 1e-1, 100)
co.sweep(F0S, 5.0, 0.35, error=False)
per = []
for _ in range(5):
    res = co.sweep(F0S, 5.0, 0.35, error=False)
    per.append(statistics.median(s.stats["wall_time"] for s in res.solutions[1:]))
"""

WARM = """
import json, statistics, warnings
warnings.simplefilter("ignore")
""" + WARM_SWEEP + """
print(json.dumps(dict(ms=1e3 * statistics.median(per), ratios=[s.ratio for s in res.solutions])))
"""

MAP = f"""
import json, sys, warnings
warnings.simplefilter("ignore")
sys.path.insert(0, {os.path.join(ROOT, "bench")!r})
from bench_speed import design_map  # the map bench_speed.py times
n = int(sys.argv[1]); n_d = 400 if n >= 100_000 else max(2, n // 250)
m = design_map(n // n_d, n_d)
print(json.dumps(dict(wall=m["wall"], ok=m["ok"])))
"""


FRESH = """
import json, sys, time
t = time.perf_counter()
import warnings
import numpy as np, capstan_ocp as co
warnings.simplefilter("ignore")
co.solve(0.02, 5.0, 0.35)
t1 = time.perf_counter()
co.sweep(np.geomspace(1e-4, 1e-1, int(sys.argv[1])), 5.0, 0.35, error=False)
print(json.dumps(dict(first=t1 - t, sweep=time.perf_counter() - t1)))
"""


def fresh(rounds: int, cache: str) -> None:
    runs = {(n, on): [] for n in (100, 1000) for on in (False, True)}
    for _ in range(rounds):
        for key in runs:
            runs[key].append(_run(FRESH, key[1], cache, str(key[0])))
    print(f"A fresh process, medians of {rounds}, in turns (s)")
    print("| loads | imports + first solve, CasADi's | compiled | the sweep, CasADi's | compiled | whole, CasADi's | compiled |")
    print("|---|---|---|---|---|---|---|")
    for n in (100, 1000):
        med = {(k, on): statistics.median(r[k] for r in runs[(n, on)]) for k in ("first", "sweep") for on in (False, True)}
        whole = [statistics.median(r["first"] + r["sweep"] for r in runs[(n, on)]) for on in (False, True)]
        print(f"| {n} | {med[('first', False)]:.3f} | {med[('first', True)]:.3f} | {med[('sweep', False)]:.3f} | "
              f"{med[('sweep', True)]:.3f} | {whole[0]:.3f} | {whole[1]:.3f} |")


def _run(code: str, compiled: bool, cache: str, *args) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("CAPSTAN_OCP_COMPILE", "CAPSTAN_OCP_CACHE")}
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    if compiled:
        env |= {"CAPSTAN_OCP_COMPILE": "1", "CAPSTAN_OCP_CACHE": cache}
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, check=True)
    return json.loads(out.stdout)


def main(rounds: int, map_scenes: int, cache: str | None = None, map_only: bool = False) -> None:
    with (tempfile.TemporaryDirectory() if cache is None else contextlib.nullcontext(cache)) as cache:
        warm = {False: [], True: []}
        if not map_only:
            t = time.perf_counter()
            _run(WARM, True, cache)
            first = time.perf_counter() - t
            for _ in range(rounds):
                for on in (False, True):
                    warm[on].append(_run(WARM, on, cache))
            diff = max(abs(a / b - 1) for a, b in zip(warm[True][-1]["ratios"], warm[False][-1]["ratios"]))
        _run(MAP, True, cache, str(map_scenes))  # fills the cache for the map's other regimes
        maps = {False: [], True: []}
        for _ in range(rounds):
            for on in (False, True):
                maps[on].append(_run(MAP, on, cache, str(map_scenes)))
    if not map_only:
        print(f"The first compiled Fig. 15 sweep took {first:.1f} s (whole process"
              f"{', an empty cache' if cache is None else ', the cache given'})")
    print(f"Medians of {rounds} processes each, in turns")
    print("| measure | CasADi's evaluation | compiled | ratio |")
    print("|---|---|---|---|")
    if not map_only:
        a, b = (statistics.median(r["ms"] for r in warm[on]) for on in (False, True))
        print(f"| warm sweep point, default mesh (largest difference in fl/f0 {diff:.1e}) | {a:.2f} ms | {b:.2f} ms | "
              f"{b / a:.2f} |")
    a, b = (statistics.median(r["wall"] for r in maps[on]) for on in (False, True))
    ok = maps[True][-1]["ok"], maps[False][-1]["ok"]
    print(f"| {map_scenes:.0e}-scene design map on 2 processes ({ok[1]} / {ok[0]} admissible) | {a:.1f} s | {b:.1f} s "
          f"| {b / a:.2f} |".replace("e+0", "e"))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--map-scenes", type=int, default=100_000)
    ap.add_argument("--cache", help="a cache folder to use and keep (default: a fresh, empty one, removed after)")
    ap.add_argument("--map-only", action="store_true", help="the design map alone (no warm point, no first sweep)")
    ap.add_argument("--fresh", action="store_true", help="a fresh process's import, first solve and one sweep, both ways")
    a = ap.parse_args()
    if a.fresh:
        if a.cache is None:
            ap.error("--fresh needs --cache DIR, filled (by a run without --fresh)")
        fresh(a.rounds, a.cache)
    else:
        main(a.rounds, a.map_scenes, a.cache, a.map_only)
