"""Benchmark: where a one-pulley solve past half a turn spends its CPU time, start by start.

``co.solve(f0, 5, 0.35, phi=...)`` (xi = 1/12, ell = 40, stability and alternatives on) at the 12
loads of bench/bench_against_06.py, with ``time.process_time`` around each part of the search
(the functions of :mod:`capstan_ocp.route_starts` wrapped, nothing else changed): each start of
the selection (``select``, at the load or at a loading start), loading's continuation, the
transition problem, the arc at f0*, the transition branch, and the stability test; what each
ended in (an admissible solution, the failing margins of an inadmissible one, or the exception).
Every load is solved once before it is timed (the builds). CPU time, not wall time: the machine
is shared.

Run: ``PYTHONPATH=. python -P bench/bench_start_costs.py [phi in degrees, default 250]`` (bench/start_costs.md)
"""
from __future__ import annotations

import math
import sys
import time
import warnings

import numpy as np

import capstan_ocp as co
import capstan_ocp.route_starts as rst
import capstan_ocp.stability as stab
from capstan_ocp.errors import CapstanError

LOADS = np.geomspace(1e-4, 0.5, 12)
_rec: list = []
_load = {"f0": None}


def _wrap(mod, name, label):
    orig = getattr(mod, name)

    def timed(*a, **k):
        t, ended = time.process_time(), "?"
        try:
            r = orig(*a, **k)
            ended = ("None" if r is None else "admissible" if getattr(r, "admissible", True)
                     else "fails " + ", ".join(r.failing))
            return r
        except Exception as exc:
            ended = type(exc).__name__
            raise
        finally:
            _rec.append((label(a), 1e3 * (time.process_time() - t), ended))

    setattr(mod, name, timed)


def _select_label(a):
    kinds, f = a[1], a[2]
    where = "at the load" if abs(f / _load["f0"] - 1) < 1e-12 else f"loading start f0 = {f:.3g}"
    return f"select {'+'.join(kinds)}, {where}"


def main() -> None:
    phi = math.radians(float(sys.argv[1]) if len(sys.argv) > 1 else 250.0)
    warnings.simplefilter("ignore")
    _wrap(rst, "select", _select_label)
    _wrap(rst, "continued", lambda a: f"loading's continuation from {a[1].f0:.3g}")
    _wrap(rst, "at_transition", lambda a: "transition problem")
    _wrap(rst, "_at_the_transition_in", lambda a: "the branch's regime at f0*")
    _wrap(rst, "followed", lambda a: f"transition branch ({'+'.join(a[2])})")
    _wrap(stab, "stability_of", lambda a: "stability test")

    def once(f0):
        _load["f0"] = f0
        _rec.clear()
        t = time.process_time()
        try:
            sol = co.solve(f0, 5.0, 0.35, phi=phi)
            answer = f"{sol.regime}, fl/f0 = {sol.ratio:.6g}"
        except CapstanError as exc:
            answer = type(exc).__name__
        return 1e3 * (time.process_time() - t), answer, list(_rec)

    for f0 in LOADS:
        once(float(f0))  # the builds
    totals = []
    for f0 in LOADS:
        total, answer, parts = once(float(f0))
        totals.append(total)
        print(f"\nf0 = {f0:.3g}: {total:.0f} ms CPU, {answer}")
        for label, ms, ended in parts:
            print(f"  {ms:7.1f} ms  {label}: {ended}")
        print(f"  {total - sum(ms for _, ms, _ in parts):7.1f} ms  the rest (string route, error estimate, words)")
    print(f"\nmedian {np.median(totals):.0f} ms, worst {max(totals):.0f} ms CPU")


if __name__ == "__main__":
    main()
