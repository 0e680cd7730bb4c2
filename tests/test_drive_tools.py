"""A belt drive used as every scene is (issue 27): its file, its picture, its torque sweep, SI units."""
from __future__ import annotations

import math
import pathlib
from dataclasses import replace

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.drive_string import gross_slip
from capstan_ocp.drive_sweeps import DriveSweep, scaled_drive
from capstan_ocp.plot_drives import ADHESION, SLIP, plot_drive
from capstan_ocp.routes import Pulley

ROOT = pathlib.Path(__file__).resolve().parents[1]

#: The issue's serpentine, written in Python (examples/drive.toml is the same drive as a file).
SERPENTINE = co.BeltDrive(
    pulleys=[Pulley(center=(0.0, 0.0), d=100.0, mu=0.3, side="right"),
             Pulley(center=(400.0, 0.0), d=200.0, mu=0.3, side="right", torque=2e-2),
             Pulley(center=(200.0, -90.0), d=60.0, mu=0.3, side="left")],
    driver=0, pretension=1e-3)

TWO = co.BeltDrive([Pulley((0, 0), 99, 0.3), Pulley((400, 0), 199, 0.25, torque=0.03)], pretension=2e-3)


# --- the file ---------------------------------------------------------------------------------

def test_the_example_file_is_the_issues_drive():
    assert co.BeltDrive.from_toml(ROOT / "examples" / "drive.toml") == SERPENTINE


@pytest.mark.parametrize("drive", [SERPENTINE, replace(TWO, pretension=None, length=1275.0),
                                   replace(SERPENTINE, speed=0.02, driver=0), replace(SERPENTINE, factor=0.0),
                                   co.BeltDrive([Pulley((0, 0), 99, 0.3, torque=0.01), Pulley((400.5, 1 / 3), 199, 0.25)],
                                                driver=1, pretension=1.5e-3)])
def test_a_drive_file_round_trips_to_the_same_drive(drive, tmp_path):
    path = tmp_path / "d.toml"
    path.write_text(drive.to_toml())
    back = co.BeltDrive.from_toml(path)
    assert back == drive
    assert co.string_drive(back).tensions.tolist() == co.string_drive(drive).tensions.tolist()


PULLEY = '[[pulley]]\ncenter = [0, 0]\nd = 99\nmu = 0.3\nside = "right"\n'
LOAD = '[[pulley]]\ncenter = [400, 0]\nd = 99\nmu = 0.3\nside = "right"\ntorque = 0.01\n'


@pytest.mark.parametrize("text, match", [
    ("pretension = 1e-3\n", r"at least two \[\[pulley\]\]"),
    ("pretension = 1e-3\n" + PULLEY.replace("mu = 0.3\n", "") + LOAD, r"pulley 0 needs .*mu missing"),
    ("pretension = 1e-3\n" + PULLEY + LOAD.replace("torque", "torq"), r"pulley 1: unknown keys torq"),
    ("pretension = 1e-3\n" + PULLEY + LOAD.replace("0.01", '"x"'), r"pulley 1: torque must be a number"),
    (PULLEY + LOAD + "pretension = 1e-3\n", r"pretension belongs at the top of the file"),
    ("driver = 1.0\npretension = 1e-3\n" + PULLEY + LOAD, r"driver must be an integer"),
    ("driver = true\npretension = 1e-3\n" + PULLEY + LOAD, r"driver must be a number"),
    ("driver = 1\npretension = 1e-3\n" + PULLEY + LOAD, r"the driver \(pulley 1\) has torque"),
    ("pretension = 1e-3\nlength = 1000\n" + PULLEY + LOAD, r"exactly one of pretension"),
    ("pretension = -1e-3\n" + PULLEY + LOAD, r"pretension must be >= 0"),
    ("pretension = 1e-3\nfactor = -1\n" + PULLEY + LOAD, r"factor must be >= 0"),
    ("pretension = 1e-3\nbelt = 1\n" + PULLEY + LOAD, r"unknown keys belt"),
    ("pretension = 1e-3\n" + PULLEY + LOAD.replace("400", "50"), r"pulleys 0 and 1 overlap"),
    ("pretension = 1e-3\n[[pulley\n", r"not TOML"),
])
def test_bad_drive_files_name_the_file_and_the_key(text, match, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match) as info:
        co.BeltDrive.from_toml(path)
    assert str(info.value).startswith(f"drive file {path}")


