"""An independent high-accuracy reference: quadrature, matrix exponential, root finding.

No collocation here. The method uses two exact structures of the model
(FORMULATION.md):

* On a free arm the internal force ``n = (0, F)`` is constant and, with
  ``kappa = 0`` at the rod's end where ``theta = theta_e``, the first integral

      xi kappa^2 / 2 = F (sin theta_e - sin theta)        (loaded arm, F = f0)
      xi kappa^2 / 2 = fl (sin theta - sin theta_e)       (driving arm)

  gives ``kappa(theta)`` in closed form. Since theta is monotone on an arm,
  its length and its rise are the quadratures ``int dtheta / |kappa|`` and
  ``int (cos theta, sin theta) dtheta / |kappa|``. The square-root
  singularity at ``theta_e`` is removed by ``theta = theta_e -+ u^2``; the
  integrals are done by adaptive Gauss-Kronrod (scipy.integrate.quad) to
  ~1e-14.

* On the frictional contact arc, ``(n1, n2)' = A (n1, n2)`` with the constant
  matrix ``A = [[0, 2d/(1+d)], [1/R, -2/mu]]`` (Eqs. 37-38), so
  ``(n1, n2)(c) = expm(A (c - b)) (n1, n2)(b)``; on the frictionless arc n1
  is constant and ``n2 = 0``.

What is left is a root find in one to three unknowns (angles at the ends,
the wrap, fl), solved by scipy.optimize.root to machine precision. Requires
scipy (the ``test`` extra).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

__all__ = ["Reference", "reference", "reference_transition"]


@dataclass(frozen=True)
class Reference:
    """Scalars of a reference equilibrium (None where the regime has no such quantity)."""

    regime: str
    f0: float
    fl: float
    s_a: float | None = None
    s_b: float | None = None
    s_c: float | None = None
    wrap: float = 0.0
    lambda2: float | None = None  # lambda_a (point) or lambda_c (arc); lambda_b (static arc)
    kappa_out: float | None = None  # kappa(a-) (point) or kappa(c+) (arc)

    @property
    def ratio(self) -> float:
        return self.fl / self.f0


def _arm(F: float, xi: float, eps: float, th_contact: float, loaded: bool) -> tuple[float, float, float]:
    """Length and rise of a free arm whose free end makes the angle ``eps`` with the vertical.

    The free end is at ``theta_e = pi/2 - eps`` (loaded arm, rising toward
    the cylinder) or ``theta_e = -pi/2 + eps`` (driving arm). With
    ``theta = theta_e -+ u^2`` and then ``u = sqrt(2 eps) sinh t`` the
    integrand ``ds/dt`` is smooth even for eps ~ 1e-8 (a long, thin belt):
    ``|kappa| = c sqrt(2 sin(eps + u^2/2) sin(u^2/2))``, ``c = sqrt(2F/xi)``.

    Returns
    -------
    length, dy : float
        Arm length, and the rise along increasing s: ``y(contact) - y(0)``
        (loaded) or ``y(ell) - y(contact)`` (driving).
    """
    from scipy.integrate import IntegrationWarning, quad

    span = (np.pi / 2 - eps - th_contact) if loaded else (th_contact + np.pi / 2 - eps)
    if span <= 0 or F <= 0:
        return np.nan, np.nan  # outside the branch: the root finder steps back
    c = np.sqrt(2.0 * F / xi)
    T = np.arcsinh(np.sqrt(span / (2 * eps)))
    sq = np.sqrt(2 * eps)

    def ds_dt(t):
        u = sq * np.sinh(t)
        half = 0.5 * u * u
        # ds/du = 2 / (c sqrt(sin(eps + half) * sinc(half))); du/dt = sq cosh t.
        return 2.0 * sq * np.cosh(t) / (c * np.sqrt(np.sin(eps + half) * np.sinc(half / np.pi)))

    def rise(t):
        u = sq * np.sinh(t)
        return ds_dt(t) * np.cos(eps + u * u) * (1.0 if loaded else -1.0)

    opts = dict(epsabs=0.0, epsrel=2e-14, limit=500)
    with warnings.catch_warnings():
        # quad warns that round-off keeps it from 2e-14; the integrands are smooth and the
        # results agree with the collocation to ~1e-11 (tests/test_reference.py).
        warnings.simplefilter("ignore", IntegrationWarning)
        return quad(ds_dt, 0.0, T, **opts)[0], quad(rise, 0.0, T, **opts)[0]


def _root(fun, x0):
    from scipy.optimize import root

    # A step off the branch gives NaN (no real angle, a negative force): the root find then
    # fails and the caller falls back to continuation. Those NaNs are expected, not warned about.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        sol = root(fun, x0, method="hybr", options={"xtol": 1e-15, "maxfev": 4000})
        res = np.max(np.abs(fun(sol.x)))
    if not np.isfinite(res) or res > 1e-11:
        raise RuntimeError(f"reference root find failed: {sol.message} (residual {res:.2e})")
    return sol.x


def _arc_forces(n_b: np.ndarray, length: float, mu: float, d: float) -> np.ndarray:
    from scipy.linalg import expm

    R = 0.5 * (1 + d)
    A = np.array([[0.0, 2 * d / (1 + d)], [1 / R, -2 / mu]])
    return expm(A * length) @ n_b


def _eps_guess(F, xi, length, th_c, loaded):
    """Free-end angle of the infinite-elastica tail (capstan_ocp.guess), as a starting value."""
    phi_c = (np.pi / 2 - th_c) if loaded else (th_c + np.pi / 2)
    return 4 * np.arctan(np.tan(phi_c / 4) * np.exp(-length / np.sqrt(xi / F)))


def _kappa(F, xi, eps, th, loaded):
    """Curvature (< 0) at angle th from the first integral with kappa = 0 at the free end."""
    diff = (np.cos(eps) - np.sin(th)) if loaded else (np.sin(th) + np.cos(eps))
    return -np.sqrt(max(2 * F * diff / xi, 0.0))


def _sliding_point(f0, d, mu, xi, ell, f0_free=False, with_roots=False, x0=None):
    """Unknowns log eps0, log eps1, fl/f0; f0* mode: f0 follows from kappa(a-) = -1/R."""
    R = 0.5 * (1 + d)
    th_a = -np.arctan(mu)
    lam_coef = np.cos(th_a) - mu * np.sin(th_a)

    def parts(v):
        e0, e1 = np.exp(v[0]), np.exp(v[1])
        f = xi / (2 * R * R * (np.cos(e0) - np.sin(th_a))) if f0_free else f0
        fl = v[2] * f
        a, y0 = _arm(f, xi, e0, th_a, True)
        L1, y1 = _arm(fl, xi, e1, th_a, False)
        km, kp = _kappa(f, xi, e0, th_a, True), _kappa(fl, xi, e1, th_a, False)
        return f, fl, a, L1, y0 + y1, km, kp, (f + fl) / lam_coef

    def fun(v):
        f, fl, a, L1, dy, km, kp, lam = parts(v)
        return [(a + L1 - ell) / ell, dy / ell, (xi * (kp - km) - mu * lam / 2) / (xi / R)]

    if x0 is None:
        f_g = xi / (2 * R * R) if f0_free else f0
        x0 = [np.log(_eps_guess(f_g, xi, ell / 2, th_a, True)), np.log(_eps_guess(f_g, xi, ell / 2, th_a, False)),
              1 + mu]
    v = _root(fun, x0)
    f, fl, a, L1, dy, km, kp, lam = parts(v)
    ref = Reference("point", f, fl, s_a=a, lambda2=lam, kappa_out=km)
    return (ref, v) if with_roots else ref


def _static_point(f0, d, xi, ell, f0_free=False):
    R = 0.5 * (1 + d)

    def force(e0):
        return xi / (2 * R * R * np.cos(e0)) if f0_free else f0

    def fun(v):
        e0 = np.exp(v[0])
        return [(_arm(force(e0), xi, e0, 0.0, True)[0] - ell / 2) / ell]

    f_g = xi / (2 * R * R) if f0_free else f0
    e0 = np.exp(_root(fun, [np.log(_eps_guess(f_g, xi, ell / 2, 0.0, True))])[0])
    f = force(e0)
    return Reference("point", f, f, s_a=ell / 2, lambda2=2 * f, kappa_out=_kappa(f, xi, e0, 0.0, True))


def _touchdown(f0, d, xi, e0):
    """theta_b from kappa(b-) = -1/R: sin th_b = cos eps0 - xi / (2 R^2 f0)."""
    R = 0.5 * (1 + d)
    return np.arcsin(np.clip(np.cos(e0) - xi / (2 * R * R * f0), -1.0, 1.0))


def _th_b_guess(f0, d, xi):
    R = 0.5 * (1 + d)
    return np.arcsin(np.clip(1 - xi / (2 * R * R * f0), 0.05, 0.95))


def _static_arc(f0, d, xi, ell):
    R = 0.5 * (1 + d)

    def fun(v):
        e0 = np.exp(v[0])
        th_b = _touchdown(f0, d, xi, e0)
        return [(_arm(f0, xi, e0, th_b, True)[0] + R * th_b - ell / 2) / ell]

    th_g = _th_b_guess(f0, d, xi)
    e0 = np.exp(_root(fun, [np.log(_eps_guess(f0, xi, ell / 2 - R * th_g, th_g, True))])[0])
    th_b = _touchdown(f0, d, xi, e0)
    b = ell / 2 - R * th_b
    return Reference("arc", f0, f0, s_b=b, s_c=ell - b, wrap=2 * th_b, lambda2=f0 * np.cos(th_b), kappa_out=-1 / R)


def _sliding_arc(f0, d, mu, xi, ell, x0=None):
    """Unknowns log eps0, wrap, log eps1, lambda_c2/f0: the loaded arm, the arc (expm), the driving arm.

    lambda_c2 stays an unknown with ``n_x(c+) = 0`` as an equation: eliminating it
    would divide by ``e_x = -mu cos th_c - sin th_c``, which vanishes at f0*
    (zero wrap, ``tan th_c = -mu``).
    """
    R = 0.5 * (1 + d)

    def parts(v):
        e0, wrap, e1, lam = np.exp(v[0]), v[1], np.exp(v[2]), f0 * v[3]
        th_b = _touchdown(f0, d, xi, e0)
        b, y0 = _arm(f0, xi, e0, th_b, True)
        n1, n2 = _arc_forces(np.array([f0 * np.sin(th_b), f0 * np.cos(th_b)]), R * wrap, mu, d)
        th_c = th_b - wrap
        d1, d2 = np.array([np.cos(th_c), np.sin(th_c)]), np.array([-np.sin(th_c), np.cos(th_c)])
        n_plus = n1 * d1 + n2 * d2 - lam * (-mu * d1 + d2)  # n(c+) = n(c-) - lambda
        fl = -n_plus[1]
        kp = -1 / R + mu * lam / (2 * xi)
        L1, y1 = _arm(fl, xi, e1, th_c, False)
        y_arc = R * (np.cos(th_c) - np.cos(th_b))  # y(c) - y(b), alpha = theta + pi/2
        # First integral on the driving arm at c+: xi kp^2 / 2 = fl (sin th_c + cos eps1).
        first = (xi * kp * kp / (2 * fl) - np.sin(th_c) - np.cos(e1))
        return b, wrap, L1, y0 + y_arc + y1, lam, fl, kp, first, n_plus[0] / f0

    def fun(v):
        b, wrap, L1, dy, lam, fl, kp, first, nx = parts(v)
        return [(b + R * wrap + L1 - ell) / ell, dy / ell, first, nx]

    if x0 is None:
        th_g = _th_b_guess(f0, d, xi)
        arm = (ell - 2 * R * th_g) / 2
        x0 = [np.log(_eps_guess(f0, xi, arm, th_g, True)), 2 * th_g,
              np.log(_eps_guess(f0, xi, arm, -th_g, False)), 1.0]
    v = _root(fun, x0)
    b, wrap, L1, dy, lam, fl, kp, first, nx = parts(v)
    return Reference("arc", f0, fl, s_b=b, s_c=b + R * wrap, wrap=wrap, lambda2=lam, kappa_out=kp), v


def _plausible(ref: Reference, ell: float) -> bool:
    """A direct root on the loaded branch: lengths in (0, ell), forces >= 0, kappa(c+) <= 0.

    The root finds start from a guess, and at large loads the equations have
    other roots (a driving arm that loops back, kappa(c+) > 0, or a negative
    arm length); those are discarded and the branch is followed from f0*.
    """
    if ref.regime == "point":
        return 0 < ref.s_a < ell and ref.lambda2 >= 0 and ref.fl > 0
    return 0 < ref.s_b <= ref.s_c < ell and ref.wrap >= 0 and ref.lambda2 >= 0 and ref.kappa_out <= 0


def _follow_from_transition(f0, d, mu, xi, ell, contact, max_steps=200):
    """Continue a sliding regime in f0 from its solution at f0* (the arc of zero wrap there).

    Steps are geometric in f0: grown by 1.5 after a root, halved after a failure.
    """
    at_star, v = _sliding_point(None, d, mu, xi, ell, f0_free=True, with_roots=True)
    x = [v[0], 0.0, v[1], at_star.lambda2 / at_star.f0] if contact == "arc" else v
    f, ref = at_star.f0, None
    step = 0.3 * np.sign(np.log(f0 / f))
    for _ in range(max_steps):
        if f == f0 and ref is not None:
            return ref
        f_next = f0 if abs(np.log(f0 / f)) <= abs(step) else f * np.exp(step)
        try:
            ref, x_next = (_sliding_arc(f_next, d, mu, xi, ell, x0=x) if contact == "arc" else
                           _sliding_point(f_next, d, mu, xi, ell, with_roots=True, x0=x))
            f, x, step = f_next, x_next, 1.5 * step
        except (RuntimeError, ValueError):
            step *= 0.5
            if abs(step) < 1e-6:
                break
    raise RuntimeError(f"reference continuation from f0*={at_star.f0:.6g} stalled at f0={f:.6g}")


def _sliding_continued(f0, d, mu, xi, ell, contact, steps=8):
    """A sliding regime: a direct root on the branch, else followed from f0*, else continued in mu.

    The direct root find starts from the tail guess (point) or the symmetric
    static-like arc. Just above f0* the arc is short and sits where the point
    contact was (theta_b ~ -atan mu), far from that start; at large loads the
    direct start can land on another root (:func:`_plausible`). Then the
    branch is followed in f0 from the solution at f0*. At large mu the arc is
    very asymmetric: a few steps in mu from mu/steps, each from the previous
    root, reach it.
    """
    try:
        ref = _sliding_point(f0, d, mu, xi, ell) if contact == "point" else _sliding_arc(f0, d, mu, xi, ell)[0]
        if _plausible(ref, ell):
            return ref
    except (RuntimeError, ValueError):
        pass
    try:
        return _follow_from_transition(f0, d, mu, xi, ell, contact)
    except (RuntimeError, ValueError):
        if contact == "point":
            raise
    v = None
    for k in range(1, steps + 1):
        ref, v = _sliding_arc(f0, d, mu * k / steps, xi, ell, x0=v)
    return ref


def reference(f0: float, d: float, mu: float, contact: str, xi: float = 1 / 12, ell: float = 40.0) -> Reference:
    """Reference equilibrium of one regime at one load, on the branch through f0*.

    No admissibility check: past the model's edges the branch's root is
    returned all the same (e.g. with kappa(c+) > 0 at f0 = 1.2, d = 5, mu = 0.35).

    Parameters
    ----------
    f0, d, mu, xi, ell : float
        The scene, as in :func:`capstan_ocp.solve`.
    contact : {"point", "arc"}
    """
    if mu == 0:
        return _static_point(f0, d, xi, ell) if contact == "point" else _static_arc(f0, d, xi, ell)
    return _sliding_continued(f0, d, mu, xi, ell, contact)


def reference_transition(d: float, mu: float, xi: float = 1 / 12, ell: float = 40.0) -> float:
    """Reference f0*: the point regime with ``kappa(a-) = -1/R``."""
    if mu == 0:
        return _static_point(None, d, xi, ell, f0_free=True).f0
    return _sliding_point(None, d, mu, xi, ell, f0_free=True).f0
