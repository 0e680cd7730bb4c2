"""String-limit scan: cold solves toward f0/xi -> infinity, against the thick rod's capstan law.

d = 1, 5, 50, 1000; mu = 0.1, 0.35, 1; phi = 30, 90, 180 degrees; f0/xi = 1, 10, 1e2, 1e4, 1e6
(f0 = 0.01, xi = f0 / (f0/xi), ell = pi (1 + d) + 40). Counts the outcomes (admissible,
NoEquilibriumError with the conditions it names, ConvergenceError) and, where
``capstan_ocp.string_limit`` exists in the library, the largest |fl/f0 / limit - 1| at each f0/xi.

Run: ``python bench/scan_string_limit.py [--diameters 1 5 ...] [--quotients 10 1e4 ...]``
"""
from __future__ import annotations

import argparse
import collections
import math
import time
import warnings

import capstan_ocp as co

from _scans import violated

DIAMETERS = (1.0, 5.0, 50.0, 1000.0)
FRICTION = (0.1, 0.35, 1.0)
DEGREES = (30, 90, 180)
QUOTIENTS = (1.0, 10.0, 1e2, 1e4, 1e6)


def main(diameters=DIAMETERS, quotients=QUOTIENTS):
    # The scans reach strains of 100% on purpose (earlier versions, run for comparison, had no such warning).
    warnings.simplefilter("ignore", getattr(co, "StrainWarning", UserWarning))
    count, why, gaps = collections.Counter(), collections.Counter(), collections.defaultdict(float)
    limit = getattr(co, "string_limit", None)
    t0 = time.perf_counter()
    for d in diameters:
        for mu in FRICTION:
            for deg in DEGREES:
                phi = math.radians(deg)
                for q in quotients:
                    try:
                        sol = co.solve(0.01, d, mu, xi=0.01 / q, ell=math.pi * (1 + d) + 40.0, phi=phi)
                    except co.NoEquilibriumError as exc:
                        count["no admissible equilibrium"] += 1
                        why.update(violated(str(exc)))
                        continue
                    except co.ConvergenceError:
                        count["convergence error"] += 1
                        continue
                    count[f"admissible {sol.regime}"] += 1
                    if limit is not None:
                        gaps[q] = max(gaps[q], abs(sol.ratio / limit(d, mu, phi).ratio - 1))
    n = len(diameters) * len(FRICTION) * len(DEGREES) * len(quotients)
    print(f"{n} cold solves in {time.perf_counter() - t0:.0f} s")
    for k, v in sorted(count.items()):
        print(f"  {k}: {v}")
    print("  refusals name: " + (", ".join(f"{k} {v}" for k, v in why.most_common()) or "-"))
    for q, g in gaps.items():
        print(f"  f0/xi = {q:g}: largest |fl/f0 / string_limit - 1| = {g:.1e}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--diameters", type=float, nargs="+", default=DIAMETERS)
    ap.add_argument("--quotients", type=float, nargs="+", default=QUOTIENTS, help="values of f0/xi")
    args = ap.parse_args()
    main(args.diameters, args.quotients)
