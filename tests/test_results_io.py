"""Results with manners: short reprs, HTML tables, round trips through files, tables with names."""
import json
import math

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.display import MAX_LINES
from capstan_ocp.sweeps import COLUMNS


@pytest.fixture(scope="module")
def line():
    return co.sweep(np.geomspace(1e-3, 5e-2, 24), 5.0, 0.35)


def _same(a, b) -> bool:
    """Equal dicts, NaN equal to NaN (as JSON writes both)."""
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def _short(obj, limit=MAX_LINES):
    text = repr(obj)
    assert len(text.splitlines()) <= limit, text
    assert len(text) < 2500, len(text)
    html = obj._repr_html_()
    assert html.startswith("<div>") and html.endswith("</div>") and len(html) < 8000
    return text


def test_reprs_are_short(solve_cached, line):
    sol = solve_cached(2e-2, 5.0, 0.35)
    assert "fl/f0    2.198551443" in _short(sol)
    assert "2.198551443" in sol._repr_html_()
    assert "323 (67 knots)" in _short(sol.profile)
    big = co.solve(1e-3, 250.0, 0.15, ell=3480.0, mesh=co.Mesh(64, 128, 5))  # 1283 nodes
    assert len(big.profile.s) > 1000
    _short(big.profile)
    text = _short(line)
    assert "24 along f0: 24 admissible" in text
    f0 = np.array([5e-3, 1e-2, 2e-2])
    fit = co.fit_friction(f0, np.array([co.solve(f, 5.0, 0.35).fl for f in f0]), 5.0, mu0=0.3)
    assert "mu" in _short(fit)
    si = co.solve_si(co.BELTS["steel"], 9.81)
    assert "FL = 15.2646 N" in _short(si)


def test_sweep_repr_counts_failures():
    res = co.sweep([1e-7, 1e-2], 5.0, 0.35, error=False)  # below the pole: the first load has no equilibrium
    assert "1 failed" in repr(res) and "first failure: no admissible equilibrium" in repr(res)


def test_solution_round_trip(solve_cached, tmp_path):
    for sol in (solve_cached(2e-2, 5.0, 0.35), solve_cached(2e-3, 5.0, 0.35), solve_cached(2e-2, 5.0, 0.0)):
        path = tmp_path / "sol.json"
        sol.to_json(path)
        back = co.Solution.from_json(path)
        assert _same(back.as_dict(), sol.as_dict())
        for k in back.profile.FIELDS:
            assert np.array_equal(getattr(back.profile, k), getattr(sol.profile, k)), k
        assert _same(back.sensitivities(), sol.sensitivities())
        again = co.Solution.from_dict(json.loads(json.dumps(sol.to_dict())))
        assert _same(again.as_dict(), sol.as_dict())
    with pytest.raises(ValueError, match="not a capstan_ocp solution"):
        co.Solution.from_dict({"format": "other"})


def _strict(text: str):
    """json.loads that refuses NaN and Infinity, as strict parsers (RFC 8259) do."""
    def refuse(constant):
        raise ValueError(f"not strict JSON: {constant}")

    return json.loads(text, parse_constant=refuse)


def test_json_is_strict_and_comes_back(solve_cached, tmp_path):
    """to_json writes null where a number is NaN (an arc solution has no s_a); from_json
    reads it back as NaN, so the round trip is the same solution."""
    sol = solve_cached(2e-2, 5.0, 0.35)
    assert np.isnan(sol.contacts[0].s_a)  # there is a NaN to write
    d = _strict(sol.to_json())
    assert d["contacts"][0]["s_a"] is None
    back = co.Solution.from_json(sol.to_json())
    assert np.isnan(back.contacts[0].s_a) and back.s_a is None
    assert _same(back.as_dict(), sol.as_dict())
    res = co.sweep([2e-3, 2e-2], 5.0, 0.35, error=False)
    res.to_npz(tmp_path / "s.npz")
    with np.load(tmp_path / "s.npz") as z:
        for text in z["solutions"]:
            _strict(str(text))
    assert co.SweepResult.from_npz(tmp_path / "s.npz").rows() == res.rows()


