"""Where the first ``co.solve(0.02, 5, 0.35)`` of a fresh interpreter spends its time (issue 26).

Each run is a fresh interpreter that imports casadi and numpy first (what any CasADi program
pays, not counted), then times ``import capstan_ocp`` with the modules a solve imports, and the
first solve, split into its parts by wrapping the functions that do the work:

* the NLP assemblies (:func:`capstan_ocp.assembler.assemble`: the SX expressions of a regime on a
  mesh, and its output and scale functions), with which regime and mesh each was;
* the solver builds: ``casadi.nlpsol`` (IPOPT: the Jacobian, its sparsity and colouring) and
  ``casadi.rootfinder`` (Newton: the same);
* the solves themselves (IPOPT's iterations, Newton's), without the builds;
* the stability test of the answer (:func:`capstan_ocp.stability_rule.checked`);
* and the rest (guesses, layouts, the error estimate, the Solution).

Run: ``python bench/first_solve.py [--runs 7] [--tree PATH ...]``. With several ``--tree``
(checkouts of the package), the runs alternate between them, A B A B ..., and each row gives
every tree's median. Quote medians: the machine is shared.

With ``PYTHONDONTWRITEBYTECODE=1`` in the environment (as here), every run also compiles the
package's sources (about 12,000 lines): ``--bytecode`` gives the runs a private
``PYTHONPYCACHEPREFIX`` (written once, by an untimed run) so that they import compiled code, as an
installed package does. Results: bench/first_solve.md.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

CHILD = r"""
import collections, json, sys, time
import casadi as ca, numpy
sys.path.insert(0, sys.argv[1])  # (this bench's directory: _timing)
from _timing import timed
T = collections.defaultdict(float)
builds = []
t0 = time.perf_counter()
import capstan_ocp as co
from capstan_ocp import assembler, route_solver, solver, stability
T["import capstan_ocp (the modules a solve uses)"] = time.perf_counter() - t0

timed(assembler, "assemble", "NLP assemblies (SX, output and scale functions)", T,
      note=lambda regime, mesh, *r: f"assemble {regime.name} {mesh.arm}/{mesh.arc}", notes=builds)
timed(ca, "nlpsol", "IPOPT solver builds (casadi.nlpsol)", T, note=lambda name, *r: f"nlpsol {name}", notes=builds)
timed(ca, "rootfinder", "Newton solver builds (casadi.rootfinder)", T, note=lambda name, *r: f"rootfinder {name}",
      notes=builds)
timed(stability, "checked", "stability test", T)
solve = assembler.Problem._solve
def _solve(self, params, w0, method):
    t, b = time.perf_counter(), self.build_time
    try:
        return solve(self, params, w0, method)
    finally:
        T[f"{method} solves (without builds)"] += time.perf_counter() - t - (self.build_time - b)
assembler.Problem._solve = _solve
t = time.perf_counter()
sol = co.solve(0.02, 5, 0.35)
total = time.perf_counter() - t
T["the rest of the solve (guesses, layouts, estimate, Solution)"] = total - sum(
    v for k, v in T.items() if not k.startswith("import"))
T["first solve"] = total
T["import + first solve"] = total + T["import capstan_ocp (the modules a solve uses)"]
heavy = sorted(m for m in sys.modules if m.split(".")[0] in ("matplotlib", "scipy", "pandas", "tqdm", "dask"))
print(json.dumps({"times": T, "builds": builds, "heavy": heavy, "ratio": sol.ratio}))
"""


EMPTY = tempfile.mkdtemp(prefix="first_solve_cwd_")


def run(tree: str, cache: str | None) -> dict:
    env = dict(os.environ, PYTHONPATH=tree)
    if cache is not None:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = cache
    # -P and an empty working directory: the tree comes from PYTHONPATH, not from where this runs.
    out = subprocess.run([sys.executable, "-P", "-c", CHILD, os.path.dirname(os.path.abspath(__file__))], env=env,
                         capture_output=True, text=True, check=True, cwd=EMPTY)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--tree", action="append", help="a checkout to import capstan_ocp from (repeatable)")
    ap.add_argument("--bytecode", action="store_true", help="import compiled bytecode (a private cache)")
    args = ap.parse_args(argv)
    trees = args.tree or [os.path.dirname(os.path.dirname(os.path.abspath(__file__)))]
    caches = {t: (tempfile.mkdtemp(prefix="first_solve_pyc_") if args.bytecode else None) for t in trees}
    for t in trees:  # warm-up (writes the bytecode), not counted
        run(t, caches[t])
    results = {t: [] for t in trees}
    for _ in range(args.runs):
        for t in trees:
            results[t].append(run(t, caches[t]))
    keys = list(dict.fromkeys(k for t in trees for r in results[t] for k in r["times"]))
    print(f"medians of {args.runs} fresh interpreters per tree, ms"
          f"{' (bytecode cached)' if args.bytecode else ''}; trees: " + "  |  ".join(trees))
    for k in keys:
        cells = [statistics.median(r["times"].get(k, 0.0) for r in results[t]) * 1e3 for t in trees]
        print(f"{k:62s}" + "".join(f"{c:9.1f}" for c in cells))
    for t in trees:
        last = results[t][-1]
        print(f"\n{t}: builds of the last run (ms): " + "; ".join(f"{n} {ms}" for n, ms in last["builds"]))
        print(f"{t}: heavy libraries imported: {last['heavy'] or 'none'}; fl/f0 = {last['ratio']!r}")


if __name__ == "__main__":
    main()
