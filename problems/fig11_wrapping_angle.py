"""Fig. 11: the static wrapping angle against the load for d = 1, 2, 5, 10, with f0* marked.

Built by :mod:`capstan_ocp.figures.fig11_wrapping_angle`. Run ``python -m problems.fig11_wrapping_angle`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.fig11_wrapping_angle import main
from problems import run

if __name__ == "__main__":
    run(main)
