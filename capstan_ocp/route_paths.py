"""Paths along a route: the rod's state along its arclength, and every regime's unknowns read off it.

A *path* is the rod's position, angle, curvature and internal force along its material
arclength, with where each contact starts and ends. The string route is one
(:func:`string_path`: straight common tangents, arcs, the tension growing by ``exp(mu phi)``);
every solution is one (:func:`path_of`). A regime's starting guess is read off a path after
moving the contacts whose kind changes (:func:`moved_contacts`): an arc shrinks to its middle
point, a point opens into a short arc, a pulley touched anew is touched at the path's closest
approach. The mesh widths of a regime (graded toward the contacts over the elastica length and
toward touch-down over the layer mu/2) come from the same path.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .collocation import nodes
from .guess import cold_guess
from .kernels import kernels, route_path
from .mesh import Mesh, graded_phase_widths
from .regimes import Arm, Regime, regime_for
from .routes import Pulley, Route, StringRoute, string_route
from .scene import Scene
from .tails import cut_length, straight_parts

__all__ = ["Path", "string_path", "tail_path", "lone_pulley_frame", "path_of", "string_kinds", "end_arms", "moved_contacts", "values_from_path",
           "route_params", "layout", "cut_of"]

#: Half the angle of the arc that a point contact opens into when its curvature bound fails.
OPENING = 0.02


def end_arms(route: Route, string: StringRoute, ell: float) -> tuple[float, float]:
    """Lengths of the two end arms of the string route: the closure and the total length.

    With ``r(0) = t_0 + L0 e0`` and ``r(ell) = l_n + L1 eL`` (t: touch-down, l: lift-off),
    ``(r(0) - c_0).e0 = (r(ell) - c_n).eL`` and ``L0 + L1 = ell - inner``.
    """
    e0, eL = np.asarray(route.pull0), np.asarray(route.pullL)
    inner = float(string.wrapped_length.sum() + string.spans.sum())
    a = float((string.touchdown[0] - route.pulleys[0].center) @ e0)
    b = float((string.liftoff[-1] - route.pulleys[-1].center) @ eL)
    total = ell - inner
    L0 = 0.5 * (total + b - a)
    return L0, total - L0


@dataclass
class Path:
    """The rod's state along its material arclength, and where each contact lies on it.

    ``s, x, y, th, kappa, nx, ny`` are node values (piecewise linear between them; the force
    is read inside a phase, never across a joint). ``contacts[i] = (kind, s_start, s_end,
    lambda)`` for each touched pulley i; ``lambda`` is the concentrated force there (at the
    point, or at lift-off).
    """

    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    th: np.ndarray
    kappa: np.ndarray
    nx: np.ndarray
    ny: np.ndarray
    contacts: dict
    fl: float

    def at(self, key: str, s) -> np.ndarray:
        return np.interp(s, self.s, getattr(self, key))

    def force(self, s: float) -> np.ndarray:
        return np.array([self.at("nx", s), self.at("ny", s)])

    def trimmed(self, S0: float, S1: float) -> "Path":
        """The path without its first ``S0`` and last ``S1`` of material length (straight far
        parts of the end arms), its arclength counted from the new start."""
        end = float(self.s[-1]) - S1
        keep = (self.s > S0) & (self.s < end)
        s = np.concatenate([[S0], self.s[keep], [end]])
        cols = {k: self.at(k, s) for k in ("x", "y", "th", "kappa", "nx", "ny")}
        contacts = {i: (k, a - S0, b - S0, lam) for i, (k, a, b, lam) in self.contacts.items()}
        return Path(s - S0, **cols, contacts=contacts, fl=self.fl)

    def prolonged(self, S0: float, S1: float, extensible: bool, n: int = 30) -> "Path":
        """The path with straight parts of material length ``S0`` before its start and ``S1`` after
        its end, along its end tangents, each stretched by ``1 + |n|`` on the extensible rod."""
        if S0 == 0 and S1 == 0:
            return self
        body = (self.s, self.x, self.y, self.th, self.kappa, self.nx, self.ny)
        return _joined([body], S0, S1, extensible, self.contacts, self.fl, n)


def _straight(part: tuple, k: int, u: np.ndarray, extensible: bool) -> tuple:
    """The straight continuation of a path's columns ``part = (s, x, y, th, kappa, nx, ny)`` along
    the tangent at node k, at material lengths u from it (stretched by ``1 + |n|`` on the
    extensible rod)."""
    s, x, y, th, _, nx, ny = part
    t = np.array([math.cos(th[k]), math.sin(th[k])])
    stretch = 1.0 + (math.hypot(nx[k], ny[k]) if extensible else 0.0)
    return (s[k] + u, x[k] + stretch * u * t[0], y[k] + stretch * u * t[1], np.full(u.size, th[k]),
            np.zeros(u.size), np.full(u.size, nx[k]), np.full(u.size, ny[k]))


def _joined(parts: list, S0: float, S1: float, extensible: bool, contacts: dict, fl: float, n: int = 30) -> Path:
    """The path through ``parts`` (tuples of its seven columns, in order), prolonged by straight parts
    of material length ``S0`` before and ``S1`` after (:meth:`Path.prolonged`, ``n`` nodes each),
    every column concatenated once; its arclength and contacts shifted by S0."""
    head = [_straight(parts[0], 0, np.linspace(-S0, 0.0, n)[:-1], extensible)] if S0 else []
    tail = [_straight(parts[-1], -1, np.linspace(0.0, S1, n)[1:], extensible)] if S1 else []
    s, x, y, th, kappa, nx, ny = (np.concatenate(col) for col in zip(*head, *parts, *tail))
    if S0:
        s = s + S0
        contacts = {i: (k, a + S0, b + S0, lam) for i, (k, a, b, lam) in contacts.items()}
    return Path(s, x, y, th, kappa, nx, ny, contacts=contacts, fl=fl)


def cut_of(regime: Regime, route: Route, path: Path, f0: float, xi: float, extensible: bool,
           old: float = 0.0) -> float:
    """Material length of the straight far parts of the two end arms to leave out of the NLP.

    The one rule of the cylinder (:func:`capstan_ocp.tails.cut_length`, :data:`capstan_ocp.tails.TAIL_LENGTHS`):
    an end arm is straight to round-off past ``TAIL_LENGTHS`` elastica lengths ``sqrt(xi / F)``
    from its contact, and prolonging the loaded arm by S0 and the driving arm by S1 with
    ``S0 (1 + f0) = S1 (1 + fl)`` (``1`` for the inextensible rod) keeps the closure
    ``(r(0) - c_first).pull0 = (r(ell) - c_last).pullL``, since each end moves along its own pull
    direction. When an end arm of the path (with the regime's contacts) is longer than
    ``4 TAIL_LENGTHS`` elastica lengths and both are longer than ``TAIL_LENGTHS``, both are cut
    to leave the shorter ``TAIL_LENGTHS`` (:func:`capstan_ocp.tails.cut_length`);
    a warm start keeps ``old`` while its collocated arms stay within 1/4 and 4 times that.
    """
    moved = moved_contacts(path, route, regime.kinds)
    first, last = min(moved), max(moved)
    lengths = (moved[first][1], float(path.s[-1]) - moved[last][2])
    # the driving arm's force is |fl| (a path's fl may be of either sign)
    return cut_length(lengths, (f0, abs(path.fl)), xi, f0, path.fl, extensible, old)


def string_path(route: Route, string: StringRoute, f0: float, xi: float, ell: float, kinds: tuple) -> Path:
    """The string route as a path: straight spans, arcs on the pulleys touched, tension by exp(mu phi).

    Its tangent angle is continuous along the rod (:func:`_unwrapped`), as the regimes' unknowns
    are: on pulley k it turns from ``theta_k`` to ``theta_k+1 = theta_k - sigma_k phi_k``.
    """
    touched = [i for i, k in enumerate(kinds) if k != "none"]
    sub = Route(tuple(route.pulleys[i] for i in touched), route.pull0, route.pullL)
    st = string_route(sub) if len(touched) < len(kinds) else string
    L0, L1 = end_arms(sub, st, ell)
    parts, contacts, T, s0 = [], {}, f0, 0.0

    def straight(start, theta, length, T, n=60):
        t = np.array([math.cos(theta), math.sin(theta)])
        u = np.linspace(0.0, length, n)
        parts.append((s0 + u, start[0] + u * t[0], start[1] + u * t[1], np.full(n, theta), np.zeros(n),
                      np.full(n, T * t[0]), np.full(n, T * t[1])))
        return s0 + length

    # The tangent angle is continuous along the rod (a joint's equation is ``th = alpha - sigma pi/2``,
    # not modulo 2 pi): each straight part continues the angle at the end of the arc before it, on
    # its branch, not atan2's (-pi, pi]. A jump of 2 pi where the rod's direction crosses -x left
    # every start of such a route far from convergence (issue 25: 5 of 12 orientations of one
    # pulley refused), and whole_route, from this path too, converged to a rod looping there.
    theta = _unwrapped(st.directions, st.wraps, [route.pulleys[i].sigma for i in touched])
    s0 = straight(st.touchdown[0] - L0 * np.array([math.cos(theta[0]), math.sin(theta[0])]), theta[0], L0, T)
    for k, i in enumerate(touched):
        q: Pulley = route.pulleys[i]
        wrap, sg, R = float(st.wraps[k]), q.sigma, q.R
        th_in = theta[k]
        u = np.linspace(0.0, 1.0, 60)
        th = th_in - sg * wrap * u
        alpha = th + sg * math.pi / 2
        n1 = T * np.exp(q.mu * wrap * u)
        n2 = sg * q.mu * n1 / (2 * R)
        c, sn = np.cos(th), np.sin(th)
        parts.append((s0 + R * wrap * u, q.center[0] + R * np.cos(alpha), q.center[1] + R * np.sin(alpha), th,
                      np.full(60, -sg / R), n1 * c - n2 * sn, n1 * sn + n2 * c))
        T = float(n1[-1])
        contacts[i] = ("arc", s0, s0 + R * wrap, math.sqrt(xi * T) / R)
        s0 += R * wrap
        if k < len(touched) - 1:
            s0 = straight(st.liftoff[k], theta[k + 1], float(st.spans[k]), T)
    straight(st.liftoff[-1], theta[-1], L1, T)
    arrays = [np.concatenate(a) for a in zip(*parts)]
    return Path(*arrays, contacts=contacts, fl=T)


def lone_pulley_frame(route: Route) -> tuple[float, float] | None:
    """A one-pulley route as the cylinder's scene of :func:`Route.single` moved rigidly.

    With the pulley on the rod's right, ``Route.single(d, mu, phi)`` pulls along
    ``e0 = (-sin b, -cos b)`` and ``eL = (sin b, -cos b)``, ``b = (pi - phi)/2``, so
    ``e0 . eL = -cos phi`` and ``e0 x eL = sin phi``; the route is that scene turned by
    ``rho = angle(pull0) - angle(e0)`` about the pulley's centre (and, on the rod's left,
    mirrored in the line ``y = cy`` first). Returns ``(phi, rho)`` in the mirrored frame, or
    None for a route over several pulleys.
    """
    if len(route.pulleys) != 1:
        return None
    sg = route.pulleys[0].sigma
    e0 = np.array([route.pull0[0], sg * route.pull0[1]])
    eL = np.array([route.pullL[0], sg * route.pullL[1]])
    phi = math.atan2(float(e0[0] * eL[1] - e0[1] * eL[0]), -float(e0 @ eL)) % (2 * math.pi)
    b = 0.5 * (math.pi - phi)
    rho = math.atan2(e0[1], e0[0]) - math.atan2(-math.cos(b), -math.sin(b))
    return phi, rho


def tail_path(route: Route, f0: float, xi: float, ell: float, kind: str, n: int = 80) -> Path | None:
    """The cold start of one pulley as a path: each free arm the tail of an infinite elastica.

    The guess of :func:`capstan_ocp.guess.cold_guess` (the load's point of contact from the
    force balance, or an arc from the touch-down angle of the tails), made in the cylinder's
    frame of :func:`lone_pulley_frame` and moved onto the route. Far below a pulley's
    transition load the string route is a poor start (its arms lie far from the tangents of
    the bent rod); this one is the start a lone cylinder has always had. The internal force is
    ``-f0 e0`` on the loaded arm and ``fl eL`` on the driving arm; on an arc, ``n1`` of the
    guess along the tangent and ``n2`` its touch-down value, then ``mu n1 / (2 R)``.

    Returns None where there is no such frame (several pulleys, mu = 0, or a wrap the cylinder's
    scene does not take).
    """
    frame = lone_pulley_frame(route)
    q = route.pulleys[0]
    if frame is None or q.mu == 0:
        return None
    phi, rho = frame
    try:
        scene = Scene(f0, q.d, q.mu, xi, ell, phi)
    except ValueError:
        return None
    regime = regime_for(kind, False)
    sigma = [np.linspace(0.0, 1.0, n) for _ in regime.phases]
    v = cold_guess(regime, scene, sigma)
    fl, R, b = float(np.ravel(v["fl"])[0]), scene.R, scene.tilt
    e0, eL = np.array([-math.sin(b), -math.cos(b)]), np.array([math.sin(b), -math.cos(b)])
    parts, s0, contacts = [], 0.0, {}
    for ph, sg in zip(regime.phases, sigma):
        L = float(np.ravel(v[f"{ph.name}.L"])[0])
        s = s0 + L * sg
        if isinstance(ph, Arm):
            force = -f0 * e0 if ph.force == "f0" else fl * eL
            parts.append((s, v[f"{ph.name}.x"], v[f"{ph.name}.y"], v[f"{ph.name}.th"], v[f"{ph.name}.kappa"],
                          np.full(n, force[0]), np.full(n, force[1])))
        else:
            wrap = float(np.ravel(v[f"{ph.name}.wrap"])[0])
            alpha = float(np.ravel(v[f"{regime.joints[0].name}.alpha"])[0]) - wrap * sg
            th = alpha - math.pi / 2
            n1 = np.asarray(v[f"{ph.name}.n1"], dtype=float)
            n2 = q.mu * n1 / (2 * R)
            n2[0] = float(np.ravel(v[f"{ph.name}.n2b"])[0])
            c, sn = np.cos(th), np.sin(th)
            parts.append((s, R * np.cos(alpha), R * np.sin(alpha), th, np.full(n, -1 / R),
                          n1 * c - n2 * sn, n1 * sn + n2 * c))
            contacts[0] = ("arc", s0, s0 + L, float(np.ravel(v[f"{regime.joints[-1].name}.lambda2"])[0]))
        s0 += L
    if kind == "point":
        a = float(np.ravel(v[f"{regime.phases[0].name}.L"])[0])
        contacts[0] = ("point", a, a, float(np.ravel(v[f"{regime.joints[0].name}.lambda2"])[0]))
    s, x, y, th, kappa, nx, ny = (np.concatenate(c) for c in zip(*parts))
    # Onto the route: turned by rho, then mirrored on the rod's left (y -> -y turns every angle
    # and curvature over), then moved to the pulley's centre.
    sg, c, sn = q.sigma, math.cos(rho), math.sin(rho)
    x, y = c * x - sn * y, sn * x + c * y
    nx, ny = c * nx - sn * ny, sn * nx + c * ny
    return Path(s, q.center[0] + x, q.center[1] + sg * y, sg * (th + rho), sg * kappa, nx, sg * ny,
                contacts=contacts, fl=fl)


def _unwrapped(directions, wraps, sigmas) -> np.ndarray:
    """The string route's straight parts' angles on one continuous branch along the rod.

    ``directions[k]`` are atan2's; the rod turns by ``-sigma_k phi_k`` on pulley k, so the part after it
    has the angle ``theta_k - sigma_k phi_k``, equal to ``directions[k + 1]`` modulo 2 pi.
    """
    theta = [float(directions[0])]
    for k, (w, sg) in enumerate(zip(wraps, sigmas)):
        end = theta[-1] - sg * float(w)
        theta.append(float(directions[k + 1]) + 2 * math.pi * round((end - float(directions[k + 1])) / (2 * math.pi)))
    return np.array(theta)


def path_of(sol: "Solution") -> Path:
    """A route's solution (:class:`capstan_ocp.Solution`) as a path, with the straight far parts
    of its end arms left out of the NLP (``sol.cut``) put back.

    Built once per solution and kept in ``sol._path`` (a solution's values do not change once it
    is made): a continuation step reads its last point's path three times (the self-contact
    margin, the next step's grading and its start)."""
    kept = getattr(sol, "_path", None)
    if kept is not None:
        return kept
    path = _path_of(sol)
    if hasattr(sol, "_path"):
        sol._path = path
    return path


