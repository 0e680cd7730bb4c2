"""Cold-start profiles: each free arm as the tail of an infinite elastica.

A semi-infinite arm under a constant force of magnitude F, straight and along
the force far from the cylinder, has (in the frame where the force is
vertical) the first integral ``xi kappa^2 / 2 = F (1 - cos psi)`` with psi the
angle from the force line, hence

    tan(psi / 4) = tan(psi_c / 4) exp(-r / lam),   kappa = -(2 / lam) sin(psi / 2),

with ``lam = sqrt(xi / F)`` and r the distance along the arm from the contact,
where ``psi = psi_c``. The loaded arm's frame is the scene turned by its tilt
b0 (``th' = th + b0``), the driving arm's by ``-bL`` (``th' = th - bL``): in its own
frame each arm is the vertical arm of the paper. The arc between touch-down
and lift-off is guessed from the touch-down angle of that tail at curvature
-1/R: ``sin th_b' = 1 - f0_s/f0`` in the loaded arm's frame, with
``f0_s = xi / (2 R^2)``.
"""
from __future__ import annotations

import numpy as np

from .limits import string_limit
from .regimes import Arc, Arm, Regime
from .scene import Scene

#: A scene is string-like when the elastica length ``sqrt(xi / f0)`` is below this fraction of R.
STRING_LIKE = 0.05

__all__ = ["tail", "cold_guess", "point_tangent", "transition_guess"]


def tail(F: float, xi: float, length: float, th_c: float, toward_contact: bool, s: np.ndarray,
         contact_xy: tuple[float, float], turn: float = 0.0) -> dict:
    """Elastica tail of an arm meeting the cylinder with tangent angle ``th_c``.

    Parameters
    ----------
    F : float
        Magnitude of the arm's constant internal force, > 0.
    xi : float
        Bending stiffness.
    length : float
        Arm length.
    th_c : float
        Tangent angle at the contact end, in the arm's own frame, in (-pi/2, pi/2).
    toward_contact : bool
        True for the loaded arm (it ends at the contact, rising: theta -> pi/2
        far away); False for the driving arm (it starts at the contact,
        falling: theta -> -pi/2).
    s : ndarray, shape (M,)
        Local arclengths in [0, length] at which to evaluate.
    contact_xy : tuple of float
        Position of the contact end (in the scene's frame).
    turn : float, optional
        Angle of the arm's frame in the scene: scene angles are ``th' - turn``.

    Returns
    -------
    dict
        ``x, y, th, kappa`` at ``s``, in the scene's frame.
    """
    lam = np.sqrt(xi / F)
    fine = np.linspace(0.0, length, 2001)
    r = (length - fine) if toward_contact else fine
    if toward_contact:
        phi_c = np.pi / 2 - th_c
        phi = 4 * np.arctan(np.tan(phi_c / 4) * np.exp(-r / lam))
        th, kappa = np.pi / 2 - phi, -(2 / lam) * np.sin(phi / 2)
    else:
        psi_c = th_c + np.pi / 2
        psi = 4 * np.arctan(np.tan(psi_c / 4) * np.exp(-r / lam))
        th, kappa = psi - np.pi / 2, -(2 / lam) * np.sin(psi / 2)
    th = th - turn
    ds = np.diff(fine)
    cx = np.concatenate([[0.0], np.cumsum(0.5 * ds * (np.cos(th[1:]) + np.cos(th[:-1])))])
    cy = np.concatenate([[0.0], np.cumsum(0.5 * ds * (np.sin(th[1:]) + np.sin(th[:-1])))])
    k = -1 if toward_contact else 0
    x = cx - cx[k] + contact_xy[0]
    y = cy - cy[k] + contact_xy[1]
    return {key: np.interp(s, fine, val) for key, val in (("x", x), ("y", y), ("th", th), ("kappa", kappa))}


def point_tangent(ratio: float, mu: float, b0: float, bL: float) -> tuple[float, float]:
    """Tangent angle and normal force of a single contact, from the force balance at it.

    ``fl eL + f0 e0 = -lambda2 (-mu d1 + d2)``: the vector ``v = -(ratio eL + e0)``
    (per unit f0) points along ``-mu d1 + d2``, whose angle is
    ``th + pi/2 + atan(mu)``. Returns ``(th_a, lambda2 / f0)``; ``th_a = -atan(mu)``
    at ``b0 = bL = 0``.
    """
    vx = -(ratio * np.sin(bL) - np.sin(b0))
    vy = ratio * np.cos(bL) + np.cos(b0)
    return np.arctan2(vy, vx) - np.pi / 2 - np.arctan(mu), np.hypot(vx, vy) / np.sqrt(1 + mu * mu)


def transition_guess(scene: Scene) -> float:
    """Long-arm static transition force ``xi / (4 R^2 sin^2(phi/4))`` (``xi/(2 R^2)`` at phi = pi).

    For a long arm in its own frame ``xi kappa^2 / 2 = F (1 - sin th')``; at the top of
    a static scene ``th' = b = (pi - phi)/2``, and ``1 - sin b = 2 sin^2(phi/4)``.
    """
    return scene.xi / (4 * scene.R ** 2 * np.sin(scene.phi / 4) ** 2)


