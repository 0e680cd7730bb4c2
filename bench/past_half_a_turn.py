"""Timing: one cold ``co.solve`` per load past half a turn (d = 5, mu = 0.35), and what it returns.

The answer's regime and fl/f0, or the refusal's class, beside each load's wall time (the builds
of the first solve are taken first, at phi = pi). Loads: 12, log-spaced from 1e-4 to 0.1
(``--top 0.5``: to 0.5, bench_speed.py's and bench_against_06.py's loads). Each angle's first
load pays that scene's own first costs (the search's load-free starts, kept afterwards).

Run: ``python bench/past_half_a_turn.py [--top 0.1] 200 250 300 359`` (angles in degrees).
"""
from __future__ import annotations

import math
import sys
import time
import warnings

import numpy as np

import capstan_ocp as co


def main(degrees: list[float], top: float = 0.1) -> None:
    warnings.simplefilter("ignore")
    co.solve(0.02, 5.0, 0.35)  # the builds
    for deg in degrees:
        times = []
        for f0 in np.geomspace(1e-4, top, 12):
            t = time.perf_counter()
            try:
                sol = co.solve(float(f0), 5.0, 0.35, phi=math.radians(deg))
                out = f"{sol.regime} fl/f0 = {sol.ratio:.6g}"
            except co.CapstanError as exc:
                out = type(exc).__name__
            times.append(time.perf_counter() - t)
            print(f"phi = {deg:g} deg, f0 = {f0:.3g}: {times[-1]:6.2f} s  {out}", flush=True)
        print(f"phi = {deg:g} deg: median {np.median(times):.2f} s, worst {max(times):.2f} s", flush=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    top = 0.1
    if args[:1] == ["--top"]:
        top, args = float(args[1]), args[2:]
    main([float(a) for a in args] or [200.0, 250.0, 300.0, 359.0], top)
