"""The through-depth displacement field of an HSAPT mode, and its kinetic energy.

HSAPT's stiffness is that of a core whose displacements follow from its
equilibrated stresses (``DERIVATION.md``, section 10): the vertical
displacement quadratic in depth (K1) and, from a shear strain ``tau_c / G_c``
uniform through the depth, the axial one cubic,

    w_c(x, z) = w_t (1 - s) + w_b s + tau_c' z (c - z) / (2 E_c),
    u_c(x, z) = u_tf + z tau_c / G_c - w_t' (z - z^2 / (2 c)) - w_b' z^2 / (2 c)
                - tau_c'' (c z^2 / 2 - z^3 / 3) / (2 E_c),

``s = z / c``, z from the core's top face. Its kinetic energy, though, is
that of displacements *linear* between the faces. :func:`plane_mass` is the
mass Gram matrix of the modes' own fields instead: Euler-Bernoulli skins with
their rotary inertia, and the core's field above. The plane model with
HSAPT's (antiplane) core has the strain energy HSAPT has at these fields
(the core's mixed functional equals the core's strain energy at the field its
stresses produce; exactly for the continuous solution, to the mesh's error for
the discrete one, whose tau_c' jumps at the nodes), so ``lambda_n / T_nn`` (T from :func:`plane_mass`, modes
normalised to HSAPT's own mass) is the Rayleigh quotient of the plane model at
HSAPT's mode: to first order, the frequency the plane model gives that mode.

The skins are shear-rigid in HSAPT; a plane skin is not. Their shear stresses,
from each skin's equilibrium with its Euler-Bernoulli axial stress (zero on the
outer face, the core's shear stress on the bonded one), carry the complementary
energy of :func:`skin_shear_compliance`; the compliance it adds lowers a mode's
``omega^2`` by about that energy over the mode's strain energy (Timoshenko's
correction, for the section's shear carried through the skins and for each
skin's own bending alike).
"""

from __future__ import annotations

import numpy as np

from .basis import gauss

__all__ = ["core_displacements", "plane_mass", "skin_shear_compliance"]


def _faces(sol, x: np.ndarray) -> dict:
    f = {n: sol.field(n, x) for n in ("wt", "wb", "ut", "ub", "tau")}
    f.update({n + "'": sol.field(n, x, 1) for n in ("wt", "wb", "tau")})
    f["tau''"] = sol.field("tau", x, 2)
    s = sol.section
    f["utf"] = f["ut"] - 0.5 * s.d_t * f["wt'"]
    f["ubf"] = f["ub"] + 0.5 * s.d_b * f["wb'"]
    return f


def core_displacements(sol, x: np.ndarray, z: np.ndarray, _faces_at=None):
    """``(u_c, w_c)`` of every mode at the points ``x`` along the span and depths
    ``z`` below the core's top face [m]: arrays (n_modes, len(x), len(z)),
    complex when the core is lossy (its moduli are)."""
    x = np.atleast_1d(np.asarray(x, float))
    z = np.atleast_1d(np.asarray(z, float))
    f = _faces(sol, x) if _faces_at is None else _faces_at
    s = sol.section
    c, E, G = s.c, s.Ec, s.Gc
    Z = z[None, None, :]

    def a(name):
        return f[name][:, :, None]

    w = a("wt") * (1 - Z / c) + a("wb") * Z / c + a("tau'") * Z * (c - Z) / (2 * E)
    u = (a("utf") + Z * a("tau") / G - a("wt'") * (Z - Z ** 2 / (2 * c))
         - a("wb'") * Z ** 2 / (2 * c) - a("tau''") * (c * Z ** 2 / 2 - Z ** 3 / 3) / (2 * E))
    return u, w


def plane_mass(sol) -> np.ndarray:
    """The unconjugated mass Gram matrix ``int rho (u_i u_j + w_i w_j) dA`` (times
    the width) of the modes' plane fields: each skin ``u - z w'``, ``w``; the core
    as :func:`core_displacements`. Exact quadrature in depth; along the span, per
    element, exact for the products of the fields' polynomials."""
    s, beam = sol.section, sol.beam
    x, wx = _span_quadrature(sol.mesh)
    f = _faces(sol, x)
    # the core field is a polynomial of degree 3 in depth: 4 points integrate its squares
    zg, zw = gauss(4)
    z = 0.5 * s.c * (1 + zg)
    u, w = core_displacements(sol, x, z, _faces_at=f)
    wz = 0.5 * s.c * zw
    rho_c = beam.core.material.rho
    top, bottom = beam.top, beam.bottom

    def gram(a, weight):
        return (a * weight) @ a.T

    T = gram(f["ut"], wx) + gram(f["wt"], wx)
    T = T * (top.material.rho * top.thickness)
    T = T + top.material.rho * top.thickness ** 3 / 12 * gram(f["wt'"], wx)
    T = T + bottom.material.rho * bottom.thickness * (gram(f["ub"], wx) + gram(f["wb"], wx))
    T = T + bottom.material.rho * bottom.thickness ** 3 / 12 * gram(f["wb'"], wx)
    wxz = (wx[:, None] * wz[None, :]).ravel()
    n = u.shape[0]
    T = T + rho_c * (gram(u.reshape(n, -1), wxz) + gram(w.reshape(n, -1), wxz))
    return beam.width * T


def _span_quadrature(mesh, extra: int = 4):
    """Gauss points and weights along the span, ``p + extra`` per element."""
    xi, wi = gauss(mesh.p + extra)
    x = (mesh.nodes[:-1, None] + 0.5 * (1 + xi[None, :]) * mesh.lengths[:, None]).ravel()
    wx = (0.5 * wi[None, :] * mesh.lengths[:, None]).ravel()
    return x, wx


def skin_shear_compliance(sol) -> np.ndarray:
    """Per mode, ``int tau_s^2 / G_s dA`` over both skins (times the width: twice
    the complementary energy), tau_s the skins' shear stress in equilibrium with
    their axial stress ``E (u - z w'')``, z from each skin's mid-line (downwards):

    * top skin (outer face at z = -d/2):
      ``tau_s = -E [u_t'' (z + d/2) - w_t''' (z^2 - d^2/4) / 2]``;
    * bottom skin (outer face at z = +d/2):
      ``tau_s = -E [u_b'' (z - d/2) - w_b''' (z^2 - d^2/4) / 2]``,

    zero on each outer face and, by the skin's axial equilibrium, the core's
    shear stress on the bonded one (statically: the skin's axial inertia is left
    out). ``-Re(compliance) / (2 Re lambda)`` is the relative frequency
    correction it makes to first order. With the real moduli (the skins' loss
    factors are left out of this estimate)."""
    beam = sol.beam
    x, wx = _span_quadrature(sol.mesh)
    zg, zw = gauss(3)  # tau_s^2 is of degree 4 through the skin
    out = 0.0
    for layer, u, w, outer in ((beam.top, "ut", "wt", -1.0), (beam.bottom, "ub", "wb", 1.0)):
        d, E, G = layer.thickness, layer.material.E, layer.material.G
        u2, w3 = sol.field(u, x, 2), sol.field(w, x, 3)
        for z, wz in zip(0.5 * d * zg, 0.5 * d * zw):
            tau = -E * (u2 * (z - outer * d / 2) - w3 * (z * z - d * d / 4) / 2)
            out = out + (tau * tau * (wz / G)) @ wx
    return beam.width * out
