"""The lowest modes of ``K x = lambda M x`` by sparse shift-invert.

K is real symmetric, or complex symmetric when a layer is lossy
(``K = sum (1 + i eta_l) K_l``); M is real symmetric positive definite on the
free unknowns. With a shift ``sigma < 0`` below the spectrum, ARPACK
shift-invert with the rigid-body modes deflated
(:class:`sandwich.arpack.ShiftInvert`: Lanczos for real K, Arnoldi for
complex K) finds the eigenvalues nearest the shift, which, since every
eigenvalue has a non-negative real part, are the lowest ones, whatever its size.

Each eigenvalue is finally taken as a Rayleigh quotient (the Rayleigh-Ritz step
of :mod:`sandwich.ritz` in the span of the vectors found), stationary for a
symmetric and for a complex symmetric pencil alike, so that its error is the
square of the eigenvector's: ARPACK's ``sigma + 1/theta`` carries the error of
the solves with ``K - sigma M``, whose condition number on fine meshes of thin
stiff skins exceeds 1e12. The same step makes the vectors M-orthonormal
(unconjugated) to round-off: ARPACK's complex ones were so only to 1e-9.

``K - sigma M`` is factorized once: with the unknowns ordered along the span
(for these long thin meshes a band of about two columns of nodes), by a
banded Cholesky (real, LAPACK ``pbtrf``) or banded LU (complex, ``gbtrf``)
when that band is narrow enough, otherwise by SuperLU in its symmetric mode.
"""

from __future__ import annotations

import functools

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from sandwich.arpack import ShiftInvert, complemented
from sandwich.contour import argument_complete, sparse_log_det
from sandwich.inertia import BandedPencil
from sandwich.ritz import rayleigh_ritz
from sandwich.spectrum import (Completeness, IncompleteSpectrum, KeptModes, check_eigenpairs,
                               coupling_matrix, lowest_complete, negative_count,
                               projection_count)
from sandwich.window import (tightened_couplings, window_count, window_coupling, window_edges,
                             window_modes, window_residual)

__all__ = ["lowest_modes", "factorize", "BandedCholesky", "BandedLU", "bandwidth"]

#: Largest pencil solved densely when no count closes (loss factors too large for
#: the gaps of the spectrum even for the projection count with the computed
#: coupling); dense QZ takes about 10 s at this size here. A larger one is counted by
#: the argument principle (:mod:`sandwich.contour`), and returns its modes with
#: completeness 'none' and a warning only where that does not close either.
DENSE_FALLBACK = 1500

#: Size past which the argument-principle count comes before that dense solve (dense QZ
#: of 400 unknowns takes about 0.3 s here, and grows as the cube).
ARGUMENT_FIRST = 400

#: Largest ``n kd^2`` for a banded Cholesky (real) and a banded LU (complex, about
#: eight times the work) before SuperLU is used instead.
BANDED_LIMIT = (1e9, 1.25e8)

#: Widest half band ``kd`` for the banded LU of the window count's real indefinite
#: ``K - mu M`` before SuperLU in its symmetric mode is used instead, whatever
#: ``n kd^2``. LAPACK's ``gbtrs`` for one right-hand side sweeps the whole band of L
#: and twice of U, and SuperLU's minimum degree fill grows more slowly than the band.
#: Measured here (single solves, best of 15; the elastic Appendix B beam's ``K - mu M``
#: about its 30th mode): banded / SuperLU solve time 0.5-1.0 up to kd 41, 1.0-1.1 at
#: kd 57, 1.2-1.4 at kd 89, 1.5-1.9 at kd 153. The complex ``K - sigma M`` of a lossy
#: beam measured the same (1.2-2.2 at kd 73-89), but its SuperLU solve moves the FE
#: lossy eigenvalues within ARPACK's tolerance (up to 1.75e-10 relative on the
#: asymmetric beam of the committed report, more than the report's 1e-10): it keeps the
#: banded LU to ``BANDED_LIMIT`` until that report is regenerated on purpose. The
#: banded Cholesky (real, positive definite) is no slower than SuperLU at any band
#: measured (kd 101, 58,898 unknowns: 5.6 against 16.6 ms).
BANDED_LU_MAX_KD = 48


