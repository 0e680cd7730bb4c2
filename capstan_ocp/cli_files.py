"""The files of the command line: the data a command reads (a CSV of forces, a route file) and the
outputs it writes, each checked before any work (:func:`check_outputs`) and written through
:func:`write`, whose refusal by the system is :class:`CannotWrite` (exit status 2).
"""
from __future__ import annotations

import io
import os

import numpy as np

__all__ = ["CannotWrite", "write", "read_forces", "check_outputs", "route_file", "drive_file"]


class CannotWrite(Exception):
    """An output file that the operating system refused, with its path and reason."""

    def __init__(self, path, reason: str):
        super().__init__(f"cannot write {path}: {reason}")


def write(path, write) -> None:
    """``write(path)``, an OSError at the write itself (a special or read-only filesystem, a full
    disk: cases that ``os.access`` passes, as root always) becoming :class:`CannotWrite`."""
    try:
        write(path)
    except OSError as exc:
        raise CannotWrite(exc.filename or path, exc.strerror or str(exc)) from None


def read_forces(path: str, newtons: bool) -> tuple[np.ndarray, np.ndarray]:
    """The two force columns of a CSV file: f0,fl (units of EA) or F0,FL (newtons).

    Reads what spreadsheets write: a UTF-8 byte-order mark, spaces around the column names, and
    semicolons instead of commas.
    """
    import csv

    want = ("F0", "FL") if newtons else ("f0", "fl")
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            text = fh.read()
    except OSError as exc:
        raise ValueError(f"data: cannot read {path!r} ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise ValueError(f"data: {path!r} is not a UTF-8 text file") from None
    first = text.splitlines()[0] if text.strip() else ""
    delimiter = ";" if first.count(";") > first.count(",") else ","
    reader = csv.reader(io.StringIO(text), delimiter=delimiter)
    header = [h.strip() for h in next(reader, [])]
    rows = [r for r in reader if any(c.strip() for c in r)]
    if any(c not in header for c in want):
        found = ", ".join(repr(h) for h in header) or "none"
        raise ValueError(f"data must have columns {want[0]},{want[1]}" + (" (newtons, with --belt)" if newtons else "")
                         + f"; found {found}")
    if not rows:
        raise ValueError(f"data: {path} has no rows (only the header {delimiter.join(header)})")
    cols = [header.index(c) for c in want]
    try:
        return tuple(np.array([float(r[i].strip()) for r in rows]) for i in cols)
    except (IndexError, ValueError):
        raise ValueError(f"data: every {want[0]} and {want[1]} must be a number") from None


def _check_plot_format(path: str) -> None:
    """``--plot``: a file name whose extension matplotlib can write, checked before any work."""
    from matplotlib.backend_bases import FigureCanvasBase

    kinds = FigureCanvasBase.get_supported_filetypes()
    ext = os.path.splitext(path)[1].lstrip(".").lower()
    if ext not in kinds:
        raise ValueError(f"--plot {path}: " + (f"no picture format .{ext}" if ext else "no file extension")
                         + f"; use one of {', '.join('.' + k for k in sorted(kinds))}")


def _check_output(path: str | None, option: str) -> None:
    """A file the command will write: its folder must exist and it must not be a folder itself.

    Only what can be told before the work; a write that the system refuses all the same (a
    read-only or special filesystem, a full disk, as root where permission bits do not apply)
    is caught at the write itself (:func:`write`).
    """
    if path is None:
        return
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ValueError(f"{option} {path}: is a directory, not a file")
    if not os.path.isdir(folder):
        raise ValueError(f"{option} {path}: no such directory {folder}")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{option} {path}: cannot write in {folder}")


def check_outputs(args) -> None:
    """Every output path of the command, and the picture format, before any work."""
    for option in ("out", "npz", "plot", "profile"):
        if getattr(args, option, None) is not None and not (args.cmd == "figures" and option == "out"):
            _check_output(getattr(args, option), f"--{option}")
    if getattr(args, "plot", None) is not None:
        _check_plot_format(args.plot)
    if args.cmd == "figures":
        if os.path.exists(args.out) and not os.path.isdir(args.out):
            raise ValueError(f"--out {args.out}: is a file, not a directory")
        parent = os.path.dirname(os.path.abspath(args.out))
        if not os.path.isdir(parent):
            raise ValueError(f"--out {args.out}: no such directory {parent}")


def route_file(args):
    """The route of a TOML file and its rod (:class:`capstan_ocp.RouteScene`): the options', else the
    file's, else the length rule's (:func:`capstan_ocp.default_length`)."""
    from .routes import RouteScene

    return RouteScene.of(RouteScene.from_toml(args.file), args.xi, args.ell, args.extensible)


def drive_file(args):
    """The drive of a TOML file (:meth:`capstan_ocp.BeltDrive.from_toml`) and the bending stiffness to
    solve it with: ``--xi``, else the file's ``xi``, else None (the string limit); None with ``--string``.

    Raises
    ------
    ValueError
        Naming the file where its ``xi`` is not a finite number > 0.
    """
    import math

    from .drives import FILE_TYPES, SOLVE_TYPES, BeltDrive
    from .files import read_toml

    drive = BeltDrive.from_toml(args.file)
    if getattr(args, "string", False):
        return drive, None
    if args.xi is not None:
        return drive, args.xi
    keys = {**FILE_TYPES, **SOLVE_TYPES}
    xi = read_toml(args.file, "drive", ("pulley",) + tuple(keys), keys).get("xi")
    if xi is not None and not (math.isfinite(xi) and xi > 0):
        raise ValueError(f"drive file {args.file}: xi must be a finite number > 0 (I / (A H^2); 1/12 for a "
                         f"rectangle), got {xi!r}")
    return drive, (None if xi is None else float(xi))
