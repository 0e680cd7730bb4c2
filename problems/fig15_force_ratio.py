"""Fig. 15: the force ratio fl/f0 against f0 for d = 1, 2, 5, 10 at mu = 0.35 +- 0.02,
with the classic capstan exp(mu pi) and the transition force f0*."""
from __future__ import annotations

import numpy as np

from capstan_ocp.sweeps import sweep_many
from ._plot import COLORS, DIAMETERS, loads, mark_transition, save, subplots

MU, DMU = 0.35, 0.02


def main(out_dir="figures", quick: bool = False):
    f0s = loads(1e-4, 1e-1, 100, quick)
    mus = (MU - DMU, MU, MU + DMU)
    lines = sweep_many(f0s, [dict(d=d, mu=m) for d in DIAMETERS for m in mus])
    fig, axes = subplots(2, 2, figsize=(10, 7), sharex=True)
    for k, (ax, d) in enumerate(zip(axes.ravel(), DIAMETERS)):
        lo, mid, hi = lines[3 * k: 3 * k + 3]
        ax.fill_between(f0s, lo.ratio, hi.ratio, color=COLORS[d], alpha=0.25, lw=0,
                        label=f"mu = {MU} +- {DMU}")
        ax.semilogx(f0s, mid.ratio, color=COLORS[d], ls="--", label="elastica")
        ax.axhline(np.exp(MU * np.pi), color="k", ls=":", label="classic exp(mu pi)")
        mark_transition(ax, mid.f0_star, np.nanmin(mid.ratio) * 0.98, color=COLORS[d], label="f0*")
        ax.set_title(f"d = {d:g}", fontsize=10)
        ax.set_ylim(1.0, 3.5)
        ax.set_ylabel("fl / f0")
    for ax in axes[1]:
        ax.set_xlabel("f0")
    axes[0, 0].legend(fontsize=8, loc="upper right")
    fig.suptitle("Driving-to-loading force ratio, xi = 1/12, ell = 40", fontsize=10)
    return save(fig, out_dir, "fig15_force_ratio.png")


if __name__ == "__main__":
    from problems import run

    run(main)
