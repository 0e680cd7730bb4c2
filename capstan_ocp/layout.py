"""Named blocks of the NLP's unknown vector, with their physical names and scales.

Every unknown of a regime's NLP is a block: a scalar (a phase length, a
contact angle, a force) or a matrix whose columns are the nodes of one phase
(the collocated states). Each row of a block has the name of the physical
quantity it carries and its scale, an expression in the NLP parameters; the
NLP works with ``physical / scale``, of order one. The layout packs physical
values into the scaled vector, reads the vector back by name, and carries a
warm start from one mesh to another.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from .collocation import tableau
from .kernels import interp_gather, kernels

__all__ = ["Block", "Unknowns", "interp_columns"]


@dataclass(frozen=True)
class Block:
    """One named block of unknowns.

    Attributes
    ----------
    name : str
    start : int
        Offset in the flat vector; the block is stored column by column.
    rows, cols : int
    phase : int or None
        Index of the phase whose nodes the columns are; None for a scalar.
    physical : tuple of str
        Name of the physical quantity of each row.
    """

    name: str
    start: int
    rows: int
    cols: int
    phase: int | None
    physical: tuple

    @property
    def size(self) -> int:
        return self.rows * self.cols

    def view(self, w: np.ndarray) -> np.ndarray:
        """The block of a flat vector as an array of shape (rows, cols)."""
        return w[self.start:self.start + self.size].reshape(self.cols, self.rows).T


class Unknowns:
    """Registry of the scaled decision variables, in registration order."""

    def __init__(self, degree: int | None = None):
        #: The collocation degree K of the phases' node columns (0 and K Radau points per interval,
        #: :func:`capstan_ocp.collocation.nodes`): the polynomial :meth:`resample` reads them as.
        #: None: piecewise-linear.
        self.degree = degree
        self.blocks: list[Block] = []
        self.syms: list[ca.SX] = []
        self.scales: list[ca.SX] = []  # one (rows, cols) SX per block
        self.physical: dict[str, ca.SX] = {}  # physical name -> scale * row
        self.size = 0

    def add(self, name: str, rows: int = 1, cols: int = 1, *, phase: int | None = None,
            physical: tuple | None = None, scale=(1.0,)) -> ca.SX:
        """Register a block; return its scaled symbol (rows x cols).

        ``physical`` names each row's quantity (default: the block's name) and
        ``scale`` gives each row's scale (one expression per row).
        """
        physical = tuple(physical or (name,))
        if len(physical) != rows or len(scale) != rows:
            raise ValueError(f"{name}: {rows} rows, {len(physical)} names, {len(scale)} scales")
        sym = ca.SX.sym(name, rows, cols)
        self.blocks.append(Block(name, self.size, rows, cols, phase, physical))
        self.syms.append(sym)
        sc = ca.vertcat(*[ca.SX(s) for s in scale])
        self.scales.append(ca.repmat(sc, 1, cols))
        for r, pname in enumerate(physical):
            self.physical[pname] = sc[r] * sym[r, :]
        self.size += rows * cols
        return sym

    @property
    def flat(self) -> ca.SX:
        return ca.vertcat(*[ca.vec(s) for s in self.syms])

    @property
    def scale_vector(self) -> ca.SX:
        """The scale of every element of the flat vector (an expression in the parameters)."""
        return ca.vertcat(*[ca.vec(s) for s in self.scales])

    def pack(self, values: dict, scale: np.ndarray) -> np.ndarray:
        """Scaled flat vector from physical values (name -> array) and the numeric scale vector."""
        parts = []
        for b in self.blocks:
            rows = [np.broadcast_to(np.asarray(values[p], dtype=float).ravel(), (b.cols,)) for p in b.physical]
            parts.append(np.vstack(rows).ravel(order="F"))
        return np.concatenate(parts) / scale

    def resample(self, source: "Unknowns", w: np.ndarray, sigma_from: list, sigma_to: list,
                 polynomial: bool = True) -> np.ndarray:
        """Carry a scaled solution ``w`` of the same regime on another mesh (laid out as ``source``)
        to this layout's nodes, phase by phase.

        Each phase's columns are read as the source's collocation polynomial: on interval i, the
        degree-K polynomial through its K + 1 nodes (``source.degree``), which is the discrete
        solution itself. Evaluated at the new nodes, it is the same function, so the resampled
        start differs from the new mesh's solution by the two meshes' discretisation errors only;
        a piecewise-linear read adds an error of second order in the old node spacing (a residual
        of 2e-3 at the start of a warm sweep step on the default mesh, against 1.7e-2 for the
        load step itself). ``polynomial=False`` reads them piecewise-linear instead: cheaper (about 35
        against 45 to 60 us a phase), for a start whose error the step sets anyway (a sweep's step
        along f0).
        ``w`` may be a stack ``(k, size)`` of such vectors, carried alike.
        """
        W = np.asarray(w)
        stack = np.atleast_2d(W)  # (k, size): k vectors carried alike, one interpolation per phase
        k = stack.shape[0]
        out = []
        for b, a in zip(self.blocks, source.blocks):
            part = stack[:, a.start:a.start + a.size]
            if b.phase is None:
                out.append(part)
            else:  # (k, cols, rows) -> (k rows, cols) -> interpolated (k rows, m) -> (k, m rows)
                cols = part.reshape(k, a.cols, a.rows).transpose(0, 2, 1).reshape(k * a.rows, a.cols)
                new = interp_columns(cols, sigma_from[b.phase], sigma_to[b.phase],
                                     source.degree if polynomial else None)
                out.append(new.reshape(k, a.rows, -1).transpose(0, 2, 1).reshape(k, -1))
        res = np.concatenate(out, axis=1)
        return res[0] if W.ndim == 1 else res


@lru_cache(maxsize=None)
def _lagrange_monomials(degree: int) -> np.ndarray:
    """``C[q, r]``: the coefficient of ``t^q`` in the Lagrange polynomial of node r of [0, tau_1..tau_K]."""
    tau = tableau(degree).tau
    return np.linalg.inv(np.vander(tau, degree + 1, increasing=True))


def interp_columns(A: np.ndarray, x_from: np.ndarray, x_to: np.ndarray, degree: int | None = None) -> np.ndarray:
    """Interpolation of every row of ``A`` (columns at ``x_from``) to ``x_to``.

    With ``degree`` K, ``x_from`` being collocation nodes (``n K + 1`` of them, interval i owning the
    columns ``i K .. i K + K``), each row is the interval's Lagrange polynomial through its K + 1
    nodes::

        A(x) = sum_r A[:, i K + r] prod_{s != r} (x - x_s) / (x_r - x_s),    x in [x_iK, x_iK+K].

    Otherwise (or for other column counts) piecewise-linear between neighbouring columns.
    """
    if x_from.size == x_to.size and (x_from == x_to).all():  # (np.array_equal's test, without its overhead)
        return A
    if x_from.size == 1:
        return np.repeat(A, x_to.size, axis=1)
    if degree is not None and degree > 1 and (x_from.size - 1) % degree == 0:
        # In interval i's own coordinate t = (x - x_iK) / (x_iK+K - x_iK) its nodes are the Radau
        # points tau_r (collocation.nodes), so the basis is one fixed matrix of monomial
        # coefficients: L_r(t) = sum_q t^q C[q, r].
        K = degree
        n = (x_from.size - 1) // K
        ends = x_from[::K]
        i = ends.searchsorted(x_to, side="right") - 1
        np.minimum(np.maximum(i, 0, out=i), n - 1, out=i)  # (clip's ufuncs, without ndarray.clip's 10 us)
        e0 = ends[i]
        t = (x_to - e0) / (ends[i + 1] - e0)
        W = np.vander(t, K + 1, increasing=True) @ _lagrange_monomials(K)  # (m, K + 1) weights
        lib = kernels()
        if lib is not None:  # (compiled evaluation on: kernels.c, the same sums in the same order)
            return interp_gather(lib, A, i, K, W)
        L = W.T
        # (a gather and a sum, not a product with the whole interpolation matrix: no BLAS call
        # that OpenBLAS could thread, and a NaN in one column stays in its own interval). The
        # gather is laid out (rows, K + 1, m) and summed over its middle axis: the same sums, in
        # the same order, as over a last axis of K + 1, at two thirds of the cost (25 against 39 us
        # for 24 rows and 81 nodes), numpy's reduction over a short last axis being slow.
        return (A[:, np.arange(K + 1)[:, None] + i * K] * L).sum(axis=1)
    i = np.clip(np.searchsorted(x_from, x_to, side="right") - 1, 0, x_from.size - 2)
    dx = x_from[i + 1] - x_from[i]
    t = np.where(dx > 0, (x_to - x_from[i]) / np.where(dx > 0, dx, 1.0), 0.0)
    return A[:, i] * (1 - t) + A[:, i + 1] * t
