"""Benchmark: one warm sweep point (arc regime, default mesh), part by part, the 0.6 Newton beside the new.

The point: the d = 5, mu = 0.35 line of Fig. 15 (100 loads from 1e-4 to 0.1), load 80 solved from
load 79, as ``sweep`` solved it up to issue 24's one stepper (``solve_regime(..., guess=neighbour,
method="auto")``; since, a sweep steps with the route's ``route_sweeps.follow_route``). Every row is
timed in turns with the others, round after round (a machine whose speed drifts biases none), and
reported as the median over the rounds of the median of a batch of calls; both the wall clock
(``perf_counter``) and the process's CPU time (``process_time``, which a busy machine's waits do
not inflate) are given. The parts:

* the whole point: ``solve_regime`` warm, with the new Newton and with CasADi's ``fast_newton``
  (the 0.6 path, ``Problem.solve(..., "fast_newton")``);
* its start (``regime_solve._start``: the lengths, the graded widths, resampling the neighbour);
* Newton: new and old, and inside the new one each call: the residual with the Jacobian's
  nonzeros (one SX function through buffers), the QR factorisation and solve (CasADi's ``"qr"``
  Linsol through buffers), the output function (the last check and the solution's values);
* the solution's construction (``finish_solution``), and in it the self-contact margin;
* what else was tried for the linear solve: the other CasADi Linsol plugins, and SciPy's SuperLU
  (``splu``), each factorising and solving the same Jacobian.

Run: ``python bench/bench_newton_step.py [--rounds 15] [--batch 20]``; with ``--landings``, only where Newton
steps land by the residual they start from (what sizes ``capstan_ocp.newton.PREDICT_CONVERGED``).
"""
from __future__ import annotations

import argparse
import statistics
import time
from contextlib import contextmanager

import casadi as ca
import numpy as np

import capstan_ocp as co
from capstan_ocp import regime_solve as S
from capstan_ocp.assembler import Problem, _Evaluator, problem
from capstan_ocp.margins import centre_line, self_contact_margin

F0S = np.geomspace(1e-4, 1e-1, 100)


def _setup():
    # The step between two neighbouring loads of the arc regime on the cylinder's NLP (the same
    # phases and joints as the one-pulley route's, solve_regime's own result type)
    prev = S.solve_regime(co.Scene(F0S[79], 5.0, 0.35), "arc")
    sol = S.solve_regime(co.Scene(F0S[80], 5.0, 0.35), "arc", guess=prev, method="auto")
    assert prev.regime == sol.regime == "arc" and sol.stats["method"] == "newton"
    prob = problem(sol.regime_name, co.Mesh())
    tilts = S._tilts(sol.scene, None, prob.regime)
    w0, params, sigma, widths = S._start(prob, sol.scene, prev, tilts)
    return prev, sol.scene, prob, tilts, w0, params, sigma, widths


@contextmanager
def old_newton():
    """Within: every Newton solve is CasADi's fast_newton (the 0.6 path) instead of the new loop."""
    solve = Problem.solve

    def old(self, params, w0, method="ipopt"):
        return solve(self, params, w0, "fast_newton" if method == "newton" else method)
    Problem.solve = old
    try:
        yield
    finally:
        Problem.solve = solve


