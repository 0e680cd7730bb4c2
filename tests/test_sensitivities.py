"""Design sensitivities by the implicit function theorem, against central finite differences."""
import math

import numpy as np
import pytest

import capstan_ocp as co

BASE = dict(d=5.0, xi=1 / 12, ell=40.0)

#: Round-off of one solve, relative (tests/test_stiff_scenes.py). A central difference with steps of
#: h = 1e-4 x cannot resolve a derivative below about ROUNDOFF |q| / h: its noise floor.
ROUNDOFF = 1e-12


def _agree(ift, fd, q, x):
    """Relative agreement to 1e-6, above the central difference's own noise floor."""
    return abs(ift - fd) <= 1e-6 * abs(fd) + ROUNDOFF * abs(q) / (1e-4 * abs(x))


def _central(fun, x, rel=1e-4):
    h = rel * abs(x)
    return (fun(x + h) - fun(x - h)) / (2 * h)


def _quantity(sol, q):
    return sol.ratio if q == "ratio" else getattr(sol, q)


SCENES = [(2e-3, 0.35, math.pi), (2e-2, 0.35, math.pi), (2e-2, 0.35, 2.0), (3e-3, 1.0, 1.4),
          (2e-2, 0.0, math.pi), (2e-3, 0.0, math.pi), (4e-2, 0.0, 2.2)]


@pytest.mark.parametrize("f0,mu,phi", SCENES)
def test_sensitivities_match_central_differences_of_solve(f0, mu, phi):
    """d(fl/f0), d fl, d s_a or d s_b, d s_c, d wrap against f0, d, mu, xi, ell and phi, in both
    regimes, static and sliding: one linear solve with the converged system's Jacobian against
    two full solves per derivative (steps of 1e-4 relative: truncation stays near 1e-8 of the
    derivative; derivatives below the difference's noise floor, such as the exponentially weak
    dependence on ell, are compared against that floor)."""
    sol = co.solve(f0, BASE["d"], mu, BASE["xi"], BASE["ell"], phi=phi)
    sens = sol.sensitivities()
    quantities = ["ratio", "fl"] + (["s_a"] if sol.regime == "point" else ["s_b", "s_c", "wrap"])
    # (each contact row also under the one-pulley route's name, the same dict: tests/test_one_result.py)
    assert set(sens) == set(quantities) | {q + "0" for q in quantities if q.startswith(("s_", "wrap"))}
    assert all(sens[q + "0"] is sens[q] for q in quantities if q.startswith(("s_", "wrap")))
    args = dict(BASE, f0=f0, mu=mu, phi=phi)
    for p in ("f0", "d", "mu", "xi", "ell", "phi"):
        if mu == 0 and p == "mu":
            assert all(np.isnan(sens[q]["mu"]) for q in quantities)  # mu = 0 ends its range
            continue

        def at(x, p=p):
            a = dict(args, **{p: x})
            return co.solve(a["f0"], a["d"], a["mu"], a["xi"], a["ell"], phi=a["phi"], error=False)

        sols = {s: at(args[p] * (1 + s * 1e-4)) for s in (1, -1)}
        for q in quantities:
            fd = (_quantity(sols[1], q) - _quantity(sols[-1], q)) / (2e-4 * args[p])
            assert _agree(sens[q][p], fd, _quantity(sol, q), args[p]), (q, p, sens[q][p], fd)


def test_below_f0_star_the_ratio_does_not_depend_on_d():
    """In the point regime the cylinder enters only through admissibility (docs/model.md): the
    derivatives with respect to d of fl/f0 and s_a vanish."""
    sens = co.solve(2e-3, 5.0, 0.35).sensitivities()
    assert abs(sens["ratio"]["d"]) < 1e-12 and abs(sens["s_a"]["d"]) < 1e-10


@pytest.mark.parametrize("d,mu,phi", [(5.0, 0.35, math.pi), (5.0, 0.0, math.pi), (2.0, 0.35, 2.0)])
def test_transition_force_sensitivities(d, mu, phi):
    """d f0* / d(d, mu, xi, ell, phi) from the transition problem (f0 unknown, curvature bound active)."""
    f_star, sol = co.transition_force(d, mu, phi=phi, full_output=True)
    sens = sol.sensitivities()["f0"]
    assert "f0" not in sens
    args = dict(d=d, mu=mu, xi=1 / 12, ell=40.0, phi=phi)
    for p in ("d", "mu", "xi", "ell", "phi"):
        if mu == 0 and p == "mu":
            assert np.isnan(sens["mu"])
            continue

        def f(x, p=p):
            a = dict(args, **{p: x})
            return co.transition_force(a["d"], a["mu"], a["xi"], a["ell"], phi=a["phi"])

        fd = _central(f, args[p])
        assert _agree(sens[p], fd, f_star, args[p]), (p, sens[p], fd)


def test_extensible_sensitivities():
    sol = co.solve(2e-2, 5.0, 0.35, extensible=True)
    sens = sol.sensitivities()

    def ratio(x):
        return co.solve(2e-2, 5.0, x, extensible=True, error=False).ratio

    assert abs(sens["ratio"]["mu"] / _central(ratio, 0.35) - 1) < 1e-6


@pytest.mark.parametrize("f0", [2e-3, 0.2])
def test_the_static_half_rod_moves_with_each_pull_direction_as_the_whole_rod(f0):
    """The half rod has one tilt, both load lines' at once: each pull direction's derivative is half
    of it (a rotation of both changes nothing). 0.9 gave all of it to pull0 and 0 to pullL. The whole
    frictionless rod (solve_route(half=False)) is the independent check, and a central difference
    in phi the third."""
    half = co.solve(f0, 5.0, 0.0).sensitivities()
    whole = co.solve_route(f0, co.Route.single(5.0, 0.0), ell=40.0, half=False).sensitivities()
    q = "s_a" if "s_a" in half else "s_b"
    assert abs(half[q]["pull0"] + half[q]["pullL"]) < 1e-9  # a rotation of both: no change
    for p in ("pull0", "pullL"):
        assert abs(half[q][p] - whole[q + "0"][p]) < 1e-6 * max(1.0, abs(whole[q + "0"][p]))
    h = 1e-5
    up, down = (getattr(co.solve(f0, 5.0, 0.0, phi=math.pi + s * h, error=False), q) for s in (1, -1))
    fd = (up - down) / (2 * h)
    # Turning e0 alone changes phi by as much (the rod on the cylinder's right: pull0 opens phi).
    assert abs(fd - half[q]["phi"]) < 1e-5 and abs(fd - half[q]["pull0"]) < 1e-5
