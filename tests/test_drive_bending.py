"""The belt drive with bending stiffness (capstan_ocp.drive_bending; docs/drives.md, "With bending").

Each test checks one claim of the derivation against an answer computed independently: creep
theory (string_drive), the moment of the contact forces read off the spans' ends, an identity
of the spans' first integral, or an ODE integration of a span.
"""
from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import capstan_ocp as co
from capstan_ocp.drive_bending import solve_drive
from capstan_ocp.drive_bending_nlp import loop_nlp
from capstan_ocp.drive_bending_path import _check, march, start_at_zero_torque
from capstan_ocp.drive_bending_sweep import sweep_drive_bending
from capstan_ocp.errors import NoEquilibriumError

T0 = 1e-3


def two_pulley(torque=2e-2, **kw):
    """An open two-pulley drive, pulleys of different diameters (the driver the smaller)."""
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=torque)],
                        **({"pretension": T0} | kw))


def serpentine(torque=2e-2):
    """Issue 27's scene: a driver, a load and a backside idler."""
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3, side="right"),
                         co.Pulley((400.0, 0.0), 200.0, 0.3, side="right", torque=torque),
                         co.Pulley((200.0, -90.0), 60.0, 0.3, side="left")], driver=0, pretension=T0)


def backside_load():
    """A driver, a load, and a backside pulley pressed deep into the loop (wrap 0.82 rad) that is a
    load too: a frictional arc on the belt's left (sigma = -1)."""
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=1e-2),
                         co.Pulley((200.0, -30.0), 60.0, 0.3, side="left", torque=3e-3)], pretension=T0)


def point_load(torque=1e-4):
    """tests/test_whole_drive_point.py's drive: a driver, a load of 1e-3 EA H, and a backside pulley d = 60
    wrapped 0.173 rad by the string (below the elastica's 2 l / R = 0.60) that carries ``torque``."""
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=1e-3),
                         co.Pulley((200.0, -90.0), 60.0, 0.3, side="left", torque=torque)], pretension=T0)


@pytest.fixture(scope="module")
def loaded_point():
    return solve_drive(point_load(), xi=1 / 12, limit=False)


@pytest.fixture(scope="module")
def point_driver():
    """The same scene driven by the backside pulley, touched at a point, pulley 0 an idler."""
    return solve_drive(replace(point_load(0.0), driver=2), xi=1 / 12, limit=False)


@pytest.fixture(scope="module")
def backside():
    return solve_drive(backside_load(), xi=1 / 12, limit=False)


@pytest.fixture(scope="module")
def bent():
    return solve_drive(two_pulley(), xi=1 / 12)


@pytest.fixture(scope="module")
def fine():
    return solve_drive(two_pulley(), xi=1 / 12, mesh=96, limit=False)


@pytest.fixture(scope="module")
def ladder():
    """The two-pulley drive at xi = 1/12, 1/48, 1/192 (xi / 4 each time)."""
    return [solve_drive(two_pulley(), xi=xi, limit=xi != 1 / 48) for xi in (1 / 12, 1 / 48, 1 / 192)]


def test_string_limit_slip_arcs_tend_to_creep_theory_like_sqrt_xi_over_t_over_r(ladder):
    """The slip arcs tend to Euler-Grashof's: the difference shrinks, and is of order sqrt(xi / T) / R
    (the lift-off's friction, ~ mu sqrt(xi T) / R, carries that much of the tension change mu T beta_s)."""
    string = co.string_drive(two_pulley())
    diffs = np.array([[c.slip - s.slip for c, s in zip(sol.contacts, string.contacts)] for sol in ladder])
    assert np.all(diffs < 0)  # bending shortens the slip arcs
    assert np.all(np.abs(diffs[1:]) < np.abs(diffs[:-1]))
    R = np.array([p.R for p in two_pulley().pulleys])
    for sol, d in zip(ladder, diffs):
        scale = math.sqrt(sol.xi / T0) / R
        assert np.all((np.abs(d) / scale > 0.4) & (np.abs(d) / scale < 1.2)), (sol.xi, d / scale)
    # xi / 4 halves sqrt(xi): each step shrinks the difference by about 2.
    ratio = np.abs(diffs[:-1] / diffs[1:])
    assert np.all((ratio > 1.6) & (ratio < 3.2)), ratio


def test_string_limit_tensions_and_speed_ratio_tend_to_creep_theory(ladder):
    """The span tensions agree with creep theory to 2e-4 of T0 and get closer; the speed ratio's
    difference, the adhesion arcs' xi / (2 R^2) offsets of n1 (the first integral), shrinks like xi."""
    string = co.string_drive(two_pulley())
    dT = [np.max(np.abs(sol.tensions - string.tensions)) / T0 for sol in ladder]
    assert dT[0] < 2e-4 and dT[2] < dT[1] < dT[0], dT
    dF = [np.max(np.abs(sol.shaft_loads - string.shaft_loads)) / np.max(np.abs(string.shaft_loads))
          for sol in ladder]  # the shaft loads: 2.6e-4, 1.1e-4, 6.6e-5 of creep theory's
    assert dF[0] < 5e-4 and dF[2] < dF[1] < dF[0], dF
    dv = [abs(sol.speed_ratio[1] - string.speed_ratio[1]) for sol in ladder]
    assert all(3.5 < dv[k] / dv[k + 1] < 4.5 for k in range(2)), dv
    R = [p.R for p in two_pulley().pulleys]
    for sol in ladder:  # the leading term: n1a = |n| - xi / (2 R^2) on both pulleys
        expected = sol.xi / 2 * (1 / R[0] ** 2 - 1 / R[1] ** 2)
        assert sol.speed_ratio[1] - string.speed_ratio[1] == pytest.approx(expected, rel=0.05)


def test_string_limit_at_large_d_every_difference_shrinks_like_1_over_r(ladder):
    """The other road to the string: the drive scaled up by k = 1, 2, 4 (diameters, centres, and the
    torques with the radii, so the tensions stay), xi = 1/12. The slip arcs' difference (bending,
    sqrt(xi / T) / R), the tensions' and lambda*'s (the thick belt's 1 / R) all shrink about as
    1 / k; the speed ratio's (xi / R^2) as 1 / k^2."""
    def scaled(k):
        return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0 * k, 0.3),
                             co.Pulley((400.0 * k, 0.0), 200.0 * k, 0.3, torque=2e-2 * k)], pretension=T0)

    rows = []
    for k in (1, 2, 4):
        sol = ladder[0] if k == 1 else solve_drive(scaled(k), xi=1 / 12)
        string = co.string_drive(scaled(k))
        rows.append([np.max(np.abs([c.slip - s.slip for c, s in zip(sol.contacts, string.contacts)])),
                     np.max(np.abs(sol.tensions - string.tensions)) / T0,
                     abs(sol.max_factor / string.max_factor - 1),
                     abs(sol.speed_ratio[1] - string.speed_ratio[1])])
    rows = np.array(rows)
    ratio = rows[:-1] / rows[1:]
    assert np.all((ratio[:, :3] > 1.5) & (ratio[:, :3] < 2.6)), ratio
    assert np.all((ratio[:, 3] > 3.5) & (ratio[:, 3] < 4.5)), ratio


