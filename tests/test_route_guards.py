"""Guards on routes (issue 25, item 2): the classic law of the contacts a solution has, a warning
for a pulley the rod misses, the StrainWarning, typed route and belt files, and routes whose
string route passes through a pulley refused before any solve."""
import itertools
import math
import sys
import warnings
from pathlib import Path

import pytest

import capstan_ocp as co
from capstan_ocp import route_clearance, route_solver
from capstan_ocp.cli import main
from capstan_ocp.route_solver import check_route
from capstan_ocp.routes import Pulley, Route, obstruction, string_route, string_wraps

#: The issue's route: the belt of docs/routes.md with both ends pulled straight down. The idler
#: (pulley 1, on the rod's left) is wrapped by 270 degrees in the string route, and the answer
#: misses it: the drive pulley alone, with load lines half a turn apart.
DOWN = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((150.0, 7.5), 8.0, 0.2, "left")],
             (0.0, -1.0), (0.0, -1.0))

UNTOUCHED_TOML = """
pull0 = [0.0, -1.0]
pullL = [0.0, -1.0]
ell = 420.0

[[pulley]]
center = [0.0, 0.0]
d = 5.0
mu = 0.35
side = "right"

[[pulley]]
center = [150.0, 7.5]
d = 8.0
mu = 0.2
side = "left"
"""


@pytest.fixture(scope="module")
def down():
    """The issue's route solved at f0 = 0.02 (one solve, about 20 s), with its warnings."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sol = co.solve_route(0.02, DOWN, ell=420.0)
    return sol, [w.message for w in caught]


# --------------------------------------------------------------------------- the classic law

def test_the_string_wraps_of_the_touched_pulleys_alone():
    """Without pulley 1 the two load lines, both straight down, are half a turn apart on pulley 0;
    with it, pulley 0 is wrapped by a quarter turn (to the span) and pulley 1 by three quarters."""
    assert string_wraps(DOWN, [0]) == pytest.approx({0: math.pi}, rel=1e-14)
    assert string_wraps(DOWN, [0, 1]) == pytest.approx(dict(enumerate(string_route(DOWN).wraps)), rel=1e-14)
    assert string_wraps(DOWN, []) == {}


def test_a_missed_pulley_leaves_the_classic_law_of_the_contacts_that_exist(down):
    sol, _ = down
    assert sol.kinds == ("arc", "none") and sol.untouched == (1,)
    # The law of the drive pulley alone, half a turn: exp(0.35 pi) = 3.0028, not the string
    # route's exp(0.35 pi/2 + 0.2 3pi/2) = 4.447 over both pulleys.
    assert sol.classic == pytest.approx(math.exp(0.35 * math.pi), rel=1e-12)
    assert sol.string.ratio == pytest.approx(math.exp(0.35 * math.pi / 2 + 0.2 * 3 * math.pi / 2), rel=1e-12)
    assert sol.as_dict()["classic"] == sol.classic and sol.as_dict()["untouched"] == [1]
    head = sol.summary().splitlines()[0]
    assert "classic exp(sum mu phi) = 3.00284 over the contacts on pulley 0; untouched: pulley 1" in head
    assert "4.447" not in head


def test_a_pulley_the_string_route_wraps_and_the_answer_misses_is_warned(down):
    _, caught = down
    missed = [w for w in caught if isinstance(w, co.UntouchedPulleyWarning)]
    assert len(missed) == 1
    text = str(missed[0])
    assert text.startswith("pulley 1 untouched") and "3.00284" in text and "4.44712" in text


def test_the_cli_prints_the_classic_law_of_the_contacts_and_the_untouched_pulleys(down, tmp_path, capsys,
                                                                                    monkeypatch):
    """The CLI's printout of the issue's route (the solve itself replaced by the fixture's
    answer, with the warnings solve_route gives for it: route_solver._warnings)."""
    sol, _ = down

    def solved(f0, scene, *args, **kwargs):
        assert scene == co.RouteScene(DOWN, ell=420.0) and f0 == 0.02 and not args  # the file's route and rod
        route = scene.route
        for w in route_solver._warnings(route, string_route(route), sol):
            warnings.warn(w)
        return sol

    monkeypatch.setattr(route_solver, "solve_route", solved)
    path = tmp_path / "down.toml"
    path.write_text(UNTOUCHED_TOML)
    assert main(["route", str(path), "0.02"]) == 0
    out, err = capsys.readouterr()
    assert "classic exp(sum mu phi) = 3.00284 over the contacts on pulley 0; untouched: pulley 1" in out
    assert "pulley 1: none" in out and "4.447" not in out
    assert "capstan-ocp: warning: pulley 1 untouched" in err


def test_a_string_route_that_crosses_itself_starts_the_rods_that_miss_a_pulley():
    """The issue's string route crosses itself (its driving arm, down the idler's far side, cuts
    the span), as no rod can: the cold starts then include the string routes over each pulley
    alone, which clear every pulley and do not cross themselves. A belt's does not cross itself."""
    string = string_route(DOWN)
    assert route_clearance.crosses_itself(DOWN, string, ("arc", "arc"), 420.0)
    assert route_clearance.fewer_pulleys(DOWN, string, 420.0) == [("arc", "none"), ("none", "arc")]
    belt = Route(DOWN.pulleys, (0.0, -1.0), (1.0, 0.0))
    assert route_clearance.fewer_pulleys(belt, string_route(belt), 420.0) == []


