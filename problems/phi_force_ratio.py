"""fl/f0 against f0 at d = 5, mu = 0.35 for load lines at phi = 30 ... 180 degrees, with the classic
capstan exp(mu phi) of each angle and the transition force f0* marked."""
from __future__ import annotations

import numpy as np
from matplotlib import colormaps

from capstan_ocp.sweeps import sweep_many

from ._plot import loads, mark_transition, save, subplots

ANGLES = (30, 60, 90, 120, 150, 180)
MU, D = 0.35, 5.0


def main(out_dir="figures", quick: bool = False):
    f0s = loads(1e-4, 1e-1, 100, quick)
    angles = ANGLES[::2] if quick else ANGLES
    lines = sweep_many(f0s, [dict(d=D, mu=MU, phi=np.radians(a)) for a in angles], error=False)
    colors = colormaps['viridis'](np.linspace(0.05, 0.9, len(angles)))
    fig, ax = subplots(figsize=(7, 4.8))
    for a, res, c in zip(angles, lines, colors):
        ax.semilogx(f0s, res.ratio, color=c, label=f"phi = {a} deg")
        ax.axhline(np.exp(MU * np.radians(a)), color=c, ls=":", lw=1)
        if res.f0_star is not None:
            ratio_star = np.interp(np.log(res.f0_star), np.log(f0s), res.ratio)
            mark_transition(ax, res.f0_star, ratio_star, color=c)
    ax.set_xlabel("f0")
    ax.set_ylabel("fl / f0")
    ax.set_ylim(1.0, 3.2)
    ax.set_title(f"Force ratio for load lines at an angle phi (d = {D:g}, mu = {MU}, xi = 1/12, ell = 40)\n"
                 "dotted: classic capstan exp(mu phi); hollow stars: f0*", fontsize=9)
    ax.legend(fontsize=8, loc="upper right", ncol=2)
    return save(fig, out_dir, "phi_force_ratio.png")


if __name__ == "__main__":
    from problems import run

    run(main)
