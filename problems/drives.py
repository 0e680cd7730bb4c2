"""Belt drives in the string limit (creep theory): a two-pulley drive and a serpentine with a
backside idler, to scale, and their creep curves along the load.

Top: each drive at its load (capstan_ocp.string_drive, drawn by DriveSolution.plot): on every
pulley the adhesion arc (blue) from the touch-down point and the slip arc (red) up to the lift-off
point, the span tensions, the direction of travel, and the shaft loads as arrows.
Bottom: the torque sweep (capstan_ocp.sweep_drive: every load torque scaled by one factor, up to
gross slip, located directly): each driven pulley's creep (percent) and each slip arc against
the driver's torque, the gross-slip torque dashed.
"""
from __future__ import annotations

import numpy as np

import capstan_ocp as co
from capstan_ocp.plot_drives import plot_drive_sweep
from capstan_ocp.routes import Pulley
from ._plot import save, subplots

#: Two pulleys 400 thicknesses apart, a 2:1 reduction.
TWO_PULLEY = co.BeltDrive([Pulley((0.0, 0.0), 100.0, 0.3), Pulley((400.0, 0.0), 200.0, 0.3, torque=4e-2)],
                          pretension=1e-3)

#: The serpentine of issue 27 (examples/drive.toml): a driver, a load, a backside idler under the lower span.
SERPENTINE = co.BeltDrive([Pulley((0.0, 0.0), 100.0, 0.3, "right"),
                           Pulley((400.0, 0.0), 200.0, 0.3, "right", torque=2e-2),
                           Pulley((200.0, -90.0), 60.0, 0.3, "left")], driver=0, pretension=1e-3)

SCENES = (("two-pulley drive", TWO_PULLEY), ("serpentine with a backside idler", SERPENTINE))


def main(out_dir="figures", quick: bool = False):
    fig, axes = subplots(3, 2, figsize=(13, 11), height_ratios=(1.0, 0.75, 0.75), layout="constrained")
    for col, (name, drive) in enumerate(SCENES):
        sol = co.string_drive(drive)
        sol.plot(ax=axes[0, col])
        axes[0, col].set_title(f"{name}, to scale: driver torque {sol.driver_torque:.4g} EA H, "
                               f"max {sol.max_torque:.4g} (pulley {sol.slips_first} slips first)\n"
                               f"green arrows: the shaft loads (the belt's force on each pulley)", fontsize=9)
        res = co.sweep_drive(drive, np.linspace(0.0, 1.05 * sol.max_factor, 8 if quick else 60))
        plot_drive_sweep(res, axes=(axes[1, col], axes[2, col]))
        axes[1, col].set_title(f"{name}: creep theory along the load, to gross slip", fontsize=9)
    return save(fig, out_dir, "drives.png")


if __name__ == "__main__":
    from problems import run

    run(main)
