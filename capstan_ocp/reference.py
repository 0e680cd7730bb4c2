"""An independent high-accuracy reference: quadrature, matrix exponential, root finding.

No collocation here. The method uses exact structures of the model
(docs/model.md):

* On a free arm the internal force is constant, of magnitude F. In the frame
  turned so that this force is vertical (the loaded arm's frame is the
  scene turned by its tilt b0, ``th' = th + b0``; the driving arm's by ``-bL``,
  ``th' = th - bL``) and with ``kappa = 0`` at the rod's end, where the angle is
  ``theta_e'``, the first integral

      xi kappa^2 / 2 = F (sin theta_e' - sin theta')        (loaded arm)
      xi kappa^2 / 2 = fl (sin theta' - sin theta_e')       (driving arm)

  gives ``kappa(theta')`` in closed form. Since theta is monotone on an arm,
  its deformed length and its displacement are the quadratures
  ``int dtheta / |kappa|`` and ``int (cos theta', sin theta') dtheta / |kappa|``,
  turned back into the scene. The square-root singularity at ``theta_e'`` is
  removed by ``theta' = theta_e' -+ u^2``; the integrals are done by adaptive
  Gauss-Kronrod (scipy.integrate.quad) to ~1e-14. For the extensible rod the
  material length is ``int dsigma / (1 + n1)``, with ``n1 = +-F sin theta'``.

* On the frictional contact arc, in deformed arclength,
  ``(n1, n2)' = A (n1, n2)`` with the constant matrix
  ``A = [[0, 2d/(1+d)], [1/R, -2/mu]]`` (Eqs. 37-38), so
  ``(n1, n2)(c) = expm(A R wrap) (n1, n2)(b)``; on the frictionless arc n1 is
  constant and ``n2 = 0``. (For the extensible rod, the arc's material length
  is ``int_0^{R wrap} dsigma / (1 + n1(sigma))``.)

* The two loads pull along ``e0 = (-sin b0, -cos b0)`` and ``eL = (sin bL, -cos bL)``,
  and the ends satisfy ``r(0).e0 = r(ell).eL``; a scene has ``b0 = bL = (pi - phi)/2``.

What is left is a root find in one to four unknowns (angles at the ends,
the wrap, fl), solved by scipy.optimize.root to machine precision. Requires
scipy (the ``test`` extra).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

__all__ = ["Reference", "reference", "reference_transition"]


@dataclass(frozen=True)
class Reference:
    """Scalars of a reference equilibrium (None where the regime has no such quantity).

    ``s_a, s_b, s_c`` are material arclengths; ``deformed`` holds the deformed
    lengths of the loaded arm, the contact and the driving arm.
    """

    regime: str
    f0: float
    fl: float
    s_a: float | None = None
    s_b: float | None = None
    s_c: float | None = None
    wrap: float = 0.0
    lambda2: float | None = None  # lambda_a (point) or lambda_c (arc); lambda_b (static arc)
    kappa_out: float | None = None  # kappa(a-) (point) or kappa(c+) (arc)
    deformed: tuple | None = None

    @property
    def ratio(self) -> float:
        return self.fl / self.f0


@dataclass(frozen=True)
class _Scene:
    d: float
    mu: float
    xi: float
    ell: float
    b0: float
    bL: float
    extensible: bool

    @property
    def R(self) -> float:
        return 0.5 * (1 + self.d)


def _rot(v, angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


#: Below this log of the free-end angle an arm is a semi-infinite elastica tail to round-off.
TAIL_LOG_EPS = -32.0


def _arm(F: float, xi: float, log_eps: float, th_contact: float, loaded: bool, extensible: bool = False):
    """Lengths and displacement of a free arm, in its own frame, whose free end is ``eps`` off its force.

    The free end is at ``theta_e = pi/2 - eps`` (loaded arm, rising toward
    the cylinder) or ``theta_e = -pi/2 + eps`` (driving arm); the angle from
    the force line, ``psi = eps + u^2``, runs from eps to ``psi_c`` at the
    contact. With ``u = sqrt(2 eps) sinh t`` the integrand ``ds/dt`` is smooth
    even for eps ~ 1e-8 (a long, thin belt):
    ``|kappa| = c sqrt(2 sin(eps + u^2/2) sin(u^2/2))``, ``c = sqrt(2F/xi)``.
    An arm that meets the cylinder from the other side of its force line
    (``psi_c < 0``: a driving arm that turns outward past lift-off,
    kappa(c+) > 0, as at large f0/xi) is the mirror image of the one with
    ``-psi_c``: the same lengths and rise, the opposite run.

    For ``log eps < TAIL_LOG_EPS`` (arms hundreds of elastica lengths
    ``lam = sqrt(xi/F)`` long, where eps underflows) the arm is the
    semi-infinite tail ``tan(psi/4) = tan(psi_c/4) exp(-r/lam)`` to round-off
    (the corrections are O(eps)): length ``lam (ln 8 - ln eps + ln tan(psi_c/4))``,
    run ``2 lam sin(psi_c/2)``, and rise the length less ``2 lam (1 - cos(psi_c/2))``.

    Returns
    -------
    length, deformed, dx, dy : float
        Material and deformed arm lengths, and the displacement along
        increasing s in the arm's frame: ``r(contact) - r(0)`` (loaded) or
        ``r(ell) - r(contact)`` (driving).
    """
    from scipy.integrate import IntegrationWarning, quad

    if not log_eps < math.log(np.pi):  # (or NaN) no arm's free end lies that far off its force line
        return np.nan, np.nan, np.nan, np.nan
    eps = math.exp(log_eps)
    psi_c = (np.pi / 2 - th_contact) if loaded else (th_contact + np.pi / 2)
    if psi_c < 0:  # the arm meets the cylinder from the other side of its force line: the mirror image
        length, deformed, run, rise = _arm(F, xi, log_eps, (np.pi / 2 + psi_c) if loaded else (-psi_c - np.pi / 2),
                                           loaded, extensible)
        return length, deformed, -run, rise
    span = psi_c - eps
    if not span > 0 or not F > 0:
        return np.nan, np.nan, np.nan, np.nan  # outside the branch: the root finder steps back
    c = np.sqrt(2.0 * F / xi)
    sign = 1.0 if loaded else -1.0
    opts = dict(epsabs=0.0, epsrel=2e-14, limit=500)
    with warnings.catch_warnings():
        # quad warns that round-off keeps it from 2e-14; the integrands are smooth and the
        # results agree with the collocation to ~1e-11 (tests/test_independent_check.py).
        warnings.simplefilter("ignore", IntegrationWarning)
        if log_eps < TAIL_LOG_EPS:
            lam = 1.0 / np.sqrt(F / xi)
            deformed = lam * (math.log(8.0) - log_eps + math.log(math.tan(psi_c / 4)))
            run = 2 * lam * math.sin(psi_c / 2)
            rise = deformed - 2 * lam * (1 - math.cos(psi_c / 2))
            length = deformed
            if extensible:  # int ds / (1 + F cos psi) = D / (1 + F) + a convergent tail integral
                length = deformed / (1 + F) + lam * quad(
                    lambda p: (1 / (1 + F * math.cos(p)) - 1 / (1 + F)) / (2 * math.sin(p / 2)) if p > 0 else 0.0,
                    0.0, psi_c, **opts)[0]
            return length, deformed, run, sign * rise

        T = np.arcsinh(np.sqrt(span / (2 * eps)))
        sq = np.sqrt(2 * eps)

        def ds_dt(t):
            u = sq * np.sinh(t)
            half = 0.5 * u * u
            # ds/du = 2 / (c sqrt(sin(eps + half) * sinc(half))); du/dt = sq cosh t.
            return 2.0 * sq * np.cosh(t) / (c * np.sqrt(np.sin(eps + half) * np.sinc(half / np.pi)))

        def rise(t):  # sin theta = +-cos(eps + u^2)
            u = sq * np.sinh(t)
            return ds_dt(t) * np.cos(eps + u * u) * sign

        def run(t):  # cos theta = sin(eps + u^2) on both arms
            u = sq * np.sinh(t)
            return ds_dt(t) * np.sin(eps + u * u)

        def material(t):  # ds / (1 + n1), n1 = F sin theta (loaded) or -F sin theta (driving) = F cos(eps + u^2)
            u = sq * np.sinh(t)
            return ds_dt(t) / (1.0 + F * np.cos(eps + u * u))

        deformed = quad(ds_dt, 0.0, T, **opts)[0]
        length = quad(material, 0.0, T, **opts)[0] if extensible else deformed
        return length, deformed, quad(run, 0.0, T, **opts)[0], quad(rise, 0.0, T, **opts)[0]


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


def _arc(n_b: np.ndarray, wrap: float, S: _Scene) -> tuple[np.ndarray, float]:
    """``(n1, n2)`` at the end of a frictional arc and the arc's material length."""
    from scipy.integrate import quad
    from scipy.linalg import expm

    A = np.array([[0.0, 2 * S.d / (1 + S.d)], [1 / S.R, -2 / S.mu]])
    Ldef = S.R * wrap
    # n(sigma) = V exp(Lambda sigma) V^-1 n_b: real eigenvalues (A has a positive off-diagonal product).
    # Below mu ~ 1e-3 the fast eigenvalue -2/mu makes A's norm huge and scipy's expm loses digits
    # (1e-9 at mu = 1e-9); the eigenvectors stay well conditioned, so the decomposition is used there.
    lam, V = np.linalg.eig(A)
    coef = np.linalg.solve(V, n_b)
    n_c = expm(A * Ldef) @ n_b if S.mu >= 1e-3 else np.real(V @ (coef * np.exp(lam * Ldef)))
    if not S.extensible:
        return n_c, Ldef

    def inv_stretch(sig):
        return 1.0 / (1.0 + float(np.real(V[0] @ (coef * np.exp(lam * sig)))))

    from scipy.integrate import IntegrationWarning

    with warnings.catch_warnings():  # the root finder's trial points off the branch can make 1 + n1 ~ 0
        warnings.simplefilter("ignore", IntegrationWarning)
        return n_c, quad(inv_stretch, 0.0, Ldef, epsabs=0.0, epsrel=2e-14, limit=200)[0]


