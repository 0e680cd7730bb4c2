"""What the contact-agnostic whole-rod check finds where the regimes refuse a load.

For each scene: the regimes' verdict (capstan_ocp.solve), then capstan_ocp.whole_rod from the
string's shape: its contact set (how many separate contacts), fl/f0, and the closest approach of
the rod's distant parts (its own self-contact margin, which the whole rod does not model either).

Run: ``python bench/whole_rod_on_refusals.py``
"""
from __future__ import annotations

import math
import time

import numpy as np

import capstan_ocp as co
from capstan_ocp.margins import self_contact_margin
from capstan_ocp.whole_rod import whole_rod

SCENES = [
    ("load lines at 240 degrees", 2e-2, 5.0, 0.35, dict(phi=math.radians(240))),
    ("load lines at 300 degrees", 1e-3, 5.0, 0.35, dict(phi=math.radians(300))),
    ("below the pole of the point branch", 5e-5, 5.0, 0.35, {}),
]


def _contacts(rod) -> int:
    """Separate runs of intervals in contact, merging gaps shorter than a thickness."""
    idx = np.flatnonzero(rod.contact)
    if idx.size == 0:
        return 0
    h = rod.s[1] - rod.s[0]
    return 1 + int(np.sum(np.diff(idx) * h > 1.0))


def main():
    for name, f0, d, mu, kw in SCENES:
        try:
            co.solve(f0, d, mu, **kw)
            verdict = "admissible"
        except co.CapstanError as exc:
            verdict = str(exc).split(": ", 1)[1][:160]
        t = time.perf_counter()
        try:
            rod = whole_rod(f0, d, mu, n=1000, **kw)
            found = (f"{rod.kind}, {_contacts(rod)} separate contact(s), fl/f0 = {rod.ratio:.5g}, "
                     f"self-contact margin {self_contact_margin(rod.s, rod.x, rod.y):.3g}")
        except co.CapstanError as exc:
            found = f"no solution: {exc}"
        print(f"{name} (f0={f0:g}, d={d:g}, mu={mu:g}):\n  regimes: {verdict}\n  whole rod: {found} "
              f"({time.perf_counter() - t:.0f} s)")


if __name__ == "__main__":
    main()
