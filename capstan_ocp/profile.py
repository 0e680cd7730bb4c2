"""The profile of a solution: its fields along the whole rod at the collocation nodes.

:class:`Profile` holds them (``sol.profile`` of every result type); :func:`rod_profile` builds it
from the computed phases of any regime, the cylinder's (:func:`profile_of`) or a route's.

Sign conventions (docs/model.md): ``n1 = n.d1`` is the tension, ``n2 = n.d2``
the shear, ``m = xi kappa`` the bending moment, ``p2 >= 0`` the distributed
normal contact force on the arc (per unit material length). A concentrated
force ``lambda2`` at a joint is reported in the result's ``lambdas``, not in ``p2``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .collocation import cumulative
from .display import html_table, span
from .regimes import Arm, Regime
from .scene import Scene

__all__ = ["Profile", "profile_of", "rod_profile"]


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

    def prolonged(self, S0: float, S1: float, extensible: bool, half: bool) -> "Profile":
        """The profile with the end arms prolonged straight by S0 (at s = 0) and S1 (at the far end).

        The part of an arm many elastica lengths from the cylinder is straight
        along its force line to round-off; the solver leaves it out of the NLP
        (:func:`capstan_ocp.tails.cut_length`) and this puts it back: one node at
        each new end, the fields there those of the straight part.
        """
        parts = {k: getattr(self, k) for k in self.FIELDS}
        parts["s"] = parts["s"] + S0
        first = {k: v[0] for k, v in parts.items()}
        e0 = 1 + first["n1"] * extensible
        first.update(s=0.0, x=first["x"] - S0 * e0 * np.cos(first["theta"]),
                     y=first["y"] - S0 * e0 * np.sin(first["theta"]), kappa=0.0, m=0.0, p2=0.0)
        parts["sigma"] = parts["sigma"] + S0 * e0
        first["sigma"] = 0.0
        cols = {k: [np.array([first[k]]), v] for k, v in parts.items()}
        phase, knot = [self.phase[:1], self.phase], [np.array([True]), self.knot]
        if not half:
            last = {k: v[-1] for k, v in parts.items()}
            eL = 1 + last["n1"] * extensible
            last.update(s=last["s"] + S1, x=last["x"] + S1 * eL * np.cos(last["theta"]),
                        y=last["y"] + S1 * eL * np.sin(last["theta"]), sigma=last["sigma"] + S1 * eL,
                        kappa=0.0, m=0.0, p2=0.0)
            for k in cols:
                cols[k].append(np.array([last[k]]))
            phase.append(self.phase[-1:])
            knot.append(np.array([True]))
        return Profile(**{k: np.concatenate(v) for k, v in cols.items()}, phase=np.concatenate(phase),
                       knot=np.concatenate(knot))

    def __len__(self) -> int:
        return len(self.s)

    def columns(self) -> dict:
        """Every field as a named 1-d array, the ``phase`` and ``knot`` columns included."""
        return {**{k: getattr(self, k) for k in self.FIELDS}, "phase": self.phase, "knot": self.knot}

    def to_pandas(self):
        """The profile as a pandas DataFrame, one row per node (needs ``capstan_ocp[pandas]``)."""
        try:
            import pandas as pd
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas needs pandas: pip install 'capstan_ocp[pandas]'") from exc
        return pd.DataFrame(self.columns())

    def to_csv(self, path=None) -> str | None:
        """Write the profile as CSV (one row per node, a header of field names); without a path, return it."""
        import csv
        import io

        cols = self.columns()
        buf = io.StringIO()
        w = csv.writer(buf)
        w.writerow(cols)
        for row in zip(*(v.tolist() for v in cols.values())):
            w.writerow([repr(v) if isinstance(v, float) else v for v in row])
        if path is None:
            return buf.getvalue()
        with open(path, "w", newline="") as fh:
            fh.write(buf.getvalue())
        return None

    def _summary_rows(self) -> list[tuple[str, str]]:
        return [("nodes", f"{len(self.s)} ({int(self.knot.sum())} knots), {int(self.phase.max()) + 1} phases"),
                ("s", span(self.s)), ("x", span(self.x)), ("y", span(self.y)), ("kappa", span(self.kappa)),
                ("n1", span(self.n1)), ("n2", span(self.n2)), ("p2", span(self.p2)), ("strain", span(self.strain))]

    def __repr__(self) -> str:
        return "\n".join(["Profile (arrays along the rod; .columns(), .to_pandas(), .to_csv())"]
                         + [f"  {k:<7s} {v}" for k, v in self._summary_rows()])

    def _repr_html_(self) -> str:
        return html_table("Profile (arrays along the rod)", self._summary_rows())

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


def _arc_material_s(values: dict, name: str, widths: np.ndarray, degree: int, extensible: bool, sg: np.ndarray):
    """Material arclength from the start of an arc at each node: ``int dsigma / (1 + n1)`` if extensible."""
    L, Ldef = values[f"{name}.L"][0], values[f"{name}.Ldef"][0]
    if not extensible:
        return L * sg
    return Ldef * cumulative(1.0 / (1.0 + values[f"{name}.n1"][1:]), widths, degree)


def profile_of(regime: Regime, scene: Scene, values: dict, sigma: list, widths: list, degree: int) -> Profile:
    """Assemble the profile of the computed phases of a cylinder's regime (a half rod stays half)."""
    return rod_profile(regime, values, sigma, widths, degree, scene.xi, scene.extensible, (((0.0, 0.0), scene.R, 1.0),))


