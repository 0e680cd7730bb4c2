"""The fit of mu: recovery from noise-free data, and the statistics of the estimate under 1% noise.

Data made by the model (d = 5, mu = 0.35, 8 loads from 1e-3 to 5e-2, across f0*), then fitted
with ``fit_friction``: noise-free, and with seeded 1% log-normal noise over 20 seeds; the classic
estimate ln(fl/f0)/pi of the same data beside it.

Run: ``python bench/fit_statistics.py [--seeds 20]``
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import capstan_ocp as co
from capstan_ocp.fit import fit_friction


def main(seeds: int = 20):
    f0s = np.geomspace(1e-3, 5e-2, 8)
    fl = np.array([s.fl for s in co.sweep(f0s, 5.0, 0.35, error=False)])
    t = time.perf_counter()
    exact = fit_friction(f0s, fl, 5.0)
    print(f"noise-free: mu = {exact.mu:.15f} (error {abs(exact.mu - 0.35):.1e}), regimes {exact.regimes}, "
          f"{exact.rounds} rounds, {time.perf_counter() - t:.2f} s")
    mus, ses, classic, times = [], [], [], []
    for seed in range(seeds):
        noisy = fl * np.exp(0.01 * np.random.default_rng(seed).standard_normal(f0s.size))
        t = time.perf_counter()
        res = fit_friction(f0s, noisy, 5.0)
        times.append(time.perf_counter() - t)
        mus.append(res.mu)
        ses.append(res.se)
        classic.append(np.median(res.mu_classic))
    mus, ses = np.array(mus), np.array(ses)
    print(f"1% noise, {seeds} seeds: mean mu {mus.mean():.4f}, scatter {mus.std(ddof=1):.4f}, "
          f"mean standard error {ses.mean():.4f} (ratio {ses.mean() / mus.std(ddof=1):.2f}); "
          f"within 2 se: {np.mean(np.abs(mus - 0.35) < 2 * ses):.0%}; classic median estimate "
          f"{np.mean(classic):.3f}; median time per fit {statistics.median(times):.2f} s")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    main(ap.parse_args().seeds)
