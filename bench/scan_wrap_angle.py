"""Robustness scan over the wrap angle phi: cold solves at every (phi, scene, mu, f0), against the reference.

phi from 10 to 300 degrees; d = 1 and d = 5 (ell = 40) and the spring-steel belt (d = 250,
ell = 3480); mu = 0, 0.35, 1; loads f0 from 1e-6 to 1. Each point is solved cold with
``capstan_ocp.solve``; the outcome is an admissible point or arc contact, NoEquilibriumError
(with the sign condition it violates: crossing arms, the fold of the point branch, kappa(c+) > 0
at large loads, ...) or ConvergenceError. Each admissible solution is compared with the
quadrature reference where the reference converges.

Run: ``python bench/scan_wrap_angle.py [--out bench/scan_wrap_angle.md] [--degrees 90 180 ...]``
"""
from __future__ import annotations

import argparse
import collections
import math
import time
import warnings
from pathlib import Path

import numpy as np

import capstan_ocp as co
from capstan_ocp.reference import reference

from _scans import reference_admissible, violated

DEGREES = (10, 20, 45, 90, 135, 180, 200, 225, 250, 275, 300)
SCENES = {"d=1": dict(d=1.0, ell=40.0), "d=5": dict(d=5.0, ell=40.0), "steel belt": dict(d=250.0, ell=3480.0)}
FRICTION = (0.0, 0.35, 1.0)
LOADS = np.geomspace(1e-6, 1.0, 13)


def main(out: str | None = None, degrees=DEGREES):
    # The scans reach strains of 100% on purpose (earlier versions, run for comparison, had no such warning).
    warnings.simplefilter("ignore", getattr(co, "StrainWarning", UserWarning))
    rows, failures, mismatches = [], [], []
    t_all = time.perf_counter()
    for deg in degrees:
        phi = math.radians(deg)
        count = collections.Counter()
        why = collections.Counter()
        worst, compared, slow, t0 = 0.0, 0, 0, time.perf_counter()
        stars = {}
        for name, sc in SCENES.items():
            for mu in FRICTION:
                try:
                    stars[(name, mu)] = co.transition_force(sc["d"], mu, ell=sc["ell"], phi=phi)
                except co.CapstanError:
                    stars[(name, mu)] = None
                for f0 in LOADS:
                    t = time.perf_counter()
                    try:
                        sol = co.solve(f0, sc["d"], mu, ell=sc["ell"], phi=phi, error=False)
                    except co.NoEquilibriumError as exc:
                        count["no equilibrium"] += 1
                        why.update(violated(str(exc)))
                        continue
                    except co.ConvergenceError as exc:
                        count["convergence error"] += 1
                        failures.append(f"phi={deg} {name} mu={mu:g} f0={f0:.2g}: {str(exc)[:150]}")
                        continue
                    slow += time.perf_counter() - t > 0.1
                    count[sol.regime] += 1
                    try:
                        ref = reference(f0, sc["d"], mu, sol.regime, ell=sc["ell"], phi=phi)
                    except RuntimeError:
                        continue
                    if not reference_admissible(ref, sc["d"]):
                        continue  # the reference's continuation ended on a root that no margin admits
                    compared += 1
                    err = abs(sol.ratio / ref.ratio - 1)
                    worst = max(worst, err)
                    if err > 1e-8:
                        mismatches.append(f"phi={deg} {name} mu={mu:g} f0={f0:.2g}: {sol.regime} ratio error {err:.1e}")
        d5 = stars[("d=5", 0.35)]
        rows.append(dict(deg=deg, point=count["point"], arc=count["arc"], none=count["no equilibrium"],
                         conv=count["convergence error"], why=", ".join(f"{k} {v}" for k, v in why.most_common()),
                         compared=compared, worst=worst, slow=slow, star=d5, time=time.perf_counter() - t0))
        r = rows[-1]
        print(f"phi {deg:3d}: point {r['point']:3d}  arc {r['arc']:3d}  no equilibrium {r['none']:3d} ({r['why']})  "
              f"convergence {r['conv']}  vs reference: {compared} compared, worst {worst:.1e}  "
              f"f0*(d=5, mu=0.35) {d5 if d5 is None else f'{d5:.4g}'}  ({r['time']:.1f} s)", flush=True)
    n = len(SCENES) * len(FRICTION) * len(LOADS)
    lines = [f"`python bench/scan_wrap_angle.py`: {n} cold solves per angle (d = 1, 5, the steel belt; "
             f"mu = 0, 0.35, 1; 13 loads from 1e-6 to 1), {time.perf_counter() - t_all:.0f} s in all.", "",
             "| phi (deg) | point | arc | no equilibrium (violated: count) | ConvergenceError "
             "| compared with the reference: worst error in fl/f0 | f0* (d = 5, mu = 0.35) |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        star = "refused" if r["star"] is None else f"{r['star']:.4g}"
        lines.append(f"| {r['deg']} | {r['point']} | {r['arc']} | {r['none']} ({r['why'] or '-'}) | {r['conv']} "
                     f"| {r['compared']}: {r['worst']:.1e} | {star} |")
    text = "\n".join(lines) + "\n"
    print(text)
    print(f"errors in fl/f0 above 1e-8: {len(mismatches)}")
    for m in mismatches:
        print("   ", m)
    print(f"convergence errors: {len(failures)}")
    for f in failures:
        print("   ", f)
    if out:
        Path(out).write_text(text)
    return rows


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(Path(__file__).with_name("scan_wrap_angle.md")))
    ap.add_argument("--degrees", type=float, nargs="+", default=DEGREES, help="the angles to scan")
    args = ap.parse_args()
    main(args.out, [int(a) if float(a).is_integer() else a for a in args.degrees])