def test_a_route_file_still_refuses_a_torque(tmp_path):
    """The pulley reader is shared: a route's pulley allows no torque (a Route has open ends)."""
    path = tmp_path / "r.toml"
    path.write_text('pull0 = [0, -1]\npullL = [0, -1]\n' + LOAD)
    with pytest.raises(ValueError, match=r"route file .*pulley 0: unknown keys torque"):
        co.RouteScene.from_toml(path)


# --- the picture ------------------------------------------------------------------------------

def _lines(ax, color):
    from matplotlib.colors import to_rgba
    return [ln for ln in ax.lines if to_rgba(ln.get_color()) == to_rgba(color)]


@pytest.mark.parametrize("drive", [SERPENTINE, TWO])
def test_the_picture_draws_each_arc_from_touch_down_to_lift_off(drive):
    """Each pulley's adhesion arc starts at its touch-down point; its slip arc ends at its lift-off
    point (the arcs are turned on the pulley's side); their angles are the solution's."""
    sol = co.string_drive(drive)
    ax = plot_drive(sol)
    adh, slip = _lines(ax, ADHESION), _lines(ax, SLIP)
    moving = [c for c in sol.contacts if c.slip > 0]
    assert len(adh) == len(sol.contacts) and len(slip) == len(moving)
    loop = sol.loop
    for c, line in zip(sol.contacts, adh):
        xy = np.column_stack(line.get_data())
        i = c.pulley
        np.testing.assert_allclose(xy[0], loop.touchdown[i], atol=1e-9 * loop.radii[i])
        if c.slip == 0:
            np.testing.assert_allclose(xy[-1], loop.liftoff[i], atol=1e-9 * loop.radii[i])
        centre = np.array(loop.pulleys[i].center)
        np.testing.assert_allclose(np.hypot(*(xy - centre).T), loop.radii[i], rtol=1e-12)
    for c, line in zip(moving, slip):
        xy = np.column_stack(line.get_data())
        np.testing.assert_allclose(xy[-1], loop.liftoff[c.pulley], atol=1e-9 * loop.radii[c.pulley])
        centre = np.array(loop.pulleys[c.pulley].center)
        a = np.unwrap(np.arctan2(*(xy - centre).T[::-1]))
        assert math.isclose(abs(a[-1] - a[0]), c.slip, rel_tol=1e-12)
    labels = " ".join(t.get_text() for t in ax.texts)
    for s in sol.spans:
        assert f"T{s.start} = {s.tension:.4e}" in labels  # (span j's tension T_j)
    assert "shaft loads" in ax.get_title()


def test_the_shaft_load_arrows_point_along_the_shaft_loads():
    sol = co.string_drive(SERPENTINE)
    ax = plot_drive(sol)
    arrows = [t for t in ax.texts if getattr(t, "arrow_patch", None) is not None
              and t.arrow_patch.get_edgecolor()[:3] == pytest.approx((0.17254901960784313, 0.6274509803921569,
                                                                       0.17254901960784313))]
    assert len(arrows) == len(sol.contacts)
    for a, p, F in zip(arrows, sol.loop.pulleys, sol.shaft_loads):
        d = np.array(a.xy) - np.array(p.center)
        assert math.isclose(math.atan2(d[1], d[0]), math.atan2(F[1], F[0]), abs_tol=1e-12)


# --- the sweep --------------------------------------------------------------------------------

