"""Instructions a warm sweep point executes, counted by valgrind: two trees compared on any host.

Wall times on a shared host move with its neighbours (bench_speed.py's loop of 10^7 Python additions
took 0.35 s in release 0.17's table run, and 0.7 to 2.4 s with nothing else running in later
sessions, minute to minute). The
number of instructions a piece of work executes does not: it is the same on a quiet host and a
busy one, run alone or beside another (two runs of one tree, from one environment, gave the same
counts to the instruction, release 0.19). It can change with the CPU's features and the libraries'
builds (glibc, numpy and OpenBLAS choose their loops by the CPU), and by a fraction of a percent
with the paths the work reads (another virtual environment gave an output function 0.15% more),
so compare trees within one run. This bench counts them with valgrind's callgrind, for the
same work in each tree, so that two trees compare to a fraction of a percent on any host. It is a
measure of work, not of time: an instruction that misses the cache costs more than one that hits,
so a ratio of instructions is what a ratio of times would be only where the two trees' work is
alike (here: the same solver, the same arrays, the Python around it rearranged).

What is counted (``--toggle-collect``): only the instructions executed inside one call of the C
library's ``qsort``, whose single comparison is a Python callback that runs the measured work; the
imports, the builds and the warm-up before it are not counted. For each tree, two processes, each
``python -P`` from an empty directory with ``PYTHONPATH`` the tree and ``PYTHONHASHSEED=0``:

* **line**: ``--sweeps`` sweeps of the Fig. 15 line (100 loads in ``np.geomspace(1e-4, 1e-1)``,
  d = 5, mu = 0.35, ``error=False``), after one sweep of it uncounted;
* **first**: as many sweeps of its first load alone (each point of a sweep's first is a cold solve),
  after the same warm-up sweep.

A warm point is then ``(I_line - I_first) / (sweeps * 99)`` instructions: the mean over the 99
later points of a sweep (their continuation steps, the transition load located between two of
them, and the sweep's bookkeeping for them), and a cold solve of the first load, with a one-point
sweep's bookkeeping, ``I_first / sweeps``. The warm point of ``bench_speed.py`` and
``warm_start.py`` is the median of the points' ``stats["wall_time"]``, 0.8 to 0.9 times their mean
on this line, compiled (the points that regrade their mesh, or take a second factorisation, are
the slower ones); the sum of the points' wall times is 97% of the sweep's less a one-point sweep's
(three sweeps timed in one process, release 0.19). With ``--compiled CACHE``
each process runs with compiled evaluation (``CAPSTAN_OCP_COMPILE=1``) from that cache (fill it
first: a function missing from it compiles in the uncounted warm-up, but under valgrind, slowly).

``--simulate`` adds callgrind's cache and branch simulation, and KCachegrind's cycle estimate
(:data:`CYCLES`): closer to a time where one tree runs more C and the other more Python, the
interpreter missing more of its branches for each instruction. Still an estimate of a model
machine's, not a time.

Each tree takes two processes (``--step``: four, one a part and one calling nothing; ``--first``:
one). Each process takes minutes (valgrind runs the imports and the warm-up 30 to 60 times slower than
Python does); ``--jobs`` of them run at once (the counts do not depend on it).

``--step`` counts instead the parts of one Newton step on the default mesh's arc regime at f0 =
0.02, d = 5, mu = 0.35: the residual with its Jacobian, the linear solve (the sparse LU's
refactorisation and solve where compiled evaluation is on, else CasADi's QR) and the output
function, each called ``100 * sweeps`` times from Python, less a loop that calls nothing.

``--first`` counts ``import capstan_ocp`` and the first ``co.solve(0.02, 5, 0.35)`` of a fresh
interpreter, after ``import casadi, numpy``, with the tree's bytecode written by a run before
(into a directory of its own: ``PYTHONPYCACHEPREFIX``), as an installed package runs.

Run: ``python bench/instructions.py --tree DIR --tree DIR [--compiled CACHE] [--sweeps 3] [--jobs 2]
[--simulate] [--step | --first]``
(needs ``valgrind`` on the PATH).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

#: What each child runs first: ``inside(work)`` runs ``work()`` as the one comparison of a
#: ``qsort`` of two ints, so that ``--toggle-collect=qsort*`` counts it and nothing else.
INSIDE = """
import ctypes, ctypes.util
def inside(work):
    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    done = []
    def compare(a, b):
        if not done:
            done.append(work())
        return 0
    keep = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p)(compare)
    libc.qsort((ctypes.c_int * 2)(0, 1), 2, ctypes.sizeof(ctypes.c_int), keep)
    return done[0]
