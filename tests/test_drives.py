"""Belt drives in the string limit (issue 27's first layer): the loop's geometry and creep theory.

Each test derives its fact (docs/drives.md, equations (1)-(8)); the independent checks integrate
the unstretched length with scipy's quad and locate the tension level and the gross-slip torque
with brentq, none of them through the module's closed forms.
"""
from __future__ import annotations

import ast
import math
import pathlib
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import capstan_ocp as co
from capstan_ocp.drive_string import span_offsets, unstretched_length
from capstan_ocp.drives import drive_loop
from capstan_ocp.errors import NoEquilibriumError
from capstan_ocp.routes import Pulley, Route

MU = 0.3


def two(torque=0.02, d1=100.0, d2=200.0, c=400.0, pretension=1e-3, mu=MU, **kw):
    """The open two-pulley drive: the driver at the origin, the load c to its right, both clockwise."""
    return co.BeltDrive([Pulley((0.0, 0.0), d1, mu, "right"), Pulley((c, 0.0), d2, mu, "right", torque=torque)],
                        pretension=pretension, **kw)


def serpentine(torque=2e-2, pretension=1e-3):
    """The issue's scene: a driver, a load, and a backside idler under the lower span."""
    return co.BeltDrive([Pulley((0.0, 0.0), 100.0, MU, "right"), Pulley((400.0, 0.0), 200.0, MU, "right", torque=torque),
                         Pulley((200.0, -90.0), 60.0, MU, "left")], driver=0, pretension=pretension)


def scaled(drive, factor):
    """The same drive with every load torque times ``factor``."""
    return replace(drive, pulleys=[replace(p, torque=factor * p.torque) for p in drive.pulleys])


def cross(a, b) -> float:
    """The z component of a x b in the plane."""
    return float(a[0] * b[1] - a[1] * b[0])


def quad_length(sol) -> float:
    """The unstretched length (4) by quadrature: each span at its tension, each arc at T(phi)
    (constant on the adhesion arc; on the slip arc the effective tension N = T - w^2 (1 + T) is
    exponential, read off the contact's numbers)."""
    w2 = sol.drive.speed ** 2
    total = sum(s.length / (1 + s.tension) for s in sol.spans)
    for c, q in zip(sol.contacts, sol.drive.pulleys):
        start = c.adhesion
        sign = math.copysign(1.0, c.tension_out - c.tension_in)
        N_in = c.tension_in - w2 * (1 + c.tension_in)

        def tension(phi, c=c, start=start, sign=sign, mu=q.mu, N_in=N_in):
            if phi <= start:
                return c.tension_in
            return (N_in * math.exp(sign * mu * (phi - start)) + w2) / (1 - w2)

        val, _ = quad(lambda phi: q.R / (1 + tension(phi)), 0.0, c.wrap, points=[start], epsabs=0, epsrel=1e-13)
        total += val
    return total


# -- the loop's geometry -------------------------------------------------------------------------

def test_open_belt_geometry_is_the_hand_computed_one():
    """Open belt: wraps pi -/+ 2 asin((R2 - R1) / c), spans sqrt(c^2 - (R2 - R1)^2), and the
    classic belt length 2 sqrt(c^2 - dR^2) + R1 (pi - 2a) + R2 (pi + 2a)."""
    d1, d2, c = 100.0, 200.0, 400.0
    R1, R2 = (1 + d1) / 2, (1 + d2) / 2
    a = math.asin((R2 - R1) / c)
    loop = two(d1=d1, d2=d2, c=c).loop
    np.testing.assert_allclose(loop.wraps, [math.pi - 2 * a, math.pi + 2 * a], rtol=1e-14)
    np.testing.assert_allclose(loop.spans, [math.sqrt(c * c - (R2 - R1) ** 2)] * 2, rtol=1e-14)
    expected = 2 * math.sqrt(c * c - (R2 - R1) ** 2) + R1 * (math.pi - 2 * a) + R2 * (math.pi + 2 * a)
    assert math.isclose(loop.length, expected, rel_tol=1e-14)
    # The upper span leaves the driver's top (travel clockwise, the pulley on the belt's right).
    assert loop.liftoff[0][1] > 0 and loop.touchdown[1][1] > 0