@pytest.mark.parametrize("drive", [SERPENTINE, TWO, replace(TWO, speed=0.02)])
def test_the_sweep_ends_at_the_drives_gross_slip(drive):
    sol = co.string_drive(drive)
    res = co.sweep_drive(drive, np.linspace(0.0, 2 * sol.max_factor, 21))
    assert res.at_limit and res.max_factor == sol.max_factor and res.slips_first == sol.slips_first
    assert math.isclose(res.max_torque, sol.max_torque, rel_tol=1e-14)
    assert math.isclose(res.driver_torque[-1], sol.max_torque, rel_tol=1e-12)
    # At the end the first pulley's slip arc fills its wrap; before, every slip arc is inside its wrap.
    k = sol.slips_first
    assert math.isclose(res.slip[-1, k], res.wraps[k], rel_tol=1e-10)
    assert np.all(res.slip[:-1] < res.wraps)
    assert np.all(np.diff(res.slip[:, k]) > 0) and np.all(np.diff(res.creep[:, 1]) > 0)
    assert res.skipped.tolist() == np.linspace(0.0, 2 * sol.max_factor, 21)[11:].tolist()
    assert f"pulley {k}" in res.stopped and "gross slip" in res.stopped


def test_each_sweep_point_is_the_scaled_drives_solve():
    res = co.sweep_drive(SERPENTINE, [0.0, 0.5, 1.0, 3.0])
    assert not res.at_limit and res.stopped is None and res.factors.tolist() == [0.0, 0.5, 1.0, 3.0]
    for x, row_T, row_s, row_c, tq in zip(res.factors, res.tensions, res.slip, res.creep, res.driver_torque):
        one = co.string_drive(scaled_drive(SERPENTINE, x))
        assert row_T.tolist() == one.tensions.tolist()
        assert row_s.tolist() == [c.slip for c in one.contacts] and row_c.tolist() == list(one.creep)
        assert tq == one.driver_torque
    # At zero torque every span carries the pretension and no arc slips.
    np.testing.assert_allclose(res.tensions[0], SERPENTINE.pretension, rtol=1e-12)
    assert res.slip[0].tolist() == [0.0, 0.0, 0.0]
    df = res.to_pandas()
    assert list(df.columns) == list(res.columns) and len(df) == 4
    assert df["slip1"].tolist() == res.slip[:, 1].tolist() and df["T0"].tolist() == res.tensions[:, 0].tolist()


@pytest.mark.parametrize("factors, match", [([], "non-empty"), ([0.0, -1.0], "increasing"), ([1.0, 1.0], "increasing"),
                                            ([-0.5, 1.0], ">= 0"), ([0.0, np.nan], "finite")])
def test_bad_factors_are_refused(factors, match):
    with pytest.raises(ValueError, match=f"factors must be.*{match}"):
        co.sweep_drive(SERPENTINE, factors)


def test_a_drive_without_a_load_has_nothing_to_sweep():
    bare = replace(SERPENTINE, pulleys=[replace(p, torque=0.0) for p in SERPENTINE.pulleys])
    with pytest.raises(ValueError, match="no pulley carries a load torque"):
        co.sweep_drive(bare, [0.0, 1.0])


def test_a_drive_scaled_to_zero_torque_keeps_its_load_and_its_limit():
    """scaled_drive(drive, 0) carries no torque but keeps the pulleys' torques as the load's
    direction: its solve reports the loaded drive's limit, and its sweep is the loaded drive's."""
    zero = scaled_drive(SERPENTINE, 0.0)
    assert zero.factor == 0.0 and zero.torques.tolist() == [0.0, 0.0, 0.0] and zero.driver_torque == 0.0
    sol, loaded = co.string_drive(zero), co.string_drive(SERPENTINE)
    assert (sol.max_factor, sol.max_torque, sol.slips_first) == (loaded.max_factor, loaded.max_torque,
                                                                 loaded.slips_first)
    res = co.sweep_drive(zero, [0.0, 0.5, 1.0])
    assert res.tensions.tolist() == co.sweep_drive(SERPENTINE, [0.0, 0.5, 1.0]).tensions.tolist()
    assert all(s.max_torque == res.max_torque for s in res.solutions)  # the row at 0 too


