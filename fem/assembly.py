"""Assembly of the stiffness and mass matrices of a sandwich mesh.

All elements are assembled in one pass, each with the moduli of its layer
(element-wise parameters of the forms of :mod:`fem.forms`). A layer's loss
factor scales all its moduli by ``(1 + i eta_l)``, and the stiffness is
linear in the moduli (for q4i too: the static condensation of an element
scales with its moduli), so the complex stiffness is exactly

    K = K[moduli] + i K[eta * moduli],        M = M[rho],

two real assemblies, the second only when a layer is lossy.

Elements are computed once per distinct element: on a tensor mesh of layers
most elements are bitwise copies of a few (on the 600 x 48 q4 mesh 2,173
distinct of 28,800), so scikit-fem's own kernel is evaluated on one
representative of each (the elements whose basis values, gradients,
quadrature weights and parameters are bitwise equal: :func:`distinct_elements`)
and the results are copied to the others, in scikit-fem's order of the
triplets. The matrices are then bitwise those of ``form.assemble`` on the
whole basis (``tests/test_fem_assembly.py``), so no frequency moves; on that
mesh the assembly takes 0.23 s instead of 0.38 s. q9's elements hardly repeat
bit for bit, so they are all computed. (Closed-form bilinear rectangles in
plain NumPy were measured too: 0.11 s, but their different rounding moves the
q4 frequencies of the paper's mesh by 1e-10 to 6e-10 relative, and of the
600 x 48 mesh by up to 5e-9: round-off, which these ill-conditioned low modes
amplify, yet above the 1e-10 to which the report's values are held.)

For q4i the stiffness is assembled element by element on the enriched basis
and the incompatible modes are condensed out element by element,
``K_e = K_cc - K_ci K_ii^-1 K_ic``, vectorised over the elements; the
incompatible modes carry no mass. Every matrix acts on the unknowns of the
compatible basis (:attr:`FeMatrices.basis`).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from skfem import Basis, ElementVector
from skfem.assembly import CellBasis
from skfem.element import DiscreteField

from sandwich.model import Beam

from .constitutive import LayerModuli, check_core, layer_moduli
from .elements import ElementSpec, element_spec
from .forms import mass, stiffness, stiffness_bbar
from .mesh import LAYERS, SandwichMesh

__all__ = ["FeMatrices", "assemble", "stiffness_matrix", "mass_matrix", "condense_incompatible",
           "MODULI", "distinct_elements"]

#: The modulus parameters of the stiffness forms (all scale with a loss factor).
MODULI = ("C11", "C12", "C22", "G", "lam", "mu", "kappa")


@dataclass
class FeMatrices:
    """The assembled matrices of one mesh, element and plane idealisation.

    Attributes
    ----------
    smesh : SandwichMesh
    spec : ElementSpec
    plane : str
    basis : CellBasis
        The compatible vector basis on the whole mesh (numbering of the unknowns).
    storage : csr_matrix
        The stiffness with the real (storage) moduli.
    loss : csr_matrix or None
        The stiffness with the moduli times each layer's loss factor (None when
        no layer is lossy): ``K = storage + i loss``.
    mass : csr_matrix
        The consistent mass.
    core : str
        ``"plane"`` or ``"antiplane"`` (the core's idealisation).
    """

    smesh: SandwichMesh
    spec: ElementSpec
    plane: str
    basis: CellBasis
    storage: sp.csr_matrix
    loss: sp.csr_matrix | None
    mass: sp.csr_matrix
    core: str = "plane"

    @property
    def beam(self) -> Beam:
        return self.smesh.beam

    def total_stiffness(self) -> sp.csr_matrix:
        """``K[moduli] + i K[eta moduli]``: complex when any layer is lossy, else real."""
        return self.storage if self.loss is None else (self.storage + 1j * self.loss).tocsr()

    def total_mass(self) -> sp.csr_matrix:
        return self.mass


def assemble(smesh: SandwichMesh, element: str = "q9", plane: str = "strain", *,
             core: str = "plane", taylor: bool = True, distinct: bool = True) -> FeMatrices:
    """Assemble a sandwich mesh.

    Parameters
    ----------
    smesh : SandwichMesh
    element : str
        One of :data:`fem.elements.ELEMENTS`.
    plane : str
        ``"strain"`` or ``"stress"``.
    core : str
        ``"plane"`` (plane elasticity, default) or ``"antiplane"`` (HSAPT's
        core: no in-plane normal stress; see :mod:`fem.constitutive`). Only
        with q4 and q9 (:data:`fem.constitutive.ANTIPLANE_REFUSED`).
    taylor : bool
        q4i only: apply Taylor's correction (leave it on; off only to show
        that the patch test fails without it).
    distinct : bool
        Evaluate the forms once per distinct element (module docstring; q4
        and q4-bbar); False for scikit-fem on every element (the same
        matrices, bit for bit).

    Returns
    -------
    FeMatrices
    """
    spec = element_spec(element, taylor=taylor)
    check_core(core, element)
    basis = Basis(smesh.mesh, ElementVector(spec.scalar), intorder=spec.intorder)
    nq = basis.X.shape[1]
    per_element = {k: np.zeros(smesh.n_elements) for k in (*MODULI, "d", "rho", "eta")}
    for layer in LAYERS:
        params = {**layer_moduli(smesh.beam, layer, plane, core).params(),
                  "eta": getattr(smesh.beam, layer).material.eta}
        for k, v in params.items():
            per_element[k][smesh.layer_elements(layer)] = v
    field = {k: np.repeat(v[:, None], nq, axis=1) for k, v in per_element.items()}
    width = smesh.beam.width
    eta = per_element["eta"]
    loss = None
    if spec.enriched is not None:  # condense once; the loss part scales each element
        local = _condensed_locals(smesh.mesh, spec, field, width, basis)
        storage = _from_local(local, basis.element_dofs, basis.N)
        if np.any(eta != 0):
            loss = _from_local(local * eta[:, None, None], basis.element_dofs, basis.N)
        M = mass_matrix(smesh.mesh, spec, field["rho"], width, basis=basis)
        return FeMatrices(smesh, spec, plane, basis, storage, loss, M, core)
    # q9's elements hardly repeat bit for bit (more than half distinct on its meshes): not tried
    groups = distinct_elements(basis, per_element) if distinct and spec.name != "q9" else None
    if groups is None:
        groups = (np.arange(smesh.n_elements), np.arange(smesh.n_elements))
    first, inverse = groups
    sub = _sub_basis(basis, first) if first.size < smesh.n_elements else basis
    sub_field = {k: v[first] for k, v in field.items()}
    data = _stiffness_form(spec).elemental(sub, **_form_params(spec, sub_field, width, sub)).data
    rows, cols = _triplet_indices(basis)
    nb = basis.Nbfun
    data = data.reshape(nb, nb, first.size)[:, :, inverse]  # skfem's layout: (j, i, element)
    if np.any(eta != 0):  # one pass: the element matrices, each also scaled by its eta
        K = sp.coo_matrix(((data * (1.0 + 1j * eta)).ravel(), (rows, cols)),
                          shape=(basis.N, basis.N)).tocsr()
        storage, loss = K.real.tocsr(), K.imag.tocsr()
    else:
        storage = _csr(data.ravel(), rows, cols, basis.N)
    data = mass.elemental(sub, rho=sub_field["rho"], b=width).data
    M = _csr(data.reshape(nb, nb, first.size)[:, :, inverse].ravel(), rows, cols, basis.N)
    return FeMatrices(smesh, spec, plane, basis, storage, loss, M, core)


def distinct_elements(basis: CellBasis, per_element: dict) -> tuple[np.ndarray, np.ndarray] | None:
    """``(first, inverse)``: one element of each class of bitwise-equal elements, and each
    element's class, or None when there are hardly any repeats.

    Two elements are equal when every input of the forms is bitwise equal: the
    values and gradients of the basis functions at the quadrature points (of a
    vector basis, those of its scalar basis, which it copies into each
    component), the quadrature weights ``dx`` and the element-wise
    parameters. They are grouped by a 64-bit hash of those bits (each word
    mixed by a multiply and an xorshift, so that no pattern of flipped bits
    cancels in the sum), and the grouping is then checked exactly: a
    collision, however unlikely, returns None (every element is computed).
    """
    ne = basis.nelems
    cols = [basis.dx] + [np.asarray(v, dtype=float)[:, None] for v in per_element.values()]
    vector = isinstance(basis.elem, ElementVector)
    for j in range(0, basis.Nbfun, 2 if vector else 1):
        for f in basis.basis[j]:
            for a in f.astuple:
                if a is not None:
                    a = a[0] if vector else a  # component 0 holds the scalar function
                    cols.append(np.moveaxis(a, -2, 0).reshape(ne, -1))
    A = np.ascontiguousarray(np.concatenate(cols, axis=1))
    bits = A.view(np.uint64)
    mult = np.random.default_rng(20261216).integers(1, 2 ** 63, size=bits.shape[1], dtype=np.uint64)
    with np.errstate(over="ignore"):
        x = bits * (mult | np.uint64(1))
        x ^= x >> np.uint64(29)
        key = x.sum(axis=1, dtype=np.uint64)
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    if first.size > ne // 2 or not np.array_equal(bits, bits[first][inverse]):
        return None
    return first, inverse


def _sub_basis(basis: CellBasis, first: np.ndarray) -> CellBasis:
    """``basis`` restricted to the elements ``first``: its own arrays, sliced (so bitwise
    the same values), for the forms' kernels only."""
    sub = copy.copy(basis)
    sub.basis = [tuple(DiscreteField(*(None if a is None else a[..., first, :] for a in f.astuple))
                       for f in fields) for fields in basis.basis]
    sub.dx = basis.dx[first]
    sub.tind = first if basis.tind is None else basis.tind[first]
    sub.nelems = first.size
    for cached in ("_element_dofs", "_global_coordinates", "_mesh_parameters"):
        sub.__dict__.pop(cached, None)
    return sub


