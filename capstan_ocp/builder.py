"""What the phase and joint builders share while one regime's NLP is assembled.

The NLP parameters are the scene, the scales of the unknowns and the mesh
widths; the scene enters only through them, so one NLP serves every scene:

===================  =======================================================
parameter            meaning
===================  =======================================================
``f0``               load at s = 0 (unused when f0 is an unknown: f0*)
``R``                contact radius ``(1 + d) / 2``
``mu, xi, ell``      friction, bending stiffness, rod length
``b0, bL``           tilts of the two load lines outward from straight down;
                     a scene has ``b0 = bL = (pi - phi) / 2``
``fs, ks, ls``       scales: forces, curvatures, positions (see below)
``h_<phase>``        interval widths of each phase in its unit coordinate
===================  =======================================================

Scales of the unknowns (each unknown is ``physical / scale``, of order one):
positions by ``ls = ell / 2``, curvatures by ``ks = max(1/R, sqrt(2 f0 / xi))``,
forces (n1, p2, lambda2, fl) by ``fs = f0``, arm lengths by ``ell / 2``; the
arc's unknown is its wrap angle. The scaled equations are of order one too.

A route's regime (:func:`capstan_ocp.regimes.route_regime`) has the parameters
of :data:`ROUTE_SCALARS` (the pull directions ``e0``, ``eL`` as unit vectors
instead of tilts) and, for each pulley i, those of :data:`PULLEY_PARAMS`
suffixed by i: its contact radius, mu, centre and side ``sigma`` (+1: the
pulley on the rod's right, -1: on its left). On one cylinder the pulley is
the constant ``c = (0, 0)``, ``sigma = 1``, which CasADi folds away, so the
single-cylinder NLP is exactly today's.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from .layout import Unknowns

__all__ = ["Builder", "End", "Formulation", "Pulley", "SCALAR_PARAMS", "SCENE_PARAMS", "ROUTE_SCALARS",
           "PULLEY_PARAMS", "ROUTE_SCENE", "param_names", "scene_param_names"]

#: Names of the scalar NLP parameters, in order; the mesh widths follow.
SCALAR_PARAMS = ("f0", "R", "mu", "xi", "ell", "b0", "bL", "fs", "ks", "ls")

#: The parameters that are the scene (the others are scales): what sensitivities are taken against.
SCENE_PARAMS = ("f0", "R", "mu", "xi", "ell", "b0", "bL")

#: The scalar parameters of a route's NLP; each pulley's :data:`PULLEY_PARAMS` follow.
ROUTE_SCALARS = ("f0", "xi", "ell", "e0x", "e0y", "eLx", "eLy", "fs", "ks", "ls")

#: The parameters of pulley i of a route, named ``R<i>``, ``mu<i>``, ...
PULLEY_PARAMS = ("R", "mu", "cx", "cy", "sigma")

#: The parameters of a route that are its scene (the others are scales, or the sides, which are
#: discrete): what a route's sensitivities are taken against, with each pulley's ``R, mu, cx, cy``.
ROUTE_SCENE = ("f0", "xi", "ell", "e0x", "e0y", "eLx", "eLy")


def scene_param_names(regime) -> tuple:
    """The NLP parameters that are a regime's scene: :data:`SCENE_PARAMS` on one cylinder, or a
    route's :data:`ROUTE_SCENE` and each pulley's radius, mu and centre."""
    if not regime.route:
        return SCENE_PARAMS
    return ROUTE_SCENE + tuple(f"{k}{i}" for i in range(len(regime.kinds)) for k in ("R", "mu", "cx", "cy"))


def param_names(regime) -> tuple:
    """The names of a regime's scalar NLP parameters, in order (the mesh widths follow)."""
    if not regime.route:
        return SCALAR_PARAMS
    return ROUTE_SCALARS + tuple(f"{k}{i}" for i in range(len(regime.kinds)) for k in PULLEY_PARAMS)


@dataclass(frozen=True)
class Pulley:
    """A pulley as the equations see it: contact radius, friction, centre and side (expressions or numbers)."""

    R: object
    mu: object
    c: tuple
    sigma: object


@dataclass(frozen=True)
class Formulation:
    """Build options of a regime's NLP; each combination is its own cached NLP.

    Attributes
    ----------
    free_f0 : bool
        The transition problem: f0 is an unknown and the curvature bound at
        the point contact is active, ``kappa(a-) = -1/R``.
    extensible : bool
        The extensible rod (:mod:`capstan_ocp.phases`).
    sign_conditions : {"margins", "nlp"}
        ``"margins"``: the square system alone, its sign conditions checked on
        the solution. ``"nlp"``: the sign conditions are inequality
        constraints of the NLP.
    """

    free_f0: bool = False
    extensible: bool = False
    sign_conditions: str = "margins"

    def __post_init__(self):
        if self.sign_conditions not in ("margins", "nlp"):
            raise ValueError(f"sign_conditions must be 'margins' or 'nlp', got {self.sign_conditions!r}")


