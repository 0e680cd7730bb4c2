"""Following a branch in f0 with its contacts fixed (route_continuation.followed): a step is
refused where it lands more than 10% in fl/f0 from the branch's trend, the secant through the last
two points in (log f0, log fl/f0). Past half a turn the transition branch's point side runs from
f0* down to loads where fl/f0 grows by orders of magnitude (d = 5, mu = 0.35, phi = 250 degrees:
bench/start_costs.md); the trend follows it where a 10% bound on fl/f0 itself halved nearly every
step, and both reach the same solution."""
import math

import numpy as np
import pytest

from capstan_ocp import route_continuation as rc
from capstan_ocp.mesh import Mesh
from capstan_ocp.route_starts import at_transition, estimated_transitions
from capstan_ocp.routes import Route, string_route


def test_the_trend_is_the_secant_in_log_log():
    # fl/f0 = C f0^-2 on the branch: the secant through two points predicts the third exactly.
    ratio = lambda f: 3.0 * f ** -2  # noqa: E731
    before = (math.log(1e-3), math.log(ratio(1e-3)))
    assert rc._trend(before, 5e-4, ratio(5e-4), 2e-4) == pytest.approx(math.log(ratio(2e-4)), rel=1e-12)
    assert rc._trend(None, 5e-4, 7.0, 2e-4) == math.log(7.0)  # the first step: the last point's own


def _follow(monkeypatch, trend):
    monkeypatch.setattr(rc, "_trend", trend)
    calls = []
    solve = rc.solve_route_regime

    def counted(*args, **kw):
        calls.append(args[2])
        return solve(*args, **kw)

    monkeypatch.setattr(rc, "solve_route_regime", counted)
    route, xi, ell, mesh = Route.single(5.0, 0.35, np.radians(250)), 1 / 12, 40.0, Mesh()
    string = string_route(route)
    at, kinds = at_transition(route, string, 0, estimated_transitions(route, string, xi)[0], xi, ell, mesh, False)
    kinds[0] = "point"
    end = rc.followed(route, at, tuple(kinds), 2.17e-4, xi, ell, mesh, False)
    return end, len(calls)


def test_the_point_branch_past_half_a_turn_is_followed_in_fewer_steps(monkeypatch):
    trend = rc._trend
    end, steps = _follow(monkeypatch, trend)
    old, old_steps = _follow(monkeypatch, lambda before, f, ratio, g: math.log(ratio))  # 10% on fl/f0 itself
    assert end is not None and old is not None
    assert end.ratio == pytest.approx(old.ratio, rel=1e-8) and end.kinds == old.kinds
    assert steps < 0.6 * old_steps, (steps, old_steps)
