"""Benchmark: co.solve as a one-pulley route against the cylinder's own selection, side by side.

Since release 0.6 a sliding ``co.solve`` (regime selected, from cold, the default solvers) is
the one-pulley route's solve (:func:`capstan_ocp.solve_route`) carried to the cylinder's
parameters. The cylinder's own selection (f0*-ordered regimes, IPOPT on the 8/16 mesh then
Newton on the default one) still serves the static scene, ``method="ipopt"`` and the other
options; here it is called directly (``cylinder_select.by_the_cylinder``) on the same loads in the same
process. Both include the error estimate. Per load: the median wall time over repeats of each,
their ratio, and the difference of their fl/f0.

Run: ``python bench/bench_one_code_path.py [--repeats 5]``
"""
from __future__ import annotations

import argparse
import math
import statistics
import time
import warnings

import numpy as np

import capstan_ocp as co
from capstan_ocp.cylinder_select import by_the_cylinder
from capstan_ocp.errors import CapstanError
from capstan_ocp.regime_solve import DEFAULT_MESH
from capstan_ocp.scene import Scene

SCENES = {"phi = 180 deg": math.pi, "phi = 90 deg": math.pi / 2, "phi = 250 deg": 250 * math.pi / 180}
LOADS = np.geomspace(1e-4, 0.5, 12)


def _cylinder(f0, phi):
    scene = Scene(f0, 5.0, 0.35, 1 / 12, 40.0, phi, False)
    # route_failure set: the cylinder's selection alone, as before release 0.6 (no route asked)
    return by_the_cylinder(scene, DEFAULT_MESH, None, None, True, None, "auto", "margins", CapstanError("-"))


def _timed(fn, repeats):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        try:
            out = fn()
        except CapstanError as exc:
            out = exc
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    co.solve(0.02, 5.0, 0.35), _cylinder(0.02, math.pi)  # build the NLPs before timing
    print("| scene | f0 | route (ms) | cylinder (ms) | ratio | fl/f0 difference |")
    print("|---|---|---|---|---|---|")
    ratios = []
    for name, phi in SCENES.items():
        for f0 in LOADS:
            a_t, a = _timed(lambda: co.solve(float(f0), 5.0, 0.35, phi=phi), args.repeats)
            b_t, b = _timed(lambda: _cylinder(float(f0), phi), args.repeats)
            if isinstance(a, CapstanError) or isinstance(b, CapstanError):
                diff = f"{type(a).__name__ if isinstance(a, CapstanError) else 'solved'} / " \
                       f"{type(b).__name__ if isinstance(b, CapstanError) else 'solved'}"
            else:
                diff = f"{abs(a.ratio / b.ratio - 1):.1e}"
            ratios.append(a_t / b_t)
            print(f"| {name} | {f0:.3g} | {1e3 * a_t:.1f} | {1e3 * b_t:.1f} | {a_t / b_t:.2f} | {diff} |", flush=True)
    print(f"\nmedian ratio route / cylinder over {len(ratios)} loads: {statistics.median(ratios):.2f} "
          f"(worst {max(ratios):.2f}, best {min(ratios):.2f})")


if __name__ == "__main__":
    main()
