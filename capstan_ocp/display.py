"""Notebook and terminal manners of the result objects: short reprs, HTML tables, progress bars.

A repr is at most :data:`MAX_LINES` lines, whatever the size of the result (a profile of
10^5 nodes, a sweep of 10^4 points); the arrays stay one attribute away. ``_repr_html_``
gives the same content as a small table for Jupyter.
"""
from __future__ import annotations

import sys

import numpy as np

__all__ = ["MAX_LINES", "PROGRESS_FROM", "clipped", "html_table", "number", "progress_bar", "span"]

#: The longest a repr may be.
MAX_LINES = 15


def number(v, digits: int = 6) -> str:
    """A scalar for a table cell: ``-`` for None or NaN."""
    if v is None:
        return "-"
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return "-" if np.isnan(v) else f"{float(v):.{digits}g}"
    return str(v)


def span(a: np.ndarray) -> str:
    """``min .. max`` of the finite values of an array."""
    a = np.asarray(a, dtype=float)
    a = a[np.isfinite(a)]
    return "-" if a.size == 0 else f"{a.min():.4g} .. {a.max():.4g}"


def clipped(lines: list[str], more: str = "") -> str:
    """The lines, cut to :data:`MAX_LINES` with a last line saying how many were left out."""
    if len(lines) <= MAX_LINES:
        return "\n".join(lines)
    keep = lines[:MAX_LINES - 1]
    return "\n".join(keep + [f"  ... {len(lines) - len(keep)} more lines{more}"])


def html_table(title: str, rows: list[tuple[str, str]], header: tuple[str, ...] | None = None,
               body: list[tuple] | None = None) -> str:
    """An HTML block: a bold title, a two-column table of ``(name, value)`` rows, and an optional
    second table with ``header`` and ``body`` rows."""
    import html  # (at first use: a solve needs no HTML)

    esc = html.escape
    out = [f"<div><b>{esc(title)}</b>", "<table>"]
    out += [f"<tr><th style='text-align:left'>{esc(k)}</th><td style='text-align:left'>{esc(v)}</td></tr>"
            for k, v in rows]
    out.append("</table>")
    if header and body is not None:
        out.append("<table><tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>")
        out += ["<tr>" + "".join(f"<td>{esc(str(c))}</td>" for c in r) + "</tr>" for r in body]
        out.append("</table>")
    out.append("</div>")
    return "\n".join(out)


def _in_notebook() -> bool:
    """True inside a Jupyter kernel (where stderr is not a terminal, yet a progress bar shows)."""
    shell = sys.modules.get("IPython")
    try:
        ip = shell.get_ipython() if shell is not None else None
    except Exception:  # pragma: no cover - an odd IPython
        return False
    return ip is not None and type(ip).__name__ == "ZMQInteractiveShell"


#: Lines of at least this many points show a progress bar by default (on a terminal or in a notebook).
PROGRESS_FROM = 20


def progress_bar(n: int, progress, desc: str, unit: str = "point"):
    """A tqdm bar (``tqdm.auto``: a widget in a notebook, text on a terminal) or None.

    ``progress``: True or False, or None for the default: a bar for :data:`PROGRESS_FROM` points
    or more, on a terminal or in a notebook. tqdm is imported only when a bar is drawn.
    """
    if progress is None:
        progress = n >= PROGRESS_FROM and (sys.stderr.isatty() or _in_notebook())
    if not progress:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=n, desc=desc, unit=unit, leave=False)
