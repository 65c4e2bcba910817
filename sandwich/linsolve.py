"""Direct solves of the symmetric (real or complex) systems of the frequency sweeps.

The dynamic stiffness ``K - omega^2 M`` of a beam or a system, factorised once a
frequency: SuperLU in its symmetric mode (minimum degree on ``A + A^T``,
diagonal pivots) has the fill of a symmetric factorization, a third to a half
of what SuperLU's default (COLAMD, partial pivoting) leaves on these matrices,
and factorises 1.5-3 times faster. Diagonal pivots need an equilibrated matrix
(:func:`equilibrate`: HSAPT's unknowns, displacements and a core shear stress
in Pa, differ by many orders of magnitude; unscaled its ``K - omega^2 M`` has a
condition number of 1e22, equilibrated of about 3e4), and a small pivot, near
a resonance of an indefinite matrix, could still lose accuracy: each solve's
backward error is checked, and a solve that fails it is repeated with partial
pivoting.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["equilibrate", "symmetric_solve", "BACKWARD_ERROR"]

#: Largest normwise backward error ``|A x - b| / (|A| |x| + |b|)`` (infinity
#: norms, per column) accepted from the diagonal-pivot factorization.
BACKWARD_ERROR = 1e-12


def equilibrate(A: sp.spmatrix) -> np.ndarray:
    """``d`` with ``D A D`` (``D = diag(d)``) of unit diagonal where A's is nonzero:
    ``d_i = |A_ii|^(-1/2)``, 1 on a zero diagonal entry."""
    diag = np.abs(A.diagonal())
    return 1.0 / np.sqrt(np.where(diag > 0, diag, 1.0))


def symmetric_solve(A: sp.spmatrix, B: np.ndarray) -> np.ndarray:
    """``A^-1 B`` for a sparse symmetric A (complex symmetric allowed), best
    equilibrated (:func:`equilibrate`).

    Examples
    --------
    >>> A = sp.csc_matrix(np.array([[4.0, 1.0, 0.0], [1.0, -3.0, 1.0], [0.0, 1.0, 2.0]]))
    >>> x = symmetric_solve(A, np.array([1.0, 2.0, 3.0]))
    >>> bool(np.allclose(A @ x, [1.0, 2.0, 3.0]))
    True
    """
    A = sp.csc_matrix(A)
    B = np.asarray(B)
    dtype = np.result_type(A.dtype, B.dtype)
    try:
        lu = spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        X = lu.solve(B.astype(dtype))
        if _backward_error(A, X, B) <= BACKWARD_ERROR:
            return X
    except RuntimeError:  # an exactly singular diagonal pivot
        pass
    return spla.splu(A).solve(B.astype(dtype))


def _backward_error(A, X, B) -> float:
    X2 = X.reshape(X.shape[0], -1)
    B2 = B.reshape(B.shape[0], -1)
    R = A @ X2 - B2
    norm_A = float(abs(A).sum(axis=1).max())
    num = np.abs(R).max(axis=0)
    den = norm_A * np.abs(X2).max(axis=0) + np.abs(B2).max(axis=0)
    if not np.all(np.isfinite(num)):
        return np.inf
    return float(np.max(num / np.where(den > 0, den, 1.0)))
