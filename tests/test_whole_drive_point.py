"""The contact-agnostic check (capstan_ocp.whole_drive) of solve_drive's point contact on a pulley that
carries torque (docs/drives.md, (B10), "A loaded point" and "Checked without a contact structure").

The drive: a driver d = 100, a load d = 200 of 1e-3 EA H, and a backside pulley d = 60 wrapped 0.173 rad
by the string, less than the elastica's ``2 sqrt(xi / T0) / R = 0.60``, that carries 1e-4 EA H.
solve_drive refused it once as gross slip ("a point contact holds no torque without sliding"); whole_drive,
which assumes no contact structure, held the torque on the point with its friction at 13% of its limit.
solve_drive now solves it: a point with friction ``f = Q / (R - 1/2)`` below ``mu lambda`` that sticks at
its entry. Here the two are compared, each whole_drive run started from solve_drive's answer at its own
torques (n = 640, h = 2 thicknesses).

What converges in whole_drive, and how (docs/drives.md, "The contact-agnostic check", the two-pulley
drive): the span tensions to second order (2.3e-5 EA of T0 = 1e-3 at h = 2), the torques to first; the
speed ratio does not (its touch-downs' spikes carry friction), so it is not compared. Its point is one
interval whose normal force is not quite radial, and it carries a friction of the mesh's at zero torque
(-4.11e-6 EA at n = 640, -8.9e-7 at 1280): so the point's friction is compared as the change from zero
torque, the torque's own share, and that zero-torque friction is seen in the driver's torque too.
"""
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.drive_bending import solve_drive
from capstan_ocp.errors import ConvergenceError
from capstan_ocp.whole_drive import SLIP_FRICTION, whole_drive
from capstan_ocp.whole_rod import _touching

T0 = 1e-3
N = 640  # intervals of the loop (L0 = 1280.9): h = 2 (at 400 the homotopy fails already at zero torque)
POINT = 2


def point_drive(torque=1e-4):
    """tests/test_drive_bending.py's ``point_load``: the backside pulley 2 carries ``torque``."""
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=1e-3),
                         co.Pulley((200.0, -90.0), 60.0, 0.3, side="left", torque=torque)], pretension=T0)


@pytest.fixture(scope="module")
def idler():
    """solve_drive's answer with pulley 2 an idler: a frictionless point (B10)."""
    sol = solve_drive(point_drive(0.0), xi=1 / 12, limit=False)
    assert sol.contacts[POINT].kind == "point"
    return sol


@pytest.fixture(scope="module")
def point():
    """solve_drive's answer on the loaded point's drive: a point that holds its torque by friction (B10)."""
    sol = solve_drive(point_drive(), xi=1 / 12, limit=False)
    assert sol.contacts[POINT].kind == "point" and sol.contacts[POINT].torque == pytest.approx(1e-4, rel=1e-10)
    return sol


def _whole(sol):
    try:
        return whole_drive(sol.drive, n=N, start=sol)
    except ConvergenceError as exc:
        return exc


@pytest.fixture(scope="module")
def at_rest(idler):
    """whole_drive with pulley 2 an idler, or the ConvergenceError it raised."""
    return _whole(idler)


@pytest.fixture(scope="module")
def held(point):
    """whole_drive on the loaded point's drive, or the ConvergenceError it raised."""
    return _whole(point)


def _point(wd):
    """Pulley 2's contact intervals in whole_drive's answer: their normal force and friction, h p2 and h p1."""
    h, q = wd.length / N, wd.drive.pulleys[POINT]
    on = np.flatnonzero(_touching(wd.gap[:, POINT], wd.p2[:, POINT], q.d, T0))
    return on, h * wd.p2[on, POINT], h * wd.p1[on, POINT]


def test_whole_drive_holds_the_torque_on_the_point_below_its_friction_limit(held):
    """whole_drive's answer: a converged loop, pulley 2's torque held at the given one, its contact a point
    (one or two intervals, narrower than the elastica's 2 l) whose friction is below its limit
    ``mu sum h p2`` with no interval at it, and the belt's sliding there inside the sticking band."""
    assert not isinstance(held, Exception), held
    assert held.complementarity < 1e-7 and held.self_contact > 0
    assert held.torques[POINT] == pytest.approx(1e-4, rel=1e-8)
    assert held.torques[1] == pytest.approx(1e-3, rel=1e-8)
    on, p2, p1 = _point(held)
    q = held.drive.pulleys[POINT]
    assert 1 <= on.size <= 2 and held.wraps[POINT] < 2 * np.sqrt(1 / 12 / T0) / q.R
    assert abs(p1.sum()) < 0.5 * q.mu * p2.sum()       # observed 13%
    assert held.slips[POINT] == 0 and np.all(np.abs(p1) < SLIP_FRICTION * q.mu * p2)
    assert np.all(np.abs(held.slide[on, POINT]) < held.delta)


def test_solve_drive_holds_the_torque_on_the_point_as_whole_drive_does(point, idler, held, at_rest):
    """(B10) solve_drive's loaded point against whole_drive on the same drive, in what whole_drive converges:

    - the point's friction, the torque's own share (whole_drive's change from zero torque) against
      ``f = Q / (R - 1/2)``: 3.366e-6 against 3.333e-6 EA (1.0%; 3.364e-6 at n = 1280, so not the mesh's);
    - the point's normal force ``sum h p2`` against ``lambda``: 2.4% at h = 2 (0.6% at h = 1, second order);
    - the span tensions: 2.2e-5 to 2.7e-5 EA apart, as on the two-pulley drive at h = 2 (2.3e-5), and their
      change from zero torque to 3% of its largest, the mesh's relative error in the tensions (2.7% of T0)
      (observed 1.8%);
    - the driver's torque: its change from zero torque to 2% (observed 0.8%); itself 31% apart, and that is
      whole_drive's zero-torque friction on its point (-4.11e-6 EA): a tension step the driver balances,
      ``R_d`` times it, to 2% (observed 0.5%)."""
    for wd in (held, at_rest):
        assert not isinstance(wd, Exception), wd
    c, q = point.contacts[POINT], point.drive.pulleys[POINT]
    _, p2, p1 = _point(held)
    _, p2_0, p1_0 = _point(at_rest)
    assert c.friction_liftoff == pytest.approx(1e-4 / (q.R - 0.5), rel=1e-12)
    share = -(p1.sum() - p1_0.sum())   # along -d1, as f
    assert share == pytest.approx(c.friction_liftoff, rel=2e-2)
    assert p2.sum() == pytest.approx(c.lambda_touchdown, rel=3e-2)
    assert np.max(np.abs(held.tensions - point.tensions)) < 3e-5
    change_wd, change_sd = held.tensions - at_rest.tensions, point.tensions - idler.tensions
    assert np.max(np.abs(change_wd - change_sd)) < 3e-2 * np.max(np.abs(change_sd))
    assert held.driver_torque - at_rest.driver_torque == pytest.approx(point.driver_torque - idler.driver_torque,
                                                                       rel=2e-2)
    R_d = point.drive.pulleys[0].R
    assert at_rest.driver_torque - idler.driver_torque == pytest.approx(R_d * -p1_0.sum(), rel=2e-2)


def test_a_start_at_other_torques_must_be_the_same_drive(idler):
    """whole_drive's ``start`` may be solve_drive's answer at other torques, but not of another drive."""
    other = co.BeltDrive(point_drive().pulleys, pretension=2 * T0)
    with pytest.raises(ValueError, match="start must"):
        whole_drive(other, n=N, start=idler)
