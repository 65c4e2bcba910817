"""Case files, validated model objects, the command line and the case runner.

The flow is one way: case file (TOML) -> :mod:`cases.loader` -> model objects
(:mod:`sandwich.model`) -> solvers (:mod:`hsapt`, :mod:`fem`, :mod:`pfa`) ->
comparisons and renderers. This package's ``__init__`` imports nothing heavy
so that the solvers can depend on :mod:`sandwich.model` without cycles.
"""

from sandwich.errors import CaseError
from sandwich.model import EDGE_CONDITIONS, Beam, Layer, Material, parse_edges

__all__ = ["CaseError", "EDGE_CONDITIONS", "Beam", "Layer", "Material", "parse_edges"]
