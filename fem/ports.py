"""Port dynamics of a plane FE beam: isolators attached over contact patches.

A plane (2D) model cannot take a point force on a skin: the displacement
under a concentrated load on an elastic half-plane diverges logarithmically,
so the "point mobility" of a plane model does not converge under mesh
refinement. Each port is therefore a **contact patch** on the *outer* face of
a skin (the top face of the top skin, ``y = d_b + c + d_t``, or the bottom
face of the bottom skin, ``y = 0``): the segment ``|x - x_p| <= a / 2`` of
footprint ``a`` along the span, over the whole width b (clipped to the beam
where it would overhang an end).

**Force.** The port force F (vertical, positive downwards as in
:mod:`pfa`) is a uniform traction ``t_y = -F / (a b)`` over the footprint.
Its consistent nodal load is the virtual work ``int t . v dA`` over the
patch, ``f_i = -(F / a) int_patch N_i^y(x, y_s) dx`` (the width b cancels).

**Velocity.** The port deflection is the patch average of ``w = -u_y`` with
the same weight, ``w_p = -(1/a) int_patch u_y(x, y_s) dx = r . u``. So the
load vector is ``r^T F`` and the port receptance ``r (K - omega^2 M)^-1 r^T``:
the port mobility matrix is symmetric (reciprocity) by construction, and
``1/2 Re(F^* v_p)`` is exactly the power the traction puts into the body.

The integrals are exact: each patch is cut at the element edges it crosses
and integrated by 3-point Gauss-Legendre per piece (the q9 trace on a face is
quadratic, the bilinear one linear). :func:`port_x_nodes` builds the columns
of nodes so that every patch edge is a node (the traction jumps there).

**Fast frequency path.** :meth:`FeBeam.reduce` projects a beam on a rational
Krylov space until the reduced solution's backward error is below a
tolerance over the whole frequency range (:mod:`fem.reduction`:
:func:`reduce_beam`, :class:`ReducedBeam`).

Examples
--------
>>> from sandwich.model import Beam, Layer, Material
>>> from sandwich.systems import BeamStage, Ports
>>> skin = Material("glass_ceramic", E=36e9, nu=0.3, rho=4400.0)
>>> foam = Material("pvc_lossy", E=50e6, nu=0.25, rho=52.06, G=20e6, eta=0.05)
>>> base = Beam("base", 0.3, 0.03, Layer(skin, 1e-3), Layer(foam, 0.02), Layer(skin, 1e-3))
>>> st = BeamStage("base", base, ("clamped", "clamped"), Ports("top", (0.075, 0.15, 0.225)),
...                patch=0.01)   # the Section 4 base
>>> fb = fe_beam(st, nx=60, ny_core=4)
>>> fb.rows_in.shape[0], round(float(-fb.rows_in.sum(axis=1).max()), 12)   # weights sum to 1
(3, 1.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from sandwich.nodes import divided
from sandwich.systems import BeamStage

from .assembly import FeMatrices, assemble
from .edges import admissible_rigid_modes, held_dofs, rigid_motions
from .mesh import SandwichMesh
from .reduction import ReducedBeam, reduce_beam
from .solution import line_interpolation

__all__ = ["DEFAULT_PATCH", "FeBeam", "fe_beam", "ReducedBeam", "reduce_beam", "patch_rows", "port_x_nodes", "patch_extent"]

#: Default contact footprint along the span [m]. 10 mm: a small elastomeric
#: mount's foot, a third of the beam width (30 mm in Section 4) and half the
#: core depth (20 mm), so that the load spreads through the 1 mm skin over a
#: length comparable to the core depth, like a real mount, while the patch
#: stays short against the flexural wavelengths of interest (the first elastic
#: modes of the Section 4 beams have wavelengths of the order of the 300 mm
#: span). :func:`pfa.full_fem.patch_study` shows how the powers depend on it.
DEFAULT_PATCH = 0.010

_GAUSS3 = np.polynomial.legendre.leggauss(3)


def patch_extent(x: float, patch: float, length: float) -> tuple[float, float]:
    """The footprint ``[x - a/2, x + a/2]`` clipped to ``[0, L]`` [m]."""
    if not patch > 0:
        raise ValueError(f"the contact patch must have a positive length, got {patch!r}")
    lo, hi = max(0.0, x - 0.5 * patch), min(length, x + 0.5 * patch)
    if not hi > lo:  # pragma: no cover (ports lie on the beam)
        raise ValueError(f"a patch at x = {x:g} m lies off the beam")
    return lo, hi


def port_x_nodes(length: float, centres, patch: float, hmax: float) -> np.ndarray:
    """Columns of nodes along the span with a node at both edges of every patch.

    The ends and the patch edges cut ``[0, L]`` into intervals; each is divided
    into equal elements no longer than ``hmax`` (as :func:`pfa.full.beam_mesh`
    does for the HSAPT model's ports).
    """
    cuts = [0.0, length]
    for x in centres:
        cuts.extend(patch_extent(float(x), patch, length))
    cuts = np.unique(np.round(np.asarray(cuts) / length, 12)) * length
    return divided(cuts, hmax)


def patch_rows(lm: FeMatrices, skin: str, centres, patch: float) -> sp.csr_matrix:
    """Rows ``r_p`` (one per port) of the patch-averaged deflection ``w = -u_y``.

    ``r_p . u = -(1/a_p) int_{patch p} u_y(x, y_s) dx`` on the outer face
    ``y_s`` of ``skin``; ``r_p^T F`` is the consistent load of the force F
    (positive downwards) spread uniformly over the patch. Exact for the
    element basis (Gauss-Legendre on every piece of the patch between nodes).
    """
    sm = lm.smesh
    y_s = float(sm.interfaces[3] if skin == "top" else sm.interfaces[0])
    xg, wg = _GAUSS3
    pts, wts, rows = [], [], []
    for p, x in enumerate(centres):
        lo, hi = patch_extent(float(x), patch, sm.beam.length)
        inner = sm.x_nodes[(sm.x_nodes > lo) & (sm.x_nodes < hi)]
        cuts = np.concatenate([[lo], inner, [hi]])
        a, b = cuts[:-1, None], cuts[1:, None]
        pts.append((0.5 * (a + b) + 0.5 * (b - a) * xg).ravel())
        wts.append((0.5 * (b - a) * wg).ravel() / (hi - lo))
        rows.append(np.full(pts[-1].size, p))
    pts, wts, rows = map(np.concatenate, (pts, wts, rows))
    _, Py = line_interpolation(lm, pts, y_s)
    W = sp.csr_matrix((-wts, (rows, np.arange(pts.size))), shape=(len(centres), pts.size))
    return (W @ Py).tocsr()


@dataclass(frozen=True)
class FeBeam:
    """A plane FE beam with patch ports, on the unknowns its edges leave free.

    Attributes
    ----------
    stage : BeamStage
    matrices : FeMatrices
    free : ndarray of int
        The unknowns of ``matrices.basis`` not held by the edge conditions.
    K : csr_matrix (n, n), complex
        ``K[moduli] + i K[eta moduli]`` on the free unknowns.
    M : csr_matrix (n, n)
        Consistent mass.
    rows_in, rows_out : csr_matrix (p, n), (q, n)
        Patch-averaged deflection rows of the input and output ports.
    rigid : ndarray (n, r)
        The rigid-body modes the edges admit, mass-orthonormal (``K rigid = 0``).
    patch : float
        The footprint [m].
    """

    stage: BeamStage
    matrices: FeMatrices
    free: np.ndarray
    K: sp.csr_matrix
    M: sp.csr_matrix
    rows_in: sp.csr_matrix
    rows_out: sp.csr_matrix
    rigid: np.ndarray
    patch: float

    @property
    def n_dofs(self) -> int:
        return self.K.shape[0]

    @property
    def rows(self) -> sp.csr_matrix:
        """All port rows, inputs then outputs, (p + q, n)."""
        return sp.vstack([self.rows_in, self.rows_out]).tocsr()

    def info(self) -> dict:
        """The discretization, JSON-ready."""
        sm = self.matrices.smesh
        h = np.diff(sm.x_nodes)
        return {"method": "plane finite elements (scikit-fem), contact patches",
                "element": self.matrices.spec.name, "plane": self.matrices.plane,
                "core": self.matrices.core, "nx": sm.nx, "ny_skin": sm.ny_skin,
                "ny_core": sm.ny_core, "h_max_m": float(h.max()), "h_min_m": float(h.min()),
                "dofs": int(self.n_dofs), "patch_m": float(self.patch)}

    def dynamic_stiffness(self, omega: float) -> sp.csc_matrix:
        """``K - omega^2 M`` (complex, CSC)."""
        return (self.K - omega ** 2 * self.M).tocsc()

    def solve(self, omega: float, loads: np.ndarray) -> np.ndarray:
        """``(K - omega^2 M)^-1 loads`` by one sparse LU, (n, m).

        A free beam's matrix is nearly singular at low frequency (its rigid
        modes have ``lambda = 0``), so the rigid part is taken in closed form,
        ``Phi_r Phi_r^T f / (-omega^2)``, and the elastic part as
        ``P A^-1 P^T f`` with ``P = I - Phi_r Phi_r^T M``: exact (the rigid
        modes are M-orthonormal and ``K Phi_r = 0``), and the round-off that
        the LU leaves along the nearly singular directions is projected out.
        """
        f = np.asarray(loads, complex).reshape(self.n_dofs, -1)
        lu = spla.splu(self.dynamic_stiffness(omega))
        if not self.rigid.shape[1]:
            return lu.solve(f)
        Pr = self.rigid
        MPr = self.M @ Pr
        c = Pr.T @ f
        xe = lu.solve(f - MPr @ c)
        xe = xe - Pr @ (MPr.T @ xe)
        return xe + Pr @ c / (-omega ** 2)

    def receptance(self, omega) -> np.ndarray:
        """Port receptance ``R (K - omega^2 M)^-1 R^T`` by one sparse LU per
        frequency (the reference the fast paths are checked against), (F, P, P)."""
        omega = np.atleast_1d(np.asarray(omega, float))
        R = self.rows
        B = R.T.toarray().astype(complex)
        out = np.empty((omega.size, R.shape[0], R.shape[0]), complex)
        for k, w in enumerate(omega):
            out[k] = R @ self.solve(w, B)
        return out

    def reduce(self, fmin: float, fmax: float, *, tol: float = 1e-12, max_points: int = 60,
               candidates: int = 400) -> "ReducedBeam":
        """A Krylov (multi-point moment-matching) reduced model of the ports, see
        :func:`reduce_beam`."""
        return reduce_beam(self, fmin, fmax, tol=tol, max_points=max_points,
                           candidates=candidates)

    def mobility(self, omega) -> np.ndarray:
        """Port mobility ``i omega`` times :meth:`receptance`, (F, P, P)."""
        omega = np.atleast_1d(np.asarray(omega, float))
        return 1j * omega[:, None, None] * self.receptance(omega)


def fe_beam(stage: BeamStage, *, element: str = "q9", plane: str = "stress", nx: int = 60,
            ny_skin: int = 1, ny_core: int = 4, patch: float = DEFAULT_PATCH,
            core: str = "plane") -> FeBeam:
    """The plane FE model of a beam stage with its ports on contact patches.

    Parameters
    ----------
    stage : BeamStage
        Beam, edges and the port positions (their skins and x).
    element, plane, core : str
        As for :func:`fem.solve` (plane stress by default here: a beam of
        width 30 mm under a mount is closer to free faces than to a slice of
        a wide plate).
    nx : int
        Elements along the span *at least*: the element length is at most
        ``L / nx``; patch edges add nodes (:func:`port_x_nodes`).
    ny_skin, ny_core : int
        Element layers through each skin and the core.
    patch : float
        Contact footprint along the span [m] (:data:`DEFAULT_PATCH`).

    Returns
    -------
    FeBeam
    """
    beam = stage.beam
    centres = list(stage.inputs.x) + (list(stage.outputs.x) if stage.outputs else [])
    x_nodes = port_x_nodes(beam.length, centres, patch, beam.length / nx)
    smesh = SandwichMesh.with_x_nodes(beam, x_nodes, ny_skin, ny_core)
    lm = assemble(smesh, element, plane, core=core)
    K, M = lm.total_stiffness().astype(complex), lm.total_mass()
    held = held_dofs(lm, tuple(stage.edges))
    free = np.setdiff1d(np.arange(K.shape[0]), held)
    rigid, _ = admissible_rigid_modes(rigid_motions(lm), held, M)
    K = K.tocsr()[free][:, free].tocsr()
    M = M.tocsr()[free][:, free].tocsr()
    rin = patch_rows(lm, stage.inputs.skin, stage.inputs.x, patch)[:, free]
    if stage.outputs is None:
        rout = sp.csr_matrix((0, free.size))
    else:
        rout = patch_rows(lm, stage.outputs.skin, stage.outputs.x, patch)[:, free]
    return FeBeam(stage, lm, free, K, M, rin.tocsr(), rout.tocsr(), rigid[free], float(patch))
