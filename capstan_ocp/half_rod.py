"""The half rod of a symmetric route: when a route has one, and its answer as the whole rod's.

A route over one frictionless pulley (``mu = 0``) is symmetric, whatever its pull directions
``e0``, ``eL`` and the pulley's centre c and side. Let M be the reflection in the line through
c along ``e0 + eL`` (along the normal of ``e0`` when ``eL = -e0``), so that ``M eL = e0``. For a
rod ``r(s)`` with internal force ``n(s)`` the mirror image run backwards,

    r'(s) = c + M (r(ell - s) - c),     n'(s) = -M n(ell - s),

is an equilibrium of the same equations wherever the contact exerts no tangential force
(``mu = 0``: with friction, running backwards turns the sliding direction over): its end loads
are ``n'(0) = -fl e0`` and ``n'(ell) = f0 eL``, the pulley stays on the same side (the reflection
and the reversal of s each turn the rod's sides over), and the closure of the rod's position
along its load lines, ``(r(0) - c).e0 = (r(ell) - c).eL``, goes into itself. An equilibrium
with ``fl = f0`` equal to its own image is the cylinder's static half rod
(:data:`capstan_ocp.regimes.REGIMES` ``"static_point"`` and ``"static_arc"``, ending on the
symmetry plane ``top``), in the cylinder's frame of the route
(:func:`capstan_ocp.route_paths.lone_pulley_frame`: turned by rho, mirrored on the rod's left,
moved to c). Over several pulleys a route can be symmetric too, but no half rod of it is
generated: only the lone pulley's half regimes exist.

:func:`half_frame` tests a route; :func:`whole_rod` carries a half rod's answer (the cylinder's
own :class:`~capstan_ocp.cylinder_solution.CylinderSolution` of the static scene) onto the route as a
:class:`HalfRodSolution`, the :class:`capstan_ocp.Solution` of the whole rod. Its solve is
:mod:`capstan_ocp.half_rod_solve`'s.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .profile import Profile
from .regimes import route_regime
from .result_json import serial_stats, stats_of
from .route_paths import lone_pulley_frame
from .solution import READ_FORMATS, ROUTE_FORMAT, Solution
from .routes import Pulley, Route
from .scene import Scene
from .cylinder_solution import CylinderSolution
from .solution import RouteContact

__all__ = ["half_frame", "half_scene", "whole_rod", "HalfRodSolution", "HALF_ROD"]

#: The value of ``stats["rod"]`` of an answer solved on the half rod (``"whole"`` on the whole).
HALF_ROD = "half"


def half_frame(route: Route) -> tuple[float, float] | None:
    """The cylinder's frame ``(phi, rho)`` of a route that has a half rod, else None.

    A route has one when it is one frictionless pulley (module docstring): its load lines at the
    angle phi in ``(0, 2 pi)`` of the cylinder's scene, turned by rho about the pulley's centre
    (:func:`capstan_ocp.route_paths.lone_pulley_frame`). ``phi = 0`` (``eL = -e0``) has none.
    """
    if len(route.pulleys) != 1 or route.pulleys[0].mu != 0:
        return None
    frame = lone_pulley_frame(route)
    if frame is None or not 0 < frame[0] < 2 * math.pi:
        return None
    return frame


def half_scene(route: Route, f0: float, xi: float, ell: float, extensible: bool) -> Scene | None:
    """The cylinder's static scene of a route with a half rod (:func:`half_frame`), or None where
    there is none, or where the cylinder's scene does not take the rod (``ell <= pi R``)."""
    frame = half_frame(route)
    if frame is None:
        return None
    q = route.pulleys[0]
    try:
        return Scene(f0, q.d, 0.0, xi, ell, frame[0], extensible)
    except ValueError:
        return None