def test_a_backside_load_agrees_with_creep_theory_and_its_wrap_shrinks_too(backside):
    """The arcs on the belt's left (sigma = -1): the tensions agree with creep theory to 1e-2 of T0,
    and every contact shrinks by 2 l / R to within 10% (Kong and Parker), the backside one too."""
    string = co.string_drive(backside_load())
    assert np.max(np.abs(backside.tensions - string.tensions)) < 1e-2 * T0
    for c, s, p in zip(backside.contacts, string.contacts, backside_load().pulleys):
        T = 0.5 * (c.tension_in + c.tension_out)
        assert 0.9 < (s.wrap - c.wrap) / (2 * math.sqrt(backside.xi / T) / p.R) < 1.05
    assert backside.contacts[2].slip > 0 and backside.contacts[2].torque == pytest.approx(3e-3, rel=1e-10)


def test_wraps_shrink_by_the_elastica_length_at_both_ends(ladder):
    """Kong and Parker: with bending the wraps shrink against the string's; each contact loses the
    turn ``l / R`` of the elastica's boundary layer at each end, ``l = sqrt(xi / T)``."""
    string = co.string_drive(two_pulley())
    for sol in ladder:
        for c, s, p in zip(sol.contacts, string.contacts, two_pulley().pulleys):
            assert c.wrap < s.wrap
            T = 0.5 * (c.tension_in + c.tension_out)
            assert s.wrap - c.wrap == pytest.approx(2 * math.sqrt(sol.xi / T) / p.R, rel=0.03)


@pytest.mark.parametrize("which", ["bent", "backside", "loaded_point", "point_driver"])
def test_each_torque_is_the_moment_of_the_contact_forces(which, request):
    """(B7) against the moment, about the pulley's centre, of everything the belt passes to it, read
    off the spans' ends: ``M = xi (k(c+) - k(b-)) + (r_c - c) x n_out - (r_b - c) x n_in``, ``Q = -sigma M``;
    and the whole belt's balance, ``sum_i (M_i + c_i x F_i) = 0``. Also on a load on the belt's left, and on a
    load and a driver touched at a point (B10), where the curvature jumps by the friction's moment."""
    bent = request.getfixturevalue(which)
    drive, pr = bent.drive, bent.profile
    N = len(drive.pulleys)
    total = 0.0
    cross = lambda a, b: a[0] * b[1] - a[1] * b[0]  # noqa: E731
    for i, p in enumerate(drive.pulleys):
        jin, jout = (i - 1) % N, i
        c = np.asarray(p.center)
        rb = np.array([pr[f"x{jin}"][-1], pr[f"y{jin}"][-1]]) - c
        rc = np.array([pr[f"x{jout}"][0], pr[f"y{jout}"][0]]) - c
        n_in, n_out = np.array(bent.spans[jin].force), np.array(bent.spans[jout].force)
        M = bent.xi * (pr[f"k{jout}"][0] - pr[f"k{jin}"][-1]) + cross(rc, n_out) - cross(rb, n_in)
        assert -p.sigma * M == pytest.approx(bent.contacts[i].torque, rel=1e-9, abs=1e-13)
        total += M + cross(c, n_out - n_in)
    assert abs(total) < 1e-12
    for i, p in enumerate(drive.pulleys):
        if i != drive.driver:
            assert bent.contacts[i].torque == pytest.approx(p.torque, rel=1e-10)
    assert bent.driver_torque == pytest.approx(-bent.contacts[drive.driver].torque)


def test_torque_balance_is_creep_theorys_less_the_liftoff_frictions_square(bent, backside):
    """(B11): ``sum_i Q_i / R_i = -sum_i f_i^2 / (8 xi)`` (the spans' first integral ``n1 + xi k^2 / 2``
    carried round the loop; 0 for the string, (8) of the string's derivation); on a backside load too."""
    R = np.array([p.R for p in backside.drive.pulleys])
    Q, f = (np.array([getattr(c, k) for c in backside.contacts]) for k in ("torque", "friction_liftoff"))
    assert f[2] > 0 and np.sum(Q / R) == pytest.approx(-np.sum(f ** 2) / (8 * backside.xi), rel=1e-2)
    R = np.array([p.R for p in bent.drive.pulleys])
    Q = np.array([c.torque for c in bent.contacts])
    f = np.array([c.friction_liftoff for c in bent.contacts])
    assert f[1] > 0 and f[0] == 0  # the load's lift-off carries friction; the driver's is smooth
    # The identity holds to the scheme's error in the first integral, here 0.2% of its right side.
    assert np.sum(Q / R) == pytest.approx(-np.sum(f ** 2) / (8 * bent.xi), rel=1e-2)
    assert abs(np.sum(Q / R)) < 1e-4 * np.max(np.abs(Q / R))  # creep theory's (8), to that correction


@pytest.mark.parametrize("make", [two_pulley, serpentine], ids=["two_pulley", "serpentine"])
def test_zero_torque_every_span_carries_the_pretension_and_nothing_slips(make):
    """At zero torque every span carries the pretension (it defines L0 on span 0; the others follow),
    no pulley has a slip arc and no torque, every load sticks."""
    sol = solve_drive(make(torque=0.0), xi=1 / 12, limit=False)
    assert np.allclose(sol.tensions, T0, rtol=1e-9, atol=0)
    assert all(abs(c.slip) < 1e-8 and abs(c.torque) < 1e-8 * T0 * 100 for c in sol.contacts)
    assert all(c.friction_liftoff == pytest.approx(0, abs=1e-12) for c in sol.contacts)
    assert sol.speed_ratio == pytest.approx(
        [(1 + c.tension_in) / (1 + sol.contacts[0].tension_in) for c in sol.contacts], rel=1e-12)


