"""Load lines at any angle phi (docs/model.md, "Geometry"): facts, reference, crossing."""
import json
import math
import warnings

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.assembler import problem
from capstan_ocp.cli import main
from capstan_ocp.reference import reference, reference_transition
from capstan_ocp.margins import SELF_CONTACT_CAP
from capstan_ocp.regime_solve import finish_solution, _start
from capstan_ocp.units import BELTS, solve_si

DEG = math.pi / 180


@pytest.mark.parametrize("phi", [0.0, -1.0, 2 * math.pi, 7.0, math.nan, "x"])
def test_phi_outside_its_range_is_a_value_error(phi):
    with pytest.raises(ValueError, match=r"^phi must"):
        co.Scene(2e-2, 5.0, 0.35, phi=phi)
    with pytest.raises(ValueError, match=r"^phi must"):
        co.solve(2e-2, 5.0, 0.35, phi=phi)
    with pytest.raises(ValueError, match=r"^phi must"):
        co.transition_force(5.0, 0.35, phi=phi)
    with pytest.raises(ValueError, match=r"^phi must"):
        co.sweep([1e-3, 2e-3], 5.0, 0.35, phi=phi)
    with pytest.raises(ValueError, match=r"^phi must"):
        solve_si(BELTS["steel"], 9.81, phi=phi)


def test_phi_pi_gives_the_previous_answers():
    """phi = pi is the paper's scene. The values below were printed by capstan_ocp 0.1.0 (commit
    b0f9c6d, before phi existed) on the default mesh; the new assembler must give them to round-off."""
    previous = {
        (2e-3, 0.35): dict(ratio=1.8062470010263911, s_a=21.872939005126952),
        (2e-2, 0.35): dict(ratio=2.1985514432503406, s_b=17.398849477119192, s_c=23.523123845676274,
                           wrap=2.0414247895190276),
        (2e-2, 0.0): dict(ratio=1.0, s_b=17.37043274106074, s_c=22.62956725893926, wrap=1.753044839292842),
    }
    for (f0, mu), vals in previous.items():
        for sol in (co.solve(f0, 5.0, mu, error=False), co.solve(f0, 5.0, mu, phi=math.pi, error=False)):
            for k, v in vals.items():
                assert abs(getattr(sol, k) - v) <= 1e-11 * abs(v), (f0, mu, k)
    assert abs(co.transition_force(5.0, 0.35) / 0.003483569873872409 - 1) < 1e-11
    assert abs(co.transition_force(5.0, 0.0) / 0.004631671255095238 - 1) < 1e-11


def test_anchor_value_of_the_conventions():
    """The formulation's anchor value: d = 5, mu = 0.35, xi = 1/12, ell = 40, phi = pi/2: sliding f0* = 0.0116583."""
    f_star = co.transition_force(5.0, 0.35, phi=math.pi / 2)
    assert round(f_star, 7) == 0.0116583
    assert abs(f_star / reference_transition(5.0, 0.35, phi=math.pi / 2) - 1) < 1e-9


def _full_rod_point(f0, phi):
    """The sliding point regime (a full rod, no symmetry imposed) solved at mu = 0."""
    scene = co.Scene(f0, 5.0, 0.0, phi=phi)
    prob = problem("sliding_point")
    tilts = (scene.tilt, scene.tilt)
    w0, params, sigma, widths = _start(prob, scene, None, tilts)
    w, stats, values = prob.solve(params, w0)
    return finish_solution(prob, scene, w, params, sigma, widths, stats, tilts, values)


