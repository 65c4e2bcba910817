"""The full model: no modal truncation, one sparse dynamic stiffness per frequency.

The beams are the HSAPT model of :mod:`hsapt` itself, discretized by its
p-elements (:class:`hsapt.Mesh`) with nodes at every port, the machines rigid
bodies with dofs (W, theta), each isolator three dofs (its massless ends and
its mass) joined by two springs 2K*. The substructures keep their own dofs;
each interface is a constraint ``r_out x - r_in x = 0`` between the output
point of S_i and the input point of S_{i+1} (each a row of interpolation),
enforced by a Lagrange multiplier mu, which is the interface force (the
force on S_{i+1} at its input is ``+mu``, on S_i at its output ``-mu``):

    [ K - omega^2 M   C^T ] [ x  ]   [ f ]
    [ C               0   ] [ mu ] = [ 0 ].

K is complex symmetric (complex moduli, K* of the isolators), M real; the
core shear-stress unknowns of HSAPT carry no mass and stay in the system (no
condensation, so no approximation). The matrix has one sparsity pattern for
all frequencies; each frequency is one sparse LU solve.

Why the 1D HSAPT model and not the 2D plane model: it has the same
kinematics as the modes of the progressive method, so full minus progressive
is exactly the modal truncation (and nothing else: with every mode of the
same mesh the two agree to 5e-9, ``tests/test_pfa_system.py``); the ports
are points on a skin, which a 1D skin takes exactly while a plane model would
need a contact patch and resolve the local stress concentration; and the
plane FE package was not available to this package when it was written.
(It is now: :mod:`pfa.full_fem` couples the plane FE beams, on contact
patches, through :func:`assemble_blocks` and :func:`full_response` of this
module.)

The dissipated power of each substructure is ``(omega/2) Im(x^H K x)`` over its
own dofs (``x^H K x`` has imaginary part ``x^H Im(K) x``: K's real and
imaginary parts are real symmetric), independent of the port powers, so the
power balance is a check.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from sandwich.linsolve import DynamicStiffness, symmetric_solve
from sandwich.nodes import divided
from sandwich.systems import BeamStage, IsolatorSet, MachineSet, System
from hsapt import Mesh, Section

from .isolators import isolator_matrices
from .machines import machine_matrices
from .response import ChainResponse

__all__ = ["FullModel", "Block", "build_full_model", "assemble_blocks", "lumped_block",
           "full_response", "beam_mesh", "mesh_block", "receptances",
           "DEFAULT_ELEMENTS", "DEFAULT_DEGREE"]

#: Default discretization of each beam: at least this many elements over the
#: span (more where ports cut it), of this degree in the deflections.
DEFAULT_ELEMENTS = 12
DEFAULT_DEGREE = 10


@dataclass(frozen=True)
class Block:
    """One substructure's own matrices and port rows in the full model."""

    K: sp.csr_matrix
    M: sp.csr_matrix
    rows_in: sp.csr_matrix
    rows_out: sp.csr_matrix

    @property
    def n_dofs(self) -> int:
        return self.K.shape[0]


@dataclass(frozen=True)
class FullModel:
    """The assembled full model of a system (frequency independent parts)."""

    blocks: list
    offsets: np.ndarray
    K: sp.csc_matrix          # saddle-point matrix with K and C (pattern shared with M)
    M: sp.csc_matrix
    n_dofs: int
    n_constraints: int
    f_ext: np.ndarray         # external load on the dofs
    discretization: dict

    def solve(self, omega: float) -> np.ndarray:
        """[x; mu] at one angular frequency.

        The unknowns (m, rad, Pa of core shear stress, N of interface force)
        differ by many orders of magnitude, so the matrix is equilibrated
        symmetrically first, ``D A D`` with ``D_ii = |A_ii|^(-1/2)`` on the dofs
        (``A = K - omega^2 M``) and, on the multipliers, the inverse of the
        largest entry of their scaled constraint row.
        """
        As, d = self.equilibrated(omega)
        rhs = np.concatenate([self.f_ext, np.zeros(self.n_constraints)]) * d
        return d * symmetric_solve(As, rhs)

    def equilibrated(self, omega: float) -> tuple[sp.csc_matrix, np.ndarray]:
        """``(D A D, d)``, ``A = K - omega^2 M``, ``D = diag(d)``: :meth:`solve`'s
        scaling, formed on the matrix's pattern (no sparse products a frequency:
        :class:`sandwich.linsolve.DynamicStiffness` with the multipliers' rule)."""
        return self._dynamic.equilibrated(omega)

    @functools.cached_property
    def _dynamic(self) -> DynamicStiffness:
        return DynamicStiffness(self.K, self.M, multipliers=self.n_constraints)