class BandedCholesky:
    """Cholesky factor of a sparse symmetric positive definite matrix in band form.

    Parameters
    ----------
    A : sparse (n, n)
        Real symmetric positive definite.
    order : ndarray of int, optional
        A permutation of the unknowns that makes the band narrow.

    Examples
    --------
    >>> A = sp.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(5, 5))
    >>> x = BandedCholesky(A).solve(np.ones(5))
    >>> np.allclose(A @ x, 1.0)
    True
    """

    def __init__(self, A: sp.spmatrix, order: np.ndarray | None = None):
        n = A.shape[0]
        self.order = None if order is None else np.asarray(order)
        Ap = (A if order is None else A[self.order][:, self.order]).tocoo()
        upper = Ap.row <= Ap.col
        r, c, v = Ap.row[upper], Ap.col[upper], Ap.data[upper]
        kd = int(np.max(c - r)) if r.size else 0
        ab = np.zeros((kd + 1, n))
        ab[kd + r - c, c] = v
        self.factor = sla.cholesky_banded(ab, lower=False, overwrite_ab=True, check_finite=False)
        self.bandwidth = kd

    def solve(self, b: np.ndarray) -> np.ndarray:
        if self.order is None:
            return sla.cho_solve_banded((self.factor, False), b, check_finite=False)
        x = np.empty_like(b)
        x[self.order] = sla.cho_solve_banded((self.factor, False), b[self.order],
                                             check_finite=False)
        return x


class BandedLU:
    """LU factor (partial pivoting, LAPACK ``gbtrf``) of a sparse matrix in band form,
    for complex symmetric matrices with a narrow band (same parameters as
    :class:`BandedCholesky`)."""

    def __init__(self, A: sp.spmatrix, order: np.ndarray | None = None):
        n = A.shape[0]
        self.order = None if order is None else np.asarray(order)
        Ap = (A if order is None else A[self.order][:, self.order]).tocoo()
        kd = int(np.max(np.abs(Ap.row - Ap.col))) if Ap.nnz else 0
        ab = np.zeros((3 * kd + 1, n), dtype=Ap.dtype)
        ab[2 * kd + Ap.row - Ap.col, Ap.col] = Ap.data
        gbtrf, self._gbtrs = sla.get_lapack_funcs(("gbtrf", "gbtrs"), (ab,))
        self.factor, self.piv, info = gbtrf(ab, kd, kd, overwrite_ab=True)
        if info != 0:
            raise np.linalg.LinAlgError(f"gbtrf: singular matrix (info {info})")
        self.bandwidth = kd

    def solve(self, b: np.ndarray) -> np.ndarray:
        kd = self.bandwidth
        b = b.astype(self.factor.dtype)
        if self.order is None:
            return self._gbtrs(self.factor, kd, kd, b, self.piv)[0]
        x = np.empty_like(b)
        x[self.order] = self._gbtrs(self.factor, kd, kd, b[self.order], self.piv)[0]
        return x


class _SuperLU:
    """SuperLU in its symmetric mode: minimum degree on A + A^T, diagonal pivots
    (on these symmetric, diagonally strong matrices about half the fill of
    COLAMD with partial pivoting, and twice as fast); with ``pivot`` > 0 an
    off-diagonal pivot where the diagonal one is below ``pivot`` times the
    column's largest (threshold pivoting, for an indefinite matrix). On the
    indefinite ``K - mu M`` of the q9 default mesh of the Appendix B beam
    (28,310 unknowns) with 0.1: factor 0.09 s, a solve 3.3 ms, against 0.11 s and
    5.3 ms for COLAMD with partial pivoting (residuals 4e-11 and 5e-11)."""

    def __init__(self, A: sp.spmatrix, pivot: float = 0.0):
        self.lu = spla.splu(A.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=pivot,
                            options={"SymmetricMode": True})

    def solve(self, b: np.ndarray) -> np.ndarray:
        return self.lu.solve(b.astype(self.lu.L.dtype) if np.iscomplexobj(self.lu.L.data) else b)


