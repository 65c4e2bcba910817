"""Names of a package that load from its modules on first use (PEP 562).

The command line imports several packages to build its parser (``fem`` and
``pfa`` for their options, ``cases.history`` and ``cases.uq`` for theirs);
:func:`lazy_exports` lets each name its public objects without importing the
modules that hold them (and scikit-fem, SQLAlchemy, scipy.stats, ... with
them) until one is used.
"""

from __future__ import annotations

import importlib
import sys
from typing import Callable

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: dict[str, str]) -> tuple[Callable, Callable]:
    """A package's ``__getattr__`` and ``__dir__``: ``exports`` maps a public name to
    the module of ``package`` that defines it; the first use imports that module
    and keeps the object in the package's namespace.

    Examples
    --------
    >>> __getattr__, __dir__ = lazy_exports("sandwich", {"lazy_exports": "lazy"})
    >>> __getattr__("lazy_exports") is lazy_exports
    True
    >>> __getattr__("nothing")
    Traceback (most recent call last):
    ...
    AttributeError: module 'sandwich' has no attribute 'nothing'
    """

    def __getattr__(name: str):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f".{exports[name]}", package), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__():
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return __getattr__, __dir__
