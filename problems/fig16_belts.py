"""Fig. 16: F_L/F_0 against F_0 (N) for the spring-steel and polyurethane belts of Section 7 on a
50 mm steel cylinder, from the SI interface, with their mu bands and classic capstan values."""
from __future__ import annotations

import numpy as np

from capstan_ocp.units import BELTS, FRICTION, sweep_si
from ._plot import save, subplots

COLORS = {"steel": "0.35", "polyurethane": "tab:orange"}


def main(out_dir="figures", quick: bool = False):
    F0s = np.geomspace(0.1, 30.0, 8 if quick else 80)
    fig, ax = subplots(figsize=(6.5, 4.5))
    for name, belt in BELTS.items():
        mu, dmu = FRICTION[name]
        curves = {m: sweep_si(belt, F0s, mu=m)[1] / F0s for m in (mu - dmu, mu, mu + dmu)}
        ax.fill_between(F0s, curves[mu - dmu], curves[mu + dmu], color=COLORS[name], alpha=0.25, lw=0)
        ax.semilogx(F0s, curves[mu], "--", color=COLORS[name], label=f"{name}, mu = {mu} +- {dmu}")
        ax.axhline(np.exp(mu * np.pi), color=COLORS[name], ls=":", lw=1)
        ax.annotate(f"classic {np.exp(mu * np.pi):.2f}", (F0s[0], np.exp(mu * np.pi)), fontsize=8,
                    textcoords="offset points", xytext=(2, 3), color=COLORS[name])
    ax.axvline(9.81, color="0.7", lw=0.8)
    ax.set_xlabel("F0 (N)")
    ax.set_ylabel("FL / F0")
    ax.set_title("Belts on a 50 mm steel cylinder (Section 7); grey line: F0 = 9.81 N", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    return save(fig, out_dir, "fig16_belts.png")


if __name__ == "__main__":
    from problems import run

    run(main)
