"""Solution.plot on the paper's Fig. 14B scene (d = 5, mu = 0.35, f0 = 0.02): the rod to scale, its
load lines, the contact arc and lift-off force with their key, and p2 along the rod (the concentrated
force on an axis of its own)."""
from __future__ import annotations

import capstan_ocp as co
from ._plot import save, subplots


def main(out_dir="figures", quick: bool = False):
    fig, axes = subplots(1, 2, figsize=(11.5, 5.0), width_ratios=(1.3, 1.0), layout="constrained")
    co.solve(0.02, 5.0, 0.35).plot(ax=axes, p2=True)
    return save(fig, out_dir, "solution_plot.png")


if __name__ == "__main__":
    from problems import run

    run(main)