def test_the_one_strict_json_writer():
    from capstan_ocp.files import json_ready, json_text

    data = {"a": math.nan, "b": [1.0, math.inf, -math.inf], "c": np.array([0.5, np.nan]), "d": np.float64(2.5),
            "e": np.int64(3), "f": (np.bool_(True), None, "x"), "g": {"h": np.float32("nan")}}
    assert _strict(json_text(data)) == {"a": None, "b": [1.0, None, None], "c": [0.5, None], "d": 2.5, "e": 3,
                                        "f": [True, None, "x"], "g": {"h": None}}
    assert json_ready(data)["d"] == 2.5 and type(json_ready(data)["e"]) is int


def test_alternatives_round_trip():
    sol = co.solve(5.6e-4, 5.0, 0.35, phi=math.radians(300), error=False)
    assert sol.alternatives
    back = co.Solution.from_json(sol.to_json())
    assert [a.ratio for a in back.alternatives] == [a.ratio for a in sol.alternatives]


def test_sweep_round_trips(line, tmp_path):
    rows = line.rows()
    from_text = co.SweepResult.from_csv(line.to_csv())
    line.to_csv(tmp_path / "s.csv")
    from_file = co.SweepResult.from_csv(tmp_path / "s.csv")
    for back in (from_text, from_file):
        assert back.vary == "f0" and len(back) == len(line)
        assert back.rows() == rows  # every column, floats to the last bit (written with repr)
        assert np.array_equal(back.ok, line.ok) and back.f0_star == line.f0_star
        assert back[0] is None and "no solutions" in repr(back)
    line.to_npz(tmp_path / "s.npz")
    back = co.SweepResult.from_npz(tmp_path / "s.npz")
    assert back.rows() == rows and back.vary == "f0"
    assert np.array_equal(back[5].profile.x, line[5].profile.x)


def test_sweep_round_trip_keeps_failures_and_vary(tmp_path):
    res = co.sweep([0.2, 0.3, 0.4], 5.0, vary="mu", f0=0.02, error=False)
    back = co.SweepResult.from_csv(res.to_csv())
    assert back.vary == "mu" and np.allclose(back.values, [0.2, 0.3, 0.4])
    failed = co.sweep([1e-7, 1e-2], 5.0, 0.35, error=False)
    failed.to_npz(tmp_path / "f.npz")
    for back in (co.SweepResult.from_csv(failed.to_csv()), co.SweepResult.from_npz(tmp_path / "f.npz")):
        assert list(back.ok) == [False, True] and back.reasons[0] == failed.reasons[0]
    with pytest.raises(ValueError, match="not a sweep table"):
        co.SweepResult.from_csv("a,b\n1,2\n")


def test_extensible_is_a_bool_in_tables(tmp_path):
    res = co.sweep([1e-2, 2e-2], 5.0, 0.35, extensible=True, error=False)
    assert res.column("extensible").dtype == bool and res.column("extensible").all()
    assert res.rows()[0]["extensible"] is True
    assert ",True," in res.to_csv().splitlines()[1]
    assert res.to_pandas()["extensible"].dtype == bool
    res.to_npz(tmp_path / "e.npz")
    assert co.SweepResult.from_npz(tmp_path / "e.npz").rows()[0]["extensible"] is True


def test_profile_tables(solve_cached, tmp_path):
    p = solve_cached(2e-2, 5.0, 0.35).profile
    df = p.to_pandas()
    assert list(df.columns) == [*p.FIELDS, "phase", "knot"] and len(df) == len(p.s)
    assert np.array_equal(df["x"].to_numpy(), p.x) and df["knot"].dtype == bool
    p.to_csv(tmp_path / "p.csv")
    import pandas as pd

    back = pd.read_csv(tmp_path / "p.csv")
    assert np.array_equal(back["kappa"].to_numpy(), p.kappa)  # repr() keeps every digit


def test_classic_means_exp_mu_phi_everywhere(solve_cached):
    sol = solve_cached(2e-2, 5.0, 0.35)
    assert sol.as_dict()["classic"] == sol.scene.classic == math.exp(0.35 * math.pi)
    f0 = np.array([5e-3, 1e-2, 2e-2])
    fl = np.array([co.solve(f, 5.0, 0.35).fl for f in f0])
    fit = co.fit_friction(f0, fl, 5.0, mu0=0.3)
    assert math.isclose(fit.classic, math.exp(fit.mu * math.pi), rel_tol=1e-15)
    assert np.allclose(fit.mu_classic, np.log(fl / f0) / math.pi)
    assert co.solve_si(co.BELTS["steel"], 9.81).classic == math.exp(0.15 * math.pi)
    assert "classic" in COLUMNS


