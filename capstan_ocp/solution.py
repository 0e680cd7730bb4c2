"""The results of a route: each pulley's contact and the equilibrium of the whole rod."""
from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np

from .assembler import Problem, scalars
from .margins import ADMISSIBILITY_TOL, Margins, self_contact_margin
from .mesh import Mesh
from .regimes import Arm, Regime, route_regime
from .route_paths import path_of
from .routes import Pulley, Route, StringRoute, string_route, string_wraps
from .scene import SCENE_FIELDS, Scene
from .display import clipped
from .solution_text import html_of, summary_of
from .profile import Profile, rod_profile
from .result_json import Saved, serial_stats, stats_of
from .stability import Tested
from .tails import straight_part_rate, straight_parts

__all__ = ["RouteContact", "Solution", "route_solution", "margin_pulley", "error_between", "ROUTE_FORMAT",
           "READ_FORMATS"]

#: The tag of a serialized Solution (:meth:`Solution.to_dict`); its number changes with the layout.
#: (Release 0.11's cylinder wrote ``capstan_ocp.Solution/1``, another layout: read it with
#: :func:`capstan_ocp.as_route.read_solution`.)
ROUTE_FORMAT = "capstan_ocp.Solution/2"

#: The tags :meth:`Solution.from_dict` reads: its own, and a route's of releases 0.5 to 0.11 (the
#: same layout, under the type's old name).
READ_FORMATS = (ROUTE_FORMAT, "capstan_ocp.RouteSolution/1")


@lru_cache(maxsize=1024)
def margin_pulley(name: str) -> int | None:
    """The pulley a margin belongs to (its trailing index), or None for a margin of the whole rod.
    (Kept per name: every solution asks it of each margin for each pulley, a tenth of
    :func:`route_solution`'s own time when it was matched afresh.)"""
    m = re.fullmatch(r"(?:clearance|wrap_arc|p2_arc|curvature_[abc]|lambda_[abc])(\d+)", name)
    return int(m.group(1)) if m else None


@dataclass(frozen=True)
class RouteContact:
    """The contact of the rod with one pulley: the one result type's ``contacts[i]``.

    A route's solution (:class:`capstan_ocp.Solution`) has one per pulley; a cylinder's
    (:class:`Solution`) one, ``contacts[0]``, the same as the one-pulley route's at the same
    scene. Absent values are NaN here (the short names ``sol.s_a`` ... of a one-pulley scene
    say None instead).

    Attributes
    ----------
    pulley : int
        Its index in the route (0 on the cylinder).
    kind : {"none", "point", "arc"}
    s_a : float
        Material arclength of a point contact (NaN otherwise).
    s_b, s_c : float
        Material arclengths of an arc's touch-down and lift-off (NaN otherwise).
    wrap : float
        The arc's wrap angle ``alpha_b - alpha_c`` (times the pulley's side), radians; 0 unless an arc.
    tension_in, tension_out : float
        ``|n|`` on the free arms before and after the pulley (f0 and fl on one pulley).
    lambdas : dict
        Concentrated normal forces ``lambda2`` at its joints, by joint name with the pulley's
        index (``a<i>``, ``b<i>``, ``c<i>``).
    margins : dict
        Its sign conditions (>= 0 when satisfied), by name with the pulley's index:
        ``clearance<i>`` for every kind, ``lambda_a<i>``, ``curvature_a<i>`` (a point),
        ``wrap_arc<i>``, ``p2_arc<i>``, ``lambda_c<i>``, ``curvature_c<i>`` (an arc).
    """

    pulley: int
    kind: str
    s_a: float
    s_b: float
    s_c: float
    wrap: float
    tension_in: float
    tension_out: float
    lambdas: dict
    margins: dict

    @property
    def ratio(self) -> float:
        """``tension_out / tension_in``: this pulley's share of fl/f0."""
        return self.tension_out / self.tension_in


