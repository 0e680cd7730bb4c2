"""Example 1: solve one scene, read the answer, and draw it.

A rod of thickness H (xi = 1/12, a rectangle), 40 H long, over a cylinder of diameter 5 H with
friction mu = 0.35, loaded by f0 = 0.02 EA at one end: the driving force fl, the contact arc and
its concentrated lift-off force, the error estimate, and a picture of the rod to scale.

Run: ``python examples/solve_and_draw.py [OUT_DIR]`` (writes OUT_DIR/rod.png, default: here).
"""
import sys
from pathlib import Path

import capstan_ocp as co

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

sol = co.solve(0.02, 5.0, 0.35)  # f0 / EA, d / H, mu
print(sol.summary())
print(f"\nfl/f0 = {sol.ratio:.10f} against the classic capstan exp(mu pi) = {sol.scene.classic:.6f}")
print(f"contact from s = {sol.s_b:.4f} to {sol.s_c:.4f} (wrap {sol.wrap:.4f} rad); "
      f"estimated error in fl/f0: {sol.error['ratio']:.1e}")

ax_rod, ax_p2 = sol.plot(p2=True)  # the rod over the cylinder, and p2 along the rod
ax_rod.figure.savefig(out / "rod.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'rod.png'}")

# The same scene at a tenth of the load: a single contact point.
small = co.solve(0.002, 5.0, 0.35)
print(f"\nf0 = 0.002: {small.regime} contact at s_a = {small.s_a:.4f}, fl/f0 = {small.ratio:.6f}")
