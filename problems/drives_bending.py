"""Belt drives with bending stiffness: the two-pulley drive and the serpentine with a backside
idler of problems/drives.py, solved as the closed extensible elastica (xi = 1/12), beside creep
theory (issue 27's figure).

Top: each drive at its load (capstan_ocp.solve_drive, drawn by BendingDriveSolution.plot), to
scale: on every pulley the adhesion arc (blue) from the touch-down and the slip arc (red) up to
the lift-off, the elastica spans, and creep theory's spans dashed orange: the contacts are shorter
(Kong and Parker's observation), the backside idler a point contact.
Middle and bottom: the torque sweep with bending (capstan_ocp.sweep_drive_bending, one
continuation from zero torque to gross slip, located directly) against creep theory's
(capstan_ocp.sweep_drive, dashed): each driven pulley's speed loss (percent) and each slip arc
against the driver's torque, the gross-slip torques dashed (bending) and dotted (creep theory).
"""
from __future__ import annotations

import numpy as np

import capstan_ocp as co
from capstan_ocp.plot_drives import plot_drive_sweep
from ._plot import save, subplots
from .drives import SCENES

#: The belt's bending stiffness I / (A H^2): a rectangular section.
XI = 1 / 12


def main(out_dir="figures", quick: bool = False):
    fig, axes = subplots(3, 2, figsize=(13, 11), height_ratios=(1.0, 0.75, 0.75), layout="constrained")
    for col, (name, drive) in enumerate(SCENES):
        sol = co.solve_drive(drive, xi=XI)
        sol.plot(ax=axes[0, col])
        s0 = sol.string
        axes[0, col].set_title(f"{name} with bending (xi = 1/12), to scale: driver torque {sol.driver_torque:.4g} "
                               f"EA H,\nmax {sol.max_torque:.4g} (creep theory {s0.max_torque:.4g}); blue adhesion, "
                               f"red slip; dashed: creep theory's spans", fontsize=9)
        top = s0.max_factor
        factors = np.linspace(0.0, 1.05 * top, 5 if quick else 25)
        bent = co.sweep_drive_bending(drive, factors, xi=XI)
        string = co.sweep_drive(drive, np.linspace(0.0, 1.05 * top, 8 if quick else 60))
        plot_drive_sweep(bent, axes=(axes[1, col], axes[2, col]), string=string)
        axes[1, col].set_title(f"{name}: speed loss and slip arcs with bending (solid) and by creep theory "
                               f"(dashed)", fontsize=9)
    return save(fig, out_dir, "drives_bending.png")


if __name__ == "__main__":
    from problems import run

    run(main)