def cold_guess(regime: Regime, scene: Scene, sigma: list[np.ndarray], tilts: tuple | None = None,
               ell: float | None = None) -> dict:
    """A physical guess of every unknown of a regime, on the phases' node coordinates.

    Parameters
    ----------
    regime : Regime
    scene : Scene
    sigma : list of ndarray
        Node coordinates in [0, 1] of each phase.
    tilts : (b0, bL), optional
        Tilts of the two load lines; default the scene's symmetric ``(b, b)``.
    ell : float, optional
        Length of the collocated rod, if shorter than the scene's (the end arms'
        straight far parts left out: :func:`capstan_ocp.tails.cut_length`).

    Returns
    -------
    dict
        Keys as :meth:`capstan_ocp.assembler.Problem.evaluate` returns them:
        ``"<phase>.x"`` etc., ``"<joint>.alpha"``, ``"<joint>.lambda2"``, ``"fl"``.
    """
    R, f0, mu, xi = scene.R, scene.f0, scene.mu, scene.xi
    ell = scene.ell if ell is None else ell
    b0, bL = tilts if tilts is not None else (scene.tilt, scene.tilt)
    out: dict = {"f0": f0}
    if regime.contact == "point":
        fl = f0 * (1 + 0.3 * mu) if regime.has_fl else f0
        th_b, lam_a = point_tangent(fl / f0, mu if regime.friction else 0.0, b0, bL)
        th_b = th_b if regime.has_fl else 0.0
        th_c, wrap = th_b, 0.0
    else:
        # Touch-down in the loaded arm's frame; lift-off mirrored in the driving arm's frame.
        if np.sqrt(xi / f0) < STRING_LIKE * R and regime.has_fl:
            # A string-like rod: the arc is that of the string limit (capstan_ocp.limits), its
            # touch-down an elastica length short of the string's tangent point and its lift-off
            # psi past it. The arms are then a tiny fraction of their length off straight, and a
            # guess of the arc off by a few elastica lengths would leave them too short (_cut).
            limit = string_limit(scene.d, mu, np.pi - b0 - bL)
            thp = np.pi / 2 - np.sqrt(xi / f0) / R
            th_b, th_c = thp - b0, bL - np.pi / 2 - limit.psi
            fl = f0 * limit.ratio
        else:
            thp = np.arcsin(np.clip(1 - scene.xi / (2 * R * R * f0), 0.02, 0.98))
            th_b, th_c = thp - b0, bL - thp
            if th_b - th_c < 0.05:  # a short arc: keep it positive around the symmetric point
                mid = 0.5 * (th_b + th_c)
                th_b, th_c = mid + 0.025, mid - 0.025
            fl = f0 * (1 + mu * max(th_b - th_c, 0.3)) if regime.has_fl else f0
        wrap = th_b - th_c
    out["fl"] = fl
    alpha_b = th_b + np.pi / 2
    alpha_c = th_c + np.pi / 2
    arc_len = R * (max(th_b, 0.0) if regime.half else wrap)  # a half arc runs from touch-down to the top
    total = ell / 2 if regime.half else ell
    n_arms = sum(isinstance(p, Arm) for p in regime.phases)
    arm_len = (total - arc_len) / n_arms
    for ph, sg in zip(regime.phases, sigma):
        if isinstance(ph, Arm):
            loaded = ph.force == "f0"
            F = f0 if loaded else fl
            alpha = alpha_b if loaded else alpha_c
            turn = b0 if loaded else -bL
            g = tail(F, xi, arm_len, alpha - np.pi / 2 + turn, loaded, sg * arm_len,
                     (R * np.cos(alpha), R * np.sin(alpha)), turn=turn)
            out.update({f"{ph.name}.{k}": v for k, v in g.items()})
            out[f"{ph.name}.L"] = arm_len
        else:
            s = sg * arc_len
            n1 = f0 * np.sin(th_b + b0) + (fl - f0) * sg
            p2 = n1 / R
            if isinstance(ph, Arc) and ph.friction:
                p2 = p2 + (2 * f0 * np.cos(th_b + b0) / mu - p2[0]) * np.exp(-2 * s / mu)
            out[f"{ph.name}.n1"], out[f"{ph.name}.p2"], out[f"{ph.name}.q2"] = n1, p2, p2
            out[f"{ph.name}.n1b"] = n1[0]
            out[f"{ph.name}.n2b"] = f0 * np.cos(th_b + b0)  # n(b) of the loaded arm, in the arc's frame
            out[f"{ph.name}.wrap"] = arc_len / R
            out[f"{ph.name}.L"] = arc_len
    lam_b = f0 * np.cos(th_b + b0)
    for j in regime.joints:
        role = regime.role(j)
        out[f"{j.name}.alpha"] = {"point": alpha_b, "touchdown": alpha_b, "liftoff": alpha_c}.get(role, np.pi / 2)
        out[f"{j.name}.lambda2"] = lam_a * f0 if role == "point" else lam_b
    return out
