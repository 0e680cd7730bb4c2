"""Fig. 15: the force ratio fl/f0 against f0 for d = 1, 2, 5, 10 at mu = 0.35 +- 0.02, with the
classic capstan exp(mu pi) and the transition force f0*.

Built by :mod:`capstan_ocp.figures.fig15_force_ratio`. Run ``python -m problems.fig15_force_ratio`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.fig15_force_ratio import main
from problems import run

if __name__ == "__main__":
    run(main)
