"""Edges of the model that are known before any solve: where a refusal can be given at once.

**The small-load edge of the sliding point branch** (load lines straight down, phi = pi).
Followed from f0* toward small loads, the point contact slides toward the driving end, and
fl/f0 grows (as ``2 ell / mu`` near the end: the friction moment ``mu lambda2 / 2`` of the
contact force balances the lever of f0 over the rod). The branch's admissible part ends where
the contact reaches the driving end, ``s_a = ell``; below that load the equations' root has a
driving arm of negative length (and a little further down fl/f0 runs off to infinity, the
branch's pole, past which fl < 0). At that end the whole rod is one free arm ``0 <= s <= ell``:

* a constant vertical force ``n = (0, f0)``, so ``xi th'' = -f0 cos th``;
* ``m(0) = 0``, i.e. ``th'(0) = 0``;
* at ``s = ell`` the contact force, vertical with the two loads, fixes the tangent,
  ``tan th(ell) = -mu``;
* the closure ``y(ell) = y(0)``.

In ``sigma = s / ell`` this is ``th'' = -P cos th`` with ``P = f0 ell^2 / xi`` alone: the load
at the end is ``f0_e = P_e(mu) xi / ell^2``, independent of the cylinder (the contact's place
``R (cos alpha, sin alpha)`` enters only through a translation, which the closure at phi = pi
does not see). With the first integral ``th'^2 / 2 = P (sin th0 - sin th)`` and ``th``
decreasing from ``th0`` to ``-beta``, ``beta = atan(mu)``, the two end conditions read

    J(th0) = int_{-beta}^{th0} sin t dt / sqrt(sin th0 - sin t) = 0,
    P_e = I(th0)^2 / 2,  I(th0) = int_{-beta}^{th0} dt / sqrt(sin th0 - sin t),

one root in ``th0`` (``t = th0 - v^2`` removes the endpoint singularity; Gauss-Legendre
quadrature). For small mu, ``P_e = 3 mu`` (``th = th0 - P sigma^2/2`` with ``th0 = P/6``);
``P_e = 1.0171`` at mu = 0.35 (f0_e = 5.297e-5 at xi = 1/12, ell = 40), 2.445 at mu = 1, and
it tends to 5.39 as mu grows. The point branch of the collocated regime reaches ``s_a = ell``
at the same load to 2e-8 (``tests/test_input_and_failure.py``).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

__all__ = ["point_branch_end", "small_load_edge", "refused_below", "edge_sentence", "EDGE_MU_MAX", "EDGE_SHARE"]

#: Gauss-Legendre nodes of :func:`_integrals`.
QUADRATURE_NODES = 80


@lru_cache(maxsize=None)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes (ascending) and weights of n-point Gauss-Legendre quadrature on [-1, 1].

    Each node is a root of the Legendre polynomial ``P_n``, found by Newton's method from
    ``cos(pi (i + 3/4) / (n + 1/2))``, with ``P_n`` and ``P_n' = n (x P_n - P_{n-1}) / (x^2 - 1)`` from
    Bonnet's recurrence ``k P_k = (2k - 1) x P_{k-1} - (k - 1) P_{k-2}``; the weights are
    ``2 / ((1 - x^2) P_n'(x)^2)``. At n = 80 these are ``numpy.polynomial.legendre.leggauss``'s to
    4e-16 (nodes) and 2e-15 (weights). No LAPACK call: leggauss's eigenvalue problem, run at import,
    cost 6 to 9 ms of a process's first solve, and an 80 x 80 ``eigh`` in its place took 129 ms once
    on a busy machine (OpenBLAS's threads waiting for a core).
    """
    x = np.cos(np.pi * (np.arange(n) + 0.75) / (n + 0.5))
    for _ in range(20):  # (4 steps from this start at n = 80: 1.9e-5, 3.5e-7, 1.4e-10, 6e-17)
        p, dp = _legendre(x, n)
        step = p / dp
        x = x - step
        if np.max(np.abs(step)) <= 1e-15:
            break
    _, dp = _legendre(x, n)  # P_n' at the converged nodes
    return x[::-1].copy(), (2.0 / ((1.0 - x * x) * dp * dp))[::-1].copy()


