"""The numbers README quotes on when extensibility matters (d = 5, mu = 0.35, and the belts of Section 7).

Run: ``python bench/extensible_numbers.py``
"""
from __future__ import annotations

import numpy as np

import capstan_ocp as co
from capstan_ocp.units import BELTS, solve_si


def main():
    f0s = np.geomspace(1e-3, 0.3, 80)
    lines = {e: co.sweep(f0s, 5.0, 0.35, extensible=e, error=False) for e in (False, True)}
    fs, fs_e = co.transition_force(5.0, 0.35), co.transition_force(5.0, 0.35, extensible=True)
    rel = np.abs(lines[True].ratio / lines[False].ratio - 1)
    print(f"f0*: inextensible {fs:.7g}, extensible {fs_e:.7g} (relative {abs(fs_e / fs - 1):.1e})")
    print(f"largest |fl/f0 difference|: below f0* {rel[f0s < fs].max():.1e}, above {rel[f0s > fs].max():.1e}, "
          f"above 2 f0* {rel[f0s > 2 * fs].max():.1e}")
    print(f"extensible s_b is smallest at f0 = {f0s[np.nanargmin(lines[True].column('s_b'))]:.3g}")
    print("| f0 | s_b inextensible | s_b extensible | shift | s_c shift | fl/f0 relative difference | elongation of the rod |")
    print("|---|---|---|---|---|---|---|")
    for f in (0.01, 0.02, 0.04, 0.1, 0.3):
        e, i = co.solve(f, 5.0, 0.35, extensible=True), co.solve(f, 5.0, 0.35)
        print(f"| {f:g} | {i.s_b:.3f} | {e.s_b:.3f} | {e.s_b - i.s_b:+.3f} | {e.s_c - i.s_c:+.3f} | "
              f"{abs(e.ratio / i.ratio - 1):.1e} | {sum(e.deformed.values()) - e.scene.ell:.3f} |")
    print("| belt at F0 = 9.81 N | largest strain | FL (N) | FL relative difference | S_b shift (mm) | S_c shift (mm) | elongation (mm) |")
    print("|---|---|---|---|---|---|---|")
    for name in ("steel", "polyurethane"):
        a, b = solve_si(BELTS[name], 9.81, extensible=True), solve_si(BELTS[name], 9.81)
        print(f"| {name} | {a.strain:.2g} | {a.FL:.4f} | {abs(a.FL / b.FL - 1):.0e} | {a.S_b - b.S_b:+.3f} | "
              f"{a.S_c - b.S_c:+.3f} | {a.elongation:.3g} |")


if __name__ == "__main__":
    main()