def _path_of(sol) -> Path:
    regime = sol.nlp_regime
    lib = kernels()  # (compiled evaluation on: kernels.c's columns, the same doubles as _phase_parts')
    body = None if lib is None else route_path(lib, sol.values, sol.params, sol.sigma)
    parts = _phase_parts(sol) if body is None else [tuple(body)]
    contacts = {}
    for c in sol.contacts:
        if c.kind == "point":
            contacts[c.pulley] = ("point", c.s_a, c.s_a, c.lambdas[regime.joint_of("point", c.pulley).name])
        elif c.kind == "arc":
            contacts[c.pulley] = ("arc", c.s_b, c.s_c, c.lambdas[regime.joint_of("liftoff", c.pulley).name])
    S0, S1 = straight_parts(sol.cut, sol.f0, sol.fl, sol.extensible)
    contacts = {i: (k, a - S0, b - S0, lam) for i, (k, a, b, lam) in contacts.items()}
    if body is not None and not (S0 or S1):  # (the kernel's columns are the path's: nothing to join)
        return Path(*parts[0], contacts=contacts, fl=sol.fl)
    # (the prolonged parts joined with the phases: each column concatenated once)
    return _joined(parts, S0, S1, sol.extensible, contacts, sol.fl)


def _phase_parts(sol) -> list:
    """The columns ``(s, x, y, th, kappa, nx, ny)`` of each phase of a route solution, from its
    values: along a phase ``s = s0 + L sigma``; an arm's state as solved, its force constant; an
    arc on its pulley, ``alpha = alpha0 - sigma_q wrap sigma``, ``th = alpha - sigma_q pi / 2``,
    ``kappa = -sigma_q / R``, its force ``(n1, n2)`` in the tangent's frame turned by th."""
    regime, v, sigma = sol.nlp_regime, sol.values, sol.sigma
    parts = []
    for ip, ph in enumerate(regime.phases):
        s0, L = float(v[f"{ph.name}.s0"][0]), float(v[f"{ph.name}.L"][0])
        s = s0 + L * sigma[ip]
        if isinstance(ph, Arm):  # (an arm's force is constant: its one value at every node)
            parts.append((s, v[f"{ph.name}.x"], v[f"{ph.name}.y"], v[f"{ph.name}.th"], v[f"{ph.name}.kappa"],
                          np.full(s.size, float(v[f"{ph.name}.nx"][0])), np.full(s.size, float(v[f"{ph.name}.ny"][0]))))
        else:
            q = sol.route.pulleys[ph.pulley]
            wrap = float(v[f"{ph.name}.wrap"][0])
            alpha = float(v[f"{ph.name}.alpha0"][0]) - q.sigma * wrap * sigma[ip]
            th = alpha - q.sigma * math.pi / 2
            n1, n2 = v[f"{ph.name}.n1"], v[f"{ph.name}.n2"]
            c, sn = np.cos(th), np.sin(th)
            parts.append((s, q.center[0] + q.R * np.cos(alpha), q.center[1] + q.R * np.sin(alpha), th,
                          np.full(s.size, -q.sigma / q.R), n1 * c - n2 * sn, n1 * sn + n2 * c))
    return parts