def _log_eps_guess(F, xi, length, th_c, loaded):
    """log of the free-end angle of the infinite-elastica tail (capstan_ocp.guess), as a starting value:
    ``eps = 4 atan(tan(psi_c/4) exp(-length/lam))``, taken in logs where it would underflow."""
    psi_c = abs((np.pi / 2 - th_c) if loaded else (th_c + np.pi / 2))
    x = length / np.sqrt(xi / F)
    if x > 30:
        return math.log(4 * math.tan(psi_c / 4)) - x
    return math.log(4 * np.arctan(np.tan(psi_c / 4) * np.exp(-x)))


def _kappa(F, xi, eps, th, loaded):
    """Curvature (< 0) at own-frame angle th from the first integral with kappa = 0 at the free end."""
    diff = (np.cos(eps) - np.sin(th)) if loaded else (np.sin(th) + np.cos(eps))
    return -np.sqrt(max(2 * F * diff / xi, 0.0))


def _directions(S: _Scene):
    return (np.array([-math.sin(S.b0), -math.cos(S.b0)]), np.array([math.sin(S.bL), -math.cos(S.bL)]))


def _on_circle(R, th):
    """Position of a contact with tangent angle th: alpha = th + pi/2."""
    return R * np.array([math.cos(th + math.pi / 2), math.sin(th + math.pi / 2)])


