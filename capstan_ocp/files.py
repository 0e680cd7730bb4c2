"""Small input files: the TOML of a belt (:meth:`capstan_ocp.Belt.from_toml`) or a route
(:meth:`capstan_ocp.Route.from_toml`)."""
from __future__ import annotations

__all__ = ["read_toml"]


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