def moved_contacts(path: Path, route: Route, kinds: tuple) -> dict:
    """Where each contact of the new kinds starts and ends on the path, and its concentrated force."""
    out = {}
    for i, kind in enumerate(kinds):
        if kind == "none":
            continue
        q = route.pulleys[i]
        old = path.contacts.get(i)
        if old is None:  # a pulley touched anew: at the path's closest approach
            dist = np.hypot(path.x - q.center[0], path.y - q.center[1])
            k = int(np.argmin(dist))
            old = ("point", path.s[k], path.s[k], 1e-3 * abs(path.fl))
        was, a, b, lam = old
        if kind == "point":
            if was == "arc":  # the arc shrinks to its middle; its net force is the point's
                jump = path.force(b + 1e-9) - path.force(a - 1e-9)
                lam = float(np.hypot(*jump)) / math.sqrt(1 + q.mu ** 2)
            out[i] = ("point", 0.5 * (a + b), 0.5 * (a + b), lam)
        else:
            if was == "point":  # the point opens into a short arc
                a, b, lam = a - OPENING * q.R, b + OPENING * q.R, 0.5 * lam
            out[i] = ("arc", a, b, lam)
    return out


def values_from_path(regime: Regime, route: Route, path: Path, sigma: list, f0: float) -> dict:
    """Physical values of every unknown of a regime, read off a path with its contacts moved.

    A joint's angle is the path's tangent angle there turned to the pulley's normal (``alpha =
    th + sigma pi/2``, on the branch of the arms' angles); its concentrated force is the moved
    contact's. An arm is the path between its contacts, with the force at its middle; an arc
    starts with the path's force, in the arc's frame.
    """
    moved = moved_contacts(path, route, regime.kinds)
    edges = [0.0] + [e for i in sorted(moved) for e in moved[i][1:3]] + [float(path.s[-1])]
    values = {"f0": np.array([f0]), "fl": np.array([path.fl])}
    for j in regime.joints:
        _, a, _, lam = moved[j.pulley]
        if regime.role(j) in ("point", "touchdown"):
            values[f"{j.name}.alpha"] = path.at("th", a) + route.pulleys[j.pulley].sigma * math.pi / 2
        values[f"{j.name}.lambda2"] = lam  # a frictional touch-down has none (no such unknown)
    arm_k = 0
    for ph, sg in zip(regime.phases, sigma):
        if isinstance(ph, Arm):
            a, b = edges[2 * arm_k], edges[2 * arm_k + 1]
            arm_k += 1
            L = max(b - a, 1e-3)
            for key in ("x", "y", "th", "kappa"):
                values[f"{ph.name}.{key}"] = path.at(key, a + L * sg)
            values[f"{ph.name}.L"] = L
            values[f"{ph.name}.nx"], values[f"{ph.name}.ny"] = path.force(a + 0.5 * L)
        else:
            q = route.pulleys[ph.pulley]
            _, a, b, _ = moved[ph.pulley]
            values[f"{ph.name}.wrap"] = (b - a) / q.R
            th = path.at("th", a)
            n = path.force(a + 1e-9 * max(b - a, 1e-9))
            values[f"{ph.name}.n1b"] = float(n @ [math.cos(th), math.sin(th)])
            values[f"{ph.name}.n2b"] = q.sigma * float(n @ [-math.sin(th), math.cos(th)])
    return values


