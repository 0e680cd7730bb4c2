"""Sweeps by continuation, exports, and many sweeps in separate processes."""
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
    assert np.median(warm_iters) <= co.solve(f0s[7], 5.0, 0.35).stats["iterations"]


def test_sweep_keeps_going_past_failures():
    f0s = [5e-5, 1e-3, 2e-2, 1.2]  # below the fold, point, arc, lift-off curvature violated
    res = sweep(f0s, 5.0, 0.35)
    assert list(res.ok) == [False, True, True, False]
    assert "no admissible equilibrium at f0=5e-05" in res.reasons[0]
    assert "curvature_c" in res.reasons[3]
    assert np.isnan(res.ratio[0]) and np.isfinite(res.ratio[1])


def test_csv_and_npz_exports(tmp_path):
    res = sweep([1e-3, 2e-2, 1.2], 5.0, 0.35)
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
