"""A regime is data: its hash is its fields', and what it keeps of itself (its hash, its joints by
role) stays in the process, so that a regime sent to a worker keys the worker's caches."""
import os
import pickle
import subprocess
import sys

from capstan_ocp.regimes import REGIMES, route_regime


def _regimes():
    return [route_regime(k, f) for k, f in ((("arc",), (True,)), (("point", "arc"), (True, False)),
                                           (("arc", "none", "point"), (True, True, False)))] + list(REGIMES.values())


def test_the_hash_is_the_fields_and_the_joints_are_the_search():
    for r in _regimes():
        fields = (r.name, r.contact, r.friction, r.half, r.phases, r.joints, r.kinds)
        assert hash(r) == hash(fields) and hash(r) == hash(r)  # (kept, and the same)
        for role in ("point", "touchdown", "liftoff", "top"):
            for pulley in range(max(1, len(r.kinds))):
                want = next((j for j in r.joints if j.pulley == pulley and r.role(j) == role), None)
                assert r.joint_of(role, pulley) is want and r.joint_of(role, pulley) is want


def test_a_pickled_regime_hashes_afresh_in_another_process():
    """The kept hash is not pickled: a worker with another string hash seed finds its own regime in a
    dict keyed by the unpickled one (with the parent's hash kept, it would not)."""
    r = route_regime(("point", "arc"), (True, False))
    hash(r), r.joint_of("liftoff", 1)
    blob = pickle.dumps(r)
    assert "_hash" not in pickle.loads(blob).__dict__
    code = ("import pickle, sys; from capstan_ocp.regimes import route_regime; "
            "q = pickle.loads(sys.stdin.buffer.read()); mine = route_regime(('point', 'arc'), (True, False)); "
            "print(q == mine, {q: 1}.get(mine), hash(q) == hash(mine))")
    for seed in ("1", "2"):
        out = subprocess.run([sys.executable, "-c", code], input=blob, capture_output=True, check=True,
                             env={**os.environ, "PYTHONHASHSEED": seed}).stdout.decode().split()
        assert out == ["True", "1", "True"]
