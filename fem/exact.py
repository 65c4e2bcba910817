"""Exact plane-elasticity modes of a simply supported layered beam (no mesh).

With both end faces held vertically and free horizontally (the FE model's
``simply-supported``: ``u_y = 0`` and ``sigma_xx = 0`` at x = 0, L), plane
elasticity separates exactly (Pagano's approach, here for free vibration):

    u_x = U(y) cos(k x),   u_y = V(y) sin(k x),   k = n pi / L,  n = 0, 1, 2, ...

In each layer, with ``C11 = C22 = lam + 2 mu``, ``C12 = lam`` (:mod:`fem.constitutive`;
for the antiplane core ``C11 = C12 = 0``, ``C22 = E``),
shear modulus G and the stress amplitudes ``T`` (of tau_xy, times cos) and
``S`` (of sigma_yy, times sin), equilibrium and the constitutive law give the
first-order system ``s' = A s`` for ``s = (U, V, T, S)``:

    U' = T / G - k V
    V' = (S + k C12 U) / C22
    T' = (k^2 (C11 - C12^2 / C22) - rho omega^2) U - (k C12 / C22) S
    S' = k T - rho omega^2 V

The layers are chained by their transfer matrices ``exp(A d)`` (displacements
and tractions continuous at the bonded interfaces); the faces are traction
free (``T = S = 0``), so omega is a natural frequency where the 2 x 2 block
of the chain that maps (U, V) at the bottom face to (T, S) at the top face is
singular. For n = 0 only u_x remains (U, T: thickness-shear modes). Roots
are bracketed on a fine frequency grid and polished by Brent's method; with
lossy layers (complex moduli) each elastic root is continued to the complex
eigenvalue ``lambda = omega^2`` by the secant method.

This is a reference for the FE model (and for any beam theory): no
discretization at all, only the plane idealisation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from sandwich.model import Beam

from .constitutive import layer_moduli

__all__ = ["simply_supported_modes", "ExactMode", "expm_stack"]


@dataclass(frozen=True)
class ExactMode:
    """One exact mode: wave number index n, branch (0 lowest), eigenvalue."""

    n: int
    branch: int
    eigenvalue: complex

    @property
    def frequency_hz(self) -> float:
        return float(np.sqrt(max(self.eigenvalue.real, 0.0)) / (2 * np.pi))

    @property
    def loss_factor(self) -> float:
        lam = complex(self.eigenvalue)
        return lam.imag / lam.real if lam.real > 0 else 0.0


#: Coefficients of the [13/13] Pade approximant of exp and the largest 1-norm it takes
#: unscaled (Higham, "The scaling and squaring method for the matrix exponential
#: revisited", SIAM J. Matrix Anal. Appl. 26 (2005), Table 2.3 and Eq. (2.12)).
_PADE13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
           1187353796428800.0, 129060195264000.0, 10559470521600.0, 670442572800.0,
           33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0)
_THETA13 = 5.371920351148152


def expm_stack(A: np.ndarray) -> np.ndarray:
    """``exp`` of each matrix of a stack ``(N, m, m)``, real or complex.

    Scaling and squaring with the [13/13] Pade approximant (Higham 2005), each
    matrix scaled by its own power of two, every step a stacked NumPy product or
    solve. ``scipy.linalg.expm`` takes stacks too but works through them one matrix
    at a time: for the characteristic function's 2000 small matrices per layer and
    wave number that loop was 90 % of :func:`simply_supported_modes` (1.5 s for the
    Appendix B beam to 12 kHz, 0.4 s now); the two agree to 4e-14 relative on the
    layers' matrices (``tests/test_fem_exact.py``).

    Examples
    --------
    >>> A = np.array([[[0.0, 1.0], [-1.0, 0.0]], [[2.0, 0.0], [0.0, -3.0]]])
    >>> E = expm_stack(A)
    >>> bool(np.allclose(E[0], [[np.cos(1), np.sin(1)], [-np.sin(1), np.cos(1)]]))
    True
    >>> bool(np.allclose(np.diag(E[1]), np.exp([2.0, -3.0])))
    True
    """
    A = np.asarray(A)
    b = _PADE13
    norm = np.abs(A).sum(axis=-2).max(axis=-1)  # the 1-norm of each matrix
    with np.errstate(divide="ignore"):
        s = np.maximum(0, np.ceil(np.log2(norm / _THETA13))).astype(int)
    A = A / np.ldexp(1.0, s)[:, None, None]
    eye = np.eye(A.shape[-1])
    A2 = A @ A
    A4 = A2 @ A2
    A6 = A4 @ A2
    U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2)
             + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
    V = (A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2)
         + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye)
    X = np.linalg.solve(V - U, V + U)
    for j in range(int(s.max(initial=0))):
        more = s > j
        X[more] = X[more] @ X[more]
    return X


def _layers(beam: Beam, plane: str, complex_moduli: bool, core: str = "plane"):
    out = []
    for name in ("bottom", "core", "top"):  # bottom face upwards
        layer = getattr(beam, name)
        m = layer_moduli(beam, name, plane, core)
        f = (1 + 1j * layer.material.eta) if complex_moduli else 1.0
        out.append((m.C11 * f, m.C12 * f, m.C22 * f, m.G * f, m.rho, layer.thickness))
    return out


def _characteristic(layers, k: float, omega2, scale: float):
    """det of the (T, S) <- (U, V) block of the chained transfer matrix (n >= 1),
    or its (T <- U) entry (k = 0), at each value of ``omega2`` (vectorised);
    stresses scaled by ``scale``."""
    w = np.atleast_1d(omega2)
    dtype = complex if (np.iscomplexobj(w) or any(np.iscomplexobj(l[0]) for l in layers)) \
        else float
    Phi = np.broadcast_to(np.eye(4, dtype=dtype), (w.size, 4, 4))
    for C11, C12, C22, G, rho, d in layers:
        A = np.zeros((w.size, 4, 4), dtype=dtype)
        A[:, 0, 1] = -k
        A[:, 0, 2] = scale / G
        A[:, 1, 0] = k * C12 / C22
        A[:, 1, 3] = scale / C22
        A[:, 2, 0] = (k * k * (C11 - C12 * C12 / C22) - rho * w) / scale
        A[:, 2, 3] = -k * C12 / C22
        A[:, 3, 1] = -rho * w / scale
        A[:, 3, 2] = k
        Phi = expm_stack(A * d) @ Phi
    if k == 0.0:
        out = Phi[:, 2, 0]
    else:
        out = Phi[:, 2, 0] * Phi[:, 3, 1] - Phi[:, 2, 1] * Phi[:, 3, 0]
    return out if np.ndim(omega2) else out[0]


def simply_supported_modes(beam: Beam, f_max: float, *, plane: str = "strain",
                           n_grid: int = 2000, core: str = "plane",
                           n_max: int | None = None) -> list[ExactMode]:
    """Every exact mode below ``f_max`` [Hz] of the simply supported beam.

    Parameters
    ----------
    beam : Beam
    f_max : float
        Highest frequency sought [Hz] (of the elastic problem).
    plane : str
        ``strain`` or ``stress``.
    n_grid : int
        Points of the frequency grid on which roots are bracketed, per wave number.
    core : str
        ``plane`` or ``antiplane`` (HSAPT's core idealisation,
        :mod:`fem.constitutive`). The antiplane continuum has core modes below
        any frequency at large enough wave numbers, so it needs ``n_max``.
    n_max : int, optional
        Highest wave number index n; default: until a wave number has no
        mode below ``f_max``.

    Returns
    -------
    list of ExactMode
        Ascending in frequency, the rigid axial motion (n = 0, lambda = 0)
        excluded. Eigenvalues are complex when a layer is lossy.

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> st = Material("st", 200e9, 0.0, 7800.0)
    >>> bar = Beam("bar", 1.0, 0.01, Layer(st, 0.01), Layer(st, 0.01), Layer(st, 0.01))
    >>> modes = simply_supported_modes(bar, 3000.0, plane="stress")
    >>> m = [m for m in modes if m.n == 1 and m.branch == 1][0]   # the first axial mode
    >>> round(float(m.frequency_hz / (np.sqrt(200e9 / 7800.0) / 2)), 6)
    1.0
    """
    if core == "antiplane" and n_max is None:
        raise ValueError("the antiplane core has modes below any f_max at large wave "
                         "numbers: give n_max")
    elastic = _layers(beam, plane, False, core)
    lossy = _layers(beam, plane, True, core) if beam.is_lossy else None
    scale = max(max(l[0], l[2]) for l in elastic)
    grid = (2 * np.pi * np.linspace(0.0, f_max, n_grid)) ** 2
    grid[0] = (2 * np.pi * f_max * 1e-6) ** 2  # skip the rigid axial root at 0
    out = []
    n = 0
    while n_max is None or n <= n_max:
        k = n * np.pi / beam.length
        vals = _characteristic(elastic, k, grid, scale)
        roots = []
        for a in np.flatnonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0):
            roots.append(brentq(lambda w2: _characteristic(elastic, k, w2, scale),
                                grid[a], grid[a + 1], xtol=1e-14 * grid[a + 1], rtol=1e-15,
                                maxiter=200))
        if not roots and n > 0:
            break  # even the lowest branch of this wave number lies above f_max
        for b, w2 in enumerate(roots):
            lam = complex(w2)
            if lossy is not None:
                lam = _secant(lambda z: _characteristic(lossy, k, z, scale), lam)
            out.append(ExactMode(n, b, lam))
        n += 1
    return sorted(out, key=lambda m: m.eigenvalue.real)


def _secant(g, z0: complex, tol: float = 1e-14, max_iter: int = 100) -> complex:
    """A root of the analytic function g near z0 (secant method)."""
    z1 = z0 * (1 + 1e-3j)
    g0, g1 = g(z0), g(z1)
    for _ in range(max_iter):
        if g1 == g0:
            break
        z2 = z1 - g1 * (z1 - z0) / (g1 - g0)
        if abs(z2 - z1) <= tol * abs(z2):
            return z2
        z0, g0, z1, g1 = z1, g1, z2, g(z2)
    return z1
