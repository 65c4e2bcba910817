"""The examples in the pfa docstrings run and give what they say."""

import doctest
import importlib

import pytest

MODULES = ["pfa", "pfa.twoport", "pfa.machines", "pfa.isolators", "pfa.progressive",
           "pfa.metrics", "pfa.studies", "sandwich.systems", "sandwich.nodes"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
