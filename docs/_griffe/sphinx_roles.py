"""A griffe extension for the API reference: the docstrings' Sphinx roles become links.

The docstrings follow numpydoc and cross-reference with Sphinx roles (``:func:`solve```,
``:class:`~capstan_ocp.Scene```), which mkdocstrings would print as literal text. Each role is
rewritten, before rendering, as an optional autorefs link to the object it names: resolved from
the docstring's own module, its class, then the package's public names. A target the reference
does not render (a private helper) stays as code, without a warning.
"""
from __future__ import annotations

import importlib
import re

import griffe

ROLE = re.compile(r":(?:py:)?(func|class|meth|mod|attr|data|exc|obj):`(~?)([^`<>]+?)`")


def _exists(path: str) -> bool:
    """Whether ``path`` (``pkg.module.name.attr``) names an importable object."""
    parts = path.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        try:
            for attr in parts[i:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return False
        return True
    return False


def _resolved(target: str, obj: griffe.Object) -> str | None:
    module = obj.module.path if obj.module is not None else ""
    owners = [o.path for o in (obj, obj.parent) if o is not None and o.is_class]
    candidates = [target] if target.startswith("capstan_ocp") else []
    candidates += [f"{owner}.{target}" for owner in owners] + [f"{module}.{target}", f"capstan_ocp.{target}"]
    return next((c for c in candidates if _exists(c)), None)


class SphinxRoles(griffe.Extension):
    """Rewrites ``:role:`target``` in every docstring as an optional cross-reference."""

    def on_instance(self, *, obj: griffe.Object, **kwargs) -> None:
        if obj.docstring is None or ":" not in obj.docstring.value:
            return

        def link(match: re.Match) -> str:
            _, tilde, target = match.groups()
            shown = target.rsplit(".", 1)[-1] if tilde else target
            path = _resolved(target, obj)
            if path is None:
                return f"`{shown}`"
            return f'<autoref identifier="{path}" optional><code>{shown}</code></autoref>'

        obj.docstring.value = ROLE.sub(link, obj.docstring.value)
