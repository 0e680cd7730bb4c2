"""Cold-start profiles: each free arm as the tail of an infinite elastica.

A semi-infinite arm under a constant vertical force F, straight and vertical
far from the cylinder, has the first integral ``xi kappa^2 / 2 = F (1 -
cos phi)`` with phi the angle from the vertical, hence

    tan(phi / 4) = tan(phi_c / 4) exp(-r / lam),   kappa = -(2 / lam) sin(phi / 2),

with ``lam = sqrt(xi / F)`` and r the distance along the arm from the contact,
where ``phi = phi_c``. The arc between touch-down and lift-off is guessed from
the touch-down angle of that tail at curvature -1/R: ``sin th_b = 1 - f0_s/f0``
with ``f0_s = xi / (2 R^2)``, the long-arm transition force.
"""
from __future__ import annotations

import numpy as np

from .regimes import Arc, Arm, Regime
from .scene import Scene

__all__ = ["tail", "cold_guess"]


def tail(F: float, xi: float, length: float, th_c: float, toward_contact: bool, s: np.ndarray,
         contact_xy: tuple[float, float]) -> dict:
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
        Tangent angle at the contact end, in (-pi/2, pi/2).
    toward_contact : bool
        True for the loaded arm (it ends at the contact, rising: theta -> pi/2
        far away); False for the driving arm (it starts at the contact,
        falling: theta -> -pi/2).
    s : ndarray, shape (M,)
        Local arclengths in [0, length] at which to evaluate.
    contact_xy : tuple of float
        Position of the contact end.

    Returns
    -------
    dict
        ``x, y, th, kappa`` at ``s``.
    """
    lam = np.sqrt(xi / F)
    fine = np.linspace(0.0, length, 4001)
    r = (length - fine) if toward_contact else fine
    if toward_contact:
        phi_c = np.pi / 2 - th_c
        phi = 4 * np.arctan(np.tan(phi_c / 4) * np.exp(-r / lam))
        th, kappa = np.pi / 2 - phi, -(2 / lam) * np.sin(phi / 2)
    else:
        psi_c = th_c + np.pi / 2
        psi = 4 * np.arctan(np.tan(psi_c / 4) * np.exp(-r / lam))
        th, kappa = psi - np.pi / 2, -(2 / lam) * np.sin(psi / 2)
    ds = np.diff(fine)
    cx = np.concatenate([[0.0], np.cumsum(0.5 * ds * (np.cos(th[1:]) + np.cos(th[:-1])))])
    cy = np.concatenate([[0.0], np.cumsum(0.5 * ds * (np.sin(th[1:]) + np.sin(th[:-1])))])
    k = -1 if toward_contact else 0
    x = cx - cx[k] + contact_xy[0]
    y = cy - cy[k] + contact_xy[1]
    return {key: np.interp(s, fine, val) for key, val in (("x", x), ("y", y), ("th", th), ("kappa", kappa))}


def cold_guess(regime: Regime, scene: Scene, sigma: list[np.ndarray]) -> dict:
    """A physical guess of every unknown of a regime, on the phases' node coordinates.

    Parameters
    ----------
    regime : Regime
    scene : Scene
    sigma : list of ndarray
        Node coordinates in [0, 1] of each phase.

    Returns
    -------
    dict
        Keys as :meth:`capstan_ocp.assembler.Problem.evaluate` returns them:
        ``"<phase>.x"`` etc., ``"<joint>.alpha"``, ``"<joint>.lambda2"``, ``"fl"``.
    """
    R, f0, mu, xi, ell = scene.R, scene.f0, scene.mu, scene.xi, scene.ell
    f0_long = xi / (2 * R * R)
    out: dict = {"f0": f0}
    if regime.contact == "point":
        th_b = -np.arctan(mu) if regime.friction else 0.0
        th_c = th_b
        wrap = 0.0
    else:
        th_b = np.arcsin(np.clip(1 - f0_long / f0, 0.02, 0.98))
        th_c = -th_b
        wrap = th_b - th_c
    fl = f0 * (1 + mu * max(wrap, 0.3)) if regime.has_fl else f0
    out["fl"] = fl
    alpha_b = th_b + np.pi / 2
    alpha_c = th_c + np.pi / 2
    arc_len = R * (wrap / 2 if regime.half else wrap)
    total = ell / 2 if regime.half else ell
    n_arms = sum(isinstance(p, Arm) for p in regime.phases)
    arm_len = (total - arc_len) / n_arms
    for ph, sg in zip(regime.phases, sigma):
        if isinstance(ph, Arm):
            loaded = ph.force == "f0"
            F = f0 if loaded else fl
            alpha = alpha_b if loaded else alpha_c
            g = tail(F, xi, arm_len, alpha - np.pi / 2, loaded, sg * arm_len,
                     (R * np.cos(alpha), R * np.sin(alpha)))
            out.update({f"{ph.name}.{k}": v for k, v in g.items()})
            out[f"{ph.name}.L"] = arm_len
        else:
            s = sg * arc_len
            n1 = f0 * np.sin(th_b) + (fl - f0) * sg
            p2 = n1 / R
            if isinstance(ph, Arc) and ph.friction:
                p2 = p2 + (2 * f0 * np.cos(th_b) / mu - p2[0]) * np.exp(-2 * s / mu)
            out[f"{ph.name}.n1"], out[f"{ph.name}.p2"] = n1, p2
            out[f"{ph.name}.wrap"] = arc_len / R
            out[f"{ph.name}.L"] = arc_len
    lam_b = f0 * np.cos(th_b)
    for j in regime.joints:
        out[f"{j.name}.alpha"] = alpha_b if j.name in ("a", "b") else (alpha_c if j.name == "c" else np.pi / 2)
        out[f"{j.name}.lambda2"] = (f0 + fl) / (np.cos(th_b) - mu * np.sin(th_b)) if j.name == "a" else lam_b
    return out
