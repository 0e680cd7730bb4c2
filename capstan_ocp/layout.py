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

import casadi as ca
import numpy as np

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

    def __init__(self):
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

    def resample(self, source: "Unknowns", w: np.ndarray, sigma_from: list, sigma_to: list) -> np.ndarray:
        """Carry a scaled solution ``w`` of the same regime on another mesh (laid out as ``source``)
        to this layout's nodes, phase by phase."""
        out = []
        for b, a in zip(self.blocks, source.blocks):
            if b.phase is None:
                out.append(w[a.start:a.start + a.size])
            else:
                out.append(interp_columns(a.view(w), sigma_from[b.phase], sigma_to[b.phase]).ravel(order="F"))
        return np.concatenate(out)


def interp_columns(A: np.ndarray, x_from: np.ndarray, x_to: np.ndarray) -> np.ndarray:
    """Piecewise-linear interpolation of every row of ``A`` (columns at ``x_from``) to ``x_to``."""
    if x_from.size == x_to.size and np.array_equal(x_from, x_to):
        return A
    if x_from.size == 1:
        return np.repeat(A, x_to.size, axis=1)
    i = np.clip(np.searchsorted(x_from, x_to, side="right") - 1, 0, x_from.size - 2)
    dx = x_from[i + 1] - x_from[i]
    t = np.where(dx > 0, (x_to - x_from[i]) / np.where(dx > 0, dx, 1.0), 0.0)
    return A[:, i] * (1 - t) + A[:, i + 1] * t
