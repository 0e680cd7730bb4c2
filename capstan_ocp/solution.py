"""Solutions with names: the profile along the rod, the contact geometry, the margins.

Sign conventions (FORMULATION.md): ``n1 = n.d1`` is the tension, ``n2 = n.d2``
the shear, ``m = xi kappa`` the bending moment, ``p2 >= 0`` the distributed
normal contact force on the arc. A concentrated force ``lambda2`` at a joint
is reported in :attr:`Solution.lambdas`, not in ``p2``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .regimes import Arc, Arm, Regime
from .scene import Scene

__all__ = ["Profile", "Solution", "ADMISSIBILITY_TOL"]

#: A margin above ``-ADMISSIBILITY_TOL`` counts as satisfied (margins are O(1)-scaled).
ADMISSIBILITY_TOL = 1e-8


@dataclass(frozen=True)
class Profile:
    """Fields along the whole rod at the collocation nodes.

    At a joint the arclength appears twice, with the values just before and
    just after it, so that jumps are kept.

    Attributes
    ----------
    s, x, y, theta, kappa, n1, n2, m, p2 : ndarray, shape (M,)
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
    phase: np.ndarray
    knot: np.ndarray

    FIELDS = ("s", "x", "y", "theta", "kappa", "n1", "n2", "m", "p2")

    def mirrored(self, ell: float) -> "Profile":
        """The full rod from a half rod ending on the symmetry plane x = 0."""
        odd = {"x", "theta", "n2"}  # change sign under the mirror s -> ell - s, x -> -x
        parts = {}
        for k in self.FIELDS:
            v = getattr(self, k)
            back = ell - v[::-1] if k == "s" else (-v[::-1] if k in odd else v[::-1])
            parts[k] = np.concatenate([v, back])
        nph = int(self.phase.max()) + 1
        parts["phase"] = np.concatenate([self.phase, 2 * nph - 1 - self.phase[::-1]])
        parts["knot"] = np.concatenate([self.knot, self.knot[::-1]])
        return Profile(**parts)


