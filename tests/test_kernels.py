"""The compiled kernels of a sweep step (capstan_ocp.kernels, kernels.c): the same doubles as the
Python and numpy code they stand in for, on gradings and on rods that touch themselves or not."""
import shutil

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp import collocation, compiled, kernels, margins
from capstan_ocp.compiled import CACHE_ENV
from test_self_contact import _hairpin, _wiggly, brute_margin

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="no gcc: the kernels are compiled")


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    """kernels.c compiled into a fresh cache, and the two ways to run each kernel: ``use(None)``
    for the Python code, ``use(lib)`` for the library."""
    mp = pytest.MonkeyPatch()
    mp.setenv(CACHE_ENV, str(tmp_path_factory.mktemp("kernel_cache")))
    mp.setattr(compiled, "_c_libraries", {})
    mp.setenv(compiled.ENV, "1")
    mp.setattr(kernels, "_state", {})
    try:
        out = kernels.kernels()
        mp.delenv(compiled.ENV)  # (the sweeps below evaluate as CasADi does: nothing else is compiled)
        assert out is not None
        yield out
    finally:
        mp.undo()


def _use(monkeypatch, lib):
    monkeypatch.setattr(kernels, "_state", {"lib": lib})


def test_off_by_default(monkeypatch):
    monkeypatch.delenv(compiled.ENV, raising=False)
    monkeypatch.setattr(kernels, "_state", {})
    assert kernels.kernels() is None


@pytest.mark.parametrize("n", [1, 2, 5, 8, 16, 17, 32, 40])
def test_graded_widths_are_the_same_doubles(lib, monkeypatch, n):
    """From first = 1e-300 (beta at its cap, 700) to a hair below 1 / n_ref (beta at 1e-9), both ways."""
    firsts = np.concatenate([np.geomspace(1e-300, 0.0999999, 400), 0.1 - np.geomspace(1e-16, 1e-3, 40),
                             [0.02, 0.05, 0.099]])
    runs = {}
    for way in (None, lib):
        _use(monkeypatch, way)
        runs[way is None] = [collocation.graded_widths(n, f, toward, n_ref)
                             for f in firsts for toward in ("start", "end") for n_ref in (10, 7)]
    differ = sum(not np.array_equal(a, b) for a, b in zip(runs[True], runs[False]))
    assert differ == 0
    assert all(abs(w.sum() - 1) < 1e-14 and np.all(w > 0) for w in runs[False])


def _lines():
    out = []
    for d in (1, 5, 20):
        r = co.sweep(np.geomspace(1e-4, 0.3, 12), d, 0.35, error=False)
        out += [s.centre_line() for s in r.solutions]
    for phi in (300, 350):  # (arms that cross below the cylinder: negative margins)
        r = co.sweep(np.geomspace(1e-3, 0.1, 6), 5, 0.35, phi=np.radians(phi), error=False)
        out += [s.centre_line() for s in r.solutions if s is not None]
    lines = [(c["s"], c["x"], c["y"]) for c in out]
    rng = np.random.default_rng(3)
    lines += [_wiggly(rng, m) for m in (3, 20, 100, 300) for _ in range(8)]
    lines += [_hairpin(g) for g in (0.5, 1.0, 1.2, 1.5, 2.0, 2.6)]
    return lines


def test_the_self_contact_margin_is_the_same_double(lib, monkeypatch):
    """On the rods of sweeps (some past a full turn, crossing), random polylines and hairpins: the
    kernel's margin is numpy's to the bit, and the brute force's on the small ones."""
    lines = _lines()
    got = {}
    for way in (None, lib):
        _use(monkeypatch, way)
        got[way is None] = [margins.self_contact_margin(*line) for line in lines]
    assert got[True] == got[False]
    assert sum(v < margins.SELF_CONTACT_CAP for v in got[False]) >= 10  # (culling and distances both tried)
    for line, v in zip(lines, got[False]):
        if line[0].size <= 120:
            assert v == pytest.approx(brute_margin(*line), abs=1e-14)


def test_a_knot_not_finite_is_left_to_numpy(lib, monkeypatch):
    s, x, y = _hairpin(1.2)
    x = x.copy()
    x[5] = np.nan
    assert np.isnan(kernels.self_contact_margin(lib, s, x, y, margins.SELF_CONTACT_GAP, margins.SELF_CONTACT_CAP))
    runs = []
    for way in (None, lib):
        _use(monkeypatch, way)
        runs.append(margins.self_contact_margin(s, x, y))
    assert runs[0] == runs[1] or (np.isnan(runs[0]) and np.isnan(runs[1]))