def test_crossed_belt_wraps_both_pulleys_by_pi_plus_2_asin():
    """A crossed belt (the second pulley on the belt's left): both wraps pi + 2 asin((R1 + R2) / c)."""
    R1, R2, c = 50.5, 100.5, 400.0
    loop = drive_loop([Pulley((0.0, 0.0), 100.0, MU, "right"), Pulley((c, 0.0), 200.0, MU, "left")])
    np.testing.assert_allclose(loop.wraps, [math.pi + 2 * math.asin((R1 + R2) / c)] * 2, rtol=1e-14)


def test_backside_idler_wrap_is_computed_on_its_side():
    """Two equal pulleys D apart and an idler of radius r pushed delta into the lower span from
    below (on the belt's left): by symmetry the spans to and from it descend by
    gamma = asin((R + r) / s) - atan((R + r - delta) / (D / 2)), s the distance from a pulley's
    centre to the idler's; the idler is wrapped by 2 gamma, each pulley by pi + gamma, and the
    signed wraps of a loop turning once clockwise add to 2 pi."""
    D, R, r, delta = 400.0, 50.5, 20.5, 6.0
    idler = (D / 2, -R - r + delta)
    loop = drive_loop([Pulley((0.0, 0.0), 2 * R - 1, MU, "right"), Pulley((D, 0.0), 2 * R - 1, MU, "right"),
                       Pulley(idler, 2 * r - 1, MU, "left")])
    s = math.hypot(D / 2, R + r - delta)
    gamma = math.asin((R + r) / s) - math.atan2(R + r - delta, D / 2)
    np.testing.assert_allclose(loop.wraps, [math.pi + gamma, math.pi + gamma, 2 * gamma], rtol=1e-13)
    sigma = np.array([1.0, 1.0, -1.0])
    assert math.isclose(float(sigma @ loop.wraps), 2 * math.pi, rel_tol=1e-14)
    # Each tangent point is at R from its centre, and the span is normal to the radius there.
    for i, q in enumerate(loop.pulleys):
        for point, t in ((loop.touchdown[i], loop.tangents[i - 1]), (loop.liftoff[i], loop.tangents[i])):
            radius = point - np.asarray(q.center)
            assert math.isclose(float(np.hypot(*radius)), q.R, rel_tol=1e-14)
            assert abs(float(radius @ t)) < 1e-12 * q.R


# -- creep theory ----------------------------------------------------------------------------------

def test_zero_torque_every_span_at_the_pretension():
    """No torque: (1) gives one tension everywhere, no slip arcs, (4) gives L / (1 + T) = L0 so
    T = pretension, and (5) gives every pulley the driver's surface speed."""
    sol = co.string_drive(serpentine(torque=0.0, pretension=2.5e-3))
    np.testing.assert_allclose(sol.tensions, 2.5e-3, rtol=1e-12)
    assert all(c.slip == 0 and c.adhesion == c.wrap and c.torque == 0 for c in sol.contacts)
    assert sol.speed_ratio == (1.0, 1.0, 1.0) and sol.creep == (0.0, 0.0, 0.0)
    assert sol.driver_torque == 0 and sol.max_torque is None and sol.slips_first is None


def test_zero_torque_keeps_the_gross_slip_torque_of_its_loads():
    """At factor 0 on the pulleys' torques the drive carries no torque (every span at the
    pretension, no slip arc), and its largest torque is still that of its load's direction: equal
    pulleys (wrap pi each) slip at once when T1 = T2 e^{mu pi}, T2 by brentq on the quadrature of
    (4) with every arc all slip, and Q* = R (T1 - T2), as at any other factor."""
    loaded = two(torque=0.01, d1=99.0, d2=99.0, pretension=2e-3)
    drive = replace(loaded, factor=0.0)
    sol = co.string_drive(drive)
    np.testing.assert_allclose(sol.tensions, 2e-3, rtol=1e-12)
    assert all(c.slip == 0 and c.adhesion == c.wrap and c.torque == 0 for c in sol.contacts)
    assert sol.driver_torque == 0 and sol.creep == (0.0, 0.0)
    R, L, E = drive.pulleys[0].R, sol.loop.spans[0], math.exp(MU * math.pi)

    def length(T2):
        arcs = quad(lambda phi: R / (1 + T2 * math.exp(MU * phi)), 0.0, math.pi, epsabs=0, epsrel=1e-13)[0]
        return L / (1 + T2) + L / (1 + E * T2) + 2 * arcs - drive.unstretched_length

    T2 = brentq(length, 1e-9, 1.0, xtol=1e-18, rtol=1e-15)
    assert sol.max_torque is not None and math.isclose(sol.max_torque, R * (E - 1) * T2, rel_tol=1e-10)
    assert math.isclose(sol.max_factor * 0.01, sol.max_torque, rel_tol=1e-13)  # Q* = lambda* Q (equal radii)
    assert sol.slips_first in (0, 1)
    # At that factor the first slip arc fills its wrap; past it, the drive is refused.
    at = co.string_drive(replace(drive, factor=sol.max_factor))
    assert math.isclose(at.contacts[sol.slips_first].slip, math.pi, rel_tol=1e-9)
    with pytest.raises(NoEquilibriumError, match=rf"gross slip: pulley {sol.slips_first} "):
        co.string_drive(replace(drive, factor=1.001 * sol.max_factor))