@dataclass
class Solution(Tested, Saved):
    """An admissible equilibrium of a rod over a route.

    Attributes
    ----------
    route : Route
    f0, fl : float
        The loads at ``s = 0`` and ``s = ell``; ``ratio = fl / f0``.
    xi, ell : float
    extensible : bool
    contacts : tuple of RouteContact
        One per pulley, in route order.
    margins : dict
        Every sign condition of the regime, and ``self_contact``.
    stats : dict
        The last solve's ``status``, ``iterations``, ``residual``, ``method``; ``rounds`` (regime
        changes) and ``steps`` (continuation steps) of the selection.
    regime : str
        The contacts in one word: the kind on the pulley (``"point"``, ``"arc"`` or ``"none"``)
        on a one-pulley route, the cylinder's regime name; on several pulleys the
        kinds joined by ``+`` in route order (``"point+arc"``, ``"arc+none+arc"``).
    kinds : tuple of str
        The contact kind on each pulley (``regime.split("+")``).
    nlp_regime : Regime
        The regime the NLP was built from (:func:`capstan_ocp.regimes.route_regime`: its phases,
        joints and the transition pulley, if any).
    s_a, s_b, s_c, wrap, lambdas
        On a one-pulley route, ``contacts[0]``'s under the cylinder's names and conventions
        (docs/model.md): None where a contact has no such arclength, and the
        lambdas by the joint's letter (``"c"``, not ``"c0"``). An AttributeError on several pulleys.
    profile : Profile
        The fields along the whole rod (:class:`capstan_ocp.solution.Profile`): s, x, y, theta,
        kappa, the tension ``n1 = n.d1``, the shear n2, m, p2, strain, sigma; built on first access.
    error : dict or None
        Estimate of the discretisation error (:func:`capstan_ocp.solution.error_between`): the
        difference to the solve on the nested coarser mesh, relative for ``"ratio"`` (fl/f0) and
        each arclength, absolute (radians) for each wrap; on one pulley ``"s_a"`` or ``"s_b"``,
        ``"s_c"``, ``"wrap"``, on several ``"s_a<i>"`` or ``"s_b<i>"``, ``"s_c<i>"``, ``"wrap<i>"``
        per touched pulley i; ``"f0"`` too on a transition solution. With ``tol=``, the
        difference between the last two meshes of the ladder. None if not requested
        (``error=False``).
    to_json, from_json
        The whole solution as JSON and back (:meth:`to_dict`): a loaded one plots, prints its
        summary, gives its sensitivities and serves as a warm start.
    alternatives : tuple of Solution
        Other admissible equilibria found at the same load (:func:`capstan_ocp.solve_route`).
    coarse : Solution or None
        The cold solve's first rung, on the coarsened mesh, when the solution is its second
        (the nested pair of ``error``); None after a continuation or a warm start.
    cut : float
        Material length of the straight far parts of the end arms left out of the NLP and
        prolonged afterwards (:func:`capstan_ocp.route_paths.cut_of`); 0 unless both end arms are
        thousands of elastica lengths long. Every arclength reported is the whole rod's.
    """

    route: Route
    f0: float
    fl: float
    xi: float
    ell: float
    extensible: bool
    contacts: tuple
    margins: dict
    stats: dict
    nlp_regime: Regime = field(repr=False)
    mesh: Mesh = field(repr=False)
    w: np.ndarray = field(repr=False)
    params: np.ndarray = field(repr=False)
    sigma: list = field(repr=False)
    widths: list = field(repr=False)
    values: dict = field(repr=False)
    error: dict | None = None
    alternatives: tuple = field(default=(), repr=False)
    cut: float = 0.0
    coarse: "Solution | None" = field(default=None, repr=False)
    _stability: object = field(default=None, repr=False)
    _profile: Profile | None = field(default=None, repr=False)
    _path: object = field(default=None, repr=False)  # (path_of's, built once: the solution does not change)

    def __post_init__(self):
        if len(self.contacts) == 1:  # (release 0.11's cylinder names still read, with a DeprecationWarning)
            self.margins = Margins(self.margins)

    @property
    def ratio(self) -> float:
        return self.fl / self.f0

    @property
    def regime(self) -> str:
        """The contacts in one word: ``kinds[0]`` on one pulley, else the kinds joined by ``+``."""
        return "+".join(self.kinds)

    @property
    def regime_name(self) -> str:
        """The name of the NLP's regime (``"route_arc"``, ``"route_point_arc0_t0"``, ...)."""
        return self.nlp_regime.name

    def _one(self, name: str) -> RouteContact:
        if len(self.contacts) != 1:
            raise AttributeError(f"{name} is contacts[0].{name} on a one-pulley route; this route has "
                                 f"{len(self.contacts)} pulleys: read contacts[i].{name}")
        return self.contacts[0]

    @staticmethod
    def _none(v: float) -> float | None:
        return None if math.isnan(v) else v

    @property
    def s_a(self) -> float | None:
        """On one pulley: the point contact's arclength, None unless a point (``contacts[0].s_a``)."""
        return self._none(self._one("s_a").s_a)

    @property
    def s_b(self) -> float | None:
        """On one pulley: the arc's touch-down arclength, None unless an arc (``contacts[0].s_b``)."""
        return self._none(self._one("s_b").s_b)

    @property
    def s_c(self) -> float | None:
        """On one pulley: the arc's lift-off arclength, None unless an arc (``contacts[0].s_c``)."""
        return self._none(self._one("s_c").s_c)

    @property
    def wrap(self) -> float:
        """On one pulley: the arc's wrap angle, radians (0 unless an arc; ``contacts[0].wrap``)."""
        return self._one("wrap").wrap

    @property
    def lambdas(self) -> dict:
        """On one pulley: ``contacts[0].lambdas`` by the joint's letter (``{"c": ...}``), as the cylinder's."""
        return {k.rstrip("0123456789"): v for k, v in self._one("lambdas").lambdas.items()}

    @cached_property
    def scene(self) -> Scene:
        """On one pulley: the cylinder's scene of the same rod, pulley and load lines
        (:class:`capstan_ocp.Scene`), whatever the pulley's place and the route's orientation.

        Its angle between the load lines is the wrap of the string,

            phi = pi - sigma atan2(e0 x eL, e0 . eL),

        with ``sigma`` the pulley's side (+1 on the rod's right): on
        :meth:`capstan_ocp.routes.Route.single`, ``e0 x eL = sin 2b`` and ``e0 . eL = cos 2b``
        with ``b = (pi - phi) / 2``, which gives phi back. A ValueError where the route's rod is
        not a cylinder scene's (:class:`capstan_ocp.Scene` asks ``ell > pi R``; a route over a
        small wrap may be shorter): :attr:`cylinder_scene` is None there. Built once (a table row
        asks for it twice, 14 us a time).
        """
        q = self.route.pulleys[0] if len(self.route.pulleys) == 1 else self._one("scene")
        (ax, ay), (bx, by) = self.route.pull0, self.route.pullL
        phi = self.route.phi  # (Route.single's own, to the last digit)
        if phi is None:
            phi = math.pi - q.sigma * math.atan2(ax * by - ay * bx, ax * bx + ay * by)
        return Scene(self.f0, q.d, q.mu, self.xi, self.ell, phi, self.extensible)

    @property
    def cylinder_scene(self) -> Scene | None:
        """:attr:`scene` where the answer is a cylinder scene's (one pulley, a rod that
        :class:`capstan_ocp.Scene` accepts), else None: what the summary, the table row and the
        picture of the cylinder's layout need."""
        if len(self.route.pulleys) != 1:
            return None
        try:
            return self.scene
        except ValueError:
            return None

    @property
    def is_single(self) -> bool:
        """Whether the route is :meth:`capstan_ocp.routes.Route.single` of its scene (the cylinder at
        the origin on the rod's right, the load lines symmetric about ``-y``): the frame of the
        cylinder's picture and of :attr:`alpha`."""
        sc = self.cylinder_scene
        if sc is None:
            return False
        ref = Route.single(sc.d, sc.mu, sc.phi)
        return (self.route.pulleys[0] == ref.pulleys[0]
                and np.allclose(self.route.pull0 + self.route.pullL, ref.pull0 + ref.pullL, rtol=0, atol=1e-12))

    @property
    def alpha(self) -> dict:
        """On one pulley: the polar angles of the contact joints on the pulley, by the joint's letter
        (``"a"``, or ``"b"`` and ``"c"``), radians in the route's frame (the cylinder's on
        :meth:`capstan_ocp.routes.Route.single`)."""
        self._one("alpha")
        return {j.name.rstrip("0123456789"): float(self.values[f"{j.name}.alpha"][0])
                for j in self.nlp_regime.joints if j.pulley == 0}

    @property
    def lengths(self) -> dict:
        """On one pulley: the material lengths of the ``"loaded_arm"`` (from ``s = 0`` to the contact),
        the ``"contact"`` (0 for a point) and the ``"driving_arm"``, the straight parts left out of
        the NLP (``cut``) put back; they add up to ``ell``."""
        return self._arm_lengths("L", False)

    @property
    def deformed(self) -> dict:
        """On one pulley: the deformed lengths of the same three parts (equal to :attr:`lengths` for
        the inextensible rod; the contact's is ``R wrap``), a straight part of material length S
        under the tension f counted as ``S (1 + f)`` on the extensible rod."""
        return self._arm_lengths("Ldef", True)

    def _arm_lengths(self, key: str, deformed: bool) -> dict:
        self._one("lengths")
        S0, S1 = straight_parts(self.cut, self.f0, self.fl, self.extensible)
        if deformed and self.extensible:
            S0, S1 = S0 * (1 + self.f0), S1 * (1 + self.fl)
        arms = [ph for ph in self.nlp_regime.phases if isinstance(ph, Arm)]
        arc = [ph for ph in self.nlp_regime.phases if not isinstance(ph, Arm)]
        return {"loaded_arm": float(self.values[f"{arms[0].name}.{key}"][0]) + S0,
                "contact": float(self.values[f"{arc[0].name}.{key}"][0]) if arc else 0.0,
                "driving_arm": float(self.values[f"{arms[-1].name}.{key}"][0]) + S1}

    @property
    def profile(self) -> Profile:
        """Fields along the whole rod at the collocation nodes (:func:`capstan_ocp.solution.rod_profile`),
        the straight far parts left out of the NLP (``cut``) put back; built once on first access."""
        if self._profile is None:
            pulleys = [(q.center, q.R, q.sigma) for q in self.route.pulleys]
            p = rod_profile(self.nlp_regime, self.values, self.sigma, self.widths, self.mesh.degree, self.xi,
                            self.extensible, pulleys)
            if self.cut:
                p = p.prolonged(*straight_parts(self.cut, self.f0, self.fl, self.extensible), self.extensible, False)
            self._profile = p
        return self._profile

    @property
    def kinds(self) -> tuple:
        """The contact kind on each pulley."""
        return tuple(c.kind for c in self.contacts)

    @property
    def string(self) -> StringRoute:
        """The route's string limit: tangent spans and the classic law ``exp(sum mu_i phi_i)``."""
        return string_route(self.route)

    @property
    def untouched(self) -> tuple:
        """The pulleys the rod does not touch (kind "none"), in route order."""
        return tuple(c.pulley for c in self.contacts if c.kind == "none")

    @property
    def classic(self) -> float:
        """The classic capstan law of the contacts the solution has, ``exp(sum_i mu_i phi_i)``.

        The sum runs over the pulleys the rod touches (``kind != "none"``), with ``phi_i`` the
        wrap of pulley i in the string route over those pulleys alone, the untouched ones
        passed by straight parts (:func:`capstan_ocp.routes.string_wraps`). When every pulley
        is touched this is the route's string law ``string.ratio``; a pulley the rod misses
        adds nothing, and changes the wraps of its neighbours. NaN when that string route does
        not exist (two successive touched pulleys with no tangent span on their sides).
        """
        try:
            wraps = string_wraps(self.route, [c.pulley for c in self.contacts if c.kind != "none"])
        except ValueError:
            return math.nan
        return math.exp(sum(self.route.pulleys[i].mu * w for i, w in wraps.items()))

    @property
    def admissible(self) -> bool:
        return all(v >= -ADMISSIBILITY_TOL for v in self.margins.values())

    @property
    def failing(self) -> list:
        """Names of the violated sign conditions."""
        return [k for k, v in self.margins.items() if v < -ADMISSIBILITY_TOL]

    def violations(self) -> list:
        """:attr:`failing`, under the name the cylinder's results of 0.11 used."""
        return self.failing

    def sensitivities(self) -> dict:
        """Derivatives of the results with respect to the route, by the implicit function theorem.

        The converged collocation system ``G(w, p) = 0`` is square, so ``dw/dp = -G_w^-1 G_p``
        and each result ``S`` moves as ``dS/dp = S_p - S_w G_w^-1 G_p``, one solve with the
        factorised Jacobian (:meth:`capstan_ocp.assembler.Problem.sensitivity`). The mesh widths
        are held fixed, as in a warm-started step. The regime (the contact on each pulley) is
        held too: a derivative is that of the branch, one-sided at a contact's transition load.

        Returns
        -------
        dict of dict
            ``out[q][p] = dq/dp``. The results ``q``: ``"ratio"`` (fl/f0), ``"fl"``, and per
            touched pulley i ``"s_a<i>"`` (a point) or ``"s_b<i>"``, ``"s_c<i>"`` and ``"wrap<i>"``
            (an arc); ``"f0"`` too on a transition solution (the transition load itself).
            The parameters ``p``: ``"f0"`` (not on a transition solution), ``"xi"``, ``"ell"``;
            ``"pull0"`` and ``"pullL"``, the angles of the pull directions (radians,
            counter-clockwise: ``de/da = (-e_y, e_x)``); and per pulley i ``"d<i>"``
            (``R = (1 + d)/2``), ``"mu<i>"``, ``"cx<i>"``, ``"cy<i>"``. On a one-pulley route the
            cylinder's names as well (the same numbers): the results ``"s_a"`` or ``"s_b"``, ``"s_c"``, ``"wrap"``, and the parameters
            ``"d"``, ``"mu"`` and ``"phi"`` (the load lines turned symmetrically, ``d/dphi =
            side (d/dpull0 - d/dpullL) / 2``; on :meth:`capstan_ocp.routes.Route.single`,
            ``b0 = bL = (pi - phi) / 2``).

        Examples
        --------
        >>> import capstan_ocp as co
        >>> sol = co.solve_route(0.02, co.Route.single(5.0, 0.35), ell=40.0)
        >>> round(sol.sensitivities()["ratio"]["mu0"], 4)
        4.9374
        """
        from .assembler import route_problem
        from .builder import scene_param_names

        free = any(j.transition for j in self.nlp_regime.joints)
        prob = route_problem(self.nlp_regime, self.mesh, free, self.extensible)
        D = prob.sensitivity(self.w, self.params)
        col = {k: D[:, j] for j, k in enumerate(scene_param_names(self.nlp_regime))}
        e0, eL = self.route.pull0, self.route.pullL
        per = {"f0": col["f0"], "xi": col["xi"], "ell": col["ell"],
               "pull0": -e0[1] * col["e0x"] + e0[0] * col["e0y"],
               "pullL": -eL[1] * col["eLx"] + eL[0] * col["eLy"]}
        for i in range(len(self.route.pulleys)):
            per.update({f"d{i}": 0.5 * col[f"R{i}"], f"mu{i}": col[f"mu{i}"], f"cx{i}": col[f"cx{i}"],
                        f"cy{i}": col[f"cy{i}"]})
        for i, q in enumerate(self.route.pulleys):
            if q.mu == 0:  # a frictionless pulley's NLP has no friction terms to differentiate (mu >= 0: its end)
                per[f"mu{i}"] = np.full_like(per[f"mu{i}"], np.nan)
        if free:
            per.pop("f0")
        row = {k: j for j, k in enumerate(prob.summary_names)}
        rows = {"fl": row["fl"]} if not free else {"f0": row["f0"], "fl": row["fl"]}
        for c in self.contacts:
            i = c.pulley
            if c.kind == "point":
                rows[f"s_a{i}"] = row[f"s_start{i}"]
            elif c.kind == "arc":
                rows.update({f"s_b{i}": row[f"s_start{i}"], f"s_c{i}": row[f"s_end{i}"], f"wrap{i}": row[f"wrap{i}"]})
        out = {"ratio": {p: float((d[row["fl"]] - self.ratio * d[row["f0"]]) / self.f0) for p, d in per.items()}}
        for q, r in rows.items():
            # An arclength is the NLP's plus the straight part left out before it (self.cut).
            shift = q.startswith("s_")
            out[q] = {p: float(d[r] + shift * straight_part_rate(self.cut, self.f0, self.fl, self.extensible,
                                                                  d[row["f0"]], d[row["fl"]])) for p, d in per.items()}
        if len(self.contacts) == 1:
            # The cylinder's names too (Solution.sensitivities): d, mu, and phi, both load lines
            # turned symmetrically to open the wrap by dphi (e0 by +side dphi/2, eL by -side dphi/2).
            side = self.route.pulleys[0].sigma
            for q in list(out):
                row_q = out[q]
                row_q.update(d=row_q["d0"], mu=row_q["mu0"], phi=0.5 * side * (row_q["pull0"] - row_q["pullL"]))
                if q[-1] == "0" and q[:-1] in ("s_a", "s_b", "s_c", "wrap"):
                    out[q[:-1]] = row_q
        return out

    def centre_line(self) -> dict:
        """The centre line along the rod: ``s, x, y, th, kappa, nx, ny`` at every node, in order."""
        p = path_of(self)
        return {k: getattr(p, k) for k in ("s", "x", "y", "th", "kappa", "nx", "ny")}

    def as_dict(self) -> dict:
        """Plain numbers: the loads, each contact, the classic law (of the contacts the solution has),
        the untouched pulleys and the solve's statistics."""
        return {"f0": self.f0, "fl": self.fl, "ratio": self.ratio, "classic": self.classic,
                "untouched": list(self.untouched), "xi": self.xi,
                "ell": self.ell, "extensible": self.extensible, "regime": self.regime,
                "error": None if self.error is None else dict(self.error), "cut": self.cut,
                "contacts": [{"pulley": c.pulley, "kind": c.kind, "s_a": c.s_a, "s_b": c.s_b, "s_c": c.s_c,
                              "wrap": c.wrap, "tension_in": c.tension_in, "tension_out": c.tension_out,
                              "lambdas": dict(c.lambdas)} for c in self.contacts],
                "alternatives": [{"kinds": list(o.kinds), "ratio": o.ratio} for o in self.alternatives],
                "stats": {k: v for k, v in self.stats.items() if isinstance(v, (int, float, str))},
                **(self._one_pulley_dict() if self.cylinder_scene is not None else {})}

    def _one_pulley_dict(self) -> dict:
        """The flat scalars of a one-pulley scene, under the cylinder's names: the scene, the
        contact's geometry, forces and lengths, and every margin and error (a table row)."""
        sc = self.scene
        return {**{k: getattr(sc, k) for k in SCENE_FIELDS}, "f0": self.f0, "s_a": self.s_a, "s_b": self.s_b,
                "s_c": self.s_c, "wrap": self.wrap,
                **{f"lambda_{k}": v for k, v in self.lambdas.items()},
                **{f"length_{k}": v for k, v in self.lengths.items()},
                **{f"deformed_{k}": v for k, v in self.deformed.items()},
                **{f"margin_{k}": v for k, v in self.margins.items()},
                **({f"error_{k}": v for k, v in self.error.items()} if self.error else {})}

    def summary(self) -> str:
        """A few lines for a terminal (:func:`capstan_ocp.solution_text.summary_of`): on a cylinder
        scene (:attr:`cylinder_scene`) the scene, the regime, fl/f0 and the contact's geometry,
        forces and margins, one per line (the cylinder's layout); on any other route, the loads and
        then one line per pulley."""
        return summary_of(self)

    def __repr__(self) -> str:
        text = self.summary().removeprefix("capstan_ocp route: ").removeprefix("capstan_ocp: ")
        return clipped(("Solution " + text).splitlines(), more=" (.summary())")

    def _repr_html_(self) -> str:
        return html_of(self)

    def to_dict(self) -> dict:
        """Everything the solution holds, as plain lists and numbers (JSON-ready).

        :meth:`from_dict` rebuilds the same Solution: its contacts, margins, profile, plot,
        summary and sensitivities, and it serves as a warm start (``solve_route(..., guess=)``).
        Left out: ``coarse`` (the cold solve's first rung) and a stability test not yet run.
        NaN values stay NaN here; :meth:`to_json` writes them as ``null`` (strict JSON), and
        :meth:`from_dict` reads a ``null`` arclength, array entry or margin back as NaN.
        """
        from dataclasses import asdict

        reg = self.nlp_regime
        transition = next((j.pulley for j in reg.joints if j.transition), None)
        return {"format": ROUTE_FORMAT,
                "route": {"pulleys": [asdict(q) for q in self.route.pulleys], "pull0": list(self.route.pull0),
                          "pullL": list(self.route.pullL), "phi": self.route.phi},
                "f0": self.f0, "fl": self.fl, "xi": self.xi, "ell": self.ell, "extensible": self.extensible,
                "kinds": list(reg.kinds), "transition": transition, "regime_name": reg.name,
                "contacts": [asdict(c) for c in self.contacts], "margins": dict(self.margins),
                "stats": serial_stats(self.stats), "mesh": asdict(self.mesh),
                "w": np.asarray(self.w).tolist(), "params": np.asarray(self.params).tolist(),
                "sigma": [np.asarray(a).tolist() for a in self.sigma],
                "widths": [np.asarray(a).tolist() for a in self.widths],
                "values": {k: np.asarray(v).tolist() for k, v in self.values.items()},
                "error": None if self.error is None else dict(self.error), "cut": self.cut,
                "alternatives": [a.to_dict() for a in self.alternatives]}

    @classmethod
    def from_dict(cls, data: dict) -> "Solution":
        """The Solution that :meth:`to_dict` wrote (an answer solved on the half rod, ``data["rod"]``,
        as its own type, :class:`capstan_ocp.half_rod.HalfRodSolution`)."""
        rod = data.get("rod", "whole")
        if rod != "whole" and cls is Solution:
            for sub in cls.__subclasses__():
                if getattr(sub, "ROD", None) == rod:
                    return sub.from_dict(data)
            raise ValueError(f"data: a route solution of the {rod!r} rod, which no loaded type reads")
        if data.get("format") == "capstan_ocp.Solution/1":
            raise ValueError("data is a cylinder's solution of release 0.11 or earlier: read it with "
                             "capstan_ocp.as_route.read_solution, which gives it in this type")
        if data.get("format") not in READ_FORMATS:
            raise ValueError(f"data is not a capstan_ocp solution (format {data.get('format')!r}, "
                             f"expected {ROUTE_FORMAT!r})")
        r = data["route"]
        route = Route(tuple(Pulley(tuple(q["center"]), q["d"], q["mu"], q["side"]) for q in r["pulleys"]),
                      tuple(r["pull0"]), tuple(r["pullL"]), r.get("phi"))
        regime = route_regime(tuple(data["kinds"]), tuple(q.mu > 0 for q in route.pulleys), data["transition"])
        if regime.name != data["regime_name"]:
            raise ValueError(f"data: regime {data['regime_name']!r} is not the route's {regime.name!r}")

        def num(v):
            return math.nan if v is None else float(v)

        def arr(v):
            return np.asarray(v, dtype=float)  # (a null entry is NaN)

        contacts = tuple(RouteContact(c["pulley"], c["kind"], num(c["s_a"]), num(c["s_b"]), num(c["s_c"]),
                                      num(c["wrap"]), num(c["tension_in"]), num(c["tension_out"]),
                                      {k: num(v) for k, v in c["lambdas"].items()},
                                      {k: num(v) for k, v in c["margins"].items()}) for c in data["contacts"])
        return cls(route, data["f0"], data["fl"], data["xi"], data["ell"], data["extensible"], contacts,
                   {k: num(v) for k, v in data["margins"].items()}, stats_of(data["stats"]), regime,
                   Mesh(**data["mesh"]), arr(data["w"]), arr(data["params"]), [arr(a) for a in data["sigma"]],
                   [arr(a) for a in data["widths"]], {k: arr(v) for k, v in data["values"].items()},
                   error=data["error"], alternatives=tuple(cls.from_dict(a) for a in data["alternatives"]),
                   cut=data["cut"])


    def plot(self, ax=None, forces: bool = True, zoom: bool = False, p2: bool = False, **kw):
        """Draw the rod over its pulleys to scale.

        The cylinder's scene (:attr:`is_single`) is drawn as the cylinder's picture
        (:func:`capstan_ocp.plotting.plot_solution`), with a key beside the rod (``legend=False``
        leaves it out); ``p2=True`` adds p2 along the rod, the concentrated forces on a twin axis
        of their own, and returns ``(ax, ax_p2)``. Any other route is drawn by
        :func:`capstan_ocp.plot_routes.plot_route`; with ``zoom=True`` also a close-up of each
        pulley, and it returns ``(ax, close_ups)``. Save with ``ax.figure.savefig(path)``.
        """
        if self.is_single and not zoom:
            from .plotting import plot_solution
            return plot_solution(self, ax=ax, forces=forces, p2=p2, **kw)
        if p2:
            raise ValueError("p2=True draws the cylinder's picture: this route is not Route.single's scene")
        from .plot_routes import plot_route
        return plot_route(self, ax=ax, forces=forces, zoom=zoom, **kw)


