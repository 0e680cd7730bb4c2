"""The contact-agnostic check: the whole rod with a distributed contact force confirms each regime.

capstan_ocp.whole_rod assumes no contact structure: a distributed normal force p2 >= 0 on every
interval of a uniform mesh of the whole rod, the gap >= 0, and p2 gap <= eps driven to zero under
IPOPT, from the string's shape. Its contact set, fl/f0 and concentrated forces (spikes) must be
those of the regime that capstan_ocp.solve selects, to its first-order accuracy (about 1e-4 in
fl/f0 at a thousand intervals of a 40-long rod, h = 0.04). The grid includes the scenes that the
false lift-off condition refused (kappa(c+) > 0) and load lines at an angle.
"""
import math

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.whole_rod import whole_rod

N = 1000
H = 40.0 / N

SCENES = [
    (2e-2, 5.0, 0.35, {}),                                # the paper's arc (Fig. 14B)
    (2e-3, 5.0, 0.35, {}),                                # the paper's point (Fig. 14A)
    (2e-2, 5.0, 0.0, {}),                                 # static arc: lambda_b = lambda_c
    (1.2, 5.0, 0.35, {}),                                 # refused before: kappa(c+) > 0
    (1e-2, 5.0, 0.35, dict(xi=1e-3)),                     # f0/xi = 10, refused before
    (2e-2, 5.0, 0.35, dict(phi=math.pi / 2)),             # load lines at a right angle
    (2e-2, 5.0, 0.35, dict(phi=200 * math.pi / 180)),     # load lines meeting below the cylinder
]


@pytest.mark.parametrize("f0,d,mu,kw", SCENES)
def test_whole_rod_confirms_the_regime(f0, d, mu, kw):
    rod = whole_rod(f0, d, mu, n=N, **kw)
    sol = co.solve(f0, d, mu, **kw)
    assert rod.complementarity < 1e-9
    assert rod.kind == sol.regime
    assert abs(rod.ratio / sol.ratio - 1) < 1e-3
    if sol.regime == "point":
        assert abs(rod.s_b - sol.s_a) < 3 * H and abs(rod.s_c - sol.s_a) < 3 * H
        assert np.isclose(rod.impulses["c"], sol.lambdas["a"], rtol=0.02)  # the whole force is one spike
        return
    assert abs(rod.s_b - sol.s_b) < 3 * H and abs(rod.s_c - sol.s_c) < 3 * H
    assert np.isclose(rod.impulses["c"], sol.lambdas["c"], rtol=0.15)  # the spike at lift-off
    if mu == 0:  # the static arc is symmetric: the same spike at touch-down
        assert np.isclose(rod.impulses["b"], sol.lambdas["b"], rtol=0.15)
    # Past lift-off the two methods turn the arm the same way: outward (kappa > 0) at large loads.
    after = (rod.s[:-1] > rod.s_c) & (rod.s[:-1] < rod.s_c + 0.5)
    k_sol = sol.profile.kappa[np.flatnonzero(sol.profile.phase == 2)[0]] if not sol.scene.static else None
    if k_sol is not None and abs(k_sol) * sol.scene.R > 0.5:
        assert np.sign(np.mean(rod.m[:-1][after])) == np.sign(k_sol)


def test_whole_route_confirms_each_pulleys_contact():
    """The check extended to several pulleys: a contact force p2_j >= 0 of each pulley on every
    interval, its own gap and complementarity, from the string route. On two pulleys at three
    loads (arc/arc, the mixed point/arc, point/point) it finds the contact kinds that solve_route
    selects, contact sets within a few intervals, and fl/f0 to its first-order accuracy: the
    difference halves when the mesh does."""
    from capstan_ocp.routes import Pulley, Route
    from capstan_ocp.whole_rod import whole_route

    route = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")],
                  (0.0, -1.0), (0.0, 1.0))
    n = 1200
    h = 120.0 / n
    for f0 in (2e-2, 5.5e-3, 2e-3):
        sol = co.solve_route(f0, route, ell=120.0)
        rod = whole_route(f0, route, ell=120.0, n=n)
        assert rod.kinds == sol.kinds and rod.complementarity < 1e-8
        assert abs(rod.ratio / sol.ratio - 1) < 2e-3
        for c, (first, last) in zip(sol.contacts, rod.spans):
            a, b = (c.s_a, c.s_a) if c.kind == "point" else (c.s_b, c.s_c)
            assert abs(first - a) < 3 * h and abs(last - b) < 3 * h
        if sol.kinds == ("point", "arc"):
            fine = whole_route(f0, route, ell=120.0, n=2 * n)
            assert fine.kinds == sol.kinds
            assert abs(fine.ratio / sol.ratio - 1) < 0.6 * abs(rod.ratio / sol.ratio - 1)


def _segments_cross(x, y, gap_nodes):
    """Whether two segments of the polyline (x, y) more than gap_nodes apart along it properly
    intersect: a brute-force test, independent of capstan_ocp.margins.self_contact_margin."""
    P = np.stack([x, y], axis=1)
    a, b = P[:-1], P[1:]

    def orient(p, q, r):
        return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])

    A, B, C, D = a[:, None], b[:, None], a[None, :], b[None, :]
    cross = (orient(A, B, C) * orient(A, B, D) < 0) & (orient(C, D, A) * orient(C, D, B) < 0)
    i, j = np.indices(cross.shape)
    return bool((cross & (j - i > gap_nodes)).any())


CROSSING_PHI = math.radians(250.0)  # load lines meeting below the cylinder: the string's arms cross


def test_whole_rod_refuses_a_rod_that_crosses_itself():
    """Past half a turn the arms of the string's shape cross below the cylinder, and the whole rod's
    equations, which know nothing of its thickness, converge to a rod whose arms still cross
    (fl/f0 about 3 at phi = 250 degrees). That is no equilibrium: whole_rod refuses it, naming the
    crossing, and the rod it found does cross (segment by segment, tested here independently)."""
    n = 200
    with pytest.raises(co.NoEquilibriumError, match="crosses itself") as info:
        whole_rod(2e-2, 5.0, 0.35, phi=CROSSING_PHI, n=n)
    rod = info.value.rod
    assert rod.complementarity < 1e-9  # a converged solution of the equations, refused for crossing
    assert _segments_cross(rod.x, rod.y, gap_nodes=int(3.0 / (40.0 / n)))
    assert rod.self_contact < -0.99


def test_whole_route_refuses_a_rod_that_crosses_itself():
    """The same check in whole_route: the scene as a one-pulley route."""
    from capstan_ocp.whole_rod import whole_route

    n = 200
    with pytest.raises(co.NoEquilibriumError, match="crosses itself") as info:
        whole_route(2e-2, co.Route.single(5.0, 0.35, CROSSING_PHI), ell=40.0, n=n)
    rod = info.value.rod
    assert _segments_cross(rod.x, rod.y, gap_nodes=int(3.0 / (40.0 / n)))
