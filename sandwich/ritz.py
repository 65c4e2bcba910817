"""Rayleigh-Ritz with the pencil itself: the last step of every modal solve.

A Krylov or dense solver's eigenpairs of ``K x = lambda M x`` (K real or complex
symmetric, M real symmetric) are refined in their own span:

* the eigenvalues become Ritz values of ``(X^T K X, X^T M X)``, exact to the
  square of the vectors' error. One taken from a shift-invert
  ``theta = 1 / (lambda - sigma)`` instead carries theta's error relative to
  the largest theta, ``tol lambda_j / |sigma|`` relative to ``lambda_j``: 2.9e-10
  at the 29th mode of a 1 m HSAPT beam on a 49 MPa core (the nightly Hypothesis
  profile found two lists' prefixes on one mesh 1.03e-9 apart);
* the vectors become M-orthonormal with the *unconjugated* transpose to
  round-off, which the modal expansion of the receptance rests on. A complex
  shift-inverted operator is not normal, and ARPACK's vectors of it are
  M-orthogonal only to about 1e-10; two lossy modes close together, or two
  whose projected matrix is symmetric only to the rounding of ``K X``, leave
  theirs worse (2.2e-10 and 1.1e-10 for HSAPT beams; 1.3e-9 for a plane FE
  beam, simply supported and free, lossy; each found by a property test).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .linsolve import real_times

__all__ = ["rayleigh_ritz", "m_orthonormal", "symmetric_part", "MAX_CONDITION"]


#: Largest condition number of the column-normalised ``X^T M X`` for which the
#: Rayleigh-Ritz step is taken (past it, X's columns are nearly dependent).
MAX_CONDITION = 1e4


def rayleigh_ritz(K, M, X: np.ndarray, lam: np.ndarray | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Ritz values (complex, ascending real part) and M-orthonormal Ritz vectors of
    ``(K, M)`` in span(X).

    When X's columns are nearly dependent (a non-normal solver's two vectors of one
    multiple eigenvalue nearly parallel: the column-normalised ``X^T M X`` has a
    condition number above :data:`MAX_CONDITION`), the small pencil is nearly
    singular and could give a spurious eigenvalue; then ``lam``, the solver's own
    eigenvalues, come back with X M-normalised column by column (without ``lam``:
    ValueError). Computed eigenvectors of distinct or of semi-simple multiple
    eigenvalues give a condition number near 1.

    Examples
    --------
    >>> K = np.diag([1.0, 4.0, 9.0]); M = np.eye(3)
    >>> lam, Y = rayleigh_ritz(K, M, np.array([[1.0, 1.0], [1.0, -1.0], [0.0, 0.0]]))
    >>> np.round(lam.real, 12).tolist(), np.allclose(Y.T @ M @ Y, np.eye(2))
    ([1.0, 4.0], True)
    """
    MX = real_times(M, X)  # the two sparse products of the step, each formed once
    G = X.T @ MX
    d = np.diagonal(G).copy()
    s = np.sqrt(d.astype(complex) if np.iscomplexobj(X) else d)
    if X.shape[1] and np.linalg.cond(G / np.outer(s, s)) > MAX_CONDITION:
        if lam is None:
            raise ValueError("the vectors are nearly dependent: no Rayleigh-Ritz step")
        order = np.argsort(np.asarray(lam).real)
        return np.asarray(lam)[order].astype(complex), (X / s[None, :])[:, order]
    A, B = symmetric_part(X.T @ (K @ X)), symmetric_part(G)
    if np.iscomplexobj(A):
        mu, W = sla.eig(A, B, check_finite=False)
    else:
        mu, W = sla.eigh(A, B, check_finite=False)
    order = np.argsort(mu.real)
    W = W[:, order]
    return mu[order].astype(complex), m_orthonormal(X @ W, M, MX @ W)


def m_orthonormal(Y: np.ndarray, M, MY: np.ndarray | None = None) -> np.ndarray:
    """Y with ``Y^T M Y = I`` (unconjugated) to second order in its defect
    (``MY``: ``M @ Y`` if already formed).

    Two eigenvalues of a lossy pencil close together (relative gap g) leave
    their computed vectors M-orthogonal only to about eps / g. With ``Y^T M Y =
    I + E``, ``Y (I - E / 2)`` has a defect of order ``E^2``; each vector moves by
    about ``|E|``, within what those vectors are determined to."""
    if MY is None:
        MY = M @ Y
    d = np.einsum("ij,ij->j", Y, MY)
    s = np.sqrt(d.astype(complex) if np.iscomplexobj(Y) else d)[None, :]
    Y, MY = Y / s, MY / s
    E = symmetric_part(Y.T @ MY) - np.eye(Y.shape[1])
    return Y - 0.5 * (Y @ E)


def symmetric_part(A: np.ndarray) -> np.ndarray:
    """The symmetric part of a projected matrix ``X^T K X``, symmetric but for the
    rounding of ``K X``: about 1e-11 of its largest entry on a slender beam, which
    in the small eigenproblem would leave two modes' vectors M-orthogonal only to
    about that times the largest eigenvalue over their gap."""
    return 0.5 * (A + A.T)
