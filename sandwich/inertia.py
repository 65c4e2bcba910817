"""Inertia of real symmetric matrices: the Sturm counts of the completeness proofs.

By Sylvester's law of inertia the number of eigenvalues of a pencil
``(K, M)``, ``M > 0``, below ``mu`` is the number of negative eigenvalues of
``K - mu M``, read off an ``L D L^T`` factorization (:func:`negative_count`).

* Dense: Bunch-Kaufman (LAPACK ``sytrf``).
* Sparse, with a band-narrowing order (the FE meshes, numbered along the
  span): the permuted matrix of half bandwidth ``kd``, cut into diagonal
  blocks of size ``kd``, is block tridiagonal, and its block ``L D L^T``
  (:func:`block_negative_count`) has the Schur complements
  ``S_1 = A_11``, ``S_(i+1) = A_(i+1,i+1) - A_(i,i+1)^T S_i^-1 A_(i,i+1)``
  as its diagonal blocks, so that (Haynsworth's inertia additivity)
  ``inertia(A) = sum_i inertia(S_i)``; each ``S_i`` is counted by a Cholesky
  factorization where it is positive definite (its success proves it; at a
  cut among the lowest modes nearly every block is), else by a dense
  Bunch-Kaufman one, pivoting within the block. Dense level-3 BLAS on blocks
  of about a hundred: on the 600 x 48 q4 mesh (58,898 unknowns, kd = 101)
  0.21 s, about the shift-invert's banded Cholesky (0.14-0.22 s).
* Sparse without an order: SuperLU in its symmetric mode with diagonal
  pivots (``A = P^T L D L^T P``, ``U = D L^T``), counting the negative
  diagonal entries of U; a factorization that pivoted off the diagonal is
  refused (its pivots say nothing of the inertia).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import lapack

__all__ = ["negative_count", "block_negative_count", "band_blocks", "BandedPencil",
           "IncompleteSpectrum"]


class IncompleteSpectrum(RuntimeError):
    """The solver could not show that its list of modes is complete (here: no
    inertia from the pivots of a singular matrix). Re-exported by
    :mod:`sandwich.spectrum`."""


class MissingModes(IncompleteSpectrum):
    """A count shows more eigenvalues below ``cut`` (``count``) than the list holds there
    (``found``): some are missing, e.g. the other copies of a multiple eigenvalue,
    which a Krylov space grown from one vector sees once."""

    def __init__(self, message: str, *, cut: float, count: int, found: int):
        super().__init__(message)
        self.cut, self.count, self.found = cut, count, found


def band_blocks(A, order: np.ndarray | None = None):
    """The block-tridiagonal form of a sparse matrix permuted by ``order``.

    Returns ``(D, U, b)``: the diagonal blocks ``D`` (nb, b, b) and the
    super-diagonal blocks ``U`` (nb - 1, b, b) of ``A[order][:, order]``,
    ``b`` its half bandwidth (at least 1; so that no other block is nonzero);
    the last block is padded with an identity (positive pivots, which change
    no count and no solve).
    """
    return BandedPencil(A, None, order).blocks(0.0)


def _entries(A, inv):
    """``(rows, cols, values)`` of a sparse matrix, duplicates summed, its unknowns
    renumbered by ``inv``."""
    C = sp.csr_matrix(A)
    if not C.has_canonical_format:
        C = C.copy()
        C.sum_duplicates()
    rows = np.repeat(np.arange(C.shape[0], dtype=np.int64), np.diff(C.indptr))
    cols = C.indices.astype(np.int64)
    if inv is not None:
        rows, cols = inv[rows], inv[cols]
    return rows, cols, C.data


def _places(rows, cols, values, b, full: bool = True):
    """Flat places in the (nb, b, b) diagonal and super-diagonal blocks, and the values
    that go there (entries below the block diagonal are left out: symmetric; without
    ``full``, those above the diagonal in the diagonal blocks too)."""
    (bi, ri), (bj, ci) = np.divmod(rows, b), np.divmod(cols, b)
    where = (bi * b + ri) * b + ci
    d, u = bi == bj, bj == bi + 1
    if not full:
        d &= ri >= ci
    return where[d], values[d], where[u], values[u]


class BandedPencil:
    """``K - mu M`` in the block-tridiagonal form of :func:`band_blocks`, for many cuts.

    Every entry's place in the blocks (the unknowns permuted by ``order``) is found
    once, for K and for M; :meth:`negative_count` then puts K there, takes ``mu M``
    off and counts (:func:`block_negative_count`). On the q9 default mesh of
    the Appendix B beam (28,310 unknowns, b = 81) forming the sparse
    ``K - mu M`` and its blocks took 80 of a count's 130 ms; the layout takes
    41 ms once, the blocks 8 ms a count, the factorization 45 ms.

    The count reads only the lower triangles of the diagonal blocks (Cholesky and
    Bunch-Kaufman of the lower triangle); with ``full=False`` their strictly upper
    entries, a quarter of the matrix's, are left out of the layout (0 in the blocks:
    the counts are the same to the bit). :func:`band_blocks` lays out every entry.
    """

    def __init__(self, K, M=None, order: np.ndarray | None = None, *, full: bool = True):
        n = K.shape[0]
        inv = None
        if order is not None:
            inv = np.empty(n, dtype=np.int64)
            inv[np.asarray(order)] = np.arange(n)
        K_rc = _entries(K, inv)
        M_rc = _entries(M, inv) if M is not None else None
        kd = max(int(np.max(np.abs(r - c))) if r.size else 0
                 for r, c, _ in ([K_rc] if M_rc is None else [K_rc, M_rc]))
        b = self.b = max(kd, 1)
        self.nb = -(-n // b)
        self.pad = self.nb * b - n
        self._k = _places(*K_rc, b, full)
        self._m = None if M_rc is None else _places(*M_rc, b, full)

    def blocks(self, mu: float):
        """``(D, U, b)`` of ``K - mu M`` (:func:`band_blocks`)."""
        nb, b = self.nb, self.b
        D = np.zeros(nb * b * b)
        U = np.zeros(max(nb - 1, 0) * b * b)
        d_at, d_v, u_at, u_v = self._k
        D[d_at], U[u_at] = d_v, u_v
        if self._m is not None and mu != 0.0:  # each place once in M (canonical): no sums
            d_at, d_v, u_at, u_v = self._m
            D[d_at] -= mu * d_v
            U[u_at] -= mu * u_v
        D, U = D.reshape(nb, b, b), U.reshape(-1, b, b)
        if self.pad:
            idx = np.arange(b - self.pad, b)
            D[-1, idx, idx] = 1.0
        return D, U, b

    def negative_count(self, mu: float) -> int:
        """Negative eigenvalues of ``K - mu M``: the eigenvalues of the pencil below mu."""
        return _block_count(*self.blocks(mu))


def _negatives_of_sytrf(ldu: np.ndarray, ipiv: np.ndarray) -> int:
    """Negative eigenvalues of the block-diagonal D of a lower ``sytrf`` factor."""
    d = np.diagonal(ldu)
    two = ipiv < 0  # the two rows of a 2x2 block both carry the same negative pivot index
    count = int(np.count_nonzero(d[~two] < 0.0))
    s = np.flatnonzero(two)[::2]
    if s.size:
        a, c, off = d[s], d[s + 1], ldu[s + 1, s]
        det = a * c - off * off
        count += int(np.count_nonzero(det < 0.0)) + 2 * int(np.count_nonzero((det > 0.0) & (a < 0.0)))
        if np.any(det == 0.0):
            raise IncompleteSpectrum("a singular 2x2 pivot")
    return count


def block_negative_count(A, order: np.ndarray | None = None) -> int:
    """Negative eigenvalues of a sparse real symmetric A by a block ``L D L^T``
    in the band order ``order`` (module docstring).

    Examples
    --------
    >>> A = sp.diags([[-1.0] * 9, [2.0, -3.0, 2.0, 2.0, -0.5, 2.0, 2.0, 2.0, 2.0, 2.0],
    ...               [-1.0] * 9], [-1, 0, 1]).tocsr()
    >>> block_negative_count(A) == int(np.sum(np.linalg.eigvalsh(A.toarray()) < 0))
    True
    """
    return _block_count(*band_blocks(A, order))


def _block_count(D: np.ndarray, U: np.ndarray, b: int) -> int:
    lwork = int(lapack.dsytrf_lwork(b)[0])
    count, S = 0, D[0]
    last = D.shape[0] - 1
    for i in range(D.shape[0]):
        if not np.all(np.isfinite(S)):
            raise IncompleteSpectrum("a non-finite Schur complement")
        # Most Schur complements are positive definite (a cut among the lowest modes
        # leaves only that many negative eigenvalues in the whole matrix): a Cholesky
        # factor that succeeds proves it, and then S_(i+1) = A_(i+1,i+1) - W^T W with
        # W = L^-1 A_(i,i+1), half the work of the symmetric-indefinite step below. With
        # blocks of the half bandwidth, A_(i,i+1) is lower triangular (its row p of block
        # i meets column q of block i+1 only where q <= p), so W is too, exactly, and
        # W^T W is LAPACK's lauum (a third of syrk's work; the count 10-20 % faster on the
        # q9 and 600 x 48 q4 meshes, the same counts)
        L, info = lapack.dpotrf(S, lower=1, clean=0)
        if info == 0:
            if i < last:
                W, info = lapack.dtrtrs(L, U[i], lower=1)
                WtW, info = lapack.dlauum(W, lower=1)
                S = D[i + 1] - WtW  # the lower triangle (what potrf and sytrf read)
            continue
        ldu, ipiv, info = lapack.dsytrf(S, lower=1, lwork=lwork)
        if info > 0:
            raise IncompleteSpectrum("an exactly singular pivot block")
        count += _negatives_of_sytrf(ldu, ipiv)
        if i < last:
            X, info = lapack.dsytrs(ldu, ipiv, U[i], lower=1)
            S = D[i + 1] - U[i].T @ X
    return count


def negative_count(A, order: np.ndarray | None = None) -> int:
    """Number of negative eigenvalues of a real symmetric matrix (its inertia).

    Dense: Bunch-Kaufman ``L D L^T`` (LAPACK ``sytrf``), counting the negative
    eigenvalues of D's 1x1 and 2x2 blocks. Sparse with ``order`` (a
    permutation that makes the band narrow): the block ``L D L^T`` of
    :func:`block_negative_count`. Sparse without: SuperLU with diagonal
    pivots (module docstring).

    Raises
    ------
    IncompleteSpectrum
        When the matrix is singular at the cut, or SuperLU pivoted off its
        diagonal on a matrix too large to count densely.

    Examples
    --------
    >>> negative_count(np.diag([3.0, -1.0, 2.0, -5.0]))
    2
    >>> negative_count(sp.diags([1.0, -2.0, 3.0]).tocsc())
    1
    """
    if sp.issparse(A):
        if order is not None:
            return block_negative_count(A, order)
        lu = spla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        if not np.array_equal(lu.perm_r, lu.perm_c):
            if A.shape[0] <= 4000:
                return negative_count(A.toarray())
            raise IncompleteSpectrum("the sparse LDL^T factorization pivoted off its diagonal; "
                                "no inertia from it")
        d = lu.U.diagonal()
        if not np.all(np.isfinite(d)) or np.any(d == 0.0):
            raise IncompleteSpectrum("the matrix K - mu M is singular at the cut")
        return int(np.count_nonzero(d < 0.0))
    A = np.asarray(A, dtype=float)
    _, D, _ = sla.ldl(A, lower=True, check_finite=False)
    n, count, i = D.shape[0], 0, 0
    while i < n:
        if i + 1 < n and D[i + 1, i] != 0.0:
            count += int(np.count_nonzero(np.linalg.eigvalsh(D[i:i + 2, i:i + 2]) < 0.0))
            i += 2
        else:
            count += int(D[i, i] < 0.0)
            i += 1
    return count
