"""The contact-agnostic check of a belt drive (capstan_ocp.whole_drive) against solve_drive.

whole_drive assumes no contact structure and no adhesion or slip arc: the closed extensible loop
on a uniform mesh of solve_drive's unstretched length, a contact force p2 >= 0 of each pulley on
every interval (relaxed complementarity), and friction against the sliding of the belt on a
pulley of unknown surface speed, p1 = -mu p2 tanh(slide / delta). On the two-pulley test drive it
must find what solve_drive's contact structure gives, to its own accuracy: each quantity is
computed on two meshes (h = 2 and 1 thickness), and the finer mesh's difference from solve_drive
must be no larger than the change between the meshes (for a first-order scheme, the finer
mesh's own error estimate), and smaller than the coarser mesh's difference.
"""
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.drive_bending import solve_drive
from capstan_ocp.whole_drive import phase_averaged_speed_ratio, whole_drive
from capstan_ocp.whole_rod import _touching

T0 = 1e-3


def two_pulley():
    """tests/test_drive_bending.py's two-pulley drive: the driver d = 100, a load d = 200 of 0.02 EA H, 400 apart."""
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=2e-2)],
                        pretension=T0)

COARSE, FINE = 640, 1280  # intervals of the loop (L0 = 1279.4): h = 2 and 1
PHASES = 4  # shifts of the mesh the speed ratio is averaged over


@pytest.fixture(scope="module")
def solved():
    sol = solve_drive(two_pulley(), xi=1 / 12, limit=False)
    return sol, whole_drive(two_pulley(), n=COARSE, start=sol), whole_drive(two_pulley(), n=FINE, start=sol)


def _agrees(coarse, fine, exact):
    """The finer mesh's difference is below the coarser's and within the change between the meshes."""
    coarse, fine, exact = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (coarse, fine, exact))
    d_c, d_f, change = np.abs(coarse - exact), np.abs(fine - exact), np.abs(fine - coarse)
    assert np.all(d_f < d_c), (d_c, d_f)
    assert np.all(d_f <= change), (d_f, change)


def test_the_loop_is_a_converged_contact_on_both_pulleys(solved):
    sol, coarse, fine = solved
    for wd in (coarse, fine):
        assert wd.kinds == ("arc", "arc")
        assert wd.complementarity < 1e-7
        assert wd.self_contact > 0
        assert wd.length == sol.unstretched_length
        # The load's torque is held at the given one; the torques' moments need not sum to zero.
        assert wd.torques[1] == pytest.approx(two_pulley().pulleys[1].torque, rel=1e-8)


def test_span_tensions_agree_with_solve_drive(solved):
    """Observed: 2.3e-5, 5.3e-6 and 1.3e-6 EA off solve_drive's (of T0 = 1e-3) at h = 2, 1 and 0.5:
    second order."""
    sol, coarse, fine = solved
    _agrees(coarse.tensions, fine.tensions, sol.tensions)
    assert np.max(np.abs(fine.tensions - sol.tensions)) < 1e-2 * T0


def test_the_loads_slip_arc_agrees_with_solve_drive(solved):
    """The load's slip arc, read off where the friction is at its limit (|p1| >= 0.99 mu p2): observed
    -0.020, -0.010 and +0.0002 rad off solve_drive's 0.5773 at h = 2, 1 and 0.5 (n = 2560, not run here)."""
    sol, coarse, fine = solved
    _agrees(coarse.slips[1], fine.slips[1], sol.contacts[1].slip)


def test_the_drivers_slip_arc_agrees_with_solve_drive_to_two_intervals(solved):
    """The driver's slip arc is read off only to the mesh's resolution, not better: observed -0.016,
    +0.004 and +0.014 rad off solve_drive's 0.4916 at h = 2, 1 and 0.5 (0.4, 0.2 and 1.4 intervals; its
    ends carry a spike, the normal force at the adhesion-slip boundary of (B5), and the lift-off's layer).
    So it is held to two intervals, ``2 h / R``, on both meshes, and every contact to slip on less than
    its wrap less a radian (an adhesion arc remains)."""
    sol, coarse, fine = solved
    R = two_pulley().pulleys[0].R
    for wd, n in ((coarse, COARSE), (fine, FINE)):
        assert abs(wd.slips[0] - sol.contacts[0].slip) < 2 * (wd.length / n) / R
        assert np.all(wd.slips > 0) and np.all(wd.slips < wd.wraps - 1.0)


