"""The worked examples in the docstrings run and print what they say."""
import doctest

import pytest

import capstan_ocp.limits
import capstan_ocp.solver
import capstan_ocp.sweeps


@pytest.mark.parametrize("module,least", [(capstan_ocp.solver, 2), (capstan_ocp.sweeps, 2), (capstan_ocp.limits, 2)])
def test_docstring_examples(module, least):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= least and result.failed == 0