@dataclass
class End:
    """What a phase shows at one of its ends to the joint there.

    ``pos`` is the centre-line position of a free arm's end; an arc's ends lie
    on the circle by construction (``pos`` is None) at angle ``alpha``.
    ``n`` is the internal force vector there, ``kappa`` the curvature of the
    (deformed) centre line, so that the moment is ``xi kappa``.
    """

    th: ca.SX
    kappa: ca.SX
    n: tuple
    pos: tuple | None = None
    alpha: ca.SX | None = None


class Builder:
    """Parameters, unknowns, equations, sign conditions and outputs of one NLP in the making.

    Parameters
    ----------
    regime : Regime
    mesh : Mesh
    form : Formulation
    """

    def __init__(self, regime, mesh, form: Formulation):
        self.regime, self.mesh, self.form = regime, mesh, form
        self.param_names = param_names(regime)
        self.P = {k: ca.SX.sym(k) for k in self.param_names}
        self.h = [ca.SX.sym(f"h_{p.name}", mesh.intervals(p)) for p in regime.phases]
        self.U = Unknowns(mesh.degree)
        self.eqs: list[ca.SX] = []
        self.signs: dict[str, list[ca.SX]] = {}
        self.out: dict[str, ca.SX] = {}
        fs = self.P["fs"]
        self.lnom = self.P["ell"] / 2
        self.f0 = fs * self.U.add("f0", scale=(fs,)) if form.free_f0 else self.P["f0"]
        self.fl = fs * self.U.add("fl", scale=(fs,)) if regime.has_fl else self.f0
        self.out["f0"], self.out["fl"] = self.f0, self.fl

    @property
    def params(self) -> ca.SX:
        """The flat parameter vector: the scalars of :func:`param_names`, then the widths."""
        return ca.vertcat(*[self.P[k] for k in self.param_names], *self.h)

    def pulley(self, i: int) -> Pulley:
        """Pulley i: the route's parameters, or the single cylinder at the origin on the rod's right."""
        if not self.regime.route:
            return Pulley(self.P["R"], self.P["mu"], (0.0, 0.0), 1.0)
        P = self.P
        return Pulley(P[f"R{i}"], P[f"mu{i}"], (P[f"cx{i}"], P[f"cy{i}"]), P[f"sigma{i}"])

    @property
    def n_pulleys(self) -> int:
        return len(self.regime.kinds) if self.regime.route else 1

    def equation(self, *exprs) -> None:
        """Add scaled residuals (each = 0 at the solution)."""
        self.eqs.extend(ca.vec(ca.SX(e)) for e in exprs)

    def sign(self, name: str, expr) -> None:
        """Add a sign condition ``expr >= 0`` (elementwise, O(1)-scaled) under a margin's name."""
        self.signs.setdefault(name, []).append(ca.vec(ca.SX(expr)))

    def arm_force(self, arm) -> tuple:
        """Constant internal force of a free arm, docs/model.md, "Geometry".

        The loaded arm carries ``n = -f0 e0`` (``f0 (sin b0, cos b0)`` on one
        cylinder), the driving arm ``n = fl eL`` (``fl (sin bL, -cos bL)``); a
        route's span carries an unknown constant force, scaled by f0.
        """
        if arm.force == "span":
            fs = self.P["fs"]
            n = self.U.add(f"{arm.name}.n", 2, physical=(f"{arm.name}.nx", f"{arm.name}.ny"), scale=(fs, fs))
            return fs * n[0], fs * n[1]
        if not self.regime.route:
            if arm.force == "f0":
                b = self.P["b0"]
                return self.f0 * ca.sin(b), self.f0 * ca.cos(b)
            b = self.P["bL"]
            return self.fl * ca.sin(b), -self.fl * ca.cos(b)
        e0, eL = self.load_directions()
        return (-self.f0 * e0[0], -self.f0 * e0[1]) if arm.force == "f0" else (self.fl * eL[0], self.fl * eL[1])

    def load_directions(self) -> tuple:
        """The pull directions: ``e0 = (-sin b0, -cos b0)`` and ``eL = (sin bL, -cos bL)``, or a route's."""
        if self.regime.route:
            P = self.P
            return (P["e0x"], P["e0y"]), (P["eLx"], P["eLy"])
        b0, bL = self.P["b0"], self.P["bL"]
        return (-ca.sin(b0), -ca.cos(b0)), (ca.sin(bL), -ca.cos(bL))
