"""The window count: a lossy pencil's count below a cut from the elastic modes near the cut.

The continuation of :mod:`sandwich.spectrum` needs a gap of about ``eta_max / 2``
(relative) in the elastic spectrum on each side of the cut; the projection count
(:mod:`sandwich.projection`) needs every elastic mode below the cut. The window
count needs only the elastic modes near it, in a window ``[a, b)`` around the
cut ``mu`` wide enough for the loss factors, plus two Sturm counts.

In the M-orthonormal elastic modal basis the lossy pencil is ``Lambda + i C``,
``0 <= C <= eta_max Lambda``. Split the modes into the window ``W`` (every
elastic eigenvalue in ``[a, b)``: ``N(b) - N(a)`` of them by two Sturm counts,
all computed) and the rest ``O`` (below ``a`` or from ``b`` up), and continue
in ``t`` from the block-diagonal pencil (``C_WO`` times ``t``) to the whole one;
its loss stiffness stays between 0 and ``eta_max Lambda`` (a convex combination
of ``C`` and ``(C + J C J) / 2``, ``J = diag(I_W, -I_O)``), so every eigenvalue
stays in the sector ``0 <= Im z <= eta_max Re z`` and crosses ``Re z = mu`` only
at some ``z = mu + i s``, ``0 <= s <= eta_max mu``.

**The rest, alone.** With ``D = |Lambda_O - mu|^(1/2)`` and
``C_OO = (eta_max / 2) Lambda_O + C'``, ``-(eta_max / 2) Lambda_O <= C' <=
(eta_max / 2) Lambda_O``,

    D^-1 (Lambda_O + i C_OO - z) D^-1 = Q + i D^-1 C' D^-1,

``Q`` diagonal with real part ``sign(lambda - mu)`` (``|Q_kk| >= 1``) and
``||D^-1 C' D^-1|| <= q = (eta_max / 2) max_O lambda / |lambda - mu|``. For
``q < 1`` the block is invertible on the segment, with

    ||D (Lambda_O + i C_OO - z)^-1 D|| <= 1 / (1 - q),

and the same holds for ``s C_OO``, ``0 <= s <= 1``: continued from its elastic
part, the block has exactly ``N(a)`` eigenvalues below ``mu``. The worst
``lambda`` of ``O`` are ``a`` and ``b``; with ``a = mu / (1 + h)``,
``b = mu / (1 - h)`` and ``h = eta_max / (2 q)``, ``q`` is the chosen
:data:`WINDOW_Q` (:func:`window_edges`).

**The coupling.** At ``t = 0`` the count below ``mu`` is ``N(a)`` plus that of
``P = Lambda_W + i C_WW`` (dense, small). An eigenvalue crosses at ``z`` only if
the Schur complement ``P - z + t^2 E T E^T`` is singular, ``E = C_WO D^-1``,
``T = D (Lambda_O + i C_OO - z)^-1 D``, which needs ``rho((P - z)^-1 E T E^T) >=
1``; and ``rho((P - z)^-1 E T E^T) <= ||T|| ||Gamma^(1/2) (P - z)^-1
Gamma^(1/2)||`` for any ``Gamma >= E E^T`` (the polar factor of ``E``, as in
:func:`sandwich.projection.projection_count`). So no eigenvalue crosses while

    ||Gamma^(1/2) (P - z)^-1 Gamma^(1/2)|| / (1 - q) < 1

on the segment (sampled as the projection count samples it,
:func:`sandwich.projection.sampled_bound`, against the same limit 0.8).

``E E^T = C_WO |Lambda_O - mu|^-1 C_OW`` comes from the window modes alone
(:func:`window_coupling`): their residual ``R = K_I Phi_W - M Phi_W C_WW =
M Phi_O C_OW`` and one block solve ``F R = (K_R - mu M)^-1 R`` give

    X = R^T F R = A - B,      Y = (F R)^T M (F R) = sum_O C_Ok^2 / (lambda_k - mu)^2

(``A``, ``B`` the sums over the modes above ``b`` and below ``a`` of
``C_Ok^2 / |lambda_k - mu|``), and since ``1 / (mu - lambda) <= mu / (mu - lambda)^2``
for ``0 < lambda < mu`` (rigid-body modes carry no loss, ``C = 0`` there),
``B <= mu Y``, so ``Gamma = X + 2 mu Y >= A + B = E E^T``.

**A tighter coupling, where that bound fails.** ``2 mu Y`` over-counts the modes
near the window's edges: a mode just below ``a`` enters ``Gamma`` with the weight
``2 mu / (mu - a)^2 - 1 / (mu - a)``, about ``2 / h`` times its ``1 / (mu - a)``, and
one just above ``b`` likewise. A second block solve, with the elastic factorization
at a shift ``sigma < 0`` below the spectrum, gives

    Z = R^T (K_R - sigma M)^-1 R = sum_O C_Ok^2 / (lambda_k - sigma),

whose weight varies slowly across the window. For any ``alpha >= 0``

    Gamma_alpha = X + alpha mu Y + beta Z >= E E^T

when ``alpha mu / t^2 + beta / (lambda - sigma) >= 2 / t`` for every ``0 <= lambda <=
a``, ``t = mu - lambda``: a mode below ``a`` enters ``X`` with ``-1 / t`` and must enter
``Gamma_alpha`` with at least ``1 / t``; a mode above ``b`` enters ``X`` with its own
``1 / (lambda - mu)``, and ``Y`` and ``Z`` only add to it. The
least such ``beta`` is the maximum of a concave quadratic in ``1 / t``
(:func:`below_weight`), and ``alpha = 2`` gives ``beta = 0``, ``Gamma`` itself. When the
bound with ``Gamma`` fails, :func:`window_count` takes at every point of the segment
the least bound over ``Gamma`` and the ``Gamma_alpha`` of :data:`TIGHTER_ALPHAS`
(:func:`tightened_couplings`; each is an upper bound, so the least is one).

It rests, as the projection count does, on the window modes being eigenvectors
(checked residuals) and M-orthonormal; the cost is two Sturm counts, one
factorization at ``mu`` and a shift-invert solve for the few modes near it (and, for
the tighter coupling, the elastic factorization at ``sigma`` and one block solve).
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np
import scipy.sparse.linalg as spla

from .arpack import ShiftInvert
from .inertia import IncompleteSpectrum
from .pairs import check_eigenpairs
from .projection import BoundNotMet, psd_sqrt, sampled_bound
from .ritz import rayleigh_ritz

__all__ = ["WINDOW_Q", "TIGHTER_ALPHAS", "window_edges", "window_modes", "window_residual",
           "modal_coupling", "window_coupling", "below_weight", "tightened_couplings",
           "window_count"]

#: The rest's bound ``q`` the window is made for: ``1 / (1 - q) = 2``.
WINDOW_Q = 0.5

#: The weights ``alpha`` of ``mu Y`` in the tightened couplings (:func:`tightened_couplings`).
#: On dense checks against the exact ``E E^T`` (the FE q9 lossy Appendix B beam on coarse
#: meshes, 20 and 30 modes) the window bound with ``Gamma`` was 8-10 times the exact one,
#: and with ``alpha`` = 1, 0.5, 0.25, 0.1: 1.8 / 1.1 / 1.0 / 1.7 times less than with
#: ``Gamma`` (``alpha = 0.25`` best on both); each point of the segment takes the least.
TIGHTER_ALPHAS = (1.0, 0.5, 0.25, 0.1)


def window_edges(mu: float, eta_max: float, q: float = WINDOW_Q) -> tuple[float, float]:
    """``(a, b)``: the window around ``mu`` whose rest has the bound ``q``.

    ``h = eta_max / (2 q)``, ``a = mu / (1 + h)``, ``b = mu / (1 - h)``: then
    ``(eta_max / 2) lambda / |lambda - mu| <= q`` for every ``lambda`` outside
    ``(a, b)``.

    Examples
    --------
    >>> a, b = window_edges(1.0, 0.05)
    >>> round(a, 6), round(b, 6)
    (0.952381, 1.052632)
    >>> window_edges(1.0, 1.0)
    Traceback (most recent call last):
    ...
    sandwich.inertia.IncompleteSpectrum: a loss factor of 1 is too large for a window count
    """
    h = 0.5 * eta_max / q
    if not h < 1.0:
        raise IncompleteSpectrum(f"a loss factor of {eta_max:.3g} is too large for a window count")
    return mu / (1.0 + h), mu / (1.0 - h)


def window_modes(K, M, mu: float, a: float, b: float, count: int, factor, tries: int = 3
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Every eigenpair of the real pencil ``(K, M)`` with ``a <= lambda < b``: ``count`` of them.

    ``count`` is ``N(b) - N(a)`` by two Sturm counts. ARPACK's shift-invert at
    ``mu`` (:class:`sandwich.arpack.ShiftInvert`, ``factor`` a factorization of
    ``K - mu M``; no deflation: rigid-body modes lie far below) gives the pairs
    nearest ``mu``, ``count + 4`` and then 1.6 times more until ``count`` of them
    lie in the window, with a Lanczos space of ``2 k + 10`` vectors for ``k`` pairs: the
    pairs nearest an interior shift are the best separated of OP, and the smaller
    space needs fewer solves than :func:`sandwich.arpack.arpack_ncv`'s ``k + 40``
    (Appendix B beam, lossy, free-free: HSAPT 30 / 40 / 90 / 150 modes 64 / 83 / 51 /
    50 -> 56 / 64 / 43 / 42 solves, FE q9 20 modes 55 -> 52). Those are checked
    (:func:`sandwich.pairs.check_eigenpairs`: true pairs, independent), so ``count`` of
    them are all there are. Returned after Rayleigh-Ritz in their span: M-orthonormal to
    round-off, ascending.

    Raises
    ------
    IncompleteSpectrum
        Fewer than ``count`` found after ``tries`` solves, more than ``count`` (an
        eigenvalue on an edge, within round-off), or an ARPACK failure.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> K = sp.diags(np.arange(1.0, 41.0) ** 2).tocsc(); M = sp.identity(40, format="csc")
    >>> F = spla.splu((K - 110.0 * M).tocsc())
    >>> lam, X = window_modes(K, M, 110.0, 90.0, 130.0, 2, F)
    >>> np.round(lam, 9).tolist()
    [100.0, 121.0]
    """
    n = K.shape[0]
    if count <= 0:
        return np.zeros(0), np.zeros((n, 0))
    op = ShiftInvert(K, M, mu, factor)
    m = count + 4
    for _ in range(tries):
        kk = min(m, n - 2)
        try:
            lam, X = op(kk, ncv=min(n - 1, 2 * kk + 10), tol=1e-13)
        except spla.ArpackError as exc:
            raise IncompleteSpectrum(f"ARPACK failed in the window: {exc}") from exc
        inside = np.flatnonzero((lam.real >= a) & (lam.real < b))
        if inside.size > count:
            raise IncompleteSpectrum(f"{inside.size} eigenvalues found in a window that the "
                                     f"Sturm counts give {count}")
        if inside.size == count:
            lam, X = check_eigenpairs(K, M, lam[inside], X[:, inside],
                                      shift_invert=(mu, factor.solve))
            lam, X = rayleigh_ritz(K, M, X.real, lam)
            return lam.real, X.real
        if kk >= n - 2:
            break
        m = int(math.ceil(1.6 * m))
    raise IncompleteSpectrum(f"fewer than the {count} eigenvalues of the window found")