def error_between(sol: "Solution", other: "Solution") -> dict:
    """The error estimate of ``sol`` from ``other``, its regime on a nested mesh (:attr:`Solution.error`).

    As the cylinder's (:func:`capstan_ocp.regime_solve.estimate_error`)::

        error["ratio"] = |(fl/f0) / (fl/f0)_other - 1|
        error[s]       = |s - s_other| / s          for each contact arclength s_a, s_b, s_c
        error[wrap]    = |wrap - wrap_other|        (radians)
        error["f0"]    = |f0 / f0_other - 1|        (a transition solution, whose f0 is an unknown)

    The keys are the cylinder's on one pulley (``"s_b"``, ``"wrap"``) and carry the pulley's index
    on several (``"s_b1"``, ``"wrap1"``), for each pulley the rod touches in both solutions.
    """
    out = {"ratio": abs(sol.ratio / other.ratio - 1)}
    if any(j.transition for j in sol.nlp_regime.joints):
        out["f0"] = abs(sol.f0 / other.f0 - 1)
    one = len(sol.contacts) == 1
    for p, q in zip(sol.contacts, other.contacts):
        tag = "" if one else str(p.pulley)
        for k in ("s_a", "s_b", "s_c"):
            x, y = getattr(p, k), getattr(q, k)
            if not (math.isnan(x) or math.isnan(y)):
                out[f"{k}{tag}"] = abs(x - y) / x
        if p.kind == "arc" and q.kind == "arc":
            out[f"wrap{tag}"] = abs(p.wrap - q.wrap)
    return out


