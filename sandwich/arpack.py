"""ARPACK shift-invert for the lowest modes of ``K x = lambda M x``, rigid modes deflated.

Model-independent: both solvers (:mod:`hsapt.eigen` on its scaled pencil,
:mod:`fem.eigen` on the plane model's) hand it their matrices, a factorization
of ``K - sigma M`` and their rigid-body modes. With a shift ``sigma < 0`` below
the spectrum, the operator

    OP = P (K - sigma M)^-1 M,      P = I - R R^T M,

(R the rigid-body modes, M-orthonormal, projected out by P: a Krylov space
grown from one vector sees a multiple zero eigenvalue only once) has the
wanted modes as its dominant eigenvectors, ``theta = 1 / (lambda - sigma)``:

* real K: ARPACK's Lanczos (``eigsh``, shift-invert mode) on the pencil;
* complex symmetric K: ARPACK's Arnoldi (``eigs``) on OP.

How many vectors to ask for, and with which tolerance, stays the caller's
choice (each solver keeps its own, tuned to its spectrum).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

__all__ = ["ShiftInvert", "arpack_ncv", "complemented"]


def arpack_ncv(k: int) -> int:
    """Arnoldi / Lanczos vectors for ``k`` eigenpairs: ``k + max(40, k // 2)``.

    Each restart costs ARPACK about ``n ncv^2`` (orthogonalisation, the implicit
    QR steps, the Ritz vectors at the end), so a space twice the wanted one is
    slower than a smaller one that restarts a little more often. Measured on
    this machine (2026-12-17, HSAPT lossy free-free solves, best of 3; the
    eigenvalues agree to 3e-14): 60 modes of the Section 4 beams 0.217 -> 0.18 s,
    100 and 150 modes of the Appendix B lossy beam 0.69 -> 0.53 s and
    2.98 -> 1.9 s, against ``2 k + 20`` before; 20 modes unchanged.

    Examples
    --------
    >>> arpack_ncv(22), arpack_ncv(71), arpack_ncv(171)
    (62, 111, 256)
    """
    return k + max(40, k // 2)


class ShiftInvert:
    """Shift-invert eigenpairs of a pencil, the rigid-body modes deflated.

    Parameters
    ----------
    K, M : sparse (n, n)
        K real or complex symmetric, M real symmetric.
    sigma : float
        A negative shift below the spectrum (the lowest modes), or one inside it
        (the modes nearest it: :func:`sandwich.window.window_modes`, no deflation).
    factor : object
        A factorization of ``K - sigma M`` with a ``solve(b)`` method (kept for
        every call).
    deflate : ndarray (n, r), optional
        The rigid-body modes, M-orthonormal (none when ``None``).
    orthonormal : bool
        False: ``deflate`` is any basis (real, or complex with the unconjugated
        transpose), the projector is ``I - R (R^T M R)^-1 R^T M``, and the start
        vector random (:meth:`without`).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> K = sp.diags(np.arange(1.0, 41.0) ** 2).tocsc()
    >>> M = sp.identity(40, format="csc")
    >>> op = ShiftInvert(K, M, -0.5, spla.splu((K + 0.5 * M).tocsc()))
    >>> lam, X = op(3, ncv=20, tol=1e-13)
    >>> np.round(lam.real, 8)
    array([1., 4., 9.])
    """

    def __init__(self, K, M, sigma: float, factor, deflate: np.ndarray | None = None,
                 orthonormal: bool = True):
        self.K, self.M, self.sigma, self.factor = K, M, sigma, factor
        self.is_complex = np.iscomplexobj(K.data)
        self.R = deflate
        self.MR = None if deflate is None else M @ deflate
        self.random_start = not orthonormal
        if deflate is not None and not orthonormal:
            # P y = y - R G^-1 R^T M y, G = R^T M R (complex symmetric: G^-T = G^-1)
            self.MR = self.MR @ np.linalg.inv(deflate.T @ self.MR)

    def without(self, X: np.ndarray) -> "ShiftInvert":
        """The same operator (the same factorization) with the eigenvectors X deflated
        too: its dominant eigenpairs are then the pencil's next ones, among them the
        other copies of a multiple eigenvalue found once in X. For a complex symmetric
        pencil the projector is oblique, with the unconjugated transpose (its left
        eigenvectors are its right ones)."""
        R = X if self.R is None else np.hstack([self.R.astype(np.result_type(self.R, X)), X])
        return ShiftInvert(self.K, self.M, self.sigma, self.factor, R, orthonormal=False)

    def deflated(self, y: np.ndarray) -> np.ndarray:
        """``P y``: y without its part along the deflated vectors (the rigid-body modes,
        and those :meth:`without` added)."""
        return y if self.R is None else y - self.R @ (self.MR.T @ y)

    def start_vector(self) -> np.ndarray:
        """A start vector free of rigid motion, smooth: one shift-invert step from ones
        (for an operator made by :meth:`without`, from a seeded random vector instead: a
        start with the symmetry of a pencil's copies, ones on both, grows a Krylov space
        that never sees the other copies)."""
        n = self.K.shape[0]
        b = np.ones(n) if not self.random_start else np.random.default_rng(0).normal(size=n)
        return self.deflated(self.factor.solve((self.M @ b).astype(self.K.dtype)))

    def __call__(self, k: int, *, ncv: int, tol: float, rayleigh: bool = False
                 ) -> tuple[np.ndarray, np.ndarray]:
        """The ``k`` eigenpairs nearest the shift, in ascending real part.

        Parameters
        ----------
        k : int
            Number of eigenpairs (ARPACK's ``k``).
        ncv : int
            Number of Lanczos / Arnoldi vectors.
        tol : float
            ARPACK's relative tolerance on the Ritz values of OP.
        rayleigh : bool
            Take each eigenvalue as the Rayleigh quotient ``x^T K x / x^T M x``
            of its eigenvector (stationary for a symmetric and a complex
            symmetric pencil alike, so its error is the square of the
            eigenvector's) instead of ARPACK's ``sigma + 1/theta``.

        Returns
        -------
        lam : ndarray (k,) complex
        X : ndarray (n, k)
        """
        K, M, sigma, F = self.K, self.M, self.sigma, self.factor
        n = K.shape[0]
        v0 = self.start_vector()
        if self.is_complex:
            # M converted to complex once: scipy would convert it for every product (a
            # third of the product's time; the same values to the bit)
            Mc = M.astype(complex)
            op = spla.LinearOperator((n, n), matvec=lambda v: self.deflated(F.solve(Mc @ v)),
                                     dtype=complex)
            nu, X = spla.eigs(op, k=k, which="LM", tol=tol, v0=v0, ncv=ncv)
            lam = sigma + 1.0 / nu
        else:
            opinv = spla.LinearOperator((n, n), matvec=lambda v: self.deflated(F.solve(v)),
                                        dtype=float)
            lam, X = spla.eigsh(K, k=k, M=M, sigma=sigma, OPinv=opinv, which="LM", tol=tol,
                                v0=v0, ncv=ncv)
        # the rigid-body part the solves' round-off left in the vectors, amplified by the
        # shift-invert (1/|sigma| against 1/(lambda - sigma)); exact eigenvectors have none
        X = self.deflated(X)
        if rayleigh:
            lam = np.einsum("ij,ij->j", X, K @ X) / np.einsum("ij,ij->j", X, M @ X)
        lam = lam.astype(complex)
        order = np.argsort(lam.real)
        return lam[order], X[:, order]


def complemented(op: ShiftInvert, K, M, lam: np.ndarray, X: np.ndarray, j: int, *,
                 wanted: int, tol: float, n_free: int, rayleigh: bool = False
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The list ``(lam, X)`` of ``op``'s pencil with ``j`` more eigenpairs: those nearest
    the shift with the listed ones deflated (:meth:`ShiftInvert.without`), merged in
    ascending real part and checked as one list (:func:`sandwich.pairs.check_eigenpairs`:
    every pair an eigenpair, the pairs independent). ``n_free`` is the number of
    eigenpairs the deflated pencil has besides the rigid ones."""
    from .pairs import check_eigenpairs
    from .ritz import rayleigh_ritz

    n = K.shape[0]
    j = min(j, n_free - lam.size - 2)
    if j < 1:
        from .inertia import IncompleteSpectrum
        raise IncompleteSpectrum("no eigenpair left to complement the list with")
    lam2, X2 = op.without(X)(j, ncv=min(n - 1, arpack_ncv(j)), tol=tol, rayleigh=rayleigh)
    lam = np.concatenate([lam, lam2])
    X = np.hstack([X, X2.astype(np.result_type(X, X2))])
    order = np.argsort(lam.real, kind="stable")  # (Rayleigh-Ritz falls back on lam, by column)
    lam, X = lam[order], X[:, order]
    # one shift-invert step on the whole list and Rayleigh-Ritz in its span: the new
    # pairs were found with the listed ones deflated by inexact vectors, which leaves
    # them the listed ones' errors (an elastic beam of 3.9 mm skins on a 3 mm core of
    # 5 MPa: the second copy 1.07e-8 off the first); the step damps every component
    # of a higher mode by (lambda_i - sigma) / (lambda_j - sigma)
    Y = op.deflated(op.factor.solve(np.asarray(M @ X, dtype=np.result_type(X, op.K.dtype))))
    lam, X = rayleigh_ritz(K, M, Y, lam)
    return check_eigenpairs(K, M, lam, X, wanted=wanted,
                            shift_invert=(op.sigma, op.factor.solve))
