"""Fig. 11: the static wrapping angle against the load for d = 1, 2, 5, 10, with f0* marked."""
from __future__ import annotations

import numpy as np

from capstan_ocp.sweeps import sweep_many
from ._plot import COLORS, DIAMETERS, loads, mark_transition, save, subplots


def main(out_dir="figures", quick: bool = False):
    f0s = loads(1e-4, 0.1, 150, quick)
    lines = sweep_many(f0s, [dict(d=d, mu=0.0) for d in DIAMETERS])
    fig, ax = subplots(figsize=(6.5, 4.5))
    for d, res in zip(DIAMETERS, lines):
        ax.semilogx(f0s, np.degrees(res.wrap), color=COLORS[d], ls="--", label=f"d = {d:g}")
        mark_transition(ax, res.f0_star, 0, color=COLORS[d])
    ax.set_xlabel("f0 = f_l")
    ax.set_ylabel("wrapping angle (deg)")
    ax.set_ylim(0, 185)
    ax.set_title("Static wrapping angle (hollow stars: f0*), xi = 1/12, ell = 40", fontsize=10)
    ax.legend()
    return save(fig, out_dir, "fig11_wrapping_angle.png")


if __name__ == "__main__":
    from problems import run

    run(main)