def test_backside_idler_is_a_point_contact_and_the_serpentine_matches_creep_theory():
    """Issue 27's serpentine: the idler's string wrap (0.17 rad) is below the 2 l / R an elastica
    needs, so it is touched at a frictionless point: no torque, its two spans at one tension; the
    drive's tensions agree with creep theory to 1e-3 of T0."""
    sol = solve_drive(serpentine(), xi=1 / 12, limit=False)
    string = co.string_drive(serpentine())
    idler = sol.contacts[2]
    assert idler.wrap == 0 and idler.torque == 0 and idler.lambda_touchdown > 0
    assert [c["kind"] for c in sol.as_dict()["contacts"]] == ["arc", "arc", "point"]  # (the CLI's --json)
    assert sol.tensions[1] == pytest.approx(sol.tensions[2], rel=1e-9)
    assert np.max(np.abs(sol.tensions - string.tensions)) < 1e-3 * T0
    assert sol.contacts[1].torque == pytest.approx(2e-2, rel=1e-10)
    assert sol.margins["curvature2"] > 0


def test_a_four_pulley_drive_is_the_same_whichever_pulley_the_loop_starts_at():
    """Two loads and an inside idler: the idler starts as a point (its wrap 0.442 rad is below
    2 l / R = 0.451 at the pretension) and becomes an arc as its span tightens (B10). The loop's
    closure (s = 0 at pulley 0's touch-down, the 2 pi of the turn) is arbitrary: relabelling the
    pulleys cyclically, the driver last, gives the same drive to the solver's accuracy."""
    pulleys = [co.Pulley((0.0, 0.0), 120.0, 0.3), co.Pulley((500.0, 50.0), 150.0, 0.3, torque=1e-2),
               co.Pulley((600.0, -250.0), 100.0, 0.3, torque=8e-3), co.Pulley((250.0, -200.0), 80.0, 0.3)]
    a = solve_drive(co.BeltDrive(pulleys, pretension=T0), xi=1 / 12, limit=False)
    b = solve_drive(co.BeltDrive(pulleys[1:] + pulleys[:1], driver=3, pretension=T0), xi=1 / 12, limit=False)
    idler = a.contacts[3]
    assert idler.wrap > 0 and idler.torque == pytest.approx(0, abs=1e-12) and idler.sticks
    assert np.allclose(np.roll(b.tensions, 1), a.tensions, rtol=1e-8, atol=0)
    for k in range(4):
        x, y = a.contacts[k], b.contacts[(k - 1) % 4]
        assert x.adhesion == pytest.approx(y.adhesion, abs=1e-7) and x.slip == pytest.approx(y.slip, abs=1e-7)
        assert a.speed_ratio[k] == pytest.approx(b.speed_ratio[(k - 1) % 4], abs=1e-12)
    assert a.driver_torque == pytest.approx(b.driver_torque, rel=1e-8)
    assert np.max(np.abs(a.tensions - a.string.tensions)) < 1e-2 * T0


@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_a_wrapped_idler_is_one_frictionless_arc_whatever_its_friction(mu):
    """(B10) An idler carries no torque, so it never slips: one adhesion arc, frictionless, its
    lift-off force normal. Its friction coefficient cannot matter (mu = 0 and 0.3 give one answer),
    and the first integral n1 + xi k^2 / 2 carries one tension across it."""
    def drive(m):
        return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=2e-2),
                             co.Pulley((200.0, -200.0), 100.0, m)], pretension=T0)

    sol = solve_drive(drive(mu), xi=1 / 12, limit=False)
    ref = solve_drive(drive(0.3 - mu), xi=1 / 12, limit=False)
    idler = sol.contacts[2]
    assert idler.wrap > 1 and idler.slip == 0 and idler.torque == 0 and idler.friction_liftoff == 0
    assert sol.tensions[1] == pytest.approx(sol.tensions[2], rel=1e-8)  # (the scheme's error in it: 1.5e-9)
    assert np.allclose(sol.tensions, ref.tensions, rtol=1e-12, atol=0)


def test_a_generator_is_the_same_drive_with_the_other_pulley_as_its_driver():
    """A pulley with a negative load torque feeds power in: its tension falls along travel (s = -1,
    the driver's contact, B5), and the driver brakes (s = +1). It is the same physical drive as the
    one driven from that pulley with the driver's computed torque as a load on the other."""
    p0, p1 = co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3)
    gen = solve_drive(co.BeltDrive([p0, replace(p1, torque=-1e-2)], pretension=T0), xi=1 / 12, limit=False)
    assert gen.driver_torque < 0 and gen.contacts[1].friction_liftoff == 0 < gen.contacts[0].friction_liftoff
    other = solve_drive(co.BeltDrive([replace(p1, torque=0.0), replace(p0, torque=gen.contacts[0].torque)],
                                     driver=0, pretension=T0), xi=1 / 12, limit=False)
    assert np.roll(other.tensions, 1) == pytest.approx(gen.tensions, rel=1e-9)
    assert other.contacts[0].torque == pytest.approx(-1e-2, rel=1e-9)
    for a, b in zip(gen.contacts, other.contacts[::-1]):
        assert a.slip == pytest.approx(b.slip, abs=1e-8) and a.adhesion == pytest.approx(b.adhesion, abs=1e-8)


def test_the_mesh_is_converged(bent, fine):
    """Doubling the mesh moves the tensions by < 1e-8 T0 (1.2e-9 measured) and the arcs by < 1e-8 rad."""
    assert np.max(np.abs(fine.tensions - bent.tensions)) < 1e-8 * T0
    for a, b in zip(fine.contacts, bent.contacts):
        assert abs(a.slip - b.slip) < 1e-8 and abs(a.adhesion - b.adhesion) < 1e-8


def _ode_error(sol):
    """The largest difference, at the mesh points within five elastica lengths of the driver's
    lift-off, between the collocated span 0 and an ODE integration (scipy DOP853) from its start."""
    pr, xi = sol.profile, sol.xi
    nx, ny = sol.spans[0].force
    sigma = pr["s0"]
    y0 = [pr["x0"][0], pr["y0"][0], pr["th0"][0], pr["k0"][0]]

    def rhs(_, z):
        return [math.cos(z[2]), math.sin(z[2]), z[3], -(-nx * math.sin(z[2]) + ny * math.cos(z[2])) / xi]

    knots = np.arange(sigma.size) % 3 == 0  # the mesh points, where Radau IIA is of order 2K - 1 = 5
    stop = knots & (sigma <= 5 * math.sqrt(xi / T0))
    ode = solve_ivp(rhs, (0, sigma[stop][-1]), y0, t_eval=sigma[stop], rtol=1e-12, atol=1e-14, method="DOP853")
    return np.array([np.max(np.abs(ode.y[k] - pr[n][stop])) for k, n in enumerate(("x0", "y0", "th0", "k0"))])