def _point_tangent(ratio, S: _Scene):
    """Contact angle and lambda2/f0 from ``fl eL + f0 e0 = -lambda2 (-mu d1 + d2)`` (fl = ratio f0)."""
    e0, eL = _directions(S)
    v = -(ratio * eL + e0)
    return math.atan2(v[1], v[0]) - math.pi / 2 - math.atan(S.mu), math.hypot(*v) / math.sqrt(1 + S.mu ** 2)


def _force_balance(th_a, S: _Scene):
    """fl/f0 and lambda2/f0 from the contact angle: ``r eL + l (-mu d1 + d2) = -e0``, a 2x2 system.

    Regular when the load lines open wide (phi < pi); at phi = pi it is
    singular (eL is parallel to the contact force), and the angle follows
    from fl instead (:func:`_point_tangent`).
    """
    e0, eL = _directions(S)
    d1, d2 = np.array([math.cos(th_a), math.sin(th_a)]), np.array([-math.sin(th_a), math.cos(th_a)])
    r, lam = np.linalg.solve(np.column_stack([eL, -S.mu * d1 + d2]), -e0)
    return r, lam


def _logistic(v, span):
    """An angle in (0, span): the free end of an arm lies between its contact angle and its force line."""
    return span / (1.0 + np.exp(-v))


