"""Solution.plot on the paper's Fig. 14B scene (d = 5, mu = 0.35, f0 = 0.02).

Built by :mod:`capstan_ocp.figures.solution_plot`. Run ``python -m problems.solution_plot`` from the
repository's root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.solution_plot import main
from problems import run

if __name__ == "__main__":
    run(main)