def test_a_span_integrated_from_its_liftoff_follows_the_collocated_one(bent, fine):
    """An independent ODE integration of the free elastica from the driver's lift-off, over five
    elastica lengths: ``x' = cos th, y' = sin th, th' = k, xi k' = -n2`` (deformed arclength). The
    difference is the scheme's: small, and shrinking as h^5 when the mesh is doubled (>= 16 times)."""
    coarse, dense = _ode_error(bent), _ode_error(fine)
    assert np.all(coarse[:3] < 3e-6) and coarse[3] < 1e-7
    assert np.all(dense < coarse / 16), coarse / dense


def test_on_every_slip_arc_the_belt_creeps_the_way_its_friction_needs(bent):
    """(B3): adhesion at entry makes the sliding velocity on the slip arc ``c (n1 - n1a)``, of the sign s
    of the tension change, so the friction ``-s mu p2`` opposes it; the profile shows it (n1 moves
    monotonically away from n1a, with s) and the pressure is >= 0. With adhesion at exit the
    velocity would be ``c (n1 - n1_out)``, of sign -s: the reverse order is inadmissible."""
    for i, c in enumerate(bent.contacts):
        s = 1 if c.torque > 0 else -1
        n1 = bent.profile[f"slip_n1{i}"]
        assert n1[0] == pytest.approx(c.tension_in, rel=1e-10)
        assert np.all(s * np.diff(n1) >= 0) and s * (n1[-1] - n1[0]) > 0
        assert np.min(bent.profile[f"slip_p2{i}"]) >= -1e-15
    assert bent.contacts[0].torque < 0 < bent.contacts[1].torque


def test_a_small_load_sticks_on_its_liftoff_friction_and_a_larger_one_slips():
    """(B6): below ``mu lambda_c (R - 1/2)`` the load is held by its lift-off's friction
    ``f = Q / (R - 1/2) < mu lambda_c`` with no slip arc; above, it slips with ``f = mu lambda_c``."""
    R = two_pulley().pulleys[1].R
    small = solve_drive(two_pulley(torque=1e-3), xi=1 / 12, limit=False).contacts[1]
    assert small.sticks and abs(small.slip) < 1e-30
    assert small.friction_liftoff == pytest.approx(1e-3 / (R - 0.5), rel=1e-9)
    assert small.friction_liftoff < 0.3 * small.lambda_liftoff
    large = solve_drive(two_pulley(torque=5e-3), xi=1 / 12, limit=False).contacts[1]
    assert not large.sticks and large.slip > 0
    assert large.friction_liftoff == pytest.approx(0.3 * large.lambda_liftoff, rel=1e-9)


def test_at_a_belt_speed_the_drive_is_the_one_at_rest_in_the_effective_force():
    """(B12): at a speed w the balances hold in ``N = n - w^2 (1 + n1) d1`` and the stretch is
    ``(1 + N1) / (1 - w^2)``; so the drive at speed is the one at rest whose belt is ``1 / (1 - w^2)``
    longer, its tensions the effective ones (the string's (10), with bending). Against creep theory at
    the same speed the slip arcs differ by about ``sqrt(xi / N0) / R``, ``N0 = T0 - w^2 (1 + T0)``."""
    w = 0.02
    moving = solve_drive(two_pulley(speed=w), xi=1 / 12, limit=False)
    still = solve_drive(two_pulley(pretension=None, length=moving.unstretched_length / (1 - w * w)), xi=1 / 12,
                        limit=False)
    # (Each solve grades its mesh on its own estimate of the elastica length, so they agree to the
    # discretization error, ~1e-8, not to rounding.)
    assert np.allclose(moving.effective_tensions, still.tensions, rtol=1e-7, atol=0)
    assert moving.tensions == pytest.approx((moving.effective_tensions + w * w) / (1 - w * w), rel=1e-12)
    for a, b in zip(moving.contacts, still.contacts):
        assert a.slip == pytest.approx(b.slip, abs=1e-7) and a.torque == pytest.approx(b.torque, rel=1e-7)
    assert moving.speed_ratio == pytest.approx(still.speed_ratio, abs=1e-11)
    string = co.string_drive(two_pulley(speed=w))
    N0 = T0 - w * w * (1 + T0)
    for c, s, p in zip(moving.contacts, string.contacts, two_pulley().pulleys):
        assert 0.4 < (s.slip - c.slip) / (math.sqrt(moving.xi / N0) / p.R) < 1.2
    assert np.max(np.abs(moving.tensions - string.tensions)) < 3e-3 * T0


def test_gross_slip_is_located_directly_and_holds_just_below_it(ladder):
    """(B13), (B14): lambda* solves for the load factor at which the first pulley is exhausted (here the
    driver: its adhesion arc gone and its touch-down's friction at mu times its normal force). Just
    below it the drive holds, with the driver past its adhesion arc; just above it is refused. It is
    below creep theory's lambda*, by the thick belt's 1.2%, nearly the same at xi / 16. The largest
    torque is the driver's at lambda*, which with bending is not lambda* times its torque at the given
    load (the lift-off's friction makes the torques not linear in the load), if nearly."""
    bent, fine_xi = ladder[0], ladder[2]
    string = co.string_drive(two_pulley())
    assert bent.slips_first == fine_xi.slips_first == string.slips_first == 0
    assert 0.98 * string.max_factor < bent.max_factor < fine_xi.max_factor < string.max_factor
    q = two_pulley().pulleys[1].torque
    top = solve_drive(two_pulley(torque=bent.max_factor * q * (1 - 1e-9)), xi=1 / 12, limit=False)
    assert bent.max_torque == pytest.approx(top.driver_torque, rel=1e-8)
    assert 1e-7 < abs(bent.max_torque / (bent.max_factor * bent.driver_torque) - 1) < 1e-4
    below = solve_drive(two_pulley(torque=0.99 * bent.max_factor * q), xi=1 / 12, limit=False)
    driver = below.contacts[0]
    assert driver.adhesion == 0 and 0 < driver.friction_touchdown < 0.3 * (driver.lambda_touchdown
                                                                          + driver.lambda_liftoff)
    assert min(below.margins.values()) >= -1e-9
    with pytest.raises(NoEquilibriumError, match="gross slip"):
        solve_drive(two_pulley(torque=1.01 * bent.max_factor * q), xi=1 / 12, limit=False)


