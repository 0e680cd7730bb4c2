"""Newton's method on a regime's square system, one CasADi call per part of a step.

A regime's NLP is a square system ``G(w, p) = 0`` of n scaled equations in n
scaled unknowns (:mod:`capstan_ocp.assembler`). From ``w_0``, Newton's method
iterates

    J_k dw_k = G(w_k, p),    J_k = dG/dw (w_k, p),
    w_{k+1} = w_k - dw_k,

and stops, exactly as CasADi's ``fast_newton`` rootfinder does, at the first
of

* ``||G(w_k)||_inf <= abstol``: converged at ``w_k`` (status ``converged_abstol``),
* ``||dw_k||_inf <= abstol_step``: converged at ``w_{k+1}`` (``converged_abstol_step``),
* ``max_iter`` steps taken: ``w_max_iter`` (``max_iteration_reached``),

with the iteration count ``k`` reported as ``fast_newton`` reports it, and
the max-norms skipping NaN entries as CasADi's ``casadi_norm_inf`` does. The
linear solve is CasADi's sparse Householder QR (the ``"qr"`` Linsol, column
ordering by AMD), the one ``fast_newton`` uses, so the iterates are those of
``fast_newton`` to the last bit (tests/test_newton.py checks it).

Where compiled evaluation is on (``CAPSTAN_OCP_COMPILE=1``), the linear solve is instead the
sparse LU of :mod:`capstan_ocp.sparse_lu`, refactorised on its last pivots at each step: the
iterates then agree with ``fast_newton``'s to round-off, not to the bit.

What differs is the cost around it. The residual and the Jacobian's nonzeros
come from one SX function, written into a preallocated numpy array through
CasADi's buffer interface; the QR solve reads its two inputs from views of
that array and writes the step into another: no argument conversion anywhere.
And the last evaluation, the one that only finds the residual below
``abstol``, is left to the caller's output function when the step before started
from a residual at or below :data:`PREDICT_CONVERGED` (``finish`` of
:meth:`Newton.solve`): its ``residual`` output is ``||G||_inf`` of
the same expressions, and the caller evaluates it at the solution anyway.
That saves one Jacobian evaluation per solve (a quarter of them on a warm
sweep point, which takes three steps).
"""
from __future__ import annotations

from functools import partial

import casadi as ca
import numpy as np

from .compiled import compiled, enabled

__all__ = ["Newton", "PREDICT_CONVERGED"]

#: A step taken from a residual at or below this is expected to land below ``abstol`` (Newton's
#: convergence is quadratic, ``||G(w_{k+1})|| ~ C ||G(w_k)||^2``, with C of order one or below
#: here: a warm sweep point of 0.14 went 1.7e-2, 5.1e-4, 4.9e-8, 6.9e-15; of 0.16 most start between
#: 1e-9 and 1e-5, and land in one step). The next residual is then taken from the caller's output
#: function rather than a Jacobian evaluation. A wrong guess costs one output evaluation (~110 us),
#: never an answer; a right one saves a Jacobian's (~95 us): it pays where more than 54% land.
#: Over the 1754 steps of 6 sweeps (100 loads at d = 1 and 5 with the error estimates; 250 loads at
#: d = 1, 2, 5, 20 without) and 12 cold solves, those from a residual in (1e-8, 1e-7] landed below
#: 1e-13 in 100% of cases, (1e-7, 3e-7] 95%, (3e-7, 1e-6] 89%, (1e-6, 3e-6] 91%, (3e-6, 1e-5] 89%,
#: (1e-5, 3e-5] 77%, (3e-5, 1e-4] 29%, above never (``python bench/bench_newton_step.py
#: --landings``, the sweeps' predictor through 6 points). It was 1e-6 until 0.15, when the steps
#: from (1e-6, 1e-5] (then the parabola's starts) landed in 14% of cases.
PREDICT_CONVERGED = 1e-5


def _norm_inf(x: np.ndarray) -> float:
    """``max |x_i|`` skipping NaN entries (0 for none), as CasADi's ``casadi_norm_inf`` (fmax)."""
    return float(np.fmax.reduce(np.abs(x), initial=0.0))


class _Buffered:
    """A CasADi function bound to numpy arrays through ``Function.buffer`` (no conversion per call)."""

    def __init__(self, fun: ca.Function, args: list, res: np.ndarray):
        self.fun = fun
        self.args, self.res = args, res  # kept alive: the buffer holds raw pointers into them
        self.buf, self.call = fun.buffer()
        for i, a in enumerate(args):
            self.buf.set_arg(i, memoryview(a))
        self.buf.set_res(0, memoryview(res))