def route_params(route: Route, f0: float, xi: float, ell: float) -> dict:
    """The route NLP's scalar parameters: the scene and the scales of the unknowns."""
    Rmin = min(q.R for q in route.pulleys)
    extent = max([ell / 2] + [math.hypot(*q.center) + q.R for q in route.pulleys])
    out = {"f0": f0, "xi": xi, "ell": ell, "e0x": route.pull0[0], "e0y": route.pull0[1],
           "eLx": route.pullL[0], "eLy": route.pullL[1], "fs": f0,
           "ks": max(1.0 / Rmin, math.sqrt(2 * f0 / xi)), "ls": extent}
    for i, q in enumerate(route.pulleys):
        out.update({f"R{i}": q.R, f"mu{i}": q.mu, f"cx{i}": q.center[0], f"cy{i}": q.center[1],
                    f"sigma{i}": q.sigma})
    return out


def widths_of(regime: Regime, mesh: Mesh, route: Route, lengths: list, tensions: list, xi: float) -> list:
    """Mesh widths per phase (:func:`capstan_ocp.mesh.graded_phase_widths`, as for one cylinder):
    arms graded toward their contacts over the elastica length, each arc toward touch-down over
    the layer ``mu / 2`` of its pulley."""
    mus = [route.pulleys[ph.pulley].mu if not isinstance(ph, Arm) else 0.0 for ph in regime.phases]
    return graded_phase_widths(regime, mesh, lengths, tensions, mus, xi)