def test_past_its_adhesion_arc_the_drivers_speed_is_the_arriving_spans_and_the_creep_creep_theorys(ladder):
    """(B14), (B9): past its adhesion arc the driver sticks only at the entry of its touch-down (the
    adhesion comes first, B3), where the strain is the arriving span's, ``n1a + f_b``; so its surface
    speed is ``c (1 + n1a + f_b)``. Then the creep stays creep theory's (Euler-Grashof, at the same
    factor) less the bending offset ``xi / 2 (1 / R_d^2 - 1 / R_k^2)`` that it has with an adhesion arc,
    changed only by the first integral's ``f_b / (2 R_d)`` (``k(b-) = -1/R + f_b / (2 xi)``):
    observed -1.219e-5 at half lambda*, -1.167e-5 at 0.99 lambda* (+5.2e-7, ``f_b / (2 R_d) = 5.23e-7``).
    The strain just past touch-down, ``n1a``, the speed before, gave -6.44e-5 there, the creep falling
    with the load."""
    lam = ladder[0].max_factor
    R = two_pulley().pulleys[0].R
    off = []
    for f in (0.5, 0.99):
        drive = replace(two_pulley(), factor=f * lam)
        sol = solve_drive(drive, xi=1 / 12, limit=False)
        off.append((sol.creep[1] - co.string_drive(drive).creep[1], sol.contacts[0]))
    (half, d_half), (top, d_top) = off
    assert d_half.adhesion > 0 and abs(d_half.friction_touchdown) < 1e-15  # before: an adhesion arc, no friction
    assert d_top.adhesion == 0 and d_top.friction_touchdown > 0   # past it
    assert abs(top - half) < 0.1 * abs(half)
    assert top - half == pytest.approx(d_top.friction_touchdown / (2 * R), rel=0.1)
    assert sol.speed_ratio[1] == pytest.approx((1 + sol.contacts[1].tension_in)
                                               / (1 + d_top.tension_in + d_top.friction_touchdown), abs=1e-15)


def load_first(torque=1e-2):
    """The two pulleys swapped in size: the load (the smaller) slips first."""
    return co.BeltDrive([co.Pulley((0.0, 0.0), 200.0, 0.3), co.Pulley((400.0, 0.0), 100.0, 0.3, torque=torque)],
                        pretension=T0)


@pytest.mark.parametrize("make, q", [(two_pulley, 2e-2), (load_first, 1e-2)], ids=["driver_first", "load_first"])
def test_at_gross_slip_the_pulley_is_the_open_routes_sliding_arc(make, q):
    """Issue 27's check: at lambda* the first pulley's whole contact slides, so it is the open route's
    sliding regime on that pulley (f0 the slack span's tension, the pull lines the spans' force lines;
    the driver's read against travel, its side mirrored): the route solver's fl / f0 is the drive's
    T_tight / T_slack. On a load (B15) the touch-down's normal force has gone into the slip arc's layer,
    as on the route's frictional arc."""
    limit = solve_drive(make(torque=q), xi=1 / 12)
    k = limit.slips_first
    assert k == co.string_drive(make(torque=q)).slips_first
    assert 0.98 * co.string_drive(make(torque=q)).max_factor < limit.max_factor
    at = solve_drive(make(torque=limit.max_factor * q * (1 - 1e-9)), xi=1 / 12, limit=False)
    c = at.contacts[k]
    assert c.adhesion == 0
    n_in, n_out = np.array(at.spans[k - 1].force), np.array(at.spans[k].force)
    t_in, t_out = np.linalg.norm(n_in), np.linalg.norm(n_out)
    p = make().pulleys[k]
    if k == 0:  # the driver: tension falls along travel, read it backward
        assert c.friction_touchdown == pytest.approx(0.3 * (c.lambda_touchdown + c.lambda_liftoff), rel=1e-6)
        route = co.Route([co.Pulley(p.center, p.d, p.mu, side="left")], tuple(n_out / t_out), tuple(-n_in / t_in))
        f0, ratio = t_out, t_in / t_out
    else:
        assert c.lambda_touchdown == pytest.approx(0, abs=1e-8 * T0)  # (1e-9 below lambda*)
        route = co.Route([co.Pulley(p.center, p.d, p.mu, side="right")], tuple(-n_in / t_in), tuple(n_out / t_out))
        f0, ratio = t_in, t_out / t_in
    sol = co.solve_route(f0, route, xi=1 / 12, ell=600.0, extensible=True, alternatives=False, stability=False)
    assert sol.ratio == pytest.approx(ratio, rel=1e-8)
    # (B11) with the touch-down's friction (B14): sum Q / R = sum (f_b^2 - f^2) / (8 xi), nonzero here.
    R = np.array([p.R for p in at.drive.pulleys])
    Q, f, fb = (np.array([getattr(c, k) for c in at.contacts]) for k in ("torque", "friction_liftoff",
                                                                         "friction_touchdown"))
    assert np.sum(Q / R) == pytest.approx(np.sum(fb ** 2 - f ** 2) / (8 * at.xi), rel=1e-2)


def test_the_torque_sweep_follows_one_continuation_up_to_gross_slip(bent):
    """sweep_drive_bending: the factors in order on one continuation; past gross slip the sweep ends
    with the state at lambda* (the driver's adhesion arc gone) and lists the factors it did not solve.
    Each point is solve_drive's answer at that factor; the slip arcs and the creep grow with the load."""
    res = sweep_drive_bending(two_pulley(), [0.0, 1.0, 2.0, 3.0, 5.0], xi=1 / 12)
    assert res.factors[:4].tolist() == [0.0, 1.0, 2.0, 3.0] and res.at_limit and res.skipped.tolist() == [5.0]
    assert res.max_factor == pytest.approx(bent.max_factor, rel=1e-9) == res.factors[-1]
    assert res.max_torque == pytest.approx(bent.max_torque, rel=1e-9) == res.driver_torque[-1]
    # each point's drive and creep theory beside it are at its own factor
    assert [s.drive.factor for s in res.solutions] == res.factors.tolist()
    assert res.solutions[2].string.driver_torque == pytest.approx(2 * bent.string.driver_torque, rel=1e-12)
    assert res.tensions[1] == pytest.approx(bent.tensions, rel=1e-9)
    assert np.all(np.diff(res.slip, axis=0) > 0) and np.all(np.diff(res.creep[:, 1]) > 0)
    assert res.solutions[-1].contacts[0].adhesion == 0 and "gross slip" in res.stopped
    with pytest.raises(ValueError, match="factors"):
        sweep_drive_bending(two_pulley(), [1.0, 0.5])


