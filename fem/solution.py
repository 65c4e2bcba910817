"""The modes of one beam by the plane FE model, and its skin mode shapes.

The skin shapes are the displacements of the skins' **mid-lines**
(``y = d_b / 2`` and ``y = d_b + c + d_t / 2``), the lines whose motion
HSAPT's ``u_t, u_b, w_t, w_b`` describe, interpolated with the element basis
(exact for the element field, wherever the line falls inside the elements).
The paper's deflection is positive downwards: ``w = -u_y``; ``u = u_x``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from sandwich.modal import ModalSolution, SkinShapes
from sandwich.model import Beam

from .assembly import FeMatrices

__all__ = ["FemSolution", "line_interpolation"]


@dataclass
class FemSolution(ModalSolution):
    """Modes of one beam by the plane FE model.

    Attributes (besides those of :class:`sandwich.modal.ModalSolution`)
    ----------------------------------------------------------------
    matrices : FeMatrices
        The mesh, the basis and the layer matrices the modes come from.
    vectors : ndarray (n_dofs, n_modes)
        Mode shapes over all unknowns of ``matrices.basis`` (held ones zero),
        ``x^T M x = 1`` with the unconjugated transpose.
    """

    beam: Beam
    edges: tuple[str, str]
    eigenvalues: np.ndarray
    labels: list[str]
    discretization: dict
    matrices: FeMatrices
    vectors: np.ndarray
    model: str = "fem"

    @property
    def smesh(self):
        return self.matrices.smesh

    def displacement(self, x: np.ndarray, y: float) -> tuple[np.ndarray, np.ndarray]:
        """(u_x, u_y) of every mode at the points (x_i, y): arrays (n_modes, len(x))."""
        x = np.atleast_1d(np.asarray(x, float))
        key = (x.tobytes(), float(y))
        cache = self.__dict__.setdefault("_interpolation", {})
        if key not in cache:
            if len(cache) >= 4:  # a few lines (both skins at the last points) are enough
                cache.clear()
            cache[key] = line_interpolation(self.matrices, x, y)
        Px, Py = cache[key]
        return np.asarray((Px @ self.vectors).T), np.asarray((Py @ self.vectors).T)

    def skin_shapes(self, x: np.ndarray) -> SkinShapes:
        x = np.atleast_1d(np.asarray(x, dtype=float))
        ut, vt = self.displacement(x, self.smesh.skin_midline("top"))
        ub, vb = self.displacement(x, self.smesh.skin_midline("bottom"))
        return SkinShapes(x, -vt, -vb, ut, ub)


def line_interpolation(lm: FeMatrices, x: np.ndarray, y: float) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Sparse matrices giving u_x and u_y at the points (x_i, y) from a dof vector."""
    basis = lm.basis
    cells = lm.smesh.locate(x, y)
    pts = np.vstack([x, np.full_like(x, y)])[:, :, None]
    X = basis.mapping.invF(pts, tind=cells)
    rows, cols, vals = [], [], []
    for j in range(basis.Nbfun):
        phi = np.asarray(basis.elem.gbasis(basis.mapping, X, j, tind=cells)[0])[:, :, 0]
        rows.append(np.arange(x.size))
        cols.append(basis.element_dofs[j, cells])
        vals.append(phi)
    rows, cols, vals = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals, axis=1)
    shape = (x.size, basis.N)
    return (sp.csr_matrix((vals[0], (rows, cols)), shape=shape),
            sp.csr_matrix((vals[1], (rows, cols)), shape=shape))
