"""Direct solves of the symmetric (real or complex) systems of the frequency sweeps.

The dynamic stiffness ``K - omega^2 M`` of a beam or a system, factorised once a
frequency: SuperLU in its symmetric mode (minimum degree on ``A + A^T``,
diagonal pivots) has the fill of a symmetric factorization, a third to a half
of what SuperLU's default (COLAMD, partial pivoting) leaves on these matrices,
and factorises 1.5-3 times faster. Diagonal pivots need an equilibrated matrix
(``D A D`` of unit diagonal, :class:`DynamicStiffness`: HSAPT's unknowns, displacements and a core shear stress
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

__all__ = ["symmetric_solve", "DynamicStiffness", "BACKWARD_ERROR", "real_times"]

#: Largest normwise backward error ``|A x - b| / (|A| |x| + |b|)`` (infinity
#: norms, per column) accepted from the diagonal-pivot factorization.
BACKWARD_ERROR = 1e-12


class DynamicStiffness:
    """``K - omega^2 M`` of a sweep, equilibrated, on one sparsity pattern.

    ``equilibrated(omega)`` gives ``(D A D, d)`` (CSC), ``D = diag(d)``,
    ``d_i = |A_ii|^(-1/2)`` (1 where ``A_ii = 0``): a unit diagonal. Formed on the
    pattern of ``K + M`` by scaling its entries: no sparse products or
    conversions per frequency.

    With ``multipliers = m``, the last m unknowns are Lagrange multipliers of a
    saddle-point matrix (a zero diagonal block): each is scaled instead by the
    inverse of the largest entry of its row among the other unknowns, once those
    are scaled (:class:`pfa.full.FullModel`).
    """

    def __init__(self, K: sp.spmatrix, M: sp.spmatrix, multipliers: int = 0):
        Kc, Mc = sp.coo_matrix(K), sp.coo_matrix(M)
        n = Kc.shape[0]
        # the union of the two patterns, column-major (CSC order)
        keys = np.concatenate([Kc.col.astype(np.int64) * n + Kc.row,
                               Mc.col.astype(np.int64) * n + Mc.row])
        pattern, where = np.unique(keys, return_inverse=True)
        self.K = np.zeros(pattern.size, dtype=np.result_type(Kc.dtype, float))
        self.M = np.zeros(pattern.size, dtype=np.result_type(Mc.dtype, float))
        np.add.at(self.K, where[:Kc.nnz], Kc.data)
        np.add.at(self.M, where[Kc.nnz:], Mc.data)
        self.shape = Kc.shape
        self.cols, self.indices = np.divmod(pattern, n)
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(self.cols, minlength=n))])
        self.diag = np.flatnonzero(self.indices == self.cols)
        self.n_free = n - multipliers
        # the multipliers' rows, in the other unknowns' columns
        self.link = np.flatnonzero((self.indices >= self.n_free) & (self.cols < self.n_free))

    def equilibrated(self, omega: float) -> tuple[sp.csc_matrix, np.ndarray]:
        data = self.K - omega ** 2 * self.M
        a = np.zeros(self.shape[0])
        a[self.indices[self.diag]] = np.abs(data[self.diag])
        d = 1.0 / np.sqrt(np.where(a > 0, a, 1.0))
        if self.n_free < self.shape[0]:
            big = np.zeros(self.shape[0] - self.n_free)
            link = self.link
            np.maximum.at(big, self.indices[link] - self.n_free,
                          np.abs(data[link]) * d[self.cols[link]])
            d[self.n_free:] = 1.0 / big
        scaled = data * d[self.indices] * d[self.cols]
        return sp.csc_matrix((scaled, self.indices, self.indptr), shape=self.shape), d


def real_times(A: sp.spmatrix, X: np.ndarray) -> np.ndarray:
    """``A @ X`` for a real sparse A and a dense X, real or complex (any other A: ``A @ X``).

    scipy multiplies a real sparse matrix into a complex block by converting
    the matrix to complex first, each call; here the real and imaginary parts
    go through the real kernel, at about 0.6 of the time (a 905-unknown HSAPT
    mass matrix into 64 complex vectors: 1.6 against 2.7 ms). A real matrix
    times a complex number is its two real products, so the result is the same
    to the bit.

    Examples
    --------
    >>> A = sp.csr_matrix(np.array([[2.0, 0.0], [1.0, 3.0]]))
    >>> real_times(A, np.array([[1.0 + 1.0j], [2.0 - 1.0j]])).ravel().tolist()
    [(2+2j), (7-2j)]
    """
    X = np.asarray(X)
    if not (sp.issparse(A) and np.iscomplexobj(X)) or np.iscomplexobj(A.data):
        return A @ X
    out = np.empty(X.shape, dtype=np.result_type(X.dtype, A.dtype))
    out.real = A @ np.ascontiguousarray(X.real)
    out.imag = A @ np.ascontiguousarray(X.imag)
    return out


def symmetric_solve(A: sp.spmatrix, B: np.ndarray) -> np.ndarray:
    """``A^-1 B`` for a sparse symmetric A (complex symmetric allowed), best
    equilibrated (:class:`DynamicStiffness`).

    Examples
    --------
    >>> A = sp.csc_matrix(np.array([[4.0, 1.0, 0.0], [1.0, -3.0, 1.0], [0.0, 1.0, 2.0]]))
    >>> x = symmetric_solve(A, np.array([1.0, 2.0, 3.0]))
    >>> bool(np.allclose(A @ x, [1.0, 2.0, 3.0]))
    True
    """
    A = A if getattr(A, "format", None) == "csc" else sp.csc_matrix(A)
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
    norm_A = float(np.bincount(A.indices, np.abs(A.data), minlength=A.shape[0]).max())
    num = np.abs(R).max(axis=0)
    den = norm_A * np.abs(X2).max(axis=0) + np.abs(B2).max(axis=0)
    if not np.all(np.isfinite(num)):
        return np.inf
    return float(np.max(num / np.where(den > 0, den, 1.0)))
