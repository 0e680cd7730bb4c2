"""How the drive with bending's system is built (capstan_ocp.drive_bending_nlp): the Jacobian with its
dense rows apart is CasADi's own, and one NLP serves every drive of a topology and mesh, its numbers
(the mesh widths among them) parameters, with the answers of an NLP built for that drive alone."""
from __future__ import annotations

import casadi as ca
import numpy as np

import capstan_ocp as co
from capstan_ocp import drive_bending_nlp as dn
from capstan_ocp.drive_bending import solve_drive


def two_pulley(**kw):
    return co.BeltDrive([co.Pulley((0.0, 0.0), 100.0, 0.3), co.Pulley((400.0, 0.0), 200.0, 0.3, torque=1e-2)],
                        **kw)


def test_the_split_jacobian_is_casadis_jacobian_on_a_dense_row():
    """A chain with two dense rows (a sum over every unknown, and one of its squares) among sparse
    ones, in a shuffled row order: the same sparsity and the same entries as ``ca.jacobian``."""
    x = ca.SX.sym("x", 150)
    p = ca.SX.sym("p")
    rows = [ca.sin(x[k]) * x[k + 1] - p * x[k] ** 2 for k in range(149)]
    rows.insert(40, ca.sum1(ca.exp(-p * x)))
    rows.insert(100, ca.sum1(x ** 2) - p)
    g = ca.vertcat(*rows)
    J, ref = dn.split_jacobian(g, x), ca.jacobian(g, x)
    assert J.sparsity() == ref.sparsity()
    f = ca.Function("f", [x, p], [J - ref])
    rng = np.random.default_rng(3)
    assert float(np.max(np.abs(np.asarray(f(rng.normal(size=150), 0.7))))) < 1e-13


def test_the_loops_split_jacobian_is_casadis_on_its_system():
    """On the loop's own system (two pulleys, mesh 8), at a point off any solution: its length row is
    dense, and the split Jacobian has ``ca.jacobian``'s sparsity and entries."""
    st = dn.Structure((1.0, 1.0), (-1, 1), (0.0, 2 * np.pi), (tuple(np.full(8, 1 / 8)),) * 2, 8, 0,
                      ("arc", "arc"))
    nlp = dn.LoopNLP(st)
    g = nlp.g_full
    assert np.max(np.diff(np.asarray(ca.jacobian_sparsity(g, nlp.w).T.colind()))) > dn.DENSE_ROW
    J, ref = dn.split_jacobian(g, nlp.w), ca.jacobian(g, nlp.w)
    assert J.sparsity() == ref.sparsity()
    rng = np.random.default_rng(5)
    names = list(nlp.param_names)
    p = np.concatenate([rng.uniform(0.5, 1.5, len(names)), np.full(16, 1 / 8)])
    p[names.index("w2")] = 0.0
    a, b = (np.asarray(m.nonzeros()) for m in ca.Function("f", [nlp.w, nlp.p], [J, ref])(
        rng.normal(size=nlp.w.numel()), p))
    assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))


def test_one_nlp_per_topology_and_mesh_with_the_answers_of_its_own():
    """Two drives of one topology at other pretensions (their span widths differ, the elastica length
    being sqrt(xi / T0)) share one NLP, and each answer is the one solved with the cache emptied first."""
    a, b = two_pulley(pretension=1e-3), two_pulley(pretension=2e-3)
    dn._CACHE.clear()
    sa = solve_drive(a, xi=1 / 12, mesh=16, limit=False)
    sb = solve_drive(b, xi=1 / 12, mesh=16, limit=False)
    assert len(dn._CACHE) == 1
    dn._CACHE.clear()
    alone = solve_drive(b, xi=1 / 12, mesh=16, limit=False)
    assert len(dn._CACHE) == 1
    assert sa.tensions[0] != sb.tensions[0]
    np.testing.assert_allclose(sb.tensions, alone.tensions, rtol=0, atol=1e-15)
    for x, y in zip(sb.contacts, alone.contacts):
        assert abs(x.slip - y.slip) <= 1e-12 and abs(x.adhesion - y.adhesion) <= 1e-12
    np.testing.assert_allclose(sb.speed_ratio, alone.speed_ratio, rtol=0, atol=1e-15)
