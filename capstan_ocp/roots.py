"""A root of a scalar function in a bracket, by Brent's method: the package's own, so that
scipy stays a dependency of the tests alone."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["brent_root"]


def brent_root(g, a: float, b: float, ga: float, gb: float, *, rtol: float = 1e-10,
               maxiter: int = 60) -> tuple[float, float]:
    """The root of a scalar function in a bracket, by Brent's method (zeroin).

    Finds x with ``g(x) = 0`` between a and b, given ``g(a) = ga`` and ``g(b) = gb`` of
    opposite signs (or one of them zero), by inverse quadratic interpolation, the secant, and
    bisection whenever those do not shrink the bracket fast enough (R. P. Brent, *Algorithms for
    Minimization without Derivatives*, 1973, ch. 4): it keeps a bracket ``[b, c]`` and stops when

        |c - b| / 2 <= 2 eps |b| + rtol |b| / 2,

    so that the root returned is within about ``rtol |x|`` of a root of g. Each iteration is one
    call of g.

    Parameters
    ----------
    g : callable
        ``g(x) -> float``.
    a, b : float
        The bracket.
    ga, gb : float
        ``g(a)`` and ``g(b)``, known already.
    rtol : float, optional
        The relative tolerance in x, > 0.
    maxiter : int, optional
        The most calls of g.

    Returns
    -------
    (x, gx) : (float, float)
        The root and g there.

    Raises
    ------
    ValueError
        If ga and gb have the same sign, or rtol is not > 0.
    RuntimeError
        If it has not converged after ``maxiter`` calls of g.

    Examples
    --------
    >>> import math
    >>> from capstan_ocp.roots import brent_root
    >>> x, gx = brent_root(lambda x: math.cos(x) - x, 0.0, 1.0, 1.0, math.cos(1.0) - 1.0)
    >>> round(x, 12)
    0.739085133215
    """
    if not rtol > 0:
        raise ValueError(f"rtol must be > 0, got {rtol!r}")
    if ga == 0:
        return a, ga
    if gb == 0:
        return b, gb
    if (ga > 0) == (gb > 0):
        raise ValueError(f"g(a) and g(b) must have opposite signs, got {ga!r} and {gb!r}")
    eps = np.finfo(float).eps
    c, gc = a, ga
    d = e = b - a
    for _ in range(maxiter + 1):
        if (gb > 0) == (gc > 0):  # the root lies between a and b: c starts afresh at a
            c, gc = a, ga
            d = e = b - a
        if abs(gc) < abs(gb):  # b the best so far
            a, b, c = b, c, b
            ga, gb, gc = gb, gc, gb
        tol = 2 * eps * abs(b) + 0.5 * rtol * abs(b)
        m = 0.5 * (c - b)
        if abs(m) <= tol or gb == 0:
            return b, gb
        if _ == maxiter:
            break
        if abs(e) >= tol and abs(ga) > abs(gb):  # interpolate
            s = gb / ga
            if a == c:  # secant
                p, q = 2 * m * s, 1 - s
            else:  # inverse quadratic through a, b, c
                q, r = ga / gc, gb / gc
                p = s * (2 * m * q * (q - r) - (b - a) * (r - 1))
                q = (q - 1) * (r - 1) * (s - 1)
            if p > 0:
                q = -q
            else:
                p = -p
            if 2 * p < min(3 * m * q - abs(tol * q), abs(e * q)):  # accepted
                e, d = d, p / q
            else:  # bisect
                d = e = m
        else:  # bisect
            d = e = m
        a, ga = b, gb
        b += d if abs(d) > tol else math.copysign(tol, m)
        gb = g(b)
    raise RuntimeError(f"no convergence in {maxiter} calls over [{min(b, c):.10g}, {max(b, c):.10g}]")