def test_a_factor_out_of_range_is_refused():
    with pytest.raises(ValueError, match=r"factor must be >= 0"):
        replace(serpentine(), factor=-0.5)
    with pytest.raises(ValueError, match=r"factor"):
        replace(serpentine(), factor=math.inf)


@pytest.mark.parametrize("torque", [5e-3, 2e-2, 4e-2])
def test_two_pulleys_obey_euler_grashof(torque):
    """T1 / T2 = exp(mu beta_s) on both pulleys, torque = (T1 - T2) R on each (the driver's the
    opposite of the motor's), and omega2 R2 / (omega1 R1) = (1 + T2) / (1 + T1)."""
    sol = co.string_drive(two(torque=torque))
    tight, slack = sol.spans[1].tension, sol.spans[0].tension   # into the driver, out of it
    assert tight > slack > 0
    for c, q in zip(sol.contacts, sol.drive.pulleys):
        assert math.isclose(tight / slack, math.exp(q.mu * c.slip), rel_tol=1e-13)
        assert math.isclose(c.adhesion + c.slip, c.wrap, rel_tol=1e-15)
        assert math.isclose(c.slip_length, q.R * c.slip, rel_tol=1e-15)
    R1, R2 = (q.R for q in sol.drive.pulleys)
    assert math.isclose(sol.contacts[1].torque, (tight - slack) * R2, rel_tol=1e-12)
    assert math.isclose(sol.contacts[1].torque, torque, rel_tol=1e-12)
    assert math.isclose(sol.driver_torque, (tight - slack) * R1, rel_tol=1e-12)
    assert math.isclose(sol.contacts[0].torque, -sol.driver_torque, rel_tol=1e-12)
    assert math.isclose(sol.speed_ratio[1], (1 + slack) / (1 + tight), rel_tol=1e-15)
    assert math.isclose(sol.creep[1], (tight - slack) / (1 + tight), rel_tol=1e-12)


def test_the_belt_is_in_balance_and_torques_are_moments():
    """(8) Around a closed loop the tension steps add to 0, so sum Q_i / R_i = 0; sum Q_i is not 0
    when the radii differ (the drive is a reduction: Q_d = -Q_load R_d / R_load). The belt's
    forces on the pulleys add to 0, their moments about any point too, and each pulley's torque
    is the moment of its own two forces about its centre: -sigma_i Q_i counter-clockwise."""
    sol = co.string_drive(serpentine())
    R = sol.loop.radii
    Q = np.array([c.torque for c in sol.contacts])
    assert abs(float(np.sum(Q / R))) < 1e-15
    assert math.isclose(float(Q.sum()), 2e-2 * (1 - R[0] / R[1]), rel_tol=1e-12)
    np.testing.assert_allclose(sol.shaft_loads.sum(axis=0), 0.0, atol=1e-17)
    t = sol.loop.tangents
    total = 0.0
    for i, (c, q) in enumerate(zip(sol.contacts, sol.drive.pulleys)):
        f_out, f_in = c.tension_out * t[i], -c.tension_in * t[i - 1]
        np.testing.assert_allclose(f_out + f_in, sol.shaft_loads[i], rtol=0, atol=1e-18)
        lever_out, lever_in = sol.loop.liftoff[i] - q.center, sol.loop.touchdown[i] - q.center
        moment = cross(lever_out, f_out) + cross(lever_in, f_in)
        assert math.isclose(moment, -q.sigma * c.torque, rel_tol=1e-9, abs_tol=1e-16)
        total += cross(sol.loop.liftoff[i], f_out) + cross(sol.loop.touchdown[i], f_in)
    assert abs(total) < 1e-13


