"""The extensible rod against the paper's inextensible one: s_a, s_b, s_c and fl/f0 against f0 at d
= 5, mu = 0.35 up to f0 = 0.3, and the two belts of Section 7 in SI with their strains at 9.81
N.

Built by :mod:`capstan_ocp.figures.extensible_rod`. Run ``python -m problems.extensible_rod`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.extensible_rod import main
from problems import run

if __name__ == "__main__":
    run(main)
