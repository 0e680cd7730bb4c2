"""What the benches that split a run into its parts share: a function wrapped to time its calls."""
from __future__ import annotations

import functools
import time


def timed(owner, name: str, label: str, spent: dict, *, calls: dict | None = None, note=None,
          notes: list | None = None) -> None:
    """Replace ``owner.name`` by a wrapper that adds each call's wall time to ``spent[label]``.

    ``calls[label]`` counts the calls, if given; ``note(*args)``, if given, names each call, and
    ``(note(*args), milliseconds)`` is appended to ``notes``. ``spent`` and ``calls`` are counters
    (``collections.Counter`` or ``defaultdict(float)``): the wrapper's own cost, about 1 us a call,
    is in them too.
    """
    f = getattr(owner, name)

    @functools.wraps(f)
    def g(*a, **k):
        t = time.perf_counter()
        try:
            return f(*a, **k)
        finally:
            dt = time.perf_counter() - t
            spent[label] += dt
            if calls is not None:
                calls[label] += 1
            if note is not None:
                notes.append((note(*a), round(1e3 * dt, 1)))
    setattr(owner, name, g)
