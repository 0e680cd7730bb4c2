"""The rod drawn on the cylinder: shape, contact, and forces, for a few loads (d = 5, mu = 0.35).

Built by :mod:`capstan_ocp.figures.rod_on_cylinder`. Run ``python -m problems.rod_on_cylinder`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.rod_on_cylinder import main
from problems import run

if __name__ == "__main__":
    run(main)
