"""The command line: output, JSON, files, and exit statuses."""
import contextlib
import io
import json
import re
import os
import subprocess
import sys

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.cli import main


def test_solve_prints_regime_ratio_and_geometry(capsys):
    assert main(["solve", "0.02", "5", "0.35"]) == 0
    out = capsys.readouterr().out
    assert "regime   arc" in out and "fl/f0    2.19855144" in out and "s_b, s_c 17.398849, 23.523124" in out


def test_solve_json(capsys):
    assert main(["solve", "2e-3", "5", "0.35", "--xi", "1/12", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["regime"] == "point" and round(d["s_a"], 2) == 21.87


def test_transition(capsys):
    assert main(["transition", "5", "0"]) == 0
    assert abs(float(capsys.readouterr().out) - 0.004631671255) < 1e-11


def test_sweep_writes_files(tmp_path, capsys):
    csv, npz, png = tmp_path / "a.csv", tmp_path / "a.npz", tmp_path / "a.png"
    assert main(["sweep", "5", "0.35", "--f0", "1e-3", "2e-2", "--n", "5", "--out", str(csv),
                 "--npz", str(npz), "--plot", str(png)]) == 0
    assert "5/5 loads solved" in capsys.readouterr().out
    assert csv.stat().st_size > 0 and npz.stat().st_size > 0 and png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("argv", [["solve", "0.02", "5", "-1"], ["solve", "0.02", "5"], ["solve", "x", "5", "0.3"],
                                  ["sweep", "5", "0.3", "--n", "0"], ["bogus"]])
def test_bad_arguments_exit_2_with_one_line(argv):
    proc = subprocess.run([sys.executable, "-m", "capstan_ocp", *argv], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


@pytest.mark.parametrize("argv, words", [
    (["sweep", "-", "0.35", "--vary", "phi", "--range", "1", "2", "--load", "0.02"],
     "d is not swept (--vary phi): give it a number"),
    (["sweep", "5", "0.35", "--vary", "mu", "--range", "0.1", "0.2", "--load", "0.02"],
     "mu is swept (--vary mu): write - in its place"),
])
def test_a_dash_in_the_wrong_place_is_named(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err, err


def test_no_equilibrium_exits_1_with_the_reason():
    proc = subprocess.run([sys.executable, "-m", "capstan_ocp", "solve", "5e-5", "5", "0.35"], capture_output=True,
                          text=True)
    assert proc.returncode == 1 and "no admissible equilibrium" in proc.stderr and "Traceback" not in proc.stderr


def test_belt(capsys):
    assert main(["belt", "steel", "--F0", "9.81", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["belt"] == "steel" and 1.0 < d["ratio"] < d["classic"]


def _cli(*argv, cwd=None, **kw):
    return subprocess.run([sys.executable, "-m", "capstan_ocp", *argv], capture_output=True, text=True, cwd=cwd, **kw)


@pytest.mark.parametrize("argv", [
    ["sweep", "5", "0.35", "--n", "3", "--out", "/nonexistent/dir/x.csv"],
    ["sweep", "5", "0.35", "--n", "3", "--out", "{tmp}/ok.csv", "--plot", "/nonexistent/dir/x.png"],
    ["sweep", "5", "0.35", "--n", "3", "--npz", "{tmp}"],
    ["fit", "{tmp}/data.csv", "--d", "5", "--plot", "/nonexistent/x.png"],
    ["figures", "--out", "{tmp}/data.csv"],
    ["solve", "0.02", "5", "0.35", "--profile", "{tmp}/data.csv/p.csv"],  # its folder is a file
])
def test_output_paths_are_checked_before_any_work(argv, tmp_path):
    (tmp_path / "data.csv").write_text("f0,fl\n0.005,0.0097\n0.01,0.0196\n")
    proc = _cli(*[a.format(tmp=tmp_path) for a in argv])
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert not (tmp_path / "ok.csv").exists()  # nothing written before the check


def test_a_closed_pipe_is_not_a_traceback():
    proc = subprocess.run(f"{sys.executable} -m capstan_ocp solve 0.02 5 0.35 | head -1", shell=True,
                          capture_output=True, text=True)
    assert proc.stdout.startswith("capstan_ocp: f0=0.02") and proc.stdout.count("\n") == 1
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr


def test_a_reader_that_leaves_at_once_costs_no_file(tmp_path):
    """solve writes its files before it prints: a reader of stdout that has gone before the summary
    (here closed before the process writes at all) leaves the PNG and the CSV written."""
    plot, profile = tmp_path / "rod.png", tmp_path / "p.csv"
    proc = subprocess.Popen([sys.executable, "-m", "capstan_ocp", "solve", "0.02", "5", "0.35", "--plot", str(plot),
                             "--profile", str(profile)], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # the reader is gone: the first print raises BrokenPipeError
    err = proc.stderr.read().decode()
    proc.wait()
    assert plot.stat().st_size > 0 and profile.read_text().startswith("s,")
    assert "Traceback" not in err


def test_a_sweep_with_no_solved_point_exits_1(tmp_path):
    proc = _cli("sweep", "5", "0.35", "--f0", "1e-6", "2e-6", "--n", "2", "--out", str(tmp_path / "x.csv"))
    assert proc.returncode == 1 and "0/2 loads solved" in proc.stderr


def test_a_sweep_without_out_writes_no_file(tmp_path):
    proc = _cli("sweep", "5", "0.35", "--f0", "1e-3", "2e-3", "--n", "2", cwd=tmp_path)
    assert proc.returncode == 0 and list(tmp_path.iterdir()) == []
    assert proc.stdout.splitlines()[0].startswith("f0,d,mu") and len(proc.stdout.splitlines()) == 3
    assert "2/2 loads solved" in proc.stderr


@pytest.mark.parametrize("text", [
    "\ufefff0,fl\n0.005,0.0097\n0.01,0.0196\n0.02,0.0440\n",      # Excel's "CSV UTF-8"
    " f0 , fl \n0.005,0.0097\n0.01,0.0196\n0.02,0.0440\n",        # spaces around the names
    "f0;fl\n0.005;0.0097\n0.01;0.0196\n0.02;0.0440\n",            # semicolons
])
def test_csv_as_spreadsheets_write_it(text, tmp_path):
    path = tmp_path / "d.csv"
    path.write_text(text, encoding="utf-8")
    proc = _cli("fit", str(path), "--d", "5", "--json")
    assert proc.returncode == 0, proc.stderr
    assert 0.3 < json.loads(proc.stdout)["mu"] < 0.4


def test_csv_without_the_columns_names_those_it_found(tmp_path):
    (tmp_path / "d.csv").write_text("load,drive\n1,2\n")
    proc = _cli("fit", str(tmp_path / "d.csv"), "--d", "5")
    assert proc.returncode == 2 and "found 'load', 'drive'" in proc.stderr


@pytest.mark.parametrize("phi,says", [("400deg", "got 400deg"), ("90", "for degrees write 90deg"),
                                      ("-90deg", "got -90deg"), ("=-90deg", "got -90deg")])
def test_angle_messages_echo_what_was_typed(phi, says):
    argv = ["solve", "0.02", "5", "0.35"] + ([f"--phi{phi}"] if phi.startswith("=") else ["--phi", phi])
    proc = _cli(*argv)
    assert proc.returncode == 2 and says in proc.stderr and proc.stderr.count("\n") == 1


def test_angles_in_multiples_of_pi(capsys):
    assert main(["solve", "0.02", "5", "0.35", "--phi", "pi/2", "--json"]) == 0
    assert abs(json.loads(capsys.readouterr().out)["phi"] - 1.5707963267948966) < 1e-15


def test_strain_beyond_the_inextensible_model_warns():
    """The steel belt at 100 kN: fl/f0 from the inextensible model at a strain of about 50%."""
    proc = _cli("belt", "steel", "--F0", "100000")
    assert proc.returncode == 0 and "warning:" in proc.stderr and "solve with --extensible" in proc.stderr
    assert "extensible=True" not in proc.stderr  # the command line's words, not the Python keyword
    quiet = _cli("belt", "steel", "--F0", "9.81")
    assert "warning" not in quiet.stderr


def test_solve_writes_the_picture_and_the_profile(tmp_path, capsys):
    png, prof = tmp_path / "rod.png", tmp_path / "profile.csv"
    assert main(["solve", "0.02", "5", "0.35", "--plot", str(png), "--profile", str(prof)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    import capstan_ocp as co

    p = co.solve(0.02, 5, 0.35).profile
    lines = prof.read_text().splitlines()
    assert lines[0] == ",".join([*p.FIELDS, "phase", "knot"]) and len(lines) == len(p.s) + 1
    assert np.array_equal([float(r.split(",")[2]) for r in lines[1:]], p.y)
    assert main(["solve", "0.02", "5", "0.35", "--plot", str(tmp_path / "no" / "r.png")]) == 2  # checked first


BELT_FIELDS = ["--E", "155.8e9", "--H", "0.20e-3", "--W", "9.95e-3", "--L", "0.696"]


def test_a_users_own_belt_is_the_built_in_one_with_the_same_numbers(tmp_path, capsys):
    assert main(["belt", "steel", "--F0", "9.81", "--json"]) == 0
    steel = json.loads(capsys.readouterr().out)
    assert main(["belt", *BELT_FIELDS, "--mu", "0.15", "--F0", "9.81", "--json"]) == 0
    own = json.loads(capsys.readouterr().out)
    (tmp_path / "b.toml").write_text('name = "my steel"\nE = 155.8e9\nH = 0.20e-3\nW = 9.95e-3\nL = 0.696\n'
                                     'section = "rectangle"\nmu = 0.15\nD = 0.05\n')
    assert main(["belt", str(tmp_path / "b.toml"), "--F0", "9.81", "--json"]) == 0
    from_file = json.loads(capsys.readouterr().out)
    for d in (own, from_file):
        for k in ("FL_N", "ratio", "S_b_mm", "S_c_mm", "wrap_deg", "error_FL_N"):
            assert d[k] == steel[k], k
    assert from_file["belt"] == "my steel"
    import capstan_ocp as co

    mine = co.Belt(E=155.8e9, H=0.20e-3, W=9.95e-3, L=0.696)
    assert co.solve_si(mine, 9.81, mu=0.15).FL == co.solve_si(co.BELTS["steel"], 9.81).FL
    assert main(["belt", "steel", "--mu", "0.3", "--F0", "9.81", "--json"]) == 0  # --mu overrides
    assert json.loads(capsys.readouterr().out)["mu"] == 0.3


@pytest.mark.parametrize("argv,says", [
    (["--E", "1e9", "--H", "1e-3", "--W", "1e-2"], "missing --L"),
    (BELT_FIELDS, "--mu must be given"),
    (["--E", "-1", "--H", "1e-3", "--W", "1e-2", "--L", "1", "--mu", "0.2"], "E must be > 0 (SI units)"),
    (["steel", "--H", "1e-3"], "--mu must be given"),  # a modified belt has no measured friction
    (["nylon"], "belt must be steel, polyurethane or a TOML file"),
    (["steel", "--D", "1.0"], "D = 1 m is too large"),
])
def test_belt_errors_name_the_argument_in_si(argv, says):
    proc = _cli("belt", *argv)
    assert proc.returncode == 2 and says in proc.stderr and "Traceback" not in proc.stderr


def test_belt_file_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("E = 1e9\nH = 1e-3\nthickness = 2\n")
    proc = _cli("belt", str(bad))
    assert proc.returncode == 2 and "unknown keys thickness" in proc.stderr
    bad.write_text("E = 1e9\n")
    assert "H, L must be given" in _cli("belt", str(bad)).stderr
    bad.write_text("E = = 1\n")
    assert "not TOML" in _cli("belt", str(bad)).stderr


# --- issue 25, item 4: the command line ------------------------------------------------------

ROUTE_ONE = 'pull0 = [0.0, -1.0]\npullL = [0.0, -1.0]\nell = 40.0\n[[pulley]]\ncenter = [0.0, 0.0]\nd = 5.0\nmu = 0.35\nside = "right"\n'
DATA = "f0,fl\n0.005,0.0097\n0.01,0.0196\n0.02,0.0440\n"


def _refused_where(path: str) -> bool:
    """True when the system refuses a write at ``path`` although its folder exists (the case of the test)."""
    try:
        with open(path, "w") as fh:
            fh.write("x" * 100)
    except OSError:
        return True
    return False


@pytest.mark.parametrize("argv", [
    ["solve", "0.02", "5", "0.35", "--profile", "/sys/capstan_profile.csv"],
    ["solve", "0.02", "5", "0.35", "--profile", "/dev/full"],
    ["solve", "0.02", "5", "0.35", "--plot", "/sys/capstan_rod.png"],
    ["sweep", "5", "0.35", "--f0", "1e-3", "2e-3", "--n", "2", "--out", "/sys/capstan.csv"],
    ["sweep", "5", "0.35", "--f0", "1e-3", "2e-3", "--n", "2", "--npz", "/sys/capstan.npz"],
    ["sweep", "5", "0.35", "--f0", "1e-3", "2e-3", "--n", "2", "--plot", "/sys/capstan.png"],
    ["fit", "{tmp}/d.csv", "--d", "5", "--plot", "/sys/capstan_fit.png"],
    ["route", "{tmp}/r.toml", "0.02", "--plot", "/sys/capstan_route.png"],
    ["figures", "--out", "/sys/capstan_figures"],
])
def test_a_write_the_system_refuses_is_one_line_and_status_2(argv, tmp_path, capsys):
    """Paths whose folder exists and passes os.access as root, but where the write itself fails
    (sysfs refuses new files, /dev/full has no space): caught at the write, not a traceback."""
    (tmp_path / "d.csv").write_text(DATA)
    (tmp_path / "r.toml").write_text(ROUTE_ONE)
    argv = [a.format(tmp=tmp_path) for a in argv]
    target = argv[argv.index("--out") + 1] if "--out" in argv else argv[-1]
    if not os.path.exists(os.path.dirname(target)) or not _refused_where(target if "figures" not in argv else
                                                                          os.path.join(target, "x")):
        pytest.skip(f"{target} is writable here")
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot write" in err and target in err, err


def _no_work(monkeypatch, why):
    """Every solver entry the commands use fails the test (the modules imported first, so that
    none keeps the real function from an import made while patched)."""
    import capstan_ocp.fit
    import capstan_ocp.route_solver
    import capstan_ocp.solver
    import capstan_ocp.sweeps
    import capstan_ocp.units

    def no_work(*a, **k):
        raise AssertionError(why)

    for mod, name in ((capstan_ocp.solver, "solve"), (capstan_ocp.units, "solve"), (capstan_ocp.sweeps, "sweep"),
                      (capstan_ocp.fit, "fit_friction"), (capstan_ocp.route_solver, "solve_route")):
        monkeypatch.setattr(mod, name, no_work)


@pytest.mark.parametrize("argv", [
    ["solve", "0.02", "5", "0.35", "--plot", "a.xyz"],
    ["sweep", "5", "0.35", "--n", "3", "--plot", "a.xyz"],
    ["sweep", "5", "0.35", "--n", "3", "--plot", "noextension"],
    ["fit", "{tmp}/d.csv", "--d", "5", "--plot", "a.xyz"],
    ["route", "{tmp}/r.toml", "0.02", "--plot", "a.xyz"],
])
def test_the_plot_format_is_checked_before_any_solve(argv, tmp_path, capsys, monkeypatch):
    _no_work(monkeypatch, "solved before the plot format was checked")
    (tmp_path / "d.csv").write_text(DATA)
    (tmp_path / "r.toml").write_text(ROUTE_ONE)
    assert main([a.format(tmp=tmp_path) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--plot" in err and ".png" in err


@pytest.mark.parametrize("argv,option", [
    (["sweep", "5", "0.35", "--range", "0.1", "0.6"], "--range"),
    (["sweep", "5", "0.35", "--load", "0.02"], "--load"),
    (["sweep", "5", "-", "--vary", "mu", "--range", "0.1", "0.6", "--load", "0.02", "--f0", "1e-3", "1e-2"], "--f0"),
    (["sweep", "5", "0.35", "--vary", "xi", "--xi", "0.5", "--range", "0.05", "0.1", "--load", "0.02"], "--xi"),
    (["sweep", "5", "0.35", "--vary", "ell", "--ell", "60", "--range", "30", "50", "--load", "0.02"], "--ell"),
    (["sweep", "5", "0.35", "--vary", "phi", "--phi", "90deg", "--range", "1", "2", "--load", "0.02"], "--phi"),
    (["fit", "{tmp}/d.csv", "--belt", "steel", "--xi", "0.1"], "--xi"),
    (["fit", "{tmp}/d.csv", "--belt", "steel", "--ell", "50"], "--ell"),
    (["fit", "{tmp}/d.csv", "--d", "5", "--D", "0.05"], "--D"),
    (["belt", "polyurethane", "--W", "0.01"], "--W"),
    (["belt", "--E", "1e9", "--H", "1e-3", "--L", "0.6", "--section", "circle", "--W", "0.01", "--mu", "0.2"], "--W"),
])
def test_an_option_the_command_would_ignore_is_an_error(argv, option, tmp_path, capsys, monkeypatch):
    _no_work(monkeypatch, "solved with an ignored option")
    (tmp_path / "d.csv").write_text(DATA)
    assert main([a.format(tmp=tmp_path) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{option} would be ignored" in err, err


def test_the_same_options_at_their_defaults_are_not_an_error(capsys):
    """Only options written on the command line count: the defaults of --f0 and --xi are no error."""
    assert main(["sweep", "5", "-", "--vary", "mu", "--range", "0.3", "0.35", "--load", "0.02", "--n", "2"]) == 0
    assert "2/2 values of mu solved" in capsys.readouterr().err


def test_a_sweep_along_d_prints_where_the_contact_changes(tmp_path, capsys):
    """The summary line of a sweep along another parameter names each crossing (SweepResult.crossings):
    the value at which the contact changes, which is the transition force's d at that load."""
    assert main(["sweep", "-", "0.35", "--vary", "d", "--range", "1", "3", "--load", "0.02", "--n", "5",
                 "--out", str(tmp_path / "d.csv")]) == 0
    line = capsys.readouterr().out
    m = re.search(r"d\* = ([0-9.]+) \(point to arc\)", line)
    assert m, line
    assert co.transition_force(float(m.group(1)), 0.35) == pytest.approx(0.02, rel=1e-8)


def test_a_range_given_downward_is_swept_downward(tmp_path):
    """--f0 FROM TO and --range FROM TO run from the first value to the second, in either order, as
    co.sweep takes its values in the order given."""
    for argv, column in ((["sweep", "5", "0.35", "--f0", "0.02", "0.005", "--n", "3"], "f0"),
                         (["sweep", "5", "-", "--vary", "mu", "--range", "0.4", "0.3", "--load", "0.02", "--n", "3"],
                          "mu")):
        out = tmp_path / f"{column}.csv"
        assert main(argv + ["--out", str(out)]) == 0
        values = co.SweepResult.from_csv(out).column(column)
        assert values[0] > values[-1] and np.all(np.diff(values) < 0), values


def _strict(text: str):
    def refuse(constant):
        raise ValueError(f"not strict JSON: {constant}")

    return json.loads(text, parse_constant=refuse)


def test_json_output_is_strict(tmp_path, capsys):
    """The route of one arc has s_a = NaN: JSON gets null, which strict parsers accept."""
    (tmp_path / "r.toml").write_text(ROUTE_ONE)
    assert main(["route", str(tmp_path / "r.toml"), "0.02", "--json"]) == 0
    d = _strict(capsys.readouterr().out)
    assert d["contacts"][0]["kind"] == "arc" and d["contacts"][0]["s_a"] is None
    for argv in (["solve", "0.02", "5", "0.35", "--json"], ["belt", "steel", "--json"]):
        assert main(argv) == 0
        _strict(capsys.readouterr().out)
    (tmp_path / "d.csv").write_text(DATA)
    assert main(["fit", str(tmp_path / "d.csv"), "--d", "5", "--json"]) == 0
    _strict(capsys.readouterr().out)


def test_a_csv_with_only_its_header_says_so(tmp_path):
    (tmp_path / "data.csv").write_text("f0,fl\n")
    proc = _cli("fit", str(tmp_path / "data.csv"), "--d", "5")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "data.csv has no rows" in proc.stderr and "must have columns" not in proc.stderr


def test_no_command_shows_the_usage_and_the_commands():
    proc = _cli()
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("usage: capstan-ocp")
    for cmd in ("solve", "transition", "sweep", "belt", "fit", "route", "figures"):
        assert f"\n    {cmd} " in proc.stderr or f"\n    {cmd}\n" in proc.stderr, cmd


def test_every_option_has_help_and_the_help_shows_the_defaults(capsys):
    from capstan_ocp.cli_parser import build_parser

    commands = build_parser()._subparsers._group_actions[0].choices
    for name, q in commands.items():
        for action in q._actions:
            assert action.help and action.help.strip(), f"{name} {action.option_strings or action.dest}: no help"
    shown = {}
    for name in commands:
        assert main([name, "--help"]) == 0
        shown[name] = " ".join(capsys.readouterr().out.split())  # the lines as one
    assert "(default: 0.0833333)" in shown["solve"] and "(default: 40)" in shown["solve"]
    assert "(default: 180deg)" in shown["solve"]
    assert "(default: 100)" in shown["sweep"] and "(default: 0.0001 0.1)" in shown["sweep"]
    assert "(default: 9.81 N)" in shown["belt"]
    assert "(default: figures)" in shown["figures"]


def test_a_sweep_with_failed_loads_says_why_and_exits_1(tmp_path, capsys):
    """f0 = 1e-5 is below the pole on this cylinder: the sweep reports it with the single solve's
    words, and exits 1 unless --allow-failures."""
    import capstan_ocp as co

    with pytest.raises(co.CapstanError) as single:
        co.solve(1e-5, 5, 0.35)
    argv = ["sweep", "5", "0.35", "--f0", "1e-5", "1e-3", "--n", "2", "--out", str(tmp_path / "s.csv")]
    assert main(argv + ["--allow-failures"]) == 0
    captured = capsys.readouterr()
    assert "1/2 loads solved" in captured.out
    lines = captured.err.splitlines()
    assert lines[0] == "capstan-ocp: 1 of 2 loads failed:"
    assert lines[1] == f"  f0 = 1e-05: {single.value}"
    assert len(lines) == 2
    assert co.SweepResult.from_csv(tmp_path / "s.csv").ok.tolist() == [False, True]
    assert main(argv) == 1
    assert "1 of 2 loads failed" in capsys.readouterr().err


def test_verbose_shows_the_detail_of_a_refusal(capsys, monkeypatch):
    import capstan_ocp.solver
    from capstan_ocp.errors import NoEquilibriumError

    def refuse(*a, **k):
        exc = NoEquilibriumError("no admissible equilibrium: the load is below the pole")
        exc.detail = "point: violates length_arm1\narc: IPOPT returned Maximum_Iterations_Exceeded"
        raise exc

    monkeypatch.setattr(capstan_ocp.solver, "solve", refuse)
    assert main(["solve", "1e-5", "5", "0.35"]) == 1
    assert capsys.readouterr().err == "capstan-ocp: no admissible equilibrium: the load is below the pole\n"
    assert main(["solve", "1e-5", "5", "0.35", "--verbose"]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err == ["capstan-ocp: no admissible equilibrium: the load is below the pole",
                   "  point: violates length_arm1", "  arc: IPOPT returned Maximum_Iterations_Exceeded"]


def test_a_belt_refusal_speaks_newtons():
    """belt steel at 1 micronewton: f0 = 3.2e-12 EA; the message quotes the load in N, not EA."""
    proc = _cli("belt", "steel", "--F0", "1e-6")
    assert proc.returncode == 1 and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("capstan-ocp: no admissible equilibrium at F0 = 1e-06 N (D = 50 mm")
    assert "EA" not in proc.stderr
    # the edge it names is a force too: in N, as the steel belt's EA times f0_e (capstan_ocp.edges)
    import re

    import capstan_ocp as co
    from capstan_ocp.edges import small_load_edge
    from capstan_ocp.units import BELTS

    belt = BELTS["steel"]
    edge = float(re.search(r"the load is below (\S+) N, ", proc.stderr).group(1))
    scene = co.Scene(1e-6 / belt.EA, 50e-3 / belt.H, 0.15, belt.xi, belt.L / belt.H)
    assert edge == pytest.approx(small_load_edge(scene) * belt.EA, rel=1e-3)
    verbose = _cli("belt", "steel", "--F0", "1e-6", "--verbose")
    assert verbose.returncode == 1 and "in units of H and EA" in verbose.stderr


def test_sweep_failures_are_grouped_by_reason():
    """Three loads refused for the same reason (each message naming its own load) make one line;
    another reason its own line; --verbose adds each point's detail. (The sweep words each failed
    point as a single solve does, sweeps.sweep's explain; the CLI groups what it says.)"""
    from capstan_ocp import cli_sweeps
    from capstan_ocp.scene import Scene
    from capstan_ocp.sweeps import SweepResult

    f0s = [1e-5, 2e-5, 4.5e-5, 0.01, 0.5]
    reasons = [f"no admissible equilibrium at f0={f:.6g}: " + ("below the pole" if f < 1e-3 else
                                                               "the lift-off force is negative") for f in f0s]
    reasons[3] = ""
    details = [f"the solver's detail at {f:g}" if r else "" for f, r in zip(f0s, reasons)]
    scenes = [Scene(f0=f, d=5.0, mu=0.35) for f in f0s]
    res = SweepResult("f0", np.array(f0s), scenes, [None, None, None, object(), None], reasons,
                      np.full(5, np.nan), details=details)
    lines = cli_sweeps.failures(res, verbose=False)
    assert lines == ["capstan-ocp: 4 of 5 loads failed, for 2 reasons:",
                     "  f0 = 1e-05, 2e-05, 4.5e-05: no admissible equilibrium at f0=<f0>: below the pole",
                     "  f0 = 0.5: no admissible equilibrium at f0=0.5: the lift-off force is negative"]
    verbose = cli_sweeps.failures(res, verbose=True)
    assert "    at f0 = 2e-05: the solver's detail at 2e-05" in verbose
    assert verbose[-1] == "    the solver's detail at 0.5"


def test_route_sweep_writes_the_sweeps_files(tmp_path, capsys):
    """route-sweep: the route sweep's table (the file's ell = 40, not solve_route's 400), as CSV and
    npz, the picture, and each pulley's transition load on the summary line (the cylinder's f0*)."""
    import capstan_ocp as co

    (tmp_path / "r.toml").write_text(ROUTE_ONE)
    csv, npz, png = tmp_path / "s.csv", tmp_path / "s.npz", tmp_path / "s.png"
    assert main(["route-sweep", str(tmp_path / "r.toml"), "--f0", "1e-3", "2e-2", "--n", "4", "--out", str(csv),
                 "--npz", str(npz), "--plot", str(png)]) == 0
    captured = capsys.readouterr()
    star = co.transition_force(5.0, 0.35, ell=40.0)
    assert captured.out.startswith(f"4/4 loads solved; f0* of pulley 0 = {star:.6g}; wrote ")
    assert captured.err == ""  # (no warning from the picture's layout either)
    back = co.SweepResult.from_csv(csv)
    want = co.sweep_route(np.geomspace(1e-3, 2e-2, 4), co.Route.single(5.0, 0.35), ell=40.0)
    assert back.pulleys == 1 and back.scene.ell == 40.0 and back.ok.all()
    np.testing.assert_array_equal(back.ratio, want.ratio)
    np.testing.assert_array_equal(co.SweepResult.from_npz(npz).column("s_b0"), want.column("s_b0"))
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_route_sweep_along_a_pulley_field_prints_strict_json(tmp_path, capsys):
    (tmp_path / "r.toml").write_text(ROUTE_ONE)
    assert main(["route-sweep", str(tmp_path / "r.toml"), "--vary", "mu0", "--range", "0.2", "0.4", "--load", "0.02",
                 "--n", "3", "--json"]) == 0
    captured = capsys.readouterr()
    rows = _strict(captured.out)
    assert [r["mu0"] for r in rows] == [0.2, 0.30000000000000004, 0.4] and [r["f0"] for r in rows] == [0.02] * 3
    assert all(r["kind0"] == "arc" and r["s_a0"] is None and r["status"] == "ok" for r in rows)
    assert rows[0]["ratio"] < rows[1]["ratio"] < rows[2]["ratio"]
    assert captured.err.startswith("3/3 values of mu0 solved")  # the table is on stdout: the summary on stderr


def test_route_sweep_failures_are_counted_as_the_sweeps(tmp_path, capsys):
    """f0 = 1e-5 is below this pulley's small-load edge: reported in the single solve's words, exit 1
    unless --allow-failures; the table keeps the failed row."""
    import capstan_ocp as co

    (tmp_path / "r.toml").write_text(ROUTE_ONE)
    with pytest.raises(co.CapstanError) as single:
        co.solve_route(1e-5, co.Route.single(5.0, 0.35), ell=40.0)
    argv = ["route-sweep", str(tmp_path / "r.toml"), "--f0", "1e-5", "1e-3", "--n", "2", "--out", str(tmp_path / "s.csv")]
    assert main(argv) == 1
    lines = capsys.readouterr().err.splitlines()
    assert lines == ["capstan-ocp: 1 of 2 loads failed:", f"  f0 = 1e-05: {single.value}"]
    assert main(argv + ["--allow-failures"]) == 0
    assert "1/2 loads solved" in capsys.readouterr().out
    assert co.SweepResult.from_csv(tmp_path / "s.csv").ok.tolist() == [False, True]


@pytest.mark.parametrize("args, words", [
    (["--vary", "mu3", "--range", "0.1", "0.2", "--load", "0.02"], "vary must be one of f0, xi, ell or a pulley's"),
    (["--load", "0.02"], "--load would be ignored"),
    (["--vary", "mu0", "--range", "0.1", "0.2", "--load", "0.02", "--f0", "1e-3", "1e-2"], "--f0 would be ignored"),
    (["--vary", "xi", "--xi", "0.5", "--range", "0.05", "0.1", "--load", "0.02"], "--xi would be ignored"),
    (["--vary", "mu0", "--range", "0.1", "0.2"], "--load F0 is needed to sweep mu0"),
    (["--vary", "mu0"], "--range FROM TO and --load F0 are needed to sweep mu0"),
    (["--n", "0"], "--n must be >= 1"),
    (["--f0", "1e-2", "0"], "--f0 FROM TO must both be > 0"),
    (["--plot", "a.xyz"], "no picture format .xyz"),
])
def test_route_sweep_refuses_bad_arguments_before_any_solve(args, words, tmp_path, capsys, monkeypatch):
    import capstan_ocp.route_sweeps

    def no_work(*a, **k):
        raise AssertionError("a solve ran")

    for name in ("solve_route", "continuation_step"):
        monkeypatch.setattr(capstan_ocp.route_sweeps, name, no_work)
    (tmp_path / "r.toml").write_text(ROUTE_ONE)
    assert main(["route-sweep", str(tmp_path / "r.toml"), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("capstan-ocp: error: ") and words in err, err


def test_solve_takes_tol_as_solve_does(capsys):
    """capstan-ocp solve --tol: the mesh refined until two meshes agree to tol, as co.solve(..., tol=)
    (the new-user trial found it on route only): the JSON's error below tol and its answer
    co.solve's; a tol out of (0, 1) refused naming it, before any solve."""
    import capstan_ocp as co

    assert main(["solve", "0.02", "5", "0.35", "--tol", "1e-9", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    sol = co.solve(0.02, 5.0, 0.35, tol=1e-9)
    assert max(out["error"].values()) < 1e-9 and out["ratio"] == pytest.approx(sol.ratio, rel=1e-14)
    assert main(["solve", "0.02", "5", "0.35", "--tol", "2"]) == 2
    assert "tol must be in (0, 1)" in capsys.readouterr().err


def test_the_console_entry_ends_with_everything_said_and_written(tmp_path):
    """``python -m capstan_ocp`` (cli.run, the console script's entry) ends by os._exit, without the
    interpreter's teardown: its statuses are main's (0 an answer, 1 a refusal, 2 a bad argument),
    its output reaches the reader whole, to the last line, through a pipe (block-buffered), and the
    files it writes are whole: the profile's CSV reads back with every row, the figure is a PNG."""
    plot, profile = tmp_path / "rod.png", tmp_path / "p.csv"
    argv = ["solve", "0.02", "5", "0.35", "--plot", str(plot), "--profile", str(profile)]
    buffered = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # (as a user's shell has it)
    proc = _cli(*argv, env=buffered)
    rows = profile.read_text().splitlines()
    assert rows[0].startswith("s,") and len(rows) > 100 and rows[-1].count(",") == rows[0].count(",")
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    inproc = io.StringIO()
    with contextlib.redirect_stdout(inproc):
        assert main(argv) == 0
    assert proc.returncode == 0 and proc.stdout == inproc.getvalue() and proc.stdout.endswith(f"wrote {profile}\n")
    assert profile.read_text().splitlines() == rows  # (the same rows, written whole either way)
    refused = _cli("solve", "1e-9", "5", "0.35", env=buffered)
    assert refused.returncode == 1 and refused.stderr.startswith("capstan-ocp: no admissible equilibrium")
    assert _cli("solve", "x", "5", "0.35").returncode == 2


def test_a_parser_built_for_one_command_is_the_whole_parser_for_it():
    """main builds only the arguments of the command it runs (cli_parser.build_parser(command), the
    command found by command_of): that command's help, and the top level's list of commands, are the
    whole parser's, word for word, for every command; the others are listed but left empty."""
    from capstan_ocp.cli_parser import build_parser, command_of
    whole = build_parser()
    commands = whole._subparsers._group_actions[0].choices
    assert len(commands) == 10
    for name, q in commands.items():
        one = build_parser(command_of(["--verbose", name, "x"]))
        assert one.format_help() == whole.format_help()
        built = one._subparsers._group_actions[0].choices
        assert built[name].format_help() == q.format_help()
        assert all(len(p._actions) == 1 for other, p in built.items() if other != name)  # (-h alone)
    assert command_of(["--version"]) is None and command_of([]) is None
