"""Sweeps by continuation, exports, and many sweeps in separate processes."""
import warnings
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.sweeps import COLUMNS, sweep, sweep_many


def test_sweep_crosses_the_transition_and_matches_single_solves():
    f0s = np.geomspace(1e-3, 5e-2, 15)
    res = sweep(f0s, 5.0, 0.35)
    assert res.ok.all()
    f_star = co.transition_force(5.0, 0.35)
    assert res.f0_star == f_star
    regimes = res.column("regime")
    assert list(regimes) == ["point" if f < f_star else "arc" for f in f0s]
    for i in (0, 7, 14):
        cold = co.solve(f0s[i], 5.0, 0.35)
        assert np.isclose(res.ratio[i], cold.ratio, rtol=1e-10)
    # Continuation: warm starts take fewer Newton steps than a cold start of the same load.
    warm_iters = [s.stats["iterations"] for s in res.solutions[1:]]
    cold = co.solve(f0s[7], 5.0, 0.35).stats  # IPOPT on the 8/16 mesh, then Newton on the default one
    assert np.median(warm_iters) <= cold["cold_iterations"] + cold["iterations"]


def test_sweep_keeps_going_past_failures():
    f0s = [1e-3, 5e-5, 2e-2, 1.2]  # point, below the fold, arc, an arc whose lift-off turns outward
    res = sweep(f0s, 5.0, 0.35)
    assert list(res.ok) == [True, False, True, True]
    assert res.reasons[1].startswith("no admissible equilibrium at f0 = 5e-05")  # a single solve's words
    assert np.isnan(res.ratio[1]) and np.isfinite(res.ratio[0])
    assert res[3].regime == "arc" and res[3].profile.kappa[np.flatnonzero(res[3].profile.phase == 2)[0]] > 0


def test_csv_and_npz_exports(tmp_path):
    res = sweep([1e-3, 2e-2, 5e-5], 5.0, 0.35)  # the last below the fold of the point branch
    res.to_csv(tmp_path / "s.csv")
    lines = (tmp_path / "s.csv").read_text().splitlines()
    assert lines[0].split(",") == list(COLUMNS) and len(lines) == 4
    assert lines[1].split(",")[COLUMNS.index("regime")] == "point"
    res.to_npz(tmp_path / "s.npz")
    z = np.load(tmp_path / "s.npz")
    assert list(z["regime"]) == ["point", "arc", ""]
    assert np.isclose(z["ratio"][1], res.solutions[1].ratio) and np.isnan(z["ratio"][2])
    assert np.allclose(z["f0_star"], res.f0_star) and z["vary"] == "f0"  # f0* of each row's scene


def test_bad_load_in_a_sweep_is_a_value_error():
    with pytest.raises(ValueError, match="^f0 must be > 0"):
        sweep([1e-3, -1.0], 5.0, 0.35)


def test_many_sweeps_in_processes_match_serial():
    f0s = np.geomspace(1e-3, 3e-2, 6)
    lines = [dict(d=5.0, mu=0.35), dict(d=10.0, mu=0.35), dict(d=5.0, mu=0.0, xi=1 / 16)]
    with ProcessPoolExecutor(max_workers=2) as pool:  # any Executor of processes will do
        par = sweep_many(f0s, lines, executor=pool)
    assert len(par) == 3
    for line, r in zip(lines, par):
        serial = sweep(f0s, **line)
        assert np.allclose(r.ratio, serial.ratio, rtol=1e-10)
        assert r.scene.xi == line.get("xi", 1 / 12)


def test_progress_bar_on_request_and_silent_off_a_terminal(capsys):
    f0s = np.geomspace(1e-3, 2e-2, 25)
    sweep(f0s, 5.0, 0.35, progress=True, error=False)
    err = capsys.readouterr().err
    assert "sweep d=5 mu=0.35" in err and "0/25" in err and "load/s" in err
    sweep(f0s, 5.0, 0.35, error=False)  # default: only on a terminal (pytest's stderr is not one)
    assert capsys.readouterr().err == ""


def test_sweep_result_is_a_sequence_of_solutions():
    f0s = [5e-5, 1e-3, 2e-2]  # the first below the fold: no equilibrium
    res = co.sweep(f0s, 5.0, 0.35, error=False)
    assert len(res) == 3 and res[0] is None and isinstance(res[1], co.Solution)
    assert [s is not None for s in res] == list(res.ok)
    assert res[2].regime == "arc" and res[-1] is res[2]
    assert co.sweep is sweep and co.sweep_many is sweep_many  # the top level


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    res = co.sweep([1e-3, 2e-2, 5e-5], 5.0, 0.35, error=False)
    df = res.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(COLUMNS) and len(df) == 3
    assert np.allclose(df["ratio"].to_numpy()[:2], res.ratio[:2]) and np.isnan(df["ratio"][2])
    assert list(df["status"]) == ["ok", "ok", "failed"] and df["phi"].iloc[0] == np.pi