@pytest.mark.parametrize("deg", [40, 90, 150, 200])
def test_without_friction_the_driving_force_is_the_load(deg):
    """mu = 0: the contact force is normal and there is no moment jump, so the full rod is the
    mirror image of itself about the bisector of the load lines: fl = f0, the contact at the top,
    s_a = ell/2. Solved on the full rod (the sliding point regime at mu = 0), where nothing imposes
    that symmetry, and compared with the static half rod."""
    f0 = 2e-3
    full = _full_rod_point(f0, deg * DEG)
    assert full.admissible
    assert abs(full.ratio - 1) < 1e-11 and abs(full.s_a - 20.0) < 1e-9
    assert abs(full.alpha["a"] - math.pi / 2) < 1e-10
    half = co.solve(f0, 5.0, 0.0, phi=deg * DEG)
    assert half.regime == "point" and half.fl == half.f0
    assert abs(half.lambdas["a"] / full.lambdas["a"] - 1) < 1e-9  # 2 f0 cos b on the half rod


@pytest.mark.parametrize("deg", [60, 120, 200])
def test_small_friction_tends_to_no_friction_at_any_angle(deg):
    """fl/f0 - 1 is of order mu as mu -> 0, at every wrap angle: (fl/f0 - 1)/mu converges."""
    rates = [(co.solve(2e-2, 5.0, mu, phi=deg * DEG, error=False).ratio - 1) / mu for mu in (1e-2, 1e-3)]
    assert rates[0] > 0 and abs(rates[1] / rates[0] - 1) < 0.1


@pytest.mark.parametrize("b0,bL", [(0.3, -0.1), (-0.2, 0.5), (0.6, 0.1), (-0.3, -0.1)])
@pytest.mark.parametrize("f0,contact", [(2e-3, "point"), (2e-2, "arc")])
def test_turning_the_loading_as_a_whole_changes_nothing(b0, bL, f0, contact):
    """The cylinder, the friction law and the closure r(0).e0 = r(ell).eL are invariant under a
    rotation of the whole loading. Tilting the two load lines by b0 and bL is the symmetric
    loading with b = (b0 + bL)/2 turned by g = (bL - b0)/2: the same problem as phi = pi - b0 - bL,
    with every contact angle shifted by g and every scalar unchanged."""
    scene = co.Scene(f0, 5.0, 0.35, phi=math.pi - b0 - bL)
    sym = co.solve_regime(scene, contact)
    tilted = co.solve_regime(scene, contact, tilts=(b0, bL))
    g = 0.5 * (bL - b0)
    assert abs(tilted.ratio / sym.ratio - 1) < 1e-12
    for k in ("s_a", "s_b", "s_c"):
        if getattr(sym, k) is not None:
            assert abs(getattr(tilted, k) - getattr(sym, k)) < 1e-11 * scene.ell
    assert abs(tilted.wrap - sym.wrap) < 1e-11
    for k in sym.alpha:
        assert abs(tilted.alpha[k] - sym.alpha[k] - g) < 1e-11
    # The reference, told the same tilts, agrees as well.
    ref = reference(f0, 5.0, 0.35, contact, tilts=(b0, bL))
    assert abs(ref.ratio / tilted.ratio - 1) < 1e-9


def test_tilts_need_a_full_rod():
    with pytest.raises(ValueError, match="^tilts must be symmetric"):
        co.solve_regime(co.Scene(2e-3, 5.0, 0.0), "point", tilts=(0.1, 0.2))


@pytest.mark.parametrize("deg", [30, 90, 150, 180])
def test_long_arm_static_transition_force(deg):
    """Static, long arms: in the frame of the loaded arm's force the first integral reads
    xi kappa^2/2 = f0 (sin th_e' - sin th'), with th_e' -> pi/2 at the far end. At the top of the
    cylinder th = 0, i.e. th' = b = (pi - phi)/2, so xi kappa_a^2/2 = f0 (1 - sin b) =
    2 f0 sin^2(phi/4), and the transition kappa_a = -1/R gives f0* = xi / (4 R^2 sin^2(phi/4))
    (xi / (2 R^2) at phi = pi). (Beyond pi the long arms would cross: no equilibrium.)"""
    d, xi, phi = 5.0, 1 / 12, deg * DEG
    R = (1 + d) / 2
    assert np.isclose(co.transition_force(d, 0.0, ell=2000.0, phi=phi), xi / (4 * R * R * math.sin(phi / 4) ** 2),
                      rtol=1e-6)