def bandwidth(A: sp.spmatrix, order: np.ndarray | None = None) -> int:
    """Half bandwidth of A with its unknowns permuted by ``order``."""
    A = A.tocoo()
    if not A.nnz:
        return 0
    if order is None:
        return int(np.max(np.abs(A.row - A.col)))
    inv = np.empty_like(order)
    inv[order] = np.arange(order.size)
    return int(np.max(np.abs(inv[A.row] - inv[A.col])))


def factorize(A: sp.spmatrix, order: np.ndarray | None = None, *, indefinite: bool = False):
    """A factorization of A with a ``solve(b)`` method.

    With the unknowns permuted by ``order``: a banded Cholesky (real A) or a
    banded LU (complex A) when the band is narrow enough (:data:`BANDED_LIMIT`),
    else SuperLU in its symmetric mode.
    ``indefinite``: A real symmetric indefinite (the window count's ``K - mu M``):
    a banded LU (partial pivoting, the complex limit of the band and at most
    :data:`BANDED_LU_MAX_KD`), else SuperLU
    in its symmetric mode with threshold pivoting (:class:`_SuperLU` with
    ``pivot=0.1``: with only diagonal pivots an indefinite matrix may meet a tiny
    one).
    """
    lu = np.iscomplexobj(A.data) or indefinite
    kd = bandwidth(A, order)
    if A.shape[0] * kd ** 2 <= BANDED_LIMIT[int(lu)] and not (indefinite
                                                              and kd > BANDED_LU_MAX_KD):
        try:
            return BandedLU(A, order) if lu else BandedCholesky(A, order)
        except np.linalg.LinAlgError:  # singular, or not positive definite: let SuperLU decide
            pass
    return _SuperLU(A, pivot=0.1 if indefinite else 0.0)


