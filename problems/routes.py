"""Routes with bending: a two-pulley belt and a serpentine, to scale, and fl/f0 along f0.

Built by :mod:`capstan_ocp.figures.routes`. Run ``python -m problems.routes`` from the
repository's root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.routes import main
from problems import run

if __name__ == "__main__":
    run(main)
