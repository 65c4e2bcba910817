"""The projection count: lossy pencils whose spectrum is too dense for the continuation.

Where the gaps of the elastic spectrum are too narrow for the crossing bound
of :mod:`sandwich.spectrum` (high modes, whose relative spacing falls below
``eta_max / 2``; a very lossy layer), the lossy stiffness is projected on
*every* elastic mode below a Sturm-counted cut ``lam_next``, the small
projected pencil is counted densely, and a continuation in the coupling to
the modes left out shows that no eigenvalue crosses the cut on the way from
the block-diagonal pencil to the whole one (:func:`projection_count`).

In the M-orthonormal elastic modal basis the lossy pencil is
``[[P11, i C12], [i C21, Lambda_2 + i C22]]``. The coupling enters at second
order, through ``E = Lambda_1^(-1/2) C12 Lambda_2^(-1/2)``. Every pencil with
``0 <= K_I <= eta_max K_R`` has ``||E|| <= eta_max / 2``, the worst case, which
for a very lossy layer is too large for any cut. What matters is the coupling of
the modes *near the cut*, which to the modes far above it is weak; and
``E E^T`` is computable from the kept modes alone (:func:`coupling_matrix`):
with the residual ``R = K_I Phi_1 - M Phi_1 C11 = M Phi_2 C21`` of the kept
modes and a shift ``s < 0``,

    R^T (K_R - s M)^-1 R = C12 (Lambda_2 - s)^-1 C21,

and ``Lambda_2^-1 <= (1 + |s| / lam_next) (Lambda_2 - s)^-1`` since every
left-out eigenvalue is at least ``lam_next``; one block solve with the
factorization the elastic solve already has.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np
import scipy.linalg as sla

from .inertia import IncompleteSpectrum

__all__ = ["PROJECTION_LIMIT", "projection_count", "projection_cuts", "coupling_matrix",
           "KeptModes", "frobenius_norms", "sampled_bound", "BoundNotMet",
           "psd_sqrt"]

#: The sampled projection bound must stay below this (:func:`projection_count`).
PROJECTION_LIMIT = 0.8


class KeptModes:
    """The elastic modes a projection count keeps: every one below a cut.

    ``solve_below(cut) -> (lam, Phi)`` gives every elastic mode below ``cut``
    (M-orthonormal, Sturm-counted). The modes of the highest cut asked so far
    are kept, so that a lower cut takes its modes from them without a solve.
    """

    def __init__(self, solve_below: Callable[[float], tuple[np.ndarray, np.ndarray]]):
        self._solve_below = solve_below
        self.cut = -math.inf
        self.lam = self.Phi = None

    def below(self, cut: float) -> tuple[np.ndarray, np.ndarray]:
        """``(lam, Phi)``: every elastic mode below ``cut``."""
        if cut > self.cut:
            self.lam, self.Phi = self._solve_below(cut)
            self.cut = cut
        keep = self.lam < cut
        return self.lam[keep], self.Phi[:, keep]


def coupling_matrix(Phi1: np.ndarray, lam1: np.ndarray, KI_Phi1: np.ndarray, M_Phi1: np.ndarray,
                    solve: Callable[[np.ndarray], np.ndarray], shift: float, lam_next: float
                    ) -> np.ndarray:
    """``Gamma >= E E^T``: the coupling of the kept modes to the rest, from the kept modes.

    Parameters
    ----------
    Phi1 : ndarray (n, n1), real
        Every elastic mode below ``lam_next``, M-orthonormal (rigid-body modes excluded).
    lam1 : ndarray (n1,)
        Their eigenvalues.
    KI_Phi1, M_Phi1 : ndarray (n, n1)
        The loss stiffness (``Im K``) and the mass applied to ``Phi1``.
    solve : callable
        ``solve(B)``: ``(K_R - shift M)^-1 B`` for a block ``B``.
    shift : float
        Negative.
    lam_next : float

    Returns
    -------
    ndarray (n1, n1)
        ``(1 + |shift| / lam_next) Lambda_1^(-1/2) R^T (K_R - shift M)^-1 R Lambda_1^(-1/2)``
        (module docstring), symmetric positive semi-definite.

    Examples
    --------
    Two decoupled modes: nothing couples the kept one to the other.

    >>> import numpy as np
    >>> K_I = np.diag([0.1, 0.4]); M = np.eye(2)
    >>> solve = lambda B: B / (np.array([1.0, 4.0]) + 0.5)[:, None]
    >>> Phi1 = np.eye(2)[:, :1]
    >>> coupling_matrix(Phi1, np.array([1.0]), K_I @ Phi1, M @ Phi1, solve, -0.5, 2.0)
    array([[0.]])
    """
    if not shift < 0:
        raise ValueError("the shift must be negative")
    KP = np.asarray(KI_Phi1)
    C11 = Phi1.T @ KP
    R = KP - np.asarray(M_Phi1) @ (0.5 * (C11 + C11.T))
    G = R.T @ np.asarray(solve(R))
    scale = 1.0 / np.sqrt(np.asarray(lam1, dtype=float))
    return (1.0 + abs(shift) / lam_next) * (0.5 * (G + G.T)) * scale[:, None] * scale[None, :]


def projection_count(P11: np.ndarray, lam_elastic: np.ndarray, mu: float, eta_max: float,
                     lam_next: float, n_rigid: int = 0, coupling: np.ndarray | None = None
                     ) -> tuple[int, dict]:
    """Eigenvalues of the lossy pencil below ``mu``, from its projection on the elastic modes.

    Let ``Phi_1`` be *every* elastic mode below ``lam_next`` (M-orthonormal,
    rigid-body modes excluded; Sturm-counted), ``P11 = Phi_1^T K Phi_1`` the
    lossy stiffness projected on them (complex, small), and ``Lambda_1`` their
    elastic eigenvalues. The continuation ``t: 0 -> 1`` on the coupling
    (``t C12``) starts from a block-diagonal pencil whose count below ``mu`` is
    that of ``P11`` (dense) plus none of the second block (its real parts are at
    least ``lam_next > mu``). Along ``t`` the loss stiffness is a convex
    combination of ``C`` and its block diagonal, so it stays between 0 and
    ``eta_max`` times the elastic one, and every eigenvalue in the sector
    ``0 <= Im z <= eta_max Re z``. An eigenvalue crosses ``Re z = mu`` only at
    some ``z = mu + i s``, ``0 <= s <= eta_max mu``, where the Schur complement
    ``P11 - z + t^2 C12 (Lambda_2 + i C22 - z)^-1 C21`` is singular, which needs

        rho(R(z) E T(z) E^T) >= 1,   R(z) = Lambda_1^(1/2) (P11 - z)^-1 Lambda_1^(1/2),
                                     T(z) = Lambda_2^(1/2) (Lambda_2 + i C22 - z)^-1 Lambda_2^(1/2).

    ``||T|| <= lam_next / (lam_next - mu)`` (its real part is at least
    ``1 - mu / lam_next``), and ``rho(R E T E^T) = rho(T E^T R E)`` with
    ``||E^T R E|| <= ||Gamma^(1/2) R Gamma^(1/2)||`` for any ``Gamma >= E E^T``
    (the polar factor of ``E``). So no eigenvalue crosses while

        ||Gamma^(1/2) R(z) Gamma^(1/2)|| lam_next / (lam_next - mu) < 1.

    With the worst case ``Gamma = (eta_max / 2)^2 I`` (``coupling`` None) the
    cut needs a relative clearance of about ``eta_max^2 / 4`` from the
    spectrum, where the plain continuation (:func:`crossing_bound`) needs
    ``eta_max / 2``; with ``Gamma`` computed (:func:`coupling_matrix`) the
    smaller of the two bounds is taken. The norm (an upper bound of it: the
    Frobenius norm, at every point at once, :func:`frobenius_norms`; where that
    is not below the limit, ``sqrt(||G||_1 ||G||_inf)``, then the 2-norm) is
    sampled at the imaginary parts of the spectrum of ``P11`` (where it peaks)
    and at points each a fifth of its distance to that spectrum past the one
    before; between two such points the resolvent of a normal ``P11`` grows by at most ``1 / (1 - 1/5) = 1.25``,
    which the limit on the sampled bound, :data:`PROJECTION_LIMIT` = 0.8, covers
    (``P11 = Lambda_1 + i C11`` is close to normal for moderate loss factors; the
    sampling is the one step of the count that is not a strict bound).

    Returns
    -------
    (count, detail)
        Eigenvalues below ``mu``, rigid-body modes included.

    Raises
    ------
    IncompleteSpectrum
        When the bound is not below :data:`PROJECTION_LIMIT`.
    """
    lam1 = np.asarray(lam_elastic, dtype=float)
    d, V = np.linalg.eig(P11)
    count = int(np.count_nonzero(d.real < mu)) + n_rigid
    root = np.sqrt(lam1)
    left = V * root[:, None]
    right = np.linalg.inv(V) * root[None, :]
    worst = (0.5 * eta_max) ** 2
    sides = [(left, right, worst)]
    if coupling is not None and lam1.size:
        half = psd_sqrt(coupling)
        sides.append((half @ left, right @ half, 1.0))
    bound = sampled_bound(d, sides, mu, eta_max, lam_next / (lam_next - mu), "projection")
    detail = {"projected_modes": int(lam1.size),
              "projection_hz": math.sqrt(lam_next) / (2 * math.pi),
              "projection_bound": float(bound), "eta_max": eta_max}
    if coupling is not None:
        detail["coupling"] = "computed"
    return count, detail


class BoundNotMet(IncompleteSpectrum):
    """:func:`sampled_bound` not below :data:`PROJECTION_LIMIT` at a point of the segment
    (a tighter coupling may still close the count; a cut too close to the spectrum to
    sample, the other refusal, is a plain :class:`IncompleteSpectrum`)."""


def psd_sqrt(G: np.ndarray) -> np.ndarray:
    """The symmetric square root of a symmetric positive semi-definite matrix (its negative
    round-off eigenvalues taken as zero)."""
    w, Q = np.linalg.eigh(0.5 * (G + G.T))
    return (Q * np.sqrt(np.clip(w, 0.0, None))[None, :]) @ Q.T

def sampled_bound(d: np.ndarray, sides: list, mu: float, eta_max: float, ratio: float,
                  what: str) -> float:
    """The largest over the sampled segment ``z = mu + i s``, ``0 <= s <= eta_max mu``, of the
    least over ``sides`` of ``c ratio ||left diag(1 / (d - z)) right||`` (an upper bound of it).

    ``d`` is the spectrum of a small diagonalisable pencil ``P = V diag(d) V^-1``; each side
    ``(left, right, c)`` holds the factors of ``X (P - z)^-1 X^T`` with ``V`` and ``V^-1``
    absorbed. The points: ``s = 0``, steps of a fifth of the distance from the point to ``d``
    (:func:`projection_count` on what that covers), and every ``Im d`` in the segment. At
    each point first the Frobenius bound of every side (:func:`frobenius_norms`, every point
    at once); where none is below :data:`PROJECTION_LIMIT`, the sides in the order of those
    bounds, each with the 1-inf bound of the 2-norm, then the 2-norm itself.

    Raises
    ------
    IncompleteSpectrum
        The cut too close to ``d`` to sample; :class:`BoundNotMet` when the bound is not
        below :data:`PROJECTION_LIMIT` at a point (``what`` names the count in the message).
    """
    top = eta_max * mu
    s_grid = [0.0]
    if d.size and top > 0:
        # steps of a fifth of the distance from the point to the spectrum of P11 (more points
        # where the resolvent changes fast, near an eigenvalue), and every Im of it
        while s_grid[-1] < top:
            step = 0.2 * float(np.min(np.abs(d - (mu + 1j * s_grid[-1]))))
            if step <= 1e-6 * top or len(s_grid) > 20000:
                raise IncompleteSpectrum(f"the cut is too close to the spectrum for the "
                                         f"{what} count")
            s_grid.append(min(top, s_grid[-1] + step))
        s_grid = np.unique(np.concatenate([s_grid, np.clip(d.imag, 0.0, top)]))
    s_grid = np.asarray(s_grid, dtype=float)
    inv_all = 1.0 / (d[None, :] - (mu + 1j * s_grid[:, None]))
    # first, at every point at once, each side's Frobenius bound (:func:`frobenius_norms`); only
    # a point where that is not below the limit forms A (the 1-inf bound, then the 2-norm)
    fro = [frobenius_norms(lf, rt, inv_all) * c * ratio for lf, rt, c in sides]
    # the point's bound is the least of its sides' (any side's bound below the limit closes
    # it): only where every side's Frobenius bound fails are the sides refined, in the order
    # of those bounds, until one is below the limit
    here = np.min(np.stack(fro), axis=0)
    for p in np.flatnonzero(here >= PROJECTION_LIMIT):
        for side in np.argsort([f[p] for f in fro], kind="stable"):
            lf, rt, c = sides[side]
            A = (lf * inv_all[p][None, :]) @ rt
            G = np.abs(A)
            # the 1-inf bound of the 2-norm where it suffices, the 2-norm itself where not
            value = math.sqrt(float(G.sum(axis=0).max() * G.sum(axis=1).max())) * c * ratio
            if value >= PROJECTION_LIMIT:
                top_sv = sla.eigh(A.conj().T @ A, eigvals_only=True, subset_by_index=[
                    A.shape[0] - 1, A.shape[0] - 1], check_finite=False)[0]
                value = min(value, math.sqrt(max(float(top_sv), 0.0)) * c * ratio)
            here[p] = min(here[p], value)
            if here[p] < PROJECTION_LIMIT:
                break
        else:
            raise BoundNotMet(f"the {what} bound is {here[p]:.3g} "
                                     f"(>= {PROJECTION_LIMIT}) at the cut")
    return float(np.max(here)) if here.size else 0.0


def frobenius_norms(left: np.ndarray, right: np.ndarray, inv: np.ndarray) -> np.ndarray:
    """An upper bound of ``||left diag(inv[p]) right||_F`` for every row ``p`` of ``inv``.

    ``||A||_F^2 = inv^H H inv`` with ``H = (left^H left) o conj(right right^H)``, the
    Hadamard product of two Gram matrices (positive semi-definite, by Schur's product
    theorem): ``O(n^2)`` a row, where forming ``A`` is ``O(n^3)``. The quadratic form's
    rounding, at most a few ``n eps |inv|^T |H| |inv|``, is added, so that cancellation
    cannot take the result below the norm.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(1)
    >>> L, R = rng.normal(size=(2, 4, 3)) + 1j * rng.normal(size=(2, 4, 3))
    >>> R = R.T
    >>> inv = rng.normal(size=(2, 3)) + 0j
    >>> direct = [np.linalg.norm((L * row[None, :]) @ R) for row in inv]
    >>> bool(np.allclose(frobenius_norms(L, R, inv), direct, rtol=1e-12))
    True
    """
    H = (left.conj().T @ left) * (right @ right.conj().T).conj()
    quad = np.einsum("pj,pj->p", inv.conj(), inv @ H.T).real
    mag = np.abs(inv)
    slack = 8 * H.shape[0] * np.finfo(float).eps * np.einsum("pj,pj->p", mag, mag @ np.abs(H).T)
    return np.sqrt(np.clip(quad, 0.0, None) + slack)


def projection_cuts(r: np.ndarray, mu: float, eta_max: float, computed: bool = False
                    ) -> list[float]:
    """The ``lam_next`` to try for the projection count at ``mu``, fewest modes first.

    Every elastic mode below ``lam_next`` is solved for and projected on, and
    the bound of :func:`projection_count` grows as ``lam_next / (lam_next - mu)``
    times ``g``, about ``max lam / |lam - mu|`` over the candidates ``r`` (real
    parts), times the coupling. With its worst case ``(eta_max / 2)^2`` the
    lowest of ``1.1 mu``, ``1.25 mu``, ``1.5 mu`` whose predicted bound is below
    half of :data:`PROJECTION_LIMIT` comes first; ``2 mu`` is the fall-back.
    With the coupling computed (``computed``; :func:`coupling_matrix`), which
    cannot be predicted before the modes are solved for and is mostly far below
    its worst case, ``1.1 mu``, ``1.5 mu``, ``2 mu``: the elastic solve of a
    projection covers a tenth more of the spectrum than the cut, not twice it.

    Examples
    --------
    >>> def cuts(*a): return [round(c, 9) for c in projection_cuts(*a)]
    >>> cuts(np.array([1.0, 1.2, 2.0]), 1.5, 0.05)  # far from the cut
    [1.65, 3.0]
    >>> cuts(np.array([1.0, 1.499, 2.0]), 1.5, 0.05)  # near it
    [3.0]
    >>> cuts(np.array([1.0, 1.499, 2.0]), 1.5, 0.05, True)  # the coupling computed
    [1.65, 2.25, 3.0]
    """
    if computed:
        return [1.1 * mu, 1.5 * mu, 2.0 * mu]
    r = np.asarray(r, dtype=float)
    g = float(np.max(r / np.abs(r - mu))) if r.size else 1.0
    for c in (1.1, 1.25, 1.5):
        if g * (0.5 * eta_max) ** 2 * c / (c - 1.0) < 0.5 * PROJECTION_LIMIT:
            return [c * mu, 2.0 * mu]
    return [2.0 * mu]