def _log_logistic(v, span):
    """``log(_logistic(v, span))``, without underflow for very negative v."""
    return math.log(span) - np.logaddexp(0.0, -v) if span > 0 else np.nan


def _logit(log_e, span):
    """The inverse of :func:`_logistic`, from ``log e``."""
    log_e = min(log_e, math.log((1 - 1e-12) * span))
    return log_e - math.log(span - math.exp(log_e))


def _sliding_point(f0, S: _Scene, f0_free=False, with_roots=False, x0=None):
    """Unknowns: each arm's free-end angle (logistic in its span) and fl/f0, or, when the load lines
    open wider than a right angle, the contact angle instead of fl/f0. f0* mode: f0 follows from
    kappa(a-) = -1/R."""
    R, xi = S.R, S.xi
    e0v, eLv = _directions(S)
    by_angle = S.b0 + S.bL > math.pi / 2  # phi < pi/2: fl/f0 turns the contact far too fast

    def parts(v):
        if by_angle:
            th_a = v[2]
            r, lam = _force_balance(th_a, S)
        else:
            r = v[2]
            th_a, lam = _point_tangent(r, S)
        t0, t1 = th_a + S.b0, th_a - S.bL  # contact angle in each arm's frame
        w0, w1 = _log_logistic(v[0], np.pi / 2 - t0), _log_logistic(v[1], t1 + np.pi / 2)
        e0, e1 = np.exp(w0), np.exp(w1)
        f = xi / (2 * R * R * (np.cos(e0) - np.sin(t0))) if f0_free else f0
        fl = r * f
        a, a_def, *d0 = _arm(f, xi, w0, t0, True, S.extensible)
        L1, L1_def, *d1 = _arm(fl, xi, w1, t1, False, S.extensible)
        ra = _on_circle(R, th_a)
        start, end = ra - _rot(d0, -S.b0), ra + _rot(d1, S.bL)
        km, kp = _kappa(f, xi, e0, t0, True), _kappa(fl, xi, e1, t1, False)
        return f, fl, a, L1, start @ e0v - end @ eLv, km, kp, lam * f, (a_def, 0.0, L1_def)

    def fun(v):
        f, fl, a, L1, closure, km, kp, lam, _ = parts(v)
        return [(a + L1 - S.ell) / S.ell, closure / S.ell, (xi * (kp - km) - S.mu * lam / 2) / (xi / R)]

    if x0 is None:
        # Long-arm static f0* in the loaded arm's frame: xi / (2 R^2 (1 - sin b0)).
        f_g = xi / (2 * R * R * (1 - np.sin(S.b0))) if f0_free else f0
        if by_angle:
            th_g = -math.atan(S.mu) * math.cos(0.5 * (S.b0 + S.bL))  # the top at phi -> 0, -atan mu at pi
            third = th_g
        else:
            third = 1 + 0.3 * S.mu
            th_g, _ = _point_tangent(third, S)
        spans = (np.pi / 2 - th_g - S.b0, th_g - S.bL + np.pi / 2)
        x0 = [_logit(_log_eps_guess(f_g, xi, S.ell / 2, np.pi / 2 - spans[0], True), spans[0]),
              _logit(_log_eps_guess(f_g, xi, S.ell / 2, spans[1] - np.pi / 2, False), spans[1]), third]
    v = _root(fun, x0)
    f, fl, a, L1, closure, km, kp, lam, deformed = parts(v)
    ref = Reference("point", f, fl, s_a=a, lambda2=lam, kappa_out=km, deformed=deformed)
    return (ref, v) if with_roots else ref