def layout(regime: Regime, mesh: Mesh, route: Route, path: Path, xi: float) -> tuple[list, list]:
    """Widths and node coordinates of a regime whose phases are read off a path."""
    widths = layout_widths(regime, mesh, route, path, xi)
    return widths, [nodes(w, mesh.degree) for w in widths]


def layout_widths(regime: Regime, mesh: Mesh, route: Route, path: Path, xi: float) -> list:
    """The widths of :func:`layout` alone."""
    moved = moved_contacts(path, route, regime.kinds)
    edges = [0.0] + [e for i in sorted(moved) for e in moved[i][1:3]] + [float(path.s[-1])]
    lengths, tensions, arm_k = [], [], 0
    for ph in regime.phases:
        if isinstance(ph, Arm):
            a, b = edges[2 * arm_k], edges[2 * arm_k + 1]
            arm_k += 1
            lengths.append(b - a)
            mid = 0.5 * (a + b)
            tensions.append(float(np.hypot(path.at("nx", mid), path.at("ny", mid))))  # (|path.force(mid)|)
        else:
            _, a, b, _ = moved[ph.pulley]
            lengths.append(b - a)
            tensions.append(0.0)
    return widths_of(regime, mesh, route, lengths, tensions, xi)


def string_kinds(route: Route, string: StringRoute) -> tuple:
    """The pulleys the taut string touches: drop each intermediate pulley that the string route
    without it clears, lying on its declared side of the rod (a pulley on the wrong side must be
    wrapped). The first and last pulleys start touched: the load lines leave from them (the
    closure measures the ends from their centres); the active set may still lift the rod off them.

    It depends on the route's geometry alone (not on the load, nor on ``string``, the route's own
    string route), and is kept per route: a cold solve over three pulleys asked for it four times,
    each building the string paths of the routes without a pulley (about 0.3 ms each)."""
    return _string_kinds(route)


@lru_cache(maxsize=512)
def _string_kinds(route: Route) -> tuple:
    kinds = ["arc"] * len(route.pulleys)
    for i, q in enumerate(route.pulleys[1:-1], start=1):
        rest = [j for j in range(len(kinds)) if kinds[j] != "none" and j != i]
        if not rest:
            continue
        sub = Route(tuple(route.pulleys[j] for j in rest), route.pull0, route.pullL)
        try:
            st = string_route(sub)
        except ValueError:
            continue
        path = string_path(sub, st, 1.0, 1.0, polyline_length(st) + 2e3, tuple("arc" for _ in rest))
        dx, dy = path.x - q.center[0], path.y - q.center[1]
        k = int(np.argmin(np.hypot(dx, dy)))
        clear = math.hypot(dx[k], dy[k]) > q.R
        # The pulley's side of the rod at the closest point: sign of t x (c - r), + on the left.
        t = (math.cos(path.th[k]), math.sin(path.th[k]))
        left = t[0] * (-dy[k]) - t[1] * (-dx[k]) > 0
        if clear and left == (q.sigma < 0):
            kinds[i] = "none"
    return tuple(kinds)


def polyline_length(st: StringRoute) -> float:
    return float(st.wrapped_length.sum() + st.spans.sum())
