"""Random two-pulley routes: solve_route against the far-pulley product (long spans) and whole_route (short).

The routes are those of issue 25: each pulley its own d in [2, 12], mu in [0.1, 0.7] and side,
random pull directions, both string-route wraps between 30 and 180 degrees, end arms of 60
thicknesses, draws whose straight parts cross or pass the other pulley rejected.

**Why the product is exact at long spans, to exponentially small terms.** On a free part of the
rod the internal force is constant, ``n = F e``, and with ``m = xi th'`` the moment balance
``m' + (r' x n) = 0`` gives ``xi th'' = F sin(th - th_e)`` (th_e the angle of e): a pendulum
whose solutions that settle on the line of action do so as ``tan((th - th_e)/4) ~ exp(-s/lam)``,
``lam = sqrt(xi / F)``, the distance to that line decaying alike (``m = F`` times it). So

- on the span of length D, the rod is the two pulleys' boundary layers superposed; each
  reaches the other pulley with an amplitude ``O(exp(-D / lam))``;
- on an end arm of length L, the free end (``m = 0``) reflects the layer: ``O(exp(-2 L / lam))``.

Up to these terms each pulley carries the equilibrium of its one-pulley problem with
semi-infinite arms: the incoming tension and direction, and the outgoing direction e of the
span. The span's line of action is then each one-pulley solution's outgoing (incoming) load
line, at the offsets ``delta_0, delta_1`` (signed, ``(r - c_j) x e``) that those solutions find
from the centres; one line for both means ``(c_1 - c_0) x e = delta_0(e) - delta_1(e)``, which
fixes e (:func:`far_pulley_product`). It is not the string route's common tangent: the offsets
differ from the radii by about ``xi / (F R)``, which turns the span by that over D and moves
fl/f0 by up to 6e-3 here (issue route c). With f0 >= 0.004 (``lam <= 4.6``), D >= 100 and L = 60,
``exp(-D / lam) <= 3e-10`` and ``exp(-2 L / lam) <= 5e-12``: the product of the two one-pulley
ratios is fl/f0 to 1e-8, with the discretisation error of both (about 1e-11 measured) to spare.

At short spans the boundary layers overlap and no product holds: there the reference is the
contact-agnostic whole rod (:func:`capstan_ocp.whole_rod.whole_route`), first order in h.
"""
import math
import os

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.route_paths import end_arms, polyline_length, string_kinds, string_path
from capstan_ocp.routes import string_route

XI = 1.0 / 12.0
ARM = 60.0           # each end arm of the string route, thicknesses
LOADS = (0.004, 0.05)  # f0, drawn log-uniform
LONG = (100.0, 200.0)  # span lengths of the long-span routes
SEED, COUNT = 25, 12


def _segment_distance(p, a, b) -> float:
    ab = b - a
    t = float(np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0))
    return float(np.hypot(*(a + t * ab - p)))


def _segments_cross(a, b, c, d) -> bool:
    def orient(p, q, r):
        return np.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    return orient(a, b, c) != orient(a, b, d) and orient(c, d, a) != orient(c, d, b)


def draw(rng, span=LONG, arm=ARM) -> tuple:
    """One random two-pulley scene ``(f0, route, ell)``: pulley 0 at the origin, pulley 1 a span away,
    string wraps in [30, 180] degrees, arms of ``arm``; draws whose end arms cross each other or
    pass the other pulley closer than a thickness beyond its contact radius are drawn again."""
    while True:
        dist = rng.uniform(span[0], span[1] + 10.0)
        a = rng.uniform(0.0, 2 * math.pi)
        pulleys = [co.Pulley((0.0, 0.0), d=rng.uniform(2, 12), mu=rng.uniform(0.1, 0.7),
                             side=str(rng.choice(["left", "right"]))),
                   co.Pulley((dist * math.cos(a), dist * math.sin(a)), d=rng.uniform(2, 12), mu=rng.uniform(0.1, 0.7),
                             side=str(rng.choice(["left", "right"])))]
        b0, b1 = rng.uniform(0.0, 2 * math.pi, 2)
        f0 = float(np.exp(rng.uniform(*np.log(LOADS))))
        try:
            route = co.Route(pulleys, (math.cos(b0), math.sin(b0)), (math.cos(b1), math.sin(b1)))
            st = string_route(route)
        except ValueError:  # no tangent span on these sides
            continue
        if not (span[0] <= st.spans[0] <= span[1] and all(math.radians(30) <= w <= math.pi for w in st.wraps)):
            continue
        t0, t2 = (np.array([math.cos(st.directions[k]), math.sin(st.directions[k])]) for k in (0, 2))
        arm0 = (st.touchdown[0] - arm * t0, st.touchdown[0])
        arm1 = (st.liftoff[1], st.liftoff[1] + arm * t2)
        c0, c1 = (np.array(q.center) for q in pulleys)
        if (_segments_cross(*arm0, *arm1) or _segment_distance(c1, *arm0) < pulleys[1].R + 1
                or _segment_distance(c0, *arm1) < pulleys[0].R + 1):
            continue
        return f0, route, polyline_length(st) + 2 * arm


