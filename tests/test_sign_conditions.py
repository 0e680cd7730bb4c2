"""Sign conditions as IPOPT inequality constraints (sign_conditions="nlp") against checked margins."""
import math

import pytest

import capstan_ocp as co

PAPER = [(2e-3, 0.35), (2e-2, 0.35), (2e-2, 0.0), (2e-3, 0.0), (1e-4, 0.35), (0.5, 0.35)]


@pytest.mark.parametrize("f0,mu", PAPER)
def test_same_answers_on_the_papers_scenes(f0, mu):
    a = co.solve(f0, 5.0, mu)
    b = co.solve(f0, 5.0, mu, sign_conditions="nlp")
    assert a.regime == b.regime and b.admissible and b.stats["status"] == "Solve_Succeeded"
    assert abs(a.ratio / b.ratio - 1) < 1e-10
    for k in ("s_a", "s_b", "s_c"):
        if getattr(a, k) is not None:
            assert abs(getattr(a, k) - getattr(b, k)) < 1e-9 * 40
    assert b.error["ratio"] < 1e-8


def test_same_answers_with_phi():
    a = co.solve(2e-2, 5.0, 0.35, phi=math.pi / 2)
    b = co.solve(2e-2, 5.0, 0.35, phi=math.pi / 2, sign_conditions="nlp")
    assert abs(a.ratio / b.ratio - 1) < 1e-10


@pytest.mark.parametrize("f0,mu,phi,contact,reason", [
    (4.4e-5, 0.35, 3.1, None, "lambda_a"),  # below the edge of the point branch (off phi = pi: searched)
    (2e-2, 0.35, math.pi, "point", "curvature_a0"),  # a point contact forced above f0*
    (2e-2, 0.0, 240 * math.pi / 180, None, "self_contact"),  # arms that would cross
])
def test_refuses_the_same_inadmissible_loads(f0, mu, phi, contact, reason):
    with pytest.raises(co.NoEquilibriumError) as margins:
        co.solve(f0, 5.0, mu, phi=phi, contact=contact)
    with pytest.raises(co.NoEquilibriumError) as nlp:
        co.solve(f0, 5.0, mu, phi=phi, contact=contact, sign_conditions="nlp")
    assert reason in margins.value.detail and reason in nlp.value.detail and str(margins.value) == str(nlp.value)
    # The same violated conditions, named in the same reason. Their values are those of an
    # inadmissible root, sampled at the mesh nodes: the margins form reaches the default mesh from
    # the coarse mesh's answer (a grading from that answer's lengths), the NLP form from the cold
    # guess, so a node-wise minimum such as the clearance agrees to the mesh's resolution.
    def violated(exc):
        pairs = exc.value.detail.split("violates")[1].split(";")[0].split(",")
        return {k.strip(): float(v) for k, v in (p.split("=") for p in pairs)}

    a, b = violated(margins), violated(nlp)
    assert list(a) == list(b)
    assert all(abs(a[k] - b[k]) <= 0.01 * abs(a[k]) for k in a), (a, b)


def test_bad_sign_conditions():
    with pytest.raises(ValueError, match="^sign_conditions must be 'margins' or 'nlp'"):
        co.solve(2e-2, 5.0, 0.35, sign_conditions="barrier")