def beam_mesh(stage: BeamStage, elements: int = DEFAULT_ELEMENTS,
              degree: int = DEFAULT_DEGREE) -> Mesh:
    """A mesh of the beam with a node at every port.

    The ports and ends cut the span into intervals; each is divided into
    equal elements no longer than ``L / elements``.
    """
    L = stage.beam.length
    pts = [0.0, L, *stage.inputs.x, *(stage.outputs.x if stage.outputs else ())]
    cuts = np.unique(np.round(np.asarray(pts) / L, 12)) * L
    return Mesh(divided(cuts, L / elements), degree, degree - 1)


def _beam_block(stage: BeamStage, elements: int, degree: int) -> tuple[Block, dict]:
    return mesh_block(stage, beam_mesh(stage, elements, degree))


def mesh_block(stage: BeamStage, mesh: Mesh, matrices=None) -> tuple[Block, dict]:
    """A beam stage's free-dof matrices and port rows on a given HSAPT mesh (``matrices``:
    its ``(K, M)`` on every dof, when assembled already)."""
    K, M = matrices if matrices is not None else mesh.assemble(Section.of(stage.beam))
    fixed = mesh.fixed_dofs(*stage.edges)
    free = np.setdiff1d(np.arange(mesh.n_dofs), fixed)
    K = K.tocsr()[free][:, free].astype(complex)
    M = M.tocsr()[free][:, free]
    rows_in = mesh.interpolation(stage.inputs.field, np.asarray(stage.inputs.x))[:, free]
    if stage.outputs is None:
        rows_out = sp.csr_matrix((0, free.size))
    else:
        rows_out = mesh.interpolation(stage.outputs.field, np.asarray(stage.outputs.x))[:, free]
    info = {"elements": mesh.n_elements, "degree_w": mesh.p, "degree_u_tau": mesh.q,
            "dofs": int(free.size)}
    return Block(K.tocsr(), M.tocsr(), rows_in.tocsr(), rows_out.tocsr()), info


def receptances(K: sp.spmatrix, M: sp.spmatrix, R: sp.spmatrix, frequency_hz,
                deflate: np.ndarray | None = None) -> np.ndarray:
    """``R (K - omega^2 M)^-1 R^T`` at each frequency, (F, P, P): the receptance between
    the P port rows of ``R`` (deflections) of a structure with free dofs K, M.

    Each frequency is one sparse solve of the equilibrated matrix
    (:class:`sandwich.linsolve.DynamicStiffness`): unscaled, HSAPT's condition number
    is about 1e22 (Pa of core shear stress against m of deflection). ``deflate``: the
    structure's rigid-body modes (M-orthonormal), taken out of the load and of the
    solution: the receptance of its elastic motion alone, whose solve near
    ``omega = 0`` would otherwise carry round-off amplified by ``1 / omega^2`` in their
    directions.
    """
    R = sp.csr_matrix(R)
    B = R.T.toarray().astype(complex)
    if deflate is not None and deflate.shape[1]:
        B -= M @ (deflate @ (deflate.T @ B))
    else:
        deflate = None
    f = np.atleast_1d(np.asarray(frequency_hz, float))
    out = np.empty((f.size, R.shape[0], R.shape[0]), complex)
    Z = DynamicStiffness(K, M)
    for k, w in enumerate(2 * np.pi * f):
        As, d = Z.equilibrated(w)
        X = d[:, None] * symmetric_solve(As, d[:, None] * B)
        if deflate is not None:
            X -= deflate @ (deflate.T @ (M @ X))
        out[k] = R @ X
    return out


def build_full_model(system: System, *, elements: int = DEFAULT_ELEMENTS,
                     degree: int = DEFAULT_DEGREE) -> FullModel:
    """Assemble the full model of a system."""
    blocks, disc = [], {}
    for stage in system.stages:
        if isinstance(stage, BeamStage):
            b, info = _beam_block(stage, elements, degree)
            blocks.append(b)
            disc[stage.name] = info
        else:
            blocks.append(lumped_block(stage))
    return assemble_blocks(system, blocks, disc)


def lumped_block(stage) -> Block:
    """The block of a machine or isolator stage (rigid bodies; spring-mass-spring)."""
    if isinstance(stage, MachineSet):
        K, M, ri, ro = machine_matrices(stage)
        return Block(K.astype(complex), M, ri, ro)
    if isinstance(stage, IsolatorSet):
        return Block(*isolator_matrices(stage))
    raise TypeError(f"not a lumped stage: {stage!r}")