GRID = [(deg, mu) for deg in (20, 60, 120, 180, 200) for mu in (0.0, 0.35, 1.0)]


@pytest.mark.parametrize("deg,mu", GRID)
def test_collocation_agrees_with_the_reference_on_a_grid_of_phi(deg, mu):
    """Two methods, both regimes, static and sliding: f0*, and below and above it fl/f0, s_a or
    s_b and s_c, and the wrap, to 1e-9."""
    phi = deg * DEG
    f_star = co.transition_force(5.0, mu, phi=phi)
    assert abs(f_star / reference_transition(5.0, mu, phi=phi) - 1) < 1e-9
    for f0 in (0.5 * f_star, 1.5 * f_star):  # (3 f0* is past the large-load edge at 20 deg, mu = 1)
        sol = co.solve(f0, 5.0, mu, phi=phi, error=False)
        assert sol.regime == ("point" if f0 < f_star else "arc")
        ref = reference(f0, 5.0, mu, sol.regime, phi=phi)
        assert abs(sol.ratio / ref.ratio - 1) < 1e-9
        for k in ("s_a", "s_b", "s_c"):
            if getattr(ref, k) is not None:
                assert abs(getattr(sol, k) / getattr(ref, k) - 1) < 1e-9
        assert abs(sol.wrap - ref.wrap) < 1e-9


def _segments_cross(P, Q) -> bool:
    """Do the polylines P and Q (arrays of points) properly intersect? (Plain orientation tests.)"""
    a, b = P[:-1, None, :], P[1:, None, :]
    c, d = Q[None, :-1, :], Q[None, 1:, :]

    def orient(p, q, r):
        return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])

    return bool(np.any((orient(a, b, c) * orient(a, b, d) < 0) & (orient(c, d, a) * orient(c, d, b) < 0)))


def _arms(sol):
    p = sol.profile
    first, last = p.phase == p.phase.min(), p.phase == p.phase.max()
    return np.column_stack([p.x[first], p.y[first]]), np.column_stack([p.x[last], p.y[last]])


def _face_gap(sol):
    """Smallest distance between the two arms' centre lines, minus the thickness (faces 1/2 off)."""
    P, Q = _arms(sol)  # a static half rod's profile is mirrored: both arms are there
    far = (np.hypot(*P.T) > 1.5 * sol.scene.R)[:, None] & (np.hypot(*Q.T) > 1.5 * sol.scene.R)[None, :]
    dist = np.hypot(P[:, None, 0] - Q[None, :, 0], P[:, None, 1] - Q[None, :, 1])
    return np.min(dist[far]) - 1.0


@pytest.mark.parametrize("mu", [0.0, 0.35])
def test_arms_that_would_cross_have_no_equilibrium(mu):
    """For phi > pi the load lines meet below the cylinder. At 240 degrees the arms of a 40-long rod
    reach past that point: the solution of the equations has crossing arms (checked here by plain
    segment intersection), and solve refuses it with NoEquilibriumError naming the crossing. At 200
    degrees they stop short of it, the margin is positive, the arms do not intersect and their faces
    (half a thickness off the centre lines) keep apart."""
    crossed = co.solve_regime(co.Scene(2e-2, 5.0, mu, phi=240 * DEG), "arc")
    assert crossed.margins["self_contact"] < 0
    assert _segments_cross(*_arms(crossed))
    if mu == 0:
        with pytest.raises(co.NoEquilibriumError, match="the rod would touch itself") as exc:
            co.solve(2e-2, 5.0, mu, phi=240 * DEG)
        assert "self_contact" in exc.value.detail
    else:
        # Sliding, the selection finds another equilibrium: the
        # contact point has slid to the loaded end (docs/limits.md, "Two equilibria at one load"). That
        # lever is unstable (docs/stability.md): solve refuses the load, the lever on the error.
        with pytest.raises(co.UnstableEquilibriumError, match="is unstable") as refused:
            co.solve(2e-2, 5.0, mu, phi=240 * DEG)
        path = refused.value.solution
        assert path.regime == "point" and path.s_a < 1.0 and path.admissible and path.stable is False
        assert not _segments_cross(*_arms(path))
    ok = co.solve(2e-2, 5.0, mu, phi=200 * DEG)
    assert ok.margins["self_contact"] > 0 and not _segments_cross(*_arms(ok)) and _face_gap(ok) > 0
    # Load lines that do not meet below: the distant parts stay more than 1.5 thicknesses apart.
    assert co.solve(2e-2, 5.0, mu).margins["self_contact"] == SELF_CONTACT_CAP


