"""The examples in the fem docstrings run and give what they say."""

import doctest
import importlib

import pytest

MODULES = ["fem", "fem.mesh", "fem.constitutive", "fem.eigen", "fem.exact", "fem.convergence",
           "fem.solver", "sandwich.inertia", "sandwich.spectrum", "sandwich.lazy",
           "sandwich.projection", "sandwich.window", "sandwich.modal_tail", "sandwich.contour"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.attempted > 0 and result.failed == 0
