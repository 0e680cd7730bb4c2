"""A route sweep returns the cylinder's SweepResult: its table, its files, its transitions.

The one-pulley route's sweep is held against the cylinder's own sweep (``co.sweep``: the
cylinder's regimes and continuation, not the route's), column by column; the transition
columns against the cylinder's ``transition_force`` and against ``route_transitions`` run on
another line of loads (located from other neighbours); the files against the table they came from.
"""
import math
import warnings

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.routes import Pulley, Route
from capstan_ocp.sweep_results import COLUMNS, LoadedRoute, route_columns

#: Two pulleys a few tens of elastica lengths apart (tests/test_route_solve.py's SHORT).
SHORT = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")],
              (0.0, -1.0), (0.0, 1.0))

#: The cylinder's one-contact columns and the route's columns of pulley 0 that hold the same numbers.
SAME = {"fl": "fl", "ratio": "ratio", "classic": "classic", "s_a": "s_a0", "s_b": "s_b0", "s_c": "s_c0",
        "wrap": "wrap0", "lambda_a": "lambda_a0", "lambda_b": "lambda_b0", "lambda_c": "lambda_c0"}


@pytest.fixture(autouse=True)
def _quiet(recwarn):
    """StrainWarning and the like are not what these tests are about."""


@pytest.fixture(scope="module")
def short_sweep():
    """SHORT along f0 from 5e-2 down to 1e-3: arc/arc, point/arc, point/point."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.StrainWarning)  # (10% strain at 5e-2: not what is tested)
        return co.sweep_route(np.geomspace(5e-2, 1e-3, 8), SHORT, ell=120.0)


@pytest.mark.parametrize("vary, values, fixed", [("f0", np.geomspace(1e-3, 5e-2, 8), {}),
                                                 ("mu", [0.05, 0.2, 0.35, 0.5], {"f0": 2e-2})])
def test_a_one_pulley_route_sweep_is_the_cylinders_sweep(vary, values, fixed):
    """The same scene (ell = 40 given to both), column by column: fl/f0, fl, the arclengths and the
    wrap to 1e-9 relative; the regime of each point; and along f0 the one transition located on
    the way is the cylinder's f0*.

    The concentrated forces lambda are held to the route point's own estimated relative error of
    fl/f0 (``error_ratio / ratio``): the route's continuation keeps the mesh widths laid out at an
    earlier load, so its points differ from a cold solve by their discretisation error (at
    f0 = 0.05: 3.7e-10 in fl/f0, 1.9e-9 in lambda_c, estimated error 1e-7), which the cylinder's
    sweep, laying out each point afresh, does not share."""
    cyl = co.sweep(values, 5.0, None if vary == "mu" else 0.35, ell=40.0, vary=vary, error=False, **fixed)
    if vary == "f0":
        route = co.sweep_route(values, Route.single(5.0, 0.35), ell=40.0, error=True)
    else:
        route = co.sweep_route(values, Route.single(5.0, 0.35), ell=40.0, vary="mu0", error=True, **fixed)
    assert cyl.ok.all() and route.ok.all() and len(route) == len(values)
    assert list(route.column("regime")) == list(cyl.column("regime"))
    assert list(route.column("kind0")) == list(cyl.column("regime"))
    np.testing.assert_array_equal(route.values, cyl.values)
    estimate = route.column("error_ratio") / route.column("ratio")
    assert np.isfinite(estimate).all() and (estimate < 1e-6).all()
    for short, indexed in SAME.items():
        a, b = route.column(indexed), cyl.column(short)
        assert np.array_equal(np.isnan(a), np.isnan(b)), short
        rtol = np.maximum(estimate, 1e-9) if short.startswith("lambda") else 1e-9
        both = ~np.isnan(b)
        assert (np.abs(a - b)[both] <= (rtol * np.abs(b))[both]).all(), (short, a - b)
        np.testing.assert_array_equal(route.column(short), a)  # one pulley: the short name reads pulley 0's
    if vary == "f0":
        assert set(cyl.column("regime")) == {"point", "arc"}  # the line crosses f0*
        assert route.transitions.keys() == {0}
        assert route.transitions[0] == pytest.approx(cyl.f0_star, rel=1e-10)
        assert route.transitions[0] == pytest.approx(co.transition_force(5.0, 0.35, ell=40.0), rel=1e-10)
        assert cyl.transitions == {0: cyl.f0_star}  # one sweep result: the cylinder's one pulley too


def test_the_table_holds_each_pulley_and_the_scene(short_sweep):
    res = short_sweep
    assert isinstance(res, co.SweepResult) and res.columns == route_columns(2) and res.pulleys == 2
    rows = res.rows()
    assert [r["status"] for r in rows] == ["ok"] * 8 and res.ok.all()
    for row, sol in zip(rows, res):
        assert row["regime"] == "+".join(sol.kinds) == sol.regime and row["ratio"] == sol.ratio and row["fl"] == sol.fl
        for c in sol.contacts:
            i = c.pulley
            assert row[f"kind{i}"] == c.kind and row[f"tension_out{i}"] == c.tension_out
            assert row[f"ratio{i}"] == pytest.approx(c.tension_out / c.tension_in, rel=1e-15)
            for k in ("s_a", "s_b", "s_c"):
                v = getattr(c, k)
                assert (row[f"{k}{i}"] is None) if math.isnan(v) else row[f"{k}{i}"] == v
        # fl/f0 is the product of the pulleys' shares
        assert np.prod([row[f"ratio{i}"] for i in range(2)]) == pytest.approx(row["ratio"], rel=1e-12)
        assert (row["d1"], row["mu1"], row["cx1"], row["cy1"], row["side1"]) == (8.0, 0.2, 40.0, 5.0, "left")
    assert {r["regime"] for r in rows} == {"arc+arc", "point+arc", "point+point"}
    assert res.scenes[0] == LoadedRoute(SHORT, 5e-2, 1 / 12, 120.0, False)


def test_transition_columns_are_the_located_transition_loads(short_sweep):
    """Each pulley's f0_star<i> stands in the row after its contact changed, between the two
    rows' loads; it equals route_transitions' answer from another line of loads (15 points,
    other neighbours), and the cold solves just either side of it have the kinds it separates."""
    res = short_sweep
    kinds = [res.column(f"kind{i}") for i in range(2)]
    f0 = res.column("f0")
    for i in range(2):
        col = res.column(f"f0_star{i}")
        rows = np.flatnonzero(np.isfinite(col))
        changed = [k for k in range(1, len(res)) if kinds[i][k] != kinds[i][k - 1]]
        assert list(rows) == changed and len(changed) == 1
        k = changed[0]
        assert f0[k] < col[k] < f0[k - 1]
        assert res.transitions[i] == col[k]
    other = co.route_transitions(SHORT, ell=120.0, f0_range=(1e-3, 5e-2), points=15)
    assert other.keys() == res.transitions.keys() == {0, 1}
    for i, f in other.items():
        assert res.transitions[i] == pytest.approx(f, rel=1e-9)
        above, below = (co.solve_route(f * s, SHORT, ell=120.0) for s in (1.01, 1 / 1.01))
        assert above.kinds[i] == "arc" and below.kinds[i] == "point"


def _same_table(a, b):
    assert a.columns == b.columns and a.vary == b.vary
    ra, rb = a.rows(), b.rows()
    for name in a.columns:
        x, y = a.column(name, ra), b.column(name, rb)
        if name in a.text_columns:
            assert list(x) == list(y), name
        else:
            np.testing.assert_array_equal(x, y, err_msg=name)  # NaN where NaN, every other number exact


def test_csv_and_npz_give_the_table_back(short_sweep, tmp_path):
    res = short_sweep
    text = res.to_csv()
    assert text.splitlines()[0] == ",".join(route_columns(2)) and "np.float64" not in text
    res.to_csv(tmp_path / "s.csv")
    res.to_npz(tmp_path / "s.npz")
    for back in (co.SweepResult.from_csv(text), co.SweepResult.from_csv(tmp_path / "s.csv"),
                 co.SweepResult.from_npz(tmp_path / "s.npz")):
        _same_table(res, back)
        assert back.pulleys == 2 and back[0] is None and back.ok.all()
        assert back.transitions == res.transitions
        assert back.scenes == res.scenes  # the routes themselves, rebuilt from their columns
        assert "table only" in repr(back)
    frame = res.to_pandas()
    assert list(frame.columns) == list(route_columns(2)) and len(frame) == 8
    np.testing.assert_array_equal(frame["wrap1"].to_numpy(dtype=float), res.column("wrap1"))


def test_a_sweep_along_a_pulley_field_reads_back_its_parameter(tmp_path):
    res = co.sweep_route([40.0, 45.0, 50.0], SHORT, ell=120.0, vary="cx1", f0=2e-2)
    assert res.vary == "cx1" and list(res.column("cx1")) == [40.0, 45.0, 50.0]
    back = co.SweepResult.from_csv(res.to_csv())  # the swept column found from the table alone
    assert back.vary == "cx1" and list(back.values) == [40.0, 45.0, 50.0]
    assert [sc.route for sc in back.scenes] == [s.route for s in res]
    with pytest.raises(ValueError, match=r"^vary must be one of f0, xi, ell, d0, mu0"):
        co.SweepResult.from_csv(res.to_csv(), vary="phi")


def test_a_cylinder_table_still_reads_as_the_cylinders():
    res = co.sweep([0.002, 0.02], 5.0, 0.35, error=False)
    assert res.columns == COLUMNS and res.pulleys is None and res.transitions == {0: res.f0_star}
    back = co.SweepResult.from_csv(res.to_csv())
    assert back.columns == COLUMNS and isinstance(back.scene, co.Scene)
    assert back.transitions == pytest.approx(res.transitions, rel=1e-15)


def test_a_failed_point_is_recorded_and_the_sweep_goes_on():
    """f0 = 1e-5 is below this pulley's small-load edge: the point fails with the single solve's
    refusal (the same words), the points either side are solved, and the CSV keeps the failure."""
    route = Route.single(5.0, 0.35)
    with pytest.raises(co.CapstanError) as single:
        co.solve_route(1e-5, route, ell=40.0)
    res = co.sweep_route([1e-3, 1e-5, 2e-3], route, ell=40.0)
    assert res.ok.tolist() == [True, False, True] and res[1] is None
    assert res.reasons == ["", str(single.value), ""] and res.details[1]
    assert np.isnan(res.ratio[1]) and np.isfinite(res.ratio[[0, 2]]).all()
    assert res[2].ratio == pytest.approx(co.solve_route(2e-3, route, ell=40.0).ratio, rel=1e-9)
    back = co.SweepResult.from_csv(res.to_csv())
    assert back.ok.tolist() == [True, False, True] and back.reasons[1] == str(single.value)


def test_a_long_route_sweep_has_a_short_repr():
    """40 loads: the repr stays within the display's 15 lines (it was ~120 as a list), the HTML
    table shows ten rows and a gap."""
    res = co.sweep_route(np.geomspace(1e-3, 5e-2, 40), Route.single(5.0, 0.35), ell=40.0, progress=False)
    text = repr(res)
    assert len(text.splitlines()) <= 15 and len(text) < 1500
    assert "40 along f0: 40 admissible" in text and "pulley 0" in text
    assert res._repr_html_().count("<tr><td>") == 11  # ten points and "..."


def test_a_regime_met_at_one_point_is_drawn_and_keeps_its_colour_whichever_way_the_sweep_runs(short_sweep):
    """Every point is marked (a regime met once is a marker, not an invisible line), and a regime's
    colour is set by its name, not by where the sweep meets it first."""
    def colours(ax):
        return {ln.get_label(): ln.get_color() for ln in ax.get_lines() if "+" in ln.get_label()}

    ax = short_sweep.plot()
    for ln in ax.get_lines():
        if "+" in ln.get_label():
            assert ln.get_marker() == "o" and np.isfinite(ln.get_ydata()).sum() >= 1
    backward = co.sweep_route(short_sweep.values[::-1], SHORT, ell=120.0, error=False)
    assert colours(backward.plot()) == colours(ax)


def test_plot_draws_any_numeric_column(short_sweep):
    ax = short_sweep.plot()
    labels = [line.get_label() for line in ax.get_lines()]
    assert {"arc+arc", "point+arc", "point+point"} <= set(labels)
    assert sum(label.startswith("f0* of pulley") for label in labels) == 2
    ax = short_sweep.plot(y="wrap1")
    assert ax.get_ylabel() == "wrap1 (deg)"
    with pytest.raises(ValueError, match=r"^y must be a numeric column"):
        short_sweep.plot(y="kind0")
    with pytest.raises(ValueError, match=r"^name must be a column of the sweep table"):
        short_sweep.column("s_b")  # two pulleys: the short name is no column


@pytest.mark.parametrize("call, match", [
    (lambda: co.sweep_route([], SHORT, ell=120.0), r"^the values of f0 must be a non-empty 1-d sequence"),
    (lambda: co.route_transitions(SHORT, ell=120.0, f0_range=(1e-2, 1e-3)), r"^f0_range must be \(low, high\)"),
    (lambda: co.route_transitions(SHORT, ell=120.0, points=1), r"^points must be an integer >= 2"),
])
def test_bad_route_sweeps_are_value_errors_naming_the_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_a_failed_error_estimate_is_an_infinite_error_not_a_failed_point(monkeypatch):
    """Where no second mesh converges the route's error estimate is infinite in every quantity,
    as the cylinder's is; the answer stands (it raised ConvergenceError before 0.8)."""
    import capstan_ocp.route_regime_solve as rrs

    sol = co.solve_route(0.02, Route.single(5.0, 0.35), ell=40.0, error=False)

    def fails(*args, **kwargs):
        raise co.ConvergenceError("no convergence (a test)")

    monkeypatch.setattr(rrs, "newton_then_ipopt", fails)
    monkeypatch.setattr(rrs, "_two_rungs", fails)
    err = rrs.error_estimate(sol)
    assert err.keys() == {"ratio", "s_b", "s_c", "wrap"} and all(math.isinf(v) for v in err.values())
    assert "not known" in sol.stats["error_method"]


