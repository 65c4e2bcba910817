"""The lowest modes of ``K x = lambda M x`` by sparse shift-invert.

K is real symmetric, or complex symmetric when a layer is lossy
(``K = sum (1 + i eta_l) K_l``); M is real symmetric positive definite on the
free unknowns. With a shift ``sigma < 0`` below the spectrum, the operator

    OP = P (K - sigma M)^-1 M,      P = I - R R^T M,

(R the rigid-body modes, M-orthonormal, deflated by P) has the wanted modes as
its dominant eigenvectors: ``theta = 1 / (lambda - sigma)``. We grow a block
Krylov space of OP, orthonormal in the M inner product (two passes of block
Gram-Schmidt and a Cholesky QR, all BLAS-3), and extract Ritz pairs of the
original pencil from it by Rayleigh-Ritz: ``V^H K V y = theta y`` (Hermitian
when K is real). The space grows until the k wanted pairs have relative
residuals ``||K x - lambda M x|| / (|lambda| ||M x||)`` below ``tol`` (beyond what
rounding in the product K x alone leaves).
For a complex symmetric K each eigenvalue is finally refined by the
stationary bilinear Rayleigh quotient ``x^T K x / x^T M x``.

This is the method ARPACK implements (implicitly restarted Lanczos/Arnoldi on
the same operator), organised in blocks: each step factorizes nothing and
solves p right-hand sides at once, and the orthogonalization is matrix-matrix
work instead of ARPACK's matrix-vector work, which dominates ARPACK's time on
meshes of some ten thousand unknowns and more.

``K - sigma M`` is factorized once: a real one by a banded Cholesky (LAPACK
``pbtrf``) when the unknowns ordered along the span give a narrow band, else
by SuperLU; a complex one by SuperLU.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["lowest_modes", "factorize", "BandedCholesky"]

#: Largest ``n kd^2`` (flops of a banded Cholesky) before SuperLU is used instead.
BANDED_FLOP_LIMIT = 2.5e9


class BandedCholesky:
    """Cholesky factor of a sparse symmetric positive definite matrix in band form.

    Parameters
    ----------
    A : sparse (n, n)
        Real symmetric positive definite.
    order : ndarray of int, optional
        A permutation of the unknowns that makes the band narrow.
    """

    def __init__(self, A: sp.spmatrix, order: np.ndarray | None = None):
        n = A.shape[0]
        self.order = np.arange(n) if order is None else np.asarray(order)
        Ap = A[self.order][:, self.order].tocoo() if order is not None else A.tocoo()
        upper = Ap.row <= Ap.col
        r, c, v = Ap.row[upper], Ap.col[upper], Ap.data[upper]
        kd = int(np.max(c - r)) if r.size else 0
        ab = np.zeros((kd + 1, n))
        ab[kd + r - c, c] = v
        self.factor = sla.cholesky_banded(ab, lower=False, overwrite_ab=True, check_finite=False)
        self.bandwidth = kd

    def solve(self, B: np.ndarray) -> np.ndarray:
        X = np.empty_like(B)
        X[self.order] = sla.cho_solve_banded((self.factor, False), B[self.order],
                                             check_finite=False)
        return X


class _SuperLU:
    def __init__(self, A: sp.spmatrix):
        self.lu = spla.splu(A.tocsc(), permc_spec="MMD_AT_PLUS_A")

    def solve(self, B: np.ndarray) -> np.ndarray:
        return self.lu.solve(B)


def bandwidth(A: sp.spmatrix, order: np.ndarray | None = None) -> int:
    """Half bandwidth of A with its unknowns permuted by ``order``."""
    A = A.tocoo()
    if order is None:
        return int(np.max(np.abs(A.row - A.col))) if A.nnz else 0
    inv = np.empty_like(order)
    inv[order] = np.arange(order.size)
    return int(np.max(np.abs(inv[A.row] - inv[A.col]))) if A.nnz else 0


def factorize(A: sp.spmatrix, order: np.ndarray | None = None):
    """A factorization of A with a ``solve(B)`` method for blocks of right-hand sides.

    A banded Cholesky (unknowns permuted by ``order``) when A is real and the
    band is narrow enough, else SuperLU.
    """
    if not np.iscomplexobj(A.data):
        kd = bandwidth(A, order)
        if A.shape[0] * kd ** 2 <= BANDED_FLOP_LIMIT:
            try:
                return BandedCholesky(A, order)
            except np.linalg.LinAlgError:  # not positive definite: let LU decide
                pass
    return _SuperLU(A)


def lowest_modes(K: sp.spmatrix, M: sp.spmatrix, k: int, *, sigma: float,
                 deflate: np.ndarray | None = None, order: np.ndarray | None = None,
                 tol: float = 1e-7, block: int | None = None,
                 max_dim: int | None = None, seed: int = 0, steady_tol: float = 1e-11) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` lowest eigenpairs of ``K x = lambda M x`` outside span(deflate).

    Parameters
    ----------
    K, M : sparse (n, n)
    k : int
    sigma : float
        A negative shift (a small fraction of the first eigenvalue).
    deflate : ndarray (n, r), optional
        Exact eigenvectors of eigenvalue zero (rigid-body modes), M-orthonormal.
    order : ndarray of int, optional
        A band-narrowing permutation of the unknowns (see :func:`factorize`).
    tol : float
        Relative residual at which a Ritz pair is accepted (its eigenvalue is
        then accurate to about ``tol^2`` relative, times lambda over its gap).
    block : int, optional
        Block size; default ``max(4, ceil(k / 4))``.
    max_dim : int, optional
        Largest dimension of the search space; default ``max(6 k, 60)``.

    Returns
    -------
    lam : ndarray (k,) complex
        Ascending real part.
    X : ndarray (n, k)
        Eigenvectors (not normalised), real when K is real.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> n = 200; h = 1.0 / (n + 1)
    >>> K = sp.diags([-1, 2, -1], [-1, 0, 1], shape=(n, n)) / h**2
    >>> lam, X = lowest_modes(K, sp.identity(n), 3, sigma=-1.0)
    >>> np.round(np.sqrt(lam.real) / np.pi, 4)
    array([1., 2., 3.])
    """
    n = K.shape[0]
    if not sigma < 0:
        raise ValueError("the shift must be negative")
    if not 1 <= k < n:
        raise ValueError(f"cannot find {k} modes of a pencil of size {n}")
    is_complex = np.iscomplexobj(K.data)
    dtype = complex if is_complex else float
    K = K.tocsr()
    M = M.tocsr()
    F = factorize((K - sigma * M).tocsc(), order)
    absK = abs(K)
    R = None if deflate is None or deflate.shape[1] == 0 else np.asarray(deflate, dtype=float)
    MR = M @ R if R is not None else None

    def deflated(Y):
        return Y if R is None else Y - R @ (MR.T @ Y)

    p = block or max(4, -(-k // 4))
    m_max = min(max_dim or max(6 * k, 60), n - (0 if R is None else R.shape[1]))

    rng = np.random.default_rng(seed)
    # column-major, so that every leading block V[:, :m] is contiguous for BLAS
    V = np.zeros((n, m_max), dtype=dtype, order="F")
    KV = np.zeros((n, m_max), dtype=dtype, order="F")
    T = np.zeros((m_max, m_max), dtype=dtype)
    m = 0
    theta_old = None
    res = np.array([np.inf])
    X = deflated(F.solve(M @ rng.standard_normal((n, p))))
    while m < m_max:
        X, MX = _orthonormal_block(X, V[:, :m], M, m_max - m)
        if X.shape[1] == 0:  # the space became invariant: restart the block
            X = deflated(F.solve(M @ rng.standard_normal((n, p))))
            continue
        q = X.shape[1]
        KX = K @ X
        V[:, m:m + q], KV[:, m:m + q] = X, KX
        T[:m + q, m:m + q] = _hdot(V[:, :m + q], KX)
        T[m:m + q, :m] = _hdot(X, KV[:, :m])
        m += q
        if m >= k + p:
            theta, Y = _ritz_values(T[:m, :m], k, is_complex)
            # residuals are costly (n m k): look at them once the Ritz values stand still
            steady = (theta_old is not None and
                      np.all(np.abs(theta - theta_old) <= steady_tol * np.abs(theta)))
            theta_old = theta
            if steady or m >= m_max:
                res = _residuals(theta, Y, V[:, :m], KV[:, :m], M, absK)
                if np.all(res < tol):
                    break
        X = deflated(F.solve(MX))
    if np.any(res >= tol):
        raise RuntimeError(f"the eigensolver did not converge in a space of {m} vectors "
                           f"(largest relative residual {np.max(res):.1e})")
    Xk = V[:, :m] @ Y
    lam = theta
    if is_complex:  # the stationary bilinear Rayleigh quotient of a complex symmetric pencil
        lam = np.einsum("ij,ij->j", Xk, K @ Xk) / np.einsum("ij,ij->j", Xk, M @ Xk)
    order_ = np.argsort(lam.real)
    return lam[order_].astype(complex), Xk[:, order_]


def _orthonormal_block(X, V, M, p_max):
    """X made M-orthonormal to V (M-orthonormal) and within itself: two passes
    of block Gram-Schmidt, each followed by an eigenvalue-based Cholesky QR;
    rank-deficient directions dropped. Returns X and M X."""
    for _ in range(2):
        if V.shape[1]:
            X = X - V @ _hdot(V, M @ X)
        MX = M @ X
        G = _hdot(X, MX)
        s, U = np.linalg.eigh(0.5 * (G + G.conj().T))
        keep = s > 1e-20 * max(s.max(), 0.0) if s.size else s > 0
        if not np.any(keep):
            return X[:, :0], MX[:, :0]
        S = U[:, keep] / np.sqrt(s[keep])
        X, MX = X @ S, MX @ S
    return X[:, :p_max], MX[:, :p_max]


def _hdot(A, B):
    """A^H B without copying A (A real, or complex and tall)."""
    if np.iscomplexobj(A):
        return (B.conj().T @ A).conj().T if B.shape[1] <= A.shape[1] else A.conj().T @ B
    return A.T @ B


def _ritz_values(T, k, is_complex):
    """The k lowest Ritz values and their coordinate vectors (V^H M V = I)."""
    if is_complex:
        theta, Y = np.linalg.eig(T)
        idx = np.argsort(theta.real)[:k]
        return theta[idx], Y[:, idx]
    return sla.eigh(0.5 * (T + T.T), subset_by_index=[0, k - 1])


def _residuals(theta, Y, V, KV, M, absK):
    """Relative residuals ``||K x - theta M x|| / (|theta| ||M x||)`` of the Ritz
    pairs, less the part that rounding in K x alone leaves (``64 eps || |K| |x| ||``)."""
    X = V @ Y
    KX = KV @ Y
    MX = M @ X
    scale = np.abs(theta) * np.linalg.norm(MX, axis=0)
    rounding = 64 * np.finfo(float).eps * np.linalg.norm(absK @ np.abs(X), axis=0)
    return np.maximum(np.linalg.norm(KX - MX * theta, axis=0) - rounding, 0.0) / scale
