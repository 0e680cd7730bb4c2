"""The transition force f0* against the wrap angle phi of the load lines for d = 1, 2, 5, 10, static
and sliding (mu = 0.35), with the long-arm static limit xi / (4 R^2 sin^2(phi/4))."""
from __future__ import annotations

import numpy as np

from capstan_ocp.sweeps import transition_sweep
from ._plot import COLORS, DIAMETERS, save, subplots

MU, XI = 0.35, 1 / 12


def main(out_dir="figures", quick: bool = False):
    degrees = np.linspace(10, 200, 12 if quick else 96)
    phis = np.radians(degrees)
    fig, ax = subplots(figsize=(7, 4.8))
    for d in DIAMETERS:
        R = (1 + d) / 2
        for mu, ls, what in ((0.0, "-", "static"), (MU, "--", f"sliding, mu = {MU}")):
            ax.semilogy(degrees, transition_sweep(phis, d, mu, vary="phi"), ls, color=COLORS[d],
                        label=f"d = {d:g}, {what}")
        ax.semilogy(degrees, XI / (4 * R * R * np.sin(phis / 4) ** 2), ":", color=COLORS[d], lw=1)
    ax.set_xlabel("phi (deg): angle between the load lines (180: both straight down)")
    ax.set_ylabel("f0*")
    ax.set_title("Transition force against the wrap angle, xi = 1/12, ell = 40\n"
                 "dotted: long-arm static limit xi / (4 R^2 sin^2(phi/4)); gaps: arms would cross",
                 fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    return save(fig, out_dir, "phi_transition.png")


if __name__ == "__main__":
    from problems import run

    run(main)