class _Frame:
    """The cylinder's frame moved onto the route: turned by rho, mirrored in y on the rod's left
    (``side = -1``), moved to the pulley's centre c (as :func:`capstan_ocp.route_paths.tail_path`).

    Angles are put on the branch whose tangent angle at ``s = 0``, ``th0`` in the cylinder's frame,
    lies within pi of the direction ``-e0`` in which the rod leaves its loaded end, as atan2 gives it
    (the string route's branch, :func:`capstan_ocp.route_paths.string_path`)."""

    def __init__(self, route: Route, rho: float, th0: float):
        q = route.pulleys[0]
        self.c, self.side, self.cos, self.sin, self.rho = np.asarray(q.center, float), q.sigma, math.cos(rho), \
            math.sin(rho), rho
        self.turn = 0.0
        inward = math.atan2(-route.pull0[1], -route.pull0[0])
        self.turn = 2 * math.pi * round((inward - float(self.angle(th0))) / (2 * math.pi))

    def point(self, x, y):
        x, y = np.asarray(x, float), np.asarray(y, float)
        return self.c[0] + self.cos * x - self.sin * y, self.c[1] + self.side * (self.sin * x + self.cos * y)

    def vector(self, x, y):
        x, y = np.asarray(x, float), np.asarray(y, float)
        return self.cos * x - self.sin * y, self.side * (self.sin * x + self.cos * y)

    def angle(self, a):
        """A tangent angle theta or a polar angle alpha on the pulley (both turn alike)."""
        return self.side * (np.asarray(a, float) + self.rho) + self.turn


def _mirrored_arm(v: dict, name: str):
    """The loaded arm's image under ``x -> -x``, ``s -> L - s``: ``(x, y, th, kappa, nx, ny)`` along it."""
    return (-v[f"{name}.x"][::-1], v[f"{name}.y"][::-1], -v[f"{name}.th"][::-1], v[f"{name}.kappa"][::-1],
            float(v[f"{name}.nx"][0]), -float(v[f"{name}.ny"][0]))


def _whole_values(half: CylinderSolution, frame: _Frame, kind: str) -> tuple[dict, list, list]:
    """The whole rod's values, node coordinates and widths in the route's regime and frame.

    What :func:`capstan_ocp.route_paths.path_of`, the route's plot and summary read: the loaded
    arm, the half arc and their mirror images, each moved onto the route; the arclengths those
    of the collocated rod (``ell - cut``), as the route's NLP has them.
    """
    v, out = half.values, {"f0": half.values["f0"], "fl": half.values["fl"]}
    L0 = float(v["arm0.L"][0])
    sig0, w0 = half.sigma[0], half.widths[0]

    def arm(name, x, y, th, kappa, nx, ny, s0):
        X, Y = frame.point(x, y)
        NX, NY = frame.vector(nx, ny)
        out.update({f"{name}.x": X, f"{name}.y": Y, f"{name}.th": frame.angle(th), f"{name}.kappa": frame.side * kappa,
                    f"{name}.nx": np.array([float(NX)]), f"{name}.ny": np.array([float(NY)]),
                    f"{name}.L": np.array([L0]), f"{name}.Ldef": np.array(v["arm0.Ldef"]),
                    f"{name}.s0": np.array([s0])})

    arm("arm0", v["arm0.x"], v["arm0.y"], v["arm0.th"], v["arm0.kappa"], float(v["arm0.nx"][0]),
        float(v["arm0.ny"][0]), 0.0)
    back = _mirrored_arm(v, "arm0")
    if kind == "point":
        arm("arm1", *back, L0)
        out["a0.alpha"] = np.array([float(frame.angle(math.pi / 2))])
        out["a0.lambda2"] = np.array([half.lambdas["a"]])
        return out, [sig0, 1 - sig0[::-1]], [w0, w0[::-1]]
    La, sa, wa = float(v["arc.L"][0]), half.sigma[1], half.widths[1]
    alpha_b = float(v["b.alpha"][0])
    out.update({"arc0.wrap": 2 * v["arc.wrap"], "arc0.alpha0": np.array([float(frame.angle(alpha_b))]),
                "arc0.n1": np.concatenate([v["arc.n1"], v["arc.n1"][::-1]]),
                "arc0.n2": frame.side * np.concatenate([v["arc.n2"], -v["arc.n2"][::-1]]),
                "arc0.p2": np.concatenate([v["arc.p2"], v["arc.p2"][::-1]]),
                "arc0.L": np.array([2 * La]), "arc0.Ldef": 2 * v["arc.Ldef"], "arc0.s0": np.array([L0]),
                "b0.alpha": np.array([float(frame.angle(alpha_b))]), "b0.lambda2": np.array(v["b.lambda2"]),
                "c0.alpha": np.array([float(frame.angle(math.pi - alpha_b))]), "c0.lambda2": np.array(v["b.lambda2"])})
    arm("arm1", *back, L0 + 2 * La)
    return (out, [sig0, np.concatenate([0.5 * sa, 1 - 0.5 * sa[::-1]]), 1 - sig0[::-1]],
            [w0, np.concatenate([0.5 * wa, 0.5 * wa[::-1]]), w0[::-1]])


