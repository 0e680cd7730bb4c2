"""Example 4: a belt over two pulleys, with bending: each pulley's contact, fl/f0 along the load.

The route is read from ``examples/data/belt_route.toml`` (a drive pulley on the belt's right, an
idler on its left). At one load: the contact on each pulley and the tension it leaves, and what
fl/f0 is most sensitive to (each pulley's friction and diameter, the idler's place); then fl/f0
along f0 by continuation, with the load at which each pulley's point contact opens into an arc,
against the classic law exp(sum mu phi) that belt-drive tools use.

Run: ``python examples/route_belt_drive.py [OUT_DIR]`` (writes OUT_DIR/route.png, default: here).
"""
import sys
from pathlib import Path

import numpy as np

import capstan_ocp as co

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

scene = co.RouteScene.from_toml(Path(__file__).parent / "data" / "belt_route.toml")  # the route and its rod
sol = co.solve_route(0.02, scene)
print(sol.summary())
slopes = sol.sensitivities()["ratio"]  # d(fl/f0)/dp by the implicit function theorem, one solve
for p in ("mu0", "mu1", "d0", "d1", "cy1"):
    print(f"d(fl/f0)/d{p} = {slopes[p]:+.4g}")
sol.plot().figure.savefig(out / "route.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'route.png'}")

loads = np.geomspace(0.02, 1e-4, 30)  # (the largest tension stays below the 5% strain limit)
swept = co.sweep_route(loads, scene)  # a SweepResult: the table of every point, one row per load
for i, f_star in swept.transitions.items():
    print(f"pulley {i}: point contact below f0 = {f_star:.6g}, arc above")
ratios = swept.ratio
print(f"fl/f0 along f0 = 0.02 .. 1e-4: {ratios[0]:.4f} .. {ratios[-1]:.4f} (least {min(ratios):.4f}); "
      f"classic exp(sum mu phi) = {sol.classic:.4f}")
swept.to_csv(out / "route_sweep.csv")
print(f"wrote {out / 'route_sweep.csv'} ({len(swept)} rows, columns {', '.join(swept.columns[:6])}, ...)")
