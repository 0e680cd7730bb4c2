"""Design maps: sweeps over two parameters, as an ``xarray.Dataset`` with named coordinates.

The grid is ``len(values) x len(f0s)`` scenes: one continuation line along f0 per value of the
second parameter (``over``, the cylinder diameter d by default), the lines run in processes by
:func:`capstan_ocp.sweeps.sweep_many`. Needs the optional extra ``capstan_ocp[xarray]``.
"""
from __future__ import annotations

import numpy as np

from .sweeps import VARY, sweep_many

__all__ = ["sweep_grid", "GRID_COLUMNS"]

#: The numeric columns of each line's table that become data variables on the grid.
GRID_COLUMNS = ("fl", "ratio", "classic", "s_a", "s_b", "s_c", "wrap", "lambda_a", "lambda_b", "lambda_c",
                "error_ratio")


def sweep_grid(f0s, values, *, over: str = "d", d: float | None = None, mu: float | None = None,
               xi: float = 1.0 / 12.0, ell: float = 40.0, phi: float | None = None, extensible: bool = False,
               executor=None, max_workers: int | None = None, error: bool = False, progress: bool | None = None,
               **kw):
    """fl/f0 (and the contact geometry) over the loads ``f0s`` and a second parameter.

    Parameters
    ----------
    f0s : array_like, shape (n,)
        Loads, solved by continuation in this order on each line (sorted continues best).
    values : array_like, shape (m,)
        Values of the second parameter ``over``.
    over : {"d", "mu", "xi", "ell", "phi"}, optional
        The second parameter (default: the cylinder diameter d).
    d, mu, xi, ell, phi, extensible
        The rest of the scene, as in :func:`capstan_ocp.solve` (``over`` left out).
    executor, max_workers, progress
        Where the lines run (:func:`capstan_ocp.sweeps.sweep_many`): local processes by default.
    error : bool, optional
        Estimate each point's error (an ``error_ratio`` variable); off by default, as in a map.
    **kw
        Passed to :func:`capstan_ocp.sweeps.sweep_many` (``mesh``, ``method``).

    Returns
    -------
    xarray.Dataset
        Coordinates ``f0`` and ``over``; data variables ``ratio``, ``fl``, ``classic``,
        ``s_a``, ``s_b``, ``s_c``, ``wrap``, ``lambda_a/b/c``, ``error_ratio`` (NaN where absent),
        ``regime`` and ``status`` (strings), each of dimensions ``(over, "f0")``; ``f0_star``
        along ``over``. The fixed scene parameters are the Dataset's ``attrs``.

    Examples
    --------
    >>> import numpy as np, capstan_ocp as co
    >>> ds = co.sweep_grid(np.geomspace(1e-3, 5e-2, 6), [2.0, 5.0], mu=0.35, progress=False)
    >>> ds.ratio.sel(d=5.0).values.round(4)
    array([1.8333, 1.8009, 1.7952, 2.0271, 2.2266, 2.3451])
    >>> ds.regime.sel(d=5.0).values.tolist()
    ['point', 'point', 'arc', 'arc', 'arc', 'arc']
    """
    try:
        import xarray as xr
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("sweep_grid needs xarray: pip install 'capstan_ocp[xarray]'") from exc
    if over not in VARY or over == "f0":
        raise ValueError(f"over must be one of {', '.join(v for v in VARY if v != 'f0')}, got {over!r}")
    fixed = dict(d=d, mu=mu, xi=xi, ell=ell, phi=phi, extensible=extensible)
    if fixed[over] is not None and over in ("d", "mu", "phi"):
        raise ValueError(f"{over} is the grid's second parameter: give its values, not {over}=")
    fixed.pop(over)
    fixed = {k: v for k, v in fixed.items() if v is not None}
    values = np.atleast_1d(np.asarray(values, dtype=float))
    f0s = np.atleast_1d(np.asarray(f0s, dtype=float))
    if values.ndim != 1 or values.size == 0:
        raise ValueError(f"values of {over} must be a non-empty 1-d sequence")
    lines = sweep_many(f0s, [dict(fixed, **{over: float(v)}) for v in values], vary="f0", executor=executor,
                       max_workers=max_workers, error=error, progress=progress, keep="table", **kw)
    data = {}
    tables = [line.rows() for line in lines]
    for name in GRID_COLUMNS:
        data[name] = ((over, "f0"), np.array([line.column(name, rows) for line, rows in zip(lines, tables)]))
    for name in ("regime", "status"):
        data[name] = ((over, "f0"), np.array([[r[name] or "" for r in rows] for rows in tables], dtype=str))
    data["f0_star"] = ((over,), np.array([np.nan if line.f0_star is None else line.f0_star for line in lines]))
    attrs = {k: (int(v) if isinstance(v, bool) else v) for k, v in fixed.items()}
    attrs["over"] = over
    ds = xr.Dataset(data, coords={over: values, "f0": f0s}, attrs=attrs)
    for name, text in (("ratio", "fl / f0"), ("classic", "exp(mu phi)"), ("f0_star", "transition force f0*"),
                       ("wrap", "wrap of the contact, radians")):
        ds[name].attrs["long_name"] = text
    return ds
