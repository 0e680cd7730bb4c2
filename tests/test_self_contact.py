"""The self-contact margin against a brute force over every pair of segments.

:func:`capstan_ocp.margins.self_contact_margin` culls pairs twice (chunks of about a thickness of
arclength inside circles, then each segment pair by the circles about its two middle points)
before it measures any distance. Here every pair of segments more than ``gap`` apart along the
rod is measured, one at a time, with scalar arithmetic written independently of the module:
the distance of two segments is 0 where they cross, else the least distance of an end point to
the other segment.
"""
import math

import numpy as np
import pytest

from capstan_ocp.margins import SELF_CONTACT_CAP, SELF_CONTACT_GAP, self_contact_margin


def _point_segment(px, py, ax, ay, bx, by):
    ux, uy = bx - ax, by - ay
    L2 = ux * ux + uy * uy
    t = 0.0 if L2 == 0.0 else min(1.0, max(0.0, ((px - ax) * ux + (py - ay) * uy) / L2))
    return math.hypot(px - ax - t * ux, py - ay - t * uy)


def _side(ax, ay, bx, by, cx, cy):
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def _segment_segment(p0, p1, q0, q1):
    if (_side(*p0, *p1, *q0) * _side(*p0, *p1, *q1) < 0) and (_side(*q0, *q1, *p0) * _side(*q0, *q1, *p1) < 0):
        return 0.0
    return min(_point_segment(*p0, *q0, *q1), _point_segment(*p1, *q0, *q1),
               _point_segment(*q0, *p0, *p1), _point_segment(*q1, *p0, *p1))


def brute_margin(s, x, y, gap=SELF_CONTACT_GAP, cap=SELF_CONTACT_CAP):
    """min over segment pairs (i, j) with s[j] - s[i + 1] > gap of their distance, less one, at most cap."""
    best = cap
    n = len(s) - 1
    for i in range(n):
        for j in range(i + 1, n):
            if s[j] - s[i + 1] > gap:
                d = _segment_segment((x[i], y[i]), (x[i + 1], y[i + 1]), (x[j], y[j]), (x[j + 1], y[j + 1]))
                best = min(best, d - 1.0)
    return best


def _wiggly(rng, m):
    """A random polyline parametrised by arclength: steps of 0 to 0.5, turning at random."""
    ds = rng.uniform(0.0, 0.5, m)
    th = np.cumsum(rng.normal(0.0, 0.6, m))
    s = np.concatenate([[0.0], np.cumsum(ds)])
    return s, np.concatenate([[0.0], np.cumsum(ds * np.cos(th))]), np.concatenate([[0.0], np.cumsum(ds * np.sin(th))])


def _hairpin(gap_between, n_arm=60, fine=40):
    """Two parallel arms ``gap_between`` apart (centre lines) joined by a half circle, the knots
    graded finely next to the bend, as a rod hanging from a thin cylinder at a large load."""
    R = 0.5 * gap_between
    u = np.concatenate([np.geomspace(1e-3, 1.0, fine) - 1e-3, np.linspace(1.0, 18.0, n_arm)[1:]])
    arm = u[::-1]
    left = np.stack([-R + 0 * arm, -arm], axis=1)  # down the left arm toward the bend at y = 0
    a = np.linspace(math.pi, 0.0, 25)[1:-1]
    bend = np.stack([R * np.cos(a), R * np.sin(a)], axis=1)
    right = np.stack([R + 0 * u, -u], axis=1)
    P = np.concatenate([left, bend, right])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(P, axis=0).T))])
    return s, P[:, 0], P[:, 1]


@pytest.mark.parametrize("seed", range(6))
def test_margin_is_the_brute_force_minimum_on_random_rods(seed):
    rng = np.random.default_rng(seed)
    found = []
    for _ in range(8):
        s, x, y = _wiggly(rng, int(rng.integers(20, 120)))
        got, want = self_contact_margin(s, x, y), brute_margin(s, x, y)
        assert abs(got - want) <= 1e-12, (got, want)
        found.append(want)
    # (the random rods cross themselves, which the margin must see)
    assert min(found) < 0.0


@pytest.mark.parametrize("between", [1.2, 1.5, 1.6, 2.0, 2.4])
def test_margin_of_parallel_arms_is_their_gap(between):
    """Arms ``between`` apart face each other across ``between - 1`` (a thickness less), capped: the
    pairs that both culls keep are the ones that set it, exactly as the brute force finds."""
    s, x, y = _hairpin(between)
    got = self_contact_margin(s, x, y)
    assert abs(got - brute_margin(s, x, y)) <= 1e-12
    assert abs(got - min(between - 1.0, SELF_CONTACT_CAP)) <= 1e-12
