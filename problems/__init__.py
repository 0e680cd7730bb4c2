"""The parameter sweeps of the project, one script per figure: ``python -m problems.NAME``.

Each script is the sweep itself: it solves its scenes with :mod:`capstan_ocp` (sweeps by
continuation, transition forces located directly, design maps on processes) and draws the
figure of ``figures/`` from them, in its ``main(out_dir, quick)``. ``--out DIR`` writes the PNG to
another folder than ``figures/``, ``--quick`` solves a coarse grid (a smoke run).
``capstan-ocp figures`` (from a checkout, where this folder is) runs them all (:func:`run_all`).
The folder is the repository's, not part of the installed library, which imports nothing from it.
"""
from __future__ import annotations

import argparse
import contextlib
import importlib
import warnings
from pathlib import Path

#: The figure scripts, in the order of the paper.
SCRIPTS = ("rod_on_cylinder", "fig09_13_contact_maps", "fig10_14_profiles", "fig11_wrapping_angle",
           "fig15_force_ratio", "fig16_belts", "phi_force_ratio", "phi_transition", "phi_rods",
           "extensible_rod", "friction_estimate", "friction_fit", "design_map", "string_limit", "solution_plot",
           "routes", "drives", "drives_bending")


@contextlib.contextmanager
def _inextensible_theory():
    """The paper's theory curves are the inextensible model's by definition, up to strains of 20%:
    the StrainWarning that each such solve would give is not shown."""
    from capstan_ocp import StrainWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StrainWarning)
        yield


def run_all(out_dir="figures", quick: bool = False) -> list[Path]:
    """Run every script's ``main(out_dir, quick)``, in :data:`SCRIPTS`' order; return the files written."""
    with _inextensible_theory():
        return [importlib.import_module(f"{__name__}.{name}").main(out_dir=out_dir, quick=quick) for name in SCRIPTS]


def run(main) -> None:
    """A script's command line: ``--out`` (default ``figures``) and ``--quick``; prints the file written."""
    ap = argparse.ArgumentParser(description=(main.__module__ or "").rsplit(".", 1)[-1])
    ap.add_argument("--out", default="figures", help="directory for the PNG (default: figures)")
    ap.add_argument("--quick", action="store_true", help="a coarse grid (a smoke run)")
    args = ap.parse_args()
    with _inextensible_theory():
        print(main(out_dir=args.out, quick=args.quick))
