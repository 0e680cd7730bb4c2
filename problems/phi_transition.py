"""The transition force f0* against the wrap angle phi of the load lines for d = 1, 2, 5, 10,
static and sliding (mu = 0.35), with the long-arm static limit xi / (4 R^2 sin^2(phi/4)).

Built by :mod:`capstan_ocp.figures.phi_transition`. Run ``python -m problems.phi_transition`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.phi_transition import main
from problems import run

if __name__ == "__main__":
    run(main)
