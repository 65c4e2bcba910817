"""The patch test: a constant strain state reproduced exactly, by every element.

MacNeal & Harder's five-element patch of distorted quadrilaterals
(0.24 x 0.12, interior nodes off any symmetry). The displacements of a
linear field are prescribed on the patch's boundary; the interior unknowns
solve ``K u = 0``. Every interior unknown must take the linear field's value
and the strain energy must be that of the constant stress, to round-off.
The antiplane core (HSAPT's idealisation, sigma_xx = 0) is patch-tested too,
with q4 and q9 (q4-bbar and q4i refuse it: the B-bar split needs an isotropic
layer, and q4i's incompatible mode u_x (1 - xi^2) would carry no energy). q4i passes only with Taylor's correction of the incompatible modes: without
it the same test fails, which shows that the test can fail.
"""

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from skfem import Basis, ElementVector, MeshQuad1

from sandwich.model import Material
from fem.assembly import stiffness_matrix
from fem.constitutive import ANTIPLANE_REFUSED, LayerModuli
from fem.edges import component_of_dofs
from fem.elements import ELEMENTS, element_spec

P = np.array([[0.0, 0.0], [0.24, 0.0], [0.24, 0.12], [0.0, 0.12],
              [0.04, 0.02], [0.18, 0.03], [0.16, 0.08], [0.08, 0.08]]).T
T = np.array([[0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7], [4, 5, 6, 7]]).T
WIDTH = 0.02
STRAIN = np.array([2e-3, 3e-3, 2e-3])  # eps_xx, eps_yy, gamma_xy of the field below

MATERIALS = {
    "isotropic": Material("steel", 200e9, 0.3, 7800.0),
    "orthotropic-shear": Material("foam", 80e6, 0.3, 80.0, G=25e6),
    "antiplane-core": Material("foam", 80e6, 0.3, 80.0, G=25e6),
}


def linear_field(x, y):
    return 1e-3 * (1.0 + 2.0 * x + y), 1e-3 * (-1.0 + x + 3.0 * y)


def patch_solution(element, material, plane, taylor=True, antiplane=False):
    mesh = MeshQuad1(P, T)
    spec = element_spec(element, taylor=taylor)
    moduli = (LayerModuli.antiplane_core(material, plane) if antiplane
              else LayerModuli.of(material, plane))
    K = stiffness_matrix(mesh, spec, moduli, WIDTH)
    basis = Basis(mesh, ElementVector(spec.scalar), intorder=spec.intorder)
    comp = component_of_dofs(basis)
    x, y = basis.doflocs
    ux, uy = linear_field(x, y)
    exact = np.where(comp == 0, ux, uy)
    boundary = basis.get_dofs().all()
    interior = np.setdiff1d(np.arange(basis.N), boundary)
    u = exact.copy()
    u[interior] = spla.spsolve(K[interior][:, interior].tocsc(),
                               -K[interior][:, boundary] @ exact[boundary])
    if antiplane:  # sigma_xx = 0, sigma_yy = E eps_yy, tau = G gamma
        D = np.diag([0.0, material.E, material.G])
    else:
        C11, C12 = moduli.lam + 2 * moduli.mu, moduli.lam
        D = np.array([[C11, C12, 0.0], [C12, C11, 0.0], [0.0, 0.0, moduli.G]])
    area = 0.24 * 0.12
    energy_exact = WIDTH * area * STRAIN @ D @ STRAIN
    return u, exact, interior, float(u @ (K @ u)), energy_exact


@pytest.mark.parametrize("material", MATERIALS, ids=list(MATERIALS))
@pytest.mark.parametrize("plane", ["strain", "stress"])
@pytest.mark.parametrize("element", ELEMENTS)
def test_patch_test(element, plane, material):
    antiplane = material == "antiplane-core"
    if antiplane and element in ANTIPLANE_REFUSED:  # q4-bbar, q4i
        with pytest.raises(ValueError, match="antiplane"):
            patch_solution(element, MATERIALS[material], plane, antiplane=True)
        return
    u, exact, interior, energy, energy_exact = patch_solution(element, MATERIALS[material], plane,
                                                              antiplane=antiplane)
    err = np.max(np.abs(u[interior] - exact[interior])) / np.max(np.abs(exact))
    assert interior.size >= 8
    assert err < 1e-10, f"interior error {err:.1e}"
    assert abs(energy / energy_exact - 1) < 1e-10, (energy, energy_exact)


def test_incompatible_modes_fail_the_patch_test_without_taylors_correction():
    """The same test has teeth: Wilson's element with uncorrected gradients is
    not exact for a constant strain on distorted elements."""
    u, exact, interior, energy, energy_exact = patch_solution(
        "q4i", MATERIALS["isotropic"], "strain", taylor=False)
    err = np.max(np.abs(u[interior] - exact[interior])) / np.max(np.abs(exact))
    assert err > 1e-4, f"interior error {err:.2e}"
