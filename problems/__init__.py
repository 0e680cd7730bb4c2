"""The scene and sweep scripts of the project: one per figure, ``python -m problems.NAME``.

Each script calls the figure's builder in :mod:`capstan_ocp.figures` (the library ships the
builders, so that ``capstan-ocp figures`` works from an installed package; this folder is not
installed). ``capstan-ocp figures --out figures`` runs them all.
"""
from __future__ import annotations

import argparse
import warnings


def run(main) -> None:
    """Run a figure builder with ``--out`` (default ``figures``) and ``--quick``; print the file written."""
    ap = argparse.ArgumentParser(description=main.__module__)
    ap.add_argument("--out", default="figures", help="directory for the PNG")
    ap.add_argument("--quick", action="store_true", help="a coarse grid (a smoke run)")
    args = ap.parse_args()
    # The paper's theory curves are the inextensible model's by definition (as in capstan-ocp figures).
    from capstan_ocp import StrainWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StrainWarning)
        print(main(out_dir=args.out, quick=args.quick))