def rows_of(prev, scene, prob, tilts, w0, params, sigma, widths) -> dict:
    w, st, values = prob.solve(params, w0, "newton")
    nl = prob.newton_loop
    nl.solve(w0, params)  # leaves the buffers at the last iterate
    regime, mesh = prob.regime, prob.mesh
    cut = scene.ell - float(params[S.SCALAR_PARAMS.index("ell")])

    def point_old():
        with old_newton():
            return S.solve_regime(scene, "arc", guess=prev, method="auto")

    rows = {
        "warm point, solve_regime, new Newton": lambda: S.solve_regime(scene, "arc", guess=prev, method="auto"),
        "warm point, solve_regime, 0.6 Newton (fast_newton)": point_old,
        "  start (_start)": lambda: S._start(prob, scene, prev, tilts),
        "  Newton, new (Problem.solve 'newton')": lambda: prob.solve(params, w0, "newton"),
        "  Newton, 0.6 (Problem.solve 'fast_newton')": lambda: prob.solve(params, w0, "fast_newton"),
        "    residual + Jacobian nonzeros (one SX call, buffers)": nl._gj.call,
        "    QR factorisation + solve (CasADi 'qr', buffers)": nl._qr.call,
        "    output function (last check, solution values)": lambda: prob.evaluate(w, params),
        "  finish_solution": lambda: S.finish_solution(prob, scene, w, params, sigma, widths, st, tilts, values),
        "    self-contact margin": lambda: self_contact_margin(*centre_line(regime, scene, values, sigma,
                                                                           mesh.degree, cut)),
    }
    return rows, (w, st)


def linear_solvers(prob, w0, params) -> dict:
    """Factorisation + solve of the Jacobian at w0 by each way tried: callables, and their residuals."""
    jac = ca.jacobian(prob.g, prob.w)
    sp = jac.sparsity()
    out = np.asarray(ca.Function("gj", [prob.w, prob.p], [ca.vertcat(prob.g, jac.nz[:])])(w0, params)).ravel()
    g, jnz = out[:prob.n_eq], out[prob.n_eq:]
    a, b = ca.MX.sym("J", sp), ca.MX.sym("G", prob.n_eq)
    rows, check = {}, {}
    colind, row = np.array(sp.colind()), np.array(sp.row())
    dense = np.zeros(sp.shape)
    dense[row, np.repeat(np.arange(sp.shape[1]), np.diff(colind))] = jnz
    for plugin in ("qr", "csparse", "lapacklu", "ldl", "ma27", "lsqr"):
        try:
            ev = _Evaluator(ca.Function(f"ls_{plugin}", [a, b], [ca.solve(a, b, plugin)]))
            x = ev(jnz, g)
        except RuntimeError as exc:
            rows[f"CasADi Linsol '{plugin}'"] = str(exc).strip().splitlines()[-1][:90]
            continue
        rows[f"CasADi Linsol '{plugin}'"] = (lambda ev=ev: ev(jnz, g))
        check[f"CasADi Linsol '{plugin}'"] = float(np.max(np.abs(dense @ x - g)))
    try:
        import scipy.sparse as sps
        from scipy.sparse.linalg import splu
    except ImportError:
        return rows, check
    J = sps.csc_matrix((jnz, row, colind), shape=sp.shape)
    for spec in ("COLAMD", "MMD_ATA", "NATURAL"):
        key = f"SciPy splu (permc_spec={spec}) + solve"
        rows[key] = (lambda spec=spec: splu(J, permc_spec=spec).solve(g))
        check[key] = float(np.max(np.abs(dense @ splu(J, permc_spec=spec).solve(g) - g)))
    lu = splu(J)
    rows["SciPy: the solve alone, factors reused"] = (lambda: lu.solve(g))
    rows["numpy dense solve (LAPACK gesv)"] = (lambda: np.linalg.solve(dense, g))
    check["numpy dense solve (LAPACK gesv)"] = float(np.max(np.abs(dense @ np.linalg.solve(dense, g) - g)))
    return rows, check


