"""An independent plane finite element model of sandwich beams (scikit-fem).

A 2D continuum model of any beam of a case file: a structured mesh of the
three layers (:mod:`fem.mesh`), plane strain or plane stress
(:mod:`fem.constitutive`), the elements q4, q4-bbar, q4i and q9
(:mod:`fem.elements`) with the weak forms of :mod:`fem.forms`, layer loss
factors as complex moduli, edge conditions and exact rigid-body modes
(:mod:`fem.edges`), and sparse shift-invert for the lowest modes
(:mod:`fem.eigen`). It shares no physics code with :mod:`hsapt`, so that each
can judge the other through :mod:`cases.modal` (kinds, MAC, pairing).

Examples
--------
>>> from cases.loader import load_case, CASES_DIR
>>> beam = load_case(CASES_DIR / "appendix_b.toml").beams["appendix_b"]
>>> s = solve(beam, ("clamped", "clamped"), 1, element="q9", nx=40, ny_skin=1, ny_core=4)
>>> s.kinds, round(float(s.frequency_hz[0]))
(['flexural'], 422)
"""

from cases.modal import pair_modes

from .assembly import LayerMatrices, assemble
from .constitutive import PLANES, LayerModuli
from .elements import ELEMENTS, ElementQuad1Incompatible
from .mesh import LAYERS, PAPER_MESH, SandwichMesh
from .solution import FemSolution
from .solver import default_mesh, solve

__all__ = ["solve", "FemSolution", "default_mesh", "SandwichMesh", "assemble", "LayerMatrices",
           "LayerModuli", "ElementQuad1Incompatible", "ELEMENTS", "PLANES", "LAYERS",
           "PAPER_MESH", "pair_modes"]
