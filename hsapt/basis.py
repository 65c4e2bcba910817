"""Hierarchical one-dimensional shape functions on the reference element [-1, 1].

Two families, both stored as Legendre-series coefficients so that values and
derivatives of any order come from :mod:`numpy.polynomial.legendre`:

``c1_basis(p)``
    C1 (H2-conforming) functions of degree p >= 3 for the skin deflections: the
    four cubic Hermite functions (value and slope at each end) and p - 3
    bubbles that vanish with their slope at both ends,
    ``phi_k = L_k - 2(2k+5)/(2k+7) L_{k+2} + (2k+3)/(2k+7) L_{k+4}`` (Shen's
    basis; their second derivatives are mutually orthogonal).
``c0_basis(q)``
    C0 (H1-conforming) functions of degree q >= 1 for the axial displacements
    and the core shear stress: the two linear end functions and q - 1 bubbles
    ``psi_k = L_{k+1} - L_{k-1}`` (their first derivatives are orthogonal).

Bubbles are scaled to unit energy (``int phi''^2 = 1``, ``int psi'^2 = 1``),
which keeps the assembled matrices well conditioned at high degree.

Examples
--------
>>> import numpy as np
>>> B = c1_basis(5)
>>> np.round(B.values(np.array([-1.0, 1.0]), 1)[:4], 12)   # slopes at the ends
array([[0., 0.],
       [1., 0.],
       [0., 0.],
       [0., 1.]])
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.polynomial import legendre as leg

__all__ = ["Basis1D", "c1_basis", "c0_basis", "gauss"]


@dataclass(frozen=True)
class Basis1D:
    """Shape functions as columns of Legendre coefficients.

    ``coef[:, j]`` are the Legendre coefficients of function j. ``n_end`` end
    functions come first (C1: value -1, slope -1, value +1, slope +1; C0: value
    -1, value +1), then the bubbles.
    """

    coef: np.ndarray
    n_end: int

    @property
    def size(self) -> int:
        return self.coef.shape[1]

    @property
    def degree(self) -> int:
        return self.coef.shape[0] - 1

    def values(self, xi: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Array (n_functions, len(xi)) of the functions' ``derivative``-th d/dxi."""
        c = self.coef
        if derivative:
            c = leg.legder(c, m=derivative, axis=0) if c.shape[0] > derivative else \
                np.zeros((1, c.shape[1]))
        return np.atleast_2d(leg.legval(np.asarray(xi, dtype=float), c, tensor=True))


def _pad(coef: np.ndarray, n: int) -> np.ndarray:
    out = np.zeros(n)
    out[: len(coef)] = coef
    return out


def _unit_energy(coef: np.ndarray, order: int) -> np.ndarray:
    """coef scaled so that int_{-1}^{1} (d^order f)^2 = 1 (Gauss rule, exact)."""
    x, w = leg.leggauss(len(coef))
    d = leg.legval(x, leg.legder(coef, m=order))
    return coef / np.sqrt(w @ d ** 2)


@lru_cache(maxsize=None)
def c1_basis(p: int) -> Basis1D:
    """C1 hierarchical basis of degree ``p`` (>= 3): Hermite cubics plus bubbles."""
    if p < 3:
        raise ValueError("the C1 basis needs degree >= 3")
    n = p + 1
    hermite_power = [
        np.array([2.0, -3.0, 0.0, 1.0]) / 4.0,   # (1-x)^2 (2+x) / 4
        np.array([1.0, -1.0, -1.0, 1.0]) / 4.0,  # (1-x)^2 (1+x) / 4
        np.array([2.0, 3.0, 0.0, -1.0]) / 4.0,   # (1+x)^2 (2-x) / 4
        np.array([-1.0, -1.0, 1.0, 1.0]) / 4.0,  # -(1+x)^2 (1-x) / 4
    ]
    cols = [_pad(leg.poly2leg(h), n) for h in hermite_power]
    for k in range(p - 3):
        c = np.zeros(n)
        c[k] = 1.0
        c[k + 2] = -2.0 * (2 * k + 5) / (2 * k + 7)
        c[k + 4] = (2 * k + 3) / (2 * k + 7)
        cols.append(_unit_energy(c, 2))
    return Basis1D(np.column_stack(cols), n_end=4)


@lru_cache(maxsize=None)
def c0_basis(q: int) -> Basis1D:
    """C0 hierarchical basis of degree ``q`` (>= 1): linear ends plus bubbles."""
    if q < 1:
        raise ValueError("the C0 basis needs degree >= 1")
    n = q + 1
    cols = [_pad(np.array([0.5, -0.5]), n), _pad(np.array([0.5, 0.5]), n)]
    for k in range(1, q):
        c = np.zeros(n)
        c[k + 1] = 1.0
        c[k - 1] = -1.0
        cols.append(_unit_energy(c, 1))
    return Basis1D(np.column_stack(cols), n_end=2)


def gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre points and weights on [-1, 1], exact to degree 2n - 1."""
    return leg.leggauss(n)
