"""``capstan-ocp drive FILE``: the string-limit drive of a file, its numbers, JSON, picture and refusals."""
from __future__ import annotations

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.cli import main
from capstan_ocp.drive_string import gross_slip
from capstan_ocp.drive_sweeps import DriveSweep, scaled_drive

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "drive.toml"


def _cli(*argv):
    return subprocess.run([sys.executable, "-m", "capstan_ocp", *argv], capture_output=True, text=True, cwd=ROOT)


def test_the_json_is_string_drives_numbers(capsys):
    assert main(["drive", str(EXAMPLE), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    sol = co.string_drive(co.BeltDrive.from_toml(EXAMPLE))
    assert [s["tension"] for s in out["spans"]] == sol.tensions.tolist()
    for c, o in zip(out["contacts"], sol.contacts):
        assert (c["wrap"], c["adhesion"], c["slip"], c["torque"]) == (o.wrap, o.adhesion, o.slip, o.torque)
    assert out["speed_ratio"] == list(sol.speed_ratio) and out["creep"] == list(sol.creep)
    assert (out["max_torque"], out["max_factor"], out["slips_first"]) == (sol.max_torque, sol.max_factor,
                                                                         sol.slips_first)
    assert out["shaft_loads"] == sol.shaft_loads.tolist() and out["driver_torque"] == sol.driver_torque


def test_the_text_names_every_result(capsys):
    assert main(["drive", str(EXAMPLE)]) == 0
    out = capsys.readouterr().out
    sol = co.string_drive(co.BeltDrive.from_toml(EXAMPLE))
    assert f"max torque {sol.max_torque:.6g} EA H" in out and f"pulley {sol.slips_first} slips first" in out
    for s in sol.spans:
        assert f"span {s.start}->{s.end}: tension {s.tension:.6e} EA" in out
    for c in sol.contacts:
        assert (f"pulley {c.pulley}: wrap {c.wrap:.6g} rad = adhesion {c.adhesion:.6g} + slip {c.slip:.6g}; "
                f"torque {c.torque:.6e} EA H") in out
    assert f"speed ratio {sol.speed_ratio[1]:.9g} (creep {sol.creep[1]:.6e})" in out
    assert f"shaft load ({sol.shaft_loads[1, 0]:.6e}, {sol.shaft_loads[1, 1]:.6e}) EA" in out


def test_torque_sets_the_drivers_torque_with_the_loads_in_proportion(capsys):
    assert main(["drive", str(EXAMPLE), "--torque", "0.03", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    drive = co.BeltDrive.from_toml(EXAMPLE)
    unit = co.string_drive(drive).driver_torque
    want = co.string_drive(scaled_drive(drive, 0.03 / unit))
    assert abs(out["driver_torque"] - 0.03) < 1e-15
    assert [s["tension"] for s in out["spans"]] == want.tensions.tolist()


def test_zero_torque_reports_the_limit_of_the_files_loads(capsys):
    """--torque 0: every span at the pretension, no slip arc, and the largest torque still that of
    the file's loads (their direction is kept at zero torque)."""
    assert main(["drive", str(EXAMPLE), "--torque", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    drive = co.BeltDrive.from_toml(EXAMPLE)
    sol = co.string_drive(drive)
    assert out["factor"] == 0 and out["driver_torque"] == 0 and [c["slip"] for c in out["contacts"]] == [0.0, 0.0, 0.0]
    assert all(abs(s["tension"] - drive.pretension) < 1e-12 * drive.pretension for s in out["spans"])
    assert (out["max_torque"], out["max_factor"], out["slips_first"]) == (sol.max_torque, sol.max_factor,
                                                                         sol.slips_first)
    assert main(["drive", str(EXAMPLE), "--torque", "0"]) == 0
    assert f"max torque {sol.max_torque:.6g} EA H" in capsys.readouterr().out


def test_the_plot_is_written(tmp_path, capsys):
    png = tmp_path / "drive.png"
    assert main(["drive", str(EXAMPLE), "--plot", str(png)]) == 0
    assert f"wrote {png}" in capsys.readouterr().out
    assert png.read_bytes()[:4] == b"\x89PNG" and png.stat().st_size > 10_000


def test_gross_slip_exits_1_with_one_line():
    sol = co.string_drive(co.BeltDrive.from_toml(EXAMPLE))
    proc = _cli("drive", str(EXAMPLE), "--torque", f"{1.01 * sol.max_torque}")
    assert proc.returncode == 1 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert f"gross slip: pulley {sol.slips_first}" in proc.stderr and f"{sol.max_torque:.6g} EA H" in proc.stderr


@pytest.mark.parametrize("text, words", [
    ('pretension = 1e-3\n[[pulley]]\ncenter = [0, 0]\nd = 99\nmu = 0.3\nside = "right"\n'
     '[[pulley]]\ncenter = [400, 0]\nd = 99\nside = "right"\n', "pulley 1 needs center, d, mu, side: mu missing"),
    ('[[pulley]]\ncenter = [0, 0]\nd = 99\nmu = 0.3\nside = "right"\n'
     '[[pulley]]\ncenter = [400, 0]\nd = 99\nmu = 0.3\nside = "right"\n', "give exactly one of pretension"),
    ('pretension = 1e-3\ndriver = 1\n[[pulley]]\ncenter = [0, 0]\nd = 99\nmu = 0.3\nside = "right"\n'
     '[[pulley]]\ncenter = [400, 0]\nd = 99\nmu = 0.3\nside = "right"\ntorque = 0.01\n', "the driver (pulley 1)"),
])
def test_a_bad_file_exits_2_with_one_line_naming_the_key(text, words, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    proc = _cli("drive", str(path))
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1 and words in proc.stderr and f"drive file {path}" in proc.stderr


@pytest.mark.parametrize("argv, words", [(["drive", "missing.toml"], "cannot read it"),
                                         (["drive", str(EXAMPLE), "--torque", "-1"], "--torque must be >= 0"),
                                         (["drive", str(EXAMPLE), "--torque", "nan"], "--torque must be a finite number"),
                                         (["drive", str(EXAMPLE), "--plot", "x.nope"], "no picture format .nope")])
def test_bad_arguments_exit_2(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err


def test_the_json_is_strict(capsys, tmp_path):
    """A drive given no load torque has no limit (no direction of load): null in the JSON, not NaN."""
    bare = tmp_path / "bare.toml"
    bare.write_text("".join(line for line in EXAMPLE.read_text().splitlines(keepends=True)
                            if not line.startswith("torque")))
    assert main(["drive", str(bare), "--json"]) == 0
    text = capsys.readouterr().out
    out = json.loads(text, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    assert out["max_torque"] is None and out["slips_first"] is None
    assert [s["tension"] for s in out["spans"]] == pytest.approx([1e-3] * 3, rel=1e-12)


def test_drive_sweep_runs_from_no_load_to_gross_slip(capsys):
    """By default the factors run from 0 to lambda*: the first row carries no torque (every span at
    the pretension, no slip), the last is the gross-slip state of string_drive's max_torque, its
    slip arc filling the binding pulley's wrap."""
    assert main(["drive-sweep", str(EXAMPLE), "--n", "5"]) == 0
    rows = DriveSweep.from_csv(capsys.readouterr().out).rows()
    drive = co.BeltDrive.from_toml(EXAMPLE)
    sol = co.string_drive(drive)
    assert len(rows) == 5 and rows[0]["factor"] == 0.0 and rows[0]["driver_torque"] == 0.0
    assert all(abs(rows[0][f"T{j}"] / drive.pretension - 1) < 1e-12 for j in range(3))
    assert rows[-1]["at_limit"] == 1 and sum(r["at_limit"] for r in rows) == 1
    assert abs(rows[-1]["driver_torque"] / sol.max_torque - 1) < 1e-12
    first = sol.slips_first
    assert abs(rows[-1][f"slip{first}"] / sol.contacts[first].wrap - 1) < 1e-12


def test_drive_sweep_past_gross_slip_says_so_and_writes_its_files(tmp_path):
    out, plot = tmp_path / "s.csv", tmp_path / "s.png"
    proc = _cli("drive-sweep", str(EXAMPLE), "--factors", "0", "6", "--n", "4", "--out", str(out), "--plot", str(plot))
    assert proc.returncode == 0 and "gross slip at 4.3907 times the loads" in proc.stderr
    back = DriveSweep.from_csv(out)
    # factors 0, 2, 4 solved, then the gross-slip row in place of 6 (beyond lambda* = 4.39)
    assert back.factors[:-1].tolist() == [0.0, 2.0, 4.0] and back.column("at_limit").tolist() == [0, 0, 0, 1]
    assert back.at_limit and back.max_factor == gross_slip(co.BeltDrive.from_toml(EXAMPLE))[0]
    assert plot.stat().st_size > 0


def test_drive_sweep_csv_loads_back_to_the_sweeps_table(tmp_path):
    """The table written by drive-sweep --out is sweep_drive's, and reads back (DriveSweep.from_csv, as
    SweepResult.from_csv reads the other sweeps) to the same columns, to the bit."""
    out = tmp_path / "s.csv"
    assert main(["drive-sweep", str(EXAMPLE), "--n", "6", "--out", str(out)]) == 0
    drive = co.BeltDrive.from_toml(EXAMPLE)
    res = co.sweep_drive(drive, np.linspace(0.0, gross_slip(drive)[0], 6))
    back = DriveSweep.from_csv(out)
    assert back.columns == res.columns and back.rows() == res.rows()
    assert back.scenes == [s.drive for s in res.solutions]


@pytest.mark.parametrize("argv, words", [(["--factors", "2", "1"], "--factors must be 0 <= MIN < MAX"),
                                         (["--factors", "0", "inf"], "--factors must be 0 <= MIN < MAX"),
                                         (["--n", "1"], "--n must be >= 2")])
def test_drive_sweep_refuses_a_bad_range(argv, words):
    proc = _cli("drive-sweep", str(EXAMPLE), *argv)
    assert proc.returncode == 2 and words in proc.stderr and "Traceback" not in proc.stderr


# --- with bending: --xi, the file's xi, --string ------------------------------------------------------------

@pytest.fixture(scope="module")
def bending():
    """The example solved with bending at xi = 1/12, as the CLI's --xi 1/12 must give it."""
    return co.solve_drive(co.BeltDrive.from_toml(EXAMPLE), xi=1 / 12)


def test_xi_solves_with_bending_and_the_json_says_so(capsys, bending):
    """--xi 1/12: solve_drive's numbers, labelled "bending", creep theory's beside them; without it
    the string limit's, labelled so."""
    assert main(["drive", str(EXAMPLE), "--xi", "1/12", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == "bending" and out["xi"] == 1 / 12
    assert [s["tension"] for s in out["spans"]] == pytest.approx(bending.tensions.tolist(), rel=1e-12)
    for c, o in zip(out["contacts"], bending.contacts):
        assert (c["wrap"], c["adhesion"], c["slip"]) == pytest.approx((o.wrap, o.adhesion, o.slip), rel=1e-9, abs=1e-12)
    assert (out["max_torque"], out["slips_first"]) == (pytest.approx(bending.max_torque, rel=1e-10), bending.slips_first)
    string = co.string_drive(co.BeltDrive.from_toml(EXAMPLE))
    assert [s["tension"] for s in out["string"]["spans"]] == string.tensions.tolist()
    assert out["contacts"][0]["wrap"] < string.contacts[0].wrap  # the wraps shrink with bending
    assert main(["drive", str(EXAMPLE), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["model"] == "string limit"


def test_the_text_with_bending_has_the_string_layout_and_the_change_against_it(capsys, bending):
    assert main(["drive", str(EXAMPLE), "--xi", "1/12"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("capstan_ocp drive with bending (xi = 0.0833333): driver 0")
    assert f"max torque {bending.max_torque:.6g} EA H" in out and f"pulley {bending.slips_first} slips first" in out
    s0 = bending.string
    for c, k in zip(bending.contacts, s0.contacts):
        assert f"pulley {c.pulley}: wrap {c.wrap:.6g} rad = adhesion {c.adhesion:.6g} + slip {c.slip:.6g}" in out
        assert (f"string limit: wrap {k.wrap:.6g} ({c.wrap - k.wrap:+.4g}), slip {k.slip:.6g} "
                f"({c.slip - k.slip:+.4g}) rad") in out
    assert f"shaft load ({bending.shaft_loads[1, 0]:.6e}, {bending.shaft_loads[1, 1]:.6e}) EA" in out
    assert "(a point contact)" in out  # the backside idler, wrapped by less than the elastica turns
    assert main(["drive", str(EXAMPLE)]) == 0
    assert capsys.readouterr().out.startswith("capstan_ocp drive (string limit)")


def test_torque_with_xi_is_the_drivers_torque_with_bending(capsys):
    """--torque Q --xi: the driver's torque with bending is Q (the factor corrected from creep theory's,
    whose driver torque at that factor is not Q with bending)."""
    assert main(["drive", str(EXAMPLE), "--xi", "1/12", "--torque", "0.03", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    drive = co.BeltDrive.from_toml(EXAMPLE)
    assert out["driver_torque"] == pytest.approx(0.03, rel=1e-12)
    assert abs(out["factor"] / (0.03 / drive.unit_driver_torque) - 1) > 1e-7  # (the correction was needed)
    assert out["string"]["factor"] == out["factor"]
    assert main(["drive", str(EXAMPLE), "--xi", "1/12", "--torque", "0", "--json"]) == 0
    zero = json.loads(capsys.readouterr().out)
    assert zero["factor"] == 0 and all(abs(s["tension"] / drive.pretension - 1) < 1e-9 for s in zero["spans"])


def test_a_files_xi_makes_bending_the_default_and_string_asks_for_the_limit(tmp_path, capsys, bending):
    path = tmp_path / "bent.toml"
    path.write_text("xi = 0.08333333333333333\n" + EXAMPLE.read_text())
    assert main(["drive", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == "bending" and out["xi"] == 1 / 12
    assert [s["tension"] for s in out["spans"]] == pytest.approx(bending.tensions.tolist(), rel=1e-12)
    assert main(["drive", str(path), "--string", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == "string limit"
    assert [s["tension"] for s in out["spans"]] == co.string_drive(co.BeltDrive.from_toml(EXAMPLE)).tensions.tolist()
    assert main(["drive", str(path), "--xi", "1/48", "--json"]) == 0  # --xi over the file's
    assert json.loads(capsys.readouterr().out)["xi"] == 1 / 48


@pytest.mark.parametrize("head, argv, words", [
    ("xi = -1.0\n", [], "xi must be a finite number > 0"),
    ("", ["--xi", "0"], "xi must be a finite number > 0"),
    ("", ["--xi", "1/12", "--string"], "--xi would be ignored: --string asks for the string limit"),
    ('xi = "thin"\n', [], "xi"),
])
def test_a_bad_xi_exits_2_with_one_line(head, argv, words, tmp_path):
    path = tmp_path / "d.toml"
    path.write_text(head + EXAMPLE.read_text())
    proc = _cli("drive", str(path), *argv)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1 and words in proc.stderr


def test_the_bending_plot_is_written(tmp_path, capsys):
    png = tmp_path / "bent.png"
    assert main(["drive", str(EXAMPLE), "--xi", "1/12", "--plot", str(png)]) == 0
    assert f"wrote {png}" in capsys.readouterr().out
    assert png.read_bytes()[:4] == b"\x89PNG" and png.stat().st_size > 10_000


def test_drive_sweep_with_xi_is_sweep_drive_bendings_table(capsys, bending):
    """drive-sweep --xi: sweep_drive_bending over 0 .. creep theory's lambda*, ending with the bending
    drive's own gross-slip state (a little earlier), the factors past it reported."""
    proc = _cli("drive-sweep", str(EXAMPLE), "--xi", "1/12", "--n", "3", "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["model"] == "bending" and out["xi"] == 1 / 12
    assert out["max_factor"] == pytest.approx(bending.max_factor, rel=1e-9)
    assert out["max_torque"] == pytest.approx(bending.max_torque, rel=1e-9)
    assert "gross slip at" in proc.stderr and "not solved" in proc.stderr
