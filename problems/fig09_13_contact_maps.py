"""Figs. 9 and 13: the distributed contact force p2(s) over the load f0 (d = 5), static and sliding,
with the contact point s_a and the touch-down and lift-off points s_b, s_c."""
from __future__ import annotations

import numpy as np
from matplotlib.colors import LogNorm

from capstan_ocp.sweeps import sweep

from ._plot import loads, save, subplots


def contact_map(res, s_grid):
    """p2/f0 of every solved load on a common s grid (0 off the contact arc)."""
    out = np.full((len(res), s_grid.size), np.nan)
    for i, sol in enumerate(res.solutions):
        if sol is not None:
            p = sol.profile
            out[i] = np.where((s_grid >= (sol.s_b or np.inf)) & (s_grid <= (sol.s_c or -np.inf)),
                              np.interp(s_grid, p.s, p.p2) / sol.f0, 0.0)
    return out


def main(out_dir="figures", quick: bool = False):
    f0s = loads(1e-4, 1e-1, 120, quick)
    s_grid = np.linspace(12.0, 28.0, 60 if quick else 800)
    fig, axes = subplots(1, 2, figsize=(11, 4.6), sharey=True)
    for ax, mu, label in zip(axes, (0.0, 0.35), ("static (Fig. 9)", "sliding, mu = 0.35 (Fig. 13)")):
        res = sweep(f0s, 5.0, mu)
        P = contact_map(res, s_grid)
        mesh = ax.pcolormesh(s_grid, f0s, np.ma.masked_less_equal(P, 0), shading="auto", cmap="magma_r",
                             norm=LogNorm(vmin=0.05, vmax=max(np.nanmax(P), 1)))
        for key, style in (("s_a", "k--"), ("s_b", "b--"), ("s_c", "g--")):
            col = res.column(key)
            ax.plot(col, f0s, style, lw=1.2, label=key)
        ax.axhline(res.f0_star, color="0.4", ls=":", lw=1, label="f0*")
        ax.set_yscale("log")
        ax.set_xlabel("s")
        ax.set_title(label)
        ax.legend(loc="lower left", fontsize=8)
        fig.colorbar(mesh, ax=ax, label="p2 / f0 (distributed; point forces: dashed lines)")
    axes[0].set_ylabel("f0")
    fig.suptitle("Contact force along the rod against the load, d = 5, xi = 1/12, ell = 40", fontsize=10)
    return save(fig, out_dir, "fig09_13_contact_maps.png")


if __name__ == "__main__":
    from problems import run

    run(main)
