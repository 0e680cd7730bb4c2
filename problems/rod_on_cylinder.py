"""The rod drawn on the cylinder: shape, contact, and forces, for a few loads (d = 5, mu = 0.35)."""
from __future__ import annotations

import numpy as np

import capstan_ocp as co
from ._plot import save, subplots

LOADS = (5e-4, 2e-3, 2e-2, 0.2)


def main(out_dir="figures", quick: bool = False):
    loads = LOADS[1:3] if quick else LOADS
    fig, axes = subplots(1, len(loads), figsize=(3.4 * len(loads), 6.6))
    for ax, f0 in zip(np.atleast_1d(axes), loads):
        sol = co.solve(f0, 5.0, 0.35)
        sol.plot(ax=ax, legend=False)  # capstan_ocp.plotting.plot_solution; the key is the suptitle
        geo = f"s_a = {sol.s_a:.2f}" if sol.regime == "point" else f"wrap = {np.degrees(sol.wrap):.1f} deg"
        ax.set_title(f"f0 = {f0:g}: {sol.regime} contact\nfl/f0 = {sol.ratio:.4f}, {geo}", fontsize=9)
    fig.suptitle("Rod (thickness 1) on a cylinder, d = 5, mu = 0.35, xi = 1/12, ell = 40\n"
                 "black arrows: end loads f0 (left), fl (right) on their load lines; red: contact and "
                 "concentrated forces", fontsize=10)
    return save(fig, out_dir, "rod_on_cylinder.png")


if __name__ == "__main__":
    from problems import run

    run(main)