def _static_point(f0, S: _Scene, f0_free=False):
    """Half rod, contact at the top (th' = b in the loaded arm's frame).

    The free-end angle is ``eps0 = span / (1 + exp(-v))`` with ``span = pi/2 - b``, so
    that it stays in (0, span) from long arms (eps0 -> 0, v -> -inf) to nearly
    straight ones at tiny loads (eps0 -> span).
    """
    R, xi, b = S.R, S.xi, S.b0
    span = np.pi / 2 - b

    def eps(v):
        return span / (1.0 + np.exp(-v))

    def force(e0):
        return xi / (2 * R * R * (np.cos(e0) - np.sin(b))) if f0_free else f0

    def fun(v):
        e0 = eps(v[0])
        return [(_arm(force(e0), xi, _log_logistic(v[0], span), b, True, S.extensible)[0] - S.ell / 2) / S.ell]

    f_g = xi / (2 * R * R * (1 - np.sin(b))) if f0_free else f0
    v = _root(fun, [_logit(min(_log_eps_guess(f_g, xi, S.ell / 2, b, True), math.log(0.999 * span)), span)])[0]
    e0 = eps(v)
    f = force(e0)
    a_def = _arm(f, xi, _log_logistic(v, span), b, True, S.extensible)[1]
    return Reference("point", f, f, s_a=S.ell / 2, lambda2=2 * f * math.cos(b),
                     kappa_out=_kappa(f, xi, e0, b, True), deformed=(a_def, 0.0, a_def))


def _touchdown(f0, S: _Scene, e0):
    """Touch-down angle in the loaded arm's frame, from kappa(b-) = -1/R: sin th' = cos eps0 - xi / (2 R^2 f0)."""
    return np.arcsin(np.clip(np.cos(e0) - S.xi / (2 * S.R * S.R * f0), -1.0, 1.0))


def _th_b_guess(f0, S: _Scene):
    return np.arcsin(np.clip(1 - S.xi / (2 * S.R * S.R * f0), 0.05, 1 - 1e-9))


def _static_arc(f0, S: _Scene):
    R, xi, b = S.R, S.xi, S.b0

    def parts(v):
        e0 = np.exp(v[0])
        tp = _touchdown(f0, S, e0)
        th_b = tp - b  # half arc from alpha_b = th_b + pi/2 down to the top
        arm, arm_def = _arm(f0, xi, v[0], tp, True, S.extensible)[:2]
        # Frictionless arc: n1 = f0 sin th' is constant, n2 = 0.
        arc = R * th_b / (1 + f0 * np.sin(tp)) if S.extensible else R * th_b
        return arm, arm_def, th_b, arc

    def fun(v):
        arm, _, _, arc = parts(v)
        return [(arm + arc - S.ell / 2) / S.ell]

    tg = _th_b_guess(f0, S)
    v = _root(fun, [_log_eps_guess(f0, xi, S.ell / 2 - R * max(tg - b, 0.1), tg, True)])
    arm, arm_def, th_b, arc = parts(v)
    e0 = np.exp(v[0])
    return Reference("arc", f0, f0, s_b=arm, s_c=S.ell - arm, wrap=2 * th_b,
                     lambda2=f0 * np.cos(_touchdown(f0, S, e0)), kappa_out=-1 / R,
                     deformed=(arm_def, 2 * R * th_b, arm_def))


