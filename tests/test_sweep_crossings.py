"""Where a sweep along d, mu, ... changes its contact between a point and an arc:
SweepResult.crossings, the root of f0*(v*) = f0 in the bracket of two neighbouring points."""
import math
import warnings

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp import sweep_crossings, sweeps
from capstan_ocp.reference import reference_transition
from capstan_ocp.sweep_results import Crossing
from capstan_ocp.roots import brent_root
from capstan_ocp.sweep_crossings import CROSSING_RTOL

brentq = pytest.importorskip("scipy.optimize").brentq


def counted_stars(monkeypatch):
    """Count the transition solves of a sweep (every call of sweep_crossings.f0_star_of)."""
    calls = []
    real = sweep_crossings.f0_star_of

    def spy(scene, mesh, method):
        calls.append(scene)
        return real(scene, mesh, method)

    monkeypatch.setattr(sweep_crossings, "f0_star_of", spy)
    return calls


def check_crossing(res, c, f0, kinds, solve_at, star_at, reference_at):
    """The claims on one crossing: bracket, root, kinds either side, against the reference."""
    v = c.value
    lo, hi = sorted((res.values[c.before], res.values[c.after]))
    assert lo < v < hi  # strictly inside its bracket
    assert (c.kind_before, c.kind_after) == kinds
    assert (res[c.before].regime, res[c.after].regime) == kinds
    assert all(res[k] is None for k in range(c.before + 1, c.after))  # neighbours, or only failures between
    assert math.isclose(star_at(v), f0, rel_tol=1e-8)  # transition_force at v* is the line's load
    assert math.isclose(c.f0_star, f0, rel_tol=1e-8)
    # Either side of v* the contact is the bracket's kinds.
    below, above = solve_at(v * (1 - 1e-3)).regime, solve_at(v * (1 + 1e-3)).regime
    assert [below, above] == (list(kinds) if res.values[c.before] < res.values[c.after] else list(kinds)[::-1])
    # The independent reference (f0* by quadrature), its root by scipy's brentq.
    ref = brentq(lambda x: reference_at(x) - f0, lo, hi, xtol=1e-14, rtol=1e-13)
    assert math.isclose(v, ref, rel_tol=1e-7)


def test_a_sweep_along_d_locates_where_the_belt_starts_to_wrap(monkeypatch):
    calls = counted_stars(monkeypatch)
    ds = np.geomspace(1.0, 20.0, 12)
    res = co.sweep(ds, vary="d", mu=0.35, f0=0.02)  # with the error estimate
    regimes = list(res.column("regime"))
    assert "point" in regimes and "arc" in regimes
    assert len(res.crossings) == 1
    c = res.crossings[0]
    assert isinstance(c, Crossing) and c.after == c.before + 1
    check_crossing(res, c, 0.02, ("point", "arc"),
                   solve_at=lambda v: co.solve(0.02, v, 0.35, error=False),
                   star_at=lambda v: co.transition_force(v, 0.35),
                   reference_at=lambda v: reference_transition(v, 0.35))
    # Only where needed: one transition solve per point, and a handful for the crossing.
    assert 1 <= c.solves <= 8 and len(calls) == len(ds) + c.solves
    assert res.transitions == {}  # loads only: along d the crossing is res.crossings
    assert f"d*        {c.value:.6g} (point to arc, points {c.before}-{c.after})" in repr(res)


def test_a_sweep_along_mu_downwards_without_error_estimates():
    mus = np.linspace(0.8, 0.05, 6)  # arc at high friction, point at low, at d = 5 and f0 = 0.0035
    res = co.sweep(mus, 5.0, vary="mu", f0=0.0035, error=False)
    assert len(res.crossings) == 1
    c = res.crossings[0]
    check_crossing(res, c, 0.0035, ("arc", "point"),
                   solve_at=lambda v: co.solve(0.0035, 5.0, v, error=False),
                   star_at=lambda v: co.transition_force(5.0, v),
                   reference_at=lambda v: reference_transition(5.0, v))


def test_no_change_of_kind_no_crossing_and_no_extra_solve(monkeypatch):
    calls = counted_stars(monkeypatch)
    res = co.sweep([0.2, 0.3, 0.4], 5.0, vary="mu", f0=0.02, error=False)
    assert list(res.column("regime")) == ["arc"] * 3
    assert res.crossings == [] and len(calls) == 3
    assert "mu*" not in repr(res)


def test_along_f0_the_crossing_is_f0_star_and_transitions_are_unchanged(monkeypatch):
    calls = counted_stars(monkeypatch)
    f0s = np.geomspace(1e-3, 5e-2, 8)
    res = co.sweep(f0s, 5.0, 0.35, error=False)
    f_star = co.transition_force(5.0, 0.35)
    assert res.transitions == {0: f_star} and res.f0_star == f_star
    [c] = res.crossings
    assert c.value == f_star and c.solves == 0 and len(calls) == len(f0s)
    assert f0s[c.before] < f_star < f0s[c.after] and (c.kind_before, c.kind_after) == ("point", "arc")


def test_an_unlocated_crossing_is_nan_with_a_warning_naming_its_bracket(monkeypatch):
    """f0* fails inside the bracket (patched): NaN, never a number."""
    real = sweep_crossings.f0_star_of
    ds = [1.0, 2.0, 5.0]

    def failing_inside(scene, mesh, method):
        return real(scene, mesh, method) if scene.d in ds else float("nan")

    monkeypatch.setattr(sweep_crossings, "f0_star_of", failing_inside)
    with pytest.warns(RuntimeWarning, match=r"between d = 1 \(point\) and 2 \(arc\) was not located"):
        res = co.sweep(ds, vary="d", mu=0.35, f0=0.02, error=False)
    [c] = res.crossings
    assert math.isnan(c.value) and math.isnan(c.f0_star) and (c.before, c.after) == (0, 1)


