"""From the stiff rod to the string: fl/f0 against f0/xi, with the thick rod's capstan law and
exp(mu phi).

Built by :mod:`capstan_ocp.figures.string_limit`. Run ``python -m problems.string_limit`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.string_limit import main
from problems import run

if __name__ == "__main__":
    run(main)