def _sliding_arc(f0, S: _Scene, x0=None):
    """Unknowns log eps0, wrap, log eps1, lambda_c2/f0: the loaded arm, the arc (expm), the driving arm.

    lambda_c2 stays an unknown with ``n(c+).eL_perp = 0`` as an equation
    (``n_x(c+) = 0`` at phi = pi): eliminating it would divide by a
    coefficient that vanishes at f0* (zero wrap).
    """
    R, xi, mu = S.R, S.xi, S.mu
    e0v, eLv = _directions(S)
    perp = np.array([math.cos(S.bL), math.sin(S.bL)])

    def parts(v):
        e0, wrap, e1, lam = np.exp(v[0]), v[1], np.exp(v[2]), f0 * v[3]
        tp = _touchdown(f0, S, e0)
        th_b = tp - S.b0
        b, b_def, *d0 = _arm(f0, xi, v[0], tp, True, S.extensible)
        (n1, n2), arc_len = _arc(np.array([f0 * np.sin(tp), f0 * np.cos(tp)]), wrap, S)
        th_c = th_b - wrap
        d1, d2 = np.array([np.cos(th_c), np.sin(th_c)]), np.array([-np.sin(th_c), np.cos(th_c)])
        n_plus = n1 * d1 + n2 * d2 - lam * (-mu * d1 + d2)  # n(c+) = n(c-) - lambda
        fl = n_plus @ eLv
        kp = -1 / R + mu * lam / (2 * xi)
        tc = th_c - S.bL  # lift-off angle in the driving arm's frame
        L1, L1_def, *d1v = _arm(fl, xi, v[2], tc, False, S.extensible)
        start = _on_circle(R, th_b) - _rot(d0, -S.b0)
        end = _on_circle(R, th_c) + _rot(d1v, S.bL)
        # First integral on the driving arm at c+: xi kp^2 / 2 = fl (sin th_c' + cos eps1).
        first = (xi * kp * kp / (2 * fl) - np.sin(tc) - np.cos(e1))
        return (b, wrap, arc_len, L1, start @ e0v - end @ eLv, lam, fl, kp, first, (n_plus @ perp) / f0,
                (b_def, R * wrap, L1_def))

    def fun(v):
        b, wrap, arc_len, L1, closure, lam, fl, kp, first, nperp, _ = parts(v)
        return [(b + arc_len + L1 - S.ell) / S.ell, closure / S.ell, first, nperp]

    if x0 is None:
        tg = _th_b_guess(f0, S)
        wrap = max(2 * tg - S.b0 - S.bL, 0.05)
        arm = (S.ell - R * wrap) / 2
        x0 = [_log_eps_guess(f0, xi, arm, tg, True), wrap, _log_eps_guess(f0, xi, arm, -tg, False), 1.0]
    v = _root(fun, x0)
    b, wrap, arc_len, L1, closure, lam, fl, kp, first, nperp, deformed = parts(v)
    return Reference("arc", f0, fl, s_b=b, s_c=b + arc_len, wrap=wrap, lambda2=lam, kappa_out=kp,
                     deformed=deformed), v


def _plausible(ref: Reference, ell: float, R: float) -> bool:
    """A direct root on the loaded branch: lengths in (0, ell), forces >= 0, ``R kappa(c+) + 1 >= 0``.

    The root finds start from a guess, and the equations have other roots (a
    driving arm that loops back into the cylinder, or a negative arm length);
    those are discarded and the branch is followed from f0*. A lift-off
    curvature above zero is no such sign: at large f0/xi the arm turns outward
    there to line up with its load.
    """
    if ref.regime == "point":
        return 0 < ref.s_a < ell and ref.lambda2 >= 0 and ref.fl > 0
    return 0 < ref.s_b <= ref.s_c < ell and ref.wrap >= 0 and ref.lambda2 >= 0 and R * ref.kappa_out + 1 >= 0