def chord(prob, w0, params) -> tuple[list, list, dict]:
    """Measured, not used: Newton's residuals against those of the chord method (the Jacobian at w0
    factorised once, reused by every step), and what a chord step costs: the residual alone, and a
    solve with the factorisation cached (CasADi's ``"qr"`` Linsol with ``cache``)."""
    n = prob.n_eq
    jac = ca.jacobian(prob.g, prob.w)
    gj = _Evaluator(ca.Function("gj", [prob.w, prob.p], [ca.vertcat(prob.g, jac.nz[:])]))
    g_only = _Evaluator(ca.Function("g", [prob.w, prob.p], [prob.g]))
    a, b = ca.MX.sym("J", jac.sparsity()), ca.MX.sym("G", n)
    cached = _Evaluator(ca.Function("qr_cached", [a, b], [ca.solve(a, b, "qr", {"cache": 1})]))
    seqs = []
    for reuse in (False, True):
        x, seq, jnz = w0.copy(), [], None
        for _ in range(20):
            out = gj(x, params)
            seq.append(float(np.max(np.abs(out[:n]))))
            if seq[-1] <= 1e-13:
                break
            jnz = out[n:] if jnz is None or not reuse else jnz
            x = x - cached(jnz, out[:n])
        seqs.append(seq)
    out = gj(w0, params)
    jnz, g = out[n:], out[:n]
    costs = timed({"residual alone (SX call, buffers)": lambda: g_only(w0, params),
                   "solve with the factorisation cached": lambda: cached(jnz, g)}, 9, 20)
    return seqs[0], seqs[1], costs


def landings() -> list:
    """Where a Newton step lands, by the residual it starts from: over every step of two sweeps
    (d = 1 and 5, mu = 0.35, 100 loads, with the error estimates), four lines of the design map's
    kind (d = 1, 2, 5, 20, 250 loads to 0.3, without), and 12 cold solves, the pairs (residual
    before, residual after), recorded by running every solve's Newton once more without the output
    function's check. It sizes PREDICT_CONVERGED."""
    import warnings

    from capstan_ocp.newton import Newton, _norm_inf

    pairs, solve = [], Newton.solve

    def recorded(self, w0, params, finish=None):
        seq, call = [], self._gj.call

        def counting():
            call()
            seq.append(_norm_inf(self.g))
        self._gj.call = counting
        try:
            solve(self, w0, params)
        finally:
            self._gj.call = call
        pairs.extend(zip(seq[:-1], seq[1:]))
        return solve(self, w0, params, finish)

    Newton.solve = recorded
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for d in (1.0, 5.0):
                co.sweep(F0S, d, 0.35, error=True)
            for d in (1.0, 2.0, 5.0, 20.0):
                co.sweep(np.geomspace(1e-4, 0.3, 250), d, 0.35, error=False)
            for f in np.geomspace(1e-4, 0.5, 12):
                co.solve(f, 5.0, 0.35)
    finally:
        Newton.solve = solve
    return pairs


def condensing_primitives() -> dict:
    """Measured, not built: what the numpy primitives of condensing each interval's collocation stages
    would cost at this regime's sizes (2 arms x 16 intervals, 4 states, degree 5: a 20 x 20 block per
    interval with the end knot, ~9 columns besides). Random data of those shapes."""
    rng = np.random.default_rng(0)
    jnz = rng.standard_normal(5245)
    idx = rng.integers(0, jnz.size, size=(32, 20, 29))
    blocks = np.empty((32, 20, 29))
    a = rng.standard_normal((32, 20, 20)) + 5 * np.eye(20)
    b = rng.standard_normal((32, 20, 10))
    return {"gather the 32 interval blocks from the nonzeros (np.take)": lambda: np.take(jnz, idx, out=blocks),
            "batched solve of the 32 blocks, 10 right-hand sides (np.linalg.solve)": lambda: np.linalg.solve(a, b)}


def timed(rows: dict, rounds: int, batch: int) -> dict:
    """Median over rounds of each row's per-call median in a batch, wall and CPU, the rows taken in turns."""
    wall = {k: [] for k in rows}
    cpu = {k: [] for k in rows}
    for f in rows.values():
        f()
    for _ in range(rounds):
        for k, f in rows.items():
            tw, tc = [], []
            for _ in range(batch):
                w0, c0 = time.perf_counter(), time.process_time()
                f()
                tc.append(time.process_time() - c0)
                tw.append(time.perf_counter() - w0)
            wall[k].append(statistics.median(tw))
            cpu[k].append(statistics.median(tc))
    return {k: (1e6 * statistics.median(wall[k]), 1e6 * statistics.median(cpu[k])) for k in rows}


