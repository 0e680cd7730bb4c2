"""The contact-agnostic check (capstan_ocp.whole_drive) of solve_drive's refusal of a point contact on a
pulley that carries torque (docs/drives.md, (B10), "A point contact holds no torque without sliding").

The drive is tests/test_drive_bending.py's refused one: a driver d = 100, a load d = 200 of 1e-3 EA H,
and a backside pulley d = 60 wrapped 0.173 rad by the string, less than the elastica's
``2 sqrt(xi / T0) / R = 0.60``, that carries 1e-4 EA H. solve_drive refuses it as gross slip (pulley 2
touched at a point). whole_drive assumes no contact structure; it starts from solve_drive's answer with
pulley 2 an idler (a point there) and continues the loads to the refused drive's.

What it finds (n = 640, h = 2 thicknesses): the belt touches pulley 2 on one interval, with a normal
force ``h p2 = 1.921e-4`` EA and a friction ``h p1 = -7.48e-6``, 13% of its limit ``mu h p2``; the
belt's sliding there is 1.3e-7, inside the friction law's sticking band (delta = 1e-6); the torque is
held. The same drive at zero torque on pulley 2 has ``h p1 = -4.11e-6`` (the discrete point's normal
force is not quite radial), so the torque's own friction is 3.37e-6, ``Q / (R - 1/2) = 3.33e-6`` to 1%.
At 1.5e-3 EA H the point still holds (94% of its limit); continued to 1.7e-3 it holds 1.594e-3 and finds
no equilibrium at 1.621e-3; creep theory's capstan on the same string wrap holds 1.61e-3 (docs/drives.md,
B10, "Checked without a contact structure"; those runs are too slow for the tests). The refusal is therefore not confirmed: the first test states the refusal's claim and
is an expected failure, the second what whole_drive finds.
"""
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.drive_bending import solve_drive
from capstan_ocp.errors import ConvergenceError, NoEquilibriumError
from capstan_ocp.whole_drive import SLIP_FRICTION, whole_drive
from capstan_ocp.whole_rod import _touching

T0 = 1e-3
N = 640  # intervals of the loop (L0 = 1280.9): h = 2 (at 400 the homotopy fails already at zero torque)
POINT = 2


def point_drive(torque=1e-4):
    """tests/test_drive_bending.py's drive refused for its point contact: the backside pulley 2 carries ``torque``."""
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=1e-3),
                         co.Pulley((200.0, -90.0), 60.0, 0.3, side="left", torque=torque)], pretension=T0)


@pytest.fixture(scope="module")
def idler():
    """solve_drive's answer with pulley 2 an idler: a frictionless point (B10)."""
    sol = solve_drive(point_drive(0.0), xi=1 / 12, limit=False)
    assert sol.contacts[POINT].kind == "point"
    return sol


@pytest.fixture(scope="module")
def held(idler):
    """whole_drive on the refused drive (solve_drive refuses it: the premise), or the ConvergenceError it raised."""
    with pytest.raises(NoEquilibriumError, match="pulley 2 .*a point contact holds no torque"):
        solve_drive(point_drive(), xi=1 / 12, limit=False)
    try:
        return whole_drive(point_drive(), n=N, start=idler)
    except ConvergenceError as exc:
        return exc


def _point(wd):
    """Pulley 2's contact intervals in whole_drive's answer: their normal force and friction, h p2 and h p1."""
    h, q = wd.length / N, wd.drive.pulleys[POINT]
    on = np.flatnonzero(_touching(wd.gap[:, POINT], wd.p2[:, POINT], q.d, T0))
    return on, h * wd.p2[on, POINT], h * wd.p1[on, POINT]


@pytest.mark.xfail(strict=True, reason="whole_drive holds 1e-4 EA H on the point (friction 13% of its limit, the "
                                       "belt's sliding 0.13 delta): the refusal of (B10) is not confirmed; "
                                       "docs/drives.md, 'Not yet, with bending'")
def test_where_solve_drive_refuses_a_point_contact_whole_drive_finds_it_sliding(held):
    """The refusal's claim, checked without a contact structure: the belt holds no torque on the point without
    sliding, so whole_drive either finds no equilibrium holding it or its friction at the limit on the whole
    contact (every interval ``|p1| >= 0.99 mu p2``)."""
    if isinstance(held, ConvergenceError):
        return
    assert held.slips[POINT] >= held.wraps[POINT] > 0


def test_whole_drive_holds_the_torque_on_the_point_below_its_friction_limit(held):
    """What whole_drive finds instead: a converged loop, pulley 2's torque held at the given one, its contact
    a point (one or two intervals, narrower than the elastica's 2 l) whose friction is below its limit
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


def test_a_start_at_other_torques_must_be_the_same_drive(idler):
    """whole_drive's ``start`` may be solve_drive's answer at other torques, but not of another drive."""
    other = co.BeltDrive(point_drive().pulleys, pretension=2 * T0)
    with pytest.raises(ValueError, match="start must"):
        whole_drive(other, n=N, start=idler)
