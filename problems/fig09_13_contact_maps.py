"""Figs. 9 and 13: the distributed contact force p2(s) over the load f0 (d = 5), static and
sliding, with the contact point s_a and the touch-down and lift-off points s_b, s_c.

Built by :mod:`capstan_ocp.figures.fig09_13_contact_maps`. Run ``python -m problems.fig09_13_contact_maps`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.fig09_13_contact_maps import main
from problems import run

if __name__ == "__main__":
    run(main)
