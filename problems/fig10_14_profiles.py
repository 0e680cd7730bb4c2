"""Figs. 10 and 14: profiles of p2, n1 and n2 along the rod at f0 = 2e-3 and 2e-2 (d = 5),
static and sliding; concentrated forces drawn as stems."""
from __future__ import annotations

import capstan_ocp as co
from ._plot import save, subplots


def main(out_dir="figures", quick: bool = False):
    fig, axes = subplots(2, 2, figsize=(11, 7), sharex=True)
    for row, (mu, case) in enumerate(((0.0, "static (Fig. 10)"), (0.35, "sliding, mu = 0.35 (Fig. 14)"))):
        for col, f0 in enumerate((2e-3, 2e-2)):
            ax = axes[row, col]
            sol = co.solve(f0, 5.0, mu)
            p = sol.profile
            ax.plot(p.s, p.p2, color="tab:red", label="p2 (distributed)")
            ax.plot(p.s, p.n1, color="tab:blue", label="n1 (tension)")
            ax.plot(p.s, p.n2, color="tab:green", label="n2 (shear)")
            pos = {"a": sol.s_a, "b": sol.s_b, "c": sol.s_c}
            for name, lam in sol.lambdas.items():
                ax.vlines(pos[name], 0, lam, color="tab:red", lw=2.5)
                ax.plot([pos[name]], [lam], "v", color="tab:red", ms=7)
                ax.annotate(f"lambda_{name} = {lam:.3g}", (pos[name], lam), textcoords="offset points",
                            xytext=(5, 4), fontsize=8, color="tab:red")
            ax.axhline(0, color="0.7", lw=0.5)
            ax.set_xlim(12, 28)
            geo = f"s_a = {sol.s_a:.2f}" if sol.regime == "point" else f"s_b = {sol.s_b:.2f}, s_c = {sol.s_c:.2f}"
            ax.set_title(f"{case}, f0 = {f0:g}: {geo}", fontsize=9)
            if row == 1:
                ax.set_xlabel("s")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Contact and internal forces, d = 5, xi = 1/12, ell = 40 (stems: concentrated forces)",
                 fontsize=10)
    return save(fig, out_dir, "fig10_14_profiles.png")


if __name__ == "__main__":
    from problems import run

    run(main)