def test_every_factor_beyond_gross_slip_without_the_limit_row_is_refused():
    lam, first = gross_slip(SERPENTINE)
    with pytest.raises(co.NoEquilibriumError, match=f"pulley {first}"):
        co.sweep_drive(SERPENTINE, [lam * 1.1, lam * 1.2], limit=False)


def test_the_sweep_plot_marks_the_gross_slip_torque():
    res = co.sweep_drive(SERPENTINE, np.linspace(0, 5, 11))
    top, bottom = res.plot()
    for ax in (top, bottom):
        vertical = [ln for ln in ax.lines if np.ptp(np.asarray(ln.get_xdata(), dtype=float)) == 0]
        assert any(ln.get_xdata()[0] == res.max_torque for ln in vertical)
    creep = [ln for ln in top.lines if ln.get_label() == "pulley 1"][0]
    np.testing.assert_array_equal(creep.get_ydata(), 100 * res.creep[:, 1])


# --- SI units ---------------------------------------------------------------------------------

STEEL = co.BELTS["steel"]
SI_PULLEYS = [Pulley((0.0, 0.0), 0.05, 0.15), Pulley((0.2, 0.01), 0.08, 0.15, torque=0.1),
              Pulley((0.1, -0.03), 0.02, 0.15, "left")]


