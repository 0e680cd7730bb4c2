"""What an experimentalist's classic estimate ln(fl/f0)/pi reports when the true friction is mu =
0.35, against the load, for d = 1, 2, 5, 10, with the transition force f0* marked.

Built by :mod:`capstan_ocp.figures.friction_estimate`. Run ``python -m problems.friction_estimate`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.friction_estimate import main
from problems import run

if __name__ == "__main__":
    run(main)