def rod_profile(regime: Regime, values: dict, sigma: list, widths: list, degree: int, xi: float, extensible: bool,
                pulleys) -> Profile:
    """The profile of the computed phases of any regime, the cylinder's or a route's.

    ``pulleys[i] = (centre, R, side)`` of pulley i (side +1 on the rod's right, -1 on its left:
    :attr:`capstan_ocp.routes.Pulley.sigma`); the cylinder is ``((0, 0), R, +1)``. On an arm
    (constant force ``n = (nx, ny)``) the tension and shear are ``n1 = n.d1`` and ``n2 = n.d2``
    with ``d1 = (cos theta, sin theta)``, ``d2 = (-sin theta, cos theta)``, and ``p2 = 0``. On
    an arc of pulley i the centre line is ``c_i + R_i (cos alpha, sin alpha)`` with
    ``alpha = alpha0 - side wrap sigma`` at the normalised deformed arclength sigma,
    ``theta = alpha - side pi/2`` and ``kappa = -side / R_i``; ``n1``, ``n2`` and ``p2`` are
    the arc's unknowns. ``m = xi kappa`` throughout.
    """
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
            if extensible:
                dsig = L * cumulative(1.0 + n1[1:], widths[ip], degree)
            else:
                dsig = L * sg
        else:
            (cx, cy), R, side = pulleys[ph.pulley]
            s = s0 + _arc_material_s(values, ph.name, widths[ip], degree, extensible, sg)
            alpha = values[f"{ph.name}.alpha0"][0] - side * sg * values[f"{ph.name}.wrap"][0]
            n1 = values[f"{ph.name}.n1"]
            part = dict(x=cx + R * np.cos(alpha), y=cy + R * np.sin(alpha), theta=alpha - side * np.pi / 2,
                        kappa=np.full_like(s, -side / R), n1=n1,
                        n2=values[f"{ph.name}.n2"], m=np.full_like(s, -side * xi / R), p2=values[f"{ph.name}.p2"])
            dsig = values[f"{ph.name}.Ldef"][0] * sg
        part["s"] = s
        part["strain"] = n1 if extensible else np.zeros_like(s)
        part["sigma"] = sig0 + dsig
        sig0 = part["sigma"][-1]
        for k in Profile.FIELDS:
            cols[k].append(np.asarray(part[k], dtype=float))
        phase_ix.append(np.full(s.size, ip))
        knots.append(np.arange(s.size) % degree == 0)
    return Profile(**{k: np.concatenate(v) for k, v in cols.items()}, phase=np.concatenate(phase_ix),
                   knot=np.concatenate(knots))
