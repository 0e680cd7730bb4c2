"""The sparse LU of a Newton step (capstan_ocp.sparse_lu): J x = b against a dense solve, its
refactorisation on old pivots and the fresh factorisation where they fail, a singular J, and
Newton's method and a sweep with it against CasADi's QR."""
import shutil

import casadi as ca
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp import assembler, compiled, newton, sparse_lu
from capstan_ocp.assembler import NEWTON_OPTIONS, route_problem
from capstan_ocp.compiled import CACHE_ENV
from capstan_ocp.newton import Newton

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="no gcc: the LU is compiled")


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    """The compiled library, built into a fresh cache (about a second)."""
    mp = pytest.MonkeyPatch()
    mp.setenv(CACHE_ENV, str(tmp_path_factory.mktemp("lu_cache")))
    mp.setattr(compiled, "_c_libraries", {})
    try:
        yield sparse_lu.lu_library()
    finally:
        mp.undo()


@pytest.fixture(scope="module")
def jacobians():
    """Newton objects of the point and arc regimes of d = 5, mu = 0.35, on the default mesh, each at a
    solution of its own (from a sweep along f0): (problem, solution) pairs."""
    r = co.sweep(np.geomspace(1e-4, 1e-1, 40), 5.0, 0.35, error=False)
    out = {}
    for sol in r.solutions:
        out.setdefault(sol.regime, (route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible), sol))
    assert set(out) == {"point", "arc"}
    return out


def _lu_of(sp: ca.Sparsity, values: np.ndarray, lib):
    n = sp.size1()
    rhs, out = np.zeros(n), np.zeros(n)
    return sparse_lu.SparseLU(sp, values, rhs, out, lib), rhs, out


@pytest.mark.parametrize("regime", ["point", "arc"])
def test_solves_the_newton_step_as_a_dense_solve_does(lib, jacobians, regime):
    """J x = b for the Jacobian at a solution, factorised, then refactorised on a J perturbed by 1%
    in every entry (a later step's): both to 1e-12 of numpy's dense solve, the fill below the QR's."""
    prob, sol = jacobians[regime]
    nt = Newton(prob.w, prob.p, prob.g, 1e-13, 1e-15, 12, factorization="qr")
    nt.x[:], nt.p[:] = sol.w, sol.params
    nt._gj.call()
    sp = ca.jacobian(prob.g, prob.w).sparsity()
    values = nt._jnz.copy()
    lu, rhs, out = _lu_of(sp, values, lib)
    rng = np.random.default_rng(1)
    for step in range(2):
        rhs[:] = rng.standard_normal(sp.size1())
        assert lu.solve()
        J = np.array(ca.DM(sp, values))
        ref = np.linalg.solve(J, rhs)
        assert np.max(np.abs(out - ref)) <= 1e-12 * np.max(np.abs(ref)), step
        values *= 1.0 + 1e-2 * rng.standard_normal(values.size)
    assert lu.counts == {"factor": 1, "refactor": 1}
    V, R = sp.qr_sparse(True)[:2]
    assert lu.Lp[-1] + lu.Up[-1] < V.nnz() + R.nnz()


def test_a_pivot_gone_small_is_factorised_afresh(lib):
    """[[2, 1], [1, 3]] pivots on its first row; made [[1e-9, 1], [1, 3]], that pivot is 1e-9 of
    its column (below REFACTOR_TOL), so the solve factorises afresh on the other row: still exact."""
    sp = ca.Sparsity.dense(2, 2)
    values = np.array([2.0, 1.0, 1.0, 3.0])  # (column-major)
    lu, rhs, out = _lu_of(sp, values, lib)
    rhs[:] = [1.0, 2.0]
    assert lu.solve() and np.allclose(out, np.linalg.solve([[2, 1], [1, 3]], [1, 2]), rtol=1e-15)
    values[:] = [1e-9, 1.0, 1.0, 3.0]
    assert lu.solve()
    assert lu.counts == {"factor": 2, "refactor": 1}
    assert np.max(np.abs(out - np.linalg.solve([[1e-9, 1], [1, 3]], [1, 2]))) <= 1e-15
    values[:] = [1e-9, 1.1, 1.0, 3.0]  # (the new pivots hold: a refactorisation only)
    assert lu.solve() and lu.counts == {"factor": 2, "refactor": 2}
    assert np.max(np.abs(out - np.linalg.solve([[1e-9, 1], [1.1, 3]], [1, 2]))) <= 1e-15


def test_a_singular_matrix_is_reported_and_its_output_left_alone(lib):
    sp = ca.Sparsity.dense(2, 2)
    values = np.array([1.0, 2.0, 2.0, 4.0])
    lu, rhs, out = _lu_of(sp, values, lib)
    rhs[:], out[:] = [1.0, 1.0], 7.0
    assert not lu.solve() and np.all(out == 7.0)


