"""The weak forms of plane elastodynamics, one layer at a time.

With ``b`` the out-of-plane thickness (the beam width), the strain energy and
the kinetic energy of a layer occupying Omega are

    a(u, v) = int_Omega b sigma(u) : eps(v) dA,        m(u, v) = int_Omega b rho u . v dA,

``sigma`` as in :mod:`fem.constitutive` (the plain form with the normal
stiffness ``C11, C12, C22``, which also covers the antiplane core). The B-bar variant evaluates the
volumetric part with the element mean of the dilatation,
``Pi(tr eps) = int_e tr eps dA / |e|`` (Hughes' B-bar, the treatment of
Abaqus' fully integrated CPE4), and the deviatoric part with the strain
itself. The parameters (``C11``, ``C12``, ``C22``, ``G``; ``kappa``, ``mu``, ``d`` for
B-bar; ``rho``, ``b``) come in ``w``, for the B-bar also the quadrature weights ``dx`` of the
basis, through which the element mean is taken.
"""

from __future__ import annotations

import numpy as np
from skfem import BilinearForm
from skfem.helpers import dot

__all__ = ["stiffness", "stiffness_bbar", "mass", "strains", "element_mean"]


def strains(u):
    """(eps_xx, eps_yy, gamma_xy) of a vector field at the quadrature points."""
    g = u.grad
    return g[0, 0], g[1, 1], g[0, 1] + g[1, 0]


def element_mean(f, w):
    """The mean of ``f`` over each element, broadcast back to its quadrature points."""
    dx = np.asarray(w.dx)
    return np.sum(f * dx, axis=-1, keepdims=True) / np.sum(dx, axis=-1, keepdims=True)


@BilinearForm
def stiffness(u, v, w):
    """b [C11 exx exx + C12 (exx eyy + eyy exx) + C22 eyy eyy + G gamma gamma]."""
    exu, eyu, gu = strains(u)
    exv, eyv, gv = strains(v)
    return w.b * (w.C11 * exu * exv + w.C12 * (exu * eyv + eyu * exv) + w.C22 * eyu * eyv
                  + w.G * gu * gv)


@BilinearForm
def stiffness_bbar(u, v, w):
    """b [kappa Pi(tr eps(u)) Pi(tr eps(v)) + 2 mu (eps_n(u) : eps_n(v) - tr tr / d) + G gamma gamma]."""
    exu, eyu, gu = strains(u)
    exv, eyv, gv = strains(v)
    tru, trv = exu + eyu, exv + eyv
    return w.b * (w.kappa * element_mean(tru, w) * element_mean(trv, w)
                  + 2.0 * w.mu * (exu * exv + eyu * eyv - tru * trv / w.d)
                  + w.G * gu * gv)


@BilinearForm
def mass(u, v, w):
    """b rho u . v (the consistent mass)."""
    return w.b * w.rho * dot(u, v)
