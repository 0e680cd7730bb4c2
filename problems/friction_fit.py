"""mu fitted to forces made by the model (d = 5, mu = 0.35) with 1% seeded noise: the data, the fitted
model and the classic law (capstan_ocp.fit.fit_friction, as ``capstan-ocp fit --plot`` draws it)."""
from __future__ import annotations

import numpy as np

import capstan_ocp as co
from capstan_ocp.fit import fit_friction, plot_fit
from ._plot import save, subplots

MU, D = 0.35, 5.0


def main(out_dir="figures", quick: bool = False):
    f0s = np.geomspace(5e-4, 8e-2, 6 if quick else 14)
    fl = np.array([s.fl for s in co.sweep(f0s, D, MU, error=False)])
    rng = np.random.default_rng(2022)
    res = fit_friction(f0s, fl * np.exp(0.01 * rng.standard_normal(f0s.size)), D)
    fig, ax = subplots(figsize=(6.8, 4.6))
    plot_fit(res, ax=ax)
    ax.set_title(f"mu fitted to {f0s.size} loads made by the model at mu = {MU} with 1% noise (d = {D:g})\n"
                 f"fit: mu = {res.mu:.4f} +- {res.se:.4f}; classic median ln(fl/f0)/pi = "
                 f"{np.median(res.mu_classic):.3f}", fontsize=9)
    return save(fig, out_dir, "friction_fit.png")


if __name__ == "__main__":
    from problems import run

    run(main)