def _triplet_indices(basis: CellBasis) -> tuple[np.ndarray, np.ndarray]:
    """Row and column of each entry of scikit-fem's element data, (j, i, element) order."""
    dofs = basis.element_dofs
    nb = basis.Nbfun
    rows = np.broadcast_to(dofs[None, :, :], (nb, nb, dofs.shape[1])).ravel()
    cols = np.broadcast_to(dofs[:, None, :], (nb, nb, dofs.shape[1])).ravel()
    return rows, cols


def _csr(data, rows, cols, n) -> sp.csr_matrix:
    """As scikit-fem's ``COOData.tocsr`` (zeros dropped, duplicates summed in order)."""
    K = sp.coo_matrix((data, (rows, cols)), shape=(n, n))
    K.eliminate_zeros()
    return K.tocsr()


def stiffness_matrix(mesh, spec: ElementSpec, moduli, width: float, cells=None,
                     basis: CellBasis | None = None) -> sp.csr_matrix:
    """The stiffness of any quadrilateral mesh (or of its cells ``cells``).

    ``moduli`` holds ``C11, C12, C22, G, lam, mu, kappa, d``: numbers, or arrays
    (n_elements, n_quadrature_points) of element-wise values (a
    :class:`fem.constitutive.LayerModuli` works too). The matrix acts on the
    unknowns of ``ElementVector(spec.scalar)``; ``basis`` is that basis if
    already built (on ``cells``).
    """
    if isinstance(moduli, LayerModuli):
        if moduli.antiplane:
            check_core("antiplane", spec.name)
        moduli = moduli.params()
    if basis is None:
        basis = Basis(mesh, ElementVector(spec.scalar), intorder=spec.intorder, elements=cells)
    if spec.enriched is not None:
        local = _condensed_locals(mesh, spec, moduli, width, basis, cells)
        return _from_local(local, basis.element_dofs, basis.N)
    return _stiffness_form(spec).assemble(basis, **_form_params(spec, moduli, width, basis))