def test_the_mirrored_route_misses_its_idler_with_the_cylinders_answer():
    """The issue's route mirrored in x (sides swapped) solves to the drive pulley alone, from the
    string route over it, with the cylinder's fl/f0 at half a turn. Before the cold starts
    tried the string routes over fewer pulleys, both orientations were refused (the issue's own
    solved only through a 2 pi jump of the string path's angle, which loading from small loads
    followed to a rod that had dropped the idler)."""
    mirrored = Route([Pulley((0.0, 0.0), 5.0, 0.35, "left"), Pulley((-150.0, 7.5), 8.0, 0.2, "right")],
                     (0.0, -1.0), (0.0, -1.0))
    with pytest.warns(co.UntouchedPulleyWarning):
        sol = co.solve_route(0.02, mirrored, ell=420.0)
    assert sol.kinds == ("arc", "none") and sol.stats["start"] == "arc,none" and sol.alternatives == ()
    cylinder = co.solve(0.02, 5.0, 0.35, ell=420.0)
    both = (sol.error["ratio"] + cylinder.error["ratio"]) * cylinder.ratio  # (relative estimates, made absolute)
    assert sol.ratio == pytest.approx(cylinder.ratio, abs=both)


def test_every_pulley_touched_keeps_the_string_law():
    sol = co.solve_route(0.02, co.Route.single(5.0, 0.35, phi=math.pi / 2), ell=40.0)
    assert sol.untouched == () and sol.classic == pytest.approx(sol.string.ratio, rel=1e-14)
    assert sol.classic == pytest.approx(math.exp(0.35 * math.pi / 2), rel=1e-12)


# --------------------------------------------------------------------------- strain

def test_a_route_gives_the_strain_warning_of_solve():
    with pytest.warns(co.StrainWarning) as cyl:
        co.solve(0.3, 5.0, 0.35)
    with pytest.warns(co.StrainWarning) as route:
        co.solve_route(0.3, co.Route.single(5.0, 0.35), ell=40.0)
    strain = [str(w.message) for w in route if isinstance(w.message, co.StrainWarning)]
    assert strain == [str(w.message) for w in cyl if isinstance(w.message, co.StrainWarning)]
    assert strain[0].startswith("the tension reaches 0.733 EA")
    with warnings.catch_warnings():
        warnings.simplefilter("error", co.StrainWarning)
        co.solve_route(0.3, co.Route.single(5.0, 0.35), ell=40.0, extensible=True)
        co.solve_route(0.02, co.Route.single(5.0, 0.35), ell=40.0)  # fl = 0.044 < STRAIN_LIMIT


