"""From the stiff rod to the string: fl/f0 against f0/xi, with the thick rod's capstan law and exp(mu phi).

In the inextensible model fl/f0 depends on f0 and xi only through f0/xi. At small f0/xi the
contact is a point (bending dominates); above f0* an arc; as f0/xi grows the arms straighten and
fl/f0 tends to the thick rod's capstan law (capstan_ocp.string_limit, dashed), which tends in turn
to the classic exp(mu phi) (dotted) as d grows. Sweeps along f0 at xi = 1/12, phi = pi, mu = 0.35.
"""
from __future__ import annotations

import math

import numpy as np

import capstan_ocp as co
from ._plot import mark_transition, save, subplots

MU, XI = 0.35, 1 / 12
LINES = {1.0: "tab:purple", 5.0: "tab:green", 50.0: "tab:orange", 1000.0: "tab:red"}


def main(out_dir="figures", quick: bool = False):
    q = np.geomspace(1e-1, 1e6, 12 if quick else 70)  # f0 / xi
    fig, ax = subplots(figsize=(7, 4.8))
    for d, color in LINES.items():
        ell = max(40.0, math.pi * (1 + d) + 40.0)
        res = co.sweep(XI * q, d, MU, xi=XI, ell=ell, error=False)
        ax.semilogx(q, res.ratio, "-", color=color, label=f"d = {d:g}")
        lim = co.string_limit(d, MU)
        ax.axhline(lim.ratio, ls="--", lw=1, color=color)
        f_star = co.transition_force(d, MU, xi=XI, ell=ell) / XI
        if f_star >= q[0]:  # at d >= 5 the point contact ends below f0/xi = 0.1
            mark_transition(ax, f_star, float(np.interp(f_star, q, res.ratio)), color=color)
    ax.axhline(math.exp(MU * math.pi), ls=":", color="k", lw=1.2, label="classic exp(mu pi)")
    ax.set_xlabel("f0 / xi (load over bending stiffness)")
    ax.set_ylabel("fl / f0")
    ax.set_ylim(1.0, 3.2)
    ax.set_title(f"From the stiff rod to the string, mu = {MU}, phi = pi\n"
                 "dashed: the thick rod's capstan law (f0/xi -> infinity); stars: f0*", fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    return save(fig, out_dir, "string_limit.png")


if __name__ == "__main__":
    from problems import run

    run(main)