def _stiffness_form(spec: ElementSpec):
    return stiffness_bbar if spec.bbar else stiffness


def _form_params(spec: ElementSpec, moduli, width: float, basis) -> dict:
    params = {k: moduli[k] for k in (*MODULI, "d")}
    params["b"] = width
    if spec.bbar:
        params["dx"] = basis.dx
    return params


def _condensed_locals(mesh, spec, moduli, width, basis, cells=None) -> np.ndarray:
    """q4i: the element stiffness matrices on the enriched basis, condensed."""
    params = {k: moduli[k] for k in (*MODULI, "d")}
    enriched = Basis(mesh, ElementVector(spec.enriched), intorder=spec.intorder, elements=cells)
    local = stiffness.elemental(enriched, **params, b=width).tolocal()
    return condense_incompatible(local, basis.Nbfun)


def mass_matrix(mesh, spec: ElementSpec, rho, width: float, cells=None,
                basis: CellBasis | None = None) -> sp.csr_matrix:
    """The consistent mass (``rho`` a number or element-wise values; see
    :func:`stiffness_matrix`)."""
    if basis is None:
        basis = Basis(mesh, ElementVector(spec.scalar), intorder=spec.intorder, elements=cells)
    return mass.assemble(basis, rho=rho, b=width)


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
