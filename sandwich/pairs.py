"""Computed eigenpairs a completeness count may rely on (:func:`check_eigenpairs`).

A count closes when as many pairs were found below a cut as the pencil has
there (:mod:`sandwich.spectrum`); a spurious or repeated pair would stand in for
a missing one, so every pair the count takes must be an eigenpair and the
pairs must be independent.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .inertia import IncompleteSpectrum
from .linsolve import real_times

__all__ = ["check_eigenpairs"]


def check_eigenpairs(K, M, lam: np.ndarray, X: np.ndarray, *, residual: float = 1e-2,
                     independence: float = 1e-8, wanted: int | None = None,
                     shift_invert: tuple[float, Callable] | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Refuse computed pairs that could make a count close falsely.

    A count closes when as many pairs were found below the cut as the pencil
    has there; a spurious or repeated pair would stand in for a missing one.
    So every pair must be an eigenpair (relative residual
    ``|K x - lambda M x| / (|K x| + |lambda| |M x|)`` below ``residual``) and
    the pairs must be linearly independent (the smallest eigenvalue of the
    Gram matrix ``X^H M X`` of the M-normalised vectors above
    ``independence``). A spurious pair has a residual of order one; 1e-2
    leaves room for the solves with ``K - sigma M`` on slender beams of thin
    stiff skins (condition numbers above 1e14: a 2 m beam of 0.2 mm skins on a
    3 mm core keeps residuals of 4e-3), whose eigenvalues, taken as Rayleigh
    quotients, are accurate to about the residual squared.

    That residual's floor is the rounding of ``K x``, ``eps |K| |x| / |K x|``,
    which on a coarse mesh of stiff thin skins reaches order one for true pairs
    (a 1.6 m beam of 1.8 and 0.7 mm CFRP skins on a 7 MPa core, q4 with 66
    elements along: 0.49 for the 24th mode, whose vector agrees with a dense
    solve's to 1e-12). With ``shift_invert = (sigma, solve)`` (``solve`` applies
    ``(K - sigma M)^-1``) a pair that fails the pointwise test is taken again
    where the eigensolver works, on the shift-inverted operator
    ``OP = (K - sigma M)^-1 M``, and passes if it passes there:

        e = x - c OP x  (c the least-squares multiple),   |e|_M / |x|_M < residual,
        |lambda - sigma - c| / |lambda - sigma| < residual,

    which forms no ``K x`` (a solve with the factorization a column, so only for
    the pairs that need it: on most lists none); for a symmetric pencil an
    eigenvalue of OP then lies within ``|e|_M / |x|_M`` (relative) of ``1 / c``
    (OP is self-adjoint in the M inner product), and a spurious pair has
    ``|e|`` of order one. The
    eigenvalue, a Rayleigh quotient through ``K x``, carries the same rounding
    as the pointwise residual, at second order: about 1e-6 relative on that
    beam. Arnoldi's eigenvectors of a lossy pencil in a dense cluster of its
    spectrum are mixed within the cluster to about 1e-3 (their span is accurate,
    their eigenvalues to about 1e-6), so the default ``residual`` stays 1e-2
    with this measure too, a hundredth of a spurious pair's.

    With ``wanted``, a pair past the first ``wanted`` that fails the residual
    test is cut off with every pair above it (candidates past the wanted ones
    only place a cut, and a shorter list of true pairs is still a list of true
    pairs: a missing one shows in the count); a failing pair among the first
    ``wanted`` is refused.

    Returns
    -------
    (lam, X)
        The pairs kept (all of them without ``wanted``).

    Raises
    ------
    IncompleteSpectrum
    """
    if lam.size == 0:
        return lam, X
    MX = real_times(M, X)
    KX = K @ X
    rel = np.linalg.norm(KX - MX * lam[None, :], axis=0) / _positive(
        np.linalg.norm(KX, axis=0) + np.abs(lam) * np.linalg.norm(MX, axis=0))
    fail = np.flatnonzero(~(rel <= residual))
    if shift_invert is not None and fail.size:
        # the pairs the pointwise residual's rounding floor could fail: on OP instead
        sigma, solve = shift_invert
        Xf, MXf = X[:, fail], MX[:, fail]
        Y = np.asarray(solve(MXf))  # OP x
        MY = real_times(M, Y)
        c = np.einsum("ij,ij->j", Y.conj(), MXf) / np.einsum("ij,ij->j", Y.conj(), MY)
        E = Xf - Y * c[None, :]  # x against the nearest multiple of OP x
        xx = np.abs(np.einsum("ij,ij->j", Xf.conj(), MXf))
        # |e|_M^2 with M e = M x - c M OP x (no third product; its rounding, about
        # eps |e| |x|, moves r only where r is near sqrt(eps), far below the test)
        r = np.sqrt(np.abs(np.einsum("ij,ij->j", E.conj(), MXf - MY * c[None, :])) / xx)
        # and lambda against sigma + c, the eigenvalue of OP that x shows
        r = np.maximum(r, np.abs(lam[fail] - sigma - c) / np.abs(lam[fail] - sigma))
        rel[fail] = np.minimum(rel[fail], r)
    bad = np.flatnonzero(~(rel <= residual))
    if wanted is not None and bad.size and bad[0] >= wanted:
        keep = int(bad[0])
        lam, X, MX, rel = lam[:keep], X[:, :keep], MX[:, :keep], rel[:keep]
    elif bad.size:
        raise IncompleteSpectrum(f"an eigenpair has a relative residual of {float(np.max(rel)):.1e}")
    G = X.conj().T @ MX
    d = np.sqrt(np.abs(np.diag(G)).real)
    G = G / d[:, None] / d[None, :]
    g = float(np.linalg.eigvalsh(0.5 * (G + G.conj().T))[0])
    if g < independence:
        raise IncompleteSpectrum("two computed eigenvectors are (nearly) the same mode "
                                 f"(smallest Gram eigenvalue {g:.1e})")
    return lam, X


def _positive(scale: np.ndarray) -> np.ndarray:
    return np.where(scale > 0, scale, 1.0)