@lru_cache(maxsize=None)
def _free_joints(regime: Regime, pulley: int) -> tuple:
    """The joints on a pulley whose contact force is free (each a ``lambda2`` of the Solution); kept
    per regime, as :func:`_scalar_names` is, since every Solution asks it of each contact."""
    return tuple(j for j in regime.joints if j.pulley == pulley and j.force == "free")


@lru_cache(maxsize=None)
def _scalar_names(regime: Regime, sign_names: tuple) -> tuple:
    """The outputs :func:`route_solution` reads, in its order: f0 and fl, the margins, each arm's
    end force (nx, ny), then pulley by pulley the contact's arclengths (a point's s_start; an arc's
    s_start, s_end and wrap) and its free joints' lambda2."""
    names = ["f0", "fl", *(f"margin.{k}" for k in sign_names)]
    names += [f"{ph.name}.{c}" for ph in regime.phases if isinstance(ph, Arm) for c in ("nx", "ny")]
    for i, kind in enumerate(regime.kinds):
        if kind == "point":
            names.append(f"summary.s_start{i}")
        elif kind != "none":
            names += [f"summary.s_start{i}", f"summary.s_end{i}", f"summary.wrap{i}"]
        if kind != "none":
            names += [f"{j.name}.lambda2" for j in _free_joints(regime, i)]
    return tuple(names)


