"""Benchmark: a one-pulley solve of this tree against release 0.6's cylinder path, side by side.

Issue 24's bar: one driver for every scene may not make the cylinder slower. The baseline is
release 0.6's own selection for one cylinder (``solver._by_the_cylinder`` with the route's
solve kept out, as 0.9's ``bench/bench_one_code_path.py`` called it), run from a checkout of 0.6
(``git worktree add --detach /tmp/v06 f4432c8``). This tree's ``co.solve`` is timed twice: with
the stability rule (the default; 0.6 had none) and with ``stability=False`` (the same work as
0.6's). Both include the error estimate.

Each tree runs in its own interpreter (``python -P``, so the tree is the one on ``PYTHONPATH``),
which first solves every load once (the builds), then times each load; the interpreters take
turns, ``--rounds`` times, and each load's time is the median over the rounds.

Run: ``python bench/bench_against_06.py --baseline /tmp/v06 [--rounds 3]``
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent

WORKER = r'''
import json, math, sys, time, warnings
import numpy as np
import capstan_ocp as co
from capstan_ocp.errors import CapstanError
warnings.simplefilter("ignore")
kind = sys.argv[1]
PHIS = {"180": math.pi, "90": math.pi / 2, "200": 200 * math.pi / 180, "250": 250 * math.pi / 180}
LOADS = np.geomspace(1e-4, 0.5, 12)
if kind == "0.6":
    from capstan_ocp.scene import Scene
    from capstan_ocp.solver import DEFAULT_MESH, _by_the_cylinder
    def run(f0, phi):
        scene = Scene(f0, 5.0, 0.35, 1 / 12, 40.0, phi, False)
        return _by_the_cylinder(scene, DEFAULT_MESH, None, None, True, None, "auto", "margins", CapstanError("-"))
else:
    stability = kind == "new"
    def run(f0, phi):
        return co.solve(f0, 5.0, 0.35, phi=phi, stability=stability)
def once(f0, phi):
    t = time.perf_counter()
    try:
        sol = run(f0, phi)
        out = [sol.regime, sol.ratio]
    except CapstanError as exc:
        out = [type(exc).__name__, None]
    return time.perf_counter() - t, out
for name, phi in PHIS.items():
    for f0 in LOADS:
        once(float(f0), phi)  # the builds
res = {}
for name, phi in PHIS.items():
    for f0 in LOADS:
        res[f"{name} {f0:.3g}"] = once(float(f0), phi)
print(json.dumps(res))
'''


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", required=True, help="a checkout of release 0.6 (f4432c8)")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    trees = {"0.6": Path(args.baseline).resolve(), "new": HERE, "new, stability=False": HERE}
    kinds = {"0.6": "0.6", "new": "new", "new, stability=False": "nostab"}
    times = {k: {} for k in trees}
    answers = {}
    with tempfile.TemporaryDirectory() as empty:
        for r in range(args.rounds):
            order = list(trees) if r % 2 == 0 else list(trees)[::-1]
            for k in order:
                env = dict(os.environ, PYTHONPATH=str(trees[k]), MPLBACKEND="Agg")
                out = subprocess.run([sys.executable, "-P", "-c", WORKER, kinds[k]], env=env, cwd=empty,
                                     capture_output=True, text=True, check=True).stdout
                for key, (t, ans) in json.loads(out).items():
                    times[k].setdefault(key, []).append(t)
                    answers.setdefault(key, {})[k] = ans
    med = {k: {key: statistics.median(v) for key, v in times[k].items()} for k in trees}
    print(f"one-pulley solve (d = 5, mu = 0.35), ms, median of {args.rounds} rounds; ratio new / 0.6")
    print(f"| scene | f0 | 0.6 cylinder | new | new, stability=False | ratio | ratio (no stability) | answers |")
    print("|---|---|---|---|---|---|---|---|")
    for key in med["0.6"]:
        phi, f0 = key.split()
        a, b, c = (med[k][key] * 1e3 for k in trees)
        ans = answers[key]
        same = ("same" if ans["0.6"][0] == ans["new"][0] and (ans["0.6"][1] is None or abs(ans["new"][1] /
                ans["0.6"][1] - 1) < 1e-9) else f"0.6 {ans['0.6'][0]} {ans['0.6'][1]}, new {ans['new'][0]} "
                f"{ans['new'][1]}")
        print(f"| phi = {phi} deg | {f0} | {a:.1f} | {b:.1f} | {c:.1f} | {b / a:.2f} | {c / a:.2f} | {same} |")
    for phi in ("180", "90", "200", "250"):
        keys = [k for k in med["0.6"] if k.startswith(phi + " ")]
        for k in trees:
            vals = [med[k][key] for key in keys]
            print(f"phi = {phi} deg, {k}: median {statistics.median(vals) * 1e3:.1f} ms, worst {max(vals) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
