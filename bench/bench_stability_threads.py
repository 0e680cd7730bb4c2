"""The stability test's dense algebra with OpenBLAS's threads against one thread (second_variation.one_blas_thread).

    python bench/bench_stability_threads.py [--repeats 6]

Interleaved in one process, medians; run it on an idle machine and beside other work (e.g. a
second copy of itself, or pytest -n 2) to see what the threads cost when the cores are busy.
"""
import argparse
import contextlib
import math
import os
import statistics as st
import time
import warnings

import capstan_ocp as co
from capstan_ocp import second_variation as V
from capstan_ocp import stability as S

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--repeats", type=int, default=6)
args = parser.parse_args()
warnings.simplefilter("ignore")
sol = co.solve(1e-3, 5, 0.35, phi=math.radians(250), stability=False)
scoped = V.one_blas_thread
T = {0: [], 1: []}
for rep in range(args.repeats):
    for flag in ((0, 1) if rep % 2 else (1, 0)):
        V.one_blas_thread = scoped if flag else contextlib.nullcontext
        t = time.perf_counter()
        report = S.stability_of(sol)
        T[flag].append(time.perf_counter() - t)
V.one_blas_thread = scoped
print(f"stability_of, phi = 250 deg, f0 = 1e-3, {S.SEGMENTS} segments, load average {os.getloadavg()[0]:.2f}, "
      f"median of {args.repeats}:")
print(f"  OpenBLAS threads: {st.median(T[0]) * 1e3:.0f} ms;  one thread: {st.median(T[1]) * 1e3:.0f} ms "
      f"(ratio {st.median(T[0]) / st.median(T[1]):.2f}); stable = {report.stable}")
