"""What an experimentalist's classic estimate ln(fl/f0)/pi reports when the true friction is mu = 0.35,
against the load, for d = 1, 2, 5, 10, with the transition force f0* marked."""
from __future__ import annotations

import numpy as np

from capstan_ocp.sweeps import sweep_many
from ._plot import COLORS, DIAMETERS, loads, mark_transition, save, subplots

MU = 0.35


def main(out_dir="figures", quick: bool = False):
    f0s = loads(1e-4, 0.3, 100, quick)
    lines = sweep_many(f0s, [dict(d=d, mu=MU) for d in DIAMETERS], error=False)
    fig, ax = subplots(figsize=(6.8, 4.6))
    for d, res in zip(DIAMETERS, lines):
        estimate = np.log(res.ratio) / np.pi
        ax.semilogx(f0s, estimate, color=COLORS[d], label=f"d = {d:g}")
        mark_transition(ax, res.f0_star, np.interp(np.log(res.f0_star), np.log(f0s), estimate), color=COLORS[d])
    ax.axhline(MU, color="k", ls=":", label=f"true mu = {MU}")
    ax.set_xlabel("f0")
    ax.set_ylabel("classic estimate ln(fl/f0) / pi")
    ax.set_ylim(0, 0.45)
    ax.set_title("The classic capstan estimate of mu is biased wherever bending matters\n"
                 "(xi = 1/12, ell = 40; hollow stars: f0*)", fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    return save(fig, out_dir, "friction_estimate.png")


if __name__ == "__main__":
    from problems import run

    run(main)
