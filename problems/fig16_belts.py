"""Fig. 16: F_L/F_0 against F_0 (N) for the spring-steel and polyurethane belts of Section 7 on a
50 mm steel cylinder, from the SI interface, with their mu bands and classic capstan values.

Built by :mod:`capstan_ocp.figures.fig16_belts`. Run ``python -m problems.fig16_belts`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.fig16_belts import main
from problems import run

if __name__ == "__main__":
    run(main)
