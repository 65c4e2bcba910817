"""Free vibration of sandwich beams by Frostig's higher-order sandwich panel theory.

The model (derived in ``DERIVATION.md`` beside this file, from Hamilton's
principle with the core's mixed functional in the shear stress tau_c):
Euler-Bernoulli skins in bending and stretching, a core with no in-plane
stress, shear stress uniform through its depth and vertical displacement
quadratic in depth. Discretized with hierarchical p-elements (C1 deflections,
C0 axial displacements and shear stress).

Examples
--------
>>> from cases.loader import load_case, CASES_DIR
>>> beam = load_case(CASES_DIR / "appendix_b.toml").beams["appendix_b"]
>>> modes = solve(beam, ("clamped", "clamped"), n_modes=1)
>>> round(float(modes.frequency_hz[0]))
417
"""

from .assembly import Mesh
from .navier import navier_modes
from .section import Section
from .solver import HsaptSolution, default_mesh, solve

__all__ = ["solve", "HsaptSolution", "Mesh", "Section", "navier_modes", "default_mesh"]
