"""The string limit: the thick rod's capstan law as bending stiffness becomes negligible.

In the inextensible model the bending stiffness xi enters only through the
elastica length ``lambda = sqrt(xi / F)`` of each free arm, so fl/f0 depends on
f0 and xi only through f0/xi. As f0/xi grows, lambda shrinks and each arm is
straight but for a boundary layer of width lambda next to the cylinder. The
limit follows from three facts (docs/string_limit.md derives them):

1. **Touch-down.** The sliding arc has no concentrated force at b and the arm's
   shear there is of order ``sqrt(xi f0) / R``, negligible against f0: the arc
   starts with ``n1 = f0, n2 = 0``, hence ``p2 = 2 n2 / mu = 0``.
2. **The arc.** With ``y = (n1, p2)`` and ``sigma`` the centre line's arclength,
   ``y' = A y`` with::

       A = [[0, mu a], [2 / (mu R), -2 / mu]],   a = 1 - 1/(2R),   R = (1 + d) / 2,

   whose eigenvalues are the slow rate ``r = sqrt(1/mu^2 + 4d/(1+d)^2) - 1/mu``
   (about ``2 mu d / (1+d)^2``, the thick rod's capstan rate) and the fast
   ``s = -1/mu - sqrt(1/mu^2 + 4d/(1+d)^2)`` of the touch-down layer. From
   ``y(0) = (f0, 0)``::

       n1(sigma) / f0 = (-s e^{r sigma} + r e^{s sigma}) / (r - s),
       n2(sigma) / f0 = -r s (e^{r sigma} - e^{s sigma}) / (2 a (r - s)).

3. **Lift-off.** The concentrated force at c vanishes in the limit
   (``lambda_c ~ sqrt(xi)``): the force is continuous, ``|n| = fl``, but it is not
   tangent to the rod. It leans by ``psi = atan(n2 / n1)`` from the tangent, and
   the arm turns through psi in its boundary layer (kappa(c+) > 0) to line up
   with its load. So the arc wraps ``W = phi + psi``, past the string's phi: the
   lift-off lies psi below the string's tangent point.

Hence, with ``sigma = R W``::

    fl / f0 = sqrt(n1^2 + n2^2) / f0,    W = phi + atan(n2 / n1),

a fixed point in W. As d grows, ``r R -> mu``, ``s -> -2/mu``, ``psi -> 0`` and the
law tends to the classic ``exp(mu phi)``. At d = 5, mu = 0.35, phi = pi it is
2.46693 (the classic law: 3.0028).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from .scene import check_finite

__all__ = ["StringLimit", "string_limit"]


class StringLimit(NamedTuple):
    """The large-f0/xi limit of a sliding scene.

    Attributes
    ----------
    ratio : float
        ``fl / f0``.
    wrap : float
        Wrap angle of the contact arc, ``phi + psi`` (radians).
    psi : float
        Angle between the force and the rod's tangent at lift-off (radians).
    """

    ratio: float
    wrap: float
    psi: float


def string_limit(d: float, mu: float, phi: float = math.pi) -> StringLimit:
    """The thick rod's capstan law: fl/f0 of the sliding arc as f0/xi -> infinity.

    Parameters
    ----------
    d : float
        Cylinder diameter over rod thickness, ``d > 0``.
    mu : float
        Friction coefficient, ``mu >= 0`` (``mu = 0`` gives ``fl = f0``).
    phi : float, optional
        Angle between the load lines, ``0 < phi < 2 pi`` (default pi).

    Returns
    -------
    StringLimit
        ``(ratio, wrap, psi)``; see the module docstring for the derivation.

    Examples
    --------
    >>> import capstan_ocp as co
    >>> round(co.string_limit(5.0, 0.35).ratio, 5)
    2.46693
    """
    d, mu, phi = (check_finite(k, v) for k, v in (("d", d), ("mu", mu), ("phi", phi)))
    if d <= 0:
        raise ValueError(f"d must be > 0 (cylinder diameter in rod thicknesses), got {d}")
    if mu < 0:
        raise ValueError(f"mu must be >= 0, got {mu}")
    if not 0 < phi < 2 * math.pi:
        raise ValueError(f"phi must be in (0, 2 pi) radians (angle between the load lines), got {phi}")
    if mu == 0:
        return StringLimit(1.0, phi, 0.0)
    R = 0.5 * (1 + d)
    a = 1 - 1 / (2 * R)
    root = math.sqrt(1 / mu ** 2 + 4 * d / (1 + d) ** 2)
    r = 4 * d / (1 + d) ** 2 / (root + 1 / mu)  # = root - 1/mu, without the cancellation
    s = -1 / mu - root
    wrap = phi
    for _ in range(60):  # |d psi / d W| is far below 1: a contraction
        sig = R * wrap
        slow, fast = math.exp(r * sig), math.exp(s * sig)
        n1 = (-s * slow + r * fast) / (r - s)
        n2 = -r * s * (slow - fast) / (2 * a * (r - s))
        new = phi + math.atan2(n2, n1)
        if abs(new - wrap) <= 1e-15 * new:
            wrap = new
            break
        wrap = new
    return StringLimit(math.hypot(n1, n2), wrap, wrap - phi)
