"""The collocation scheme: exactness, mesh grading, and the observed order of accuracy."""
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.collocation import graded_widths, nodes, tableau
from capstan_ocp.reference import reference


@pytest.mark.parametrize("K", [1, 2, 3, 6])
def test_derivative_matrix_is_exact_for_polynomials(K):
    tab = tableau(K)
    assert tab.tau[0] == 0 and tab.tau[-1] == 1 and len(tab.tau) == K + 1
    for q in range(K + 1):
        assert np.allclose((tab.tau ** q) @ tab.C, q * tab.tau[1:] ** max(q - 1, 0) if q else 0, atol=1e-11)


def test_radau_points_are_the_right_radau_nodes():
    """K = 1: 1; K = 2: (1/3, 1); K = 3: (4 -+ sqrt 6)/10, 1, to 1e-15; and for K up to 10 roots of
    P_K(2t - 1) - P_(K-1)(2t - 1), the polynomial (by Bonnet's recurrence) below 1e-13 at each,
    ascending in (0, 1], the last exactly 1."""
    assert tableau(1).tau.tolist() == [0.0, 1.0]
    np.testing.assert_allclose(tableau(2).tau[1:], [1 / 3, 1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(tableau(3).tau[1:], [(4 - np.sqrt(6)) / 10, (4 + np.sqrt(6)) / 10, 1],
                               rtol=0, atol=1e-15)
    for K in range(1, 11):
        t = tableau(K).tau[1:]
        x = 2 * t - 1
        p = [np.ones_like(x), x]
        for k in range(2, K + 1):
            p.append(((2 * k - 1) * x * p[k - 1] - (k - 1) * p[k - 2]) / k)
        assert t[-1] == 1.0 and np.all(np.diff(t) > 0) and t[0] > 0
        assert np.max(np.abs(p[K] - p[K - 1])) < 1e-13, K


def test_graded_widths():
    w = graded_widths(10, 1e-3, "start")
    assert np.isclose(w.sum(), 1) and np.isclose(w[0], 1e-3, rtol=1e-6) and np.all(np.diff(w) > 0)
    assert np.allclose(graded_widths(10, 1e-3, "end"), w[::-1])
    assert np.allclose(graded_widths(8, 0.5), 1 / 8)
    # Refinement splits every interval of the same map in two: the meshes are nested.
    fine = graded_widths(20, 1e-3)
    assert np.allclose(fine[0::2] + fine[1::2], w, rtol=1e-12)
    x = nodes(w, 3)
    assert x[0] == 0 and x[-1] == 1 and np.all(np.diff(x) > 0) and len(x) == 31


@pytest.mark.parametrize("K", [2, 3])
def test_observed_order_is_2K_minus_1(K):
    """Radau IIA with K points has order 2K - 1 at the mesh points: halving every interval
    divides the error in fl/f0 by about 2^(2K-1)."""
    ref = reference(2e-2, 5.0, 0.35, "arc")
    errs = []
    for n in (8, 16, 32):
        sol = co.solve_regime(co.Scene(2e-2, 5.0, 0.35), "arc", mesh=co.Mesh(n, n, K))
        errs.append(abs(sol.ratio / ref.ratio - 1))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(orders - (2 * K - 1)) < 0.3), orders


@pytest.mark.parametrize("K", [2, 3, 5])
def test_resampling_reads_the_nodes_as_the_collocation_polynomial(K):
    """interp_columns with the degree: on each interval the columns are the degree-K polynomial through
    its K + 1 nodes, so a continuous piecewise polynomial of degree K on the old intervals (as the
    collocation solution is) is carried to any new nodes exactly (to rounding), where the
    piecewise-linear read errs at second order in the spacing."""
    from capstan_ocp.layout import interp_columns
    old, new = nodes(graded_widths(6, 0.02), K), nodes(graded_widths(9, 0.05, "end"), K)
    ends = old[::K]
    rng = np.random.default_rng(K)
    coef, jumps = rng.normal(size=K + 1), rng.normal(size=5)

    def f(x):  # a polynomial, plus a new (x - e_j)^K at each inner end e_j: degree K on each interval
        return np.polyval(coef, x) + sum(c * np.maximum(x - e, 0.0) ** K for c, e in zip(jumps, ends[1:-1]))

    A = np.vstack([f(old), 2 * f(old)])
    out = interp_columns(A, old, new, K)
    assert np.allclose(out[0], f(new), atol=1e-11) and np.allclose(out[1], 2 * f(new), atol=1e-11)
    linear = interp_columns(A, old, new)
    assert np.max(np.abs(linear[0] - f(new))) > 1e3 * np.max(np.abs(out[0] - f(new)))
    assert interp_columns(A, old, old, K) is A  # the same nodes: nothing to do


def test_a_stack_of_unknown_vectors_is_resampled_as_each_vector_alone():
    """Unknowns.resample carries a (k, size) stack in one interpolation per phase: each row equals the
    row resampled alone, with either read, and the scalar blocks are copied."""
    from capstan_ocp.assembler import route_problem
    s = co.solve(0.02, 5.0, 0.35)
    u = route_problem(s.nlp_regime, s.mesh, False, s.extensible).unknowns
    sigma = [nodes(graded_widths(s.mesh.intervals(ph), 0.03), s.mesh.degree) for ph in s.nlp_regime.phases]
    stack = np.vstack([s.w, 1.5 * s.w + 0.1])
    for poly in (True, False):
        both = u.resample(u, stack, s.sigma, sigma, polynomial=poly)
        for row, w in zip(both, stack):
            assert np.array_equal(row, u.resample(u, w, s.sigma, sigma, polynomial=poly))
    scalar = [b for b in u.blocks if b.phase is None]
    assert all(np.array_equal(both[:, b.start:b.start + b.size], stack[:, b.start:b.start + b.size]) for b in scalar)
