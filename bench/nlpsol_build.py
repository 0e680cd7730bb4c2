"""The cost of building IPOPT for one regime (``Problem.ipopt``), with and without CasADi's ``nlp_grad``.

``Problem.ipopt`` passes ``no_nlp_grad=True, calc_lam_p=False`` to ``casadi.nlpsol``: the gradient
of the Lagrangian serves only the multipliers of the parameters, which nothing reads. This times
fresh builds (``assembler.assemble``, not the cache) of the coarse mesh Mesh(8, 16) of the
one-pulley point and arc, the two a first ``co.solve`` builds, in turns with the option on and
off, and prints the medians.

    PYTHONPATH=$PWD python bench/nlpsol_build.py --repeats 5
"""
import argparse
import time

import casadi as ca
import numpy as np

import capstan_ocp.assembler as A
from capstan_ocp.builder import Formulation
from capstan_ocp.mesh import Mesh
from capstan_ocp.regimes import route_regime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    nlpsol = ca.nlpsol
    times = {"with nlp_grad (before)": [], "without (Problem.ipopt)": []}
    try:
        for _ in range(args.repeats):
            for label in times:
                # The option as Problem.ipopt has it, or removed, for this build.
                keep = label.startswith("without")

                def patched(name, solver, nlp, opts, keep=keep):
                    opts = dict(opts)
                    if not keep:
                        opts.pop("no_nlp_grad", None)
                        opts.pop("calc_lam_p", None)
                    return nlpsol(name, solver, nlp, opts)

                A.ca.nlpsol = patched
                for kinds in (("arc",), ("point",)):
                    prob = A.assemble(route_regime(kinds, (True,)), Mesh(8, 16), Formulation(False, False, "margins"))
                    t0 = time.perf_counter()
                    prob.ipopt
                    times[label].append(time.perf_counter() - t0)
    finally:
        A.ca.nlpsol = nlpsol
    for label, v in times.items():
        print(f"{label:26s} median {1e3 * np.median(v):6.1f} ms over {len(v)} builds")


if __name__ == "__main__":
    main()
