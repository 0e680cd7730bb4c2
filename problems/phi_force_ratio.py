"""fl/f0 against f0 at d = 5, mu = 0.35 for load lines at phi = 30 ... 180 degrees, with the
classic capstan exp(mu phi) of each angle and the transition force f0* marked.

Built by :mod:`capstan_ocp.figures.phi_force_ratio`. Run ``python -m problems.phi_force_ratio`` from the repository's
root (``--out DIR`` for another folder than figures/, ``--quick`` for a smoke run).
"""
from capstan_ocp.figures.phi_force_ratio import main
from problems import run

if __name__ == "__main__":
    run(main)