"""

CHILD = INSIDE + """
import json, sys, warnings
import numpy as np
import capstan_ocp as co
warnings.simplefilter("ignore")
what, sweeps = sys.argv[1], int(sys.argv[2])
F0S = np.geomspace(1e-4, 1e-1, 100)
co.sweep(F0S, 5.0, 0.35, error=False)  # (uncounted: the builds, the caches)
loads = F0S if what == "line" else F0S[:1]
last = inside(lambda: [co.sweep(loads, 5.0, 0.35, error=False) for _ in range(sweeps)])[-1]
print(json.dumps({"version": co.__version__, "points": len(last.solutions),
                  "fl": [None if s is None else s.fl for s in last.solutions]}))
"""


#: KCachegrind's cycle estimate from callgrind's simulated events: an instruction a cycle, a
#: first-level miss or a mispredicted branch 10 more, a last-level miss 100 more.
CYCLES = {"Ir": 1, "I1mr": 10, "D1mr": 10, "D1mw": 10, "Bcm": 10, "Bim": 10, "ILmr": 100, "DLmr": 100, "DLmw": 100}

#: ``--step``: one part of a Newton step on the default mesh's arc regime (656 unknowns), called
#: ``sweeps * 100`` times inside the counted callback, against the same loop calling nothing.
CHILD_STEP = INSIDE + """
import json, sys, warnings
import capstan_ocp as co
from capstan_ocp.assembler import route_problem
warnings.simplefilter("ignore")
what, calls = sys.argv[1], 100 * int(sys.argv[2])
s = co.solve(0.02, 5.0, 0.35)
prob = route_problem(s.nlp_regime, s.mesh, False, s.extensible)
prob.solve(s.params, s.w, "newton")
newton = prob.newton_loop
newton.x[:] = s.w
newton.p[:] = s.params
newton._gj.call()
part = {"residual and Jacobian": newton._gj.call,
        "linear solve": (lambda: newton._qr.call()) if newton.lu is None else newton.lu.solve,
        "output function": lambda: prob.evaluate(s.w, s.params),
        "nothing": lambda: None}[what]
part()
def calling():
    for _ in range(calls):
        part()
inside(calling)
print(json.dumps({"version": co.__version__, "calls": calls, "lu": newton.lu is not None}))
"""
STEP_PARTS = ("residual and Jacobian", "linear solve", "output function")

#: ``--first``: ``import capstan_ocp`` and the first ``co.solve(0.02, 5, 0.35)`` of a fresh
#: interpreter, after ``import casadi, numpy`` (as bench_speed.py's row), with the bytecode cached.
CHILD_FIRST = INSIDE + """
import json, sys, warnings
import casadi, numpy
def first():
    import capstan_ocp as co
    return co, co.solve(0.02, 5.0, 0.35)