def _follow_from_transition(f0, S: _Scene, contact, max_steps=400):
    """Continue a sliding regime in f0 from its solution at f0* (the arc of zero wrap there).

    Predictor-corrector in log f0: each root find starts from the secant
    extrapolation of the last two roots, and a step is accepted only if
    fl/f0 and the wrap land near their extrapolations (2% and 0.05 rad; 10%
    and 0.2 rad on the first step). A larger correction means that Newton
    left the branch for a neighbouring root (near the large-load edge, one
    whose driving arm curves back, kappa(c+) > 0); the step is then halved.
    Steps grow by 1.5 after an accepted one. Returns the reference and its
    root vector.
    """
    at_star, v = _tilted_transition(S)
    if contact == "arc":  # the arc of zero wrap at f0*: its unknowns from the point's free-end angles
        th_a = v[2] if S.b0 + S.bL > math.pi / 2 else _point_tangent(v[2], S)[0]
        x = np.array([_log_logistic(v[0], np.pi / 2 - th_a - S.b0), 0.0,
                      _log_logistic(v[1], th_a - S.bL + np.pi / 2), at_star.lambda2 / at_star.f0])
    else:
        x = np.asarray(v)
    hist = [(math.log(at_star.f0), x, at_star.ratio, 0.0)]  # (log f, root, fl/f0, wrap)
    target = math.log(f0)
    step = 0.3 * np.sign(target - hist[0][0])
    ref = at_star if contact == "point" else None
    for _ in range(max_steps):
        lf = hist[-1][0]
        if lf == target and ref is not None:
            return ref, hist[-1][1]
        l_next = target if abs(target - lf) <= abs(step) else lf + step
        if len(hist) >= 2:
            (l0, x0, r0, w0), (l1, x1, r1, w1) = hist[-2], hist[-1]
            t = (l_next - l1) / (l1 - l0)
            guess, pred, tol = x1 + t * (x1 - x0), (r1 + t * (r1 - r0), w1 + t * (w1 - w0)), (0.02, 0.05)
        else:
            guess, pred, tol = hist[-1][1], hist[-1][2:], (0.1, 0.2)
        try:
            f_next = math.exp(l_next)
            new, x_next = (_sliding_arc(f_next, S, x0=guess) if contact == "arc" else
                           _sliding_point(f_next, S, with_roots=True, x0=guess))
            if abs(new.ratio / pred[0] - 1) > tol[0] or abs(new.wrap - pred[1]) > tol[1]:
                raise RuntimeError("the step left the branch")
            ref = new
            hist.append((l_next, np.asarray(x_next), new.ratio, new.wrap))
            step *= 1.5
        except (RuntimeError, ValueError):
            step *= 0.5
            if abs(step) < 1e-6:
                break
    raise RuntimeError(f"reference continuation from f0*={at_star.f0:.6g} stalled at f0={math.exp(hist[-1][0]):.6g}")


def _solve_sliding(f0, S: _Scene, contact, x0=None):
    """One root find of a sliding regime from ``x0``: (reference, root vector)."""
    if contact == "point":
        return _sliding_point(f0, S, with_roots=True, x0=x0)
    return _sliding_arc(f0, S, x0=x0)