def test_newton_with_the_lu_takes_the_qr_iterates_to_round_off(lib, jacobians):
    """From the last solution of the arc along the line (a warm start), both linear solves take the
    same number of steps to the same root (1e-12 in the scaled unknowns)."""
    prob, sol = jacobians["arc"]
    start = sol.w * (1 + 1e-3 * np.cos(np.arange(sol.w.size)))
    runs = {}
    for how in ("qr", "lu"):
        nt = Newton(prob.w, prob.p, prob.g, NEWTON_OPTIONS["abstol"], NEWTON_OPTIONS["abstolStep"],
                    NEWTON_OPTIONS["max_iter"], factorization=how)
        assert (nt.lu is not None) == (how == "lu")
        runs[how] = (nt.solve(start, sol.params)[0], dict(nt.stats))
    (wq, sq), (wl, sl) = runs["qr"], runs["lu"]
    assert sq == sl and sq["return_status"] == "converged_abstol", (sq, sl)
    assert np.max(np.abs(wl - wq)) <= 1e-12


def test_newton_refuses_an_unknown_factorization(jacobians):
    prob, _ = jacobians["arc"]
    with pytest.raises(ValueError, match="factorization must be 'qr' or 'lu'"):
        Newton(prob.w, prob.p, prob.g, 1e-13, 1e-15, 12, factorization="cholesky")


def test_a_sweep_with_the_lu_is_the_sweep_with_the_qr(lib, monkeypatch):
    """Fig. 15's d = 5 line with every Newton step on the LU (as under CAPSTAN_OCP_COMPILE=1, without
    compiling the evaluations): every fl/f0 within 1e-12 of the QR's, every regime the same."""
    F = np.geomspace(1e-4, 1e-1, 40)
    qr = co.sweep(F, 5.0, 0.35, error=False)
    monkeypatch.setattr(newton, "enabled", lambda: True)  # (the factorisation's default only)
    assembler._cached_route.cache_clear()  # (problems built afresh, their Newton objects with the LU)
    try:
        lu = co.sweep(F, 5.0, 0.35, error=False)
        prob = route_problem(lu.solutions[-1].nlp_regime, lu.solutions[-1].mesh)
        assert prob.newton_loop.lu is not None and prob.newton_loop.lu.counts["refactor"] > 0
    finally:
        assembler._cached_route.cache_clear()
    assert [s.regime for s in lu.solutions] == [s.regime for s in qr.solutions]
    a, b = (np.array([s.ratio for s in r.solutions]) for r in (qr, lu))
    assert np.max(np.abs(b / a - 1)) <= 1e-12


def test_without_a_compiler_newton_keeps_the_qr_and_says_why(monkeypatch, tmp_path, jacobians):
    """An empty cache and no working compiler: no LU (a CompileWarning, once), no kernels, and
    Newton's method on CasADi's QR as without compiled evaluation."""
    import warnings

    from capstan_ocp import kernels

    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    monkeypatch.setenv("CC", "false")
    monkeypatch.setenv(compiled.ENV, "1")
    monkeypatch.setattr(compiled, "_c_libraries", {})
    monkeypatch.setattr(compiled, "_warned", set())
    monkeypatch.setattr(compiled, "_failed", set())
    monkeypatch.setattr(kernels, "_state", {})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert sparse_lu.lu_library() is None and kernels.kernels() is None
        prob, _ = jacobians["arc"]
        monkeypatch.setattr(newton, "compiled", lambda f: f)  # (the evaluations: not what is tested here)
        nt = Newton(prob.w, prob.p, prob.g, 1e-13, 1e-15, 12)
    assert nt.lu is None
    said = [str(w.message) for w in caught if issubclass(w.category, compiled.CompileWarning)]
    assert len(said) == 1 and "compiling sparse_lu failed" in said[0], said
    # The compiler failed once: the kernels are not generated, nor announced, for it again.
    assert sum(issubclass(w.category, compiled.CompileNotice) for w in caught) == 1, caught


def test_norm_inf_is_numpys(lib):
    """sparse_lu.c's norm_inf, the Newton step's norms beside the LU: numpy's fmax reduction of |x|
    (NaN entries skipped, 0 where all are NaN), to the bit."""
    from capstan_ocp.newton import _norm_inf

    rng = np.random.default_rng(5)
    cases = [rng.standard_normal(n) * 10.0 ** rng.integers(-300, 300) for n in (1, 2, 7, 656)]
    cases += [np.array([np.nan]), np.array([np.nan, -3.0, np.nan]), np.array([-0.0, 0.0]),
              np.array([1.0, -np.inf, np.nan]), np.array([5e-324, -5e-324])]
    for x in cases:
        x = np.ascontiguousarray(x)
        assert lib.norm_inf(x.size, x.ctypes.data) == _norm_inf(x)
