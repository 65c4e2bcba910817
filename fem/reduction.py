"""The fast frequency path of a plane FE beam's ports: a reduced model.

:func:`reduce_beam` projects a :class:`fem.ports.FeBeam` on a rational
Krylov space (its rigid modes and ``(K - omega_j^2 M)^-1 R^T`` at greedily
chosen expansion frequencies) until the reduced solution's backward error is
below a tolerance over the whole frequency range; the reduced model,
:class:`ReducedBeam`, keeps reciprocity and passivity (``pfa/DERIVATION.md``,
section 8.3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse.linalg as spla

if TYPE_CHECKING:
    from .ports import FeBeam

__all__ = ["ReducedBeam", "reduce_beam"]


@dataclass(frozen=True)
class ReducedBeam:
    """A Galerkin-projected model of a :class:`fem.ports.FeBeam`: ``x = V y``.

    ``V`` (n, k) is real and M-orthonormal; its first r columns are the rigid
    modes the edges admit, the others span ``Re`` and ``Im`` of the Krylov
    blocks ``(K - omega_j^2 M)^-1 R^T`` at the expansion frequencies. The
    reduced matrices ``Kr = V^T K V`` (complex symmetric; its rigid rows and
    columns are exactly zero because ``K Phi_r = 0``) and ``Mr = V^T M V``,
    with the ports ``R V``, keep the symmetry and the passivity of the full
    model: reciprocity and the power balance hold exactly in the reduced model.

    Attributes
    ----------
    V : ndarray (n, k)
    K, M : ndarray (k, k)
    rows_in, rows_out : ndarray (p, k), (q, k)
    n_rigid : int
    expansion_hz : ndarray
        The expansion frequencies, in the order the greedy search chose them.
    estimate : float
        The last greedy step's change of the port receptance on the candidate
        grid, relative to its largest entry at each frequency (the error
        estimate of the model one step coarser than this one).
    history : list of float
        The estimate after each step.
    """

    V: np.ndarray
    K: np.ndarray
    M: np.ndarray
    rows_in: np.ndarray
    rows_out: np.ndarray
    n_rigid: int
    expansion_hz: np.ndarray
    estimate: float
    history: list

    @property
    def n_dofs(self) -> int:
        return self.K.shape[0]

    @property
    def rows(self) -> np.ndarray:
        return np.vstack([self.rows_in, self.rows_out])

    def modes(self) -> tuple[np.ndarray, np.ndarray]:
        """Eigenvalues (r zeros first) and the modes at the ports of the reduced model.

        Returns
        -------
        lam : ndarray (k,) complex
        phi : ndarray (k, P)
            ``(R V x_n)`` with ``x_n^T Mr x_n = 1`` (unconjugated): the
            receptance is ``sum_n phi_n phi_n^T / (lam_n - omega^2)``.
        """
        lam, X = self.eigenpairs()
        return lam, (self.rows @ X).T

    def eigenpairs(self) -> tuple[np.ndarray, np.ndarray]:
        """Eigenvalues and eigenvectors (k, k) of the reduced pencil, ``X^T Mr X = I``
        (unconjugated; computed once)."""
        cache = self.__dict__.get("_eigenpairs")
        if cache is None:
            cache = _reduced_modes(self.K, self.M, self.n_rigid)
            object.__setattr__(self, "_eigenpairs", cache)
        return cache

    def receptance(self, omega) -> np.ndarray:
        """Port receptance of the reduced model, (F, P, P), vectorised over frequency."""
        omega = np.atleast_1d(np.asarray(omega, float))
        lam, phi = self.modes()
        r = 1.0 / (lam[None, :] - (omega ** 2)[:, None])
        P = phi.shape[1]
        return (r @ (phi[:, :, None] * phi[:, None, :]).reshape(lam.size, P * P)).reshape(
            omega.size, P, P)

    def mobility(self, omega) -> np.ndarray:
        omega = np.atleast_1d(np.asarray(omega, float))
        return 1j * omega[:, None, None] * self.receptance(omega)


def _reduced_modes(K: np.ndarray, M: np.ndarray, n_rigid: int):
    """Eigenpairs of the reduced pencil: the rigid block exactly (lambda = 0),
    the elastic block by a dense complex eigensolve, unconjugated normalisation."""
    import scipy.linalg as sla

    r = n_rigid
    k = K.shape[0]
    lam = np.zeros(k, complex)
    X = np.zeros((k, k), complex)
    X[:r, :r] = np.eye(r)  # V's rigid columns are M-orthonormal and M-orthogonal to the rest
    if k > r:
        le, xe = sla.eig(K[r:, r:], M[r:, r:])
        norms = np.einsum("ij,ij->j", xe, M[r:, r:] @ xe)
        lam[r:] = le
        X[r:, r:] = xe / np.sqrt(norms)
    return lam, X


def _m_orthonormal(V: np.ndarray, X: np.ndarray, M, drop: float = 1e-10) -> np.ndarray:
    """Columns of X made M-orthogonal to V (two passes of block Gram-Schmidt)
    and M-orthonormal among themselves; directions whose relative M-norm after
    the projection is below ``drop`` are discarded (already in the space)."""
    scale = np.sqrt(np.maximum(np.einsum("ij,ij->j", X, M @ X), 1e-300))
    X = X / scale
    for _ in range(2):
        if V.shape[1]:
            X = X - V @ (V.T @ (M @ X))
    G = X.T @ (M @ X)
    s, U = np.linalg.eigh(0.5 * (G + G.T))
    keep = s > drop ** 2
    Q = X @ (U[:, keep] / np.sqrt(s[keep]))
    if V.shape[1]:  # one more pass against V after the rotation (round-off)
        Q = Q - V @ (V.T @ (M @ Q))
        G = Q.T @ (M @ Q)
        s, U = np.linalg.eigh(0.5 * (G + G.T))
        Q = Q @ (U / np.sqrt(s))
    return Q


def _backward_errors(lam: np.ndarray, X: np.ndarray, phi: np.ndarray, w2: np.ndarray,
                     T: np.ndarray, Tv: np.ndarray, normK: float, normM: float,
                     Bn: float) -> np.ndarray:
    """:func:`reduce_beam`'s backward error of the reduced solution at each ``w2 = omega^2``:
    ``||rho|| / ((||K|| + omega^2 ||M||) ||x_r|| + ||R^T||)``, with ``rho = Q T [I; -Y;
    omega^2 Y]`` and ``x_r = V Y`` (``V = Q_v Tv``), ``Y`` from the reduced eigenpairs
    ``lam, X`` (``X^T Mr X = I``) and the modes at the ports ``phi = R V X`` (P, k).

    An elastic reduced model's own natural frequencies are among the candidates. Near one
    its response is that mode's, and the backward error tends to that of the mode as an
    eigenpair of the full model: large while the reduced model misplaces the resonance
    (the next expansion point goes there), small once it is right. Exactly at it
    (``lam - w2 = 0`` where the round trip ``lam -> f -> w2`` is exact, as often as not,
    depending on lam's last bits) the limit is taken a rounding away: ``1 / 0`` gave an
    infinite error that no expansion point could lower, and an elastic beam's FE system
    failed on one CPU and not on another. A non-finite error (a NaN from inf / inf) is
    read as infinite, never as none.
    """
    P = phi.shape[0]
    d = lam[None, :] - w2[:, None]
    d = np.where(d == 0.0, np.finfo(float).eps * np.abs(lam)[None, :], d)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        rr = 1.0 / d
        Y = np.einsum("kn,fn,pn->fkp", X, rr, phi)
        C = np.concatenate([np.broadcast_to(np.eye(P), (w2.size, P, P)), -Y,
                            w2[:, None, None] * Y], axis=1)
        rho = np.linalg.norm(T @ C, axis=(1, 2))
        x = np.linalg.norm(Tv @ Y, axis=(1, 2))
        res = rho / ((normK + w2 * normM) * x + Bn)
    return np.where(np.isfinite(res), res, np.inf)


def reduce_beam(fb: FeBeam, fmin: float, fmax: float, *, tol: float = 1e-12,
                max_points: int = 60, candidates: int = 400) -> ReducedBeam:
    """Multi-point rational Krylov reduction of the port dynamics of a beam.

    Moment matching: a Galerkin projection on a space containing
    ``A(omega_j)^-1 R^T`` (``A = K - omega^2 M``, R the port rows) reproduces
    the port receptance ``H = R A^-1 R^T`` exactly at ``omega_j``. Elsewhere,
    with the residual ``rho(omega) = R^T - A V Y`` of the reduced solution
    ``Y = (V^T A V)^-1 V^T R^T``, the error is exactly

        H - H_r = rho^T A^-1 rho

    (A complex symmetric, test space = trial space): quadratic in the
    residual. The expansion frequencies are chosen greedily: start at
    ``fmin``, ``sqrt(fmin fmax)`` and ``fmax``, then repeatedly add the
    candidate frequency (a log grid of ``candidates`` points plus the reduced
    model's own resonances in the range) with the largest normwise backward
    error of the reduced solution ``x_r = V Y``,

        eta(omega) = ||rho||_F / ((||K||_1 + omega^2 ||M||_1) ||x_r||_F + ||R^T||_F),

    until it is below ``tol`` on every candidate. ``x_r`` is then the exact
    solution of a problem perturbed by ``eta`` relative to the data, so its
    forward error is bounded by ``cond(A) eta``: the bound a backward-stable
    direct LU solve obeys with its own backward error (a few unit round-offs).
    A residual relative to ``||R^T||`` alone would not do: it floors at
    ``cond(A) eps`` (1e-9 to 1e-7 on these meshes), which the greedy search
    cannot get below. Each expansion frequency costs one sparse LU of the
    beam; the residual is explicit (one thin QR of ``[R^T, K V, M V]`` per
    step, then a small product per frequency), not an estimate.

    Parameters
    ----------
    fb : FeBeam
    fmin, fmax : float
        The frequency range [Hz] the model must hold over.
    tol : float
        The largest backward error accepted on the candidates.
    max_points : int
        Most expansion frequencies (a RuntimeError beyond).
    candidates : int
        Log-spaced frequencies on which the residual is taken.

    Returns
    -------
    ReducedBeam
        ``estimate`` is the largest backward error on the candidates,
        ``history`` its value after each step.
    """
    if not 0 < fmin < fmax:
        raise ValueError("need 0 < fmin < fmax [Hz]")
    R = fb.rows
    B = R.T.toarray()
    Bn = float(np.linalg.norm(B))
    normK, normM = spla.norm(fb.K, 1), spla.norm(fb.M, 1)
    r = fb.rigid.shape[1]
    V = fb.rigid.copy()
    grid = np.geomspace(fmin, fmax, candidates)
    points: list[float] = []

    def add(f_hz: float):
        nonlocal V
        X = fb.solve(2 * np.pi * f_hz, B.astype(complex))
        V = np.hstack([V, _m_orthonormal(V, np.hstack([X.real, X.imag]), fb.M)])
        points.append(float(f_hz))

    def project():
        KV = np.asarray(fb.K @ V)
        KV[:, :r] = 0.0  # K Phi_r = 0 exactly
        MV = np.asarray(fb.M @ V)
        Kr = V.T @ KV
        Kr[:r, :] = 0.0
        Mr = V.T @ MV
        RV = R @ V
        p = fb.rows_in.shape[0]
        red = ReducedBeam(V, 0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T), RV[:p], RV[p:], r,
                          np.asarray(points), np.inf, [])
        return red, KV, MV

    def residual(red, KV, MV):
        """Relative residual on the candidates. With ``[R^T, K V, M V] = Q T``
        (one thin QR per step), ``rho = Q T [I; -Y; omega^2 Y]``, so its norm
        is that of a small matrix product per frequency."""
        lam, phi = red.modes()
        X = red.eigenpairs()[1]
        fn = np.sqrt(lam[r:].real.clip(0)) / (2 * np.pi)
        cand = np.union1d(grid, fn[(fn > fmin) & (fn < fmax)])
        w2 = (2 * np.pi * cand) ** 2
        T = np.linalg.qr(np.hstack([B, KV, MV]), mode="r").astype(complex)
        Tv = np.linalg.qr(V, mode="r").astype(complex)
        return cand, _backward_errors(lam, X, phi.T, w2, T, Tv, normK, normM, Bn)

    for f0 in (fmin, math.sqrt(fmin * fmax), fmax):
        add(f0)
    history: list[float] = []
    while True:
        red, KV, MV = project()
        cand, res = residual(red, KV, MV)
        history.append(float(res.max()))
        if history[-1] < tol:
            break
        if len(points) >= max_points:
            raise RuntimeError(f"the reduced model did not reach {tol:g} with {max_points} "
                               f"expansion frequencies (residual {history[-1]:.2e})")
        used = np.isclose(cand[:, None], np.asarray(points)[None, :], rtol=1e-9).any(axis=1)
        add(float(cand[int(np.argmax(np.where(used, 0.0, res)))]))
    return ReducedBeam(red.V, red.K, red.M, red.rows_in, red.rows_out, r, np.asarray(points),
                       history[-1], history)