def test_arms_whose_faces_touch_are_refused():
    """The margin counts the thickness: between the angle where the faces of the two arms touch
    and the one where the centre lines cross, the centre lines are apart but the faces overlap.
    Along phi the self-contact margin and the faces' gap change sign together."""
    degrees = np.arange(200.0, 232.0, 3.0)
    sols = [co.solve_regime(co.Scene(2e-2, 5.0, 0.35, phi=a * DEG), "arc") for a in degrees]
    margin = np.array([s.margins["self_contact"] for s in sols])
    gap = np.array([_face_gap(s) for s in sols])
    assert margin[0] > 0 and margin[-1] < 0 and np.all(margin[gap < 0] < 0)
    apart = (gap < 0.5) & ~np.array([_segments_cross(*_arms(s)) for s in sols])
    assert apart.any() and np.allclose(margin[apart], gap[apart], atol=0.02)  # the same distance, sampled
    k = np.argmax(margin < 0)  # first refused angle
    assert gap[k - 1] > -0.05 and gap[k] < 0.05  # the faces touch between the same two angles
    assert not _segments_cross(*_arms(sols[k]))  # though the centre lines do not cross yet


def test_sweep_along_phi_matches_single_solves():
    phis = np.radians([40, 90, 150, 180])
    res = co.sweep(phis, 5.0, 0.35, vary="phi", f0=2e-2, error=False)
    assert res.ok.all() and res.vary == "phi"
    for phi, sol in zip(phis, res):
        assert np.isclose(sol.ratio, co.solve(2e-2, 5.0, 0.35, phi=phi).ratio, rtol=1e-10)
        assert sol.scene.phi == phi
    stars = res.f0_star
    assert np.allclose(stars, [co.transition_force(5.0, 0.35, phi=p) for p in phis], rtol=1e-10)
    assert list(res.column("phi")) == list(phis)


def test_cli_phi_in_degrees_or_radians(capsys):
    assert main(["solve", "0.02", "5", "0.35", "--phi", "90deg", "--json"]) == 0
    deg = json.loads(capsys.readouterr().out)
    assert main(["solve", "0.02", "5", "0.35", "--phi", str(math.pi / 2), "--json"]) == 0
    rad = json.loads(capsys.readouterr().out)
    assert deg["phi"] == pytest.approx(math.pi / 2, rel=1e-15) and deg["ratio"] == pytest.approx(rad["ratio"], rel=1e-12)
    assert deg["classic"] == pytest.approx(math.exp(0.35 * math.pi / 2))
    assert main(["transition", "5", "0.35", "--phi", "90deg"]) == 0
    assert round(float(capsys.readouterr().out), 7) == 0.0116583
    assert main(["solve", "0.02", "5", "0.35", "--phi", "400deg"]) == 2


def test_si_wrap_angle():
    """A belt on a pulley: phi goes straight into the dimensionless scene; the classic law is exp(mu phi)."""
    belt = BELTS["steel"]
    out = solve_si(belt, 9.81, phi=120 * DEG)
    sol = co.solve(9.81 / belt.EA, 0.050 / belt.H, 0.15, belt.xi, belt.L / belt.H, phi=120 * DEG)
    assert math.isclose(out.FL, sol.fl * belt.EA, rel_tol=1e-12) and out.phi == 120 * DEG
    assert math.isclose(out.classic, math.exp(0.15 * 120 * DEG)) and 1 < out.ratio < out.classic
    assert out.as_dict()["phi_deg"] == pytest.approx(120)