def test_a_frictionless_route_sweeps_on_its_half_rod_with_its_error():
    """mu = 0: each point is the route driver's half rod, warm from the last (follow_route), with the
    half rod's error estimate; before issue 24's stepper the estimate raised a ValueError (the half
    rod has no NLP of the whole rod). Each point is the single solve's answer."""
    from capstan_ocp.half_rod import HalfRodSolution

    f0s = np.geomspace(1e-3, 3e-2, 5)  # across f0* = 4.63e-3
    res = co.sweep_route(f0s, co.Route.single(5.0, 0.0), ell=40.0)
    assert res.ok.all() and [s.kinds[0] for s in res] == ["point" if f < 4.63e-3 else "arc" for f in f0s]
    for f, s in zip(f0s, res):
        one = co.solve_route(f, co.Route.single(5.0, 0.0), ell=40.0, alternatives=False)
        assert isinstance(s, HalfRodSolution) and s.ratio == pytest.approx(one.ratio, rel=1e-10)
        assert set(s.error) >= {"ratio"} and all(np.isfinite(v) for v in s.error.values())


def test_a_cold_point_whose_answer_is_unstable_is_solve_routes_answer():
    """phi = 200 degrees, d = 5, mu = 0.35, f0 = 1e-3 (the route's default ell): the string route's
    starts fail and the search's first equilibrium, a lever (fl/f0 = 0.0022), is unstable, so the
    cold solve without alternatives refuses the load; solve_route's search finds a stable point
    contact there (fl/f0 = 1.81). The sweep's first point, solved cold, is solve_route's, and the
    next point steps from it."""
    route = Route.single(5.0, 0.35, math.radians(200))
    with pytest.raises(co.UnstableEquilibriumError):
        co.solve_route(1e-3, route, alternatives=False)
    one = co.solve_route(1e-3, route)
    res = co.sweep_route([1e-3, 1.5e-3], route, error=False)
    assert res.ok.all() and one.stable is True
    point = res[0]
    assert point.kinds == one.kinds and point.ratio == pytest.approx(one.ratio, rel=1e-10, abs=0)
    for a, b in zip(point.contacts, one.contacts):
        assert a.s_a == pytest.approx(b.s_a, rel=1e-10, abs=0) and a.wrap == pytest.approx(b.wrap, abs=1e-10)
    assert res[1].stats.get("stepped") and res[1].ratio == pytest.approx(co.solve_route(1.5e-3, route).ratio, rel=1e-8)