def test_the_unstretched_length_equation_holds():
    """(4) holds at the answer to 1e-12, by the closed form and by quadrature; at a speed too (10)."""
    for drive in (two(), serpentine(), scaled(serpentine(), 3.0), replace(serpentine(), speed=0.02)):
        sol = co.string_drive(drive)
        mu = [q.mu for q in drive.pulleys]
        assert math.isclose(unstretched_length(sol.loop, mu, sol.tensions, speed=drive.speed),
                            drive.unstretched_length, rel_tol=1e-12)
        assert math.isclose(quad_length(sol), drive.unstretched_length, rel_tol=1e-12)
        assert math.isclose(sol.unstretched_length, sol.loop.length / (1 + drive.pretension), rel_tol=1e-15)


def test_an_independent_solve_finds_the_same_tensions():
    """brentq on the quadrature of (4), the tensions built from the torques by hand (two
    pulleys: slack t, tight t + Q / R2), finds the module's slack tension."""
    drive = two(torque=3e-2)
    sol = co.string_drive(drive)
    R1, R2 = (q.R for q in drive.pulleys)
    beta = sol.loop.wraps
    L = sol.loop.spans

    def length(t):
        tight = t + 3e-2 / R2
        slip = math.log(tight / t) / MU
        total = L[0] / (1 + t) + L[1] / (1 + tight)
        # the driver: enters tight, slips down to slack; the load: enters slack, slips up to tight
        for R, b, T_in, k in ((R1, beta[0], tight, -MU), (R2, beta[1], t, MU)):
            total += R * (b - slip) / (1 + T_in)
            total += quad(lambda phi: R / (1 + T_in * math.exp(k * phi)), 0.0, slip, epsabs=0, epsrel=1e-13)[0]
        return total - drive.unstretched_length

    lo = 3e-2 / R2 / math.expm1(MU * beta[0])      # the smaller wrap's gross-slip bound
    t = brentq(length, lo, 1.0, xtol=1e-16, rtol=1e-14)
    assert math.isclose(sol.spans[0].tension, t, rel_tol=1e-10)


@pytest.mark.parametrize("speed", [0.0, 0.02])
def test_the_power_lost_is_the_slip_arcs_dissipation(speed):
    """With (5), the motor's power less the loads' equals the friction's work on the slip arcs:
    there the belt slides at c (T - T_in) = c (N - N_in) / (1 - w^2) against a friction of
    |dN/ds| per length, which adds up to c (N_out - N_in)^2 / (2 (1 - w^2)) on each pulley (c the
    unstretched length's flux, N = T - w^2 (1 + T) = T at rest)."""
    sol = co.string_drive(replace(serpentine(torque=2e-2), speed=speed))
    w2 = speed ** 2
    d = sol.drive.driver
    R = sol.loop.radii
    omega = np.array(sol.speed_ratio) * (1 + sol.contacts[d].tension_in) / R   # omega_i / c
    loads = sum(c.torque * omega[i] for i, c in enumerate(sol.contacts) if i != d)
    lost = sol.driver_torque * omega[d] - loads
    dissipated = 0.5 * sum(((1 - w2) * (c.tension_out - c.tension_in)) ** 2 for c in sol.contacts) / (1 - w2)
    assert lost > 0 and math.isclose(lost, dissipated, rel_tol=1e-9)


def test_the_idler_carries_no_torque_and_changes_no_step():
    """A backside idler: T_in = T_out, no slip arc, no torque; the tension steps of (1) at the
    driver and the load are those of the same drive without the idler."""
    sol = co.string_drive(serpentine())
    idler = sol.contacts[2]
    assert idler.tension_in == idler.tension_out and idler.slip == 0 and idler.torque == 0
    # It sits on the tight side, between the load and the driver: it enters at the driver's T_in,
    # and by (5) turns at the driver's surface speed.
    assert idler.tension_in == sol.contacts[0].tension_in and sol.speed_ratio[2] == 1.0
    plain = co.string_drive(two())
    for i in (0, 1):
        assert math.isclose(sol.contacts[i].tension_out - sol.contacts[i].tension_in,
                            plain.contacts[i].tension_out - plain.contacts[i].tension_in, rel_tol=1e-12)
    assert math.isclose(sol.driver_torque, plain.driver_torque, rel_tol=1e-15)