class Newton:
    """Newton's method on ``G(w, p) = 0``, built once per problem, called per solve.

    Parameters
    ----------
    w, p : casadi.SX
        The unknowns (n) and the parameters.
    g : casadi.SX
        The residual ``G(w, p)`` (n).
    abstol, abstol_step : float
        Tolerances on ``||G||_inf`` and on ``||dw||_inf``.
    max_iter : int
        Largest number of steps.
    factorization : {"qr", "lu"}, optional
        The linear solve of each step: CasADi's sparse QR (the iterates of ``fast_newton`` to the
        last bit), or the sparse LU of :mod:`capstan_ocp.sparse_lu` (a third of the cost; the QR
        still where it finds J singular, or where it is not available). By default the LU where
        compiled evaluation is on (``CAPSTAN_OCP_COMPILE=1``), else the QR.

    Not thread-safe (its buffers are shared): callers hold the CasADi lock.
    """

    def __init__(self, w: ca.SX, p: ca.SX, g: ca.SX, abstol: float, abstol_step: float, max_iter: int,
                 factorization: str | None = None):
        n = int(g.numel())
        self.n, self.abstol, self.abstol_step, self.max_iter = n, float(abstol), float(abstol_step), int(max_iter)
        jac = ca.jacobian(g, w)
        nnz = jac.nnz()
        # One array holds [G; nonzeros of J]: the QR reads both parts in place.
        self.x = np.zeros(n)
        self.p = np.zeros(int(p.numel()))
        self._gj_out = np.zeros(n + nnz)
        self.g = self._gj_out[:n]
        self._jnz = self._gj_out[n:]
        self.dx = np.zeros(n)
        # (compiled to C where CAPSTAN_OCP_COMPILE=1: capstan_ocp.compiled)
        self._gj = _Buffered(compiled(ca.Function("newton_gj", [w, p], [ca.vertcat(g, jac.nz[:])])),
                             [self.x, self.p], self._gj_out)
        a = ca.MX.sym("J", jac.sparsity())
        b = ca.MX.sym("G", n)
        # eps = 0: no singularity test, as in fast_newton (the "qr" Linsol's default, 1e-12 on the
        # smallest |R_ii|, fails the call and leaves the step as it was); a singular J gives inf or NaN.
        self._qr = _Buffered(ca.Function("newton_qr", [a, b], [ca.solve(a, b, "qr", {"eps": 0.0})]),
                             [self._jnz, self.g], self.dx)
        # The sparse LU (capstan_ocp.sparse_lu) in the QR's place where compiled evaluation is on.
        self.lu = None
        if factorization is None:
            factorization = "lu" if enabled() else "qr"
        if factorization not in ("qr", "lu"):
            raise ValueError(f"factorization must be 'qr' or 'lu', got {factorization!r}")
        if factorization == "lu":
            from .sparse_lu import SparseLU, lu_library  # (ctypes: only where it is used)

            lib = lu_library()
            self.lu = None if lib is None else SparseLU(jac.sparsity(), self._jnz, self.g, self.dx, lib)
        # ||G||_inf and ||dx||_inf of each step: sparse_lu.c's norm_inf beside the LU (the same
        # double: a max skipping NaN, 1.6 against 4.8 us: bench/kernels.py), else numpy's.
        if self.lu is None:
            self._norms = (partial(_norm_inf, self.g), partial(_norm_inf, self.dx))
        else:
            self._norms = (partial(lib.norm_inf, n, self.g.ctypes.data), partial(lib.norm_inf, n, self.dx.ctypes.data))
        self.stats = {}

    def solve(self, w0: np.ndarray, params: np.ndarray, finish=None):
        """Run Newton's method from ``w0``; return ``(w, finished)``.

        ``finish(w)``, if given, evaluates the caller's outputs at ``w`` and
        returns ``(outputs, residual)`` with ``residual = ||G(w)||_inf``. It is
        called in place of the Jacobian evaluation after a step taken from a
        residual at or below :data:`PREDICT_CONVERGED`; ``finished`` is its
        outputs at the returned ``w`` when that was the last evaluation, else
        None. :attr:`stats` then holds ``return_status`` and ``iter_count``
        as ``fast_newton`` reports them, and ``factorizations``.
        """
        x, p, g, dx = self.x, self.p, self.g, self.dx
        norm_g, norm_dx = self._norms
        x[:] = w0
        p[:] = params
        status, it, factorizations, finished = "max_iteration_reached", self.max_iter, 0, None
        predicted = False
        for k in range(self.max_iter):
            if predicted and finish is not None:
                out, resid = finish(x.copy())
                if resid <= self.abstol:
                    status, it, finished = "converged_abstol", k, out
                    break
            self._gj.call()
            resid = norm_g()
            if resid <= self.abstol:
                status, it = "converged_abstol", k
                break
            if self.lu is None or not self.lu.solve():  # (a singular J: the QR, as without the LU)
                self._qr.call()
                if self._qr.buf.ret():  # a failed call leaves dx stale: never take it
                    dx[:] = np.nan
            factorizations += 1
            x -= dx  # fast_newton: casadi_axpy(n, -1., step, x), the same rounding
            if norm_dx() <= self.abstol_step:
                status, it = "converged_abstol_step", k
                break
            predicted = resid <= PREDICT_CONVERGED
        self.stats = {"return_status": status, "iter_count": it, "factorizations": factorizations}
        return x.copy(), finished