def test_sweep_grid_is_a_named_dataset():
    xr = pytest.importorskip("xarray")
    f0s, ds = np.geomspace(1e-3, 5e-2, 5), np.array([2.0, 5.0])
    grid = co.sweep_grid(f0s, ds, mu=0.35, max_workers=2)
    assert isinstance(grid, xr.Dataset) and grid.ratio.dims == ("d", "f0")
    assert np.array_equal(grid.f0.values, f0s) and np.array_equal(grid.d.values, ds)
    for d in ds:  # each row is the sweep of its diameter
        line = co.sweep(f0s, d, 0.35, error=False)
        assert np.allclose(grid.ratio.sel(d=d).values, line.ratio, rtol=1e-9)
        assert math.isclose(float(grid.f0_star.sel(d=d)), line.f0_star, rel_tol=1e-9)
        assert list(grid.regime.sel(d=d).values) == list(line.column("regime"))
    assert grid.attrs["mu"] == 0.35 and grid.attrs["over"] == "d"
    by_mu = co.sweep_grid(f0s[:2], [0.2, 0.4], over="mu", d=5.0, max_workers=1)
    assert by_mu.ratio.dims == ("mu", "f0")
    with pytest.raises(ValueError, match="over must be"):
        co.sweep_grid(f0s, ds, over="f0", mu=0.35)
    with pytest.raises(ValueError, match="d is the grid's second parameter"):
        co.sweep_grid(f0s, ds, d=5.0, mu=0.35)


def test_progress_shows_in_a_notebook(monkeypatch):
    from capstan_ocp import display

    class ZMQInteractiveShell:  # what a Jupyter kernel's get_ipython() returns
        pass

    class FakeIPython:
        @staticmethod
        def get_ipython():
            return ZMQInteractiveShell()

    monkeypatch.setattr(display.sys.stderr, "isatty", lambda: False, raising=False)
    assert display.progress_bar(50, None, "x") is None
    monkeypatch.setitem(display.sys.modules, "IPython", FakeIPython)
    bar = display.progress_bar(50, None, "x")
    assert bar is not None and type(bar).__module__.startswith("tqdm")
    bar.close()
    assert display.progress_bar(5, None, "x") is None  # short lines stay quiet


def test_every_margin_of_a_point_is_in_its_row_and_an_older_table_loads():
    """The table's margin columns are the solutions' margins (the route's names since 0.12), each
    value the solution's; a table that release 0.11 wrote (the cylinder's margin names, no
    margin_fl) reads back under today's names."""
    res = co.sweep([2e-3, 2e-2], 5.0, 0.35, error=False)
    for row, sol in zip(res.rows(), res):
        assert set(f"margin_{k}" for k in sol.margins) <= set(row), set(sol.margins)
        for k, v in sol.margins.items():
            assert row[f"margin_{k}"] == v, k
    old = {"margin_wrap_arc0": "margin_wrap", "margin_p2_arc0": "margin_p2", "margin_clearance0": "margin_clearance",
           "margin_curvature_a0": "margin_curvature_a", "margin_curvature_c0": "margin_curvature_c",
           "margin_lambda_a0": "margin_lambda_a", "margin_lambda_b0": "margin_lambda_b",
           "margin_lambda_c0": "margin_lambda_c"}
    lines = res.to_csv().splitlines()
    header = [old.get(c, c) for c in lines[0].split(",") if c not in ("margin_fl", "stable")]
    keep = [i for i, c in enumerate(lines[0].split(",")) if c not in ("margin_fl", "stable")]
    body = [",".join(line.split(",")[i] for i in keep) for line in lines[1:]]
    back = co.SweepResult.from_csv("\n".join([",".join(header), *body]) + "\n")
    for a, b in zip(back.rows(), res.rows()):
        assert a["margin_wrap_arc0"] == b["margin_wrap_arc0"] and a["margin_clearance0"] == b["margin_clearance0"]
        assert a["margin_fl"] is None