def test_span_offsets_follow_the_torques_around_the_loop():
    """(1) from the driver: o_d = 0, then each pulley adds Q_i / R_i; a driver other than 0 too."""
    drive = co.BeltDrive([Pulley((0.0, 0.0), 50.0, MU, torque=0.01), Pulley((300.0, 0.0), 80.0, MU),
                          Pulley((150.0, -250.0), 30.0, MU, torque=0.004)], driver=1, pretension=2e-3)
    o = span_offsets(drive)
    R = [q.R for q in drive.pulleys]
    assert o[1] == 0
    assert math.isclose(o[2], 0.004 / R[2], rel_tol=1e-15)
    assert math.isclose(o[0], 0.004 / R[2] + 0.01 / R[0], rel_tol=1e-15)
    sol = co.string_drive(drive)
    assert math.isclose(sol.driver_torque, R[1] * (0.01 / R[0] + 0.004 / R[2]), rel_tol=1e-15)
    assert sol.speed_ratio[1] == 1.0


def test_the_derivative_of_the_length_is_its_finite_difference():
    sol = co.string_drive(serpentine(torque=3e-2))
    mu = [q.mu for q in sol.drive.pulleys]
    T = sol.tensions
    # (v equal on the idler's two spans: a step across it would open a slip arc there, a kink
    # of the second order that a central difference does not resolve)
    for v in (np.ones(3), np.array([0.3, 1.0, 1.0]), np.array([-2.0, 1.0, 1.0])):
        _, slope = unstretched_length(sol.loop, mu, T, v)
        h = 1e-7
        fd = (unstretched_length(sol.loop, mu, T + h * v) - unstretched_length(sol.loop, mu, T - h * v)) / (2 * h)
        assert math.isclose(slope, fd, rel_tol=1e-6)


# -- gross slip ------------------------------------------------------------------------------------

def test_gross_slip_fills_the_smaller_wrap_first():
    """Two pulleys of one mu carry the same two tensions: the one of the smaller wrap (the smaller
    pulley of an open belt) reaches T1 / T2 = exp(mu beta) first. Just below lambda* its slip arc
    fills its wrap and the ratio is exp(mu beta); the other pulley still adheres."""
    drive = two(torque=0.02)
    sol = co.string_drive(drive)
    assert sol.slips_first == 0 and sol.max_factor > 1
    assert math.isclose(sol.max_torque, sol.max_factor * sol.driver_torque, rel_tol=1e-15)
    at = co.string_drive(scaled(drive, sol.max_factor * (1 - 1e-13)))
    c = at.contacts[0]
    assert math.isclose(c.tension_in / c.tension_out, math.exp(MU * c.wrap), rel_tol=1e-10)
    assert math.isclose(c.slip, c.wrap, rel_tol=1e-10) and c.adhesion < 1e-9
    assert at.contacts[1].adhesion > 0.1
    assert math.isclose(at.driver_torque, sol.max_torque, rel_tol=1e-12)
    assert math.isclose(at.max_factor, 1.0, rel_tol=1e-10)
    # The check: the driver's ratio there is the open route's sliding answer on the same
    # pulley and wrap, in the string limit (routes.string_route).
    q = drive.pulleys[0]
    assert math.isclose(c.tension_in / c.tension_out, co.string_route(Route.single(q.d, q.mu, phi=c.wrap)).ratio,
                        rel_tol=1e-10)


def test_gross_slip_torque_agrees_with_an_independent_location():
    """Equal pulleys (wrap pi each): both slip at once when T1 = T2 e^{mu pi}; brentq on the
    quadrature of (4) with every arc all slip gives T2, and Q* = R (T1 - T2)."""
    drive = two(torque=0.01, d1=99.0, d2=99.0, pretension=2e-3)
    sol = co.string_drive(drive)
    R, L = drive.pulleys[0].R, sol.loop.spans[0]
    E = math.exp(MU * math.pi)

    def length(T2):
        arcs = quad(lambda phi: R / (1 + T2 * math.exp(MU * phi)), 0.0, math.pi, epsabs=0, epsrel=1e-13)[0]
        return L / (1 + T2) + L / (1 + E * T2) + 2 * arcs - drive.unstretched_length

    T2 = brentq(length, 1e-9, 1.0, xtol=1e-18, rtol=1e-15)
    assert math.isclose(sol.max_torque, R * (E - 1) * T2, rel_tol=1e-10)


