"""Benchmark: the sign conditions as IPOPT inequality constraints against checked margins.

For the paper's scenes (d = 5: point and arc, sliding and static) and the steel belt, in one
process, side by side: ``solve(..., sign_conditions="margins")`` (the default: a square system,
margins checked afterwards) and ``sign_conditions="nlp"`` (the same equations with every sign
condition an inequality of the NLP). Cold solves with the error estimate, NLPs built beforehand
(build times reported apart); medians over repeats; answers compared.

Run: ``python bench/bench_sign_conditions.py [--repeats 7]``
"""
from __future__ import annotations

import argparse
import math
import statistics
import time

import capstan_ocp as co
from capstan_ocp.assembler import problem, route_problem
from capstan_ocp.regimes import route_regime

SCENES = {
    "point d=5 f0=2e-3": dict(f0=2e-3, d=5.0, mu=0.35),
    "arc d=5 f0=2e-2": dict(f0=2e-2, d=5.0, mu=0.35),
    "static arc d=5 f0=2e-2": dict(f0=2e-2, d=5.0, mu=0.0),
    "steel belt f0=1e-5": dict(f0=1e-5, d=250.0, mu=0.15, ell=3480.0),
}


def _median(fn, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def _built(sol, mode: str):
    """The NLP that solved ``sol`` on the default mesh: the one-pulley route's for a sliding scene
    (since 0.10), the cylinder's static half rod's (its margins form is the route's half rod)."""
    if sol.scene.static:
        return problem(sol.half.regime_name, co.Mesh(), sign_conditions=mode)
    return route_problem(route_regime((sol.regime,), (True,)), co.Mesh(), False, False, mode)


def main(repeats: int = 7):
    rows = []
    scenes = dict(SCENES)
    scenes["exactly at f0* (d=5)"] = dict(f0=co.transition_force(5.0, 0.35), d=5.0, mu=0.35)
    for name, sc in scenes.items():
        out = {}
        for mode in ("margins", "nlp"):
            first = co.solve(**sc, sign_conditions=mode)  # builds this mode's NLPs
            t, sol = _median(lambda m=mode, sc=sc: co.solve(**sc, sign_conditions=m), repeats)
            prob = _built(first, mode)
            out[mode] = dict(time=t, sol=sol, iters=sol.stats["iterations"], build=prob.build_time)
        a, b = out["margins"]["sol"], out["nlp"]["sol"]
        rows.append((name, out, abs(a.ratio / b.ratio - 1)))
    print(f"sign conditions in the NLP against checked margins, medians of {repeats} cold solves "
          f"(with error estimate), default mesh")
    print("| scene | margins (default) | sign conditions in the NLP | ratio | IPOPT iterations | "
          "same fl/f0 to | NLP build: margins / nlp |")
    print("|---|---|---|---|---|---|---|")
    for name, out, diff in rows:
        m, n = out["margins"], out["nlp"]
        print(f"| {name} | {1e3 * m['time']:.1f} ms | {1e3 * n['time']:.1f} ms | {n['time'] / m['time']:.1f}x "
              f"| {m['iters']} / {n['iters']} | {diff:.0e} | {1e3 * m['build']:.0f} / {1e3 * n['build']:.0f} ms |")
    # A load with no admissible equilibrium: each mode has to refuse it.
    for name, sc in (("refused: phi=240deg (self-contact)", dict(f0=2e-2, d=5.0, mu=0.35, phi=4 * math.pi / 3)),
                     ("refused: point forced at f0=2e-2", dict(f0=2e-2, d=5.0, mu=0.35, contact="point"))):
        t = {}
        for mode in ("margins", "nlp"):
            def refuse(m=mode, sc=sc):
                try:
                    co.solve(**sc, sign_conditions=m)
                except co.NoEquilibriumError:
                    return True
                return False
            refuse()
            t[mode], refused = _median(refuse, repeats)
            assert refused
        print(f"| {name} | {1e3 * t['margins']:.1f} ms | {1e3 * t['nlp']:.1f} ms | {t['nlp'] / t['margins']:.1f}x "
              f"| | both NoEquilibriumError | |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=7)
    main(ap.parse_args().repeats)