def test_the_drives_factor_scales_its_loads(bent):
    """BeltDrive.factor: the drive at factor 0.5 is the drive with half the load torque (to the
    solver's accuracy), creep theory beside it at the same factor; the limit is on the pulleys'
    torques and does not depend on the factor run at."""
    half = solve_drive(replace(two_pulley(), factor=0.5), xi=1 / 12)
    halved = solve_drive(two_pulley(torque=1e-2), xi=1 / 12, limit=False)
    assert half.drive.factor == 0.5 and half.string.drive.factor == 0.5
    assert half.tensions == pytest.approx(halved.tensions, rel=1e-9)
    assert half.driver_torque == pytest.approx(halved.driver_torque, rel=1e-9)
    assert half.driver_torque < 0.51 * bent.driver_torque
    assert (half.max_factor, half.slips_first) == (pytest.approx(bent.max_factor, rel=1e-8), bent.slips_first)
    assert half.max_torque == pytest.approx(bent.max_torque, rel=1e-8)
    zero = solve_drive(replace(two_pulley(), factor=0.0), xi=1 / 12)
    # (0 to the discretisation's error in a torque that is exactly 0, as SLIP_TOL allows for)
    assert abs(zero.driver_torque) < 1e-7 * bent.driver_torque and all(c.slip < 1e-6 for c in zero.contacts)
    assert zero.max_factor == pytest.approx(bent.max_factor, rel=1e-8)


def test_the_picture_draws_each_arc_from_its_touchdown_to_its_liftoff_and_the_numbers_read_back(bent):
    """plot(): one adhesion and one slip arc per slipping pulley, on the contact circle, the slip arc
    ending at the lift-off where the span starts; as_dict() is JSON; summary() names every pulley."""
    import json

    from capstan_ocp.plot_drives import ADHESION, SLIP

    ax = bent.plot()
    lines = ax.get_lines()
    slips = [ln for ln in lines if ln.get_color() == SLIP]
    assert len(slips) == 2 and len([ln for ln in lines if ln.get_color() == ADHESION]) == 2
    for ln, c, p in zip(slips, bent.contacts, bent.drive.pulleys):
        end = np.array([ln.get_xdata()[-1], ln.get_ydata()[-1]])
        span = bent.profile[f"x{c.pulley}"][0], bent.profile[f"y{c.pulley}"][0]
        assert end == pytest.approx(np.array(span), abs=1e-9)
        assert np.hypot(*(end - np.array(p.center))) == pytest.approx(p.R, rel=1e-12)
    data = json.loads(json.dumps(bent.as_dict()))
    assert data["contacts"][1]["torque"] == pytest.approx(2e-2) and data["max_factor"] == bent.max_factor
    assert all(f"pulley {i}:" in bent.summary() for i in range(2))


def test_gross_slip_is_refused_at_its_limit(bent):
    """Past what friction can hold: NoEquilibriumError naming the limit itself, lambda* located
    directly (B13), not the step of the march where it failed: the share of the asked torques the
    drive holds is lambda* over the asked factor, and the driver's torque there is the max_torque
    of the drive below it (five times these loads: 0.1 against 0.02)."""
    with pytest.raises(NoEquilibriumError, match="gross slip") as exc:
        solve_drive(two_pulley(torque=0.1), xi=1 / 12, limit=False)
    share, torque = (float(x) for x in re.search(r"at most ([0-9.e-]+) times them \(a driver torque of "
                                                  r"([0-9.e-]+) EA H\)", str(exc.value)).groups())
    assert share == pytest.approx(bent.max_factor / 5, rel=1e-5)
    assert torque == pytest.approx(bent.max_torque, rel=1e-5)


def test_tol_doubles_the_mesh_until_two_meshes_agree():
    """``tol``: the answer of the first mesh pair that agrees to tol (here at once: 1e-6)."""
    sol = solve_drive(two_pulley(), xi=1 / 12, tol=1e-6, limit=False)
    ref = solve_drive(two_pulley(), xi=1 / 12, mesh=96, limit=False)
    assert np.max(np.abs(sol.tensions - ref.tensions)) < 1e-12


def test_a_loaded_pulley_with_no_friction_is_refused_as_gross_slip():
    drive = co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.0, torque=1e-3)],
                         pretension=T0)
    with pytest.raises(NoEquilibriumError, match="pulley 1 .*no friction"):
        solve_drive(drive)


def _point_joint(sol, i):
    """What the spans' end states say of pulley i's point contact: the arriving span's strain and the force
    jump ``n_out - n_in`` resolved on the point's tangent d1 and its ``sigma d2``, the curvatures on both sides."""
    N, pr, p = len(sol.drive.pulleys), sol.profile, sol.drive.pulleys[i]
    jin, jout = (i - 1) % N, i
    th = pr[f"th{jin}"][-1]
    d1, d2 = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
    n_in, n_out = np.array(sol.spans[jin].force), np.array(sol.spans[jout].force)
    jump = n_out - n_in
    return n_in @ d1, jump @ d1, jump @ (p.sigma * d2), pr[f"k{jin}"][-1], pr[f"k{jout}"][0]


def test_a_loaded_point_holds_its_torque_by_a_friction_below_its_limit(loaded_point):
    """(B10) A load wrapped by less than the elastica's 2 l / R (the backside pulley of 0.17 rad, 2 l / R = 0.60)
    is touched at a point that carries friction ``f`` along ``-d1`` with ``0 <= f <= mu lambda``. Read off the
    spans' end states: the force jumps by ``f d1 - lambda sigma d2``, the curvature by ``sigma f / (2 xi)``
    (the friction on the inner face); the torque ``Q = f (R - 1/2)`` gives ``f = Q / (R - 1/2)`` exactly. The
    margins are ``f / T0`` (the sign s = +1 of a load), ``(mu lambda - f) / T0`` and, on each side,
    ``R sigma k + 1``."""
    sol = loaded_point
    c, p = sol.contacts[2], sol.drive.pulleys[2]
    assert c.kind == "point" and c.sticks and c.torque == pytest.approx(1e-4, rel=1e-10)
    assert c.friction_liftoff == pytest.approx(1e-4 / (p.R - 0.5), rel=1e-12)
    n1_in, f, minus_lambda, k_in, k_out = _point_joint(sol, 2)
    assert f == pytest.approx(c.friction_liftoff, rel=1e-9)
    assert -minus_lambda == pytest.approx(c.lambda_touchdown, rel=1e-9)
    assert k_out - k_in == pytest.approx(p.sigma * f / (2 * sol.xi), rel=1e-8)
    assert sol.margins["friction_sign2"] == pytest.approx(f / T0, rel=1e-9) and f > 0
    assert sol.margins["friction_limit_point2"] == pytest.approx((p.mu * c.lambda_touchdown - f) / T0, rel=1e-9)
    assert 0 < f < p.mu * c.lambda_touchdown
    sides = [p.R * p.sigma * k_in + 1, p.R * p.sigma * k_out + 1]
    assert sol.margins["curvature2"] == pytest.approx(min(sides), rel=1e-9) and min(sides) > 0
    assert sides[1] > sides[0]  # a load's friction unbends the departing side (as at B4's lift-off)
    assert min(sol.margins.values()) >= -1e-9
    # The torque balance (B11) with a point: across it n1 + xi k^2 / 2 jumps by Q / R + f^2 / (8 xi)
    # + f (R sigma k(a-) + 1) / (2 R), the last term the point's (its arriving curvature is not the circle's).
    R = np.array([q.R for q in sol.drive.pulleys])
    Q = np.array([k.torque for k in sol.contacts])
    fl = np.array([k.friction_liftoff for k in sol.contacts])
    point = f * sides[0] / (2 * p.R)
    assert abs(point) > 100 * np.sum(fl ** 2) / (8 * sol.xi)
    assert np.sum(Q / R) == pytest.approx(-np.sum(fl ** 2) / (8 * sol.xi) - point, rel=1e-3)  # observed 4e-5