def window_residual(Phi: np.ndarray, KI_Phi: np.ndarray, M_Phi: np.ndarray, M, solve
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(R, F R, M F R)`` of the window modes: ``C_WW = Phi^T K_I Phi``, the residual
    ``R = K_I Phi - M Phi C_WW`` and ``F R = solve(R) = (K_R - mu M)^-1 R``.

    Parameters
    ----------
    Phi : ndarray (n, w), real
        The window's elastic modes, M-orthonormal.
    KI_Phi, M_Phi : ndarray (n, w)
        The loss stiffness and the mass applied to them.
    M : sparse (n, n)
    solve : callable
    """
    C = Phi.T @ KI_Phi
    R = KI_Phi - M_Phi @ (0.5 * (C + C.T))
    FR = np.asarray(solve(R))
    return R, FR, M @ FR


def modal_coupling(Phi: np.ndarray, KI_Phi: np.ndarray, M_Phi: np.ndarray, M, solve, mu: float
                   ) -> np.ndarray:
    """:func:`window_coupling` from the window modes (:func:`window_residual`, the same
    parameters)."""
    return window_coupling(*window_residual(Phi, KI_Phi, M_Phi, M, solve), mu)


def window_coupling(R: np.ndarray, FR: np.ndarray, M_FR: np.ndarray, mu: float) -> np.ndarray:
    """``Gamma = R^T F R + 2 mu (F R)^T M (F R) >= C_WO |Lambda_O - mu|^-1 C_OW`` (module
    docstring), symmetric positive semi-definite.

    Parameters
    ----------
    R : ndarray (n, w), real
        The window modes' residual ``K_I Phi_W - M Phi_W C_WW``.
    FR, M_FR : ndarray (n, w)
        ``(K_R - mu M)^-1 R`` and ``M`` applied to it.
    mu : float

    Examples
    --------
    One window mode at 1, coupled to modes at 0.5 and 2 (``C_Ow = 0.1, 0.2``); the cut at 1.1:

    >>> lam_o = np.array([0.5, 2.0]); c = np.array([0.1, 0.2])
    >>> R = c[:, None]; FR = R / (lam_o - 1.1)[:, None]
    >>> G = window_coupling(R, FR, FR, 1.1)
    >>> exact = float(np.sum(c ** 2 / np.abs(lam_o - 1.1)))
    >>> bool(G[0, 0] >= exact), round(exact, 6)
    (True, 0.061111)
    """
    G = np.asarray(R).T @ np.asarray(FR) + 2.0 * mu * (np.asarray(FR).T @ np.asarray(M_FR))
    return 0.5 * (G + G.T)


def below_weight(mu: float, a: float, sigma: float, alpha: float) -> float:
    """The least ``beta >= 0`` with ``alpha mu / t^2 + beta / (lambda - sigma) >= 2 / t`` for
    every ``0 <= lambda <= a``, ``t = mu - lambda`` (module docstring).

    With ``v = 1 / t`` in ``[1 / mu, 1 / (mu - a)]`` and ``L = mu - sigma``, ``beta`` is the
    maximum of ``(2 v - alpha mu v^2)(L - 1 / v) = -2 + (2 L + alpha mu) v - alpha mu L v^2``,
    a concave quadratic: its vertex, or the end of the interval nearer it.

    Examples
    --------
    >>> below_weight(1.0, 0.9, -0.01, 2.0)  # Gamma itself
    0.0
    >>> round(below_weight(1.0, 0.9, -0.01, 0.0), 6)  # Z alone: 2 (a - sigma) / (mu - a)
    18.2
    """
    if not (sigma < 0.0 <= a < mu and alpha >= 0.0):
        raise ValueError("below_weight needs sigma < 0 <= a < mu and alpha >= 0")
    L = mu - sigma
    lo, hi = 1.0 / mu, 1.0 / (mu - a)
    den = 2.0 * alpha * mu * L  # 0 for alpha = 0 (and a subnormal one): the line's end
    v = hi if den == 0.0 else min(max((2.0 * L + alpha * mu) / den, lo), hi)
    return max(0.0, -2.0 + (2.0 * L + alpha * mu) * v - alpha * mu * L * v * v)


def tightened_couplings(R: np.ndarray, FR: np.ndarray, M_FR: np.ndarray, mu: float, a: float,
                        sigma: float, GR: np.ndarray, alphas=TIGHTER_ALPHAS) -> list[np.ndarray]:
    """``Gamma_alpha = X + alpha mu Y + beta Z >= C_WO |Lambda_O - mu|^-1 C_OW`` for each
    ``alpha`` (module docstring; ``beta`` by :func:`below_weight`).

    Parameters
    ----------
    R, FR, M_FR : ndarray (n, w)
        As :func:`window_coupling` (:func:`window_residual`).
    mu, a : float
        The cut and the window's lower edge.
    sigma : float
        A shift below every elastic eigenvalue (negative).
    GR : ndarray (n, w)
        ``(K_R - sigma M)^-1 R``.

    Examples
    --------
    The window mode at 1 of :func:`window_coupling`'s example, with a mode at 0.95 just
    below the window ``[a, b) = (0.96, 1.2)``, cut at 1.1:

    >>> lam_o = np.array([0.5, 0.95, 2.0]); c = np.array([0.1, 0.1, 0.2]); mu = 1.1
    >>> R = c[:, None]; FR = R / (lam_o - mu)[:, None]; GR = R / (lam_o + 0.01)[:, None]
    >>> exact = float(np.sum(c ** 2 / np.abs(lam_o - mu)))
    >>> old = float(window_coupling(R, FR, FR, mu)[0, 0])
    >>> new = [float(G[0, 0]) for G in tightened_couplings(R, FR, FR, mu, 0.96, -0.01, GR)]
    >>> round(exact, 4), round(old, 4), round(min(new), 4), all(exact <= g < old for g in new)
    (0.1278, 1.1086, 0.2592, True)
    """
    X = np.asarray(R).T @ np.asarray(FR)
    Y = np.asarray(FR).T @ np.asarray(M_FR)
    Z = np.asarray(R).T @ np.asarray(GR)
    out = []
    for alpha in alphas:
        G = X + alpha * mu * Y + below_weight(mu, a, sigma, alpha) * Z
        out.append(0.5 * (G + G.T))
    return out


def window_count(P: np.ndarray, mu: float, eta_max: float, n_below: int, coupling: np.ndarray,
                 q: float = WINDOW_Q, tighter: Callable[[], list] | None = None
                 ) -> tuple[int, dict]:
    """Eigenvalues of the lossy pencil below ``mu``, from its elastic modes near ``mu``.

    Parameters
    ----------
    P : ndarray (w, w), complex
        ``Phi_W^T K Phi_W``: the lossy stiffness on every elastic mode of the
        window :func:`window_edges` ``(mu, eta_max, q)`` (M-orthonormal).
    mu, eta_max : float
    n_below : int
        ``N(a)``: elastic eigenvalues below the window (Sturm count; rigid-body
        modes included).
    coupling : ndarray (w, w)
        ``Gamma`` of :func:`window_coupling`.
    q : float
        The rest's bound the window was made for.
    tighter : callable, optional
        ``tighter()``: further couplings, each ``>= C_WO |Lambda_O - mu|^-1 C_OW``
        (:func:`tightened_couplings`), asked for only when the bound with ``coupling``
        fails; each point of the segment then takes the least bound over all of them.

    Returns
    -------
    (count, detail)
        ``n_below`` plus the eigenvalues of ``P`` below ``mu``.

    Raises
    ------
    IncompleteSpectrum
        When the sampled bound is not below the limit (module docstring).

    Examples
    --------
    A window of two modes, weakly coupled to the rest, one of them below the cut:

    >>> P = np.diag([1.0, 1.2]) + 0.01j * np.eye(2)
    >>> count, detail = window_count(P, 1.1, 0.05, 3, 1e-6 * np.eye(2))
    >>> count, detail["window_modes"], detail["window_bound"] < 1e-4
    (4, 2, True)
    """
    d, V = np.linalg.eig(P)
    count = int(np.count_nonzero(d.real < mu)) + int(n_below)
    a, b = window_edges(mu, eta_max, q)
    bound, tightened = 0.0, False
    if d.size:
        Vinv = np.linalg.inv(V)

        def sides(couplings):
            return [(h @ V, Vinv @ h, 1.0) for h in map(psd_sqrt, couplings)]

        try:
            bound = sampled_bound(d, sides([coupling]), mu, eta_max, 1.0 / (1.0 - q), "window")
        except BoundNotMet:
            if tighter is None:
                raise
            bound = sampled_bound(d, sides([coupling, *tighter()]), mu, eta_max,
                                  1.0 / (1.0 - q), "window (tightened coupling)")
            tightened = True
    detail = {"window_modes": int(d.size),
              "window_hz": [math.sqrt(a) / (2 * math.pi), math.sqrt(b) / (2 * math.pi)],
              "window_bound": float(bound), "eta_max": eta_max,
              "coupling": "computed, tightened" if tightened else "computed"}
    return count, detail