def test_si_results_are_the_dimensionless_ones_times_the_scales():
    H, EA = STEEL.H, STEEL.EA
    res = co.drive_si(STEEL, SI_PULLEYS, pretension=20.0)
    own = co.string_drive(co.BeltDrive([Pulley((q.center[0] / H, q.center[1] / H), q.d / H, q.mu, q.side,
                                                q.torque / (EA * H)) for q in SI_PULLEYS], pretension=20.0 / EA))
    np.testing.assert_allclose(res.tensions_N, own.tensions * EA, rtol=1e-13)
    np.testing.assert_allclose(res.shaft_loads_N, np.asarray(own.shaft_loads) * EA, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(res.creep_percent, 100 * np.array(own.creep), rtol=1e-13)
    assert math.isclose(res.driver_torque_Nm, own.driver_torque * EA * H, rel_tol=1e-13)
    assert math.isclose(res.max_torque_Nm, own.max_torque * EA * H, rel_tol=1e-13)
    for c, o in zip(res.contacts, own.contacts):
        assert c["slip"] == o.slip and c["adhesion"] == o.adhesion
        assert math.isclose(c["torque_Nm"], o.torque * EA * H, rel_tol=1e-13, abs_tol=1e-15)
        assert math.isclose(c["slip_mm"], o.slip_length * H * 1e3, rel_tol=1e-13, abs_tol=1e-15)
    # The torque in N m is the tension step times the contact radius in metres, (H + D) / 2.
    c = res.contacts[1]
    assert math.isclose(c["torque_Nm"], (c["T_out_N"] - c["T_in_N"]) * (H + 0.08) / 2, rel_tol=1e-10)
    assert math.isclose(c["torque_Nm"], 0.1, rel_tol=1e-12)


def test_si_with_bending_is_solve_drive_times_the_scales():
    """bending=True: solve_drive on the drive in H and EA with the belt's own xi (its section's, 1/12
    for the steel strip), scaled back as in the string limit; the arcs' lengths on the contact
    radius; the load's torque still the given 0.1 N m; the contacts shorter than creep theory's."""
    H, EA = STEEL.H, STEEL.EA
    res = co.drive_si(STEEL, SI_PULLEYS, pretension=20.0, bending=True)
    drive = co.BeltDrive([Pulley((q.center[0] / H, q.center[1] / H), q.d / H, q.mu, q.side, q.torque / (EA * H))
                          for q in SI_PULLEYS], pretension=20.0 / EA)
    own = co.solve_drive(drive, xi=STEEL.xi)
    assert res.solution.xi == STEEL.xi == 1 / 12
    np.testing.assert_allclose(res.tensions_N, own.tensions * EA, rtol=1e-12)
    np.testing.assert_allclose(res.creep_percent, 100 * np.array(own.creep), rtol=1e-9, atol=1e-12)
    assert math.isclose(res.max_torque_Nm, own.max_torque * EA * H, rel_tol=1e-10)
    string = co.drive_si(STEEL, SI_PULLEYS, pretension=20.0)
    for c, o, q, s in zip(res.contacts, own.contacts, drive.pulleys, string.contacts):
        assert math.isclose(c["slip_mm"], o.slip * q.R * H * 1e3, rel_tol=1e-9, abs_tol=1e-12)
        assert math.isclose(c["torque_Nm"], o.torque * EA * H, rel_tol=1e-9, abs_tol=1e-15)
        assert c["wrap"] < s["wrap"]
    assert math.isclose(res.contacts[1]["torque_Nm"], 0.1, rel_tol=1e-10)
    np.testing.assert_allclose(res.solution.string.tensions * EA, string.tensions_N, rtol=1e-13)
    assert "with bending, xi = 0.08333" in res.summary() and "string limit" in string.summary()


def test_si_speed_is_the_centrifugal_tension_of_the_density():
    """At zero torque the span tension stays the pretension; the contact force falls by the
    centrifugal tension rho A v^2 (1 + T0 / EA) (docs/drives.md (9)): the shaft load of an open
    belt on two equal pulleys is 2 (P - rho A v^2 (1 + P / EA))."""
    P, v, rho = 20.0, 25.0, 7850.0
    bare = [replace(q, torque=0.0) for q in SI_PULLEYS[:2]]
    bare[1] = replace(bare[1], d=0.05, center=(0.2, 0.0))
    res = co.drive_si(STEEL, bare, pretension=P, speed=v, density=rho)
    np.testing.assert_allclose(res.tensions_N, P, rtol=1e-12)
    centrifugal = rho * STEEL.area * v ** 2 * (1 + P / STEEL.EA)
    # (The tension is the root of the length equation, to 1e-15 of L0: a few 1e-11 of T0 = 6e-5 EA,
    # and the difference P - rho A v^2 halves it again.)
    assert math.isclose(math.hypot(*res.shaft_loads_N[0]), 2 * (P - centrifugal), rel_tol=1e-10)


def test_si_refusals_speak_si():
    with pytest.raises(ValueError, match="density must be > 0"):
        co.drive_si(STEEL, SI_PULLEYS, pretension=20.0, speed=10.0)
    with pytest.raises(ValueError, match=r"pretension must be >= 0 \(N\)"):
        co.drive_si(STEEL, SI_PULLEYS, pretension=-1.0)
    limit = co.drive_si(STEEL, SI_PULLEYS, pretension=20.0).max_torque_Nm
    heavy = [replace(q, torque=q.torque * 10) for q in SI_PULLEYS]
    with pytest.raises(co.NoEquilibriumError, match="N m") as info:
        co.drive_si(STEEL, heavy, pretension=20.0)
    assert f"{limit:.6g} N m" in str(info.value)


def test_si_refusals_of_the_drive_itself_speak_si():
    """What BeltDrive refuses in units of H and EA, drive_si says in metres, N m and m/s, with the
    numbers derived here: the driver's torque as given, the overlap from the diameters and the
    belt's thickness, the speed limit sqrt(T0 / (1 + T0)) times the wave speed sqrt(E / rho)."""
    on_driver = [replace(SI_PULLEYS[0], torque=0.25), *SI_PULLEYS[1:]]
    with pytest.raises(ValueError, match=r"the driver \(pulley 0\) has torque = 0.25 N m"):
        co.drive_si(STEEL, on_driver, pretension=20.0)
    close = [SI_PULLEYS[0], replace(SI_PULLEYS[1], center=(0.05, 0.0)), SI_PULLEYS[2]]
    reach = 0.5 * (0.05 + STEEL.H) + 0.5 * (0.08 + STEEL.H)
    with pytest.raises(ValueError, match=rf"pulleys 0 and 1 overlap: their centres are 0.05 m apart, less than "
                                         rf"{reach:.6g} m"):
        co.drive_si(STEEL, close, pretension=20.0)
    t0 = 20.0 / STEEL.EA
    v_max = math.sqrt(t0 / (1 + t0)) * math.sqrt(STEEL.E / 7850.0)
    with pytest.raises(ValueError, match=rf"speed must be below {v_max:.6g} m/s"):
        co.drive_si(STEEL, SI_PULLEYS, pretension=20.0, speed=1.01 * v_max, density=7850.0)
    co.drive_si(STEEL, SI_PULLEYS, pretension=20.0, speed=0.5 * v_max, density=7850.0)  # below it: solved


def test_the_si_gross_slip_refusal_is_the_solves_sentence_in_n_m():
    """One sentence, one source: drive_si's refusal is string_drive's on the same drive in H and EA,
    its driver torque (the one number with a unit) converted to N m, and drive_units writes none of it."""
    H, EA = STEEL.H, STEEL.EA
    heavy = [replace(q, torque=q.torque * 10) for q in SI_PULLEYS]
    with pytest.raises(co.NoEquilibriumError) as si:
        co.drive_si(STEEL, heavy, pretension=20.0)
    own = co.BeltDrive([Pulley((q.center[0] / H, q.center[1] / H), q.d / H, q.mu, q.side, q.torque / (EA * H))
                        for q in heavy], pretension=20.0 / EA)
    with pytest.raises(co.NoEquilibriumError) as dimensionless:
        co.string_drive(own)
    lam, first = gross_slip(own)
    torque = lam * own.driver_torque
    assert str(dimensionless.value).endswith(f"(a driver torque of {torque:.6g} EA H)")
    assert str(si.value) == str(dimensionless.value).replace(f"{torque:.6g} EA H", f"{torque * EA * H:.6g} N m")
    source = (ROOT / "capstan_ocp" / "drive_units.py").read_text()
    assert "cannot transmit" not in source and "holds at most" not in source


def test_a_frictionless_si_drive_says_why_it_slips():
    """mu forgotten (0) on the driver: the SI refusal gives the same reason as the dimensionless solve."""
    bare = [replace(SI_PULLEYS[0], mu=0.0), *SI_PULLEYS[1:]]
    with pytest.raises(co.NoEquilibriumError, match=r"it has no friction \(mu = 0\)"):
        co.drive_si(STEEL, bare, pretension=20.0)


def test_a_drive_sweep_csv_reads_back_to_its_table(tmp_path):
    res = co.sweep_drive(co.BeltDrive.from_toml(ROOT / "examples" / "drive.toml"), np.arange(0, 6.5, 1))
    path = tmp_path / "sweep.csv"
    text = res.to_csv(path)
    back = np.genfromtxt(path, delimiter=",", names=True)
    assert open(path, newline="").read() == text and list(back.dtype.names) == list(res.columns)
    for name, column in res.columns().items():  # (0.9's call: the numeric columns by name)
        assert np.array_equal(back[name], np.asarray(column, dtype=float), equal_nan=True)  # repr: to the bit


def test_a_drive_sweep_is_a_sweep_result(tmp_path):
    """The drive's sweep has every sweep's conventions (SweepResult): a sequence of solutions, columns
    by name, CSV and npz that read back to the same table (each row's drive rebuilt, and the limit
    from it), pandas, and a column's plot; its own attributes are the table's columns."""
    drive = co.BeltDrive.from_toml(ROOT / "examples" / "drive.toml")
    res = co.sweep_drive(drive, np.arange(0, 6.5, 1))
    assert isinstance(res, co.SweepResult) and res.vary == "factor" and res.pulleys == 3
    assert len(res) == 6 and res[2] is res.solutions[2] and list(res) == list(res.solutions)
    assert res.ok.all() and res.values.tolist() == res.factors.tolist()
    for k, sol in enumerate(res):
        assert res.column("T1")[k] == sol.tensions[1] and res.column("slip0")[k] == sol.contacts[0].slip
        assert res.column("speed_ratio1")[k] == sol.speed_ratio[1]
        assert res.column("driver_torque")[k] == sol.driver_torque
        assert res.shaft_loads[k].tolist() == sol.shaft_loads.tolist() and res.scenes[k] == sol.drive
    assert res.column("at_limit").tolist() == [0, 0, 0, 0, 0, 1] and list(res.column("side2")) == ["left"] * 6
    for back in (DriveSweep.from_csv(res.to_csv()), _npz(res, tmp_path)):
        assert type(back) is DriveSweep and back.rows() == res.rows() and back[0] is None
        assert back.scenes == res.scenes and back.drive == drive
        assert (back.max_factor, back.max_torque, back.slips_first, back.at_limit) == (
            res.max_factor, res.max_torque, res.slips_first, True)
        for name in ("factors", "driver_torque", "tensions", "slip", "adhesion", "creep", "speed_ratio", "wraps"):
            assert np.array_equal(getattr(back, name), getattr(res, name)), name
    assert "T1" in repr(res.to_pandas().columns.tolist())
    ax = res.plot("T1")
    assert ax.get_lines()[0].get_ydata().tolist() == res.tensions[:, 1].tolist()
    with pytest.raises(ValueError, match="y must be a numeric column"):
        res.plot(y="side0")
    with pytest.raises(ValueError, match="columns .* of a drive sweep are missing"):
        DriveSweep.from_csv("factor,T0\n0,1\n")


def _npz(res, tmp_path):
    res.to_npz(tmp_path / "s.npz")
    return DriveSweep.from_npz(tmp_path / "s.npz")


def test_a_drive_given_by_its_length_is_refused_in_si_as_well():
    """With length= the checks of BeltDrive come in metres too: both or neither of pretension and
    length, a belt longer than the loop (slack), and the speed limit from the pretension that the
    length sets, T0 = L_loop / L - 1."""
    from capstan_ocp.drives import drive_loop

    H = STEEL.H
    loop_m = drive_loop([Pulley((p.center[0] / H, p.center[1] / H), p.d / H, p.mu, p.side)
                         for p in SI_PULLEYS]).length * H
    with pytest.raises(ValueError, match=r"give exactly one of pretension \(.*N.*\) and length \(.*m\)"):
        co.drive_si(STEEL, SI_PULLEYS, pretension=20.0, length=loop_m)
    with pytest.raises(ValueError, match=r"give exactly one"):
        co.drive_si(STEEL, SI_PULLEYS)
    with pytest.raises(ValueError, match=rf"length must be in \(0, {loop_m:.10g}\] m"):
        co.drive_si(STEEL, SI_PULLEYS, length=1.001 * loop_m)
    length = loop_m / (1 + 20.0 / STEEL.EA)  # the belt that 20 N stretches over the loop
    t0 = loop_m / length - 1
    v_max = math.sqrt(t0 / (1 + t0)) * math.sqrt(STEEL.E / 7850.0)
    with pytest.raises(ValueError, match=rf"speed must be below {v_max:.6g} m/s for a belt of"):
        co.drive_si(STEEL, SI_PULLEYS, length=length, speed=1.01 * v_max, density=7850.0)
    by_length = co.drive_si(STEEL, SI_PULLEYS, length=length)
    by_tension = co.drive_si(STEEL, SI_PULLEYS, pretension=20.0)
    assert np.allclose(by_length.tensions_N, by_tension.tensions_N, rtol=1e-9)