def assemble_blocks(system: System, blocks: list, discretization: dict) -> FullModel:
    """Couple the substructures' blocks (one per stage, in chain order) by the
    interface constraints and Lagrange multipliers of the full model. Any
    discretization of a beam serves (the HSAPT one here, the plane FE one of
    :mod:`pfa.full_fem`), as long as each block gives its own K, M and port rows."""
    disc = discretization
    offsets = np.cumsum([0] + [b.n_dofs for b in blocks])
    n = int(offsets[-1])

    def place(rows: sp.csr_matrix, i: int) -> sp.csr_matrix:
        return sp.hstack([sp.csr_matrix((rows.shape[0], int(offsets[i]))), rows,
                          sp.csr_matrix((rows.shape[0], n - int(offsets[i + 1])))]).tocsr()

    C_rows = []
    for i, b in enumerate(blocks):
        if b.rows_out.shape[0] == 0:
            continue
        c = place(b.rows_out, i)
        if i + 1 < len(blocks):
            c = c - place(blocks[i + 1].rows_in, i + 1)
        C_rows.append(c)
    C = sp.vstack(C_rows).tocoo() if C_rows else sp.coo_matrix((0, n))
    Kg = sp.block_diag([b.K for b in blocks]).tocoo()
    Mg = sp.block_diag([b.M for b in blocks]).tocoo()
    nc = C.shape[0]
    rows = np.concatenate([Kg.row, Mg.row, n + C.row, C.col])
    cols = np.concatenate([Kg.col, Mg.col, C.col, n + C.row])
    zk, zm, zc = np.zeros(Kg.nnz), np.zeros(Mg.nnz), np.zeros(C.nnz)
    dK = np.concatenate([Kg.data.astype(complex), zm, C.data, C.data])
    dM = np.concatenate([zk, Mg.data, zc, zc])
    shape = (n + nc, n + nc)
    AK = sp.csc_matrix((dK, (rows, cols)), shape=shape)
    AM = sp.csc_matrix((dM, (rows, cols)), shape=shape)
    AK.sort_indices()
    AM.sort_indices()
    if not (np.array_equal(AK.indptr, AM.indptr) and np.array_equal(AK.indices, AM.indices)):
        raise RuntimeError("stiffness and mass patterns differ")  # pragma: no cover
    f_ext = np.asarray(place(blocks[0].rows_in, 0).T @ system.excitation.vector()).ravel()
    return FullModel(blocks, offsets, AK, AM, n, nc, f_ext.astype(complex), disc)


def full_response(system: System, omega: np.ndarray, *, elements: int = DEFAULT_ELEMENTS,
                  degree: int = DEFAULT_DEGREE, model: FullModel | None = None
                  ) -> tuple[ChainResponse, list[np.ndarray], dict]:
    """Port forces and velocities, and each stage's dissipated power, by the full model.

    Returns
    -------
    response : ChainResponse
    dissipated : list of ndarray (F,) [W], one per stage: ``(omega/2) Im(x^H K x)``.
    discretization : dict
    """
    model = model or build_full_model(system, elements=elements, degree=degree)
    omega = np.asarray(omega, float)
    F = omega.size
    blocks, off, n = model.blocks, model.offsets, model.n_dofs
    f_in = [np.zeros((F, b.rows_in.shape[0]), complex) for b in blocks]
    v_in = [np.zeros_like(a) for a in f_in]
    f_out = [np.zeros((F, b.rows_out.shape[0]), complex) for b in blocks]
    v_out = [np.zeros_like(a) for a in f_out]
    diss = [np.zeros(F) for _ in blocks]
    f_in[0][:] = system.excitation.vector()
    for k, w in enumerate(omega):
        sol = model.solve(w)
        x, mu = sol[:n], sol[n:]
        c = 0
        for i, b in enumerate(blocks):
            xi = x[off[i]:off[i + 1]]
            v_in[i][k] = 1j * w * (b.rows_in @ xi)
            q = b.rows_out.shape[0]
            if q:
                v_out[i][k] = 1j * w * (b.rows_out @ xi)
                f_out[i][k] = -mu[c:c + q]
                if i + 1 < len(blocks):
                    f_in[i + 1][k] = mu[c:c + q]
                c += q
            diss[i][k] = 0.5 * w * np.imag(np.vdot(xi, b.K @ xi))
    return ChainResponse(f_in, v_in, f_out, v_out), diss, model.discretization
