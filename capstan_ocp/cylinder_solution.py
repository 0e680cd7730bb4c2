"""The cylinder's static half rod's own result, :class:`CylinderSolution`: what the half rod's NLP
(:mod:`capstan_ocp.regime_solve`) returns, inside the one result type's half-rod answer
(:class:`capstan_ocp.half_rod.HalfRodSolution`, its ``half``), and what release 0.11 and earlier
wrote to JSON as ``capstan_ocp.Solution/1`` (read back by :func:`capstan_ocp.as_route.read_solution`).
The one result type of every scene is :class:`capstan_ocp.Solution` (:mod:`capstan_ocp.solution`).

Its parts live beside it: the fields along the rod in :mod:`capstan_ocp.profile`, its JSON file in
:mod:`capstan_ocp.result_json`, its stability in :mod:`capstan_ocp.stability`, the margins
themselves, and the self-contact test, in :mod:`capstan_ocp.margins`. (:class:`Profile`,
:func:`rod_profile`, :class:`Saved`, :class:`Tested`, :func:`serial_stats` and :func:`stats_of`
are importable from here as well, where they were.)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .display import clipped, html_table, number
from .margins import ADMISSIBILITY_TOL, pulley_margin
from .profile import Profile, profile_of, rod_profile
from .regimes import Regime
from .result_json import Saved, serial_stats, stats_of
from .scene import SCENE_FIELDS, Scene
from .solution import RouteContact
from .solution_text import summary_of
from .stability import Tested
from .tails import straight_part_rate, straight_parts

__all__ = ["Profile", "CylinderSolution", "profile_of", "rod_profile", "serial_stats", "stats_of", "Saved",
           "Tested"]

#: The tag of a serialized Solution (:meth:`Solution.to_dict`); its number changes with the layout.
SERIAL_FORMAT = "capstan_ocp.Solution/1"


@dataclass
class CylinderSolution(Tested, Saved):
    """An equilibrium of the rod on the cylinder, solved on the cylinder's own NLP (the static half rod).

    Attributes
    ----------
    regime : {"point", "arc"}
        Contact kind: a single contact point, or an extended arc.
    regime_name : str
        The solved regime (``"static_point"``, ``"sliding_arc"``, ...); its phases and joints are
        ``nlp_regime``.
    kinds, contacts : tuple
        The one-pulley route's view of the same answer (:class:`capstan_ocp.Solution`):
        ``kinds == (regime,)``, and ``contacts[0]`` a :class:`RouteContact` whose ``s_a``,
        ``s_b``, ``s_c``, ``wrap`` and ``lambdas`` are this solution's (docs/routes.md, "The
        result"). With ``route``, ``xi``, ``ell``, ``extensible``, ``untouched`` and ``failing``,
        code written for a route's answer runs on a cylinder's.
    scene : Scene
    f0, fl : float
        Loading and driving forces (``fl == f0`` when ``mu == 0``).
    ratio : float
        ``fl / f0``.
    classic : float
        The classic capstan ratio ``exp(mu phi)`` on the same cylinder and load lines.
    s_a : float or None
        Material arclength of the contact point (point regime).
    s_b, s_c : float or None
        Touch-down and lift-off material arclengths (arc regime).
    wrap : float
        Wrapping angle between touch-down and lift-off, radians (0 for a point).
    alpha : dict
        Angles of the contact joints on the cylinder, by joint name.
    lambdas : dict
        Concentrated normal forces ``lambda2`` by joint name (``"a"``, ``"b"``, ``"c"``).
    lengths, deformed : dict
        Material and deformed lengths of the ``"loaded_arm"``, the
        ``"contact"`` and the ``"driving_arm"`` (equal for the inextensible rod;
        the deformed contact length is ``R wrap``).
    profile : Profile
        Built on first access.
    margins : dict
        Signed margins of the admissibility conditions (>= 0 when satisfied),
        each scaled to O(1): see :func:`capstan_ocp.margins.margins_of`.
    stats : dict
        ``status`` (IPOPT's return status, or Newton's), ``method``
        (``"ipopt"`` or ``"newton"``), ``iterations``, ``residual`` (largest
        scaled equation residual), ``mesh`` and ``unknowns`` (mesh size),
        ``build_time`` (seconds to build this mesh's NLP, paid once per mesh),
        ``solve_time`` (the solver call), ``wall_time`` (the whole solve), and
        with an error estimate ``error_time`` and ``error_method``.
    alternatives : tuple of Solution
        Other admissible equilibria that :func:`capstan_ocp.solve` found at the same load
        (empty when none was found; docs/limits.md, "Two equilibria at one load").
    cut : float
        Material length of the end arms' straight far parts that the NLP left out and the
        solution puts back (0 unless an end arm is over 1200 elastica lengths long:
        :func:`capstan_ocp.tails.cut_length`). Lengths, arclengths and the profile are the whole rod's.
    error : dict or None
        Error estimate (:func:`capstan_ocp.regime_solve.estimate_error`): the
        difference to a solve on the nested coarser mesh, relative for
        ``"ratio"`` (fl/f0) and the arclengths ``"s_a"``, ``"s_b"``, ``"s_c"``,
        absolute (radians) for ``"wrap"``. A conservative bound, about
        ``2^(2K-1)`` times the error once the mesh resolves the solution; with
        ``solve(..., tol=...)``, the difference between the last two meshes of
        the ladder. None if not requested (``error=False``).
    """

    regime: str
    regime_name: str
    scene: Scene
    f0: float
    fl: float
    s_a: float | None
    s_b: float | None
    s_c: float | None
    wrap: float
    alpha: dict
    lambdas: dict
    margins: dict
    lengths: dict = field(default_factory=dict)
    deformed: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)
    error: dict | None = None
    values: dict = field(default_factory=dict, repr=False)
    sigma: list = field(default_factory=list, repr=False)
    widths: list = field(default_factory=list, repr=False)
    w: np.ndarray | None = field(default=None, repr=False)
    params: np.ndarray | None = field(default=None, repr=False)
    problem_key: tuple | None = field(default=None, repr=False)
    cut: float = 0.0
    alternatives: tuple = field(default=(), repr=False)
    _profile: Profile | None = field(default=None, repr=False)
    _stability: object = field(default=None, repr=False)

    @property
    def ratio(self) -> float:
        return self.fl / self.f0

    @property
    def kinds(self) -> tuple:
        """The contact kind on each pulley: ``(regime,)``, as on the one-pulley route."""
        return (self.regime,)

    @property
    def contacts(self) -> tuple:
        """The contact with the cylinder as the one-pulley route has it: a tuple of one
        :class:`RouteContact` (pulley 0).

        Its ``s_a``, ``s_b``, ``s_c``, ``wrap`` are this solution's (NaN where the short name is
        None); ``tension_in, tension_out`` are ``f0, fl``; ``lambdas`` and ``margins`` carry the
        route's names, the cylinder's with the pulley index 0 (``lambda_c`` -> ``lambda_c0``,
        ``wrap`` -> ``wrap_arc0``, ``p2`` -> ``p2_arc0``, ``clearance`` -> ``clearance0``).
        """
        nan = math.nan
        pick = {"point": ("s_a",), "arc": ("s_b", "s_c")}[self.regime]
        geo = {k: (getattr(self, k) if k in pick and getattr(self, k) is not None else nan)
               for k in ("s_a", "s_b", "s_c")}
        return (RouteContact(0, self.regime, geo["s_a"], geo["s_b"], geo["s_c"], self.wrap, self.f0, self.fl,
                             {f"{k}0": v for k, v in self.lambdas.items()},
                             {pulley_margin(k): v for k, v in self.margins.items() if pulley_margin(k)}),)

    @property
    def route(self):
        """The scene as the one-pulley route (:meth:`capstan_ocp.routes.Route.single`): the cylinder at
        the origin on the rod's right, the load lines at the angle phi."""
        from .routes import Route

        return Route.single(self.scene.d, self.scene.mu, self.scene.phi)

    @property
    def xi(self) -> float:
        """The scene's bending stiffness (as :attr:`capstan_ocp.Solution.xi`)."""
        return self.scene.xi

    @property
    def ell(self) -> float:
        """The whole rod's length (as :attr:`capstan_ocp.Solution.ell`)."""
        return self.scene.ell

    @property
    def extensible(self) -> bool:
        """Whether the rod stretches (as :attr:`capstan_ocp.Solution.extensible`)."""
        return self.scene.extensible

    @property
    def untouched(self) -> tuple:
        """The pulleys the rod does not touch: none (a solution of the cylinder touches it)."""
        return ()

    @property
    def failing(self) -> list:
        """:meth:`violations`, under the route's name."""
        return self.violations()

    @property
    def nlp_regime(self) -> Regime:
        """The regime (phases and joints) the NLP was built from: ``REGIMES[regime_name]``."""
        from .regimes import REGIMES

        return REGIMES[self.regime_name]

    @property
    def classic(self) -> float:
        """The classic capstan ratio ``exp(mu phi)`` of the scene: a string's fl/f0 on the same
        cylinder and load lines (1 for the static scene)."""
        return math.exp(self.scene.mu * self.scene.phi)

    @property
    def profile(self) -> Profile:
        """Fields along the whole rod (a static half rod is mirrored), built once on first access."""
        if self._profile is None:
            from .regimes import REGIMES

            regime = REGIMES[self.regime_name]
            half = profile_of(regime, self.scene, self.values, self.sigma, self.widths,
                              self.stats["mesh"].degree)
            if self.cut:
                half = half.prolonged(*straight_parts(self.cut, self.f0, self.fl, self.scene.extensible),
                                      self.scene.extensible, regime.half)
            self._profile = half.mirrored(self.scene.ell) if regime.half else half
        return self._profile

    @property
    def admissible(self) -> bool:
        """True when every margin is above ``-ADMISSIBILITY_TOL``."""
        return all(v >= -ADMISSIBILITY_TOL for v in self.margins.values())

    def violations(self) -> list[str]:
        """Names of the violated admissibility conditions."""
        return [k for k, v in self.margins.items() if v < -ADMISSIBILITY_TOL]

    def sensitivities(self) -> dict:
        """Derivatives of the results with respect to the scene, by the implicit function theorem.

        The converged collocation system ``G(w, p) = 0`` is square, so
        ``dw/dp = -G_w^-1 G_p`` (docs/model.md, "Sensitivities and fits"); one
        extra solve with the factorised Jacobian gives every derivative
        (:meth:`capstan_ocp.assembler.Problem.sensitivity`).

        Returns
        -------
        dict of dict
            ``out[q][p] = dq/dp`` for q in ``"ratio"`` (fl/f0), ``"fl"``, ``"s_a"``
            (point) or ``"s_b"``, ``"s_c"`` and ``"wrap"`` (arc), and ``"f0"`` for
            the transition solution (f0* itself), against p in ``"f0", "d",
            "mu", "xi", "ell", "phi"``. Against ``"mu"`` the static regimes
            (``mu = 0``, the end of its range) give NaN: the frictionless
            half rod has no friction to differentiate; the transition solution
            has no ``"f0"`` column (f0* does not depend on the load). The one-pulley route's
            names as well (:meth:`capstan_ocp.Solution.sensitivities`, the same numbers): the
            results ``"s_a0"`` or ``"s_b0"``, ``"s_c0"``, ``"wrap0"``, and the parameters ``"d0"``,
            ``"mu0"``, ``"pull0"``, ``"pullL"`` (the pull directions' angles, counter-clockwise:
            ``d/dpull0 = -d/db0``, ``d/dpullL = d/dbL``), ``"cx0"`` and ``"cy0"`` (0: nothing moves
            with the cylinder's centre).
        """
        from .assembler import SCENE_PARAMS, SUMMARY, problem

        name, mesh, form = self.problem_key
        prob = problem(name, mesh, form.free_f0, form.extensible, form.sign_conditions)
        D = prob.sensitivity(self.w, self.params)
        col = {k: D[:, SCENE_PARAMS.index(k)] for k in SCENE_PARAMS}
        per = {"f0": col["f0"], "d": 0.5 * col["R"], "mu": col["mu"], "xi": col["xi"], "ell": col["ell"],
               "phi": -0.5 * (col["b0"] + col["bL"])}  # R = (1 + d)/2; b0 = bL = (pi - phi)/2
        if form.free_f0:
            per.pop("f0")
        if self.scene.static:
            per["mu"] = np.full(len(SUMMARY), np.nan)
        # The one-pulley route's names too (Solution.sensitivities): pulley 0's parameters, and
        # the angles of the pull directions: e0 = (-sin b0, -cos b0) turns counter-clockwise as b0
        # decreases, eL = (sin bL, -cos bL) as bL increases. Nothing moves with the cylinder's
        # centre (the rod's ends are free): 0 against cx0 and cy0.
        b0, bL = col["b0"], col["bL"]
        if self.nlp_regime.half:
            # The half rod has one tilt, both load lines' at once (bL is not its parameter): its column
            # is d/db0 + d/dbL of the whole rod, and turning both the same way is a rotation, which
            # changes nothing (d/db0 = d/dbL), so each is half of it.
            b0 = bL = 0.5 * col["b0"]
        per.update(d0=per["d"], mu0=per["mu"], pull0=-b0, pullL=bL, cx0=0.0 * col["xi"], cy0=0.0 * col["xi"])
        row = {k: i for i, k in enumerate(SUMMARY)}
        quantities = ["f0"] if form.free_f0 else []
        quantities += ["ratio", "fl"] + (["s_a"] if self.regime == "point" else ["s_b", "s_c", "wrap"])
        out = {}
        for q in quantities:
            out[q] = {}
            for p, d in per.items():
                if q == "ratio":  # d(fl/f0) = (dfl - ratio df0) / f0
                    out[q][p] = float((d[row["fl"]] - self.ratio * d[row["f0"]]) / self.f0)
                elif q.startswith("s_"):  # the NLP's arclength, and the straight part left out before it
                    out[q][p] = float(d[row[q]] + straight_part_rate(self.cut, self.f0, self.fl, self.scene.extensible,
                                                                      d[row["f0"]], d[row["fl"]]))
                else:
                    out[q][p] = float(d[row[q]])
        for q in [q for q in out if q in ("s_a", "s_b", "s_c", "wrap")]:
            out[q + "0"] = out[q]  # (the one-pulley route's names of the same rows)
        return out

    @property
    def cylinder_scene(self) -> Scene:
        """The scene (as :attr:`capstan_ocp.Solution.cylinder_scene`: what the cylinder's summary reads)."""
        return self.scene

    def summary(self) -> str:
        """A few lines for a terminal, in the cylinder's layout (:func:`capstan_ocp.solution_text.summary_of`,
        the one result type's)."""
        return summary_of(self)

    def as_dict(self) -> dict:
        """Scalars of the solution for JSON or a table row."""
        sc = self.scene
        return {
            **{k: getattr(sc, k) for k in SCENE_FIELDS}, "f0": self.f0,  # (f0 may be an unknown: f0*)
            "regime": self.regime, "fl": self.fl, "ratio": self.ratio,
            "classic": sc.classic, "s_a": self.s_a, "s_b": self.s_b, "s_c": self.s_c, "wrap": self.wrap,
            **{f"lambda_{k}": v for k, v in self.lambdas.items()},
            **{f"length_{k}": v for k, v in self.lengths.items()},
            **{f"deformed_{k}": v for k, v in self.deformed.items()},
            **{f"margin_{k}": v for k, v in self.margins.items()},
            **({f"error_{k}": v for k, v in self.error.items()} if self.error else {}),
        }


    def __repr__(self) -> str:
        lines = self.summary().splitlines()
        return clipped(["CylinderSolution " + lines[0].removeprefix("capstan_ocp: ")] + lines[1:], more=" (.summary())")

    def _repr_html_(self) -> str:
        sc = self.scene
        rows = [("scene", f"f0={sc.f0:.6g}, d={sc.d:.6g}, mu={sc.mu:.6g}, xi={sc.xi:.6g}, ell={sc.ell:.6g}, "
                          f"phi={math.degrees(sc.phi):.6g} deg" + (", extensible" if sc.extensible else "")),
                ("regime", f"{self.regime} ({self.regime_name})"), ("fl", number(self.fl, 10)),
                ("fl/f0", f"{self.ratio:.10g} (classic exp(mu phi) = {sc.classic:.6g})")]
        if self.regime == "point":
            rows.append(("s_a", number(self.s_a, 8)))
        else:
            rows += [("s_b, s_c", f"{self.s_b:.8g}, {self.s_c:.8g}"),
                     ("wrap", f"{self.wrap:.8g} rad ({math.degrees(self.wrap):.6g} deg)")]
        rows.append(("lambdas", ", ".join(f"{k}={v:.6g}" for k, v in self.lambdas.items())))
        rows.append(("smallest margin", min(((v, k) for k, v in self.margins.items()), default=(0, "-"))[1]
                     + f" = {min(self.margins.values(), default=0):.3g}"))
        if self.error:
            rows.append(("error", ", ".join(f"{k}={v:.2g}" for k, v in self.error.items())))
        rows += [("also", f"{o.regime}, fl/f0={o.ratio:.10g}") for o in self.alternatives]
        return html_table("capstan_ocp Solution", rows)

    def plot(self, ax=None, forces: bool = True, p2: bool = False, **kw):
        """Draw the rod over the cylinder, to scale (:func:`capstan_ocp.plotting.plot_solution`).

        With a key beside the rod (``legend=False`` leaves it out); ``p2=True`` adds p2 along the
        rod, the concentrated forces on a twin axis of their own (units of EA).
        Returns the Axes (and the p2 Axes with ``p2=True``); save with ``ax.figure.savefig(path)``.
        """
        from .plotting import plot_solution

        return plot_solution(self, ax=ax, forces=forces, p2=p2, **kw)

    def to_dict(self) -> dict:
        """Everything the solution holds, as plain lists and numbers (JSON-ready).

        :meth:`from_dict` rebuilds the same Solution: its profile, margins and, with the NLP
        rebuilt from ``problem_key``, its sensitivities. NaN values stay NaN here; :meth:`to_json`
        writes them as ``null`` (strict JSON), and the arrays that :meth:`from_dict` rebuilds hold
        NaN there again.
        """
        from dataclasses import asdict

        def arrays(v):
            return [np.asarray(a).tolist() for a in v]

        name, mesh, form = self.problem_key if self.problem_key else (self.regime_name, self.stats.get("mesh"), None)
        stats = {k: (asdict(v) if k == "mesh" else v) for k, v in self.stats.items()}
        return {"format": SERIAL_FORMAT, "scene": asdict(self.scene), "regime": self.regime,
                "regime_name": self.regime_name, "f0": self.f0, "fl": self.fl, "s_a": self.s_a, "s_b": self.s_b,
                "s_c": self.s_c, "wrap": self.wrap, "alpha": dict(self.alpha), "lambdas": dict(self.lambdas),
                "margins": dict(self.margins), "lengths": dict(self.lengths), "deformed": dict(self.deformed),
                "stats": stats, "error": None if self.error is None else dict(self.error), "cut": self.cut,
                "values": {k: np.asarray(v).tolist() for k, v in self.values.items()},
                "sigma": arrays(self.sigma), "widths": arrays(self.widths),
                "w": None if self.w is None else np.asarray(self.w).tolist(),
                "params": None if self.params is None else np.asarray(self.params).tolist(),
                "problem_key": [name, None if mesh is None else asdict(mesh), None if form is None else asdict(form)],
                "alternatives": [a.to_dict() for a in self.alternatives]}

    @classmethod
    def from_dict(cls, data: dict) -> "CylinderSolution":
        """The Solution that :meth:`to_dict` wrote."""
        from .builder import Formulation
        from .mesh import Mesh

        if data.get("format") != SERIAL_FORMAT:
            raise ValueError(f"data is not a capstan_ocp solution (format {data.get('format')!r}, "
                             f"expected {SERIAL_FORMAT!r})")
        name, mesh, form = data["problem_key"]
        mesh = None if mesh is None else Mesh(**mesh)
        stats = {k: (Mesh(**v) if k == "mesh" else v) for k, v in data["stats"].items()}
        return cls(regime=data["regime"], regime_name=data["regime_name"], scene=Scene(**data["scene"]),
                   f0=data["f0"], fl=data["fl"], s_a=data["s_a"], s_b=data["s_b"], s_c=data["s_c"],
                   wrap=data["wrap"], alpha=data["alpha"], lambdas=data["lambdas"], margins=data["margins"],
                   lengths=data["lengths"], deformed=data["deformed"], stats=stats, error=data["error"],
                   values={k: np.asarray(v, dtype=float) for k, v in data["values"].items()},
                   sigma=[np.asarray(a, dtype=float) for a in data["sigma"]],
                   widths=[np.asarray(a, dtype=float) for a in data["widths"]],
                   w=None if data["w"] is None else np.asarray(data["w"], dtype=float),
                   params=None if data["params"] is None else np.asarray(data["params"], dtype=float),
                   problem_key=None if form is None else (name, mesh, Formulation(**form)), cut=data["cut"],
                   alternatives=tuple(cls.from_dict(a) for a in data["alternatives"]))
