"""Small input and output files: the TOML of a belt (:meth:`capstan_ocp.BeltScene.from_toml`) or a
route (:meth:`capstan_ocp.RouteScene.from_toml`), and strict JSON (:func:`json_text`)."""
from __future__ import annotations

import json
import math

import numpy as np

__all__ = ["read_toml", "check_types", "TYPES", "json_ready", "json_text"]


#: The value types a scene file's key can want, by name, with the test of a parsed TOML value.
#: TOML parses ``true`` as a bool, which Python counts as an int: a number here is an int or a
#: float that is not a bool, and a string is never a boolean (``extensible = "no"`` is refused).
TYPES = {
    "boolean": lambda v: isinstance(v, bool),
    "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
    "string": lambda v: isinstance(v, str),
    "pair of numbers": lambda v: (isinstance(v, list) and len(v) == 2
                                  and all(TYPES["number"](x) for x in v)),
    "table": lambda v: isinstance(v, dict),
}


def _kind(v) -> str:
    """How a TOML value reads to a user: its TOML type, and the value."""
    name = {bool: "boolean", int: "integer", float: "float", str: "string", list: "array", dict: "table"}
    return f"{name.get(type(v), type(v).__name__)} {v!r}"


def check_types(data: dict, types: dict, where: str) -> dict:
    """Check the type of each key of ``data`` that ``types`` names; return ``data``.

    Parameters
    ----------
    data : dict
        A table of a parsed file.
    types : dict
        key -> a name of :data:`TYPES` (``"boolean"``, ``"number"``, ``"string"``,
        ``"pair of numbers"``, ``"table"``).
    where : str
        The start of the message (``"route file r.toml: pulley 1"``).

    Raises
    ------
    ValueError
        ``"<where>: <key> must be a <type>, got <its TOML type> <value>"``.

    Examples
    --------
    >>> from capstan_ocp.files import check_types
    >>> check_types({"extensible": "no"}, {"extensible": "boolean"}, "route file r.toml")
    Traceback (most recent call last):
    ...
    ValueError: route file r.toml: extensible must be a boolean (true or false), got string 'no'
    """
    for key, want in types.items():
        if key in data and not TYPES[want](data[key]):
            hint = " (true or false)" if want == "boolean" else ""
            raise ValueError(f"{where}: {key} must be a {want}{hint}, got {_kind(data[key])}")
    return data


def read_toml(path, what: str, allowed, types: dict | None = None) -> dict:
    """The table of a TOML file, its keys checked against ``allowed`` and their types against ``types``.

    Raises
    ------
    ValueError
        Naming the file (``"<what> file <path>"``) when it cannot be read, is not TOML, has
        keys outside ``allowed``, or a key of the wrong type (:func:`check_types`).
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
    return check_types(data, types or {}, f"{what} file {path}")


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

