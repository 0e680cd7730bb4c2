"""Fitting mu (and xi) to measured forces: recovery, statistics, regimes, bad data, SI and CLI."""
import json
import math
import warnings

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.cli import main
from capstan_ocp.fit import MU_BOUNDS, FitError, fit_friction
from capstan_ocp.units import BELTS, fit_friction_si, sweep_si

LIGHT = co.Mesh(8, 16, 5)  # accuracy ~1e-9 in fl/f0: far below the noise of the statistical test


def _data(f0s, mu, d=5.0, **kw):
    res = co.sweep(f0s, d, mu, error=False, **kw)
    assert res.ok.all()
    return np.array([s.fl for s in res]), res


def test_noise_free_data_across_f0_star_recovers_mu():
    """Data made by the model at mu = 0.3 on both sides of f0*: the fit starts from the median classic
    estimate (about 0.18, far off), chooses regimes from f0* there, and ends on mu = 0.3 to 1e-8 with
    every load in its regime at the fit."""
    f0s = np.geomspace(1e-3, 5e-2, 8)
    fl, truth = _data(f0s, 0.3)
    res = fit_friction(f0s, fl, 5.0)
    assert abs(res.mu - 0.3) < 1e-8 and np.max(np.abs(res.residuals)) < 1e-9
    assert res.regimes == list(truth.column("regime")) and {"point", "arc"} == set(res.regimes)
    assert res.status == "Solve_Succeeded" and res.se < 1e-8
    assert np.median(res.mu_classic) < 0.25  # the classic estimate is biased low here
    assert abs(res.f0_star / co.transition_force(5.0, 0.3) - 1) < 1e-9


@pytest.mark.parametrize("lo,hi", [(2e-4, 2.5e-3), (6e-3, 0.1)])
def test_data_all_below_or_all_above_f0_star(lo, hi):
    f0s = np.geomspace(lo, hi, 5)
    fl, truth = _data(f0s, 0.3)
    res = fit_friction(f0s, fl, 5.0)
    assert abs(res.mu - 0.3) < 1e-8
    assert len(set(res.regimes)) == 1 and res.regimes[0] == truth.column("regime")[0]


def test_one_percent_noise_estimate_and_standard_error():
    """Seeded 1% log-normal noise on 8 loads: each estimate lies within 3 standard errors of the true
    mu, and the Gauss-Newton standard error agrees with the scatter of the estimates over 12 seeds
    within a factor of 2."""
    f0s = np.geomspace(1e-3, 5e-2, 8)
    fl, _ = _data(f0s, 0.35, mesh=LIGHT)
    mus, ses = [], []
    for seed in range(12):
        rng = np.random.default_rng(seed)
        res = fit_friction(f0s, fl * np.exp(0.01 * rng.standard_normal(f0s.size)), 5.0, mesh=LIGHT)
        assert abs(res.mu - 0.35) < 3 * res.se, (seed, res.mu, res.se)
        mus.append(res.mu)
        ses.append(res.se)
    scatter = np.std(mus, ddof=1)
    assert 0.5 < np.mean(ses) / scatter < 2, (np.mean(ses), scatter)


def test_fit_xi_as_well():
    """Both parameters from noise-free data on both sides of f0* (xi moves f0* and the point
    branch, mu the arc): from xi = 1/16 to the true 1/12."""
    f0s = np.geomspace(1e-3, 5e-2, 8)
    fl, _ = _data(f0s, 0.3)
    res = fit_friction(f0s, fl, 5.0, xi=1 / 16, fit_xi=True)
    assert abs(res.mu - 0.3) < 1e-7 and abs(res.xi - 1 / 12) < 1e-7 and res.cov.shape == (2, 2)
    assert res.se_xi is not None and res.se_xi < 1e-6


def test_with_load_lines_at_an_angle():
    f0s = np.geomspace(2e-3, 6e-2, 5)
    fl, _ = _data(f0s, 0.3, phi=2.0)
    res = fit_friction(f0s, fl, 5.0, phi=2.0)
    assert abs(res.mu - 0.3) < 1e-8
    assert np.allclose(res.mu_classic, np.log(fl / f0s) / 2.0)


@pytest.mark.parametrize("f0,fl,match", [
    ([1e-3, -2e-3], [2e-3, 4e-3], "^f0 must be finite and > 0"),
    ([1e-3, 2e-3], [2e-3, np.nan], "^fl must be finite and > 0"),
    ([1e-3, 2e-3], [2e-3], "^f0 and fl must be 1-d sequences of the same length"),
    ([1e-3], [2e-3], "^at least 2 loads"),
    ([1e-3, 2e-3], [2e-3, 1.9e-3], r"^fl must exceed f0 at every load.*load 1: fl/f0 = 0.95"),
])
def test_bad_data_is_a_value_error(f0, fl, match):
    with pytest.raises(ValueError, match=match):
        fit_friction(f0, fl, 5.0)