def test_a_torque_above_the_limit_is_refused_naming_the_pulley():
    drive = serpentine()
    sol = co.string_drive(drive)
    with pytest.raises(NoEquilibriumError, match=rf"gross slip: pulley {sol.slips_first} "):
        co.string_drive(scaled(drive, 1.001 * sol.max_factor))
    co.string_drive(scaled(drive, 0.999 * sol.max_factor))   # just below: an answer


def test_a_frictionless_pulley_transmits_no_torque():
    drive = two(torque=0.01, mu=0.0)
    with pytest.raises(NoEquilibriumError, match="no friction"):
        co.string_drive(drive)
    # ...but a frictionless idler is fine.
    ok = co.BeltDrive([Pulley((0.0, 0.0), 100.0, MU), Pulley((400.0, 0.0), 200.0, MU, torque=0.01),
                       Pulley((200.0, -90.0), 60.0, 0.0, "left")], pretension=1e-3)
    assert co.string_drive(ok).contacts[2].slip == 0


# -- belt speed -------------------------------------------------------------------------------------

def test_at_zero_torque_speed_leaves_the_tension_and_lightens_the_shafts():
    """The unstretched length fixes T = T0 whatever the speed (all spans equal in (4)); the
    contact force is the effective tension N = T0 - w^2 (1 + T0), so each shaft load is the
    one at rest times N / T0."""
    w, T0 = 0.02, 1e-3
    rest, fast = (co.string_drive(replace(serpentine(torque=0.0, pretension=T0), speed=v)) for v in (0.0, w))
    np.testing.assert_allclose(fast.tensions, T0, rtol=1e-12)
    np.testing.assert_allclose(fast.shaft_loads, rest.shaft_loads * (T0 - w * w * (1 + T0)) / T0, rtol=1e-10)
    assert all(c.slip == 0 for c in fast.contacts)


def test_at_speed_the_capstan_law_holds_for_the_effective_tension():
    """(9): (T_high - w^2 (1 + T_high)) / (T_low - w^2 (1 + T_low)) = exp(mu beta_s), and the
    torque is R (1 - w^2) (T_out - T_in): the momentum flux carries part of the tension step."""
    w = 0.02
    sol = co.string_drive(replace(two(torque=0.01), speed=w))
    for c, q in zip(sol.contacts, sol.drive.pulleys):
        hi, lo = max(c.tension_in, c.tension_out), min(c.tension_in, c.tension_out)
        assert math.isclose((hi - w * w * (1 + hi)) / (lo - w * w * (1 + lo)), math.exp(q.mu * c.slip), rel_tol=1e-12)
        assert math.isclose(c.torque, q.R * (1 - w * w) * (c.tension_out - c.tension_in), rel_tol=1e-12)
    assert math.isclose(sol.contacts[1].torque, 0.01, rel_tol=1e-12)


def test_speed_lowers_the_gross_slip_torque_to_zero_at_lift_off():
    """The effective tension falls with w^2 while the ratio it may reach does not: the largest
    torque falls, to 0 as w^2 -> T0 / (1 + T0), where N vanishes at zero torque."""
    drive = serpentine(torque=1e-3, pretension=1e-3)
    top = math.sqrt(1e-3 / 1.001)
    limits = [co.string_drive(replace(drive, speed=w)).max_torque for w in (0.0, 0.3 * top, 0.6 * top, 0.9 * top)]
    assert all(a > b for a, b in zip(limits, limits[1:]))
    # (max_torque does not depend on the torques' size, only on their pattern: a small one is solvable)
    near = co.string_drive(replace(scaled(drive, 1e-5), speed=top * (1 - 1e-6)))
    assert near.max_torque < 1e-4 * limits[0]


def test_an_untensioned_belt_holds_no_torque():
    with pytest.raises(NoEquilibriumError, match="gross slip: pulley 0 .* carries no tension"):
        co.string_drive(two(torque=1e-4, pretension=0.0))
    sol = co.string_drive(two(torque=0.0, pretension=0.0))
    assert sol.tensions.tolist() == [0.0, 0.0]


def test_length_and_pretension_describe_the_same_belt():
    a = serpentine(torque=1e-2, pretension=1.5e-3)
    b = co.BeltDrive(a.pulleys, length=a.loop.length / 1.0015)
    np.testing.assert_allclose(co.string_drive(a).tensions, co.string_drive(b).tensions, rtol=1e-12)


# -- bad drives ------------------------------------------------------------------------------------

