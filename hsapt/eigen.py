"""Lowest modes of the HSAPT pencil ``K x = lambda M x``.

K is real, or complex symmetric when a layer is lossy; M is real, symmetric
and singular: the core shear stress unknowns carry no mass. Those unknowns
couple only to their neighbours and enter K through a negative definite block,
so they are condensed out *exactly* (a static condensation is exact for
massless unknowns):

    K_c = K_dd - K_dt K_tt^{-1} K_td,      tau = -K_tt^{-1} K_td x_d,

which leaves a pencil (K_c, M_dd) with M_dd positive definite. A few hundred
unknowns remain for a beam, and dense LAPACK solves that faster than ARPACK's
reverse-communication loop in Python:

* real K: ``eigh(M_dd, K_c - sigma M_dd)`` for the wanted subset;
* complex K: ``eig`` of ``(K_c - sigma M_dd)^{-1} M_dd``.

Both work with the shift-inverted pencil, whose largest eigenvalues
``theta = 1/(lambda - sigma)`` are the wanted ones, so each wanted eigenvalue
comes out with a relative accuracy near round-off (a dense solver's error is
relative to the largest eigenvalue of the matrix it is given). Projecting the
damped problem onto the undamped modes is no shortcut: the core's damping
couples each mode to very high ones, and a projection onto the lowest half of
the undamped modes is still wrong in the fourth digit.

Larger problems go to ARPACK shift-invert on the sparse mixed pencil, with
the rigid-body modes deflated (a Krylov space grown from one start vector sees
a multiple eigenvalue only once).

The pencil is scaled symmetrically first (``D K D``, ``D M D`` with
``D = diag(|K_ii| + |sigma| M_ii)^(-1/2)``): the unknowns (m, rad, Pa) differ
by many orders of magnitude.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["lowest_modes", "DENSE_LIMIT"]

#: Largest condensed size solved densely: (real K, complex K).
DENSE_LIMIT = (2000, 700)


def lowest_modes(K: sp.spmatrix, M: sp.spmatrix, k: int, massless: np.ndarray, *,
                 sigma: float, n_zero: int = 0, deflate: np.ndarray | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` lowest eigenpairs above the ``n_zero`` rigid-body modes.

    Parameters
    ----------
    K, M : sparse (n, n)
        K real or complex symmetric, positive semi-definite in its real part;
        M real symmetric, positive definite on the complement of ``massless``.
    k : int
        Number of elastic modes wanted.
    massless : ndarray of int
        Indices of the unknowns with no mass (condensed out).
    sigma : float
        A negative shift, about a hundredth of the first elastic eigenvalue.
    n_zero : int
        Number of zero eigenvalues (rigid-body modes) to skip.
    deflate : ndarray (n, n_zero), optional
        The rigid-body modes, M-orthonormal; used by the sparse path.

    Returns
    -------
    lam : ndarray (<= k,) complex, ascending real part
    X : ndarray (n, <= k), eigenvectors over all n unknowns (not normalised)
    """
    if not sigma < 0:
        raise ValueError("the shift must be negative")
    n = K.shape[0]
    is_complex = np.iscomplexobj(K.data)
    d = 1.0 / np.sqrt(np.abs(K.diagonal()) + abs(sigma) * np.abs(M.diagonal()))
    D = sp.diags(d)
    Ks = (D @ K @ D).tocsr()
    Ms = (D @ M @ D).tocsr()
    t = np.asarray(massless, dtype=int)
    dd = np.setdiff1d(np.arange(n), t)
    limit = DENSE_LIMIT[1] if is_complex else DENSE_LIMIT[0]
    if dd.size <= limit:
        lam, X = _dense_condensed(Ks, Ms, dd, t, k, n_zero, sigma)
    else:
        R = None if deflate is None or deflate.shape[1] == 0 else deflate / d[:, None]
        lam, X = _sparse(Ks, Ms, k, sigma, R)
    return lam, X * d[:, None]


def _dense_condensed(K, M, dd, t, k, n_zero, sigma):
    Kdd = K[dd][:, dd].toarray()
    Mdd = M[dd][:, dd].toarray()
    if t.size:
        Ktd = K[t][:, dd].toarray()
        S = spla.splu(K[t][:, t].tocsc()).solve(Ktd)
        Kc = Kdd - Ktd.T @ S
    else:
        S = np.zeros((0, dd.size))
        Kc = Kdd
    Kc = 0.5 * (Kc + Kc.T)  # symmetric to round-off
    n = dd.size
    k = min(k, n - n_zero)
    Ksh = Kc - sigma * Mdd
    # wanted: the largest theta = 1/(lambda - sigma) after the n_zero rigid
    # ones (theta = -1/sigma, by far the largest)
    if not np.iscomplexobj(Kc):
        theta, Y = sla.eigh(Mdd, Ksh, subset_by_index=[n - n_zero - k, n - n_zero - 1],
                            driver="gvx" if k < n // 2 else "gv")
    else:
        B = sla.solve(Ksh, Mdd, assume_a="sym", check_finite=False)
        theta, Z = sla.eig(B, overwrite_a=True, check_finite=False)
        order = np.argsort(-theta.real)[n_zero:n_zero + k]
        theta, Y = theta[order], Z[:, order]
        # Rayleigh-Ritz in span(Y) with the pencil itself: the eigenvectors of the
        # non-normal B are M-orthogonal (unconjugated) only to about 1e-10; those of
        # the small complex symmetric pencil are, to round-off
        mu, W = sla.eig(Y.T @ Ksh @ Y, Y.T @ Mdd @ Y, check_finite=False)
        Y = Y @ W
        theta = 1.0 / mu
    lam = (sigma + 1.0 / theta).astype(complex)
    order = np.argsort(lam.real)
    lam, Y = lam[order], Y[:, order]
    X = np.zeros((n + t.size, Y.shape[1]), dtype=Y.dtype)
    X[dd] = Y
    if t.size:
        X[t] = -(S @ Y)
    return lam, X


def _sparse(K, M, k, sigma, R):
    """ARPACK shift-invert on the mixed pencil, rigid modes deflated."""
    n = K.shape[0]
    is_complex = np.iscomplexobj(K.data)
    dtype = complex if is_complex else float
    lu = spla.splu((K - sigma * M).tocsc())
    MR = M @ R if R is not None else None

    def deflated(y):
        return y if R is None else y - R @ (MR.T @ y)

    v0 = deflated(lu.solve(M @ np.ones(n, dtype=dtype)))
    kk = k + 2
    ncv = min(n - 1, 2 * kk + 20)
    if is_complex:
        op = spla.LinearOperator((n, n), matvec=lambda v: deflated(lu.solve(M @ v)),
                                 dtype=complex)
        nu, X = spla.eigs(op, k=kk, which="LM", tol=1e-13, v0=v0, ncv=ncv)
        lam = sigma + 1.0 / nu
    else:
        opinv = spla.LinearOperator((n, n), matvec=lambda v: deflated(lu.solve(v)), dtype=float)
        lam, X = spla.eigsh(K, k=kk, M=M, sigma=sigma, OPinv=opinv, which="LM", tol=1e-13,
                            v0=v0, ncv=ncv)
        lam = lam.astype(complex)
    order = np.argsort(lam.real)[:k]
    return lam[order], X[:, order]