def test_a_loaded_points_pulley_turns_at_the_arriving_spans_strain(loaded_point, point_driver):
    """(B10), (B3): the point sticks at its entry, so its pulley's surface speed is the arriving span's strain
    ``n1(a-)`` (read off that span's end), not the departing one's, ``n1(a-) + f``; on a load and on a driver
    touched at a point (then the reference of every speed ratio)."""
    sol = loaded_point
    n1_in, f, _, _, _ = _point_joint(sol, 2)
    d = sol.contacts[0]
    ref = 1 + d.tension_in + d.friction_touchdown
    assert sol.speed_ratio[2] == pytest.approx((1 + n1_in) / ref, abs=1e-14)
    assert abs((1 + n1_in + f) / ref - sol.speed_ratio[2]) > 0.3 * f  # the other end would differ by f
    sol = point_driver
    n1_in, f, _, _, _ = _point_joint(sol, 2)
    for k, c in enumerate(sol.contacts[:2]):
        assert sol.speed_ratio[k] == pytest.approx((1 + c.tension_in + c.friction_touchdown) / (1 + n1_in), abs=1e-14)
    assert sol.creep[1] > 0  # the load is slower than the driver


def test_a_driver_touched_at_a_point_drags_the_belt_and_its_sign_condition_is_checked(point_driver, loaded_point):
    """(B10) On the driver (s = -1) the point's friction drags the belt forward: ``f = Q / (R - 1/2) < 0``,
    the margin ``s f / T0 > 0``, and its moment bends the departing side toward the pulley, so that side's
    curvature margin is the smaller. The sign condition is what the structure's s must satisfy: the loaded
    point's solution with s flipped solves that structure's equations too (a point's equations do not
    depend on s) and is refused by that margin."""
    sol = point_driver
    c, p = sol.contacts[2], sol.drive.pulleys[2]
    assert c.kind == "point" and sol.drive.driver == 2
    assert c.friction_liftoff == pytest.approx(c.torque / (p.R - 0.5), rel=1e-12) and c.friction_liftoff < 0
    assert sol.driver_torque == pytest.approx(-c.torque) and sol.driver_torque > 0
    assert sol.margins["friction_sign2"] == pytest.approx(-c.friction_liftoff / T0, rel=1e-9)
    _, f, _, k_in, k_out = _point_joint(sol, 2)
    assert f == pytest.approx(c.friction_liftoff, rel=1e-9)
    sides = [p.R * p.sigma * k_in + 1, p.R * p.sigma * k_out + 1]
    assert sides[1] < sides[0] and sol.margins["curvature2"] == pytest.approx(sides[1], rel=1e-9)
    assert min(sol.margins.values()) >= -1e-9
    # The loaded point's state, checked as if its s were -1.
    drive = point_load()
    ctx, w = start_at_zero_torque(drive, 1 / 12, 48, T0)
    w, par = march(ctx, w, 0.0, 1.0, 4)
    st = replace(ctx["st"], signs=ctx["st"].signs[:2] + (-1,))
    nlp = loop_nlp(st)
    nlp.solver()
    assert np.max(np.abs(np.asarray(nlp.G(w, par)))) < 1e-9  # the same state solves it
    with pytest.raises(NoEquilibriumError, match="friction_sign2 < 0"):
        _check(nlp, w, par, st, "with s flipped")


def test_a_loaded_point_slips_whole_where_its_friction_reaches_mu_lambda():
    """(B10), (B13): where ``f`` reaches ``mu lambda`` the whole point slides: the pulley's gross slip,
    located directly (``max_factor``, ``slips_first``). Just below, the shaft load lies inside the friction
    cone, ``|tangential| / normal = f / lambda -> mu`` (read off the spans' forces); just above, refused. The
    point's limit torque, 1.71e-3 EA H (the driver's 1e-3 factored too), is 6% above creep theory's capstan
    on the same string wrap: the point's normal force is 9% above the string's ``2 T sin(beta / 2)``."""
    drive = point_load(1.5e-3)
    sol = solve_drive(drive, xi=1 / 12)
    assert sol.slips_first == 2 and 1 < sol.max_factor
    string = co.string_drive(drive)
    assert string.slips_first == 2 and 1.0 < sol.max_factor / string.max_factor < 1.1
    top = solve_drive(replace(drive, factor=(1 - 1e-6) * sol.max_factor), xi=1 / 12, limit=False)
    c, p = top.contacts[2], drive.pulleys[2]
    _, f, minus_lambda, _, _ = _point_joint(top, 2)
    assert abs(f / -minus_lambda) == pytest.approx(p.mu, rel=1e-4) and f / (p.mu * c.lambda_touchdown) < 1
    assert sol.max_torque == pytest.approx(top.driver_torque, rel=1e-5)
    with pytest.raises(NoEquilibriumError, match="gross slip: pulley 2"):
        solve_drive(replace(drive, factor=1.01 * sol.max_factor), xi=1 / 12, limit=False)


@pytest.mark.parametrize("kw, word", [({"xi": 0.0}, "xi"), ({"xi": float("nan")}, "xi"), ({"mesh": 7}, "mesh"),
                                      ({"mesh": 3.0}, "mesh"), ({"tol": -1.0}, "tol"), ({"steps": 0}, "steps")])
def test_bad_arguments_are_refused_naming_them(kw, word):
    with pytest.raises(ValueError, match=word):
        solve_drive(two_pulley(), **kw)


