"""The extensible rod against the paper's inextensible one: s_a, s_b, s_c and fl/f0 against f0 at
d = 5, mu = 0.35 up to f0 = 0.3, and the two belts of Section 7 in SI with their strains at 9.81 N."""
from __future__ import annotations

import numpy as np

import capstan_ocp as co
from capstan_ocp.units import BELTS, solve_si, sweep_si
from ._plot import save, subplots

D, MU = 5.0, 0.35


def main(out_dir="figures", quick: bool = False):
    f0s = np.geomspace(1e-3, 0.3, 10 if quick else 80)
    lines = {ext: co.sweep(f0s, D, MU, extensible=ext, error=False) for ext in (False, True)}
    fig, (a1, a2, a3) = subplots(1, 3, figsize=(15, 4.6))
    for ext, res in lines.items():
        ls, lab = ("-", "extensible") if ext else ("--", "inextensible")
        for key, color in (("s_a", "k"), ("s_b", "tab:blue"), ("s_c", "tab:green")):
            a1.semilogx(f0s, res.column(key), ls, color=color, label=f"{key}, {lab}")
        a2.semilogx(f0s, res.ratio, ls, color="tab:red", label=lab)
    a1.axvline(0.04, color="0.7", lw=0.8)
    a1.annotate(" f0 = 0.04: the paper's FEM\n touch-down leaves the elastica", (0.04, 16.0), fontsize=7, color="0.4")
    a1.set_xlabel("f0 (= strain of the loaded arm)")
    a1.set_ylabel("material arclength s")
    a1.set_title(f"Contact along the unstretched rod, d = {D:g}, mu = {MU}", fontsize=9)
    a1.legend(fontsize=7, ncol=2)
    a2.set_xlabel("f0")
    a2.set_ylabel("fl / f0")
    rel = np.nanmax(np.abs(lines[True].ratio / lines[False].ratio - 1))
    a2.set_title(f"Force ratio: the curves overlap (largest relative difference {rel:.1e})", fontsize=9)
    a2.legend(fontsize=8)
    F0s = np.geomspace(0.1, 30.0, 8 if quick else 40)
    for name, color in (("steel", "0.35"), ("polyurethane", "tab:orange")):
        belt = BELTS[name]
        for ext, ls in ((False, "--"), (True, "-")):
            F0, FL, _ = sweep_si(belt, F0s, extensible=ext, error=False)
            a3.semilogx(F0, FL / F0, ls, color=color, label=f"{name}{', extensible' if ext else ''}")
        at = solve_si(belt, 9.81, extensible=True)
        a3.plot([9.81], [at.ratio], "o", color=color)
        a3.annotate(f"9.81 N: strain {at.strain:.2g}\nS_b {at.S_b:.1f} mm "
                    f"({at.S_b - solve_si(belt, 9.81).S_b:+.2f})", (9.81, at.ratio), fontsize=7,
                    textcoords="offset points", xytext=(-95, 8 if name == "steel" else -26), color=color)
    a3.set_xlabel("F0 (N)")
    a3.set_ylabel("FL / F0")
    a3.set_title("Belts of Section 7 on D = 50 mm (SI)", fontsize=9)
    a3.legend(fontsize=7, loc="lower right")
    fig.suptitle("Extensible rod (strain n1, m = xi k with k the deformed curvature) against the paper's "
                 "inextensible elastica", fontsize=10)
    fig.tight_layout()
    return save(fig, out_dir, "extensible_rod.png")


if __name__ == "__main__":
    from problems import run

    run(main)