def test_the_stable_column_of_a_route_sweep_is_each_points_verdict_or_untested(tmp_path):
    """phi = 250 degrees, mu = 0.1: the cold first point is tested by solve_route's rule ("yes"), the
    stepped second is not ("untested"), and the third fails (solve_route refuses it: every
    equilibrium found is unstable), with no verdict (""). After ``res[1].stable`` runs its test the
    row gives it. CSV, npz and pandas keep the column."""
    route = Route.single(5.0, 0.1, math.radians(250))
    res = co.sweep_route([1e-3, 2e-3, 3e-3], route, error=False)
    assert res.ok.tolist() == [True, True, False] and res[1].stats.get("stepped")
    assert res[0].tested is not None and res[0].tested.stable is True and res[1].tested is None
    assert res.column("stable").tolist() == ["yes", "untested", ""]
    word = {True: "yes", False: "no", None: "undecided"}[res[1].stable]
    assert res.column("stable").tolist() == ["yes", word, ""]
    res.to_npz(tmp_path / "r.npz")
    for back in (co.SweepResult.from_csv(res.to_csv()), co.SweepResult.from_npz(tmp_path / "r.npz")):
        assert back.column("stable").tolist() == ["yes", word, ""]
    assert res.to_pandas()["stable"].tolist() == ["yes", word, ""]
    assert route_columns(1)[-2:] == ("stable", "reason")


