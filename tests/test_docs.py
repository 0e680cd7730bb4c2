"""The worked examples in the docstrings run and print what they say."""
import doctest

import capstan_ocp.solver


def test_solver_docstring_examples():
    result = doctest.testmod(capstan_ocp.solver, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 2 and result.failed == 0