def _cross(u, v) -> float:
    return float(u[0] * v[1] - u[1] * v[0])


def far_pulley_product(f0: float, route, arm: float = ARM, xi: float = XI, tol: float = 1e-12) -> tuple:
    """The far-pulley product of a two-pulley route: fl/f0, the contact kinds, the span angle.

    Each pulley alone, a one-pulley route at its own centre: pulley 0 pulled by f0 along
    ``pull0`` and leaving along the span direction e, pulley 1 loaded by pulley 0's fl along
    ``-e`` and leaving along ``pullL``, each with arms of ``arm``. The angle of e is solved
    for (module docstring): ``g(e) = (c_1 - c_0) x e - delta_0 + delta_1 = 0``, ``delta_0 =
    (r(ell) - c_0) x e`` of pulley 0's solution (the free end lies on the line of action),
    ``delta_1 = (r(0) - c_1) x e`` of pulley 1's, by Newton's method in the angle with
    ``dg/dth ~ (c_1 - c_0) . e`` (the offsets turn with e by O(1), the lever by O(D)), from the
    string route's tangent. Nothing of the two-pulley solve is used.
    """
    q0, q1 = route.pulleys
    c0, c1 = np.array(q0.center), np.array(q1.center)
    th = float(string_route(route).directions[1])
    for _ in range(8):
        e = np.array([math.cos(th), math.sin(th)])
        r0, r1 = co.Route([q0], route.pull0, tuple(e)), co.Route([q1], tuple(-e), route.pullL)
        a = co.solve_route(f0, r0, xi, q0.R * string_route(r0).wraps[0] + 2 * arm, alternatives=False, error=False)
        b = co.solve_route(a.fl, r1, xi, q1.R * string_route(r1).wraps[0] + 2 * arm, alternatives=False,
                           error=False)
        la, lb = a.centre_line(), b.centre_line()
        g = (_cross(c1 - c0, e) - _cross(np.array([la["x"][-1], la["y"][-1]]) - c0, e)
             + _cross(np.array([lb["x"][0], lb["y"][0]]) - c1, e))
        if abs(g) < tol:
            return a.ratio * b.ratio, a.kinds + b.kinds, th
        th -= g / float((c1 - c0) @ e)
    raise AssertionError(f"far-pulley product: the span direction did not settle (g = {g:.3g})")


ROUTES = [draw(rng) for rng in [np.random.default_rng(SEED)] for _ in range(COUNT)]

#: Issue 25's four routes refused by 0.6 (each after 5 to 10 s); the product the issue gives.
ISSUE = {
    "a": (0.01079, co.Route([co.Pulley((0.0, 0.0), d=3.826, mu=0.5996, side="right"),
                             co.Pulley((94.28, 115.2), d=3.727, mu=0.2929, side="right")],
                            pull0=(0.8348, 0.5505), pullL=(0.9187, -0.395)), 278.7, 3.41),
    "b": (0.02585, co.Route([co.Pulley((0.0, 0.0), d=6.304, mu=0.2697, side="left"),
                             co.Pulley((89.65, 75.67), d=5.346, mu=0.1985, side="left")],
                            pull0=(-0.7393, 0.6734), pullL=(-0.9951, -0.09837)), 250.6, 2.02),
    "c": (0.004152, co.Route([co.Pulley((0.0, 0.0), d=11.51, mu=0.6934, side="left"),
                              co.Pulley((94.13, -89.29), d=3.895, mu=0.1287, side="right")],
                             pull0=(0.9968, -0.07979), pullL=(0.065, -0.9979)), 267.3, 4.33),
    "d": (0.04677, co.Route([co.Pulley((0.0, 0.0), d=2.549, mu=0.3203, side="right"),
                             co.Pulley((89.1, 153.0), d=2.951, mu=0.6578, side="left")],
                            pull0=(0.7689, 0.6394), pullL=(-0.9709, 0.2396)), 305.7, 3.85),
}


def _premises(f0, route, ell):
    """The derivation's premises hold for the scene: span and arms long in elastica lengths."""
    st = string_route(route)
    lam = math.sqrt(XI / f0)  # the longest elastica length on the rod (tension >= f0 everywhere)
    arms = end_arms(route, st, ell)
    assert st.spans[0] / lam > 20 and 2 * min(arms) / lam > 25


@pytest.mark.parametrize("k", range(COUNT))
def test_random_long_span_route_is_the_far_pulley_product(k):
    f0, route, ell = ROUTES[k]
    _premises(f0, route, ell)
    sol = co.solve_route(f0, route, XI, ell, error=False)
    ratio, kinds, _ = far_pulley_product(f0, route)
    assert sol.kinds == kinds
    assert abs(sol.ratio / ratio - 1) < 1e-8