def test_the_predicted_start_is_nearer_the_next_point_than_the_last_point_is():
    """route_continuation.predicted: through two solutions of one NLP on the same nodes (the secant)
    the next point's unknowns are predicted to second order in the step, through three (a parabola) to
    third, where the last point alone is off by the first. At steps of 4% in f0 on fixed nodes the
    secant's distance to the next point must be below 0.2 of the last point's, and the parabola's
    below 0.3 of the secant's; a single point predicts nothing."""
    from capstan_ocp.route_continuation import predicted
    from capstan_ocp.route_regime_solve import solve_route_regime
    route = co.Route.single(5.0, 0.35)
    loads = 0.02 * 1.04 ** np.arange(4)
    first = co.solve_route(loads[0], route, ell=40.0, error=False)
    sols = [first]
    for f in loads[1:]:  # each from the last, on the first's nodes (a warm solve keeps its widths)
        sols.append(solve_route_regime(route, first.kinds, f, 1 / 12, 40.0, first.mesh, False, warm=sols[-1],
                                       method="newton"))
    assert all(all(np.array_equal(a, b) for a, b in zip(s.sigma, first.sigma)) for s in sols)
    far = np.abs(sols[2].w - sols[3].w).max()
    secant = np.abs(predicted([(loads[k], sols[k].w) for k in (1, 2)], loads[3], sols[2]).w - sols[3].w).max()
    parabola = np.abs(predicted([(loads[k], sols[k].w) for k in (0, 1, 2)], loads[3], sols[2]).w - sols[3].w).max()
    assert secant < 0.2 * far and parabola < 0.3 * secant, (far, secant, parabola)
    assert predicted([(loads[0], sols[0].w)], loads[1], sols[0]) is sols[0]