def test_driver_torque_agrees_with_solve_drive(solved):
    """The driver's torque, the moment of its contact forces: 3.1e-6, -1.1e-6 and -2.4e-7 EA H off
    solve_drive's 0.0100498 at h = 2, 1 and 0.5."""
    sol, coarse, fine = solved
    _agrees(coarse.driver_torque, fine.driver_torque, sol.driver_torque)
    assert abs(fine.driver_torque / sol.driver_torque - 1) < 1e-3


@pytest.fixture(scope="module")
def phase_means(solved):
    """The load's speed ratio averaged over PHASES equally spaced shifts of the mesh, at delta = 0.1 and
    0.02 T0, on both meshes: {(delta, n): mean}."""
    sol = solved[0]
    return {(delta, n): phase_averaged_speed_ratio(two_pulley(), n=n, start=sol, delta=delta, shifts=PHASES)[0][1]
            for delta in (0.1, 0.02) for n in (COARSE, FINE)}


def test_speed_ratio_agrees_with_solve_drive(solved, phase_means):
    """The contact-agnostic check of the speed ratio: its mean over the mesh's phase (``shift = i / 4``),
    at a regularisation at which the touch-down's friction is in the law's linear range on both meshes
    (``x = lambda h / (R delta)`` = 0.08 and 0.04 on the driver at delta = 0.1 T0), converges to
    solve_drive's: observed offsets +0.91e-6, +0.22e-6 (and +0.014e-6 at h = 0.5, not run here) of a
    creep of 1.87e-4. A five times smaller delta (0.02 T0, x = 0.40 and 0.20) converges too (+0.86e-6,
    +0.25e-6, +0.03e-6 at h = 0.5), and moves the finer mesh's mean by less than the mesh does (0.02e-6
    against 0.69e-6): the regularisation's own error is below the mesh's. At the default delta = 1e-3 T0
    the spike's friction saturates (x = 8 and 4) and the same means, -1.00e-6 and -0.96e-6, do not
    converge (docs/drives.md, "The contact-agnostic check")."""
    sol = solved[0]
    exact = sol.speed_ratio[1]
    for delta in (0.1, 0.02):
        _agrees(phase_means[delta, COARSE], phase_means[delta, FINE], exact)
    mesh = abs(phase_means[0.1, FINE] - phase_means[0.1, COARSE])
    assert abs(phase_means[0.02, FINE] - phase_means[0.1, FINE]) < mesh


def test_the_speed_ratios_difference_is_the_discrete_touch_downs_friction(solved):
    """Why the speed ratio at one phase of the mesh and delta = 1e-3 T0 does not converge: solve_drive's
    touch-down force is purely normal (B2), so the
    tension on the adhesion arc is the span's first integral, n1a = T - xi / (2 R^2). whole_drive's
    touch-down is a spike of p2 on one or two intervals, whose friction the regularised law sets from the
    discrete jump of n1 across it, at any mesh (46% of its limit on the driver at h = 1): it shifts n1a,
    hence the pulley's speed u = 1 + n1a, by its impulse ``-sum h p1`` over the contact's first four
    intervals. The speed offset from solve_drive's is that impulse plus the span tension's offset."""
    sol, _, fine = solved
    h = fine.length / FINE
    for j, q in enumerate(fine.drive.pulleys):
        on = np.flatnonzero(_touching(fine.gap[:, j], fine.p2[:, j], q.d, T0))
        impulse = -h * fine.p1[on[:4], j].sum()
        offset = (fine.speeds[j] - 1) - sol.contacts[j].tension_in
        expected = impulse + (fine.tensions[j - 1] - sol.tensions[j - 1])
        assert abs(offset - expected) < 0.1 * abs(offset), (j, offset, expected)