@pytest.mark.parametrize("degrees", [180, 200, 250, 300])
def test_solve_finds_the_sweeps_equilibrium(degrees):
    """Past 200 degrees a load can have two admissible equilibria. A sweep follows its loading
    path from small loads; solve, which applies the route's rule (docs/limits.md), returns the
    sweep's equilibrium or reports it in sol.alternatives."""
    import warnings

    phi = degrees * DEG
    f0s = np.geomspace(1e-4, 1e-1, 5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", (co.StrainWarning, co.MultipleEquilibriaWarning))
        res = co.sweep(f0s, 5.0, 0.35, phi=phi, error=False)
        for f0, swept in zip(f0s, res):
            if swept is None:
                continue  # the sweep's path ended before this load (solve may still reach another branch)
            try:
                sol = co.solve(f0, 5.0, 0.35, phi=phi)
            except co.UnstableEquilibriumError as exc:  # the path's equilibria unstable: refused
                sol = exc.solution
                assert sol.stable is False and all(a.stable is False for a in sol.alternatives)
            same = sol.regime == swept.regime and np.isclose(sol.ratio, swept.ratio, rtol=1e-8)
            assert same or any(np.isclose(a.ratio, swept.ratio, rtol=1e-8) for a in sol.alternatives)


def test_a_second_equilibrium_is_reported():
    """phi = 300 degrees, f0 = 5.62e-4: the branch through f0* (s_a = 32.8, fl/f0 = 3.166) and the
    string route's all-point start's (s_a = 15.5, fl/f0 = 0.605, which small loads reach) are both
    admissible. The selection finds the latter, which is unstable; the former is undecided by the
    dead-friction test (docs/stability.md): solve returns the former, the latter its alternative,
    with a StabilityWarning."""
    with pytest.warns(co.StabilityWarning, match="is unstable"):
        sol = co.solve(5.62e-4, 5.0, 0.35, phi=300 * DEG)
    assert sol.stable is None and sol.regime == "point" and sol.admissible
    assert abs(sol.ratio - 3.166) < 1e-2 and sol.s_a > 30
    assert len(sol.alternatives) == 1 and sol.alternatives[0].admissible
    assert sol.alternatives[0].stable is False and abs(sol.alternatives[0].ratio - 0.6047) < 1e-3
    assert "  also     point, fl/f0=0.60" in sol.summary()
    raw = co.solve(5.62e-4, 5.0, 0.35, phi=300 * DEG, stability=False)  # the selection, untested
    assert abs(raw.ratio - 0.6047) < 1e-3 and abs(raw.alternatives[0].ratio - 3.166) < 1e-2
    assert co.solve(2e-2, 5.0, 0.35).alternatives == ()  # phi = pi: one equilibrium


def test_the_search_keeps_its_load_free_starts_and_answers_alike():
    """Past half a turn the search's starts (loading's first start, the transition solution) do not
    depend on the load: they are solved once per scene and kept. A load solved after another at the
    same scene has the same answer and alternatives as solved first, to the last digit."""
    from capstan_ocp import route_starts

    phi = np.radians(250)
    route_starts._loading_start.cache_clear()
    route_starts._transition_start.cache_clear()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        first = co.solve(1e-3, 5.0, 0.35, phi=phi, stability=False)
        co.solve(4.7e-4, 5.0, 0.35, phi=phi, stability=False)
        assert route_starts._loading_start.cache_info().hits >= 1
        assert route_starts._transition_start.cache_info().hits >= 1
        route_starts._loading_start.cache_clear()
        route_starts._transition_start.cache_clear()
        again = co.solve(1e-3, 5.0, 0.35, phi=phi, stability=False)
    assert again.ratio == first.ratio and again.stats["start"] == first.stats["start"]
    assert [a.ratio for a in again.alternatives] == [a.ratio for a in first.alternatives]