def _whole_margins(half: CylinderSolution, kind: str) -> dict:
    """The whole rod's margins under the route's names: each half's margin is its image's too.

    ``lambda_a0 = 2 cos b`` (the point's force ``2 f0 cos b`` over f0), ``curvature_c0`` the
    image of ``R kappa(b-) + 1`` at touch-down (0 to round-off: a frictionless joint carries no
    jump of curvature), ``fl = fl / f0 = 1``.
    """
    m, R = half.margins, half.scene.R
    out = {"length_arm0": m["length_arm0"], "clearance0": m["clearance"], "length_arm1": m["length_arm0"]}
    if kind == "point":
        out.update(curvature_a0=m["curvature_a"], lambda_a0=half.lambdas["a"] / half.f0)
    else:
        out.update(wrap_arc0=2 * m["wrap"], p2_arc0=m["p2"], lambda_b0=m["lambda_b"],
                   curvature_c0=R * float(half.values["arm0.kappa"][-1]) + 1, lambda_c0=m["lambda_b"])
    out["fl"] = half.fl / half.f0
    out["self_contact"] = m["self_contact"]
    return out


def whole_rod(route: Route, half: CylinderSolution, stats: dict | None = None) -> "HalfRodSolution":
    """A half rod's answer (the cylinder's static
    :class:`~capstan_ocp.cylinder_solution.CylinderSolution`) as the route's whole rod: a
    :class:`HalfRodSolution`.

    Its contact has the half's arclengths (``s_c = ell - s_b``), the whole wrap, the half's
    concentrated force at touch-down also at lift-off (``lambda_c0 = lambda_b0``; a point's
    ``lambda_a0 = 2 f0 cos b``), ``tension_in = tension_out = f0``; the values along the rod are
    the half's and their mirror image, moved onto the route (:func:`_whole_values`).
    """
    phi, rho = half_frame(route)
    frame = _Frame(route, rho, float(half.values["arm0.th"][0]))
    kind = half.regime
    regime = route_regime((kind,), (False,))
    values, sigma, widths = _whole_values(half, frame, kind)
    margins = _whole_margins(half, kind)
    nan = math.nan
    mine = {k: v for k, v in margins.items() if k[-1] == "0"}
    if kind == "point":
        contact = RouteContact(0, "point", half.s_a, nan, nan, 0.0, half.f0, half.fl,
                               {"a0": half.lambdas["a"]}, mine)
    else:
        contact = RouteContact(0, "arc", nan, half.s_b, half.s_c, half.wrap, half.f0, half.fl,
                               {"b0": half.lambdas["b"], "c0": half.lambdas["c"]}, mine)
    sc = half.scene
    return HalfRodSolution(route, half.f0, half.fl, sc.xi, sc.ell, sc.extensible, (contact,), margins,
                           {**{k: half.stats[k] for k in ("mesh", "unknowns", "build_time") if k in half.stats},
                            **(stats or {}), "rod": HALF_ROD}, regime, half.stats["mesh"], None, None, sigma, widths,
                           values, cut=half.cut, half=half, frame=(phi, rho))