def _legendre(x: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``P_n(x)`` and ``P_n'(x)`` by Bonnet's recurrence (x off +-1)."""
    p0, p1 = np.ones_like(x), x.copy()
    for k in range(2, n + 1):
        p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
    return p1, (n * (x * p1 - p0) / (x * x - 1) if n > 1 else np.ones_like(x))

#: Largest mu at which :func:`small_load_edge` is used for a refusal before any solve: up to it
#: the transition force f0* was measured above half its long-arm static value ``xi / (2 R^2)``
#: (0.51 of it at mu = 3, d = 5, ell = 40; 0.52 on the shortest rod the rule below allows,
#: ``ell = R sqrt(20 P_e)``, at d = 0.5, 5 and 50), so an edge below a tenth of that value is
#: below f0* too (0.19 of it there), where the arc is not admissible either.
EDGE_MU_MAX = 3.0

#: A load is refused before any solve when it lies below this share of the edge load: the
#: collocated point branch reaches ``s_a = ell`` within 2e-8 of the edge (default mesh), so a load
#: 1e-6 below it is below the discrete edge too; the loads nearer it are left to the full search.
EDGE_SHARE = 1 - 1e-6


def _integrals(th0: float, beta: float) -> tuple[float, float]:
    """``I(th0)`` and ``J(th0)`` of the module's docstring, by Gauss-Legendre in ``v``, ``t = th0 - v^2``."""
    X, W = gauss_legendre(QUADRATURE_NODES)
    V = math.sqrt(th0 + beta)
    v = 0.5 * V * (X + 1)
    w = 0.5 * V * W
    t = th0 - v * v
    g = 2 * v / np.sqrt(np.sin(th0) - np.sin(t))  # (the nodes stay off v = 0)
    return float(w @ g), float(w @ (g * np.sin(t)))


@lru_cache(maxsize=256)
def point_branch_end(mu: float) -> float:
    """``P_e(mu) = f0_e ell^2 / xi``: the load at which the sliding point branch's contact reaches
    the driving end (phi = pi, inextensible rod); see the module's docstring.

    Parameters
    ----------
    mu : float
        Friction coefficient, > 0.

    Returns
    -------
    float
    """
    if not mu > 0:
        raise ValueError(f"mu must be > 0, got {mu}")
    beta = math.atan(mu)
    lo, hi = 0.0, math.pi / 2 - 1e-9  # J < 0 at th0 -> 0 (sin t < 0 on (-beta, 0)), > 0 near pi/2
    for _ in range(2000):  # bisection to round-off: J is smooth and changes sign once
        mid = 0.5 * (lo + hi)
        if _integrals(mid, beta)[1] < 0:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * hi:
            break
    return 0.5 * _integrals(0.5 * (lo + hi), beta)[0] ** 2


def small_load_edge(scene) -> float | None:
    """The load below which ``scene`` has no admissible equilibrium, known without a solve, or None.

    ``P_e(mu) xi / ell^2`` (:func:`point_branch_end`), given only where it is an edge of the
    whole model: a sliding scene (``0 < mu <=`` :data:`EDGE_MU_MAX`) with its load lines straight
    down (phi = pi, where the edge does not depend on the cylinder), and an edge below a tenth of
    the long-arm f0* ``xi / (2 R^2)``, so that the arc is not admissible there either. For the
    extensible rod the end's deformed length is within ``ell (1 +- f0)`` (the loaded arm's tension
    is at most f0): the edge given is the smaller, ``P_e xi / (ell (1 + f0))^2``.
    """
    if not (0 < scene.mu <= EDGE_MU_MAX) or abs(scene.phi - math.pi) > 1e-12:
        return None
    ell = scene.ell * (1 + scene.f0) if scene.extensible else scene.ell
    edge = point_branch_end(float(scene.mu)) * scene.xi / ell ** 2
    if edge > 0.1 * scene.xi / (2 * scene.R ** 2):
        return None
    return edge


def refused_below(scene) -> float | None:
    """The small-load edge of ``scene`` when its load lies below :data:`EDGE_SHARE` of it, else None.

    A load there is refused before any solve, by :func:`capstan_ocp.solve` and by a one-pulley
    route with parallel load lines alike; loads nearer the edge are left to the search.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    float or None
        :func:`small_load_edge` of the scene, where the scene is to be refused.
    """
    edge = small_load_edge(scene)
    return edge if edge is not None and scene.f0 < EDGE_SHARE * edge else None


def edge_sentence(edge: float) -> str:
    """The words of a refusal below the small-load edge ``edge``: what happens to the rod there."""
    return f"the load is below {edge:.4g}, where the sliding point contact reaches the driving end of the rod"
