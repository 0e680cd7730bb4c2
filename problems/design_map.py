"""A design map: fl/f0 over the load f0 and the cylinder diameter d at mu = 0.35 (60 x 40 scenes, one
sweep_many line per diameter), with the transition force f0*(d) and the classic capstan value."""
from __future__ import annotations

import time

import numpy as np

from capstan_ocp.sweeps import sweep_many, transition_sweep
from ._plot import save, subplots

MU = 0.35


def compute(n_f0: int = 60, n_d: int = 40, max_workers: int | None = None):
    """The map's grid, fl/f0 on it (NaN where no admissible equilibrium), f0*(d), and the wall time."""
    f0s = np.geomspace(1e-4, 0.3, n_f0)
    ds = np.geomspace(1.0, 20.0, n_d)  # ell = 40 reaches over cylinders up to d ~ 24 (ell > pi R)
    t = time.perf_counter()
    lines = sweep_many(f0s, [dict(d=d, mu=MU) for d in ds], error=False, max_workers=max_workers, keep="table")
    wall = time.perf_counter() - t
    ratio = np.array([r.ratio for r in lines])  # (n_d, n_f0)
    return f0s, ds, ratio, transition_sweep(ds, mu=MU, vary="d"), wall


def main(out_dir="figures", quick: bool = False):
    f0s, ds, ratio, f_star, wall = compute(*((8, 5) if quick else (60, 40)))
    fig, ax = subplots(figsize=(7.5, 5.2))
    mesh = ax.pcolormesh(f0s, ds, ratio, shading="nearest", cmap="viridis", vmin=1.0, vmax=np.exp(MU * np.pi))
    levels = [1.5, 1.75, 2.0, 2.25, 2.5, 2.75]
    cs = ax.contour(f0s, ds, ratio, levels=levels, colors="w", linewidths=0.7)
    ax.clabel(cs, fmt="%.2f", fontsize=7)
    ax.plot(f_star, ds, "r--", lw=1.5, label="f0*(d): point contact to the left, arc to the right")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("f0 (load / EA)")
    ax.set_ylabel("d (cylinder diameter / thickness)")
    fig.colorbar(mesh, ax=ax, label=f"fl / f0 (classic capstan exp(mu pi) = {np.exp(MU * np.pi):.2f})")
    ax.legend(fontsize=8, loc="lower left")
    ok = np.isfinite(ratio).sum()
    # No run time in the title: running the script must not change the committed figure.
    ax.set_title(f"Design map, mu = {MU}, xi = 1/12, ell = 40: {ratio.size} scenes ({ok} admissible)"
                 f"\nwith sweep_many (one continuation line per d, local processes; "
                 "white: no equilibrium)", fontsize=9)
    return save(fig, out_dir, "design_map.png")


if __name__ == "__main__":
    from problems import run

    run(main)