def _sliding_continued(f0, S: _Scene, contact, steps=8, tilt_steps=24):
    """A sliding regime: a direct root on the branch, else followed from f0*, else continued in mu,
    else continued in the tilts from the paper's scene. Returns (reference, root vector).

    The direct root find starts from the tail guess (point) or the symmetric
    static-like arc. Just above f0* the arc is short and sits where the point
    contact was, far from that start; at large loads the direct start can
    land on another root (:func:`_plausible`). Then the branch is followed
    in f0 from the solution at f0*. At large mu the arc is very asymmetric: a
    few steps in mu from mu/steps, each from the previous root, reach it. Far
    from phi = pi (a few degrees: the rod pulled nearly straight) the load
    lines are turned step by step from straight down, each step from the
    previous root.
    """
    try:
        ref, v = _solve_sliding(f0, S, contact)
        if _plausible(ref, S.ell, S.R):
            return ref, v
    except (RuntimeError, ValueError):
        pass
    try:
        return _follow_from_transition(f0, S, contact)
    except (RuntimeError, ValueError):
        pass
    if contact == "arc":
        try:
            v = None
            for k in range(1, steps + 1):
                Sk = _Scene(S.d, S.mu * k / steps, S.xi, S.ell, S.b0, S.bL, S.extensible)
                ref, v = _sliding_arc(f0, Sk, x0=v)
            return ref, v
        except (RuntimeError, ValueError):
            pass
    if S.b0 == 0 and S.bL == 0:
        raise RuntimeError(f"reference: no root of the sliding {contact} regime at f0={f0:.6g}")
    ref, v = _sliding_continued(f0, _Scene(S.d, S.mu, S.xi, S.ell, 0.0, 0.0, S.extensible), contact)
    for k in range(1, tilt_steps + 1):
        Sk = _Scene(S.d, S.mu, S.xi, S.ell, S.b0 * k / tilt_steps, S.bL * k / tilt_steps, S.extensible)
        ref, v = _solve_sliding(f0, Sk, contact, x0=v)
    return ref, v


def _scene(d, mu, xi, ell, phi, tilts, extensible) -> _Scene:
    if tilts is None:
        tilts = ((math.pi - phi) / 2,) * 2
    elif mu == 0:
        raise ValueError("tilts need a sliding scene (mu > 0): the static reference is half a rod")
    return _Scene(float(d), float(mu), float(xi), float(ell), float(tilts[0]), float(tilts[1]), bool(extensible))


@lru_cache(maxsize=1024)  # deterministic and immutable: tests and scans ask for the same scenes again
def reference(f0: float, d: float, mu: float, contact: str, xi: float = 1 / 12, ell: float = 40.0, *,
              phi: float = math.pi, tilts=None, extensible: bool = False) -> Reference:
    """Reference equilibrium of one regime at one load, on the branch through f0*.

    No admissibility check: past the model's edges the branch's root is
    returned all the same (e.g. below the pole of the point branch).

    Parameters
    ----------
    f0, d, mu, xi, ell : float
        The scene, as in :func:`capstan_ocp.solve`.
    contact : {"point", "arc"}
    phi : float, optional
        Angle between the load lines (radians).
    tilts : (b0, bL), optional
        The two load lines' tilts instead of the symmetric ``(pi - phi)/2`` (sliding scenes).
    extensible : bool, optional
    """
    S = _scene(d, mu, xi, ell, phi, tilts, extensible)
    if mu == 0:
        return _static_point(f0, S) if contact == "point" else _static_arc(f0, S)
    return _sliding_continued(f0, S, contact)[0]


def _tilted_transition(S: _Scene, steps: int = 16):
    """The sliding transition root, directly or by continuation in the tilts from the paper's b = 0.

    Far from phi = pi (small phi at large mu) one arm is nearly straight, its
    free-end angle ~1e-6, and the direct start is too far off; each tilt step
    starts from the previous root.
    """
    try:
        return _sliding_point(None, S, f0_free=True, with_roots=True)
    except RuntimeError:
        pass
    v = None
    for k in range(steps + 1):
        Sk = _Scene(S.d, S.mu, S.xi, S.ell, S.b0 * k / steps, S.bL * k / steps, S.extensible)
        ref, v = _sliding_point(None, Sk, f0_free=True, with_roots=True, x0=v)
    return ref, v


@lru_cache(maxsize=1024)
def reference_transition(d: float, mu: float, xi: float = 1 / 12, ell: float = 40.0, *, phi: float = math.pi,
                         tilts=None, extensible: bool = False) -> float:
    """Reference f0*: the point regime with ``kappa(a-) = -1/R``."""
    S = _scene(d, mu, xi, ell, phi, tilts, extensible)
    if mu == 0:
        return _static_point(None, S, f0_free=True).f0
    return _tilted_transition(S)[0].f0