def test_ratios_no_friction_can_produce_are_a_fit_error():
    """fl/f0 = 1e4 at arc loads where even mu = 10 gives less than 1e3 (its string limit, the
    large-load end of the arc branch, is a few hundred): the fit runs into mu's own bound, and says so."""
    f0s = np.array([5e-3, 1e-2, 2e-2])
    assert co.string_limit(5.0, MU_BOUNDS[1]).ratio < 1e3
    assert all(co.solve(f, 5.0, MU_BOUNDS[1], error=False).ratio < 1e3 for f in f0s)
    with pytest.raises(FitError, match="bound"):
        fit_friction(f0s, 1e4 * f0s, 5.0)


def test_si_fit_from_newtons():
    """The polyurethane belt of Section 7 (mu = 0.26): forces in newtons, geometry from the belt."""
    F0s = np.array([1.0, 3.0, 9.81, 20.0])
    _, FL, _ = sweep_si(BELTS["polyurethane"], F0s, mu=0.26, error=False)
    res = fit_friction_si(BELTS["polyurethane"], F0s, FL)
    assert abs(res.mu - 0.26) < 1e-8 and res.force_label == "N"
    assert np.allclose(res.f0 * res.force_unit, F0s) and "F0" not in res.summary()


def test_cli_fit(tmp_path, capsys):
    f0s = np.geomspace(1e-3, 5e-2, 6)
    fl, _ = _data(f0s, 0.3)
    data = tmp_path / "data.csv"
    np.savetxt(data, np.column_stack([f0s, fl]), delimiter=",", header="f0,fl", comments="")
    png = tmp_path / "fit.png"
    assert main(["fit", str(data), "--d", "5", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "mu = 0.3 +-" in out and out.count(" point ") + out.count(" arc ") == 6
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert main(["fit", str(data), "--d", "5", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert abs(d["mu"] - 0.3) < 1e-8 and len(d["regimes"]) == 6
    newtons = tmp_path / "belt.csv"
    F0s = np.array([1.0, 3.0, 9.81, 20.0])
    _, FL, _ = sweep_si(BELTS["polyurethane"], F0s, mu=0.26, error=False)
    np.savetxt(newtons, np.column_stack([F0s, FL]), delimiter=",", header="F0,FL", comments="")
    assert main(["fit", str(newtons), "--belt", "polyurethane"]) == 0
    assert "mu = 0.26" in capsys.readouterr().out
    assert main(["fit", str(data), "--belt", "steel"]) == 2  # f0,fl columns given where F0,FL (N) are expected
    assert main(["fit", str(data)]) == 2  # neither --d nor --belt


@pytest.mark.parametrize("n,lo,hi,mu,d,degrees", [
    (5, 1e-3, 3e-2, 0.35, 1.0, 180), (5, 1e-4, 1e-2, 0.35, 50.0, 180), (5, 1e-3, 3e-2, 0.35, 5.0, 60),
    (4, 3e-3, 3e-2, 0.6, 10.0, 120),
])
def test_clean_data_is_fitted_from_the_default_start(n, lo, hi, mu, d, degrees):
    """Forces the model itself produced, fitted from the default start (the median classic estimate),
    on other cylinders and load lines: d 1 to 50, phi 60 to 180 deg (the friction and the number
    of loads range over GRID, below)."""
    phi, ell = math.radians(degrees), max(40.0, math.pi * (1 + d) + 40.0)
    f0 = np.geomspace(lo, hi, n)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.StrainWarning)
        fl = np.array([co.solve(f, d, mu, ell=ell, phi=phi, error=False).fl for f in f0])
        fit = co.fit_friction(f0, fl, d, ell=ell, phi=phi)
    assert abs(fit.mu - mu) < 1e-8


def _exact(f0s, d, mu, **kw):
    """fl of each load as co.solve gives it (the data of issue 25), strain warnings held back."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.StrainWarning)
        return np.array([co.solve(f, d, mu, error=False, **kw).fl for f in f0s])


@pytest.mark.parametrize("f0,d,mu", [
    ([0.01, 0.02], 5.0, 2.5),  # issue 25: Search_Direction_Becomes_Too_Small
    ([5e-3, 1e-2, 2e-2], 5.0, 3.0),  # three loads at mu = 3, the same
    ([5e-3, 1e-2, 2e-2], 5.0, 2.6),  # between them, the same failure before
    (list(np.geomspace(5e-4, 1e-1, 10)), 2.0, 0.6),  # ten loads across f0*, the same
])
def test_the_issues_exact_data_at_high_friction(f0, d, mu, capfd):
    """Exact data at large fl/f0 (up to ~66): IPOPT ends on a tiny step at a KKT error at the rounding
    floor (constraint violation ~1e-14 > tol); that stop is convergence, and mu comes back to 1e-8
    from the default start (the classic estimate, less than half the true mu here)."""
    fl = _exact(f0, d, mu)
    fit = fit_friction(f0, fl, d)
    assert abs(fit.mu - mu) < 1e-8 and np.max(np.abs(fit.residuals)) < 1e-9
    assert np.median(fit.mu_classic) < 0.6 * mu  # the default start is far below the answer
    assert capfd.readouterr().err == ""


#: Exact data (a sweep of the model) fitted from the default start: mu 0.05 to 3, d 2 to 20, 2 to 20
#: loads, across f0* or on one side of it (below: all point contacts; above: all arcs).
GRID = [
    (0.05, 20.0, 2, 1e-5, 0.1),  # ratios near 1.1: one load's regime at the start is the wrong one (2 rounds)
    (0.6, 5.0, 20, 2e-4, 0.1),
    (1.5, 20.0, 3, 5e-4, 0.1),
    (2.5, 5.0, 3, 5e-4, 1.2e-3),  # all below f0* = 0.0024, from the start mu = 0.8 (the NLP alone diverged)
    (2.5, 20.0, 2, 1e-3, 0.1),  # all above f0* = 2.5e-4: fl/f0 up to 300
    (3.0, 2.0, 10, 5e-4, 0.1),
    (3.0, 20.0, 3, 1e-3, 0.1),  # fl/f0 up to 960
]


@pytest.mark.parametrize("mu,d,n,lo,hi", GRID)
def test_exact_data_up_to_mu_3_from_the_default_start(mu, d, n, lo, hi, capfd):
    f0 = np.geomspace(lo, hi, n)
    fl, truth = _data(f0, mu, d=d)
    fit = fit_friction(f0, fl, d)
    assert abs(fit.mu - mu) < 1e-8, (fit.mu, fit.status, fit.rounds)
    assert fit.regimes == list(truth.column("regime"))
    assert capfd.readouterr().err == ""


def test_ratios_no_single_mu_gives_are_fitted_in_least_squares(capfd):
    """The guide's former example, fl/f0 = 40 at three loads (d = 5): at every mu the model's ratio
    grows with the load (22 to 66 at mu = 3), so no mu gives a flat 40. The start at mu = 1.17 had an
    arc with fl < 0 at the first load (Invalid_Number_Detected at iteration 0 and a CasADi NaN line
    on stderr); the fit now starts from admissible equilibria and returns the least-squares mu,
    whose residuals say the data are not explained. The sum of squares is larger on either side."""
    f0 = np.array([5e-3, 1e-2, 2e-2])
    fit = fit_friction(f0, 40 * f0, 5.0)
    assert capfd.readouterr().err == ""
    assert 2.5 < fit.mu < 3.2 and np.max(np.abs(fit.residuals)) > 0.3
    assert fit.residuals[0] < 0 < fit.residuals[-1]  # too low at the small load, too high at the large

    def squares(mu):
        return sum(math.log(fl / (40 * f)) ** 2 for f, fl in zip(f0, _exact(f0, 5.0, mu)))

    s = fit.residuals @ fit.residuals
    assert squares(fit.mu - 0.02) > s and squares(fit.mu + 0.02) > s


def test_a_load_no_mu_gives_an_equilibrium_is_a_fit_error(capfd):
    """Two loads made at mu = 0.35 and one at f0 = 1e-7, below the pole of the sliding point branch
    (no equilibrium closes there at any mu the start tries): the two fix mu, and the third is
    refused at that mu with the model's reason."""
    f0 = np.array([1e-3, 1e-2])
    fl = _exact(f0, 5.0, 0.35)
    with pytest.raises(FitError, match=r"load 2 \(f0=1e-07.*no admissible equilibrium at the mu = 0.35.*"
                                       r"(pole|point branch|point contact reaches the driving end)"):
        fit_friction(np.append(f0, 1e-7), np.append(fl, 3e-7), 5.0)
    assert capfd.readouterr().err == ""