@pytest.mark.parametrize("name", sorted(ISSUE))
def test_issue_25_route_is_the_far_pulley_product(name):
    """The four routes that 0.6 refused: each solves, to the product (and the issue's 3 digits)."""
    f0, route, ell, quoted = ISSUE[name]
    _premises(f0, route, ell)
    sol = co.solve_route(f0, route, XI, ell, error=False)
    ratio, kinds, _ = far_pulley_product(f0, route)
    assert sol.kinds == kinds
    assert abs(sol.ratio / ratio - 1) < 1e-8
    assert round(sol.ratio, 2) == quoted


def test_one_pulley_route_is_the_same_in_every_orientation():
    """The cause of the refusals: a scene turned as a whole is the same scene. The string route's
    angles came from atan2, in (-pi, pi], so the starting path's tangent angle jumped by 2 pi
    where the rod's direction crossed -x, and every start failed (in 5 of these 12 orientations
    of issue route a's first pulley, in 0.6). Turned by 30 degrees at a time, the pulley's
    fl/f0 and contact are the same in each."""
    f0, q = 0.01079, ISSUE["a"][1].pulleys[0]
    phi = math.radians(162.7)
    base = co.Route.single(q.d, q.mu, phi)
    ratios = []
    for turn in np.radians(np.arange(0, 360, 30)):
        c, s = math.cos(turn), math.sin(turn)
        route = co.Route(base.pulleys, *[(c * v[0] - s * v[1], s * v[0] + c * v[1]) for v in (base.pull0, base.pullL)])
        st = string_route(route)
        path = string_path(route, st, f0, XI, q.R * phi + 2 * ARM, string_kinds(route, st))
        assert np.abs(np.diff(path.th)).max() < phi / 59 + 1e-9  # the arc's own steps, no jump
        sol = co.solve_route(f0, route, XI, q.R * phi + 2 * ARM, error=False)
        assert sol.kinds == ("arc",)
        ratios.append(sol.ratio)
    assert max(ratios) / min(ratios) - 1 < 1e-10


#: Short-span routes (spans of 20 to 40, arms of 20, f0 >= 0.01): the seeds of their draws. The
#: first runs always; the others (about 16 s each on 2 shared cores, more than the file's budget
#: of 90 s leaves) with CAPSTAN_OCP_SLOW=1 in the environment.
SHORT_SEEDS = (1, 2, 3)
SLOW = os.environ.get("CAPSTAN_OCP_SLOW") == "1"


def short_route(seed: int) -> tuple:
    f0, route, ell = draw(np.random.default_rng(seed), span=(20.0, 40.0), arm=20.0)
    return max(f0, 0.01), route, ell  # whole_route's homotopy from the string shape is slow below


@pytest.mark.parametrize("seed", [s if s == SHORT_SEEDS[0] else pytest.param(
    s, marks=pytest.mark.skipif(not SLOW, reason="whole_route, about 16 s: set CAPSTAN_OCP_SLOW=1"))
    for s in SHORT_SEEDS])
def test_random_short_span_route_agrees_with_the_whole_rod(seed):
    """SLOW (whole_route, the contact-agnostic whole rod, at h = 0.4 and 0.2). Where the span is a
    few elastica lengths no product holds; the whole rod finds each pulley's contact set (its
    ends within 3 intervals of solve_route's; its kind too, but for an arc shorter than a
    thickness and 6 intervals, which it may call a point), and its fl/f0, first order in h, moves
    toward solve_route's as h halves (by 0.53 on seed 1) and is within 5e-3 of it at h = 0.2
    (3.5e-3 on seed 1; 2.1e-3 at h = 0.1, 1.1e-3 at h = 0.05)."""
    from capstan_ocp.whole_rod import whole_route

    f0, route, ell = short_route(seed)
    sol = co.solve_route(f0, route, XI, ell)
    errors = []
    for h in (0.4, 0.2):
        rod = whole_route(f0, route, XI, ell, n=int(round(ell / h)))
        assert rod.complementarity < 1e-8
        for c, got, kind in zip(sol.contacts, rod.spans, rod.kinds):
            assert (c.kind == "none") == (got is None)
            if got is None:
                continue
            a, b = (c.s_a, c.s_a) if c.kind == "point" else (c.s_b, c.s_c)
            assert abs(got[0] - a) < 3 * h and abs(got[1] - b) < 3 * h
            # whole_route names a contact set shorter than a thickness a point: an arc of about that
            # length (0.42 on seed 3) may bear either name.
            if c.kind == "point" or b - a > 1 + 6 * h:
                assert kind == c.kind
        errors.append(abs(rod.ratio / sol.ratio - 1))
    assert errors[1] < 0.75 * errors[0] and errors[1] < 5e-3
