"""A problem's outputs: Problem.evaluate's Outputs are views of one array, and a Solution read from
them (one gather of its scalars) is the Solution read from a plain dict of the same values."""
import dataclasses
import math
import pickle

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.assembler import Outputs, route_problem, scalars
from capstan_ocp.regimes import Arm
from capstan_ocp.solution import _scalar_names, route_solution
from capstan_ocp.tails import straight_parts


def _scenes():
    """Solutions with values of their own problem: a point and an arc on one pulley, an arc at
    mu = 1 (a frictionless pulley alone is solved on its half rod, whose values are a plain dict),
    two pulleys with arcs, and three with a frictionless one in point contact."""
    from capstan_ocp.routes import Pulley, Route

    two = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")], (0.0, -1.0),
                (0.0, 1.0))
    three = Route([Pulley((0.0, 0.0), 5.0, 0.3, "right"), Pulley((60.0, -10.0), 5.0, 0.0, "left"),
                   Pulley((120.0, 0.0), 5.0, 0.3, "right")], (0.0, -1.0), (0.0, -1.0))
    sols = [co.solve(5e-4, 5.0, 0.35), co.solve(0.02, 5.0, 0.35), co.solve(0.02, 5.0, 1.0),
            co.solve_route(0.02, two), co.solve_route(1e-3, three)]
    kinds = {k for s in sols for k in s.kinds}
    assert kinds == {"point", "arc"} and all(s.w is not None for s in sols)  # (what the tests below read)
    return sols


@pytest.fixture(scope="module")
def solved():
    return _scenes()


def test_the_outputs_are_views_of_one_array_in_the_layouts_order(solved):
    for s in solved:
        prob = route_problem(s.nlp_regime, s.mesh, False, s.extensible)
        out = prob.evaluate(s.w, s.params)
        assert isinstance(out, Outputs) and list(out) == list(prob.output_layout)
        for k, (a, b) in prob.output_layout.items():
            assert out[k].base is out.flat and np.array_equal(out[k], out.flat[a:b], equal_nan=True)


def test_the_scalars_gathered_are_those_read_one_by_one(solved):
    for s in solved:
        prob = route_problem(s.nlp_regime, s.mesh, False, s.extensible)
        names = _scalar_names(s.nlp_regime, prob.sign_names)
        assert len(set(names)) == len(names) and set(names) <= set(prob.output_layout)
        own = prob.evaluate(s.w, s.params)
        got = scalars(own, names)
        assert all(type(v) is float for v in got)
        bits = np.array(got).tobytes()  # (to the bit, NaN margins included)
        assert bits == np.array([float(own[k][0]) for k in names]).tobytes() == np.array(scalars(dict(own), names)).tobytes()
        assert names in own.layout.memo  # (its indices kept for the next solve)


def test_a_solution_from_plain_values_is_the_same(solved):
    """route_solution from the problem's Outputs and from a pickled copy (a plain dict): the same
    loads, margins and contacts, to the bit."""
    for s in solved:
        prob = route_problem(s.nlp_regime, s.mesh, False, s.extensible)
        own = prob.evaluate(s.w, s.params)
        plain = pickle.loads(pickle.dumps(own))
        assert type(plain) is dict
        a, b = (route_solution(s.route, prob, s.w, s.params, s.sigma, s.widths, v, {}, s.xi, s.ell, s.extensible,
                               cut=s.cut) for v in (own, plain))
        assert (a.f0, a.fl) == (b.f0, b.fl) == (s.f0, s.fl)
        assert a.margins == b.margins
        # Each read by its name: the loads, margins, contacts' ends, wraps, tensions and lambdas.
        S0 = straight_parts(s.cut, s.f0, s.fl, s.extensible)[0]
        one = {k: float(v[0]) for k, v in own.items() if len(v)}
        assert a.margins == {k: one[f"margin.{k}"] for k in prob.sign_names} | {"self_contact": a.margins["self_contact"]}
        arms = [ph.name for ph in s.nlp_regime.phases if isinstance(ph, Arm)]
        tensions = [math.hypot(one[f"{m}.nx"], one[f"{m}.ny"]) for m in arms]
        k = 0
        for i, c in enumerate(a.contacts):
            if c.kind == "none":
                assert c.tension_in == c.tension_out == tensions[k]
                continue
            assert (c.tension_in, c.tension_out) == (tensions[k], tensions[k + 1])
            k += 1
            if c.kind == "point":
                assert c.s_a == S0 + one[f"summary.s_start{i}"]
            else:
                assert (c.s_b, c.s_c, c.wrap) == (S0 + one[f"summary.s_start{i}"], S0 + one[f"summary.s_end{i}"],
                                                  one[f"summary.wrap{i}"])
            assert c.lambdas == {j.name: one[f"{j.name}.lambda2"] for j in s.nlp_regime.joints
                                 if j.pulley == i and j.force == "free"} and c.lambdas
        fields = [f.name for f in dataclasses.fields(a.contacts[0])]
        for ca, cb in zip(a.contacts, b.contacts):
            for f in fields:
                va, vb = getattr(ca, f), getattr(cb, f)
                assert va == vb or (va != va and vb != vb), (f, va, vb)  # (NaN where a contact has none)
