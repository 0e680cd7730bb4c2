"""The sparse LU factorisation of a Newton step, compiled once, where compiled evaluation is on.

A regime's Jacobian is bordered-banded: a few dense columns (the free lengths, fl) and the rest
local to each collocation interval. CasADi's sparse Householder QR (the ``"qr"`` Linsol of
:class:`capstan_ocp.newton.Newton`) factorises it afresh at every step, 141 us on the
default mesh's arc regime (656 unknowns, 5245 nonzeros), whether interpreted or compiled. This
module factorises it as

    P J Q = L U,

Q the column order that CasADi's QR uses (AMD on the pattern of ``J^T J``,
``Sparsity.qr_sparse``), P by partial pivoting (:file:`sparse_lu.c`, the left-looking method of
Gilbert and Peierls). L and U hold 8775 entries there, 1.7 times J's, against 12455 for the QR's
V and R. The factorisation (119 us) is done once per problem; each later step refactorises on the
same patterns and pivots, which costs 40 us, and the solve 10 us, against the QR's 141 us
(``python bench/sparse_lu.py``, release 0.17). A pivot that has become small (under :data:`REFACTOR_TOL` times
its column's largest entry) makes the step factorise afresh, with new pivots.

It is used where ``CAPSTAN_OCP_COMPILE=1`` (:mod:`capstan_ocp.compiled`: the C source is compiled
into the same cache, once, in about 0.2 s) and a compiler runs; elsewhere Newton's method
keeps CasADi's QR, and its iterates stay those of CasADi's ``fast_newton`` to the last bit. The
two agree to round-off (tests/test_sparse_lu.py).
"""
from __future__ import annotations

import ctypes

import casadi as ca
import numpy as np

from .compiled import c_library

__all__ = ["LU_FLAGS", "REFACTOR_TOL", "SparseLU", "lu_library"]

#: A refactorisation keeps the last factorisation's pivots while each is at least this fraction of
#: the largest entry of its column below it (threshold pivoting, as UMFPACK's default): the growth
#: of the factors stays bounded by 1 / REFACTOR_TOL a step. Below it, the step factorises afresh.
REFACTOR_TOL = 0.1

#: The compiler's flags for :file:`sparse_lu.c`: ``-O2`` (a refactorisation 40 against 47 us at
#: ``-O1``, the flags of the generated functions, ``python bench/sparse_lu.py``); it compiles in
#: a fraction of a second either way.
LU_FLAGS = ("-shared", "-fPIC", "-O2")


def lu_library():
    """The compiled :file:`sparse_lu.c` (a :class:`ctypes.CDLL`), from the cache of
    :mod:`capstan_ocp.compiled` (compiled there first if it is missing), or None where no compiler
    runs (with that module's :class:`~capstan_ocp.compiled.CompileWarning`). Loaded once a process.
    (:class:`capstan_ocp.newton.Newton` asks for it where compiled evaluation is on.)"""
    lib = c_library("sparse_lu.c", "the sparse LU factorisation (sparse_lu.c)", LU_FLAGS)
    if lib is not None:
        lib.lu_factor.restype = lib.lu_refactor.restype = ctypes.c_int
        lib.lu_solve.restype = None
        lib.norm_inf.restype = ctypes.c_double
        lib.norm_inf.argtypes = (ctypes.c_int, ctypes.c_void_p)
    return lib


def _pointer(a: np.ndarray) -> ctypes.c_void_p:
    return ctypes.c_void_p(a.ctypes.data)


class SparseLU:
    """``J dx = g`` by the sparse LU of :file:`sparse_lu.c`, on arrays bound once.

    Parameters
    ----------
    sparsity : casadi.Sparsity
        J's pattern (square, n by n).
    values, rhs, out : ndarray
        J's nonzeros (in ``sparsity``'s order), ``g`` (n) and ``dx`` (n): the arrays each
        :meth:`solve` reads and writes in place (kept alive here, as their pointers are).
    lib : ctypes.CDLL
        :func:`lu_library`.

    Not thread-safe (its work arrays are shared), as the Newton object that holds it.
    """

    def __init__(self, sparsity: ca.Sparsity, values: np.ndarray, rhs: np.ndarray, out: np.ndarray, lib):
        n = int(sparsity.size1())
        self.n, self.lib = n, lib
        self.values, self.rhs, self.out = values, rhs, out
        self.colind = np.array(sparsity.colind(), dtype=np.intc)
        self.row = np.array(sparsity.row(), dtype=np.intc)
        self.q = np.array(sparsity.qr_sparse(True)[3], dtype=np.intc)  # AMD's column order, the QR's
        self.Lp, self.Up = np.zeros(n + 1, np.intc), np.zeros(n + 1, np.intc)
        self.pinv = np.zeros(n, np.intc)
        self.xi, self.pstack, self.mark = np.zeros(2 * n, np.intc), np.zeros(n, np.intc), np.zeros(n, np.intc)
        self.x, self.w = np.zeros(n), np.zeros(n)
        self._storage(4 * values.size + 2 * n)
        self.factored = False
        #: lu_factor and lu_refactor calls, for the bench and the tests.
        self.counts = {"factor": 0, "refactor": 0}

    def _storage(self, size: int) -> None:
        self.cap = int(size)
        self.Li, self.Ui = np.zeros(self.cap, np.intc), np.zeros(self.cap, np.intc)
        self.Lx, self.Ux = np.zeros(self.cap), np.zeros(self.cap)
        P = _pointer
        n = ctypes.c_int(self.n)
        common = (P(self.colind), P(self.row), P(self.values), P(self.q))
        self._factor_args = (n, *common, P(self.Lp), P(self.Li), P(self.Lx), P(self.Up), P(self.Ui), P(self.Ux),
                             P(self.pinv), ctypes.c_int(self.cap), ctypes.c_int(self.cap), P(self.xi), P(self.pstack),
                             P(self.x), P(self.mark))
        self._refactor_args = (n, *common, P(self.pinv), ctypes.c_double(REFACTOR_TOL), P(self.Lp), P(self.Li),
                               P(self.Lx), P(self.Up), P(self.Ui), P(self.Ux), P(self.x))
        self._solve_args = (n, P(self.q), P(self.pinv), P(self.Lp), P(self.Li), P(self.Lx), P(self.Up), P(self.Ui),
                            P(self.Ux), P(self.rhs), P(self.out), P(self.w))

    def factor(self) -> bool:
        """Factorise ``values`` afresh (new pivots); False where J is singular to working precision."""
        while True:
            self.counts["factor"] += 1
            rc = self.lib.lu_factor(*self._factor_args)
            if rc != -2:
                break
            self._storage(2 * self.cap)  # (L or U outgrew its storage: twice the room, again)
        self.factored = rc == 0
        return self.factored

    def solve(self) -> bool:
        """``out = J^-1 rhs`` for the current ``values``: refactorised on the last pivots where they
        hold (:data:`REFACTOR_TOL`), else factorised afresh. False (``out`` untouched) where J is
        singular to working precision."""
        refactored = False
        if self.factored:
            self.counts["refactor"] += 1
            refactored = self.lib.lu_refactor(*self._refactor_args) == 0
        if not refactored and not self.factor():
            return False
        self.lib.lu_solve(*self._solve_args)
        return True