co, s = inside(first)
print(json.dumps({"version": co.__version__, "fl": s.fl}))
"""


def count(tree: str, what: str, sweeps: int, cache: str | None, empty: str, simulate: bool, child: str = CHILD) -> dict:
    """One process under callgrind: its counted instructions (and with ``simulate`` the cycle
    estimate, :data:`CYCLES`), and what the child printed."""
    env = dict(os.environ, PYTHONPATH=os.path.abspath(tree), PYTHONHASHSEED="0")
    for k in ("CAPSTAN_OCP_COMPILE", "CAPSTAN_OCP_CACHE"):  # (compiled only with --compiled, whatever the shell says)
        env.pop(k, None)
    if cache:
        env.update(CAPSTAN_OCP_COMPILE="1", CAPSTAN_OCP_CACHE=os.path.abspath(cache))
    # (names of one length from run to run: a path's length changes what the work executes)
    tag = hashlib.sha1(f"{os.path.abspath(tree)}\0{what}".encode()).hexdigest()[:16]
    out_file = os.path.join(empty, f"callgrind.{tag}.out")
    if child is CHILD_FIRST:  # (the tree's bytecode written once, in a directory of its own, then read)
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = os.path.join(empty, f"pycache.{tag}")
        subprocess.run([sys.executable, "-P", "-c", child, what, str(sweeps)], env=env, cwd=empty,
                       capture_output=True, check=True)
    sim = ["--cache-sim=yes", "--branch-sim=yes"] if simulate else []
    cmd = ["valgrind", "--tool=callgrind", "--toggle-collect=qsort*", *sim, f"--callgrind-out-file={out_file}",
           sys.executable, "-P", "-c", child, what, str(sweeps)]
    run = subprocess.run(cmd, env=env, cwd=empty, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"{tree} ({what}): valgrind exited {run.returncode}: {run.stderr[-2000:]}")
    with open(out_file) as fh:
        text = fh.read()
    events = re.search(r"^events: (.+)$", text, re.M).group(1).split()
    totals = dict(zip(events, map(int, re.search(r"^summary: (.+)$", text, re.M).group(1).split())))
    cycles = sum(w * totals.get(e, 0) for e, w in CYCLES.items()) if simulate else None
    return {"instructions": totals["Ir"], "cycles": cycles, **json.loads(run.stdout.strip().splitlines()[-1])}


def main() -> None:
    ap = argparse.ArgumentParser(description="Instructions a warm sweep point executes (valgrind), trees compared "
                                             "on any host; or a Newton step's parts (--step), or the first solve "
                                             "(--first). See this file's docstring.")
    ap.add_argument("--tree", action="append", required=True, metavar="DIR",
                    help="a source tree to count (twice or more to compare: each over the first)")
    ap.add_argument("--sweeps", type=int, default=3,
                    help="counted sweeps of the line in each process (two processes a tree); with --step, "
                         "100 times this many calls of each part (four processes a tree); --first ignores it "
                         "(one process a tree)")
    ap.add_argument("--compiled", metavar="CACHE", help="with compiled evaluation from this (filled) cache")
    ap.add_argument("--jobs", type=int, default=2, help="processes under valgrind at once")
    ap.add_argument("--step", action="store_true",
                    help="the parts of a Newton step instead, each called 100 * --sweeps times")
    ap.add_argument("--first", action="store_true",
                    help="import capstan_ocp and the first solve of a fresh interpreter instead")
    ap.add_argument("--simulate", action="store_true",
                    help="simulate the caches and branches too (about twice as slow): the cycle estimate")
    args = ap.parse_args()
    if shutil.which("valgrind") is None:
        ap.error("valgrind is not on the PATH")
    if args.sweeps < 1 or args.jobs < 1:
        ap.error("--sweeps and --jobs must be at least 1")
    mode = f"compiled evaluation ({args.compiled})" if args.compiled else "CasADi's evaluation (the default)"
    if args.step:
        step(args, mode)
        return
    if args.first:
        first_solve(args, mode)
        return
    with tempfile.TemporaryDirectory() as empty, ThreadPoolExecutor(args.jobs) as pool:
        jobs = {(t, w): pool.submit(count, t, w, args.sweeps, args.compiled, empty, args.simulate)
                for t in args.tree for w in ("line", "first")}
        got = {k: f.result() for k, f in jobs.items()}
    print(f"The Fig. 15 line (100 loads, d = 5, mu = 0.35), {args.sweeps} counted sweeps a process, {mode}:\n")
    kinds = ("instructions", "cycles") if args.simulate else ("instructions",)
    print("| tree (version) | " + " | ".join(f"a warm point ({k}) | a one-point sweep ({k})" for k in kinds)
          + " | over the first tree |")
    print("|---|" + "---|---|" * len(kinds) + "---|")
    base = None
    for t in args.tree:
        line, first = got[t, "line"], got[t, "first"]
        per = {k: ((line[k] - first[k]) / (args.sweeps * (line["points"] - 1)), first[k] / args.sweeps) for k in kinds}
        base = base or (per, line["fl"])
        same = "the same fl" if line["fl"] == base[1] else (
            f"fl/fl differs by {max(abs(a / b - 1) for a, b in zip(line['fl'], base[1]) if a and b):.1e}")
        ratios = "; ".join(f"{k}: warm {per[k][0] / base[0][k][0]:.4f}, cold {per[k][1] / base[0][k][1]:.4f}"
                           for k in kinds)
        print(f"| {t} ({line['version']}) | " + " | ".join(f"{per[k][0]:,.0f} | {per[k][1]:,.0f}" for k in kinds)
              + f" | {ratios}; {same} |")


def step(args, mode: str) -> None:
    """``--step``: each part of a Newton step's instructions a call, tree by tree."""
    parts = (*STEP_PARTS, "nothing")
    with tempfile.TemporaryDirectory() as empty, ThreadPoolExecutor(args.jobs) as pool:
        jobs = {(t, w): pool.submit(count, t, w, args.sweeps, args.compiled, empty, args.simulate, CHILD_STEP)
                for t in args.tree for w in parts}
        got = {k: f.result() for k, f in jobs.items()}
    kinds = ("instructions", "cycles") if args.simulate else ("instructions",)
    print(f"A Newton step's parts on the default mesh's arc regime (656 unknowns), {mode}, each a call "
          f"(less the loop's own, calling nothing):\n")
    print("| tree (version) | factorisation | " + " | ".join(f"{p} ({k})" for p in STEP_PARTS for k in kinds) + " |")
    print("|---|---|" + "---|" * (len(STEP_PARTS) * len(kinds)))
    for t in args.tree:
        none = got[t, "nothing"]
        cells = [f"{(got[t, p][k] - none[k]) / none['calls']:,.0f}" for p in STEP_PARTS for k in kinds]
        lu = "the sparse LU" if got[t, STEP_PARTS[0]]["lu"] else "CasADi's QR"
        print(f"| {t} ({none['version']}) | {lu} | " + " | ".join(cells) + " |")



def first_solve(args, mode: str) -> None:
    """``--first``: the instructions of ``import capstan_ocp`` and the first solve, tree by tree."""
    with tempfile.TemporaryDirectory() as empty, ThreadPoolExecutor(args.jobs) as pool:
        jobs = {t: pool.submit(count, t, "first", 1, args.compiled, empty, args.simulate, CHILD_FIRST)
                for t in args.tree}
        got = {t: f.result() for t, f in jobs.items()}
    kinds = ("instructions", "cycles") if args.simulate else ("instructions",)
    print(f"import capstan_ocp and the first co.solve(0.02, 5, 0.35), after import casadi, numpy, the bytecode "
          f"cached, {mode}:\n")
    print("| tree (version) | " + " | ".join(kinds) + " | over the first tree | fl |")
    print("|---|" + "---|" * (len(kinds) + 2))
    base = got[args.tree[0]]
    for t in args.tree:
        g = got[t]
        ratio = ", ".join(f"{k} {g[k] / base[k]:.4f}" for k in kinds)
        print(f"| {t} ({g['version']}) | " + " | ".join(f"{g[k]:,}" for k in kinds) + f" | {ratio} | {g['fl']!r} |")


if __name__ == "__main__":
    main()
