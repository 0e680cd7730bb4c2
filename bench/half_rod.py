"""Benchmark: a symmetric frictionless route on its half rod against the whole rod, through solve_route.

For each scene, at loads from a fifth to 30 times the long-arm transition load (point and arc),
interleaved in one process, medians over repeats and then over the loads:

* cold: ``solve_route(f0, route)`` (the half rod, the default) and ``solve_route(..., half=False)``,
  each with its error estimate (the default), and ``co.solve(f0, d, 0.0, phi=phi)`` (the cylinder's
  own half rod, today's static path) beside them;
* warm: the same two from the answer at ``f0 / 1.1`` (``guess=``), as a sweep's step.

Every NLP is built before the timing (one untimed pass). The answers are compared too: the
largest relative difference of s_a, s_b, s_c between the half rod and the whole.

Run: ``python bench/half_rod.py [--repeats 3]``
"""
from __future__ import annotations

import argparse
import math
import statistics
import time
import warnings

import numpy as np

import capstan_ocp as co
from capstan_ocp.guess import transition_guess
from capstan_ocp.scene import Scene

XI = 1.0 / 12.0
SCENES = {"d=5, phi=180": (5.0, math.pi, 40.0, False), "d=5, phi=115": (5.0, 2.0, 40.0, False),
          "d=20, phi=200, extensible": (20.0, 3.5, 120.0, True)}
FACTORS = np.geomspace(0.2, 30.0, 7)


def _timed(fun):
    t0 = time.perf_counter()
    out = fun()
    return time.perf_counter() - t0, out


def _arclengths(sol):
    c = sol.contacts[0]
    return np.array([v for v in (c.s_a, c.s_b, c.s_c) if not math.isnan(v)])


def run(repeats: int) -> None:
    warnings.simplefilter("ignore")
    for name, (d, phi, ell, ext) in SCENES.items():
        route = co.Route.single(d, 0.0, phi)
        loads = FACTORS * transition_guess(Scene(1.0, d, 0.0, XI, ell, phi))
        ways = {
            "half, cold": lambda f: co.solve_route(f, route, ell=ell, extensible=ext),
            "whole, cold": lambda f: co.solve_route(f, route, ell=ell, extensible=ext, half=False),
            "co.solve (cylinder), cold": lambda f: co.solve(f, d, 0.0, phi=phi, ell=ell, extensible=ext),
        }
        kept = []
        for f in loads:  # loads that every way solves (the guesses' too): past pi some are refused
            try:
                for h in (True, False):
                    co.solve_route(f, route, ell=ell, extensible=ext, half=h)
                    co.solve_route(f / 1.1, route, ell=ell, extensible=ext, half=h)
                kept.append(f)
            except co.CapstanError as exc:
                print(f"  ({name}: f0 = {f:.4g} left out: {type(exc).__name__})")
        loads = np.array(kept)
        guesses = {h: {f: co.solve_route(f / 1.1, route, ell=ell, extensible=ext, half=h) for f in loads}
                   for h in (True, False)}
        ways["half, warm"] = lambda f: co.solve_route(f, route, ell=ell, extensible=ext, guess=guesses[True][f])
        ways["whole, warm"] = lambda f: co.solve_route(f, route, ell=ell, extensible=ext, half=False,
                                                       guess=guesses[False][f])
        for f in loads:  # build every NLP first
            for way in ways.values():
                way(f)
        times = {k: {f: [] for f in loads} for k in ways}
        diff = 0.0
        for _ in range(repeats):
            for f in loads:  # interleaved
                for k, way in ways.items():
                    t, sol = _timed(lambda: way(f))
                    times[k][f].append(t)
                    if k == "half, cold":
                        half = sol
                    elif k == "whole, cold":
                        diff = max(diff, float(np.max(np.abs(_arclengths(half) / _arclengths(sol) - 1))))
        kinds = [co.solve_route(f, route, ell=ell, extensible=ext).regime for f in loads]
        print(f"\n{name}: loads {loads[0]:.3g} .. {loads[-1]:.3g} ({kinds.count('point')} point, "
              f"{kinds.count('arc')} arc), {repeats} repeats; largest |s_half / s_whole - 1| = {diff:.1e}")
        med = {k: [statistics.median(v[f]) for f in loads] for k, v in times.items()}
        for k, per in med.items():
            print(f"  {k:28s} median {1e3 * statistics.median(per):7.1f} ms   worst {1e3 * max(per):7.1f} ms")
        for cold_or_warm in ("cold", "warm"):
            ratio = [h / w for h, w in zip(med[f"half, {cold_or_warm}"], med[f"whole, {cold_or_warm}"])]
            print(f"  half / whole, {cold_or_warm}: median {statistics.median(ratio):.2f}, "
                  f"range {min(ratio):.2f} .. {max(ratio):.2f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    run(parser.parse_args().repeats)