def route_solution(route, prob: Problem, w, params, sigma, widths, values, stats, xi, ell, extensible,
                   cut: float = 0.0, self_contact: bool = True) -> Solution:
    """The Solution of a converged NLP; ``ell`` is the whole rod's, ``cut`` what the NLP left out.

    ``self_contact=False`` leaves the self-contact margin out (its centre line and the pairs of
    knots cost about 0.14 ms): for a solution read only for its scalars, as the error estimate's
    second mesh is (:func:`capstan_ocp.route_regime_solve.error_estimate`), never one returned."""
    regime = prob.regime
    # Every scalar the Solution holds, in _scalar_names' order (one gather where the values are the
    # problem's own Outputs: capstan_ocp.assembler.scalars).
    read = iter(scalars(values, _scalar_names(regime, prob.sign_names)))
    f0, fl = next(read), next(read)
    S0 = straight_parts(cut, f0, fl, extensible)[0]  # the NLP's arclengths start S0 into the rod
    margins = {k: next(read) for k in prob.sign_names}
    tension = [math.hypot(next(read), next(read)) for ph in regime.phases if isinstance(ph, Arm)]
    contacts, k = [], 0
    nan = math.nan
    for i, kind in enumerate(regime.kinds):
        mine = {m: v for m, v in margins.items() if margin_pulley(m) == i}
        s_a = s_b = s_c = nan
        wrap, lambdas = 0.0, {}
        if kind == "none":
            # Between the arms on either side: the tension passes unchanged.
            t_in = t_out = tension[k]
        else:
            t_in, t_out = tension[k], tension[k + 1]
            k += 1
            if kind == "point":
                s_a = S0 + next(read)
            else:
                s_b, s_c, wrap = S0 + next(read), S0 + next(read), next(read)
            lambdas = {j.name: next(read) for j in _free_joints(regime, i)}
        contacts.append(RouteContact(i, kind, s_a, s_b, s_c, wrap, t_in, t_out, lambdas, mine))
    stats = {**stats, "mesh": prob.mesh, "unknowns": prob.n_eq, "build_time": prob.build_time}
    sol = Solution(route, f0, fl, xi, ell, extensible, tuple(contacts), margins, stats, regime,
                        prob.mesh, w, params, sigma, widths, values, cut=cut)
    if self_contact:
        line = sol.centre_line()
        sol.margins["self_contact"] = self_contact_margin(line["s"], line["x"], line["y"])
    return sol


def __getattr__(name: str):
    # RouteSolution: the name of Solution before release 0.12, when a route's answer and a
    # cylinder's were two types; it still works, with a DeprecationWarning.
    if name == "RouteSolution":
        warnings.warn("capstan_ocp.solution.RouteSolution is capstan_ocp.Solution since release 0.12 (one result "
                      "type for every scene)", DeprecationWarning, stacklevel=2)
        return Solution
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
