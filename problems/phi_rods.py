"""The rod on the cylinder for load lines at three angles (d = 5, mu = 0.35, f0 = 0.03).

Built by :mod:`capstan_ocp.figures.phi_rods`. Run ``python -m problems.phi_rods`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.phi_rods import main
from problems import run

if __name__ == "__main__":
    run(main)