@pytest.mark.parametrize("vary,values,fixed", [
    ("mu", [0.0, 0.1, 0.35, 0.6], dict(f0=2e-2, d=5.0)),        # static, then sliding
    ("d", [1.0, 2.0, 5.0, 10.0], dict(f0=5e-3, mu=0.35)),        # point (d = 1, 2) to arc (d = 5, 10)
    ("xi", [1 / 24, 1 / 16, 1 / 12, 1 / 8], dict(f0=5e-3, d=5.0, mu=0.35)),
    ("ell", [30.0, 40.0, 80.0], dict(f0=2e-2, d=5.0, mu=0.35)),
    ("phi", list(np.radians([60.0, 120.0, 180.0])), dict(f0=2e-2, d=5.0, mu=0.35)),
])
def test_sweep_along_any_parameter_matches_single_solves(vary, values, fixed):
    res = co.sweep(values, vary=vary, error=False, **fixed)
    assert res.ok.all() and res.vary == vary and len(res) == len(values)
    for v, sol in zip(values, res):
        kw = dict(fixed, **{vary: v})
        one = co.solve(kw.pop("f0"), kw.pop("d"), kw.pop("mu"), **kw)
        assert sol.regime == one.regime and np.isclose(sol.ratio, one.ratio, rtol=1e-10)
        assert getattr(sol.scene, vary) == v
    f_stars = res.f0_star  # one per point along a parameter other than f0
    assert f_stars.shape == (len(values),)
    assert np.allclose(f_stars, [co.transition_force(**{k: v for k, v in dict(fixed, **{vary: x}).items()
                                                         if k != "f0"}) for x in values], rtol=1e-9)


def test_sweep_along_phi_marks_the_crossing_arms():
    """At 240 degrees the step from 200 fails (the branch followed crosses itself); a single solve
    there finds only a lever, which is unstable (the point's reason). explain=False keeps the
    stepper's own cold solve, which reaches that lever and does not test it (a path's point)."""
    res = co.sweep(np.radians([180.0, 200.0, 240.0]), 5.0, 0.35, vary="phi", f0=2e-2, error=False)
    assert list(res.ok) == [True, True, False] and "is unstable" in res.reasons[2]
    raw = co.sweep(np.radians([180.0, 200.0, 240.0]), 5.0, 0.35, vary="phi", f0=2e-2, error=False, explain=False)
    assert raw.ok.all() and raw[2].regime == "point" and raw[2].stable is False
    assert f"fl/f0 = {raw[2].ratio:.6g}" in res.reasons[2]  # the lever that the single solve refuses


@pytest.mark.parametrize("kwargs,match", [
    (dict(vary="f0", f0=1e-3), "^f0 is the swept parameter"),
    (dict(vary="mu"), "^f0 must be given"),
    (dict(vary="chi", f0=1e-3), "^vary must be one of"),
])
def test_bad_sweep_line(kwargs, match):
    with pytest.raises(ValueError, match=match):
        co.sweep([0.1, 0.2], 5.0, 0.35 if kwargs.get("vary") != "mu" else None, **kwargs)


def test_many_sweeps_on_a_dask_cluster():
    """sweep_many takes a dask.distributed Client: a LocalCluster of two worker processes with one
    thread each (MUMPS is not thread-safe), as a cluster's scheduler address would be used."""
    distributed = pytest.importorskip("dask.distributed")
    f0s = np.geomspace(1e-3, 3e-2, 5)
    lines = [dict(d=5.0, mu=0.35), dict(d=10.0, mu=0.35, phi=2.0)]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        par = co.sweep_many(f0s, lines, executor=client, error=False)
    for line, r in zip(lines, par):
        assert np.allclose(r.ratio, co.sweep(f0s, error=False, **line).ratio, rtol=1e-12)


def test_sweep_many_along_another_parameter_with_progress(capsys):
    res = co.sweep_many([0.1, 0.35], [dict(f0=2e-2, d=5.0), dict(f0=2e-2, d=10.0)], vary="mu", error=False,
                        max_workers=2, progress=True)
    assert [r.vary for r in res] == ["mu", "mu"] and all(r.ok.all() for r in res)
    assert "sweep_many (2 lines)" in capsys.readouterr().err


def test_solves_from_many_threads_give_the_serial_answers():
    """IPOPT's MUMPS and CasADi's buffers are not thread-safe: capstan_ocp serialises its solves
    (CASADI_LOCK), so 8 threads solving different scenes at once get exactly the serial answers."""
    from concurrent.futures import ThreadPoolExecutor

    scenes = [(f0, d, mu) for f0 in (2e-3, 2e-2) for d in (2.0, 5.0) for mu in (0.0, 0.35)]
    serial = [co.solve(*sc).ratio for sc in scenes]
    with ThreadPoolExecutor(max_workers=8) as pool:
        threaded = list(pool.map(lambda sc: co.solve(*sc).ratio, scenes))
    assert threaded == serial


def test_many_sweeps_refuse_a_thread_pool_before_any_work():
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(2) as pool, pytest.raises(ValueError, match="^executor must run processes"):
        sweep_many([1e-3, 2e-2], [dict(d=5.0, mu=0.35)], executor=pool)


