"""The worked examples in the docstrings run and print what they say."""
import doctest

import pytest

import capstan_ocp.solver
import capstan_ocp.sweeps


@pytest.mark.parametrize("module", [capstan_ocp.solver, capstan_ocp.sweeps])
def test_docstring_examples(module):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 2 and result.failed == 0