def test_the_predictor_in_ln_f0_through_five_points_is_nearer_still_and_refuses_long_steps():
    """On loads spaced geometrically (5% apart) the quartic through the last five points in ln f0
    (route_continuation.predicted with logs, the sweeps' predictor along f0) is nearer the next
    point than the parabola through three in f0 is, by a factor below 1e-3 (observed 1.0e-7 against
    2.9e-4), and than the same quartic in f0, by a factor below 0.1 (observed 1.5e-5): in ln f0 the
    loads are evenly spaced. A step more than twice the last starts from the last point alone."""
    from capstan_ocp.route_continuation import in_logs, predicted
    from capstan_ocp.route_regime_solve import solve_route_regime
    route = co.Route.single(5.0, 0.35)
    loads = 0.02 * 1.05 ** np.arange(6)
    first = co.solve_route(loads[0], route, ell=40.0, error=False)
    sols = [first]
    for f in loads[1:]:
        sols.append(solve_route_regime(route, first.kinds, f, 1 / 12, 40.0, first.mesh, False, warm=sols[-1],
                                       method="newton"))
    nxt = sols[5].w

    def off(ks, logs):
        return np.abs(predicted([(loads[k], sols[k].w) for k in ks], loads[5], sols[4], logs=logs).w - nxt).max()

    parabola, quartic = off((2, 3, 4), False), off((0, 1, 2, 3, 4), True)
    assert quartic < 1e-3 * parabola, (parabola, quartic)
    assert quartic < 0.1 * off((0, 1, 2, 3, 4), False), quartic
    assert in_logs("f0") and in_logs("d") and in_logs("d1") and in_logs("ell") and in_logs("xi")
    assert not (in_logs("mu") or in_logs("mu0") or in_logs("phi") or in_logs("cx1") or in_logs("dd"))
    points = [(loads[k], sols[k].w) for k in range(5)]
    last_step = np.log(loads[4] / loads[3])
    assert predicted(points, loads[4] * np.exp(1.9 * last_step), sols[4], logs=True) is not sols[4]
    assert predicted(points, loads[4] * np.exp(2.1 * last_step), sols[4], logs=True) is sols[4]


