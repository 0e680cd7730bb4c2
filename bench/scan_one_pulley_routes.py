"""The route driver on the single cylinder's hard scenes: each solved by co.solve and as a one-pulley route.

The scenes are those of the single cylinder's tests of stiff and extreme scenes
(tests/test_stiff_scenes.py), of the string limit (tests/test_string_limit.py: d from 1 to 1000,
mu from 0.1 to 1, f0/xi from 1e2 to 1e6) and of the grid of wrap angles against the reference
(tests/test_wrap_angle.py: 20 to 200 degrees, f0*/2 and 3 f0*/2). For each, ``co.solve`` and
``co.solve_route(f0, co.Route.single(d, mu, phi), xi, ell)`` are solved cold, and their contact
kinds and fl/f0 compared (to 1e-9). Times are of one cold solve each, after one solve of every
scene has built the NLPs; medians over ``--repeats`` runs.

This is the measure of what the route driver still lacks before ``co.solve`` can run through it
(docs/routes.md, "Limits").

Run: ``python bench/scan_one_pulley_routes.py [--repeats 3]``.
"""
from __future__ import annotations

import argparse
import math
import statistics
import time
import warnings

import capstan_ocp as co

DEG = math.pi / 180


def scenes() -> list:
    """``(name, f0, d, mu, xi, ell, phi)`` of every scene."""
    out = [(name, f0, d, mu, xi, ell, math.pi) for name, (f0, d, mu, xi, ell) in {
        "mu = 1e-4 arc": (2e-2, 5.0, 1e-4, 1 / 12, 40.0), "mu = 1e-4 point": (2e-3, 5.0, 1e-4, 1 / 12, 40.0),
        "mu = 1, d = 1 arc": (0.1, 1.0, 1.0, 1 / 12, 40.0), "mu = 1, d = 1 point": (0.01, 1.0, 1.0, 1 / 12, 40.0),
        "thin belt arc": (1e-5, 250.0, 0.15, 1 / 12, 3480.0), "thin belt point": (1e-6, 250.0, 0.15, 1 / 12, 3480.0),
        "xi = 1/16 arc": (2e-2, 5.0, 0.35, 1 / 16, 40.0), "xi = 1/16 point": (2e-3, 5.0, 0.35, 1 / 16, 40.0),
        "f0 = 1e-4": (1e-4, 5.0, 0.35, 1 / 12, 40.0), "f0 = 1e-3": (1e-3, 5.0, 0.35, 1 / 12, 40.0),
        "f0 = 1e-1": (1e-1, 5.0, 0.35, 1 / 12, 40.0), "f0 = 0.5": (0.5, 5.0, 0.35, 1 / 12, 40.0)}.items()]
    for d in (1.0, 10.0, 1000.0):
        for mu in (0.1, 1.0):
            for phi in (30 * DEG, 180 * DEG):
                for q in (1e2, 1e4, 1e6):
                    out.append((f"string d={d:g} mu={mu:g} phi={phi / DEG:.0f} f0/xi={q:g}", 0.01, d, mu, 0.01 / q,
                                math.pi * (1 + d) + 40.0, phi))
    for deg in (20, 60, 120, 180, 200):
        for mu in (0.35, 1.0):
            f_star = co.transition_force(5.0, mu, phi=deg * DEG)
            for k in (0.5, 1.5):
                out.append((f"phi={deg} mu={mu:g} {k:g} f0*", k * f_star, 5.0, mu, 1 / 12, 40.0, deg * DEG))
    return out


def _timed(fun):
    t0 = time.perf_counter()
    try:
        return fun(), time.perf_counter() - t0
    except co.CapstanError as exc:
        return exc, time.perf_counter() - t0


def main(repeats: int) -> None:
    warnings.simplefilter("ignore")
    rows, bad = [], 0
    for name, f0, d, mu, xi, ell, phi in scenes():
        times = {"solve": [], "route": []}
        for _ in range(repeats + 1):  # the first builds the NLPs
            sol, t1 = _timed(lambda: co.solve(f0, d, mu, xi=xi, ell=ell, phi=phi))
            route, t2 = _timed(lambda: co.solve_route(f0, co.Route.single(d, mu, phi), xi, ell))
            times["solve"].append(t1)
            times["route"].append(t2)
        ok = (not isinstance(sol, Exception) and not isinstance(route, Exception)
              and route.kinds == (sol.regime,) and abs(route.ratio / sol.ratio - 1) < 1e-9)
        bad += not ok
        t_solve, t_route = (statistics.median(times[k][1:]) for k in ("solve", "route"))
        rows.append((t_solve, t_route))
        what = (f"{route.kinds[0]} {route.ratio:.10g}" if not isinstance(route, Exception)
                else f"{type(route).__name__}: {str(route)[:90]}")
        print(f"{'same' if ok else 'DIFFERENT':9s} {name:38s} co.solve {1e3 * t_solve:7.1f} ms   "
              f"route {1e3 * t_route:7.1f} ms   {what}", flush=True)
    ratios = sorted(r / s for s, r in rows)
    print(f"\n{len(rows) - bad} of {len(rows)} scenes the same; route / co.solve time: median "
          f"{statistics.median(ratios):.2f}, worst {ratios[-1]:.1f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    main(parser.parse_args().repeats)