def test_one_strain_limit_for_both_drivers():
    from capstan_ocp import errors, solver

    assert solver.STRAIN_LIMIT is errors.STRAIN_LIMIT
    assert errors.strain_warning(errors.STRAIN_LIMIT * (1 - 1e-9), False) is None
    assert isinstance(errors.strain_warning(errors.STRAIN_LIMIT * (1 + 1e-9), False), co.StrainWarning)
    assert errors.strain_warning(1.0, True) is None


# --------------------------------------------------------------------------- typed files

ROUTE_TOML = UNTOUCHED_TOML.replace("pullL = [0.0, -1.0]", "pullL = [0.0, 1.0]")


@pytest.mark.parametrize("old, new, says", [
    ("ell = 420.0", 'ell = 420.0\nextensible = "no"', "extensible must be a boolean (true or false), got string 'no'"),
    ("ell = 420.0", "ell = 420.0\nextensible = 0", "extensible must be a boolean (true or false), got integer 0"),
    ("ell = 420.0", 'ell = "420"', "ell must be a number, got string '420'"),
    ("ell = 420.0", "ell = true", "ell must be a number, got boolean True"),
    ("ell = 420.0", "ell = 420.0\nxi = [0.1]", "xi must be a number, got array [0.1]"),
    ("pull0 = [0.0, -1.0]", 'pull0 = [0.0, "down"]', "pull0 must be a pair of numbers"),
    ("pull0 = [0.0, -1.0]", "pull0 = [0.0, -1.0, 0.0]", "pull0 must be a pair of numbers"),
    ("mu = 0.2", "mu = true", "pulley 1: mu must be a number, got boolean True"),
    ("d = 8.0", 'd = "8"', "pulley 1: d must be a number, got string '8'"),
    ('side = "left"', "side = -1", "pulley 1: side must be a string, got integer -1"),
    ("center = [150.0, 7.5]", "center = [150.0, true]", "pulley 1: center must be a pair of numbers"),
    ("mu = 0.2\n", "", "pulley 1 needs center, d, mu, side: mu missing"),
    ('side = "left"\n', "", "pulley 1 needs center, d, mu, side: side missing"),
])
def test_every_key_of_a_route_file_has_its_type(tmp_path, old, new, says):
    path = tmp_path / "route.toml"
    assert ROUTE_TOML.count(old) == 1
    path.write_text(ROUTE_TOML.replace(old, new))  # each pulley-1 key is written once, in pulley 1
    with pytest.raises(ValueError) as err:
        co.RouteScene.from_toml(path)
    assert str(err.value).startswith(f"route file {path}") and says in str(err.value)


def test_typed_route_files_read_as_before(tmp_path):
    path = tmp_path / "route.toml"
    path.write_text(ROUTE_TOML.replace("ell = 420.0", "ell = 420\nextensible = true"))  # an integer is a number
    scene = co.RouteScene.from_toml(path)
    assert (scene.ell, scene.extensible) == (420.0, True) and scene.route.pulleys[1].side == "left"