@pytest.fixture
def counted(monkeypatch):
    """``{"n": ...}``: the Newton factorizations taken since the test last set it to 0."""
    from capstan_ocp.newton import Newton
    count = {"n": 0}
    solve = Newton.solve

    def counting(self, *a, **k):
        out = solve(self, *a, **k)
        count["n"] += self.stats["factorizations"]
        return out

    monkeypatch.setattr(Newton, "solve", counting)
    return count


def test_a_sweep_from_the_predicted_starts_takes_fewer_newton_steps_and_the_same_answers(monkeypatch, counted):
    """The predictor changes where each step's Newton solve starts, not where it ends: along the 100
    loads of the d = 5, mu = 0.35 line of Fig. 15, the same fl/f0 to 1e-10 with the predictor off
    (PREDICTOR_POINTS = 1: the last point alone), and under 0.6 of the factorizations with it on
    (observed 156 against 326; 0.15's parabola in f0 took 234, over 0.7)."""
    import capstan_ocp.route_sweeps as rs
    loads = np.geomspace(1e-4, 1e-1, 100)
    runs = {}
    kept = rs.PREDICTOR_POINTS
    for points in (kept, 1):
        monkeypatch.setattr(rs, "PREDICTOR_POINTS", points)
        co.sweep(loads[:3], 5.0, 0.35, error=False)  # (the NLPs built before counting)
        counted["n"] = 0
        res = co.sweep(loads, 5.0, 0.35, error=False)
        runs[points] = (np.array([s.ratio for s in res]), counted["n"])
    (on, n_on), (off, n_off) = runs[kept], runs[1]
    assert np.max(np.abs(on / off - 1)) < 1e-10
    assert n_on < 0.6 * n_off, (n_on, n_off)


def test_a_sweep_keeps_its_mesh_while_the_grading_stays_within_its_tolerance(monkeypatch):
    """Along f0 a step keeps the last point's mesh while the widths graded afresh for it are within
    GRADING_KEPT of its own (route_sweeps.GRADING_KEPT, 5%): a line of 250 loads keeps it at many
    steps (the points share their widths), each point's widths stay within the tolerance of those
    graded for its predecessor's geometry, and fl/f0 is that of the sweep regraded at every step
    (GRADING_KEPT = 0) to 1e-11, and the reference's to 1e-10."""
    import capstan_ocp.route_sweeps as rs
    from capstan_ocp.reference import reference
    from capstan_ocp.route_paths import layout_widths, path_of
    from capstan_ocp.tails import straight_parts

    loads = np.geomspace(1e-4, 0.3, 250)[100:160]
    tol = rs.GRADING_KEPT
    kept = co.sweep(loads, 5.0, 0.35, error=False)
    monkeypatch.setattr(rs, "GRADING_KEPT", 0.0)
    every = co.sweep(loads, 5.0, 0.35, error=False)
    assert kept.ok.all() and every.ok.all()
    def shared(res):
        return [(a, b) for a, b in zip(res.solutions[:-1], res.solutions[1:]) if a.widths is b.widths]

    # (regraded at every step, a mesh is shared only where the grading gave the same widths exactly:
    # the point contact's uniform arms)
    assert len(shared(kept)) >= len(shared(every)) + 20, (len(shared(kept)), len(shared(every)))
    for a, b in shared(kept):  # (relaid's grading: the path without the straight parts the NLP left out)
        path = path_of(a).trimmed(*straight_parts(a.cut, a.f0, a.fl, a.extensible)) if a.cut else path_of(a)
        fresh = layout_widths(a.nlp_regime, a.mesh, a.route, path, a.xi)
        assert max(float(np.max(np.abs(f / w - 1))) for f, w in zip(fresh, a.widths)) <= tol
    r_kept, r_every = (np.array([s.ratio for s in res]) for res in (kept, every))
    assert np.max(np.abs(r_kept / r_every - 1)) < 1e-11
    ref = np.array([reference(f, 5.0, 0.35, s.regime).ratio for f, s in zip(loads[::10], kept.solutions[::10])])
    assert np.max(np.abs(r_kept[::10] / ref - 1)) < 1e-10


