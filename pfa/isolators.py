"""Isolator sets (substructures S2, S4): mobility, Eqs. (7)-(12), dissipation, matrices.

Each isolator is a spring 2K*, a mass M and a spring 2K* in series, with
K* = K (1 + i eta); its static stiffness is K. The springs are massless, so
the force applied on the isolator at its top, F_1, is the tension of the top
spring, and F_2 (applied at its bottom) that of the bottom one. The mass
moves with ``v_m = (F_1 + F_2) / (i omega M)`` and each end with the mass plus
its spring's stretch rate:

    v_1 = v_m + (i omega / 2K*) F_1,     v_2 = v_m + (i omega / 2K*) F_2,

so ``A11 = A22 = 1/(i omega M) + i omega/(2K*)`` and ``A12 = A21 = 1/(i omega M)``,
isolator by isolator (diagonal blocks): Eqs. (7)-(12). (A massless isolator
has no two-port mobility: its blocks would be infinite.)

Dissipation: a spring k* stretched by ``delta`` absorbs the time-averaged
power ``(omega/2) Im(k*) |delta|^2``. Each spring carries its end's force,
``delta = F / (2K*)``, so the isolator set dissipates

    D = (omega/2) Im(2K*) / |2K*|^2 * sum_l (|F_1l|^2 + |F_2l|^2).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from sandwich.systems import IsolatorSet

from .twoport import TwoPort, diagonal

__all__ = ["isolator_mobility", "isolator_dissipation", "isolator_matrices"]


def isolator_mobility(iso: IsolatorSet, omega: np.ndarray) -> TwoPort:
    """The two-port mobility of a set of identical isolators (Eqs. 7-12).

    Examples
    --------
    >>> iso = IsolatorSet("S2", 1, stiffness=1e4, mass=0.5)
    >>> A = isolator_mobility(iso, np.array([100.0]))
    >>> round(complex(A.A11[0, 0, 0] - A.A12[0, 0, 0]).imag, 12)      # omega / 2K
    0.005
    """
    omega = np.asarray(omega, float)
    mass = 1.0 / (1j * omega * iso.mass)
    spring = 1j * omega / (2.0 * iso.stiffness_complex)
    n = iso.count
    a11 = diagonal(mass + spring, n)
    a12 = diagonal(mass, n)
    return TwoPort(a11, a12, a12.copy(), a11.copy())


def isolator_dissipation(iso: IsolatorSet, omega: np.ndarray, f_in: np.ndarray,
                         f_out: np.ndarray) -> np.ndarray:
    """Time-averaged power dissipated in the isolator set [W], (F,).

    ``f_in`` (F, n) and ``f_out`` (F, n) are the forces applied on the isolators
    at their tops and bottoms; each is its spring's tension.
    """
    k2 = 2.0 * iso.stiffness_complex
    gain = 0.5 * np.asarray(omega, float) * k2.imag / abs(k2) ** 2
    return gain * (np.sum(np.abs(f_in) ** 2, axis=1) + np.sum(np.abs(f_out) ** 2, axis=1))


def isolator_matrices(iso: IsolatorSet):
    """Lumped matrices of the isolators for the full model.

    Three dofs per isolator, (top end, mass, bottom end); the ends are massless.

    Returns
    -------
    K, M : sparse (3 n, 3 n)
    inputs, outputs : sparse (n, 3 n) rows of the top and bottom ends.
    """
    n = iso.count
    k = 2.0 * iso.stiffness_complex
    spring = np.array([[k, -k], [-k, k]])
    K = np.zeros((3, 3), dtype=complex)
    K[:2, :2] += spring
    K[1:, 1:] += spring
    M = np.diag([0.0, iso.mass, 0.0])
    eye = sp.identity(n, format="csr")
    Kg = sp.kron(eye, K, format="csr")
    Mg = sp.kron(eye, M, format="csr")
    top = sp.csr_matrix((np.ones(n), (np.arange(n), 3 * np.arange(n))), shape=(n, 3 * n))
    bottom = sp.csr_matrix((np.ones(n), (np.arange(n), 3 * np.arange(n) + 2)), shape=(n, 3 * n))
    return Kg, Mg, top, bottom