@dataclass
class Solution:
    """An admissible equilibrium of the rod on the cylinder.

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
        Arclength of the contact point (point regime).
    s_b, s_c : float or None
        Touch-down and lift-off arclengths (arc regime).
    wrap : float
        Wrapping angle between touch-down and lift-off, radians (0 for a point).
    alpha : dict
        Angles of the contact joints on the cylinder, by joint name.
    lambdas : dict
        Concentrated normal forces ``lambda2`` by joint name (``"a"``, ``"b"``, ``"c"``).
    profile : Profile
    margins : dict
        Signed margins of the admissibility conditions (>= 0 when satisfied),
        each scaled to O(1): see :func:`margins_of`.
    stats : dict
        ``status`` (IPOPT's return status, always ``Solve_Succeeded`` here),
        ``iterations``, ``residual`` (largest equation residual), ``mesh`` and
        ``unknowns`` (mesh size), ``build_time`` (seconds to build this mesh's
        NLP, paid once per mesh), ``solve_time`` (the IPOPT call),
        ``wall_time`` (the whole solve), and with an error estimate
        ``error_time`` and ``error_method``.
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
    profile: Profile
    margins: dict
    stats: dict = field(default_factory=dict)
    error: dict | None = None
    values: dict = field(default_factory=dict, repr=False)
    sigma: list = field(default_factory=list, repr=False)

    @property
    def ratio(self) -> float:
        return self.fl / self.f0

    @property
    def admissible(self) -> bool:
        """True when every margin is above ``-ADMISSIBILITY_TOL``."""
        return all(v >= -ADMISSIBILITY_TOL for v in self.margins.values())

    def violations(self) -> list[str]:
        """Names of the violated admissibility conditions."""
        return [k for k, v in self.margins.items() if v < -ADMISSIBILITY_TOL]

    def summary(self) -> str:
        """A few lines for a terminal."""
        sc = self.scene
        lines = [
            f"capstan_ocp: f0={sc.f0:.6g} d={sc.d:.6g} mu={sc.mu:.6g} xi={sc.xi:.6g} ell={sc.ell:.6g}",
            f"  regime   {self.regime} ({self.regime_name})",
            f"  fl       {self.fl:.10g}",
            f"  fl/f0    {self.ratio:.10g}   (classic capstan exp(mu pi) = {np.exp(sc.mu * np.pi):.6g})",
        ]
        if self.regime == "point":
            lines.append(f"  s_a      {self.s_a:.8g}   lambda_a2 = {self.lambdas['a']:.6g}")
        else:
            lines.append(f"  s_b, s_c {self.s_b:.8g}, {self.s_c:.8g}")
            lines.append(f"  wrap     {self.wrap:.8g} rad ({np.degrees(self.wrap):.6g} deg)")
            lines.append("  lambdas  " + ", ".join(f"{k}={v:.6g}" for k, v in self.lambdas.items()))
        lines.append("  margins  " + ", ".join(f"{k}={v:.3g}" for k, v in self.margins.items()))
        if self.error:
            lines.append("  error    " + ", ".join(f"{k}={v:.2g}" for k, v in self.error.items()))
        return "\n".join(lines)

    def as_dict(self) -> dict:
        """Scalars of the solution for JSON or a table row."""
        sc = self.scene
        return {
            "f0": self.f0, "d": sc.d, "mu": sc.mu, "xi": sc.xi, "ell": sc.ell,
            "regime": self.regime, "fl": self.fl, "ratio": self.ratio,
            "s_a": self.s_a, "s_b": self.s_b, "s_c": self.s_c, "wrap": self.wrap,
            **{f"lambda_{k}": v for k, v in self.lambdas.items()},
            **{f"margin_{k}": v for k, v in self.margins.items()},
            **({f"error_{k}": v for k, v in self.error.items()} if self.error else {}),
        }


def profile_of(regime: Regime, scene: Scene, values: dict, sigma: list[np.ndarray], degree: int) -> Profile:
    """Assemble the profile of the computed phases (a half rod stays half)."""
    R, xi = scene.R, scene.xi
    cols = {k: [] for k in Profile.FIELDS}
    phase_ix, knots = [], []
    for ip, (ph, sg) in enumerate(zip(regime.phases, sigma)):
        L, s0 = values[f"{ph.name}.L"][0], values[f"{ph.name}.s0"][0]
        s = s0 + L * sg
        if isinstance(ph, Arm):
            th, kappa = values[f"{ph.name}.th"], values[f"{ph.name}.kappa"]
            F = values[f"{ph.name}.F"][0]
            part = dict(x=values[f"{ph.name}.x"], y=values[f"{ph.name}.y"], theta=th, kappa=kappa,
                        n1=F * np.sin(th), n2=F * np.cos(th), m=xi * kappa, p2=np.zeros_like(s))
        else:
            alpha = values[f"{ph.name}.alpha0"][0] - sg * values[f"{ph.name}.wrap"][0]
            part = dict(x=R * np.cos(alpha), y=R * np.sin(alpha), theta=alpha - np.pi / 2,
                        kappa=np.full_like(s, -1 / R), n1=values[f"{ph.name}.n1"],
                        n2=values[f"{ph.name}.n2"], m=np.full_like(s, -xi / R), p2=values[f"{ph.name}.p2"])
        part["s"] = s
        for k in Profile.FIELDS:
            cols[k].append(np.asarray(part[k], dtype=float))
        phase_ix.append(np.full(s.size, ip))
        knots.append(np.arange(s.size) % degree == 0)
    return Profile(**{k: np.concatenate(v) for k, v in cols.items()}, phase=np.concatenate(phase_ix),
                   knot=np.concatenate(knots))


def margins_of(regime: Regime, scene: Scene, values: dict, prof: Profile) -> dict:
    """Signed margins of the complementarity and admissibility conditions.

    Each margin is >= 0 when its condition holds:

    ``lambda_<j>``
        concentrated normal force at joint j over f0, ``lambda2 / f0 >= 0``;
    ``curvature_a``
        ``R kappa(a-) + 1 >= 0``: the arm is not more curved than the cylinder
        where it leaves the contact point;
    ``curvature_c``
        ``-R kappa(c+) >= 0``: past lift-off the rod does not curve back;
    ``wrap``
        contact angle ``>= 0``;
    ``p2``
        ``min p2 / f0`` on the arc;
    ``clearance``
        ``min (|r| - R) / R`` over the free-arm nodes away from the contact
        ends: no penetration.
    ``length_<arm>``
        each free arm's length over ell, ``>= 0`` (the lengths are free
        unknowns, and far from any equilibrium a branch can continue to a
        negative one).
    """
    f0, R = scene.f0, scene.R
    out = {}
    for ph in regime.phases:
        if isinstance(ph, Arm):
            out[f"length_{ph.name}"] = values[f"{ph.name}.L"][0] / scene.ell
    for j in regime.joints:
        if j.force == "free":
            out[f"lambda_{j.name}"] = values[f"{j.name}.lambda2"][0] / f0
    if regime.contact == "point":
        arm0 = regime.phases[0].name
        out["curvature_a"] = R * values[f"{arm0}.kappa"][-1] + 1.0
    else:
        arc = next(p for p in regime.phases if isinstance(p, Arc))
        out["wrap"] = values[f"{arc.name}.wrap"][0]
        out["p2"] = float(np.min(values[f"{arc.name}.p2"])) / f0
        if not regime.half:
            out["curvature_c"] = -R * values[f"{regime.phases[-1].name}.kappa"][0]
    clear = []
    for ip, ph in enumerate(regime.phases):
        if isinstance(ph, Arm):
            sel = prof.phase == ip
            r = np.hypot(prof.x[sel], prof.y[sel])
            # Leave out the node on the cylinder: |r| = R there by the joint condition.
            r = r[:-1] if ph.force == "f0" else r[1:]
            clear.append(np.min(r - R) / R)
    out["clearance"] = float(min(clear))
    return out