@dataclass(repr=False)
class HalfRodSolution(Solution):
    """The :class:`capstan_ocp.Solution` of a route solved on its half rod (:func:`whole_rod`).

    Everything a Solution offers describes the whole rod: the contact, the margins, the
    profile (the half's mirrored, :meth:`capstan_ocp.solution.Profile.mirrored`, and moved onto
    the route), the centre line and plot, the stability test, the sensitivities, to_json and
    from_json. ``w`` and ``params`` are None (there is no NLP of the whole rod): the half's are
    ``half.w`` and ``half.params``, and a warm start from this answer on a route without a half
    rod starts from its path.

    Attributes
    ----------
    half : CylinderSolution
        The cylinder's static half rod that was solved (its scene in the cylinder's frame).
    frame : (phi, rho)
        The cylinder's frame of the route (:func:`half_frame`).
    """

    half: CylinderSolution | None = None
    frame: tuple = (math.pi, 0.0)

    #: What :meth:`capstan_ocp.Solution.from_dict` reads as this type: ``data["rod"]``.
    ROD = HALF_ROD

    @property
    def profile(self) -> Profile:
        """The half's profile mirrored (the whole rod, the straight parts left out put back), moved onto
        the route: positions turned, mirrored and moved; theta turned; kappa, m and n2 change sign
        on the rod's left; s, the tension n1, p2, strain and sigma unchanged."""
        if self._profile is None:
            p = self.half.profile
            frame = _Frame(self.route, self.frame[1], float(self.half.values["arm0.th"][0]))
            x, y = frame.point(p.x, p.y)
            cols = p.columns()
            cols.update(x=x, y=y, theta=frame.angle(p.theta), kappa=frame.side * p.kappa, m=frame.side * p.m,
                        n2=frame.side * p.n2)
            self._profile = Profile(**cols)
        return self._profile

    def sensitivities(self) -> dict:
        """The half rod's sensitivities (:meth:`capstan_ocp.Solution.sensitivities`) under the route's names.

        Against ``f0``, ``xi``, ``ell``, ``d`` (``d0``) and ``phi`` the scene stays symmetric and
        the half rod's derivative is the whole rod's. A pull direction alone turned,
        ``pull0`` or ``pullL``, is the whole load turned by half as much (which changes no result:
        the pulley is round and the rod's ends free) and the load lines opened by ``side`` or
        ``-side`` as much: ``d/dpull0 = side d/dphi = -d/dpullL``. Nothing moves with the pulley's
        centre (0 against ``cx0``, ``cy0``). Against ``mu`` (``mu0``) the half rod has no friction
        to differentiate: NaN, as :meth:`capstan_ocp.Solution.sensitivities` gives (the whole rod's
        frictionless regime gives 0: its friction terms are not in its NLP).
        """
        h, side = self.half.sensitivities(), self.route.pulleys[0].sigma
        out = {}
        for q in ("ratio", "fl", "s_a", "s_b", "s_c", "wrap"):
            if q not in h:
                continue
            r = h[q]
            row = {"f0": r["f0"], "xi": r["xi"], "ell": r["ell"], "pull0": side * r["phi"], "pullL": -side * r["phi"],
                   "d0": r["d"], "mu0": math.nan, "cx0": 0.0, "cy0": 0.0, "d": r["d"], "mu": math.nan, "phi": r["phi"]}
            out[q] = row
            if q not in ("ratio", "fl"):
                out[q + "0"] = row
        return out

    def to_dict(self) -> dict:
        """The route, the half rod's Solution (:meth:`capstan_ocp.Solution.to_dict`), the stats, error and
        alternatives: :meth:`from_dict` rebuilds the whole rod from them (:func:`whole_rod`)."""
        return {"format": ROUTE_FORMAT, "rod": HALF_ROD,
                "route": {"pulleys": [asdict(q) for q in self.route.pulleys], "pull0": list(self.route.pull0),
                          "pullL": list(self.route.pullL)},
                "half": self.half.to_dict(), "stats": serial_stats(self.stats),
                "error": None if self.error is None else dict(self.error),
                "alternatives": [a.to_dict() for a in self.alternatives]}

    @classmethod
    def from_dict(cls, data: dict) -> "HalfRodSolution":
        """The HalfRodSolution that :meth:`to_dict` wrote."""
        if data.get("format") not in READ_FORMATS or data.get("rod") != HALF_ROD:
            raise ValueError(f"data is not a capstan_ocp half-rod route solution (format {data.get('format')!r}, "
                             f"rod {data.get('rod')!r}; expected {ROUTE_FORMAT!r}, {HALF_ROD!r})")
        r = data["route"]
        route = Route(tuple(Pulley(tuple(q["center"]), q["d"], q["mu"], q["side"]) for q in r["pulleys"]),
                      tuple(r["pull0"]), tuple(r["pullL"]), r.get("phi"))
        sol = whole_rod(route, CylinderSolution.from_dict(data["half"]), stats_of(data["stats"]))
        sol.error = data["error"]
        sol.alternatives = tuple(Solution.from_dict(a) for a in data["alternatives"])
        return sol
