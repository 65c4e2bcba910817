"""The examples in the docstrings of hsapt and cases run and give what they say."""

import doctest
import importlib

import pytest

MODULES = ["hsapt", "hsapt.basis", "hsapt.navier", "hsapt.solver", "sandwich.errors",
           "cases.loader", "sandwich.model",
           "sandwich.arpack", "sandwich.modal_tail",
           "cases.schema", "sandwich.systems"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.attempted > 0 and result.failed == 0