def main(rounds: int = 15, batch: int = 20, landing: bool = False):
    if landing:
        pairs = np.array(landings())
        print(f"Where a Newton step lands ({len(pairs)} steps of 6 sweeps and 12 cold solves)")
        print("| residual before the step | steps | landed at or below 1e-13 |")
        print("|---|---|---|")
        edges = [0.0, 1e-9, 1e-8, 1e-7, 3e-7, 1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 1e-3, np.inf]
        for lo, hi in zip(edges[:-1], edges[1:]):
            m = (pairs[:, 0] > lo) & (pairs[:, 0] <= hi)
            if m.any():
                print(f"| ({lo:.0e}, {hi:.0e}] | {int(m.sum())} | {(pairs[m, 1] <= 1e-13).mean():.0%} |")
        return
    setup = _setup()
    prob, w0, params = setup[2], setup[4], setup[5]
    jac_nnz = ca.jacobian(prob.g, prob.w).nnz()
    print(f"Warm sweep point: arc regime, default mesh, {prob.n_eq} unknowns, {jac_nnz} Jacobian nonzeros")
    rows, (w, st) = rows_of(*setup)
    w_old, st_old, _ = prob.solve(params, w0, "fast_newton")
    nl = prob.newton_loop
    prob.solve(params, w0, "newton")
    print(f"Newton: {st['status']}, {st['iterations']} steps ({nl.stats['factorizations']} factorisations), "
          f"residual {st['residual']:.1e}; fast_newton: {st_old['status']}, {st_old['iterations']} steps; "
          f"max |w_new - w_0.6| = {np.max(np.abs(w - w_old)):.1e}")
    print(f"\nMedians of {rounds} rounds x {batch} calls, rows in turns")
    print("| part | wall (us) | CPU (us) |")
    print("|---|---|---|")
    for k, (tw, tc) in timed(rows, rounds, batch).items():
        print(f"| {k} | {tw:.0f} | {tc:.0f} |")
    newton_seq, chord_seq, costs = chord(prob, w0, params)
    print("\nMeasured, not used: the chord method (the first Jacobian's factorisation reused)")
    print("  Newton's residuals: " + ", ".join(f"{r:.1e}" for r in newton_seq))
    print("  chord's residuals:  " + ", ".join(f"{r:.1e}" for r in chord_seq))
    for k, (tw, tc) in costs.items():
        print(f"  {k}: {tw:.0f} us wall, {tc:.0f} us CPU")
    print("\nMeasured, not built: numpy primitives of a condensing of the interval blocks")
    for k, (tw, tc) in timed(condensing_primitives(), rounds, batch).items():
        print(f"  {k}: {tw:.0f} us wall, {tc:.0f} us CPU")
    lin, check = linear_solvers(prob, w0, params)
    fast = {k: f for k, f in lin.items() if callable(f) and "lapacklu" not in k and "lsqr" not in k
            and "dense" not in k}
    slow = {k: f for k, f in lin.items() if callable(f) and k not in fast}
    res = timed(fast, rounds, batch) | timed(slow, 3, 3)
    print("\nThe linear solve, factorisation + solve of the Jacobian at the start (same rounds; the slow ones 3 x 3)")
    print("| way | wall (us) | CPU (us) | max abs(J x - G) |")
    print("|---|---|---|---|")
    for k, f in lin.items():
        if callable(f):
            print(f"| {k} | {res[k][0]:.0f} | {res[k][1]:.0f} | {check.get(k, float('nan')):.1e} |")
        else:
            print(f"| {k} | not available: {f} | | |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--batch", type=int, default=20)
    ap.add_argument("--landings", action="store_true", help="only: where Newton steps land (PREDICT_CONVERGED)")
    a = ap.parse_args()
    main(a.rounds, a.batch, a.landings)