def test_the_speed_ratios_offset_is_set_by_where_the_touch_down_falls_in_its_interval(solved):
    """Why the speed ratio's offset is not ordered by the mesh: it is a sub-grid error. The coarse mesh
    moved along the belt by 3/8 and 5/8 of an interval (``shift``; every contact end falls elsewhere in
    its interval, the rest of the problem is the same) gives offsets of opposite signs, -7.4e-6 and
    +8.4e-6 observed, 3.9 and 4.5 times the unshifted mesh's -1.9e-6, while the span tensions stay as far
    from solve_drive's as unshifted (2.20e-5 and 2.18e-5 against 2.32e-5 EA) and the creep within 5% of
    solve_drive's (docs/drives.md, "Where the touch-down falls in its interval", has the sawtooth over
    eighths of an interval at four meshes)."""
    sol, coarse, _ = solved
    h = coarse.length / COARSE
    offsets, unshifted = [], coarse.speed_ratio[1] - sol.speed_ratio[1]
    for shift in (0.375, 0.625):
        wd = whole_drive(two_pulley(), n=COARSE, start=sol, shift=shift)
        assert wd.s[0] == pytest.approx(-shift * h, abs=1e-12)
        assert wd.kinds == ("arc", "arc") and wd.complementarity < 1e-7
        assert np.max(np.abs(wd.tensions - sol.tensions)) <= np.max(np.abs(coarse.tensions - sol.tensions))
        assert abs((1 - wd.speed_ratio[1]) / sol.creep[1] - 1) < 0.05
        offsets.append(wd.speed_ratio[1] - sol.speed_ratio[1])
    assert offsets[0] * offsets[1] < 0
    assert min(abs(d) for d in offsets) > 2 * abs(unshifted)


def test_speed_ratio_is_solve_drives_to_a_few_percent_of_the_creep(solved):
    """What holds of the speed ratio (the test above is its open question): the creep
    ``1 - u_load / u_driver`` is solve_drive's to 5% on both meshes (observed 1% and 2%)."""
    sol, coarse, fine = solved
    for wd in (coarse, fine):
        assert abs((1 - wd.speed_ratio[1]) / sol.creep[1] - 1) < 0.05


def test_bad_arguments_are_refused_by_name(solved):
    with pytest.raises(ValueError, match="n must"):
        whole_drive(two_pulley(), n=50)
    with pytest.raises(ValueError, match="xi must"):
        whole_drive(two_pulley(), xi=-1.0)
    with pytest.raises(ValueError, match="drive must"):
        whole_drive("drive")
    with pytest.raises(ValueError, match="shift must"):
        whole_drive(two_pulley(), shift=1.0)
    with pytest.raises(ValueError, match="start must"):
        whole_drive(two_pulley(), xi=1 / 48, start=solved[0])
    for delta in (0.0, 1e-6, 0.2, float("nan"), True, "1e-3"):
        with pytest.raises(ValueError, match="delta must"):
            whole_drive(two_pulley(), start=solved[0], delta=delta)
    for shifts in (0, 65, 2.0, True):
        with pytest.raises(ValueError, match="shifts must"):
            phase_averaged_speed_ratio(two_pulley(), start=solved[0], shifts=shifts)


def test_the_homotopy_stops_at_the_asked_delta():
    """delta = 1e-3 (the default) is DRIVE_HOMOTOPY itself, so today's answers are unchanged; a larger
    delta raises every step's to it (eps still driven to 1e-6), a smaller one continues the last eps."""
    from capstan_ocp.whole_drive import DRIVE_HOMOTOPY, _homotopy
    assert _homotopy(1e-3) == DRIVE_HOMOTOPY
    assert _homotopy(1e-1) == tuple((eps, 1e-1) for eps, _ in DRIVE_HOMOTOPY)
    assert [d for _, d in _homotopy(1e-2)] == [1e-1, 3e-2, 1e-2, 1e-2, 1e-2]
    low = _homotopy(1e-4)
    assert low[: len(DRIVE_HOMOTOPY)] == DRIVE_HOMOTOPY and low[-1] == (1e-6, 1e-4)
    ext = low[len(DRIVE_HOMOTOPY) - 1:]
    assert all(a[1] / b[1] <= 10 ** 0.5 * (1 + 1e-12) for a, b in zip(ext, ext[1:]))