def lowest_modes(K: sp.spmatrix, M: sp.spmatrix, k: int, *, sigma: float,
                 deflate: np.ndarray | None = None, order: np.ndarray | None = None,
                 tol: float = 1e-10, eta_max: float = 0.0, prove: bool = True, factor=None,
                 counter=None) -> tuple[np.ndarray, np.ndarray, Completeness]:
    """The ``k`` lowest eigenpairs of ``K x = lambda M x`` outside span(deflate), shown complete.

    "Lowest" is by ``Re lambda`` (frequency), whatever the loss factors.
    ARPACK is asked for candidates past the k-th, and for more, until
    :func:`sandwich.spectrum.lowest_complete` closes the count at a cut above
    the k-th: by a Sturm count of ``Re K - mu M`` (elastic), by the
    continuation from the elastic pencil (lossy; ``Re K`` is the elastic
    stiffness, ``Im K <= eta_max Re K``), or, with loss factors too large for
    the gaps of the spectrum, by the projection count (with the coupling to the
    modes left out computed from the kept ones,
    :func:`sandwich.spectrum.coupling_matrix`); if that fails too, a
    pencil of at most :data:`DENSE_FALLBACK` unknowns is solved densely (every
    eigenvalue); past :data:`ARGUMENT_FIRST` unknowns the argument principle
    (:mod:`sandwich.contour`, a sparse LU a sample) is tried first; where neither
    can be had, the modes found are returned with completeness ``none`` (not
    established), which :func:`fem.solve` turns into a warning.

    Parameters
    ----------
    K, M : sparse (n, n)
    k : int
    sigma : float
        A negative shift (about a hundredth of the first eigenvalue).
    deflate : ndarray (n, r), optional
        Exact eigenvectors of eigenvalue zero (rigid-body modes), M-orthonormal.
    order : ndarray of int, optional
        A band-narrowing permutation of the unknowns (see :func:`factorize`).
    tol : float
        ARPACK's relative tolerance on the Ritz values of OP.
    eta_max : float
        The largest loss factor of a layer.
    prove : bool
        False only for a diagnostic model whose discrete spectrum accumulates
        (the antiplane core): the k nearest the shift, by ``Re lambda``, with
        completeness ``none``.
    factor : optional
        A factorization of ``K - sigma M`` (:func:`factorize`) to use.
    counter : callable, optional
        ``counter(mu)``: the Sturm count of ``Re K - mu M`` to use (the projection's
        elastic solve takes its caller's, whose block layout is already made).

    Returns
    -------
    lam : ndarray (k,) complex
        Ascending real part.
    X : ndarray (n, k)
        Eigenvectors, M-orthonormal with the unconjugated transpose (Rayleigh-Ritz in
        their span, :mod:`sandwich.ritz`), real when K is real.
    completeness : sandwich.spectrum.Completeness

    Examples
    --------
    >>> K = sp.diags(np.arange(1.0, 101.0) ** 2).tocsr()
    >>> lam, X, c = lowest_modes(K, sp.identity(100, format="csr"), 3, sigma=-0.5)
    >>> np.round(lam.real, 10), c.method, c.count
    (array([1., 4., 9.]), 'sturm', 3)
    """
    n = K.shape[0]
    if not sigma < 0:
        raise ValueError("the shift must be negative")
    n_rigid = 0 if deflate is None else deflate.shape[1]
    if not 1 <= k < n - n_rigid - 1:
        raise ValueError(f"cannot find {k} modes of a pencil of size {n}")
    K = K.tocsr()
    M = M.tocsr()
    is_complex = np.iscomplexobj(K.data)
    F = factor if factor is not None else factorize((K - sigma * M).tocsc(), order)
    arpack = ShiftInvert(K, M, sigma, F, None if not n_rigid else np.asarray(deflate, dtype=float))

    def solve(m):
        try:
            return _solve(m)
        except spla.ArpackError as exc:  # e.g. a Krylov space invariant before m modes
            raise IncompleteSpectrum(f"ARPACK failed: {exc}") from exc

    def _arpack(m):
        return arpack(m, ncv=min(n - n_rigid - 1, max(2 * m + 1, 20)), tol=tol, rayleigh=True)

    def _solve(m):
        lam, X = _arpack(m)
        return check_eigenpairs(K, M, lam, X, wanted=k,
                                shift_invert=(sigma, F.solve))

    def complement(lam, X, j):
        """The list with j more pairs, the listed ones deflated (the other copies of a
        multiple eigenvalue), merged by real part and checked."""
        return complemented(arpack, K, M, lam, X, j, wanted=k, tol=tol, n_free=n - n_rigid,
                            rayleigh=True)

    def unproven(detail=None):
        """The k lowest the eigensolver finds, with completeness 'none' (unchecked: the
        reason, with the warning fem.solve makes of it, says why)."""
        lam, X = _arpack(min(k + 2, n - n_rigid - 2))
        return lam[:k], X[:, :k], Completeness("none", float(lam.real[k - 1]), 0, k + n_rigid,
                                               k + n_rigid, 1, detail or {})

    if not prove:
        return _refined(K, M, *unproven())
    K_elastic = K.real if is_complex else K

    @functools.cache
    def banded_pencil():  # the pencil's block form, laid out once for every count
        return BandedPencil(K_elastic, M, order, full=False)

    def count_below(mu):
        if counter is not None:
            return counter(mu)
        if order is None:
            return negative_count((K_elastic - mu * M).tocsr())
        return banded_pencil().negative_count(mu)

    @functools.cache
    def elastic_factor():
        return factorize((K_elastic - sigma * M).tocsc(), order)

    def elastic_below(cut):
        lam_e, Phi, _ = lowest_modes(K_elastic, M, count_below(cut) - n_rigid, sigma=sigma,
                                     deflate=deflate, order=order, tol=tol,
                                     factor=elastic_factor(), counter=count_below)
        return lam_e.real, Phi / np.sqrt(np.einsum("ij,ij->j", Phi, M @ Phi))

    kept = KeptModes(elastic_below)

    def projection(mu, lam_next):
        """The projection count at mu (:func:`sandwich.spectrum.projection_count`), with
        the coupling to the modes left out computed from the kept ones
        (:func:`sandwich.spectrum.coupling_matrix`, with the elastic solve's factorization)."""
        lam_e, Phi = kept.below(lam_next)
        gamma = coupling_matrix(Phi, lam_e, K.imag @ Phi, M @ Phi, elastic_factor().solve, sigma,
                                lam_next)
        return projection_count(Phi.T @ (K @ Phi), lam_e, mu, eta_max, lam_next, n_rigid,
                                coupling=gamma)

    def window(mu):
        """The window count at mu (:func:`sandwich.window.window_count`): the elastic modes
        of the window by shift-invert at mu (``K_R - mu M`` is indefinite: a banded LU, or
        SuperLU with threshold pivoting), Sturm-counted at its edges; where its bound fails,
        again with the tightened couplings (the elastic factorization at sigma, which the
        projection shares)."""
        a, b = window_edges(mu, eta_max)
        n_a = count_below(a)
        factor = factorize((K_elastic - mu * M).tocsc(), order, indefinite=True)
        _, Phi = window_modes(K_elastic, M, mu, a, b, count_below(b) - n_a, factor)
        R, FR, MFR = window_residual(Phi, K.imag @ Phi, M @ Phi, M, factor.solve)
        return window_count(Phi.T @ (K @ Phi), mu, eta_max, n_a, window_coupling(R, FR, MFR, mu),
                            tighter=lambda: tightened_couplings(R, FR, MFR, mu, a, sigma,
                                                                elastic_factor().solve(R)))

    fallback = projection if is_complex else None
    try:
        found = lowest_complete(solve, k, count_below=count_below,
                                eta_max=eta_max if is_complex else 0.0, n_rigid=n_rigid,
                                available=n - n_rigid - 2, total=n - n_rigid, fallback=fallback,
                                computed_coupling=True, window=window if is_complex else None,
                                complement=complement)
    except IncompleteSpectrum as exc:
        # the argument principle (sandwich.contour) past ARGUMENT_FIRST unknowns, where a
        # dense solve takes seconds; where that does not close, or below, every eigenvalue
        # densely up to DENSE_FALLBACK; past it the k lowest found, marked unproven
        # (completeness 'none', which fem.solve turns into a warning)
        why, found = str(exc), None
        if n > ARGUMENT_FIRST:
            try:
                found = argument_complete(solve, k, log_det=lambda z: sparse_log_det(K - z * M),
                                          eta_max=eta_max if is_complex else 0.0,
                                          n_rigid=n_rigid, available=n - n_rigid - 2,
                                          complement=complement)
            except IncompleteSpectrum as exc2:
                why = f"{exc}; {exc2}"
        if found is None:
            found = (_dense_all(K, M, k, n_rigid) if n <= DENSE_FALLBACK
                     else unproven({"reason": why}))
    return _refined(K, M, *found)


def _refined(K, M, lam, X, completeness):
    """The eigenpairs after Rayleigh-Ritz in their span (:mod:`sandwich.ritz`): M-orthonormal
    (unconjugated) to round-off, the real ones real."""
    lam, X = rayleigh_ritz(K, M, X, lam)
    return lam, X.real if not np.iscomplexobj(K.data) else X, completeness


def _dense_all(K, M, k, n_rigid):
    """Every eigenpair of a small pencil (dense QZ), the rigid ones dropped."""
    lam, X = sla.eig(K.toarray(), M.toarray())
    order = np.argsort(lam.real)[n_rigid:n_rigid + k]
    lam, X = lam[order].astype(complex), X[:, order]
    n = K.shape[0]
    return lam, X, Completeness("dense-all", float(np.max(lam.real)), n, n, k + n_rigid, 1,
                                {"eigenvalues_computed": n})