def test_sweep_many_can_send_back_tables_only():
    """keep="table": each line's rows (every column) without its solutions, as a design map needs."""
    f0s = np.geomspace(1e-3, 5e-2, 6)
    lines = [dict(d=2.0, mu=0.35), dict(d=5.0, mu=0.35)]
    full = co.sweep_many(f0s, lines, error=False, max_workers=2)
    light = co.sweep_many(f0s, lines, error=False, max_workers=2, keep="table")
    for a, b in zip(full, light):
        assert b.rows() == a.rows() and b[0] is None and np.array_equal(b.ok, a.ok) and b.f0_star == a.f0_star
    with pytest.raises(ValueError, match="keep must be one of"):
        co.sweep_many(f0s, lines, keep="profiles")


def test_a_failed_point_reads_as_a_single_solve_refusal():
    """A point the continuation cannot reach is solved again as co.solve solves it: below the
    small-load edge of the point branch (phi = pi) the sweep's reason is co.solve's sentence,
    and its detail the solver's; explain=False keeps the stepper's own words."""
    loads = [1e-5, 2e-3]
    with pytest.raises(co.NoEquilibriumError) as err:
        co.solve(1e-5, 5.0, 0.35)
    res = co.sweep(loads, 5.0, 0.35, error=False)
    assert list(res.ok) == [False, True]
    assert res.reasons[0] == str(err.value) and res.details[0] == err.value.detail and res.details[1] == ""
    raw = co.sweep(loads, 5.0, 0.35, error=False, explain=False)
    # (the stepper's own words: the one-pulley route's cold solve, co.solve_route's)
    assert raw.reasons[0].startswith("no admissible equilibrium of the route at f0 = 1e-05: ")
    assert raw.reasons[0] != str(err.value)
    assert raw[1].ratio == pytest.approx(res[1].ratio, rel=1e-12)


def test_a_sweep_past_half_a_turn_says_its_points_are_not_tested_for_stability():
    """A sweep follows its branch and does not test stability (route_sweeps.follow_route): past half a
    turn, where the points of this line are unstable (each one's sol.stable is False, and solve
    refuses them), it says so with one StabilityWarning counting them; at phi = pi it says nothing."""
    loads = np.geomspace(3e-4, 0.1, 6)
    with pytest.warns(co.StabilityWarning, match="6 point.* past half a turn.*not test them"):
        res = co.sweep(loads, 5.0, 0.35, phi=np.radians(250.0), error=False)
    assert res[0].stable is False
    with warnings.catch_warnings():
        warnings.simplefilter("error", co.StabilityWarning)
        co.sweep(loads, 5.0, 0.35, error=False)
    # A route sweep tests its cold points (solve_route's rule) but not its steps: the second is one.
    route = co.Route.single(5.0, 0.35, np.radians(250.0))
    with pytest.warns(co.StabilityWarning, match="1 point.* past half a turn"):
        res = co.sweep_route([2e-3, 2.1e-3], route, ell=40.0, error=False)
    assert [s.stats.get("stepped") for s in res] == [None, True]


def test_the_stable_column_says_what_is_known_of_each_point(tmp_path):
    """The table's ``stable``: a sweep's points are not tested (co.sweep follows its path untested,
    past half a turn too), so they read "untested" until a point's own test runs; then its verdict
    (this lever is unstable: "no"). The column comes back from CSV, npz and pandas as written, and a
    table written before the column existed still loads (its cells empty)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = co.sweep([0.005, 0.01], 5.0, 0.02, phi=np.radians(250.0), error=False)
    assert "stable" in res.columns and res.column("stable").tolist() == ["untested", "untested"]
    verdict = res[0].stable  # (runs the test of point 0 alone)
    assert verdict is False and res[1].tested is None
    assert res.column("stable").tolist() == ["no", "untested"]
    res.to_npz(tmp_path / "s.npz")
    for back in (co.SweepResult.from_csv(res.to_csv()), co.SweepResult.from_npz(tmp_path / "s.npz")):
        assert back.column("stable").tolist() == ["no", "untested"]
    assert res.to_pandas()["stable"].tolist() == ["no", "untested"]
    old = "\n".join(",".join(c for i, c in enumerate(line.split(",")) if i != COLUMNS.index("stable"))
                    for line in res.to_csv().splitlines())
    assert co.SweepResult.from_csv(old + "\n").column("stable").tolist() == ["", ""]


def test_a_strained_sweep_warns_once_and_an_unstrained_one_not():
    """co.sweep silences its points' StrainWarnings and says it once for the sweep, at its largest
    tension (as sweep_route does): to f0 = 0.1 at mu = 0.35 the driving force fl = 0.24 EA is
    past the 5% limit; to 0.01 every tension stays under it."""
    import warnings

    for top, expected in ((0.1, 1), (0.01, 0)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            res = co.sweep(np.geomspace(1e-3, top, 6), 5.0, 0.35, error=False)
        strained = [w for w in caught if issubclass(w.category, co.StrainWarning)]
        assert len(strained) == expected, [str(w.message) for w in caught]
        if expected:
            fl = max(s.fl for s in res.solutions)
            assert f"{fl:.3g} EA" in str(strained[0].message) and strained[0].filename == __file__
