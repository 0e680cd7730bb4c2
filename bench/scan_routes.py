"""Robustness scan of routes: two pulleys over a grid of idler positions, sides, frictions and loads.

Each scene is a drive pulley (d = 5, mu = 0.35, at the origin, on the rod's right; f0 pulls
straight down) and an idler of diameter ``d1`` at ``(X, Y)`` on the rod's left or right, with fl
pulling straight up (left) or down (right). Every scene is solved cold with
``capstan_ocp.solve_route``. The outcome is one of three:

- an admissible solution, checked against the product of the single-pulley ratios (the idler's
  incoming tension and the wraps of the solution's own force lines). That check is exact when
  the span and arms are many elastica lengths long, and it is reported as the worst relative
  difference where the span is at least 30 of them;
- NoEquilibriumError, which names the margins that fail;
- ConvergenceError.

The admissible solutions among every 7th scene of the grid, at loads of 2e-3 and more
(:data:`CHECK_FROM`), are checked with the contact-agnostic ``whole_route`` on 1200 intervals:
the same contact sets (no contact where solve_route has none, and otherwise each set's ends within
3 intervals of the point or the arc), and fl/f0 within its first-order error (:data:`RATIO_TOL`).

Run: ``python bench/scan_routes.py [--verbose] [--check-every 7]``.
"""
from __future__ import annotations

import collections
import itertools
import math
import time
import warnings

import numpy as np

import capstan_ocp as co
from capstan_ocp.whole_rod import whole_route

POSITIONS = ((40.0, 5.0), (60.0, -10.0), (30.0, 20.0), (80.0, 0.0))
SIDES = ("left", "right")
IDLERS = ((8.0, 0.2), (3.0, 0.0), (12.0, 0.5))  # d1, mu1
LOADS = np.geomspace(1e-4, 0.3, 6)
ELL = 240.0

#: whole_route is run from loads of 2e-3 up. Below, the stiff rod is far from the string shape
#: that its homotopy starts from: at f0 = 1e-4 over the idler at (30, 20) it had not converged
#: in 900 s.
CHECK_FROM = 2e-3

#: whole_route is first order: tests/test_whole_rod.py measures 1.1e-3 in fl/f0 at h = 0.1, and
#: the error halves with h. Here h = ELL / 1200 = 0.2.
RATIO_TOL = 4e-3


def consistent(sol, rod, h: float) -> bool:
    """Each pulley's contact set as whole_route finds it: untouched where solve_route's is, and
    otherwise starting and ending within 3 intervals of solve_route's point or arc. (Its names
    "point" and "arc" split at a contact one thickness long, so an arc of about that length may
    bear either name.)"""
    for c, got in zip(sol.contacts, rod.spans):
        if (c.kind == "none") != (got is None):
            return False
        if got is not None:
            a, b = (c.s_a, c.s_a) if c.kind == "point" else (c.s_b, c.s_c)
            if abs(got[0] - a) > 3 * h or abs(got[1] - b) > 3 * h:
                return False
    return True


def route_of(position, side, d1, mu1) -> co.Route:
    pullL = (0.0, 1.0) if side == "left" else (0.0, -1.0)
    return co.Route([co.Pulley((0.0, 0.0), 5.0, 0.35, "right"), co.Pulley(position, d1, mu1, side)],
                    (0.0, -1.0), pullL)


def product_check(sol) -> float | None:
    """|fl/f0 / (product of single-pulley ratios) - 1|, or None when the span is short in elastica lengths."""
    v, route = sol.values, sol.route
    th0 = math.atan2(-route.pull0[1], -route.pull0[0])
    th1 = math.atan2(float(v["arm1.ny"][0]), float(v["arm1.nx"][0]))
    thL = math.atan2(route.pullL[1], route.pullL[0])
    q0, q1 = route.pulleys
    phi0 = (-(th1 - th0)) % (2 * math.pi)
    phi1 = ((thL - th1) if q1.sigma < 0 else (th1 - thL)) % (2 * math.pi)
    span = float(v["arm1.L"][0])
    if span < 30 * math.sqrt(sol.xi / min(sol.f0, sol.contacts[0].tension_out)):
        return None
    a = co.solve(sol.f0, q0.d, q0.mu, phi=phi0, ell=2 * span)
    b = co.solve(sol.contacts[0].tension_out, q1.d, q1.mu, phi=phi1, ell=2 * span)
    return abs(sol.ratio / (a.ratio * b.ratio) - 1)


def main(verbose: bool = False, check_every: int = 7):
    warnings.simplefilter("ignore", (co.StrainWarning, co.MultipleEquilibriaWarning))
    count, why, kinds = collections.Counter(), collections.Counter(), collections.Counter()
    worst, checked, agreed, times, unconverged, differ = 0.0, 0, 0, [], [], []
    t0 = time.perf_counter()
    for k, (pos, side, (d1, mu1), f0) in enumerate(itertools.product(POSITIONS, SIDES, IDLERS, LOADS)):
        route = route_of(pos, side, d1, mu1)
        t = time.perf_counter()
        try:
            sol = co.solve_route(float(f0), route, ell=ELL)
        except co.NoEquilibriumError as exc:
            count["refused"] += 1
            why.update(m for m in ("self_contact", "clearance", "lambda", "curvature", "wrap", "length")
                       if m in str(exc))
            continue
        except co.ConvergenceError:
            count["ConvergenceError"] += 1
            continue
        finally:
            times.append(time.perf_counter() - t)
            if verbose:
                print(f"{k:3d} {pos} {side:5s} d1={d1:g} f0={f0:.3g}: {1e3 * times[-1]:.0f} ms", flush=True)
        count["admissible"] += 1
        kinds[sol.kinds] += 1
        try:
            diff = product_check(sol)
        except co.CapstanError:
            diff = None
        if diff is not None:
            worst = max(worst, diff)
        if check_every and k % check_every == 0 and f0 >= CHECK_FROM:
            checked += 1
            try:
                rod = whole_route(float(f0), route, ell=ELL, n=1200)
            except co.CapstanError as exc:  # unconverged, or a rod that crosses itself (refused)
                unconverged.append(f"{pos} {side} d1={d1} f0={f0:.3g}: {exc}")
                continue
            same = consistent(sol, rod, ELL / 1200) and abs(rod.ratio / sol.ratio - 1) < RATIO_TOL
            agreed += same
            if not same:
                differ.append(f"{pos} {side} d1={d1} f0={f0:.3g}: solve_route {sol.kinds} {sol.ratio:.6g}, "
                              f"whole_route {rod.kinds} {rod.ratio:.6g}")
    total = sum(count.values())
    print(f"{total} scenes in {time.perf_counter() - t0:.0f} s (solve_route: median {1e3 * np.median(times):.1f} ms, "
          f"max {1e3 * max(times):.0f} ms)")
    print("outcomes:", dict(count))
    print("refusals name:", dict(why))
    print("contact kinds:", {"/".join(k): n for k, n in kinds.items()})
    print(f"product of single-pulley ratios (spans >= 30 elastica lengths): worst relative difference {worst:.1e}")
    print(f"whole_route on the admissible scenes among every {check_every}th from f0 = {CHECK_FROM:g}: {agreed} of "
          f"{checked} with the same contact sets and fl/f0 within {RATIO_TOL:g}; {len(unconverged)} did not converge")
    for line in unconverged + differ:
        print("  ", line)


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--verbose", action="store_true", help="a line per scene")
    ap.add_argument("--check-every", type=int, default=7, help="whole_route on every N-th scene (0: none)")
    args = ap.parse_args()
    main(args.verbose, args.check_every)
