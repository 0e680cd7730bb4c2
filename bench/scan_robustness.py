"""Robustness scan: cold solves over d, mu and f0, each checked against the reference.

Every (d, mu, f0) of the grid is solved cold with ``capstan_ocp.solve``. The outcome is an
admissible solution, NoEquilibriumError (a solution of the equations exists but violates a
sign condition: the model has no equilibrium there), or ConvergenceError. Each admissible
solution is compared with the quadrature reference where the reference converges.

Run: ``python bench/scan_robustness.py``
"""
from __future__ import annotations

import collections
import time
import warnings

import numpy as np

import capstan_ocp as co
from capstan_ocp.reference import reference

from _scans import reference_admissible, violated

DIAMETERS = (0.5, 1.0, 2.0, 5.0, 10.0, 50.0, 250.0)
FRICTION = (0.0, 0.01, 0.1, 0.35, 0.6, 1.0)
LOADS = np.geomspace(1e-6, 1.0, 13)


def main():
    # The scans reach strains of 100% on purpose (earlier versions, run for comparison, had no such warning).
    warnings.simplefilter("ignore", getattr(co, "StrainWarning", UserWarning))
    count, why = collections.Counter(), collections.Counter()
    failures, mismatches, slow = [], [], []
    worst = 0.0
    t0 = time.perf_counter()
    for d in DIAMETERS:
        ell = 40.0 if d <= 10 else (200.0 if d == 50 else 3480.0)
        for mu in FRICTION:
            for f0 in LOADS:
                t = time.perf_counter()
                try:
                    sol = co.solve(f0, d, mu, ell=ell, error=False)
                except co.NoEquilibriumError as exc:
                    count["no admissible equilibrium"] += 1
                    why.update(violated(str(exc)))
                    continue
                except co.ConvergenceError as exc:
                    count["convergence error"] += 1
                    failures.append(f"d={d:g} mu={mu:g} f0={f0:.2g}: {str(exc)[:100]}")
                    continue
                dt = time.perf_counter() - t
                count["admissible"] += 1
                if dt > 0.1:
                    slow.append(f"d={d:g} mu={mu:g} f0={f0:.2g}: {dt:.2f} s")
                try:
                    ref = reference(f0, d, mu, sol.regime, ell=ell)
                except RuntimeError:
                    count["admissible, reference did not converge"] += 1
                    continue
                if not reference_admissible(ref, d):
                    count["admissible, reference on an inadmissible root (lambda2 < 0 or R kappa(c+) < -1)"] += 1
                    continue
                err = abs(sol.ratio / ref.ratio - 1)
                worst = max(worst, err)
                if err > 1e-8:
                    mismatches.append(f"d={d:g} mu={mu:g} f0={f0:.2g}: {sol.regime} ratio error {err:.1e}")
    total = sum(v for k, v in count.items() if not k.startswith("admissible,"))
    print(f"{total} cold solves (d {DIAMETERS[0]:g}..{DIAMETERS[-1]:g}, mu {FRICTION[0]:g}..{FRICTION[-1]:g}, "
          f"f0 1e-6..1) in {time.perf_counter() - t0:.1f} s")
    for k, v in count.items():
        print(f"  {k}: {v}")
    print("  no admissible equilibrium, violated (a refusal may name several): "
          + ", ".join(f"{k} {v}" for k, v in why.most_common()))
    print(f"  worst error in fl/f0 against the reference: {worst:.1e}; above 1e-8: {len(mismatches)}")
    for m in mismatches:
        print("   ", m)
    print(f"  admissible solves over 0.1 s: {len(slow)}")
    for s in slow:
        print("   ", s)
    print("  convergence errors:")
    for f in failures:
        print("   ", f)


if __name__ == "__main__":
    main()
