"""An independent plane finite element model of sandwich beams (scikit-fem).

A 2D continuum model of any beam of a case file: a structured mesh of the
three layers (:mod:`fem.mesh`), plane strain or plane stress
(:mod:`fem.constitutive`), the elements q4, q4-bbar, q4i and q9
(:mod:`fem.elements`) with the weak forms of :mod:`fem.forms`, layer loss
factors as complex moduli (:mod:`fem.assembly`), edge conditions and exact
rigid-body modes (:mod:`fem.edges`), and sparse shift-invert for the lowest
modes (:mod:`fem.eigen`), and mesh convergence studies
(:mod:`fem.convergence`); VTU output and the command line live in the harness
(:mod:`cases.vtu`, :mod:`cases.fem_cli`). It shares no physics code with :mod:`hsapt`, so
that each can judge the other through :mod:`sandwich.modal` (kinds, MAC,
pairing). As a diagnostic, the core can be given HSAPT's own idealisation
(``solve(..., core="antiplane")``: no in-plane normal stress), which shows how
much of a difference from HSAPT is the core's in-plane stiffness.

The public names load on first use, so that importing the package (done by
every ``sandwich-vv`` call that builds its parser) does not import scikit-fem.

Examples
--------
>>> import fem
>>> from sandwich.model import Beam, Layer, Material
>>> skin = Material("glass_ceramic", E=36e9, nu=0.3, rho=4400.0)
>>> foam = Material("pvc", E=50e6, nu=0.25, rho=52.06, G=20e6)   # Appendix B
>>> beam = Beam("appendix_b", 0.3, 0.02,
...             Layer(skin, 5e-4), Layer(foam, 0.01905), Layer(skin, 5e-4))
>>> s = fem.solve(beam, ("clamped", "clamped"), 1, element="q9", nx=40, ny_skin=1, ny_core=4)
>>> s.kinds, round(float(s.frequency_hz[0]))
(['flexural'], 422)
"""

from sandwich.lazy import lazy_exports

_EXPORTS = {
    "solve": "solver", "default_mesh": "solver",
    "FemSolution": "solution",
    "SandwichMesh": "mesh", "LAYERS": "mesh", "PAPER_MESH": "mesh",
    "assemble": "assembly", "FeMatrices": "assembly",
    "LayerModuli": "constitutive", "PLANES": "constitutive", "CORE_MODELS": "constitutive",
    "ANTIPLANE_REFUSED": "constitutive",
    "ELEMENTS": "elements", "ElementQuad1Incompatible": "elements",
    "convergence_study": "convergence", "ConvergenceStudy": "convergence",
    "fe_beam": "ports", "FeBeam": "ports", "reduce_beam": "ports", "ReducedBeam": "ports",
}

__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
