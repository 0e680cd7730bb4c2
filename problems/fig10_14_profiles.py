"""Figs. 10 and 14: profiles of p2, n1 and n2 along the rod at f0 = 2e-3 and 2e-2 (d = 5), static
and sliding; concentrated forces drawn as stems.

Built by :mod:`capstan_ocp.figures.fig10_14_profiles`. Run ``python -m problems.fig10_14_profiles`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.fig10_14_profiles import main
from problems import run

if __name__ == "__main__":
    run(main)
