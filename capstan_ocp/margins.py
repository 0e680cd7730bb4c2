"""The margins of a solution: the NLP's sign conditions, read back, and the rod's self-contact test.

Each margin is >= 0 when its condition holds and scaled to O(1); a solution is admissible when every
one is above ``-ADMISSIBILITY_TOL``. :func:`margins_of` reads the sign conditions that the phase and
joint builders register off a solved NLP; :func:`self_contact_margin` tests the whole rod's centre
line (:func:`centre_line`) for two distant parts closer than one thickness (self-contact is not
modelled). The results (:mod:`capstan_ocp.solution`, :mod:`capstan_ocp.cylinder_solution`) and the
solvers use them.
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from .kernels import kernels, self_contact_margin as kernel_margin
from .regimes import Arm, Regime
from .scene import Scene
from .tails import straight_parts

__all__ = ["ADMISSIBILITY_TOL", "Margins", "margins_of", "self_contact_margin", "SELF_CONTACT_GAP", "SELF_CONTACT_CAP",
           "centre_line", "PULLEY_MARGINS", "pulley_margin"]

#: A margin above ``-ADMISSIBILITY_TOL`` counts as satisfied (margins are O(1)-scaled).
ADMISSIBILITY_TOL = 1e-8


def margins_of(prob, values: dict) -> dict:
    """Signed margins of the complementarity and admissibility conditions of a regime's NLP.

    Each margin is >= 0 when its condition holds (the expressions are the
    sign conditions registered by the phase and joint builders, reduced by
    their minimum):

    ``length_<arm>``
        each free arm's length over ell, ``>= 0`` (the lengths are free
        unknowns, and far from any equilibrium a branch can continue to a
        negative one);
    ``fl``
        the driving force over f0, ``fl / f0 >= 0``: the driving end is pulled, as the loaded
        one is (sliding regimes);
    ``clearance``
        no penetration of the free arms: ``min (|r| - R) / R`` over their nodes off the cylinder;
    ``lambda_<j>``
        concentrated normal force at joint j over f0, ``lambda2 / f0 >= 0``
        (the cylinder pushes, it does not pull);
    ``curvature_a``, ``curvature_c``
        no penetration next to a contact end: where a free arm leaves the
        contact point a (or the arc at lift-off c) it is not more curved toward
        the cylinder than the cylinder itself, ``R kappa + 1 >= 0`` (deformed
        curvature). At a the bound is active at f0* (the paper's transition).
        There is no upper bound: past lift-off the arm may turn outward
        (``kappa(c+) > 0``) to line up with its load, as it does at large f0/xi;
    ``wrap``
        contact angle ``>= 0``;
    ``p2``
        ``min p2 / f0`` on the arc: a distributed contact force that pushes.

    The rod's self-contact (:func:`self_contact_margin`) is checked on the
    whole profile by :func:`capstan_ocp.regime_solve.solve_regime`.
    """
    return {k: float(values[f"margin.{k}"][0]) for k in sorted(prob.sign_names, key=_margin_order)}


#: Parts of the rod closer than this in arclength (thicknesses) are neighbours, not a self-contact.
SELF_CONTACT_GAP = 3.0

#: The self-contact margin is capped here: the distant parts' faces are at least this far apart.
SELF_CONTACT_CAP = 0.5


def centre_line(regime: Regime, scene: Scene, values: dict, sigma: list, degree: int, cut: float = 0.0):
    """Material arclength and centre line ``(s, x, y)`` of the whole rod at the mesh knots, cheaply.

    The knots of :attr:`Solution.profile` (a half rod mirrored, the end arms
    prolonged by the straight parts the solver left out), without the fields:
    what the self-contact check needs on every solve. Between knots the rod is
    a chord off the polyline by ``h^2 kappa / 8`` (below 0.01 thickness on the
    default mesh). On an extensible arc s is taken proportional to the deformed
    arclength (it only decides which parts are neighbours).
    """
    R = scene.R
    ss, xs, ys = [], [], []
    for ph, sg in zip(regime.phases, sigma):
        s0, L = values[f"{ph.name}.s0"][0], values[f"{ph.name}.L"][0]
        sg = sg[::degree]
        ss.append(s0 + L * sg)
        if isinstance(ph, Arm):
            xs.append(values[f"{ph.name}.x"][::degree])
            ys.append(values[f"{ph.name}.y"][::degree])
        else:
            alpha = values[f"{ph.name}.alpha0"][0] - sg * values[f"{ph.name}.wrap"][0]
            xs.append(R * np.cos(alpha))
            ys.append(R * np.sin(alpha))
    s, x, y = np.concatenate(ss), np.concatenate(xs), np.concatenate(ys)
    if cut:
        S0, S1 = straight_parts(cut, values["f0"][0], values["fl"][0], scene.extensible)
        t0 = values[f"{regime.phases[0].name}.th"][0]
        pre = ([0.0], [x[0] - S0 * math.cos(t0)], [y[0] - S0 * math.sin(t0)])
        s = s + S0
        if regime.half:
            s, x, y = (np.concatenate([p, v]) for p, v in zip(pre, (s, x, y)))
        else:
            t1 = values[f"{regime.phases[-1].name}.th"][-1]
            post = ([s[-1] + S1], [x[-1] + S1 * math.cos(t1)], [y[-1] + S1 * math.sin(t1)])
            s, x, y = (np.concatenate([p, v, q]) for p, v, q in zip(pre, (s, x, y), post))
    if regime.half:
        s, x, y = np.concatenate([s, scene.ell - s[::-1]]), np.concatenate([x, -x[::-1]]), np.concatenate([y, y[::-1]])
    return s, x, y


def _segment_distances(P0, P1, Q0, Q1) -> np.ndarray:
    """Distances between the segments ``[P0, P1]`` and ``[Q0, Q1]`` (arrays of shape (n, 2)), row by row.

    Segments that do not cross are as far apart as the nearest of the four end points is from the
    other segment; crossing ones (each segment's ends on either side of the other's line) touch.
    The four end-point distances, and the four orientations, are each one stacked computation.
    """
    n = len(P0)
    p = np.concatenate([P0, P1, Q0, Q1])
    a = np.concatenate([Q0, Q0, P0, P0])
    ab = np.concatenate([Q1, Q1, P1, P1]) - a
    ap = p - a
    # distance from p to [a, b]: |ap - t ab|, t = ap.ab / |ab|^2 clipped to [0, 1]
    t = np.minimum(np.maximum((ap * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-300), 0.0), 1.0)
    r = ap - t[:, None] * ab
    d = np.sqrt((r * r).sum(1)).reshape(4, n).min(0)
    # orientation of (P0, P1, Q0), (P0, P1, Q1), (Q0, Q1, P0), (Q0, Q1, P1): the cross product of
    # the segment's direction with the other end points' offsets, i.e. of ab with ap above
    o = (ab[:, 0] * ap[:, 1] - ab[:, 1] * ap[:, 0]).reshape(4, n)
    cross = (o[0] * o[1] < 0) & (o[2] * o[3] < 0)
    return np.where(cross, 0.0, d)


def self_contact_margin(s: np.ndarray, x: np.ndarray, y: np.ndarray, gap: float = SELF_CONTACT_GAP,
                        cap: float = SELF_CONTACT_CAP) -> float:
    """Distance between the centre lines of the rod's distant parts, less one thickness.

    A planar rod of unit thickness touches itself where two of its parts more
    than ``gap`` thicknesses apart along the rod come closer than one thickness
    (their faces meet). Self-contact is not modelled, so such a solution is not
    an admissible equilibrium: crossing arms below the cylinder for phi > pi,
    a loop of a long arm, a wrap past a full turn.

    The centre line is the polyline through the given points (``s, x, y``, the
    mesh knots of :func:`centre_line`); distances are exact between its
    segments, and every pair of segments more than ``gap`` apart along the
    rod (``s[j] - s[i + 1] > gap``) counts. Segments are grouped in chunks of
    about a thickness of arclength, each inside the circle about its middle
    point (along the rod) of radius half its arclength; only chunk pairs whose
    circles come within ``1 + cap``, and that hold a pair of segments more than
    ``gap`` apart, are compared segment by segment, each pair first by the
    circles about its two segments' middle points (radius half the segment's
    length). tests/test_self_contact.py checks it against every pair.

    Returns
    -------
    float
        ``min(distance) - 1`` over segment pairs more than ``gap`` apart along
        the rod, at most ``cap`` (every such pair at least ``1 + cap`` apart).
    """
    lib = kernels()
    if lib is not None:  # (compiled evaluation on: kernels.c, the same operations, the same double)
        out = kernel_margin(lib, s, x, y, gap, cap)
        if out == out:  # (NaN: a knot not finite, or no memory; the code below answers)
            return out
    if s.size < 3:
        return cap
    # Chunks: runs of segments starting where floor(s) changes (a long segment is a chunk of its own).
    fl = np.floor(s[:-1])
    edge = np.empty(fl.size, dtype=bool)
    edge[0] = True
    np.not_equal(fl[1:], fl[:-1], out=edge[1:])
    start = np.flatnonzero(edge)
    stop = np.empty_like(start)  # chunk k covers segments start[k] .. stop[k] - 1
    stop[:-1], stop[-1] = start[1:], s.size - 1
    s_start, s_stop = s[start], s[stop]
    # each chunk inside the circle about its middle point (along the rod) of radius half its arclength
    s_mid = 0.5 * (s_start + s_stop)
    cx, cy, rad = np.interp(s_mid, s, x), np.interp(s_mid, s, y), 0.5 * (s_stop - s_start)
    reach = rad[:, None] + rad + (1.0 + cap)
    dx, dy = cx[:, None] - cx, cy[:, None] - cy
    # Chunk pairs (i, j) with a pair of segments more than gap apart along the rod: the largest
    # s[sj] - s[si + 1] over their segments is s[stop_j - 1] - s[start_i + 1].
    ci, cj = np.nonzero((s[stop - 1] - s[start + 1][:, None] > gap) & (dx * dx + dy * dy < reach * reach))
    if ci.size == 0:
        return cap
    # Segment pairs of the surviving chunk pairs (then those more than gap apart along the rod).
    ni, nj = stop[ci] - start[ci], stop[cj] - start[cj]
    reps = ni * nj
    pair = np.repeat(np.arange(ci.size), reps)
    k = np.arange(reps.sum()) - np.repeat(np.cumsum(reps) - reps, reps)
    si, sj = start[ci][pair] + k // nj[pair], start[cj][pair] + k % nj[pair]
    keep = s[sj] - s[si + 1] > gap
    if not keep.any():
        return cap
    si, sj = si[keep], sj[keep]
    # Two segments are at least |m_i - m_j| - (l_i + l_j) / 2 apart (m their middle points, l their
    # lengths: every point of a segment lies within l / 2 of its middle). Pairs that this bound puts
    # at 1 + cap or more cannot lower the capped margin, and are not measured exactly: parallel
    # arms two thicknesses apart (d = 1 at large loads) leave thousands of pairs near by chunks
    # and none by segments.
    mx, my = 0.5 * (x[:-1] + x[1:]), 0.5 * (y[:-1] + y[1:])
    half = 0.5 * np.hypot(np.diff(x), np.diff(y))
    reach = half[si] + half[sj] + (1.0 + cap)
    near = (mx[si] - mx[sj]) ** 2 + (my[si] - my[sj]) ** 2 < reach * reach
    if not near.any():
        return cap
    si, sj = si[near], sj[near]
    P = np.stack([x, y], axis=1)
    return float(min(_segment_distances(P[si], P[si + 1], P[sj], P[sj + 1]).min() - 1.0, cap))


def _margin_order(name: str) -> int:
    """Margins read in a fixed order: lengths, forces, the contact point, the arc, clearance."""
    for i, prefix in enumerate(("length_", "fl", "lambda_", "curvature_a", "wrap", "p2", "curvature_", "clearance",
                                "self_contact")):
        if name.startswith(prefix):
            return i
    return 99


#: The cylinder's margins of its one contact, and their names on a route's pulley 0.
PULLEY_MARGINS = {"clearance": "clearance0", "wrap": "wrap_arc0", "p2": "p2_arc0"}


def pulley_margin(name: str) -> str | None:
    """The route's name (pulley 0) of a cylinder's margin of its contact; None for the rod's own."""
    if name in PULLEY_MARGINS:
        return PULLEY_MARGINS[name]
    if name.startswith(("lambda_", "curvature_")):
        return name + "0"
    return None


class Margins(dict):
    """The margins of a one-pulley scene, by the route's names (``"wrap_arc0"``, ``"clearance0"``,
    ``"curvature_a0"``, ...), the one vocabulary of every scene since release 0.12.

    A name of release 0.11's cylinder (``"wrap"``, ``"p2"``, ``"clearance"``, ``"curvature_a"``,
    ``"lambda_c"``) still reads the same margin, with a :class:`DeprecationWarning`
    (:func:`pulley_margin` gives its route name); ``in`` and iteration know the route's names only.
    """

    def __missing__(self, key):
        new = pulley_margin(key) if isinstance(key, str) else None
        if new is None or not dict.__contains__(self, new):
            raise KeyError(key)
        warnings.warn(f"margins[{key!r}] is margins[{new!r}] since release 0.12 (the route's names, the one "
                      f"vocabulary of every scene)", DeprecationWarning, stacklevel=2)
        return dict.__getitem__(self, new)
