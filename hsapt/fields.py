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

And HSAPT's skins keep their thickness: a plane-stress skin stiff as ``E``
contracts (``eps_zz = -nu eps_xx``), which moves its bonded face and strains
the core; :func:`skin_poisson_coupling` is that change of ``lambda``, to first
order in the skins' nu.
"""

from __future__ import annotations

import numpy as np

from .basis import gauss

__all__ = ["core_displacements", "plane_mass", "skin_shear_compliance", "skin_poisson_coupling"]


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


def skin_poisson_coupling(sol) -> np.ndarray:
    """Per mode, the first-order change of ``lambda`` [rad^2/s^2] that the skins'
    Poisson effect makes in the plane-stress model with HSAPT's core.

    HSAPT's skins keep their deflection through their thickness and are stiff as
    ``E`` (uniaxial). A plane-stress skin under next to no normal stress of its
    own is stiff as ``E`` only if it contracts, ``eps_zz = -nu eps_xx``: its
    bonded face then moves, z from its mid-line (downwards),

    * top skin (bonded face at z = +d/2): ``dw_t = -nu (u_t' d/2 - w_t'' d^2/8)``;
    * bottom skin (bonded face at z = -d/2): ``dw_b = +nu (u_b' d/2 + w_b'' d^2/8)``,

    and the core between them is strained by it. With ``delta`` that contraction
    (the core's part linear between the faces), the plane model's Rayleigh
    quotient at the mode plus ``delta`` is, to first order,
    ``lambda + 2 [a(phi, delta) - lambda m(phi, delta)]``: the skins' energy is
    HSAPT's (their normal stress vanishes), and since HSAPT's core stresses are
    in equilibrium (``d sigma_zz/dz + d tau_c/dx = 0``), the core's share of
    ``a`` is the work of its face stresses on the faces' motion,

        a = b int (sigma_b dw_b - sigma_t dw_t) dx + b [tau_c c (dw_t + dw_b) / 2]_0^L,
        sigma_t, sigma_b = E_c (w_b - w_t) / c +- c tau_c' / 2,

    while ``m`` is the kinetic cross term (the skins' ``w`` with their
    thickness change, the core's field of :func:`core_displacements` with the
    linear part). First order in the skins' nu; for plane stress only (a
    plane-strain skin is stiffer as ``E / (1 - nu^2)`` as well). Against the
    exact plane solution's own nu effect (the same beam with nu = 0 skins,
    simply supported) it is 84-99 % of that effect where the effect exceeds
    1e-6 (``tests/test_hsapt_fields.py``). Complex for a lossy core
    (unconjugated products)."""
    s, beam = sol.section, sol.beam
    x, wx = _span_quadrature(sol.mesh)
    f = _faces(sol, x)
    c, Ec = s.c, s.Ec
    nt, nb = beam.top.material.nu, beam.bottom.material.nu

    def contraction(at):
        """(dw_t, dw_b, w_t'', w_b'') at the points ``at``."""
        ut1, ub1 = sol.field("ut", at, 1), sol.field("ub", at, 1)
        wt2, wb2 = sol.field("wt", at, 2), sol.field("wb", at, 2)
        return (-nt * (ut1 * s.d_t / 2 - wt2 * s.d_t ** 2 / 8),
                nb * (ub1 * s.d_b / 2 + wb2 * s.d_b ** 2 / 8), wt2, wb2)

    dwt, dwb, wt2, wb2 = contraction(x)
    normal = Ec * (f["wb"] - f["wt"]) / c
    a = ((normal - 0.5 * c * f["tau'"]) * dwb - (normal + 0.5 * c * f["tau'"]) * dwt) @ wx
    ends = np.array([0.0, beam.length])
    et, eb, _, _ = contraction(ends)
    edge = sol.field("tau", ends) * c * (et + eb) / 2
    a = a + edge[:, 1] - edge[:, 0]
    top, bottom = beam.top, beam.bottom
    m = (top.material.rho * top.thickness ** 3 / 24 * nt * f["wt"] * wt2
         + bottom.material.rho * bottom.thickness ** 3 / 24 * nb * f["wb"] * wb2) @ wx
    zg, zw = gauss(4)
    z = 0.5 * c * (1 + zg)
    _, w = core_displacements(sol, x, z, _faces_at=f)
    dwc = dwt[:, :, None] * (1 - z / c) + dwb[:, :, None] * (z / c)
    m = m + beam.core.material.rho * np.einsum("nxz,x,z->n", w * dwc, wx, 0.5 * c * zw)
    return 2.0 * beam.width * (a - sol.eigenvalues * m)
