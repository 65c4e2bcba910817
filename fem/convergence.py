"""Mesh convergence studies: observed order, Richardson extrapolation, GCI.

A sequence of meshes (coarse to fine) is solved; each of the finest mesh's
lowest modes is matched on every coarser mesh by the MAC of the skin shapes
(not by index: mode order changes with the mesh). With representative sizes
``h = sqrt(A / N_elements)`` and, per mode, the frequencies ``f_1`` (finest),
``f_2``, ``f_3`` of the three finest meshes (Celik et al., J. Fluids Eng. 130,
078001, 2008; Roache's grid convergence index):

    r_21 = h_2 / h_1,  r_32 = h_3 / h_2,  e_21 = f_2 - f_1,  e_32 = f_3 - f_2,  s = sign(e_32 / e_21)
    p = | ln|e_32 / e_21| + ln((r_21^p - s) / (r_32^p - s)) | / ln r_21      (fixed point; for
                                                                            r_21 = r_32 the log term is 0)
    f_ext = (r_21^p f_1 - f_2) / (r_21^p - 1)
    GCI   = 1.25 |e_21 / f_1| / (r_21^p - 1)                               (relative, on the finest mesh)

``s < 0`` marks oscillatory convergence. Orders are also given for every
consecutive triple of meshes, so that one sees whether they settle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sandwich.modal import pair_modes
from sandwich.model import Beam

__all__ = ["convergence_study", "ConvergenceStudy", "ModeConvergence", "observed_order",
           "SAFETY_FACTOR"]

#: Roache's safety factor for a study of three or more grids.
SAFETY_FACTOR = 1.25


def observed_order(f: tuple[float, float, float], r21: float, r32: float,
                   max_iter: int = 100) -> tuple[float, int]:
    """Observed order p and sign s from three values, finest first.

    Examples
    --------
    >>> round(observed_order((1.0 + 1 / 16, 1.0 + 1 / 4, 2.0), 2.0, 2.0)[0], 12)
    2.0
    """
    f1, f2, f3 = f
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0.0 or e32 == 0.0:
        return float("nan"), 0
    s = 1 if e32 / e21 > 0 else -1
    ratio = abs(e32 / e21)
    p = abs(math.log(ratio)) / math.log(r21)
    for _ in range(max_iter):
        q = math.log((r21 ** p - s) / (r32 ** p - s)) if r21 != r32 else 0.0
        p_new = abs(math.log(ratio) + q) / math.log(r21)
        if abs(p_new - p) < 1e-12:
            break
        p = p_new
    return p_new, s


@dataclass(frozen=True)
class ModeConvergence:
    """One mode through a mesh sequence (all lists coarse to fine).

    Attributes
    ----------
    index : int
        Index of the mode on the finest mesh (elastic modes only).
    kind : str
        Its kind on the finest mesh.
    frequencies_hz, loss_factors : list of float
        On each mesh (NaN where no coarse mode matched).
    macs : list of float
        MAC of the matched mode with the finest mesh's (1 for the finest).
    orders : list of float
        Observed order of each consecutive triple of meshes.
    order : float
        Observed order of the three finest meshes.
    oscillatory : bool
        Whether the three finest approach the limit from alternating sides.
    extrapolated_hz : float
        Richardson-extrapolated frequency.
    gci : float
        Grid convergence index of the finest mesh (relative).
    """

    index: int
    kind: str
    frequencies_hz: list
    loss_factors: list
    macs: list
    orders: list
    order: float
    oscillatory: bool
    extrapolated_hz: float
    gci: float


@dataclass
class ConvergenceStudy:
    """The result of :func:`convergence_study`; ``finest`` is the
    :class:`fem.solution.FemSolution` of the finest mesh (not serialised)."""

    beam: Beam
    edges: tuple[str, str]
    element: str
    plane: str
    meshes: list
    h: list
    modes: list = field(default_factory=list)
    core: str = "plane"
    finest: object = field(default=None, repr=False)
    #: the :class:`sandwich.spectrum.Completeness` of each mesh's modes, coarse to fine
    completeness: list = field(default_factory=list, repr=False)

    def table(self) -> str:
        """A readable table: per mode the finest frequency, order, extrapolation and GCI."""
        lines = [f"{self.beam.name}, {','.join(self.edges)}, {self.element}, plane {self.plane}; "
                 f"meshes (nx, ny_skin, ny_core): {', '.join(str(tuple(m)) for m in self.meshes)}",
                 f"  {'#':>3} {'kind':<9} {'f finest [Hz]':>14} {'order':>6} {'f extrap [Hz]':>14} "
                 f"{'GCI':>9}"]
        for m in self.modes:
            lines.append(f"  {m.index + 1:>3} {m.kind:<9} {m.frequencies_hz[-1]:>14.4f} "
                         f"{m.order:>6.2f}{'*' if m.oscillatory else ' '}{m.extrapolated_hz:>14.4f} "
                         f"{m.gci:>9.2e}")
        return "\n".join(lines)


def convergence_study(beam: Beam, edges: tuple[str, str], n_modes: int, element: str,
                      meshes, *, plane: str = "strain", core: str = "plane",
                      min_mac: float = 0.9, extra_modes: int | None = None,
                      finest_modes: int | None = None, solve=None) -> ConvergenceStudy:
    """Solve a sequence of meshes and estimate the discretization error per mode.

    Parameters
    ----------
    beam : Beam
    edges : (str, str)
    n_modes : int
        Number of elastic modes (of the finest mesh) to follow.
    element : str
    meshes : sequence of (nx, ny_skin, ny_core)
        At least three, in any order (sorted coarse to fine by element count).
    plane, core : str
        As :func:`fem.solve`.
    min_mac : float
        A coarse mode matches only with at least this MAC.
    extra_modes : int, optional
        Modes solved beyond ``n_modes`` on the coarser meshes, so that every
        fine mode finds its partner; default ``max(4, n_modes // 2)``.
    finest_modes : int, optional
        Modes to solve on the finest mesh (at least ``n_modes``), for a caller
        that uses :attr:`ConvergenceStudy.finest` beyond the modes followed.
    solve : callable, optional
        Solves one mesh, with :func:`fem.solve`'s signature and result;
        default :func:`fem.solve` (a caller may pass a memoised one, so that
        meshes it solves elsewhere are shared: :mod:`cases.cache`).

    Returns
    -------
    ConvergenceStudy
    """
    if solve is None:
        from .solver import solve

    meshes = sorted((tuple(int(v) for v in m) for m in meshes),
                    key=lambda m: m[0] * (2 * m[1] + m[2]))
    if len(meshes) < 3:
        raise ValueError("a convergence study needs at least three meshes")
    extra = max(4, n_modes // 2) if extra_modes is None else extra_modes
    area = beam.length * beam.depth
    h = [math.sqrt(area / (nx * (2 * ns + nc))) for nx, ns, nc in meshes]
    finest = solve(beam, edges, max(n_modes, finest_modes or 0), element=element, plane=plane,
                   nx=meshes[-1][0], ny_skin=meshes[-1][1], ny_core=meshes[-1][2], core=core)
    fine_idx = finest.elastic[:n_modes]
    freq = np.full((len(meshes), n_modes), np.nan)
    eta = np.full((len(meshes), n_modes), np.nan)
    macs = np.zeros((len(meshes), n_modes))
    freq[-1] = finest.frequency_hz[fine_idx]
    eta[-1] = finest.loss_factor[fine_idx]
    macs[-1] = 1.0
    completeness = []
    for k, (nx, ns, nc) in enumerate(meshes[:-1]):
        coarse = solve(beam, edges, n_modes + extra, element=element, plane=plane,
                       nx=nx, ny_skin=ns, ny_core=nc, core=core)
        completeness.append(coarse.completeness)
        for pair in pair_modes(finest, coarse, min_mac=min_mac):
            j = int(np.flatnonzero(fine_idx == pair.i)[0]) if pair.i in fine_idx else None
            if j is None:
                continue
            freq[k, j] = coarse.frequency_hz[pair.j]
            eta[k, j] = coarse.loss_factor[pair.j]
            macs[k, j] = pair.mac
    study = ConvergenceStudy(beam, tuple(edges), element, plane, [list(m) for m in meshes], h,
                             core=core, finest=finest,
                             completeness=completeness + [finest.completeness])
    for j, i in enumerate(fine_idx):
        orders = []
        for a in range(len(meshes) - 2):
            f3, f2, f1 = freq[a:a + 3, j]
            orders.append(observed_order((f1, f2, f3), h[a + 1] / h[a + 2], h[a] / h[a + 1])[0]
                          if np.all(np.isfinite((f1, f2, f3))) else float("nan"))
        f3, f2, f1 = freq[-3:, j]
        r21, r32 = h[-2] / h[-1], h[-3] / h[-2]
        p, s = observed_order((f1, f2, f3), r21, r32) if np.all(np.isfinite((f1, f2, f3))) \
            else (float("nan"), 0)
        if np.isfinite(p) and p > 0:
            f_ext = (r21 ** p * f1 - f2) / (r21 ** p - 1.0)
            gci = SAFETY_FACTOR * abs((f2 - f1) / f1) / (r21 ** p - 1.0)
        else:
            f_ext, gci = float("nan"), float("nan")
        study.modes.append(ModeConvergence(
            index=j, kind=finest.kinds[i], frequencies_hz=freq[:, j].tolist(),
            loss_factors=eta[:, j].tolist(), macs=macs[:, j].tolist(), orders=orders,
            order=float(p), oscillatory=bool(s < 0), extrapolated_hz=float(f_ext),
            gci=float(gci)))
    return study
