"""Benchmark: a lone pulley's cold start from the elastica tails against the start it replaced.

Below its estimated transition load a one-pulley route now starts from the elastica tails of a
point contact (``route_paths.tail_path``, through ``route_starts._from_tails``). Before 0.8 it
followed the branch down from the transition load, located directly (``_from_transitions``),
or started from the string route. Both are timed here in one process, in turns: the old start
is this tree with ``_from_tails`` switched off. The answers are the same (fl/f0 to 1e-9);
each row's median is over ``--repeats`` rounds, after one solve of every load for the builds.

Run: ``python bench/bench_tail_start.py [--repeats 5]``
"""
from __future__ import annotations

import argparse
import math
import statistics
import time
import warnings

import capstan_ocp as co
from capstan_ocp import route_starts

CASES = [(phi, f0) for phi in (math.pi, math.pi / 2, math.radians(30), math.radians(170))
         for f0 in (1e-4, 3e-4, 1e-3, 3e-3, 0.01, 0.02, 0.1, 0.5)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    tails = route_starts._from_tails

    def run(new: bool, phi: float, f0: float):
        route_starts._from_tails = tails if new else (lambda *a, **k: None)
        t = time.perf_counter()
        sol = co.solve_route(f0, co.Route.single(5.0, 0.35, phi), ell=40.0, stability=False)
        return time.perf_counter() - t, sol

    for phi, f0 in CASES:  # the builds
        run(False, phi, f0)
        run(True, phi, f0)
    times: dict = {}
    for r in range(args.repeats):
        for phi, f0 in CASES:
            for new in ((False, True) if r % 2 else (True, False)):
                times.setdefault((phi, f0, new), []).append(run(new, phi, f0)[0])
    route_starts._from_tails = tails
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"one-pulley route, d = 5, mu = 0.35, ell = 40, ms, median of {args.repeats}")
    print("| phi (deg) | f0 | before (transition branch or string route) | elastica tails | ratio | start |")
    print("|---|---|---|---|---|---|")
    for phi, f0 in CASES:
        a, b = med[(phi, f0, False)], med[(phi, f0, True)]
        _, old = run(False, phi, f0)
        _, sol = run(True, phi, f0)
        assert sol.regime == old.regime and abs(sol.ratio / old.ratio - 1) < 1e-9, (phi, f0)
        print(f"| {math.degrees(phi):.0f} | {f0:g} | {a * 1e3:.1f} | {b * 1e3:.1f} | {b / a:.2f} | "
              f"{sol.stats['start']} |")
    route_starts._from_tails = tails
    for new in (False, True):
        vals = [med[(p, f, new)] for p, f in CASES]
        print(f"{'tails' if new else 'before'}: median {statistics.median(vals) * 1e3:.1f} ms, "
              f"worst {max(vals) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
