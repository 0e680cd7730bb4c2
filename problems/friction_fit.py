"""mu fitted to forces made by the model (d = 5, mu = 0.35) with 1% seeded noise: the data, the
fitted model and the classic law (capstan_ocp.fit.fit_friction, as ``capstan-ocp fit --plot``
draws it).

Built by :mod:`capstan_ocp.figures.friction_fit`. Run ``python -m problems.friction_fit`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.friction_fit import main
from problems import run

if __name__ == "__main__":
    run(main)