P0, P1 = Pulley((0.0, 0.0), 100.0, MU), Pulley((400.0, 0.0), 200.0, MU, torque=0.01)


@pytest.mark.parametrize("kwargs, match", [
    (dict(pulleys=[P0], pretension=1e-3), r"pulleys must hold at least 2"),
    (dict(pulleys=[P0, Pulley((100.0, 0.0), 200.0, MU)], pretension=1e-3), r"pulleys 0 and 1 overlap.*R_0 \+ R_1"),
    (dict(pulleys=[P0, "p"], pretension=1e-3), r"pulleys must be a sequence of capstan_ocp.Pulley"),
    (dict(pulleys=[P0, P1], driver=2, pretension=1e-3), r"driver must be a pulley index in 0..1"),
    (dict(pulleys=[P0, P1], driver=-1, pretension=1e-3), r"driver must be a pulley index"),
    (dict(pulleys=[P0, P1], driver=True, pretension=1e-3), r"driver must be a pulley index"),
    (dict(pulleys=[P0, P1], driver=1, pretension=1e-3), r"driver \(pulley 1\) has torque=0.01"),
    (dict(pulleys=[P0, P1], pretension=-1e-3), r"pretension must be >= 0"),
    (dict(pulleys=[P0, P1], pretension=math.nan), r"pretension must be a finite"),
    (dict(pulleys=[P0, P1], pretension=math.inf), r"pretension must be a finite"),
    (dict(pulleys=[P0, P1]), r"exactly one of pretension .* and length"),
    (dict(pulleys=[P0, P1], pretension=1e-3, length=1000.0), r"exactly one of pretension"),
    (dict(pulleys=[P0, P1], length=0.0), r"length must be in \(0, "),
    (dict(pulleys=[P0, P1], length=1e5), r"length must be in \(0, .*slack"),
    (dict(pulleys=[P0, P1], pretension=1e-3, speed=-0.01), r"speed must be >= 0"),
    (dict(pulleys=[P0, P1], pretension=1e-3, speed=0.032), r"speed must be >= 0 and below sqrt\(T0 / \(1 \+ T0\)\) = 0.0316"),
    (dict(pulleys=[P0, P1], pretension=0.0, speed=0.01), r"speed must be >= 0 and below"),
    (dict(pulleys=[P0, P1], pretension=1e-3, speed=math.nan), r"speed must be a finite"),
])
def test_bad_drives_are_refused_naming_the_argument(kwargs, match):
    with pytest.raises(ValueError, match=match):
        co.BeltDrive(**kwargs)


def test_a_loop_that_cannot_be_closed_is_refused():
    """Opposite sides at exactly R_0 + R_1 leave no tangent span; a span through a third pulley
    is no loop either."""
    touching = [Pulley((0.0, 0.0), 10.0, MU, "right"), Pulley((11.0, 0.0), 10.0, MU, "left")]
    with pytest.raises(ValueError, match="pulleys: the loop cannot be closed.*too close for a tangent span"):
        co.BeltDrive(touching, pretension=1e-3)
    through = [Pulley((0.0, 0.0), 10.0, MU), Pulley((400.0, 0.0), 10.0, MU), Pulley((200.0, 10.0), 10.0, MU)]
    with pytest.raises(ValueError, match="pulleys: the loop cannot be closed.*span from pulley 0 to pulley 1.*pulley 2"):
        co.BeltDrive(through, pretension=1e-3)


def test_a_pulley_torque_is_checked_and_a_route_refuses_one():
    with pytest.raises(ValueError, match="torque must be a finite"):
        Pulley((0.0, 0.0), 10.0, MU, torque=math.inf)
    with pytest.raises(ValueError, match="pulley 1 has torque=0.5.*only means something in a BeltDrive"):
        Route([Pulley((0.0, 0.0), 5.0, MU), Pulley((50.0, 0.0), 5.0, MU, torque=0.5)], (0, -1), (0, -1))
    assert Route([Pulley((0.0, 0.0), 5.0, MU, torque=0.0)], (0, -1), (0, -1)).pulleys[0].torque == 0.0
    with pytest.raises(ValueError, match="drive must be a capstan_ocp.BeltDrive"):
        co.string_drive(Route.single(5.0, MU))