def test_a_slack_belt_and_a_non_drive_are_refused_naming_them():
    with pytest.raises(ValueError, match="pretension"):
        solve_drive(two_pulley(pretension=0.0))
    with pytest.raises(ValueError, match="drive"):
        solve_drive("drive")


def test_an_idler_that_turns_from_a_point_into_an_arc_before_gross_slip():
    """(B10) with (B13): the backside idler pressed in to a wrap of 0.548 rad is a point at the load (less
    than the elastica's 2 l / R = 0.57 there) and an arc near gross slip, where the tight span's l is
    shorter. solve_drive meets the switch between its last step and lambda* (it refused there, the point
    bending the belt into the idler); the sweep meets it on its way. Both give one lambda*, below creep
    theory's, with the idler an arc and every margin held."""
    drive = co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3, side="right"),
                          co.Pulley((400.0, 0.0), 200.0, 0.3, side="right", torque=2e-2),
                          co.Pulley((200.0, -55.0), 60.0, 0.3, side="left")], pretension=T0)
    assert drive.loop.wraps[2] == pytest.approx(0.548, abs=1e-3)
    sol = solve_drive(drive, xi=1 / 12)
    assert sol.contacts[2].wrap == 0 and sol.slips_first == 0
    res = sweep_drive_bending(drive, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0], xi=1 / 12)
    assert res.at_limit and res.max_factor == pytest.approx(sol.max_factor, rel=1e-9)
    assert res.max_torque == pytest.approx(sol.max_torque, rel=1e-9)
    end = res.solutions[-1]
    assert end.contacts[2].wrap > 0 and end.contacts[2].sticks and min(end.margins.values()) >= -1e-9
    assert 0.9 * co.string_drive(drive).max_factor < sol.max_factor < co.string_drive(drive).max_factor


def test_a_loaded_point_turns_into_a_sticking_arc_where_its_curvature_margin_fails():
    """(B10) with (B6): the backside pulley pressed in to 0.548 rad (below the elastica's 2 l / R = 0.57) and
    carrying 1e-4 EA H is a loaded point at the given torques. As the tight span tightens along the load
    factor, the arriving side's curvature margin ``R sigma k(a-) + 1`` falls through 0 and the point becomes an
    arc that sticks on its lift-off's friction ``f = Q / (R - 1/2)``. The switch is continuous: the point's
    margin and the arc's wrap, each extrapolated linearly from its side, vanish at one factor (observed
    1.09593 and 1.09594), and gross slip is then located with the pulley an arc."""
    drive = co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3, side="right"),
                          co.Pulley((400.0, 0.0), 200.0, 0.3, side="right", torque=2e-2),
                          co.Pulley((200.0, -55.0), 60.0, 0.3, side="left", torque=1e-4)], pretension=T0)
    R = drive.pulleys[2].R
    sol = {f: solve_drive(replace(drive, factor=f), xi=1 / 12, limit=False) for f in (1.09, 1.095, 1.105, 1.11)}
    for f in (1.09, 1.095):
        assert sol[f].contacts[2].kind == "point" and sol[f].margins["curvature2"] > 0
    for f in (1.105, 1.11):
        c = sol[f].contacts[2]
        assert c.kind == "arc" and c.sticks and abs(c.slip) < 1e-15 and c.wrap > 0
        assert c.torque == pytest.approx(f * 1e-4, rel=1e-10)
        assert c.friction_liftoff == pytest.approx(f * 1e-4 / (R - 0.5), rel=1e-9)
        assert c.friction_liftoff < 0.3 * c.lambda_liftoff
        assert min(sol[f].margins.values()) >= -1e-9

    def zero(a, b, y):  # where the line through (a, y(a)), (b, y(b)) vanishes
        return a - y(a) * (b - a) / (y(b) - y(a))

    at_point = zero(1.09, 1.095, lambda f: sol[f].margins["curvature2"])
    at_arc = zero(1.105, 1.11, lambda f: sol[f].contacts[2].wrap)
    assert 1.095 < at_point < 1.105 and at_arc == pytest.approx(at_point, abs=1e-4)
    top = solve_drive(drive, xi=1 / 12)
    assert top.contacts[2].kind == "point" and top.slips_first == 0
    assert 1.0 < top.max_factor < co.string_drive(drive).max_factor


def test_a_driver_point_turns_into_an_arc_past_its_adhesion_arc_where_its_curvature_margin_fails():
    """(B10) with (B14): the backside pulley pressed in to 0.570 rad drives the load, touched at a point whose
    friction ``f = Q / (R - 1/2) < 0`` drags the belt. As its arriving span tightens, its curvature margin
    falls through 0 and the point becomes the driver's arc past its adhesion arc: a slip arc after the
    touch-down's friction ``f_b``, which takes the point's ``-f``. The switch is continuous: the point's margin
    and the arc's wrap vanish at one factor (observed 5.90146 and 5.90163), where ``-f`` and ``f_b`` agree
    (observed to 3.4e-5)."""
    drive = co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3, side="right"),
                          co.Pulley((400.0, 0.0), 200.0, 0.3, side="right", torque=1e-3),
                          co.Pulley((200.0, -53.0), 60.0, 0.3, side="left")], driver=2, pretension=T0)
    sol = {f: solve_drive(replace(drive, factor=f), xi=1 / 12, limit=False) for f in (5.8, 5.85, 5.95, 6.0)}
    for f in (5.8, 5.85):
        c = sol[f].contacts[2]
        assert c.kind == "point" and c.friction_liftoff < 0 and sol[f].margins["curvature2"] > 0
    for f in (5.95, 6.0):
        c = sol[f].contacts[2]
        assert c.kind == "arc" and c.adhesion == 0 and c.slip > 0 and c.friction_touchdown > 0
        assert c.friction_touchdown < 0.3 * (c.lambda_touchdown + c.lambda_liftoff)
        assert min(sol[f].margins.values()) >= -1e-9

    def at(a, b, y, x=None):  # where the line through (a, y(a)), (b, y(b)) vanishes, or its value at x
        return a - y(a) * (b - a) / (y(b) - y(a)) if x is None else y(a) + (y(b) - y(a)) * (x - a) / (b - a)

    switch = at(5.8, 5.85, lambda f: sol[f].margins["curvature2"])
    assert 5.85 < switch < 5.95
    assert at(5.95, 6.0, lambda f: sol[f].contacts[2].wrap) == pytest.approx(switch, abs=1e-3)
    f_point = at(5.8, 5.85, lambda f: sol[f].contacts[2].friction_liftoff, switch)
    f_arc = at(5.95, 6.0, lambda f: sol[f].contacts[2].friction_touchdown, switch)
    assert -f_point == pytest.approx(f_arc, rel=1e-3)
