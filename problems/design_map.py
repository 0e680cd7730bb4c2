"""A design map: fl/f0 over the load f0 and the cylinder diameter d at mu = 0.35 (60 x 40 scenes,
one sweep_many line per diameter), with the transition force f0*(d) and the classic capstan
value.

Built by :mod:`capstan_ocp.figures.design_map`. Run ``python -m problems.design_map`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.design_map import main
from problems import run

if __name__ == "__main__":
    run(main)