def test_a_load_given_twice_in_a_sweep_is_solved_twice_alike():
    """The predictor's points are distinct loads (route_continuation.predicted keeps a value's last
    point): a sweep through the same load twice, here twice in a row, solves it twice, to the same
    fl/f0 as the sweep without the repeats."""
    from capstan_ocp.route_continuation import predicted
    twice = co.sweep([0.01, 0.011, 0.011, 0.012, 0.012, 0.013], 5.0, 0.35, error=False)
    once = co.sweep([0.01, 0.011, 0.012, 0.013], 5.0, 0.35, error=False)
    assert twice.ok.all()
    r = [s.ratio for s in twice]
    assert r[1] == pytest.approx(r[2], rel=1e-12) and r[3] == pytest.approx(r[4], rel=1e-12)
    np.testing.assert_allclose([r[0], r[1], r[3], r[5]], [s.ratio for s in once], rtol=1e-10)
    sol = once.solutions[-1]
    assert predicted([(0.01, sol.w), (0.01, sol.w)], 0.02, sol) is sol  # one distinct value: nothing to predict


@pytest.mark.parametrize("vary, values, fixed", [("mu", np.linspace(0.05, 0.6, 40), dict(d=5.0, f0=0.02)),
                                                 ("d", np.geomspace(1.0, 20.0, 40), dict(mu=0.35, f0=0.02))])
def test_a_sweep_along_another_parameter_steps_from_the_predictor_too(monkeypatch, counted, vary, values, fixed):
    """Along mu or d each step's first Newton solve starts from the polynomial through the last
    points too (in mu, in ln d; the second, on the mesh graded for the step's own answer, from that
    answer as the collocation polynomial): the same fl/f0 to 1e-12 as with the predictor off (each
    answer is on the mesh graded for its own geometry either way), in under 0.85 of the
    factorizations (observed over these 40 points: 75 against 149 along mu, 127 against 166 along d,
    where 0.15's parabola in d took 156 against 173; over 100 points, 145 against 340 and 198
    against 343)."""
    import capstan_ocp.route_sweeps as rs
    runs = {}
    co.sweep(values, vary=vary, error=False, **fixed)  # (the NLPs built, and what a process does once)
    kept = rs.PREDICTOR_POINTS
    for points in (kept, 1):
        monkeypatch.setattr(rs, "PREDICTOR_POINTS", points)
        counted["n"] = 0
        res = co.sweep(values, vary=vary, error=False, **fixed)
        assert res.ok.all()
        runs[points] = (np.array([s.ratio for s in res]), counted["n"])
    (on, n_on), (off, n_off) = runs[kept], runs[1]
    assert np.max(np.abs(on / off - 1)) < 1e-12
    assert n_on < 0.85 * n_off, (n_on, n_off)


def test_a_jump_along_f0_is_solved_on_its_own_graded_mesh():
    """A sweep whose loads jump far after close ones (the new-user trial's) used to solve the far
    point on the mesh graded for the last one: 3.8e-9 off the reference at f0 = 0.1 after 0.0035, its
    estimate 4e-7 (0.15). A step more than STEP_GROWTH times the last (route_continuation.jump) is
    solved again on the mesh graded for its own geometry: every point within 1e-10 of the reference
    (observed 1.3e-13 there). jump: the step against STEP_GROWTH times the last, in ln v or v."""
    from capstan_ocp.reference import reference
    from capstan_ocp.route_continuation import STEP_GROWTH, jump
    loads = [1e-4, 1.01e-4, 0.0034, 0.00349, 0.0035, 0.1]
    res = co.sweep(loads, 5.0, 0.35)
    assert res.ok.all()
    errs = [abs(s.ratio / reference(s.f0, 5.0, 0.35, s.regime).ratio - 1) for s in res]
    assert max(errs) < 1e-10, errs
    assert jump(None, 0.01, 0.011) and not jump(0.01, 0.011, 0.011 * 1.1 ** STEP_GROWTH * 0.999, logs=True)
    assert jump(0.0035 * 0.999, 0.0035, 0.1, logs=True) and jump(1.0, 2.0, 4.1) and not jump(1.0, 2.0, 3.9)
