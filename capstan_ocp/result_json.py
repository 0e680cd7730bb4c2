"""The JSON file of a result: :class:`Saved` writes and reads one (a :class:`~capstan_ocp.solution.Solution`
or a :class:`~capstan_ocp.cylinder_solution.CylinderSolution`) through the result's ``to_dict`` and
``from_dict``; :func:`serial_stats` and :func:`stats_of` carry a solve's statistics there and back."""
from __future__ import annotations

import os

__all__ = ["Saved", "serial_stats", "stats_of", "json_source"]


def serial_stats(stats: dict) -> dict:
    """A solve's statistics as plain values (a :class:`~capstan_ocp.mesh.Mesh` as its fields
    under ``{"Mesh": ...}``), for :meth:`Solution.to_dict` and the route's; :func:`stats_of` reads them back."""
    from dataclasses import asdict

    from .mesh import Mesh

    return {k: ({"Mesh": asdict(v)} if isinstance(v, Mesh) else v) for k, v in stats.items()}


def stats_of(data: dict) -> dict:
    """The statistics that :func:`serial_stats` wrote, each Mesh rebuilt."""
    from .mesh import Mesh

    return {k: (Mesh(**v["Mesh"]) if isinstance(v, dict) and set(v) == {"Mesh"} else v) for k, v in data.items()}


class Saved:
    """JSON files of a result (a :class:`Solution` or a :class:`~capstan_ocp.solution.Solution`),
    written and read through its ``to_dict`` and ``from_dict``."""

    def to_json(self, path=None) -> str | None:
        """:meth:`to_dict` as JSON text, written to ``path`` (or returned without one)."""
        from .files import json_text

        text = json_text(self.to_dict())
        if path is None:
            return text
        with open(path, "w") as fh:
            fh.write(text)
        return None

    @classmethod
    def from_json(cls, source):
        """The result in a JSON file (a path) or JSON text that :meth:`to_json` wrote."""
        import json  # (at first use: a solve reads no file)

        return cls.from_dict(json.loads(json_source(source)))


def json_source(source) -> str:
    """JSON text: ``source`` itself if it is JSON text, else the text of the file it names.

    Raises
    ------
    ValueError
        If ``source`` is neither JSON text nor an existing file.
    """
    text = str(source)
    if not text.lstrip().startswith("{"):
        if not os.path.exists(text):
            raise ValueError(f"source: no such file {text!r}, and not JSON text")
        with open(text) as fh:
            text = fh.read()
    return text
