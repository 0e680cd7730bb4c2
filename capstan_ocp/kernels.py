"""Two scalar kernels of a sweep step, compiled where compiled evaluation is on (:file:`kernels.c`).

A warm sweep point spends most of its time in Python once its evaluations are compiled and its
factorisation is the sparse LU (:mod:`capstan_ocp.sparse_lu`). Two pieces of it are loops over
scalars, as C a fraction of their cost:

* :func:`capstan_ocp.collocation.graded_widths` (a bisection of 64 halvings, each two
  ``expm1``, and the widths: about 20 us in Python and numpy, three times a point);
* :func:`capstan_ocp.margins.self_contact_margin` (its chunks' circles, then the pairs of
  segments they leave: about 50 us as numpy, once a point).

Each is its Python function's operations in the same order (compiled with
``-ffp-contract=off``: no product fused into a sum), and returns the same double: the answers
of a compiled run do not change by these kernels (tests/test_kernels.py). They are used where
``CAPSTAN_OCP_COMPILE=1`` is set at the first call in a process (read once, as the evaluations
read it when a problem is built) and a compiler runs; elsewhere the Python code runs.
"""
from __future__ import annotations

import ctypes

import numpy as np

from .compiled import c_library, enabled

__all__ = ["KERNEL_FLAGS", "kernels", "graded_widths", "self_contact_margin"]

#: The compiler's flags for :file:`kernels.c` (``-ffp-contract=off``: the same roundings as Python's).
KERNEL_FLAGS = ("-shared", "-fPIC", "-O2", "-ffp-contract=off")

_state: dict = {}


def kernels():
    """The compiled :file:`kernels.c` (a :class:`ctypes.CDLL`) where compiled evaluation is on,
    else None; decided at the first call in a process."""
    if "lib" not in _state:
        lib = c_library("kernels.c", "the grading and self-contact kernels (kernels.c)", KERNEL_FLAGS) \
            if enabled() else None
        if lib is not None:
            lib.graded_widths.restype = ctypes.c_double
            lib.graded_widths.argtypes = (ctypes.c_int, ctypes.c_double, ctypes.c_int, ctypes.c_int, ctypes.c_void_p)
            lib.self_contact_margin.restype = ctypes.c_double
            lib.self_contact_margin.argtypes = (ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p,
                                                ctypes.c_double, ctypes.c_double)
        _state["lib"] = lib
    return _state["lib"]


def graded_widths(lib, n: int, first: float, toward: str, n_ref: int) -> np.ndarray:
    """:file:`kernels.c`'s :func:`capstan_ocp.collocation.graded_widths`, for a graded mesh only
    (``first * n_ref < 1``; the uniform widths are the caller's)."""
    out = np.empty(n)
    lib.graded_widths(n, first, n_ref, toward == "end", out.ctypes.data)
    return out


def self_contact_margin(lib, s: np.ndarray, x: np.ndarray, y: np.ndarray, gap: float, cap: float) -> float:
    """:file:`kernels.c`'s :func:`capstan_ocp.margins.self_contact_margin` (float64 arrays of one length)."""
    s, x, y = (np.ascontiguousarray(a, dtype=float) for a in (s, x, y))
    return lib.self_contact_margin(s.size, s.ctypes.data, x.ctypes.data, y.ctypes.data, gap, cap)
