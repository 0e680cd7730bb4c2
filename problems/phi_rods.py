"""The rod on the cylinder for load lines at three angles (d = 5, mu = 0.35, f0 = 0.05)."""
from __future__ import annotations

import numpy as np

import capstan_ocp as co
from ._plot import save, subplots

ANGLES = (60, 120, 200)
F0 = 0.05


def main(out_dir="figures", quick: bool = False):
    fig, axes = subplots(1, len(ANGLES), figsize=(3.6 * len(ANGLES), 5.6))
    for ax, a in zip(axes, ANGLES):
        sol = co.solve(F0, 5.0, 0.35, phi=np.radians(a), error=False)
        sol.plot(ax=ax, legend=False)  # capstan_ocp.plotting.plot_solution; the key is the suptitle
        ax.set_title(f"phi = {a} deg: {sol.regime} contact\nfl/f0 = {sol.ratio:.3f} "
                     f"(exp(mu phi) = {sol.scene.classic:.3f}), wrap = {np.degrees(sol.wrap):.1f} deg", fontsize=9)
    fig.suptitle(f"Rod on a cylinder with the load lines at an angle phi, d = 5, mu = 0.35, f0 = {F0}\n"
                 "black arrows: end loads f0 (left), fl (right) along their lines; red: contact and "
                 "concentrated forces", fontsize=10, y=1.06)
    return save(fig, out_dir, "phi_rods.png")


if __name__ == "__main__":
    from problems import run

    run(main)
