"""An equilibrium as the discrete rod of the stability test (docs/stability.md, "The discretisation").

:func:`rod_of` reads what the test needs off a solution's profile, the cylinder's
(:class:`capstan_ocp.Solution`) or a route's (:class:`capstan_ocp.Solution`);
:func:`discrete_problem` samples it on a grid of material arclength (each contact's ends added as
nodes) and gives the angles, the dead loads and couples (with friction, the equilibrium's friction
forces held dead), the contact constraints with their multipliers (the normal forces, the jump of
the profile's internal force at each contact node) and the closure, as the arguments of
:func:`capstan_ocp.second_variation.reduced_hessian`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .route_paths import path_of
from .second_variation import positions

__all__ = ["rod_of", "on_a_route", "discrete_problem"]


@dataclass
class _Rod:
    """What the discrete test needs of an equilibrium, read off its profile or path."""

    s: np.ndarray          # nodes of the profile (material arclength, joints repeated)
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    kappa: np.ndarray
    nx: np.ndarray
    ny: np.ndarray
    xi: float
    f0: float
    fl: float
    e0: np.ndarray
    eL: np.ndarray
    c_first: np.ndarray
    c_last: np.ndarray
    contacts: list         # (centre, R, kind, s_start, s_end, mu)
    ell: float
    note: str = ""
    straight: tuple = (0.0, 0.0)  # the end arms' straight far parts (sol.cut): one segment each


#: The note of an extensible rod's verdict (docs/stability.md, "The discretisation").
_EXTENSIBLE = "the inextensible rod of the deformed length, the axial mode left out; "


def _rod_of_solution(sol) -> _Rod:
    p = sol.profile
    sc = sol.scene
    b = sc.tilt
    s = p.sigma if sc.extensible else p.s
    c, sn = np.cos(p.theta), np.sin(p.theta)
    where = (lambda v: float(np.interp(v, p.s, s))) if sc.extensible else float
    if sol.regime == "point":
        contacts = [((0.0, 0.0), sc.R, "point", where(sol.s_a), where(sol.s_a), sc.mu)]
    else:
        contacts = [((0.0, 0.0), sc.R, "arc", where(sol.s_b), where(sol.s_c), sc.mu)]
    return _Rod(s, p.x, p.y, p.theta, p.kappa, p.n1 * c - p.n2 * sn, p.n1 * sn + p.n2 * c, sc.xi, sol.f0, sol.fl,
                np.array([-math.sin(b), -math.cos(b)]), np.array([math.sin(b), -math.cos(b)]), np.zeros(2),
                np.zeros(2), contacts, float(s[-1]), _EXTENSIBLE if sc.extensible else "", _straight(sol, s))


def _rod_of_route(sol) -> _Rod:
    p = path_of(sol)
    s = p.s
    note = ""
    if sol.extensible:  # the deformed arclength, along the polyline of the nodes
        s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(p.x), np.diff(p.y)))])
        note = _EXTENSIBLE.replace("length", "length (along the nodes' polyline)")
    where = (lambda v: float(np.interp(v, p.s, s)))
    contacts = []
    for ct in sol.contacts:
        q = sol.route.pulleys[ct.pulley]
        if ct.kind == "point":
            contacts.append((q.center, q.R, "point", where(ct.s_a), where(ct.s_a), q.mu))
        elif ct.kind == "arc":
            contacts.append((q.center, q.R, "arc", where(ct.s_b), where(ct.s_c), q.mu))
    pulleys, vec = sol.route.pulleys, (lambda v: np.asarray(v, dtype=float))
    return _Rod(s, p.x, p.y, p.th, p.kappa, p.nx, p.ny, sol.xi, sol.f0, sol.fl, vec(sol.route.pull0),
                vec(sol.route.pullL), vec(pulleys[0].center), vec(pulleys[-1].center), contacts, float(s[-1]), note,
                _straight(sol, s))


def _straight(sol, s) -> tuple:
    """The lengths (in the rod's arclength s) of the straight far parts that the solver left out."""
    if not sol.cut:
        return (0.0, 0.0)
    return (float(s[1] - s[0]), float(s[-1] - s[-2]))  # (the profile prolongs each end by one node)


def on_a_route(sol) -> bool:
    """Whether ``sol`` is the one result type (:class:`capstan_ocp.Solution`, read through its
    ``route``, ``contacts`` and the route's string) rather than the cylinder's own NLP result
    (:class:`capstan_ocp.cylinder_solution.CylinderSolution`, read through its ``scene`` and
    ``problem_key``, the key of its NLP, which only it carries): tested by what the result
    carries, so that this module sits below both result types."""
    return not hasattr(sol, "problem_key")


def rod_of(sol) -> _Rod:
    if on_a_route(sol):
        return _rod_of_route(sol)
    return _rod_of_solution(sol)


def _grid(rod: _Rod, segments: int) -> np.ndarray:
    """Nodes: a uniform grid of ``segments`` on [0, ell], each contact's ends added (a grid node
    closer than a third of a segment to one of them is dropped)."""
    ell = rod.ell
    lo, hi = rod.straight[0], ell - rod.straight[1]
    uni = np.linspace(lo, hi, segments + 1)
    uni = np.unique(np.concatenate([[0.0], uni, [ell]]))
    joints = sorted({v for c in rod.contacts for v in (c[3], c[4]) if 0 < v < ell})
    if not joints:
        return uni
    h = (hi - lo) / segments
    keep = np.ones(uni.size, dtype=bool)
    for v in joints:
        keep[1:-1] &= np.abs(uni[1:-1] - v) > h / 3
    return np.unique(np.concatenate([uni[keep], joints]))


def _pieces(s_prof):
    """Index ranges of the profile between its repeated joints (where s does not increase)."""
    cuts = np.flatnonzero(np.diff(s_prof) <= 0) + 1
    return list(zip(np.concatenate([[0], cuts]), np.concatenate([cuts, [s_prof.size]])))


def _sample(s_prof, values, s_at, slope=None):
    """Values at ``s_at`` inside the profile's pieces: cubic Hermite with ``slope`` (theta with its
    curvature, so that the moments of the sampled angles are smooth), else linear."""
    out = np.interp(s_at, s_prof, values)
    if slope is None:
        return out
    for a, b in _pieces(s_prof):
        if b - a < 2:
            continue
        inside = (s_at >= s_prof[a]) & (s_at <= s_prof[b - 1])
        if inside.any():
            out[inside] = _hermite(s_prof[a:b], values[a:b], slope[a:b], s_at[inside])
    return out


def _hermite(x: np.ndarray, y: np.ndarray, dy: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The cubic Hermite interpolant of ``(x, y, dy)`` at ``at`` (``x`` increasing, ``at`` inside):
    on ``[x_k, x_k+1]`` with ``t = (at - x_k) / w``, ``w = x_k+1 - x_k``,
    ``y_k h00 + w dy_k h10 + y_k+1 h01 + w dy_k+1 h11``, with ``h00 = (1 + 2t)(1 - t)^2``,
    ``h10 = t (1 - t)^2``, ``h01 = t^2 (3 - 2t)``, ``h11 = t^2 (t - 1)``."""
    k = np.clip(np.searchsorted(x, at, side="right") - 1, 0, len(x) - 2)
    w = x[k + 1] - x[k]
    t = np.where(w > 0, (at - x[k]) / np.where(w > 0, w, 1.0), 0.0)
    h00, h10 = (1 + 2 * t) * (1 - t) ** 2, t * (1 - t) ** 2
    h01, h11 = t * t * (3 - 2 * t), t * t * (t - 1)
    return y[k] * h00 + w * dy[k] * h10 + y[k + 1] * h01 + w * dy[k + 1] * h11


def discrete_problem(rod: _Rod, segments: int, friction: bool):
    """The discrete rod of an equilibrium: angles, loads, couples, constraints."""
    nodes = _grid(rod, segments)
    h = np.diff(nodes)
    mid = 0.5 * (nodes[1:] + nodes[:-1])
    theta = _sample(rod.s, rod.theta, mid, rod.kappa)
    r0 = np.array([rod.x[0], rod.y[0]])
    N = theta.size
    loads = np.zeros((N + 1, 2))
    loads[0] = rod.f0 * rod.e0
    loads[-1] = rod.fl * rod.eL
    couples = np.zeros(N)
    n_mid = np.stack([_sample(rod.s, rod.nx, mid), _sample(rod.s, rod.ny, mid)], axis=1)
    r = positions(r0, theta, h)
    circles, normal, total = [], [], 0.0
    for centre, R, kind, s_start, s_end, mu in rod.contacts:
        tol = 1e-9 * max(rod.ell, 1.0)
        on = np.flatnonzero((nodes >= s_start - tol) & (nodes <= s_end + tol))
        on = on[(on > 0) & (on < N)]
        for k in on:
            circles.append((int(k), centre, R, kind == "point"))
            F = n_mid[k - 1] - n_mid[k]  # the contact's force on the node, from the profile
            nu = r[k] - np.asarray(centre, dtype=float)
            nu /= np.hypot(*nu)
            normal.append(F @ nu)  # the multiplier: the normal force
            if friction and mu > 0:
                ft = F - (F @ nu) * nu  # its tangential part: the friction, held dead
                total += math.hypot(*ft)
                loads[k] += ft
                C = 0.5 * (-nu[0] * ft[1] + nu[1] * ft[0])  # applied on the inner face: (-nu/2) x ft
                couples[k - 1] += 0.5 * C
                couples[k] += 0.5 * C
    closure = (rod.e0, rod.c_first, rod.eL, rod.c_last)
    return dict(theta=theta, r0=r0, h=h, xi=rod.xi, loads=loads, couples=couples, circles=circles,
                closure=closure, metric_length=rod.ell, multipliers=np.array(normal + [0.0])), mid, total
