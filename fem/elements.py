"""The four plane elements: q4, q4-bbar, q4i and q9.

``q4``
    bilinear, full 2 x 2 Gauss integration (CalculiX's CPE4, which is
    expanded into a fully integrated C3D8).
``q4-bbar``
    bilinear, full 2 x 2 integration, the volumetric strain replaced by its
    element mean (B-bar; Abaqus' CPE4).
``q4i``
    bilinear enriched with Wilson's incompatible modes ``1 - xi^2`` and
    ``1 - eta^2`` in each displacement component (Abaqus' CPE4I idea), with
    Taylor's correction of their gradients, which makes it pass the patch test
    on distorted meshes too; the four extra unknowns per element are
    condensed statically and carry no mass.
``q9``
    biquadratic Lagrange (9 nodes), full 3 x 3 integration.

Taylor's correction (Taylor, Beresford & Wilson 1976): the incompatible
modes' gradients are evaluated with the Jacobian J0 at the element centre and
scaled by det J0 / det J, so that ``int_e grad N dA = det J0 J0^-T int grad_xi N dxi = 0``
and a constant strain leaves them unloaded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from skfem import ElementQuad1, ElementQuad2
from skfem.element import DiscreteField, Element, ElementH1
from skfem.refdom import RefQuad

from .names import ELEMENTS

__all__ = ["ELEMENTS", "ElementSpec", "ElementQuad1Incompatible", "element_spec"]


class ElementQuad1Incompatible(ElementH1):
    """Bilinear quadrilateral with two incompatible (interior) modes.

    Basis functions 0-3 are the bilinear ones; 4 and 5 are ``1 - xi^2`` and
    ``1 - eta^2`` (``xi, eta`` in [-1, 1]), interior to each element and so
    discontinuous between elements. ``taylor=False`` drops Taylor's
    correction (the element then fails the patch test on distorted meshes).
    """

    nodal_dofs = 1
    interior_dofs = 2
    maxdeg = 2
    dofnames = ["u", "u_xi", "u_eta"]
    doflocs = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0],
                        [0.5, 0.5], [0.5, 0.5]])
    refdom = RefQuad

    def __init__(self, taylor: bool = True):
        self.taylor = taylor
        self._bilinear = ElementQuad1()

    def lbasis(self, X, i):
        if i < 4:
            return self._bilinear.lbasis(X, i)
        if i > 5:
            self._index_error()
        s = 2.0 * X[i - 4] - 1.0  # xi or eta in [-1, 1]
        phi = 1.0 - s ** 2
        dphi = np.zeros((2,) + np.shape(s))
        dphi[i - 4] = -4.0 * s  # d/dX = 2 d/ds
        return phi, dphi

    def gbasis(self, mapping, X, i, tind=None):
        if i < 4 or not self.taylor:
            return super().gbasis(mapping, X, i, tind)
        if X.ndim != 2:
            raise NotImplementedError("incompatible modes at element-wise points")
        phi, dphi = self.lbasis(X, i)
        centre = np.full((2, 1), 0.5)
        invDF0 = mapping.invDF(centre, tind)[..., 0]  # (2, 2, nelems)
        ratio = mapping.detDF(centre, tind) / mapping.detDF(X, tind)  # (nelems, nqp)
        grad = np.einsum("ijk,il->jkl", invDF0, dphi) * ratio
        return (DiscreteField(value=np.broadcast_to(phi, ratio.shape), grad=grad),)


@dataclass(frozen=True)
class ElementSpec:
    """How one element name is built.

    Attributes
    ----------
    name : str
    scalar : Element
        The compatible (conforming) scalar element of the unknowns kept.
    enriched : Element or None
        For q4i, the scalar element including the incompatible modes.
    intorder : int
        Degree integrated exactly by the quadrature (3: 2 x 2 Gauss, 5: 3 x 3).
    bbar : bool
        Whether the volumetric strain takes its element mean.
    vtk : str
        The meshio cell type of the element's nodes.
    """

    name: str
    scalar: Element
    enriched: Element | None
    intorder: int
    bbar: bool
    vtk: str


def element_spec(name: str, *, taylor: bool = True) -> ElementSpec:
    """The :class:`ElementSpec` of an element name from :data:`ELEMENTS`."""
    if name == "q4":
        return ElementSpec(name, ElementQuad1(), None, 3, False, "quad")
    if name == "q4-bbar":
        return ElementSpec(name, ElementQuad1(), None, 3, True, "quad")
    if name == "q4i":
        return ElementSpec(name, ElementQuad1(), ElementQuad1Incompatible(taylor), 3, False, "quad")
    if name == "q9":
        return ElementSpec(name, ElementQuad2(), None, 5, False, "quad9")
    raise ValueError(f"unknown element {name!r}; choose from {', '.join(ELEMENTS)}")
