"""The figure builders: one module per figure (the paper's theory and this project's), each with a ``main()``.

The scripts in the repository's ``problems/`` folder call them (``python -m problems.fig15_force_ratio``)
and ``capstan-ocp figures`` runs them all.

``run_all(out_dir)`` runs every script and returns the paths of the PNGs written.
"""
from __future__ import annotations

import importlib
import warnings
from pathlib import Path

#: The figure scripts, in the order of the paper.
SCRIPTS = ("rod_on_cylinder", "fig09_13_contact_maps", "fig10_14_profiles", "fig11_wrapping_angle",
           "fig15_force_ratio", "fig16_belts", "phi_force_ratio", "phi_transition", "phi_rods",
           "extensible_rod", "friction_estimate", "friction_fit", "design_map", "string_limit", "solution_plot",
           "routes")


def run_all(out_dir="figures", quick: bool = False) -> list[Path]:
    """Run every figure script's ``main(out_dir, quick)``; return the files written.

    The paper's theory curves are the inextensible model's by definition, up to strains of 20%:
    the StrainWarning that each such solve would give is not shown here.
    """
    from capstan_ocp import StrainWarning

    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StrainWarning)
        for name in SCRIPTS:
            mod = importlib.import_module(f"capstan_ocp.figures.{name}")
            out.append(mod.main(out_dir=out_dir, quick=quick))
    return out
