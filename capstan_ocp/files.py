"""Small input and output files: the TOML of a belt (:meth:`capstan_ocp.Belt.from_toml`) or a
route (:meth:`capstan_ocp.Route.from_toml`), and strict JSON (:func:`json_text`)."""
from __future__ import annotations

import json
import math

import numpy as np

__all__ = ["read_toml", "json_ready", "json_text"]


def read_toml(path, what: str, allowed: tuple) -> dict:
    """The table of a TOML file, its keys checked against ``allowed``.

    Raises
    ------
    ValueError
        Naming the file (``"<what> file <path>"``) when it cannot be read, is not TOML, or has
        keys outside ``allowed``.
    """
    try:
        import tomllib
    except ModuleNotFoundError:  # pragma: no cover - Python 3.10
        import tomli as tomllib
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except OSError as exc:
        raise ValueError(f"{what} file {path}: cannot read it ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{what} file {path}: not TOML ({exc})") from None
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        raise ValueError(f"{what} file {path}: unknown keys {', '.join(unknown)} (allowed: {', '.join(allowed)})")
    return data


def json_ready(obj):
    """``obj`` with what strict JSON (RFC 8259) cannot hold replaced: NaN and +-inf by None.

    Dicts, lists and tuples are walked; numpy arrays and scalars become lists and Python numbers.
    Keys are kept as they are.
    """
    if isinstance(obj, dict):
        return {k: json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_ready(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    return obj


def json_text(obj, **kwargs) -> str:
    """Strict JSON text of ``obj``: ``null`` where a number is NaN or infinite, never ``NaN``.

    ``kwargs`` go to :func:`json.dumps` (``indent``, ``sort_keys``); ``allow_nan=False`` makes a
    non-finite number that escaped :func:`json_ready` an error rather than invalid JSON.
    """
    return json.dumps(json_ready(obj), allow_nan=False, **kwargs)