def test_one_sign_over_the_bracket_gives_nan(monkeypatch):
    """f0* below the load at both ends (patched: 10x smaller) though the kinds change: no root."""
    real = sweep_crossings.f0_star_of
    monkeypatch.setattr(sweep_crossings, "f0_star_of", lambda sc, mesh, method: real(sc, mesh, method) / 10)
    with pytest.warns(RuntimeWarning, match=r"between d = 1 \(point\) and 2 \(arc\).*one sign over the bracket"):
        res = co.sweep([1.0, 2.0], vary="d", mu=0.35, f0=0.02, error=False)
    assert math.isnan(res.crossings[0].value)


def test_kinds_that_disagree_with_f0_star_give_nan(monkeypatch):
    """h changes sign, but the wrong way (patched f0* = 0.04 - f0*: 0.0087 at the point d = 1,
    0.026 at the arc d = 2): no root is taken for the crossing."""
    real = sweep_crossings.f0_star_of
    monkeypatch.setattr(sweep_crossings, "f0_star_of", lambda sc, mesh, method: 0.04 - real(sc, mesh, method))
    with pytest.warns(RuntimeWarning, match="the kinds disagree with f0"):
        res = co.sweep([1.0, 2.0], vary="d", mu=0.35, f0=0.02, error=False)
    assert math.isnan(res.crossings[0].value) and res.crossings[0].solves == 0


def test_crossings_kept_by_npz_and_by_a_table_line_not_by_csv(tmp_path):
    res = co.sweep([1.5, 2.5], vary="d", mu=0.35, f0=0.02, error=False)
    res.to_npz(tmp_path / "s.npz")
    assert co.SweepResult.from_npz(tmp_path / "s.npz").crossings == res.crossings
    assert co.SweepResult.from_csv(res.to_csv()).crossings == []  # the rows hold no crossing
    table = sweeps._sweep_line(dict(values=[1.5, 2.5], vary="d", mu=0.35, f0=0.02, error=False, keep="table"))
    assert table.crossings == res.crossings


def test_crossings_on_a_route_sweep_are_empty():
    res = co.sweep_route([0.2, 0.3], co.Route.single(5.0, 0.35), ell=40.0, vary="mu0", f0=0.02, error=False)
    assert res.crossings == []


@pytest.mark.parametrize("g,a,b,root", [
    (lambda x: math.cos(x) - x, 0.0, 1.0, 0.7390851332151607),
    (lambda x: x ** 3 - 2.0, 3.0, 0.5, 2.0 ** (1 / 3)),
    (lambda x: math.log(x / 7.0), 1.0, 1e3, 7.0),
    (lambda x: math.copysign(1.0, x - 0.3), 0.0, 1.0, 0.3),  # a step: bisection
])
def test_brent_root_reaches_the_tolerance(g, a, b, root):
    n = []

    def counted(x):
        n.append(x)
        return g(x)

    x, gx = brent_root(counted, a, b, g(a), g(b), rtol=CROSSING_RTOL)
    assert abs(x - root) <= 2 * CROSSING_RTOL * abs(root)
    assert len(n) <= 60 and gx == g(x)


def test_brent_root_refuses_a_bracket_without_a_change_of_sign():
    with pytest.raises(ValueError, match="opposite signs"):
        brent_root(lambda x: x, 1.0, 2.0, 1.0, 2.0)
    with pytest.raises(ValueError, match="^rtol must be > 0"):
        brent_root(lambda x: x, -1.0, 2.0, -1.0, 2.0, rtol=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert brent_root(lambda x: x, 0.0, 2.0, 0.0, 2.0) == (0.0, 0.0)


@pytest.mark.parametrize("vary,values,fixed,reference_at", [
    ("mu", [0.0, 0.35], dict(d=5.0, f0=0.004), lambda v: reference_transition(5.0, v)),  # from the static scene
    ("xi", [1 / 24, 1 / 12, 1 / 8], dict(d=5.0, mu=0.35, f0=0.005), lambda v: reference_transition(5.0, 0.35, xi=v)),
    ("ell", [20.0, 30.0, 40.0], dict(d=5.0, mu=0.35, f0=0.0036), lambda v: reference_transition(5.0, 0.35, ell=v)),
    ("phi", list(np.radians([90.0, 120.0, 180.0])), dict(d=5.0, mu=0.35, f0=0.01),
     lambda v: reference_transition(5.0, 0.35, phi=v)),
])
def test_crossings_along_the_other_parameters_match_the_reference(vary, values, fixed, reference_at):
    res = co.sweep(values, vary=vary, error=False, **fixed)
    [c] = res.crossings
    lo, hi = sorted((values[c.before], values[c.after]))
    assert lo < c.value < hi and {c.kind_before, c.kind_after} == {"point", "arc"} and c.solves <= 8
    assert math.isclose(c.f0_star, fixed["f0"], rel_tol=1e-8)
    ref = brentq(lambda x: reference_at(x) - fixed["f0"], lo, hi, xtol=1e-14, rtol=1e-13)
    assert math.isclose(c.value, ref, rel_tol=1e-7)
