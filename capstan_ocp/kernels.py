"""Four kernels of a sweep step, compiled where compiled evaluation is on (:file:`kernels.c`).

A warm sweep point spends most of its time in Python once its evaluations are compiled and its
factorisation is the sparse LU (:mod:`capstan_ocp.sparse_lu`). Four pieces of it are loops over
numbers, as C a fraction of their cost (``python bench/kernels.py``):

* :func:`capstan_ocp.collocation.graded_widths` (a bisection of 64 halvings, each two
  ``expm1``, and the widths; three times a point): 38 against 11 us a call;
* :func:`capstan_ocp.margins.self_contact_margin` (its chunks' circles, then the pairs of
  segments they leave; once a point): 93 against 16 us on a sweep's rod;
* the columns of a solution's path (:func:`capstan_ocp.route_paths.path_of`, in place of
  ``_phase_parts``' twenty numpy operations a phase: the arcs' positions, angles and forces; once
  a point): 117 against 35 us;
* the sums of :func:`capstan_ocp.layout.interp_columns` on collocation nodes (a gather, products
  and a sum over a (rows, K + 1, nodes) array; a regraded step's start, with its carried points):
  115 against 79 us a call, the rest of which stays numpy's.

(``python bench/kernels.py``, release 0.18, on a host twice as slow as release 0.17's.)

Each is its Python function's operations in the same order (compiled with
``-ffp-contract=off``: no product fused into a sum), and returns the same doubles: the answers
of a compiled run do not change by these kernels (tests/test_kernels.py). The path's cosines and
sines are the C library's, which are numpy's for float64 on x86-64 without AVX-512 (as on this
machine); where numpy has vector versions of its own they may differ by an ulp. The kernels are
used where ``CAPSTAN_OCP_COMPILE=1`` is set at the first call in a process (read once, as the
evaluations read it when a problem is built) and a compiler runs; elsewhere the Python code runs.
"""
from __future__ import annotations

import ctypes

import numpy as np

from .compiled import c_library, enabled
from .regimes import Arm

__all__ = ["KERNEL_FLAGS", "kernels", "graded_widths", "self_contact_margin", "route_path", "interp_gather"]

#: The compiler's flags for :file:`kernels.c` (``-ffp-contract=off``: the same roundings as Python's).
KERNEL_FLAGS = ("-shared", "-fPIC", "-O2", "-ffp-contract=off")

_state: dict = {}


def kernels():
    """The compiled :file:`kernels.c` (a :class:`ctypes.CDLL`) where compiled evaluation is on,
    else None; decided at the first call in a process."""
    if "lib" not in _state:
        lib = c_library("kernels.c", "the kernels of a sweep step (kernels.c)", KERNEL_FLAGS) \
            if enabled() else None
        if lib is not None:
            lib.graded_widths.restype = ctypes.c_double
            lib.graded_widths.argtypes = (ctypes.c_int, ctypes.c_double, ctypes.c_int, ctypes.c_int, ctypes.c_void_p)
            lib.self_contact_margin.restype = ctypes.c_double
            lib.self_contact_margin.argtypes = (ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p,
                                                ctypes.c_double, ctypes.c_double)
            lib.route_path.restype = None
            lib.route_path.argtypes = (ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p,
                                       ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p)
            lib.interp_gather.restype = None
            lib.interp_gather.argtypes = (ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p,
                                          ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p)
        _state["lib"] = lib
    return _state["lib"]


def _address(a: np.ndarray) -> int:
    """The address of a C-contiguous array's data (1 us, against 3.5 us for ``a.ctypes.data``)."""
    try:
        return ctypes.addressof(ctypes.c_char.from_buffer(a))
    except (TypeError, ValueError):  # (read-only, or empty)
        return a.ctypes.data


def graded_widths(lib, n: int, first: float, toward: str, n_ref: int) -> np.ndarray:
    """:file:`kernels.c`'s :func:`capstan_ocp.collocation.graded_widths`, for a graded mesh only
    (``first * n_ref < 1``; the uniform widths are the caller's)."""
    out = np.empty(n)
    lib.graded_widths(n, first, n_ref, toward == "end", _address(out))
    return out


