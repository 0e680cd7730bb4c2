"""Benchmark: one evaluation of a regime's output function and one Newton call, ordinary against buffer.

``Function.buffer`` binds numpy arrays to a CasADi function's inputs and outputs, so a call does
no DM conversion. Measured side by side on the sliding arc regime, Mesh(8, 16, 5) (496 unknowns),
at a converged solution; medians over repeats.

Run: ``python bench/bench_evaluation.py``
"""
from __future__ import annotations

import statistics
import timeit

import numpy as np

import capstan_ocp as co
from capstan_ocp.assembler import _Evaluator, problem


def _per_call(fn, number=2000, repeats=7):
    return 1e6 * statistics.median(timeit.repeat(fn, number=number, repeat=repeats)) / number


def main():
    mesh = co.Mesh(8, 16, 5)
    sol = co.solve(2e-2, 5.0, 0.35, mesh=mesh, error=False)
    prob = problem("sliding_arc", mesh)
    w, p = sol.w.copy(), sol.params.copy()
    outputs = _Evaluator(prob.outputs)
    newton = _Evaluator(prob.newton)
    rows = [("output function", _per_call(lambda: np.asarray(prob.outputs(w, p)).ravel()), _per_call(lambda: outputs(w, p))),
            ("Newton from the solution (1 iteration)", _per_call(lambda: np.asarray(prob.newton(w, p)).ravel(), 300),
             _per_call(lambda: newton(w, p), 300))]
    print(f"sliding arc, {mesh}, {prob.n_eq} unknowns; medians of 7 repeats")
    print("| call | ordinary call + numpy conversion | buffer |")
    print("|---|---|---|")
    for name, a, b in rows:
        print(f"| {name} | {a:.0f} us | {b:.0f} us |")


if __name__ == "__main__":
    main()
