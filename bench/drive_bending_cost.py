"""Where a cold ``co.solve_drive(drive, xi=1/12)`` spends its time (issues 26 and 27), and a second one.

Each run is a fresh interpreter that imports casadi, numpy and capstan_ocp first (not counted),
reads the README's drive (``examples/drive.toml``: a driver, a load of 0.02 EA H, a backside
idler) and times one ``solve_drive`` on it, split into its parts by wrapping the functions that
do the work:

* the symbolic build (:class:`capstan_ocp.drive_bending_nlp.LoopNLP`: the SX expressions of the
  loop's square system, its output, sign and scale functions);
* the solver build (``LoopNLP.solver``: the Jacobian of the constraints and ``casadi.nlpsol``),
  and of it ``casadi.nlpsol`` alone (before the Jacobian was built apart, nlpsol built it);
* IPOPT's solves without the build (all of ``solve_once`` less the build), their iterations, and
  the time IPOPT spent in CasADi's evaluations of G and its Jacobian (CasADi's timers);
* the rest (the string loop, the start, the results, creep theory beside them);

then a second ``solve_drive`` of the same drive in the same process (the NLP cached).

Run: ``python bench/drive_bending_cost.py [--runs 5] [--tree PATH ...] [--xi 1/12]``. With several
``--tree`` (checkouts of the package), the runs alternate between them, A B A B ..., and each row
gives every tree's median (min-max). Quote medians: the machine is shared.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from fractions import Fraction

CHILD = r"""
import collections, json, sys, time
import casadi as ca, numpy
import capstan_ocp as co
from capstan_ocp import drive_bending, drive_bending_nlp as dn, drive_bending_path as dp
T = collections.defaultdict(float)

sys.path.insert(0, sys.argv[3])  # (this bench's directory: _timing)
from _timing import timed
timed(dn.LoopNLP, "__init__", "symbolic build", T)
timed(dn.LoopNLP, "solver", "solver build (Jacobian and nlpsol)", T)
timed(ca, "nlpsol", "  of which casadi.nlpsol", T)
once = dn.solve_once
def counted(nlp, w0, params):
    t = time.perf_counter()
    try:
        return once(nlp, w0, params)
    finally:
        T["solve_once"] += time.perf_counter() - t
        st = nlp.solver().stats()
        T["IPOPT iterations"] += st["iter_count"]
        T["IPOPT solves (count)"] += 1
        T["  of which G and its Jacobian (CasADi timers)"] += st["t_wall_nlp_g"] + st["t_wall_nlp_jac_g"]
dn.solve_once = dp.solve_once = counted
drive = co.BeltDrive.from_toml(sys.argv[1])
xi = float(sys.argv[2])
t = time.perf_counter()
co.solve_drive(drive, xi=xi)
T["cold solve_drive"] = time.perf_counter() - t
T["IPOPT solves (time, no build)"] = T.pop("solve_once") - T["solver build (Jacobian and nlpsol)"]
T["rest"] = T["cold solve_drive"] - T["symbolic build"] - T["solver build (Jacobian and nlpsol)"] \
    - T["IPOPT solves (time, no build)"]
cold = dict(T)
t = time.perf_counter()
co.solve_drive(drive, xi=xi)
cold["second solve_drive (same process)"] = time.perf_counter() - t
print(json.dumps(cold))
"""

ORDER = ("cold solve_drive", "symbolic build", "solver build (Jacobian and nlpsol)", "  of which casadi.nlpsol",
         "IPOPT solves (time, no build)", "  of which G and its Jacobian (CasADi timers)", "rest",
         "second solve_drive (same process)", "IPOPT solves (count)", "IPOPT iterations")


def run(tree: str, xi: float) -> dict:
    env = dict(os.environ, PYTHONPATH=tree)
    out = subprocess.run([sys.executable, "-c", CHILD, os.path.join(tree, "examples", "drive.toml"), repr(xi),
                          os.path.dirname(os.path.abspath(__file__))],
                         env=env, cwd=tree, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5, help="fresh interpreters per tree (default 5)")
    ap.add_argument("--tree", action="append", help="a checkout of the package (default: this one)")
    ap.add_argument("--xi", default="1/12", help="bending stiffness (default 1/12)")
    a = ap.parse_args(argv)
    if a.runs < 1:
        raise SystemExit("--runs must be >= 1")
    trees = a.tree or [os.path.dirname(os.path.dirname(os.path.abspath(__file__)))]
    xi = float(Fraction(a.xi))
    rows = {t: [] for t in trees}
    for _ in range(a.runs):
        for t in trees:
            rows[t].append(run(t, xi))
    print(f"solve_drive(examples/drive.toml, xi={a.xi}): median (min-max) of {a.runs} fresh processes per tree, "
          "seconds")
    print(f"{'':46s}" + "".join(f"{os.path.basename(t.rstrip('/')):>26s}" for t in trees))
    for key in ORDER:
        cells = []
        for t in trees:
            v = [r.get(key, 0.0) for r in rows[t]]
            fmt = "{:.0f}" if "count" in key or "iterations" in key else "{:.3f}"
            cells.append(f"{fmt.format(statistics.median(v))} ({fmt.format(min(v))}-{fmt.format(max(v))})")
        print(f"{key:46s}" + "".join(f"{c:>26s}" for c in cells))


if __name__ == "__main__":
    main()
