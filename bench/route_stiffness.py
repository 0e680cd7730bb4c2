"""The route solver on stiff scenes with long spans: the two-pulley belt at f0 = 0.02 as xi falls.

For each mesh (the default, and 32 or 64 intervals an arm) and xi = 1e-3, 3e-4, 1e-4, a cold
``solve_route`` of the belt of problems/routes.py (spans 150 thicknesses long):
fl/f0 and its error estimate, or the failure. docs/routes.md ("Limits") quotes it.

Run: ``python bench/route_stiffness.py``
"""
import sys
import time
from pathlib import Path

import capstan_ocp as co

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # problems/ is the repository's, not installed
from problems.routes import BELT, BELT_ELL

for mesh in (co.Mesh(), co.Mesh(arm=32), co.Mesh(arm=64)):
    for xi in (1e-3, 3e-4, 1e-4):
        t = time.perf_counter()
        try:
            s = co.solve_route(0.02, BELT, xi=xi, ell=BELT_ELL, mesh=mesh)
            out = f"{s.kinds}, fl/f0 = {s.ratio:.10f}, error {s.error['ratio']:.1e}"
        except co.CapstanError as exc:
            out = f"{type(exc).__name__}: {str(exc)[:100]}"
        print(f"arm={mesh.arm:2d} xi={xi:g} ({time.perf_counter() - t:.1f} s): {out}")
