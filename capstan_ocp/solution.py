"""Solutions with names: the profile along the rod, the contact geometry, the margins.

Sign conventions (FORMULATION.md): ``n1 = n.d1`` is the tension, ``n2 = n.d2``
the shear, ``m = xi kappa`` the bending moment, ``p2 >= 0`` the distributed
normal contact force on the arc (per unit material length). A concentrated
force ``lambda2`` at a joint is reported in :attr:`Solution.lambdas`, not in ``p2``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .collocation import cumulative
from .regimes import Arm, Regime
from .scene import Scene

__all__ = ["Profile", "Solution", "ADMISSIBILITY_TOL", "profile_of", "margins_of", "crossing_margin"]

#: A margin above ``-ADMISSIBILITY_TOL`` counts as satisfied (margins are O(1)-scaled).
ADMISSIBILITY_TOL = 1e-8


@dataclass(frozen=True)
class Profile:
    """Fields along the whole rod at the collocation nodes.

    At a joint the arclength appears twice, with the values just before and
    just after it, so that jumps are kept.

    Attributes
    ----------
    s : ndarray, shape (M,)
        Material (reference) arclength.
    x, y, theta, kappa, n1, n2, m, p2 : ndarray, shape (M,)
        Centre line, tangent angle, curvature of the deformed centre line,
        tension, shear, moment ``xi kappa``, contact force per unit material length.
    strain : ndarray, shape (M,)
        Axial strain: ``n1`` for an extensible rod, 0 for the inextensible one.
    sigma : ndarray, shape (M,)
        Deformed arclength (``= s`` for the inextensible rod).
    phase : ndarray of int, shape (M,)
        Index of the phase each node belongs to, in the order of the full rod
        (for a static scene, the mirrored half follows the computed one).
    knot : ndarray of bool, shape (M,)
        True at the mesh-interval ends. Radau IIA of degree K is accurate to
        order 2K - 1 there and to order K + 1 at the interior collocation
        points: compare values at the knots.
    """

    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    kappa: np.ndarray
    n1: np.ndarray
    n2: np.ndarray
    m: np.ndarray
    p2: np.ndarray
    strain: np.ndarray
    sigma: np.ndarray
    phase: np.ndarray
    knot: np.ndarray

    FIELDS = ("s", "x", "y", "theta", "kappa", "n1", "n2", "m", "p2", "strain", "sigma")

    def mirrored(self, ell: float) -> "Profile":
        """The full rod from a half rod ending on the symmetry plane x = 0."""
        odd = {"x", "theta", "n2"}  # change sign under the mirror s -> ell - s, x -> -x
        ends = {"s": ell, "sigma": 2 * self.sigma[-1]}
        parts = {}
        for k in self.FIELDS:
            v = getattr(self, k)
            back = ends[k] - v[::-1] if k in ends else (-v[::-1] if k in odd else v[::-1])
            parts[k] = np.concatenate([v, back])
        nph = int(self.phase.max()) + 1
        parts["phase"] = np.concatenate([self.phase, 2 * nph - 1 - self.phase[::-1]])
        parts["knot"] = np.concatenate([self.knot, self.knot[::-1]])
        return Profile(**parts)


@dataclass
class Solution:
    """An equilibrium of the rod on the cylinder (admissible when returned by :func:`capstan_ocp.solve`).

    Attributes
    ----------
    regime : {"point", "arc"}
        Contact kind: a single contact point, or an extended arc.
    regime_name : str
        The solved regime (``"static_point"``, ``"sliding_arc"``, ...).
    scene : Scene
    f0, fl : float
        Loading and driving forces (``fl == f0`` when ``mu == 0``).
    ratio : float
        ``fl / f0``.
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
        each scaled to O(1): see :func:`margins_of`.
    stats : dict
        ``status`` (IPOPT's return status, or Newton's), ``method``
        (``"ipopt"`` or ``"newton"``), ``iterations``, ``residual`` (largest
        scaled equation residual), ``mesh`` and ``unknowns`` (mesh size),
        ``build_time`` (seconds to build this mesh's NLP, paid once per mesh),
        ``solve_time`` (the solver call), ``wall_time`` (the whole solve), and
        with an error estimate ``error_time`` and ``error_method``.
    error : dict or None
        Error estimate (:func:`capstan_ocp.solver.estimate_error`): the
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
    _profile: Profile | None = field(default=None, repr=False)

    @property
    def ratio(self) -> float:
        return self.fl / self.f0

    @property
    def profile(self) -> Profile:
        """Fields along the whole rod (a static half rod is mirrored), built once on first access."""
        if self._profile is None:
            from .regimes import REGIMES

            regime = REGIMES[self.regime_name]
            half = profile_of(regime, self.scene, self.values, self.sigma, self.widths,
                              self.stats["mesh"].degree)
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
        ``dw/dp = -G_w^-1 G_p`` (FORMULATION.md, "Sensitivities and fits"); one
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
            has no ``"f0"`` column (f0* does not depend on the load).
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
        row = {k: i for i, k in enumerate(SUMMARY)}
        quantities = ["f0"] if form.free_f0 else []
        quantities += ["ratio", "fl"] + (["s_a"] if self.regime == "point" else ["s_b", "s_c", "wrap"])
        out = {}
        for q in quantities:
            out[q] = {}
            for p, d in per.items():
                if q == "ratio":  # d(fl/f0) = (dfl - ratio df0) / f0
                    out[q][p] = float((d[row["fl"]] - self.ratio * d[row["f0"]]) / self.f0)
                else:
                    out[q][p] = float(d[row[q]])
        return out

    def summary(self) -> str:
        """A few lines for a terminal."""
        sc = self.scene
        ext = ", extensible" if sc.extensible else ""
        lines = [
            f"capstan_ocp: f0={sc.f0:.6g} d={sc.d:.6g} mu={sc.mu:.6g} xi={sc.xi:.6g} ell={sc.ell:.6g} "
            f"phi={sc.phi:.6g} ({math.degrees(sc.phi):.6g} deg){ext}",
            f"  regime   {self.regime} ({self.regime_name})",
            f"  fl       {self.fl:.10g}",
            f"  fl/f0    {self.ratio:.10g}   (classic capstan exp(mu phi) = {sc.classic:.6g})",
        ]
        if self.regime == "point":
            lines.append(f"  s_a      {self.s_a:.8g}   lambda_a2 = {self.lambdas['a']:.6g}")
        else:
            lines.append(f"  s_b, s_c {self.s_b:.8g}, {self.s_c:.8g}")
            lines.append(f"  wrap     {self.wrap:.8g} rad ({np.degrees(self.wrap):.6g} deg)")
            lines.append("  lambdas  " + ", ".join(f"{k}={v:.6g}" for k, v in self.lambdas.items()))
        if sc.extensible:
            lines.append("  deformed " + ", ".join(f"{k}={v:.8g}" for k, v in self.deformed.items()))
        lines.append("  margins  " + ", ".join(f"{k}={v:.3g}" for k, v in self.margins.items()))
        if self.error:
            lines.append("  error    " + ", ".join(f"{k}={v:.2g}" for k, v in self.error.items()))
        return "\n".join(lines)

    def as_dict(self) -> dict:
        """Scalars of the solution for JSON or a table row."""
        sc = self.scene
        return {
            "f0": self.f0, "d": sc.d, "mu": sc.mu, "xi": sc.xi, "ell": sc.ell, "phi": sc.phi,
            "extensible": sc.extensible, "regime": self.regime, "fl": self.fl, "ratio": self.ratio,
            "classic": sc.classic, "s_a": self.s_a, "s_b": self.s_b, "s_c": self.s_c, "wrap": self.wrap,
            **{f"lambda_{k}": v for k, v in self.lambdas.items()},
            **{f"length_{k}": v for k, v in self.lengths.items()},
            **{f"deformed_{k}": v for k, v in self.deformed.items()},
            **{f"margin_{k}": v for k, v in self.margins.items()},
            **({f"error_{k}": v for k, v in self.error.items()} if self.error else {}),
        }


def _arc_material_s(values: dict, name: str, widths: np.ndarray, degree: int, extensible: bool, sg: np.ndarray):
    """Material arclength from the start of an arc at each node: ``int dsigma / (1 + n1)`` if extensible."""
    L, Ldef = values[f"{name}.L"][0], values[f"{name}.Ldef"][0]
    if not extensible:
        return L * sg
    return Ldef * cumulative(1.0 / (1.0 + values[f"{name}.n1"][1:]), widths, degree)


def profile_of(regime: Regime, scene: Scene, values: dict, sigma: list, widths: list, degree: int) -> Profile:
    """Assemble the profile of the computed phases (a half rod stays half)."""
    R, xi = scene.R, scene.xi
    cols = {k: [] for k in Profile.FIELDS}
    phase_ix, knots = [], []
    sig0 = 0.0
    for ip, (ph, sg) in enumerate(zip(regime.phases, sigma)):
        L, s0 = values[f"{ph.name}.L"][0], values[f"{ph.name}.s0"][0]
        if isinstance(ph, Arm):
            s = s0 + L * sg
            th, kappa = values[f"{ph.name}.th"], values[f"{ph.name}.kappa"]
            nx, ny = values[f"{ph.name}.nx"][0], values[f"{ph.name}.ny"][0]
            c, sn = np.cos(th), np.sin(th)
            n1 = nx * c + ny * sn
            part = dict(x=values[f"{ph.name}.x"], y=values[f"{ph.name}.y"], theta=th, kappa=kappa,
                        n1=n1, n2=-nx * sn + ny * c, m=xi * kappa, p2=np.zeros_like(s))
            if scene.extensible:
                dsig = L * cumulative(1.0 + n1[1:], widths[ip], degree)
            else:
                dsig = L * sg
        else:
            s = s0 + _arc_material_s(values, ph.name, widths[ip], degree, scene.extensible, sg)
            alpha = values[f"{ph.name}.alpha0"][0] - sg * values[f"{ph.name}.wrap"][0]
            n1 = values[f"{ph.name}.n1"]
            part = dict(x=R * np.cos(alpha), y=R * np.sin(alpha), theta=alpha - np.pi / 2,
                        kappa=np.full_like(s, -1 / R), n1=n1,
                        n2=values[f"{ph.name}.n2"], m=np.full_like(s, -xi / R), p2=values[f"{ph.name}.p2"])
            dsig = values[f"{ph.name}.Ldef"][0] * sg
        part["s"] = s
        part["strain"] = n1 if scene.extensible else np.zeros_like(s)
        part["sigma"] = sig0 + dsig
        sig0 = part["sigma"][-1]
        for k in Profile.FIELDS:
            cols[k].append(np.asarray(part[k], dtype=float))
        phase_ix.append(np.full(s.size, ip))
        knots.append(np.arange(s.size) % degree == 0)
    return Profile(**{k: np.concatenate(v) for k, v in cols.items()}, phase=np.concatenate(phase_ix),
                   knot=np.concatenate(knots))


def _x_at_height(y: np.ndarray, x: np.ndarray, height: float) -> float:
    """x where a curve, walked from its first node (at or below ``height``), first reaches ``height``."""
    above = np.flatnonzero(y >= height)
    if above.size == 0:
        return float(x[-1])
    i = above[0]
    if i == 0:
        return float(x[0])
    t = (height - y[i - 1]) / (y[i] - y[i - 1])
    return float(x[i - 1] + t * (x[i] - x[i - 1]))


def crossing_margin(regime: Regime, values: dict, R: float, tilts: tuple) -> float:
    """Gap between the faces of the two free arms at the height of the higher free end, over R.

    For phi > pi the two load lines meet below the cylinder. In the frame
    where the bisector of the load lines is vertical, both free arms descend
    from the cylinder toward their ends, the loaded arm on the left and the
    driving arm on the right, closest at the bottom. At the height of the
    higher free end their centre lines are ``x_driving - x_loaded`` apart
    across, ``(x_driving - x_loaded) cos b`` apart normal to arms inclined by
    ``b = (b0 + bL)/2``; the rod's faces are half a thickness (1/2) off its
    centre line, so the faces touch when that distance reaches 1:

        crossing = ((x_driving - x_loaded) cos b - 1) / R.

    A planar rod cannot pass through itself and self-contact is not
    modelled: a negative margin means no admissible equilibrium. A half
    rod's driving arm is the mirror image of its loaded arm (``x -> -x``).
    """
    b0, bL = tilts
    g = 0.5 * (bL - b0)  # the loading is the symmetric one turned by g
    c, s = math.cos(g), math.sin(g)

    def frame(name):
        x, y = values[f"{name}.x"], values[f"{name}.y"]
        return x * c + y * s, -x * s + y * c

    x0, y0 = frame(regime.phases[0].name)
    if regime.half:
        x1, y1 = -x0[::-1], y0[::-1]
    else:
        x1, y1 = frame(regime.phases[-1].name)
    height = max(y0[0], y1[-1])
    across = _x_at_height(y1[::-1], x1[::-1], height) - _x_at_height(y0, x0, height)
    return (across * math.cos(0.5 * (b0 + bL)) - 1.0) / R


def margins_of(prob, values: dict, scene: Scene, tilts: tuple) -> dict:
    """Signed margins of the complementarity and admissibility conditions.

    Each margin is >= 0 when its condition holds (the expressions are the
    sign conditions registered by the phase and joint builders, reduced by
    their minimum):

    ``length_<arm>``
        each free arm's length over ell, ``>= 0`` (the lengths are free
        unknowns, and far from any equilibrium a branch can continue to a
        negative one);
    ``clearance``
        ``min (|r| - R) / R`` over the free-arm nodes off the cylinder: no penetration;
    ``lambda_<j>``
        concentrated normal force at joint j over f0, ``lambda2 / f0 >= 0``;
    ``curvature_a``
        ``R kappa(a-) + 1 >= 0``: the arm is not more curved than the cylinder
        where it leaves the contact point (deformed curvature);
    ``curvature_c``
        ``-R kappa(c+) >= 0``: past lift-off the rod does not curve back;
    ``wrap``
        contact angle ``>= 0``;
    ``p2``
        ``min p2 / f0`` on the arc;
    ``crossing``
        for ``phi > pi`` only: the faces of the two free arms do not touch
        (:func:`crossing_margin`).
    """
    out = {k: float(values[f"margin.{k}"][0]) for k in sorted(prob.sign_names, key=_margin_order)}
    if tilts[0] + tilts[1] < 0:  # phi = pi - b0 - bL > pi
        out["crossing"] = crossing_margin(prob.regime, values, scene.R, tilts)
    return out


def _margin_order(name: str) -> int:
    """Margins read in a fixed order: lengths, forces, the contact point, the arc, clearance."""
    for i, prefix in enumerate(("length_", "lambda_", "curvature_a", "wrap", "p2", "curvature_", "clearance")):
        if name.startswith(prefix):
            return i
    return 99