def self_contact_margin(lib, s: np.ndarray, x: np.ndarray, y: np.ndarray, gap: float, cap: float) -> float:
    """:file:`kernels.c`'s :func:`capstan_ocp.margins.self_contact_margin` (float64 arrays of one length)."""
    s, x, y = (np.ascontiguousarray(a, dtype=float) for a in (s, x, y))
    return lib.self_contact_margin(s.size, _address(s), _address(x), _address(y), gap, cap)


#: The ints of a phase in :file:`kernels.c`'s ``route_path`` table (``ROUTE_PATH_ROW``).
ROUTE_PATH_ROW = 14


def route_path_table(layout) -> tuple | None:
    """``route_path``'s table of a problem's outputs (an :class:`capstan_ocp.assembler.OutputLayout`),
    kept in its memo: ``(phases, nodes, table, address)``, or None for a problem whose outputs are
    not a route's phases."""
    memo = layout.memo
    if "route_path" not in memo:
        out, par, rows, total = layout.outputs, layout.params, [], 0
        try:
            for ph in layout.regime.phases:
                o = {k: out[f"{ph.name}.{k}"][0] for k in ("s0", "L")}
                if isinstance(ph, Arm):
                    m = out[f"{ph.name}.x"][1] - out[f"{ph.name}.x"][0]
                    keys = ("x", "y", "th", "kappa", "nx", "ny")
                    row = [0, m, o["s0"], o["L"], *(out[f"{ph.name}.{k}"][0] for k in keys), 0, 0, 0, 0]
                else:
                    m = out[f"{ph.name}.n1"][1] - out[f"{ph.name}.n1"][0]
                    i = ph.pulley
                    row = [1, m, o["s0"], o["L"], *(out[f"{ph.name}.{k}"][0] for k in ("wrap", "alpha0", "n1", "n2")),
                           0, 0, *(par[f"{k}{i}"] for k in ("cx", "cy", "R", "sigma"))]
                rows += row
                total += m
        except KeyError:  # (not a route's outputs)
            memo["route_path"] = None
        else:
            table = np.array(rows, dtype=np.intc)
            memo["route_path"] = (len(rows) // ROUTE_PATH_ROW, total, table, table.ctypes.data)
    return memo["route_path"]


def route_path(lib, values, params: np.ndarray, sigma: list) -> np.ndarray | None:
    """:file:`kernels.c`'s columns of a route solution's path (:func:`capstan_ocp.route_paths.path_of`):
    an array (7, n) of s, x, y, th, kappa, nx, ny, all phases' nodes in turn; None where the values
    are not a problem's own (:class:`capstan_ocp.assembler.Outputs`: a copy, or read from a file)."""
    layout = getattr(values, "layout", None)
    entry = None if layout is None else route_path_table(layout)
    if entry is None:
        return None
    phases, total, _, table = entry
    sig = np.concatenate(sigma)
    flat = values.flat
    if sig.size != total or params.dtype != np.float64 or not params.flags.c_contiguous:
        return None
    out = np.empty((7, total))
    lib.route_path(phases, table, _address(flat), _address(params), _address(sig), total, _address(out))
    return out


def interp_gather(lib, A: np.ndarray, i: np.ndarray, K: int, W: np.ndarray) -> np.ndarray:
    """:file:`kernels.c`'s sums of :func:`capstan_ocp.layout.interp_columns` on collocation nodes:
    ``out[r, j] = sum_q A[r, i_j K + q] W[j, q]`` (A rows by columns, W new nodes by K + 1)."""
    A = np.ascontiguousarray(A, dtype=float)
    W = np.ascontiguousarray(W, dtype=float)
    i = np.ascontiguousarray(i, dtype=np.int64)
    out = np.empty((A.shape[0], i.size))
    lib.interp_gather(A.shape[0], A.shape[1], _address(A), i.size, _address(i), K, _address(W), _address(out))
    return out
