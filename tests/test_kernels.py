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


def _route_solutions():
    """Solutions of every kind of phase the path kernel reads: one pulley (point contacts, arcs,
    frictionless, thick rods, cut end arms at high loads, extensible), two pulleys on either side,
    three with one in point contact."""
    from capstan_ocp.routes import Pulley, Route

    sols = []
    for d, mu, top in ((1.0, 0.35, 0.3), (5.0, 0.35, 0.3), (20.0, 0.0, 0.3), (5.0, 1.0, 0.1)):
        sols += co.sweep(np.geomspace(1e-4, top, 10), d, mu, error=False).solutions
    sols += co.sweep(np.geomspace(0.05, 0.3, 3), 5.0, 0.35, ell=3000.0, error=False).solutions  # (cut end arms)
    sols += co.sweep(np.geomspace(1e-3, 0.1, 5), 5.0, 0.35, error=False, extensible=True).solutions
    sols += co.sweep(np.geomspace(1e-3, 0.1, 5), 5.0, 0.35, phi=np.radians(250), error=False).solutions
    two = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")], (0.0, -1.0),
                (0.0, 1.0))
    sols += co.sweep_route(np.geomspace(1e-3, 0.05, 5), two, error=False).solutions
    three = Route([Pulley((0.0, 0.0), 5.0, 0.3, "right"), Pulley((60.0, -10.0), 5.0, 0.0, "left"),
                   Pulley((120.0, 0.0), 5.0, 0.3, "right")], (0.0, -1.0), (0.0, -1.0))
    sols += co.sweep_route(np.geomspace(1e-3, 0.05, 4), three, error=False).solutions
    return [s for s in sols if s is not None]


def _numpy_trig_is_libm(sols) -> bool:
    """Whether numpy's float64 cos and sin are the C library's on these arcs' angles (they are where
    numpy has no vector version of its own: x86-64 without AVX-512)."""
    import math

    alphas = np.concatenate([np.linspace(-10.0, 10.0, 2001)] +
                            [np.asarray(s.values[f"{ph.name}.alpha0"]) for s in sols for ph in s.nlp_regime.phases
                             if f"{ph.name}.alpha0" in s.values])
    return all(np.cos(a) == math.cos(a) and np.sin(a) == math.sin(a) for a in alphas)


@pytest.mark.filterwarnings("ignore::capstan_ocp.StrainWarning")  # (loads to 0.3: past the strain limit)
def test_the_path_is_the_same_doubles(lib, monkeypatch):
    """kernels.c's route_path against route_paths._phase_parts, column by column, on the phases of
    every kind (arms, arcs with and without friction, either side, a thick rod, the extensible rod,
    two and three pulleys), and the whole path (cut end arms prolonged, contacts) both ways."""
    from capstan_ocp import route_paths

    sols = _route_solutions()
    assert {k for s in sols for k in s.kinds} >= {"point", "arc"}
    assert any(s.cut > 0 for s in sols) and any(len(s.route.pulleys) == 3 for s in sols)
    exact = _numpy_trig_is_libm(sols)
    paths = {}
    for way in (None, lib):
        _use(monkeypatch, way)
        paths[way is None] = [route_paths._path_of(s) for s in sols]
    keys = ("s", "x", "y", "th", "kappa", "nx", "ny")
    ran = 0
    for s, numpy_path, kernel_path in zip(sols, paths[True], paths[False]):
        body = kernels.route_path(lib, s.values, s.params, s.sigma)
        pairs = [(getattr(kernel_path, k), getattr(numpy_path, k)) for k in keys]
        if body is not None:  # (None: a half rod's mirrored values, not a problem's own; numpy's path)
            ran += 1
            pairs += list(zip(body, [np.concatenate(col) for col in zip(*route_paths._phase_parts(s))]))
        for key, (got, want) in zip(keys + keys, pairs):
            if exact or key in ("s", "kappa"):
                assert np.array_equal(got, want), key
            else:  # (numpy's own vector cos and sin: within an ulp or two of the C library's)
                np.testing.assert_allclose(got, want, rtol=0, atol=1e-15 * (1 + np.abs(want).max()))
        assert kernel_path.contacts == numpy_path.contacts and kernel_path.fl == numpy_path.fl
    assert ran >= len(sols) - 12  # (the frictionless line's points are the half rod's)


def test_the_path_kernel_needs_a_problems_own_values(lib, monkeypatch):
    """Values that are not a problem's own (a pickled or copied solution's: a plain dict) leave the
    path to numpy, with the same columns."""
    import pickle

    from capstan_ocp import route_paths
    from capstan_ocp.assembler import Outputs

    s = co.solve(0.02, 5.0, 0.35)
    assert isinstance(s.values, Outputs)
    again = pickle.loads(pickle.dumps(s))
    assert type(again.values) is dict and again.values.keys() == s.values.keys()
    assert kernels.route_path(lib, again.values, again.params, again.sigma) is None
    _use(monkeypatch, lib)
    a, b = route_paths._path_of(s), route_paths._path_of(again)
    assert all(np.array_equal(getattr(a, k), getattr(b, k)) for k in ("s", "x", "y", "th", "kappa", "nx", "ny"))


@pytest.mark.parametrize("degree", [2, 3, 5])
def test_the_collocation_interpolation_is_the_same_doubles(lib, monkeypatch, degree):
    """interp_columns on collocation nodes (a resampled start, carried with the predictor's points):
    kernels.c's sums against numpy's gather and sum, on graded meshes onto finer, coarser and shifted
    ones, with a NaN column kept to its interval."""
    from capstan_ocp import layout

    rng = np.random.default_rng(7)
    cases = []
    for n_from, n_to, rows in ((16, 16, 4), (16, 32, 24), (32, 16, 6), (8, 40, 1), (1, 3, 5)):
        x_from = collocation.nodes(collocation.graded_widths(n_from, 0.01, "start"), degree)
        x_to = collocation.nodes(collocation.graded_widths(n_to, 0.02, "end"), degree)
        A = rng.standard_normal((rows, x_from.size)) * 10.0 ** rng.integers(-5, 5, (rows, 1))
        cases.append((A, x_from, x_to))
    A = cases[1][0].copy()
    A[3, A.shape[1] // 2] = np.nan
    cases.append((A, cases[1][1], cases[1][2]))
    got = {}
    for way in (None, lib):
        _use(monkeypatch, way)
        got[way is None] = [layout.interp_columns(A, x, y, degree) for A, x, y in cases]
    for a, b in zip(got[True], got[False]):
        assert a.shape == b.shape and np.array_equal(a, b, equal_nan=True)
    nans = np.isnan(got[False][-1])
    assert 0 < nans[3].sum() < 10 and not nans[np.arange(24) != 3].any()  # (its interval's new nodes only)