def test_the_cli_refuses_a_string_for_extensible(tmp_path, capsys):
    path = tmp_path / "route.toml"
    path.write_text(ROUTE_TOML.replace("ell = 420.0", 'ell = 420.0\nextensible = "no"'))
    assert main(["route", str(path), "0.02"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("capstan-ocp: error: route file") and "extensible must be a boolean" in err


@pytest.mark.parametrize("line, says", [
    ('E = "155.8e9"', "E must be a number, got string '155.8e9'"),
    ("mu = true", "mu must be a number, got boolean True"),
    ("section = 1", "section must be a string, got integer 1"),
    ("L = -0.6", "L must be > 0"),
])
def test_every_key_of_a_belt_file_has_its_type(tmp_path, line, says):
    base = {"E": "E = 155.8e9", "H": "H = 0.20e-3", "W": "W = 9.95e-3", "L": "L = 0.696"}
    key = line.split(" ")[0]
    base[key] = line
    path = tmp_path / "belt.toml"
    path.write_text("\n".join(base.values()) + "\n")
    with pytest.raises(ValueError) as err:
        co.BeltScene.from_toml(path)
    assert str(err.value).startswith(f"belt file {path}: ") and says in str(err.value)


# --------------------------------------------------------------------------- geometry that cannot hold

P = Pulley

#: Routes whose string route passes through a pulley: name -> (route, what the reason names).
#: Each of these has a smaller set of pulleys whose string route clears them all, so a rod that
#: misses pulleys may hold: none is refused before solving, and a failed solve says the
#: geometric reason.
THROUGH = {
    # f0 pulls the rod's end down the line x = -3, through the centre of pulley 1.
    "a pull direction into the next pulley": (
        Route([P((0, 0), 5, 0.35, "right"), P((-3, -40), 5, 0.2, "right")], (0, -1), (1, 0)),
        "the loaded arm (along pull0) passes 0 from the centre of pulley 1", "misses pulley 0"),
    # fl pulls back along the span, slightly up: the driving arm runs through pulley 0.
    "a pull direction back through the first pulley": (
        Route([P((0, 0), 5, 0.35, "right"), P((100, 0), 5, 0.2, "right")], (0, -1), (-1, 0.01)),
        "the driving arm (along pullL) passes 2 from the centre of pulley 0", "misses pulley 1"),
    # The span from pulley 0 to pulley 1 runs over the top of both, through pulley 2 between them.
    "a span across a later pulley": (
        Route([P((0, 0), 5, 0.35, "right"), P((100, 0), 5, 0.2, "right"), P((50, 3), 5, 0.2, "right")],
              (0, -1), (0, -1)),
        "the span from pulley 0 to pulley 1 passes 0 from the centre of pulley 2", "misses pulley 1"),
    # Pulleys half a thickness apart: the wrap of 300 degrees on pulley 1 takes the rod through
    # the gap between them.
    "sides that send the rod between two pulleys": (
        Route([P((0, 0), 5, 0.3, "right"), P((5.5, 0), 5, 0.3, "right")], (0, -1), (0.5, 0.866)),
        "the arc on pulley 1 passes 2.5 from the centre of pulley 0", "misses pulley 1"),
}

@pytest.mark.parametrize("name", THROUGH)
def test_the_geometric_reason_of_a_string_route_through_a_pulley(name):
    route, says, misses = THROUGH[name]
    string = check_route(route, 1 / 12, 400.0)
    why = route_clearance.why_blocked(route, string, 400.0)
    assert says in why and f"only a rod that {misses} would clear them all" in why


def test_a_failed_solve_says_the_geometric_reason_first(monkeypatch):
    """The solver's own failure (here made up, the cold solve replaced) keeps its class and its
    attributes; the sentence is the geometric reason, the solver's text joins the detail."""
    route, says, _ = THROUGH["a span across a later pulley"]

    def fails(*args, **kwargs):
        raise co.ConvergenceError("route at f0 = 0.02: no start converged (IPOPT ...)", last=[1.0], residual=2.0)

    monkeypatch.setattr(route_solver, "cold_solve", fails)
    with pytest.raises(co.ConvergenceError) as err:
        co.solve_route(0.02, route, ell=400.0)
    text = str(err.value)
    assert text.startswith("no equilibrium of the route found at f0 = 0.02: the string route over pulleys 0, 1, 2 "
                           "passes through a pulley") and "\n" not in text
    assert says in text and "IPOPT" not in text
    assert err.value.detail.endswith("; route at f0 = 0.02: no start converged (IPOPT ...)")
    assert err.value.last == [1.0] and err.value.residual == 2.0


def test_a_shorter_rod_ends_before_the_pulley_its_arm_would_cross():
    """The loaded arm is only as long as the rod: pulley 1's contact circle starts 37 below."""
    route = THROUGH["a pull direction into the next pulley"][0]
    string = string_route(route)
    inner = float(string.spans.sum() + string.wrapped_length.sum())
    assert route_clearance.why_blocked(route, string, inner + 2 * 30.0) == ""  # arms of 30
    assert "passes" in route_clearance.why_blocked(route, string, inner + 2 * 45.0)


def test_a_grazing_tangent_is_not_an_obstruction():
    """fl pulls straight back along y = -3: the driving arm touches pulley 0's contact circle
    (distance R, to rounding) without entering it."""
    route = Route([P((0, 0), 5, 0.35, "right"), P((60, 0), 5, 0.2, "right")], (0, -1), (-1, 0))
    assert obstruction(string_route(route), 200.0, 200.0) is None


def _scan_routes():
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
    try:
        from scan_routes import ELL, IDLERS, POSITIONS, SIDES, route_of
    finally:
        sys.path.pop(0)
    return [(route_of(p, s, *idler), ELL) for p, s, idler in itertools.product(POSITIONS, SIDES, IDLERS)]


ISSUE_ITEM_0 = [
    (Route([P((0.0, 0.0), 3.826, 0.5996, "right"), P((94.28, 115.2), 3.727, 0.2929, "right")],
           (0.8348, 0.5505), (0.9187, -0.395)), 278.7),
    (Route([P((0.0, 0.0), 6.304, 0.2697, "left"), P((89.65, 75.67), 5.346, 0.1985, "left")],
           (-0.7393, 0.6734), (-0.9951, -0.09837)), 250.6),
    (Route([P((0.0, 0.0), 11.51, 0.6934, "left"), P((94.13, -89.29), 3.895, 0.1287, "right")],
           (0.9968, -0.07979), (0.065, -0.9979)), 267.3),
    (Route([P((0.0, 0.0), 2.549, 0.3203, "right"), P((89.1, 153.0), 2.951, 0.6578, "left")],
           (0.7689, 0.6394), (-0.9709, 0.2396)), 305.7),
]


def test_routes_that_hold_pass_the_checks():
    """The 24 routes of bench/scan_routes.py (every one solved), the issue's four of item 0 (each
    has an equilibrium), the issue's route whose answer misses pulley 1, and the same belt with
    the drive pulley on the wrong side (the answer misses pulley 0): the string route of none
    passes through a pulley."""
    wrong_first = Route([P((0, 0), 5, 0.35, "left"), P((100, 0), 5, 0.2, "right")], (0, -1), (0, -1))
    for route, ell in _scan_routes() + ISSUE_ITEM_0 + [(DOWN, 420.0), (wrong_first, 400.0)]:
        string = check_route(route, 1 / 12, ell)
        assert route_clearance.why_blocked(route, string, ell) == ""


def test_an_idler_passed_far_from_adds_nothing_to_the_classic_law():
    """The idler 33 thicknesses beside the belt's span (tests/test_route_solve.py): the string
    route clears it, so no warning, and the classic law is the belt's. Release 0.6 gave the
    string route over all three pulleys, 11.4, wrapping an idler the rod passes far from."""
    belt = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((150.0, 7.5), 8.0, 0.2, "left")],
                 (0.0, -1.0), (0.0, 1.0))
    three = Route((belt.pulleys[0], Pulley((75.0, 40.0), 5.0, 0.3, "left"), belt.pulleys[1]), belt.pull0, belt.pullL)
    with warnings.catch_warnings():
        warnings.simplefilter("error", co.UntouchedPulleyWarning)
        sol = co.solve_route(0.02, three, ell=420.0)
    assert sol.kinds == ("arc", "none", "arc") and sol.untouched == (1,)
    assert sol.classic == pytest.approx(string_route(belt).ratio, rel=1e-14)
    assert sol.string.ratio > 4 * sol.classic  # the law over all three pulleys: another geometry
