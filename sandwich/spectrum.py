"""Modal completeness: proof that no eigenvalue below a cut is missing.

An eigensolver that returns "the N lowest modes" is only trusted when the
list is shown complete: every eigenvalue of the discrete pencil with
``Re lambda`` below a cut ``mu`` is in it. This module gives the proofs, for
any model whose pencil has the structure of a beam with hysteretic layers,

    K = K_R + i K_I,   K_R = sum_l K_l,   K_I = sum_l eta_l K_l,   K_l >= 0,
    M > 0  (on the unknowns that carry mass),

so that ``0 <= K_I <= eta_max K_R`` as quadratic forms.

Elastic pencils: the Sturm count
--------------------------------
By Sylvester's law of inertia, the number of eigenvalues of ``(K_R, M)``
below ``mu`` equals the number of negative pivots of an ``L D L^T``
factorization of ``K_R - mu M`` (:func:`negative_count`, :mod:`sandwich.inertia`). Unknowns without
mass (HSAPT's core shear stress) contribute a fixed number of negative
pivots (Haynsworth's inertia additivity: their block of ``K_R`` is negative
definite and does not depend on ``mu``); it is subtracted.

Lossy pencils: continuation from the elastic pencil
---------------------------------------------------
There is no inertia for a complex symmetric pencil, so the count is carried
over from the elastic one. Let ``P(t) = (K_R + i t K_I, M)``, ``0 <= t <= 1``.
Its eigenvalues move continuously with t, and for every eigenpair
``(lambda, x)`` of ``P(t)``, ``x^H K_R x = Re(lambda) x^H M x`` and
``x^H K_I x t = Im(lambda) x^H M x``, so that

    0 <= Im lambda <= t eta_max Re lambda                      (the sector).

The number of eigenvalues with ``Re lambda < mu`` can change only when one
crosses the line ``Re z = mu``, at some ``z = mu + i s`` with
``0 <= s <= eta_max mu`` (the sector). In the M-orthonormal elastic modal
basis (``Lambda`` the elastic eigenvalues, ``C = B B^T`` the modal ``K_I``,
``0 <= C <= eta_max Lambda``), ``z`` is an eigenvalue of ``P(t)`` only if
``I + i t W`` is singular, ``W = B^T (Lambda - z)^-1 B = W_1 + i W_2`` with
``W_1, W_2`` real symmetric and ``W_2 = s B^T ((Lambda - mu)^2 + s^2)^-1 B``.
Since ``Re x^H (I + i t W) x = |x|^2 - t x^H W_2 x``, no crossing happens if
``t ||W_2|| < 1``, and ``||W_2|| <= eta_max max_k s lambda_k / ((lambda_k - mu)^2 + s^2)``.
If the elastic pencil has no eigenvalue in ``(a, b)`` around ``mu`` (two
Sturm counts agree), the worst ``lambda_k`` is ``a`` or ``b`` and the worst
``s`` is known in closed form (:func:`crossing_bound`): with

    h(lambda) = eta lambda / (2 d)                  if d = |lambda - mu| <= eta mu,
              = eta^2 mu lambda / (d^2 + eta^2 mu^2) otherwise,

the count of the lossy pencil below ``mu`` equals the elastic count whenever
``max(h(a), h(b)) < 1``. Roughly: the elastic spectrum needs a relative gap
of about ``eta_max / 2`` on each side of the cut. The solvers ask for modes
past the N wanted until such a gap appears among them.

Fallbacks
---------
* Dense solvers that compute every eigenvalue of the pencil are complete by
  construction (``dense-all``).
* Where no gap is wide enough (high modes, whose relative spacing falls
  below ``eta_max / 2``; a very lossy layer), the window count first
  (:mod:`sandwich.window`): two Sturm counts at the edges of a window around
  the cut, about ``eta_max`` wide on each side, the lossy stiffness projected
  on the few elastic modes in it and counted densely, and their coupling to
  the modes outside bounded from their residuals. It costs a shift-invert
  solve for the modes near the cut.
* Where that bound fails, the projection count: the lossy stiffness
  projected on every elastic mode below a higher Sturm-counted cut, the
  small projected pencil counted densely, and the coupling to the modes left
  out bounded; it enters at second order in the loss factor
  (:mod:`sandwich.projection`), computed from the modes rather than taken at
  its worst case. It costs an elastic solve of every mode below the cut, so it
  comes last among the bounds.
* Where no bound closes, the solvers count by the argument principle on a large
  pencil (:mod:`sandwich.contour`, a numerical count) and solve a small one densely.
* A count that shows modes missing below a cut (:class:`MissingModes`: a multiple
  eigenvalue that a Krylov space grown from one vector saw once) has the list
  complemented with the found pairs deflated before more candidates are asked for.

Every solver records how its list was shown complete in a
:class:`Completeness`, which the command line and the reports print.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from .completeness import METHODS, Completeness
from .inertia import IncompleteSpectrum, MissingModes, negative_count
from .pairs import check_eigenpairs
from .projection import (PROJECTION_LIMIT, KeptModes, coupling_matrix, projection_count,
                         projection_cuts)

__all__ = ["Completeness", "negative_count", "crossing_bound", "certify", "projection_count",
           "IncompleteSpectrum", "MissingModes", "METHODS", "lowest_complete", "check_eigenpairs",
           "coupling_matrix", "projection_cuts", "PROJECTION_LIMIT", "KeptModes"]

#: The largest loss factor for which the window count is tried before the projection
#: count (above it, after). Over 60 random FE lists with a core's eta of 0.3-0.5
#: (``benchmarks/completeness_sweep.py --beams 60``, 2026-12-17) the window closed 17:
#: its bound was 0.80-5.4 on the rest (the limit 0.8), and with it first a solve took
#: 0.13-0.18 s (median) against 0.11 s with the projection alone; at eta 0.05 and 0.2 it
#: closed every list tried (HSAPT and FE), at a fraction of the projection's cost.
WINDOW_FIRST_ETA = 0.25

#: Gaps the window count is tried at (widest first) where it comes before the projection,
#: and where it follows it. The default q9 mesh of the lossy Appendix B beam (eta 0.05),
#: 30 modes: the window's bound 0.857 at the widest gap (the limit 0.8), 0.696 at the
#: next; the window there costs 0.8 s, the projection that followed 2.5 s (the whole
#: solve 5.8 -> 5.0 s). Above ``WINDOW_FIRST_ETA``, where its bound mostly fails at
#: every gap, one try.
WINDOW_TRIES = (2, 1)

#: Two computed eigenvalues closer than this (relative) are taken as one
#: cluster: a cut is never placed between them.
CLUSTER_RTOL = 1e-7


# ----------------------------------------------------------- continuation
def crossing_bound(a: float, b: float, mu: float, eta: float) -> float:
    """The bound ``max(h(a), h(b))`` of the continuation argument (module docstring).

    Below 1, no eigenvalue of ``(K_R + i t K_I, M)`` crosses ``Re z = mu`` for
    any ``0 <= t <= 1`` when the elastic pencil has no eigenvalue in ``(a, b)``
    and ``K_I <= eta K_R``.

    Examples
    --------
    >>> crossing_bound(1.0, 4.0, 2.0, 0.0)
    0.0
    >>> round(crossing_bound(1.0, 4.0, 2.0, 0.05), 4)  # a wide gap: far below 1
    0.005
    """
    if not a < mu < b:
        raise ValueError("the cut must lie inside the interval")
    if eta == 0.0:
        return 0.0

    def h(lam):
        d = abs(lam - mu)
        if d <= eta * mu:
            return eta * lam / (2.0 * d)
        return eta ** 2 * mu * lam / (d ** 2 + eta ** 2 * mu ** 2)

    return max(h(max(a, 0.0)), h(b))


def _best_cut(a: float, b: float, eta: float) -> tuple[float, float]:
    """The cut in (a, b) with the smallest crossing bound, and that bound."""
    if eta == 0.0:
        return 0.5 * (a + b), 0.0
    grid = a + (b - a) * np.linspace(0.02, 0.98, 97)
    bounds = np.array([crossing_bound(a, b, m, eta) for m in grid])
    i = int(np.argmin(bounds))
    return float(grid[i]), float(bounds[i])


# ------------------------------------------------------------ certificate
def certify(lam: np.ndarray, k: int, count_below: Callable[[float], int], *, eta_max: float,
            n_rigid: int = 0) -> Completeness | None:
    """Show that ``lam[:k]`` are the k lowest elastic eigenvalues, or return None.

    Parameters
    ----------
    lam : ndarray (m,) complex
        Computed elastic eigenvalues (rigid-body modes excluded), ascending
        real part, ``m > k``.
    k : int
        Number wanted.
    count_below : callable
        ``count_below(mu)``: eigenvalues of the *elastic* pencil below ``mu``,
        rigid-body modes included (a Sturm count).
    eta_max : float
        Largest layer loss factor (0 for an elastic pencil).
    n_rigid : int
        Rigid-body modes (zero eigenvalues, in the count but not in ``lam``).

    Returns
    -------
    Completeness or None
        None when no gap among the computed eigenvalues past the k-th can carry
        a cut; the caller then asks for more modes.

    Raises
    ------
    IncompleteSpectrum
        When a Sturm count shows eigenvalues below a cut that the list lacks
        (the caller asks for more modes, or gives up).
    """
    r = np.asarray(lam).real
    counts: dict[float, int] = {}

    def count(x):
        if x not in counts:
            counts[x] = count_below(x)
        return counts[x]

    missing = None
    for j in range(k, r.size):
        lo, hi = r[j - 1], r[j]
        if hi - lo <= CLUSTER_RTOL * abs(hi):
            continue
        found = j + n_rigid
        if eta_max == 0.0:
            mu = 0.5 * (lo + hi)
            c = count(mu)
            if c == found:
                return Completeness("sturm", mu, c, found, k + n_rigid, detail={})
            missing = (mu, c, found)
            break
        mu, bound = _best_cut(lo, hi, eta_max)
        if bound >= 1.0:
            continue  # the gap is too narrow for this loss factor: look further up
        for theta in (0.95, 0.7, 0.4):
            a, b = mu - theta * (mu - lo), mu + theta * (hi - mu)
            bound = crossing_bound(a, b, mu, eta_max)
            if bound >= 1.0:
                break
            ca, cb = count(a), count(b)
            if ca == cb:
                if ca == found:
                    return Completeness("continuation", mu, ca, found, k + n_rigid, detail={
                        "elastic_gap_hz": [math.sqrt(a) / (2 * math.pi), math.sqrt(b) / (2 * math.pi)],
                        "crossing_bound": bound, "eta_max": eta_max})
                missing = (mu, ca, found)
                break
        if missing:
            break
    if missing:
        mu, c, found = missing
        raise MissingModes(
            f"the Sturm count gives {c} eigenvalues below {math.sqrt(mu) / (2 * math.pi):.6g} Hz "
            f"and the eigensolver found {found}", cut=mu, count=c, found=found)
    return None


# ---------------------------------------------------------------- driver
def lowest_complete(solve: Callable[[int], tuple[np.ndarray, np.ndarray]], k: int, *,
                    count_below: Callable[[float], int], eta_max: float, n_rigid: int,
                    available: int, total: int | None = None, first_extra: int | None = None,
                    fallback: Callable[[float], tuple[int, int]] | None = None, max_solves: int = 5,
                    computed_coupling: bool = False,
                    window: Callable[[float], tuple[int, dict]] | None = None,
                    complement: Callable[[np.ndarray, np.ndarray, int],
                                         tuple[np.ndarray, np.ndarray]] | None = None
                    ) -> tuple[np.ndarray, np.ndarray, Completeness]:
    """The k lowest elastic eigenpairs, with a proof that none is missing.

    Asks ``solve(m)`` for m > k candidates (ascending real part), and for more
    until :func:`certify` closes the count at a cut above the k-th; with
    ``fallback(mu, lam_next)`` (a projection count) when the loss factors are too large
    for any gap found.

    Parameters
    ----------
    solve : callable
        ``solve(m) -> (lam, X)``: m elastic eigenpairs, ascending real part.
    k : int
    count_below, eta_max, n_rigid
        As :func:`certify`.
    available : int
        Most candidates ``solve`` can give (m is capped there).
    total : int, optional
        Elastic eigenvalues the pencil has (default ``available``); only a list
        that long is complete without a count (ARPACK gives n - 2 of n).
    first_extra : int, optional
        Candidates past the k-th in the first solve (default: 2 for an elastic
        pencil, ``3 + k // 10`` for a lossy one).
    fallback : callable, optional
        ``fallback(mu, lam_next) -> (count, detail)`` for lossy pencils without
        a gap wide enough for the continuation: :func:`projection_count` at the
        cut ``mu`` on every elastic mode below ``lam_next``
        (:func:`projection_cuts` gives the ``lam_next`` to try).
    computed_coupling : bool
        The fallback computes the coupling to the modes left out
        (:func:`sandwich.projection.coupling_matrix`) instead of taking its worst
        case ``eta_max / 2``: the estimate from that worst case, which skips a
        projection that cannot succeed, does not hold, and ``3 mu`` and ``5 mu``
        are tried after ``2 mu`` (the coupling, and the factor
        ``lam_next / (lam_next - mu)``, fall as more modes are kept).
    window : callable, optional
        ``window(mu) -> (count, detail)``: the window count at the cut
        (:func:`sandwich.window.window_count`), tried at the :data:`WINDOW_TRIES`
        widest gaps, before the fallback up to a loss factor of
        :data:`WINDOW_FIRST_ETA` and after it above.
    complement : callable, optional
        ``complement(lam, X, j) -> (lam, X)``: the list with j more eigenpairs, those
        of the pencil with the listed ones deflated, merged in ascending real part
        (checked). Where a count shows modes missing below a cut
        (:class:`~sandwich.inertia.MissingModes`), the list is complemented so before
        more candidates are asked for: a Krylov space grown from one vector sees a
        multiple eigenvalue once, however many candidates it is asked for.

    Returns
    -------
    lam : ndarray (k,), X : ndarray (n, k), Completeness
    """
    extra = first_extra if first_extra is not None else (2 if eta_max == 0.0 else 3 + k // 10)
    m = min(k + extra, available)
    missed: IncompleteSpectrum | None = None
    projected = 0

    def project():
        mu, count, detail, method = _projection(lam.real, k, n_rigid, eta_max, fallback,
                                                computed_coupling, window=window)
        return lam[:k], X[:, :k], Completeness(method, mu, count, count, k + n_rigid, solves,
                                               detail)

    for solves in range(1, max_solves + 1):
        lam, X = solve(m)
        for complemented in (False, True):
            missed, cert = None, None
            if lam.size > k:
                try:
                    cert = certify(lam, k, count_below, eta_max=eta_max, n_rigid=n_rigid)
                except IncompleteSpectrum as exc:  # modes missing below a cut: ask for more
                    missed = exc
            if complemented or complement is None or not isinstance(missed, MissingModes):
                break
            try:  # the missing ones with the found ones deflated (a multiple eigenvalue)
                lam, X = complement(lam, X, missed.count - missed.found + 2)
            except IncompleteSpectrum:
                break
        if cert is not None:
            return lam[:k], X[:, :k], _with_solves(cert, solves)
        if m >= available:
            break
        if missed is None and (fallback or window) is not None and lam.size > k:
            # no gap wide enough for the loss factors: the window, then the projection count
            # instead; with
            # the coupling computed, once more on more candidates (more gaps to cut in)
            projected += 1
            try:
                return project()
            except IncompleteSpectrum as exc:
                missed = exc
            if not computed_coupling or projected >= 2:
                break
        m = min(available, max(m + 4, int(math.ceil(1.6 * m))))
    if lam.size >= (available if total is None else total) and lam.size >= k:
        # every eigenvalue of the pencil is in the list
        n = lam.size + n_rigid
        return lam[:k], X[:, :k], Completeness("dense-all", float(np.max(lam.real)), n, n,
                                               k + n_rigid, solves, {"eigenvalues_computed": n})
    if missed is None and (fallback or window) is not None and lam.size > k and not projected:
        try:
            return project()
        except IncompleteSpectrum as exc:
            missed = exc
    raise IncompleteSpectrum(
        f"could not show that the {k} lowest modes are complete after {solves} solves "
        f"({m} candidates)" + (f": {missed}" if missed else ""))


def _projection(r: np.ndarray, k: int, n_rigid: int, eta_max: float, fallback, computed_coupling,
                tries: int = 3, window=None) -> tuple[float, int, dict, str]:
    """The window or the projection count at a cut in one of the widest gaps past the k-th
    candidate.

    Up to ``tries`` gaps, widest (relative) first, below the top tenth of the
    candidates (at least two): the window count at the :data:`WINDOW_TRIES` widest
    (``window``, if given) and the projection count (``fallback``, if given) at each,
    with the ``lam_next`` of :func:`projection_cuts`; the window first up to a loss factor
    of :data:`WINDOW_FIRST_ETA`, the projection first above it. Returns ``(mu,
    count, detail, method)`` when a count closes; raises
    :class:`IncompleteSpectrum` when none does, or at once when a count shows an
    eigenvalue the candidates lack.
    """
    # not among the top candidates, where a Krylov solve's list is least reliable (it may
    # step over an eigenvalue there: the count then shows it, and the cut is lost)
    top = max(k + 1, r.size - max(2, r.size // 10))
    gaps = (r[k:top] - r[k - 1:top - 1]) / np.abs(r[k:top])
    order = [k + int(i) for i in np.argsort(-gaps, kind="stable")[:tries]
             if gaps[i] > CLUSTER_RTOL]
    if not order:
        raise IncompleteSpectrum("no gap past the wanted modes to cut in")
    missed = None

    def checked(count, j, mu, what):
        if count != j + n_rigid:
            raise IncompleteSpectrum(
                f"the {what} counts {count} eigenvalues below "
                f"{math.sqrt(mu) / (2 * math.pi):.6g} Hz and the eigensolver found {j + n_rigid}")
        return count

    def by_window():
        # at the widest gaps (WINDOW_TRIES: each try costs two counts, a factorization and a
        # solve; with large loss factors, where the window follows the projection, its bound
        # mostly fails at every gap)
        nonlocal missed
        for j in order[:WINDOW_TRIES[int(eta_max > WINDOW_FIRST_ETA)]]:
            mu = 0.5 * (r[j - 1] + r[j])
            try:
                count, detail = window(mu)
            except IncompleteSpectrum as exc:
                missed = exc
                continue
            return mu, checked(count, j, mu, "window count"), detail, "window"
        return None

    def by_projection():
        nonlocal missed
        for j in order:
            mu = 0.5 * (r[j - 1] + r[j])
            # the projection's bound is at least about (eta/2)^2 lam_next / (lam_next - mu)
            # times the computed spectrum's scaled distance to the cut when the coupling is
            # taken at its worst case; where that estimate is already above 1, the elastic
            # solve it needs is skipped (the caller's dense fallback follows)
            if not computed_coupling and (0.5 * eta_max) ** 2 * 2.0 * max(
                    r[j - 1] / (mu - r[j - 1]), r[j] / (r[j] - mu)) >= 1.0:
                missed = IncompleteSpectrum("the loss factors are too large for the gaps of "
                                            "the spectrum, even for the projection count")
                continue
            cuts = projection_cuts(r, mu, eta_max, computed_coupling) + (
                [3.0 * mu, 5.0 * mu] if computed_coupling else [])
            for lam_next in cuts:
                try:
                    count, detail = fallback(mu, lam_next)
                except IncompleteSpectrum as exc:
                    missed = exc
                    continue
                return mu, checked(count, j, mu, "projection"), detail, "projection"
        return None

    steps = [(window, by_window), (fallback, by_projection)]
    if eta_max > WINDOW_FIRST_ETA:
        steps.reverse()
    for given, step in steps:
        found = step() if given is not None else None
        if found is not None:
            return found
    raise missed


def _with_solves(c: Completeness, solves: int) -> Completeness:
    return Completeness(c.method, c.cut, c.count, c.found, c.returned, solves, c.detail)
