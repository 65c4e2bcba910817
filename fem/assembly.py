"""Assembly of the layer stiffness and mass matrices of a sandwich mesh.

Each layer is assembled on its own elements with its real moduli, giving
``K_l`` and ``M_l``. A layer's loss factor scales all its moduli by
``(1 + i eta_l)``, and with them its stiffness (for q4i too: the static
condensation of an element scales with its moduli), so the complex stiffness
is exactly

    K = sum_l (1 + i eta_l) K_l,        M = sum_l M_l.

For q4i the stiffness is assembled element by element on the enriched basis
and the incompatible modes are condensed out element by element,
``K_e = K_cc - K_ci K_ii^-1 K_ic``, vectorised over the elements; the
incompatible modes carry no mass. Every matrix acts on the unknowns of the
compatible basis (:attr:`LayerMatrices.basis`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from skfem import Basis, ElementVector
from skfem.assembly import CellBasis

from cases.model import Beam

from .constitutive import LayerModuli
from .elements import ElementSpec, element_spec
from .forms import mass, stiffness, stiffness_bbar
from .mesh import LAYERS, SandwichMesh

__all__ = ["LayerMatrices", "assemble", "layer_stiffness", "layer_mass", "condense_incompatible"]


@dataclass
class LayerMatrices:
    """The real stiffness and mass matrices of each layer.

    Attributes
    ----------
    smesh : SandwichMesh
    spec : ElementSpec
    plane : str
    basis : CellBasis
        The compatible vector basis on the whole mesh (numbering of the unknowns).
    stiffness : dict of str to csr_matrix
        ``K_l`` per layer, real (storage moduli).
    mass : dict of str to csr_matrix
        ``M_l`` per layer.
    """

    smesh: SandwichMesh
    spec: ElementSpec
    plane: str
    basis: CellBasis
    stiffness: dict
    mass: dict

    @property
    def beam(self) -> Beam:
        return self.smesh.beam

    def total_stiffness(self) -> sp.csr_matrix:
        """``sum_l (1 + i eta_l) K_l``: complex when any layer is lossy, else real."""
        etas = {layer: getattr(self.beam, layer).material.eta for layer in LAYERS}
        if not any(etas.values()):
            return sum(self.stiffness[layer] for layer in LAYERS).tocsr()
        return sum((1.0 + 1j * etas[layer]) * self.stiffness[layer] for layer in LAYERS).tocsr()

    def total_mass(self) -> sp.csr_matrix:
        return sum(self.mass[layer] for layer in LAYERS).tocsr()


def assemble(smesh: SandwichMesh, element: str = "q9", plane: str = "strain", *,
             taylor: bool = True) -> LayerMatrices:
    """Assemble every layer of a sandwich mesh.

    Parameters
    ----------
    smesh : SandwichMesh
    element : str
        One of :data:`fem.elements.ELEMENTS`.
    plane : str
        ``"strain"`` or ``"stress"``.
    taylor : bool
        q4i only: apply Taylor's correction (leave it on; off only to show
        that the patch test fails without it).

    Returns
    -------
    LayerMatrices
    """
    spec = element_spec(element, taylor=taylor)
    basis = Basis(smesh.mesh, ElementVector(spec.scalar), intorder=spec.intorder)
    K, M = {}, {}
    for layer in LAYERS:
        moduli = LayerModuli.of(getattr(smesh.beam, layer).material, plane)
        cells = smesh.layer_elements(layer)
        lb = Basis(smesh.mesh, basis.elem, intorder=spec.intorder, elements=cells)
        K[layer] = layer_stiffness(smesh.mesh, spec, moduli, smesh.beam.width, cells, basis=lb)
        M[layer] = layer_mass(smesh.mesh, spec, moduli, smesh.beam.width, cells, basis=lb)
    return LayerMatrices(smesh, spec, plane, basis, K, M)


def layer_stiffness(mesh, spec: ElementSpec, moduli: LayerModuli, width: float,
                    cells=None, basis: CellBasis | None = None) -> sp.csr_matrix:
    """The real stiffness of one material on the cells ``cells`` of any quad mesh,
    on the unknowns of the compatible vector basis ``ElementVector(spec.scalar)``
    (``basis``, that basis on ``cells``, if already built)."""
    params = {**moduli.params(), "b": width}
    if basis is None:
        basis = Basis(mesh, ElementVector(spec.scalar), intorder=spec.intorder, elements=cells)
    if spec.enriched is not None:
        enriched = Basis(mesh, ElementVector(spec.enriched), intorder=spec.intorder,
                         elements=cells)
        local = stiffness.elemental(enriched, **params).tolocal()
        return _from_local(condense_incompatible(local, basis.Nbfun), basis.element_dofs,
                           basis.N)
    if spec.bbar:
        return stiffness_bbar.assemble(basis, dx=basis.dx, **params)
    return stiffness.assemble(basis, **params)


def layer_mass(mesh, spec: ElementSpec, moduli: LayerModuli, width: float,
               cells=None, basis: CellBasis | None = None) -> sp.csr_matrix:
    """The consistent mass of one material on ``cells`` (see :func:`layer_stiffness`)."""
    if basis is None:
        basis = Basis(mesh, ElementVector(spec.scalar), intorder=spec.intorder, elements=cells)
    return mass.assemble(basis, rho=moduli.rho, b=width)


def condense_incompatible(local: np.ndarray, n_kept: int) -> np.ndarray:
    """Static condensation of the trailing unknowns of element matrices.

    ``local`` is (n_elements, n, n); the first ``n_kept`` unknowns of each
    element are kept, the rest (the incompatible modes) condensed out:
    ``K_cc - K_ci K_ii^-1 K_ic``.
    """
    c, i = slice(0, n_kept), slice(n_kept, None)
    return local[:, c, c] - local[:, c, i] @ np.linalg.solve(local[:, i, i], local[:, i, c])


def _from_local(local: np.ndarray, element_dofs: np.ndarray, n: int) -> sp.csr_matrix:
    """Assemble element matrices (n_elements, k, k) with dofs (k, n_elements)."""
    k = element_dofs.shape[0]
    rows = np.broadcast_to(element_dofs.T[:, :, None], (element_dofs.shape[1], k, k))
    cols = np.broadcast_to(element_dofs.T[:, None, :], (element_dofs.shape[1], k, k))
    return sp.coo_matrix((local.ravel(), (rows.ravel(), cols.ravel())), shape=(n, n)).tocsr()
