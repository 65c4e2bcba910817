"""The examples in the docstrings of the harness modules run and give what they say."""

import doctest
import importlib

import pytest

MODULES = ["sandwich.errors", "cases.schema", "cases.loader", "cases.outputs", "cases.limits"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
