"""The edges of the model that README describes, at d = 5, mu = 0.35, ell = 40.

* The pole of the sliding point branch: fl/f0 and d ln(fl/f0)/d ln f0 along the branch from f0*
  down toward 5.25e-5, and the refusal of a load far below it.
* Loads of order one: lambda_c2 and kappa(c+) on the arc at f0 = 1.2 (admissible: the arm turns
  outward past lift-off).

Run: ``python bench/model_edges.py``
"""
from __future__ import annotations

import numpy as np

import capstan_ocp as co


def main():
    print("The point branch approaching its pole (a sweep from f0* down):")
    res = co.sweep(np.geomspace(3e-3, 5.3e-5, 60), 5.0, 0.35, error=False)
    for i in (0, 24, 42, 54, 57, 59):
        s = res[i]
        rate = s.sensitivities()["ratio"]["f0"] * s.f0 / s.ratio
        print(f"  f0 = {s.f0:.3g}: fl/f0 = {s.ratio:.4g}, d ln(fl/f0)/d ln f0 = {rate:.3g}, "
              f"lambda_a2/f0 = {s.lambdas['a'] / s.f0:.3g}")
    try:
        co.solve(3.16228e-6, 5.0, 0.35)
    except co.NoEquilibriumError as exc:
        print(f"  f0 = 3.16e-6: NoEquilibriumError: {str(exc)[:260]}")
    arc = co.solve(1.2, 5.0, 0.35)
    R, xi, mu = arc.scene.R, arc.scene.xi, arc.scene.mu
    print(f"The arc at f0 = 1.2: lambda_c2 = {arc.lambdas['c'] / arc.f0:.3g} f0 (> 0), above 2 xi/(mu R) = "
          f"{2 * xi / (mu * R):.3g}; R kappa(c+) = {arc.margins['curvature_c'] - 1:.3g} > 0: the arm turns "
          f"outward; admissible: {arc.admissible}, fl/f0 = {arc.ratio:.6g}")


if __name__ == "__main__":
    main()
