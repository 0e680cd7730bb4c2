"""Routes with bending: a two-pulley belt and a serpentine, drawn to scale, and fl/f0 along f0.

Top: each route at one load (the rod to scale, its contacts in red, the forces as arrows).
Bottom: fl/f0 against f0 by continuation (capstan_ocp.sweep_route), with each pulley's transition
load located directly (stars: where that pulley's point contact opens into an arc), beside the
string laws of the route: the classic exp(sum mu_i phi_i) (dotted) and the product of the thick
rod's capstan laws at the string wraps (dashed), which fl/f0 approaches as the rod straightens.
At small loads the bending forces do not vanish with f0, and neither does the friction they
press out: fl - f0 tends to a constant and fl/f0 grows past the string laws.
"""
from __future__ import annotations

import math

import numpy as np

import capstan_ocp as co
from capstan_ocp.routes import Pulley, Route
from ._plot import mark_transition, save, subplots

#: The belt of issue 17: a drive pulley on the rod's right, an idler 150 thicknesses on, on its left.
BELT = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((150.0, 7.5), 8.0, 0.2, "left")],
             pull0=(0.0, -1.0), pullL=(0.0, 1.0))
BELT_ELL = 420.0

#: A serpentine: three pulleys, the middle one on the rod's left.
SERPENTINE = Route([Pulley((0.0, 0.0), 5.0, 0.3, "right"), Pulley((14.0, -10.0), 5.0, 0.3, "left"),
                    Pulley((28.0, 0.0), 5.0, 0.3, "right")], pull0=(0.0, -1.0), pullL=(0.0, -1.0))
SERPENTINE_ELL = 120.0

SCENES = (("two-pulley belt", BELT, BELT_ELL, 2e-2, "tab:blue"),
          ("serpentine", SERPENTINE, SERPENTINE_ELL, 2e-2, "tab:green"))


def thick_rod_law(route: Route) -> float:
    """The product of the thick rod's capstan laws (capstan_ocp.string_limit) at the string wraps."""
    wraps = co.string_route(route).wraps
    return math.prod(co.string_limit(q.d, q.mu, w).ratio for q, w in zip(route.pulleys, wraps))


def main(out_dir="figures", quick: bool = False):
    fig, axes = subplots(2, 2, figsize=(12, 9.5), height_ratios=(1.25, 1.0))
    loads = np.geomspace(0.3, 1e-4, 10 if quick else 40)
    for col, (name, route, ell, f_draw, color) in enumerate(SCENES):
        drawn = co.solve_route(f_draw, route, ell=ell)
        if name == "two-pulley belt":  # the pulleys are small beside the spans: a close-up of each, inset
            insets = [axes[0, col].inset_axes([x, y, 0.3, 0.3]) for x, y in ((0.3, 0.55), (0.55, 0.06))]
            drawn.plot(ax=(axes[0, col], insets), zoom=True)  # capstan_ocp.plotting.plot_route
        else:
            drawn.plot(ax=axes[0, col])
        axes[0, col].set_title(f"{name} at f0 = {f_draw:g}, to scale: fl/f0 = {drawn.ratio:.5g} "
                               f"(classic {drawn.classic:.4g}); contacts {', '.join(drawn.kinds)}", fontsize=9)
        res = co.sweep_route(loads, route, ell=ell)  # a SweepResult; res.transitions: each pulley's f0*
        ax = axes[1, col]
        ax.semilogx(loads, res.ratio, "-", color=color, label="fl/f0, with bending")
        for i, f_star in res.transitions.items():
            y = float(np.interp(f_star, loads[::-1], res.ratio[::-1]))
            mark_transition(ax, f_star, y, color=color)
            ax.annotate(f"{i}", (f_star, y), textcoords="offset points", xytext=(0, 8), fontsize=7, ha="center")
        ax.axhline(co.string_route(route).ratio, ls=":", color="k", lw=1.2, label="classic exp(sum mu phi)")
        ax.axhline(thick_rod_law(route), ls="--", color=color, lw=1, label="thick-rod laws, multiplied")
        ax.set_xlabel("f0 / EA")
        ax.set_ylabel("fl / f0")
        ax.set_title(f"{name}: stars, each pulley's transition load (its index above)", fontsize=9)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return save(fig, out_dir, "routes.png")


if __name__ == "__main__":
    from problems import run

    run(main)
