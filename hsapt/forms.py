"""The HSAPT energies as bilinear forms (see ``DERIVATION.md`` in this package).

Each form is a list of terms ``(coefficient, A, B)`` meaning
``coefficient * A(delta) * B(Delta)`` integrated over the element, where A and
B are *generalized quantities*: linear maps from an element's degrees of
freedom to a field value at the quadrature points (``w_t''``, ``tau_c``,
the shear compatibility ``g`` ...). The physics lives here and nowhere else;
:mod:`hsapt.assembly` only integrates and assembles.

Unknowns: skin mid-line deflections w_t, w_b and axial displacements u_t, u_b,
and the core shear stress tau_c (uniform through the depth).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .section import Section

__all__ = ["Quantities", "stiffness_terms", "mass_terms"]


@dataclass(frozen=True)
class Quantities:
    """Field values and derivatives at quadrature points, as (n_q, n_dof) maps."""

    wt: np.ndarray
    dwt: np.ndarray
    ddwt: np.ndarray
    wb: np.ndarray
    dwb: np.ndarray
    ddwb: np.ndarray
    ut: np.ndarray
    dut: np.ndarray
    ub: np.ndarray
    dub: np.ndarray
    tau: np.ndarray
    dtau: np.ndarray


def shear_compatibility(q: Quantities, s: Section) -> np.ndarray:
    """g = u_b - u_t + (c + d_t)/2 w_t' + (c + d_b)/2 w_b'.

    The relative slip of the two core faces that a rigid-in-shear core would
    impose; the core's constitutive equation reads g = c tau/G - c^3 tau''/(12 E_c)
    (Eq. 24 of the paper).
    """
    return q.ub - q.ut + s.a_t * q.dwt + s.a_b * q.dwb


def stiffness_terms(q: Quantities, s: Section) -> list[tuple[complex, np.ndarray, np.ndarray]]:
    """Strain energy of the skins plus the core's mixed (Hellinger-Reissner) functional.

    U = 1/2 int [EA_t u_t'^2 + EI_t w_t''^2 + EA_b u_b'^2 + EI_b w_b''^2] dx
        + b int [tau g - c tau^2/(2 G) - c^3 tau'^2/(24 E_c) + E_c (w_b - w_t)^2/(2 c)] dx

    The tau-tau block is negative definite: the functional is a saddle point in tau.
    """
    g = shear_compatibility(q, s)
    squeeze = q.wb - q.wt
    b, c = s.b, s.c
    return [
        (s.EA_t, q.dut, q.dut),
        (s.EI_t, q.ddwt, q.ddwt),
        (s.EA_b, q.dub, q.dub),
        (s.EI_b, q.ddwb, q.ddwb),
        (b, q.tau, g),
        (b, g, q.tau),
        (-b * c / s.Gc, q.tau, q.tau),
        (-b * c ** 3 / (12.0 * s.Ec), q.dtau, q.dtau),
        (b * s.Ec / c, squeeze, squeeze),
    ]


def mass_terms(q: Quantities, s: Section) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Kinetic energy: skins as Euler-Bernoulli beams (no rotary inertia), the core
    with displacements varying linearly between the skin faces.

    T = 1/2 int [m_t (u_t^2 + w_t^2) + m_b (u_b^2 + w_b^2)]' dx
        + m_c/6 int [u_tf^2 + u_tf u_bf + u_bf^2 + w_t^2 + w_t w_b + w_b^2]' dx

    (' = time derivative) with the face displacements u_tf = u_t - d_t/2 w_t'
    and u_bf = u_b + d_b/2 w_b'.
    """
    utf = q.ut - 0.5 * s.d_t * q.dwt
    ubf = q.ub + 0.5 * s.d_b * q.dwb
    k = s.m_c / 3.0
    return [
        (s.m_t, q.ut, q.ut), (s.m_t, q.wt, q.wt),
        (s.m_b, q.ub, q.ub), (s.m_b, q.wb, q.wb),
        (k, utf, utf), (0.5 * k, utf, ubf), (0.5 * k, ubf, utf), (k, ubf, ubf),
        (k, q.wt, q.wt), (0.5 * k, q.wt, q.wb), (0.5 * k, q.wb, q.wt), (k, q.wb, q.wb),
    ]


def integrate(terms, weights: np.ndarray) -> np.ndarray:
    """Sum of coefficient * A^T diag(weights) B over the terms."""
    out = None
    for coef, A, B in terms:
        block = coef * (A.T * weights) @ B
        out = block if out is None else out + block
    return out
