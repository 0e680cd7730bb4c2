"""Shared fixtures: solutions reused by several tests (each solve is ~10 ms, builds ~0.1 s)."""
from functools import lru_cache

import pytest

import capstan_ocp as co


@lru_cache(maxsize=None)
def cached_solve(f0, d, mu, xi=1 / 12, ell=40.0, contact=None):
    if contact is None:
        return co.solve(f0, d, mu, xi, ell)
    return co.solve_regime(co.Scene(f0, d, mu, xi, ell), contact)


@pytest.fixture
def solve_cached():
    return cached_solve