def test_the_drive_modules_sit_on_top_of_the_routes():
    """drives imports routes (and scene, files), drive_string imports drives (and errors, and the
    picture in its plot method, which imports neither back); nothing else in the package imports
    either but the drive's own tools on top of them (no circle can pass through them). The four
    modules of the drive with bending stand in one line, each importing only those below it, and
    only the CLI and the SI layer import them from outside."""
    root = pathlib.Path(co.__file__).parent

    def imported(path):
        names = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                names.add(node.module)
        return names

    assert imported(root / "drives.py") <= {"routes", "scene", "files"}
    assert imported(root / "drive_string.py") <= {"drives", "errors", "plot_drives"}
    assert imported(root / "plot_drives.py") <= {"plot_parts", "label_placer"}
    # The drive with bending, bottom to top: its system, its path along the load, its results and
    # solve, its sweep; each imports only those below it (and nothing of the drives imports it).
    bending = ("drive_bending_nlp", "drive_bending_path", "drive_bending", "drive_bending_sweep")
    for k, name in enumerate(bending):
        assert not imported(root / f"{name}.py") & set(bending[k:]), name
    assert imported(root / "drive_bending_nlp.py") <= {"collocation", "errors", "layout", "phases"}
    for path in root.glob("*.py"):
        if path.stem not in (*bending, "__init__", "cli", "cli_sweeps", "drive_units", "whole_drive"):
            assert not imported(path) & set(bending), path.name
    # imported by none of drives, drive_string, plot_drives (whole_drive, the contact-agnostic check
    # of a drive, checks solve_drive's answer: it sits on top of it):
    on_top = ("drive_sweeps.py", "drive_units.py", *(f"{name}.py" for name in bending), "cli.py", "cli_files.py",
              "whole_drive.py")
    for path in root.glob("*.py"):
        if path.name not in ("drives.py", "drive_string.py", "__init__.py", *on_top):
            assert not imported(path) & {"drives", "drive_string"}, path.name


def test_a_load_on_a_pulley_the_belt_does_not_wrap_is_refused_with_that_reason():
    """Three equal pulleys in a line: the belt runs straight past the middle one (wraps pi, 0, pi).
    A torque there cannot be held by any tension (mu * wrap = 0): refused, saying so, and a sweep
    of it stops at the factor 0 with the same reason."""
    drive = co.BeltDrive([co.Pulley((0.0, 0.0), 20.0, 0.3), co.Pulley((100.0, 0.0), 20.0, 0.3, torque=1e-3),
                          co.Pulley((200.0, 0.0), 20.0, 0.3)], pretension=1e-3)
    assert np.allclose(drive.loop.wraps, [math.pi, 0.0, math.pi], atol=1e-12)
    with pytest.raises(co.NoEquilibriumError, match=r"pulley 1 cannot transmit these torques, the belt does not wrap it"):
        co.string_drive(drive)
    res = co.sweep_drive(drive, [0.0, 1.0])
    assert "pulley 1 holds no torque: the belt does not wrap it" in res.stopped


def test_spans_that_cross_are_warned_of():
    """A crossed two-pulley belt (one pulley on each side of the belt) has spans that cross midway
    between equal pulleys; a loop through an idler on the wrong side winds round twice (its wraps
    sum to 4 pi). Both warn with CrossedBeltWarning; the open serpentine of the example does not."""
    from capstan_ocp.drives import crossed_spans

    crossed = co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3, "right"),
                            co.Pulley((400.0, 0.0), 100.0, 0.3, "left", torque=1e-2)], pretension=1e-3)
    assert crossed_spans(crossed.loop) == [(0, 1)]
    # the two spans are mirror images through the midpoint (200, 0), where they cross
    (a, b), (c, d) = ((crossed.loop.liftoff[j], crossed.loop.touchdown[(j + 1) % 2]) for j in range(2))
    assert np.allclose((a + b) / 2, (200.0, 0.0)) and np.allclose((c + d) / 2, (200.0, 0.0))
    with pytest.warns(co.CrossedBeltWarning, match="spans 0 and 1 of the loop cross"):
        co.string_drive(crossed)
    twice = co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=2e-2),
                          co.Pulley((200.0, 0.0), 60.0, 0.3)], pretension=1e-3)
    assert math.isclose(twice.loop.wraps.sum(), 4 * math.pi, rel_tol=1e-12)
    with pytest.warns(co.CrossedBeltWarning, match="winds round twice"):
        co.string_drive(twice)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", co.CrossedBeltWarning)
        co.string_drive(co.BeltDrive.from_toml(pathlib.Path(__file__).resolve().parents[1] / "examples" / "drive.toml"))
