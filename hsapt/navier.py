"""Closed-form (Navier) modes of a simply supported sandwich beam, from the same functional.

For simply supported ends (w = 0, and no moment, no axial force, d tau_c/dx = 0
at both), the functions

    w_t, w_b = W sin(kappa x),   u_t, u_b = U cos(kappa x),   tau_c = T cos(kappa x),

with kappa = n pi / L, satisfy every edge condition, and the HSAPT functional
decouples per n into a 5 x 5 problem ``(K_n - lambda M_n) [W_t, W_b, U_t, U_b, T] = 0``.
Eliminating T leaves a 4 x 4 symmetric pencil; each n gives four modes (for
n = 0 only u and tau survive: the rigid axial motion and the uniform sliding
mode). The matrices are written out below term by term from the energies, so
they also check the discretized solver's assembly.
"""

from __future__ import annotations

import functools

import numpy as np
import scipy.linalg as sla

from sandwich.model import Beam

from .section import Section

__all__ = ["navier_matrices", "navier_modes", "navier_lowest", "eigvals"]


def eigvals(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``scipy.linalg.eigvals(a, b)``, the same LAPACK ``ggev`` call with the same
    workspace and the same ``alpha / beta``, without scipy's checks and wrappers:
    32 against 113 us for the 4 x 4 pencils here, of which a default HSAPT mesh asks
    about 70 for a beam (``navier_lowest``, uncached for each new beam: a Monte Carlo
    sample's raft). Bit for bit scipy's (``tests/test_hsapt_navier.py``).

    Examples
    --------
    >>> eigvals(np.diag([2.0, 6.0]), np.diag([1.0, 2.0])).real.tolist()
    [2.0, 3.0]
    """
    ggev, = sla.get_lapack_funcs(("ggev",), (a, b))
    lwork = ggev(a, b, lwork=-1)[-2][0].real.astype(np.int_)
    if ggev.typecode in "cz":
        alpha, beta, _, _, _, info = ggev(a, b, 0, 0, lwork, 0, 0)
    else:
        alphar, alphai, beta, _, _, _, info = ggev(a, b, 0, 0, lwork, 0, 0)
        alpha = alphar + 1j * alphai
    if info != 0:
        raise np.linalg.LinAlgError(f"generalized eig algorithm (ggev) failed: info {info}")
    w = np.empty_like(alpha)
    finite = beta != 0
    w[finite] = alpha[finite] / beta[finite]
    zero = alpha == 0
    w[~zero & ~finite] = np.inf
    w[zero & ~finite] = np.nan if np.all(alpha.imag == 0) else complex(np.nan, np.nan)
    return w


def navier_matrices(s: Section, n: int) -> tuple[np.ndarray, np.ndarray]:
    """K_n, M_n (5 x 5) for the dofs [W_t, W_b, U_t, U_b, T], per unit length / 2.

    Every term below is an energy density integrated against sin^2 or cos^2 over
    the span (both L/2 for n >= 1; the common factor L/2 is dropped).
    """
    k = n * np.pi / s.L
    b, c = s.b, s.c
    K = np.zeros((5, 5), dtype=complex)
    # skins: 1/2 EI (w'')^2 and 1/2 EA (u')^2
    K[0, 0] += s.EI_t * k ** 4
    K[1, 1] += s.EI_b * k ** 4
    K[2, 2] += s.EA_t * k ** 2
    K[3, 3] += s.EA_b * k ** 2
    # core transverse normal: b E_c/(2c) (w_b - w_t)^2
    kc = b * s.Ec / c
    K[0, 0] += kc
    K[1, 1] += kc
    K[0, 1] -= kc
    K[1, 0] -= kc
    # coupling b tau g, g = u_b - u_t + a_t w_t' + a_b w_b'  (w' = kappa W cos)
    gvec = np.array([s.a_t * k, s.a_b * k, -1.0, 1.0])
    K[4, :4] += b * gvec
    K[:4, 4] += b * gvec
    # -b c tau^2/(2G) - b c^3 tau'^2 / (24 E_c)   (tau' = -kappa T sin)
    K[4, 4] -= b * (c / s.Gc + c ** 3 * k ** 2 / (12.0 * s.Ec))

    M = np.zeros((5, 5))
    M[0, 0] += s.m_t
    M[1, 1] += s.m_b
    M[2, 2] += s.m_t
    M[3, 3] += s.m_b
    # core: m_c/3 (a^2 + a b + b^2) for (w_t, w_b) and for (u_tf, u_bf)
    mc3 = s.m_c / 3.0
    S = np.array([[1.0, 0.5], [0.5, 1.0]])
    M[np.ix_([0, 1], [0, 1])] += mc3 * S
    # u_tf = U_t - (d_t/2) kappa W_t, u_bf = U_b + (d_b/2) kappa W_b  (all times cos)
    T = np.zeros((2, 5))
    T[0, 2], T[0, 0] = 1.0, -0.5 * s.d_t * k
    T[1, 3], T[1, 1] = 1.0, 0.5 * s.d_b * k
    M += mc3 * T.T @ S @ T
    return K, M


def _family(s: Section, n: int) -> np.ndarray:
    """The Navier eigenvalues of half-wave number n (complex)."""
    K, M = navier_matrices(s, n)
    keep = [0, 1, 2, 3, 4] if n else [2, 3, 4]
    K, M = K[np.ix_(keep, keep)], M[np.ix_(keep, keep)]
    # condense the massless shear stress
    Kd, kdt, ktt = K[:-1, :-1], K[:-1, -1], K[-1, -1]
    Kc = Kd - np.outer(kdt, kdt) / ktt
    Md = M[:-1, :-1]
    # an eigenvalue of (Kc, Md) comes out with an absolute error of about eps times the
    # largest, and one of the inverse pencil (Md, Kc) likewise: each eigenvalue is taken
    # from the pencil in which it is the larger (the flexural one of a 2 m beam, 1e7
    # below the core's thickness mode, was 1.3e-9 off directly; the nightly Hypothesis
    # profile found it against HSAPT, which agreed with the inverse to 3e-11)
    direct = eigvals(Kc, Md)
    inverse = 1.0 / eigvals(Md, Kc)
    direct, inverse = direct[np.argsort(direct.real)], inverse[np.argsort(inverse.real)]
    middle = np.sqrt(abs(direct[0]) * abs(direct[-1]))
    return np.where(np.abs(direct) < middle, inverse, direct)


def navier_family(s: Section, n: int) -> list[float]:
    """``Re lambda`` of the Navier eigenvalues of half-wave number n (n = 0: the
    uniform modes, the rigid axial one included as 0)."""
    return [float(v.real) for v in _family(s, n)]


def navier_modes(beam: Beam, n_max: int) -> list[tuple[float, complex, int]]:
    """All Navier eigenvalues for n = 0 .. n_max, as (Re lambda, lambda, n), sorted.

    The rigid axial motion (n = 0, lambda = 0) is included.
    """
    s = Section.of(beam)
    out = []
    for n in range(0, n_max + 1):
        for v in _family(s, n):
            out.append((float(v.real), complex(v), n))
    out.sort(key=lambda t: t[0])
    return out


@functools.lru_cache(maxsize=64)
def navier_lowest(s: Section, count: int) -> tuple[tuple[float, int], ...]:
    """The ``count`` smallest ``Re lambda`` of the elastic Navier modes (the rigid
    axial motion left out), ascending, each with its half-wave number. Cached: a
    solve asks for it twice (the default mesh's half-waves, the dense solve's cut
    hint), 3-5 ms each."""
    uniform = navier_family(s, 0)  # the rigid axial motion (0 to round-off) left out
    found: list[tuple[float, int]] = [(v, 0) for v in uniform if v > 1e-9 * max(uniform)]
    m = 0
    while True:
        m += 1
        values = navier_family(s, m)
        found.sort()
        if len(found) >= count and min(values) > found[count - 1][0]:
            return tuple(found[:count])
        found.extend((v, m) for v in values)
