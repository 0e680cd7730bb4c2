"""The contact-agnostic speed ratio against the mesh's phase, the mesh and the friction law's delta.

On tests/test_whole_drive.py's two-pulley drive, for each mesh n, regularisation delta (units of
T0) and phase ``shift = i / S``: whole_drive's speed ratio minus solve_drive's, and on each
pulley's touch-down (the contact's intervals from its first to two past its largest p2) the
largest ``|p1| / (mu p2)`` and ``|slide| / delta`` on the spike's heavy intervals (p2 h at least
a quarter of the largest) and on its light ones (below that, above 1e-6 EA), and the mean offset
over the phases. One process, one solve at a time (docs/drives.md, "The contact-agnostic check")::

    python bench/whole_drive_phase.py --n 640 1280 --delta 0.1 0.02 --shifts 8
"""
import argparse
import time

import numpy as np

import capstan_ocp as co
from capstan_ocp.drive_bending import solve_drive
from capstan_ocp.whole_drive import whole_drive
from capstan_ocp.whole_rod import _touching

T0 = 1e-3


def two_pulley():
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=2e-2)],
                        pretension=T0)


def spike(wd, j):
    """Largest |p1| / (mu p2) and |slide| / delta on the heavy and light intervals of pulley j's touch-down."""
    q, h = wd.drive.pulleys[j], wd.length / (wd.s.size - 1)
    on = np.flatnonzero(_touching(wd.gap[:, j], wd.p2[:, j], q.d, T0))
    k = np.arange(on[0], on[int(np.argmax(wd.p2[on[:12], j]))] + 3)
    lam = h * wd.p2[k, j]
    frac, v = np.abs(wd.p1[k, j] / (q.mu * wd.p2[k, j])), np.abs(wd.slide[k, j] / wd.delta)
    heavy, light = lam >= 0.25 * lam.max(), (lam < 0.25 * lam.max()) & (lam > 1e-6)
    pick = lambda a, m: float(a[m].max()) if m.any() else 0.0
    return pick(frac, heavy), pick(v, heavy), pick(frac, light), pick(v, light)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[640, 1280])
    ap.add_argument("--delta", type=float, nargs="+", default=[0.1])
    ap.add_argument("--shifts", type=int, default=8)
    args = ap.parse_args()
    sol = solve_drive(two_pulley(), xi=1 / 12, limit=False)
    print(f"solve_drive: speed ratio {sol.speed_ratio[1]:.10f}, creep {sol.creep[1]:.4e}")
    for delta in args.delta:
        for n in args.n:
            offs = []
            for i in range(args.shifts):
                t = time.perf_counter()
                wd = whole_drive(two_pulley(), n=n, start=sol, shift=i / args.shifts, delta=delta)
                dt = time.perf_counter() - t
                offs.append(wd.speed_ratio[1] - sol.speed_ratio[1])
                sp = "  ".join("pulley %d %.3f %.2f | %.3f %.2f" % ((j,) + spike(wd, j)) for j in range(2))
                print(f"delta {delta:g} n {n} shift {i}/{args.shifts}: offset {offs[-1] * 1e6:+.3f}e-6 "
                      f"({dt:.1f} s)  heavy |p1|/mu p2, slide/delta | light: {sp}", flush=True)
            offs = np.array(offs) * 1e6
            print(f"delta {delta:g} n {n}: mean of {args.shifts} {offs.mean():+.3f}e-6, of the {args.shifts // 2} "
                  f"even {offs[::2].mean():+.3f}e-6, spread {np.ptp(offs):.2f}e-6", flush=True)


if __name__ == "__main__":
    main()
