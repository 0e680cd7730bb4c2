"""Routes over several pulleys: the data, and the string route's geometry derived from first principles."""
import math

import numpy as np
import pytest

from capstan_ocp.routes import Pulley, Route, string_route


@pytest.mark.parametrize("phi_deg", [10, 60, 90, 180, 240, 300])
def test_one_pulley_wraps_the_angle_between_the_load_lines(phi_deg):
    phi = math.radians(phi_deg)
    s = string_route(Route.single(5.0, 0.35, phi))
    assert math.isclose(s.wraps[0], phi, abs_tol=1e-12)
    assert math.isclose(s.ratio, math.exp(0.35 * phi), rel_tol=1e-14)
    # Touch-down and lift-off lie on the contact circle R = 3, symmetric about the y axis.
    for pt in (s.touchdown[0], s.liftoff[0]):
        assert math.isclose(np.hypot(*pt), 3.0, rel_tol=1e-14)
    assert np.allclose(s.touchdown[0] * [-1, 1], s.liftoff[0], atol=1e-14)
    assert math.isclose(s.wrapped_length[0], 3.0 * phi, rel_tol=1e-14)


def test_open_belt_over_two_pulleys():
    """Same side (an open belt): the spans are outer tangents. With centre distance c and radii R1 < R2
    the small pulley wraps pi - 2 asin((R2 - R1)/c), the large one pi + 2 asin((R2 - R1)/c), and each span
    is sqrt(c^2 - (R2 - R1)^2) long."""
    c = 100.0
    small, large = Pulley((0.0, 0.0), 5.0, 0.3, "right"), Pulley((c, 0.0), 11.0, 0.2, "right")
    # The belt leaves the large pulley back toward the small one and is pulled there: a closed-loop run
    # small -> large -> back, with the ends' directions those of the lower span.
    alpha = math.asin((large.R - small.R) / c)
    lower = (-math.cos(alpha), math.sin(alpha))  # the lower span, travelled from the large pulley back (up-left)
    route = Route((small, large), pull0=(math.cos(alpha), -math.sin(alpha)), pullL=lower)
    s = string_route(route)
    assert math.isclose(s.wraps[0], math.pi - 2 * alpha, abs_tol=1e-12)
    assert math.isclose(s.wraps[1], math.pi + 2 * alpha, abs_tol=1e-12)
    assert math.isclose(s.spans[0], math.sqrt(c ** 2 - (large.R - small.R) ** 2), rel_tol=1e-13)
    assert math.isclose(s.ratio, math.exp(0.3 * s.wraps[0] + 0.2 * s.wraps[1]), rel_tol=1e-14)
    assert math.isclose(s.wraps.sum(), 2 * math.pi, abs_tol=1e-12)  # a closed loop turns once


def test_crossed_belt_over_two_pulleys():
    """Opposite sides (a crossed belt, a serpentine): inner tangents, each pulley wrapping
    pi + 2 asin((R1 + R2)/c) when the ends run back along the other crossing span."""
    c = 80.0
    a, b = Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((c, 0.0), 9.0, 0.0, "left")
    beta = math.asin((a.R + b.R) / c)
    s0 = string_route(Route((a, b), pull0=(1.0, 0.0), pullL=(1.0, 0.0)))
    span = s0.directions[1]
    assert math.isclose(span, -beta, abs_tol=1e-13)  # the inner tangent goes down across the axis line
    assert math.isclose(s0.spans[0], math.sqrt(c ** 2 - (a.R + b.R) ** 2), rel_tol=1e-13)
    # The span touches both circles: its points are R from each centre, along the line's normal.
    t = np.array([math.cos(span), math.sin(span)])
    for q, pt in ((a, s0.liftoff[0]), (b, s0.touchdown[1])):
        r = pt - np.asarray(q.center)
        assert math.isclose(np.hypot(*r), q.R, rel_tol=1e-14) and abs(r @ t) < 1e-12
    # The idler (mu = 0) adds nothing to the ratio.
    assert math.isclose(s0.ratio, math.exp(0.35 * s0.wraps[0]), rel_tol=1e-14) and s0.factors[1] == 1.0


def test_serpentine_alternates_and_the_ratio_multiplies():
    pulleys = [Pulley((0.0, 0.0), 5.0, 0.3, "right"), Pulley((60.0, -10.0), 5.0, 0.3, "left"),
               Pulley((120.0, 0.0), 5.0, 0.3, "right")]
    s = string_route(Route(pulleys, pull0=(0.0, -1.0), pullL=(0.0, -1.0)))
    assert len(s.spans) == 2 and np.all(s.spans > 0)
    assert math.isclose(s.ratio, float(np.prod(np.exp(0.3 * s.wraps))), rel_tol=1e-14)
    # Symmetric route: the two outer pulleys wrap alike.
    assert math.isclose(s.wraps[0], s.wraps[2], rel_tol=1e-12)


@pytest.mark.parametrize("kw,says", [
    (dict(center=(0, 0), d=-1.0), "d must be > 0"),
    (dict(center=(0, 0), d=5.0, mu=-0.1), "mu must be >= 0"),
    (dict(center=(0, 0), d=5.0, side="up"), "side must be 'right' or 'left'"),
    (dict(center=(0,), d=5.0), "center must be a pair"),
    (dict(center=(0, math.nan), d=5.0), "center y must be a finite real number"),
])
def test_bad_pulleys(kw, says):
    with pytest.raises(ValueError, match=says):
        Pulley(**kw)


def test_bad_routes():
    p = Pulley((0.0, 0.0), 5.0)
    with pytest.raises(ValueError, match="non-empty sequence of Pulley"):
        Route((), (0, -1), (0, -1))
    with pytest.raises(ValueError, match="pull0 must be a non-zero direction"):
        Route((p,), (0, 0), (0, -1))
    with pytest.raises(ValueError, match="too close for a tangent span"):
        string_route(Route((p, Pulley((4.0, 0.0), 5.0, side="left")), (0, -1), (0, -1)))
