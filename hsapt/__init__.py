"""Free vibration of sandwich beams by Frostig's higher-order sandwich panel theory.

The model (derived in ``DERIVATION.md`` beside this file, from Hamilton's
principle with the core's mixed functional in the shear stress tau_c):
Euler-Bernoulli skins in bending and stretching, a core with no in-plane
stress, shear stress uniform through its depth and vertical displacement
quadratic in depth. Discretized with hierarchical p-elements (C1 deflections,
C0 axial displacements and shear stress).

Examples
--------
>>> from sandwich.model import Beam, Layer, Material
>>> skin = Material("glass_ceramic", E=36e9, nu=0.3, rho=4400.0)
>>> foam = Material("pvc", E=50e6, nu=0.25, rho=52.06, G=20e6)   # Appendix B
>>> beam = Beam("appendix_b", 0.3, 0.02,
...             Layer(skin, 5e-4), Layer(foam, 0.01905), Layer(skin, 5e-4))
>>> modes = solve(beam, ("clamped", "clamped"), n_modes=1)
>>> round(float(modes.frequency_hz[0]))
417
"""

from .assembly import Mesh
from .navier import navier_modes
from .section import Section
from .solver import HsaptSolution, default_mesh, solve

__all__ = ["solve", "HsaptSolution", "Mesh", "Section", "navier_modes", "default_mesh"]
