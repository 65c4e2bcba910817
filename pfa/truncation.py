"""How far the modal methods' answer is from the beams without modal truncation.

The progressive and direct methods take each beam's mobility as a sum over its
``n_modes`` lowest elastic modes (and its rigid-body modes, :mod:`pfa.beams`). That
truncation is their only approximation, and it is not small by itself: the modes
left out carry the static flexibility of a skin under a point force, which for a
soft core converges slowly with the modes kept. The paper's Section 4 chain with its
own 60 modes a beam is up to 3-6 % off the untruncated model pointwise, on resonance
flanks; with 30 modes 15-27 %, with 10 modes 41-58 % (P1-P5, 2000 frequencies,
1-1000 Hz).

:func:`truncation_estimate` measures it for any chain. The receptance between a
beam's ports is

    H(omega) = sum_(n <= N) x_n x_n^T / (lambda_n - omega^2) + Delta(omega^2),

``Delta`` what the modes leave out. It is solved, not modelled: the beam's HSAPT
model on a reference mesh (:func:`reference_mesh`: the modes' own graded mesh with a
node at every port, where a point force puts a kink in the skin, and no element
longer than ``L / 12``, finer still for a band past the modes), its rigid-body modes
deflated from the solve (near ``omega = 0`` a free beam's ``K - omega^2 M`` is
singular in their directions, and its solve's round-off there swamped ``Delta``),
minus the modal sum of the elastic modes kept. Where the modes left out lie above
the band (the highest mode kept, and so every one left out, at least twice the
frequency: :data:`POLE_MARGIN`), ``Delta`` is smooth in ``s = omega^2``: it is
solved at :data:`NODES` Chebyshev nodes in ``s`` over that part of the band,
interpolated, and checked against two more solves (within
:data:`INTERPOLATION_RTOL` of ``||H||``, else twice the nodes, else not
interpolated). Above that part, or where the interpolation fails, ``Delta`` is
solved at up to :data:`CHECK_POINTS` of the frequencies (the spectra's peaks and a
log-spaced sample; every one when there are no more): if that leaves frequencies
out, the figure is a lower bound, and says so. The chain's powers with the corrected
receptances, by the same recursion, against the modal ones.

Powers zero by physics are not compared (their computed values are round-off,
whose relative error means nothing): into a tail of the chain in which nothing
dissipates, and past a beam whose input ports, or output ports, are all held
(:func:`pfa.power.held_ports`).

The cost is 5-10 sparse solves a beam plus one recursion over the frequencies
(0.1-0.2 s for the Section 4 case, against its 0.75 s of modal power flow); a band
reaching past the modes costs up to 48 solves a beam more.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from sandwich.nodes import divided
from sandwich.systems import BeamStage, IsolatorSet, System
from hsapt import Mesh, Section

from .beams import beam_modes, modal_mobility, port_modes
from .full import DEFAULT_DEGREE, DEFAULT_ELEMENTS, mesh_block, receptances
from .metrics import peak_indices
from .power import held_ports, stage_mobility
from .progressive import progressive
from .twoport import TwoPort

__all__ = ["TruncationEstimate", "truncation_estimate", "check_frequencies", "zero_powers",
           "reference_mesh", "NEGLIGIBLE_POWER", "CHECK_POINTS", "NODES", "POLE_MARGIN",
           "INTERPOLATION_RTOL", "TRUNCATION_WARN", "percent"]

#: Chebyshev nodes in omega^2 of the left-out modes' receptance (doubled once if needed).
NODES = 3
#: The interpolated receptance of the left-out modes is taken when within this of
#: ``||H||_F`` at the two checks.
INTERPOLATION_RTOL = 1e-4
#: Interpolate only up to the frequency whose ``omega^2`` is this fraction of the
#: highest kept mode's ``Re lambda`` (half its frequency): a pole of the left-out
#: receptance at ``lambda`` lies at ``t0 >= 7`` on the interpolation's scale ``[-1,
#: 1]``, its Bernstein ellipse ``rho = t0 + sqrt(t0^2 - 1) >= 13.9``, and Chebyshev
#: interpolation of it at k nodes errs by about ``rho^-k`` (4e-4 at 3 nodes, 1.4e-7
#: at 6). A property found a thin skin's cluster of local modes from 1.0 to 1.9 times
#: the band's top that two checks between the nodes did not see.
POLE_MARGIN = 4.0
#: The most frequencies solved where the left-out receptance is not interpolated
#: (half at the spectra's peaks, the rest log-spaced).
CHECK_POINTS = 48
#: A power this far off the untruncated beams at some frequency is a warning
#: (10 %: 0.41 dB).
TRUNCATION_WARN = 0.10


def percent(x: float) -> str:
    """A fraction as a percentage, ``9.04 %``, ``30.4 %``, ``543 %``, ``6e+44 %``."""
    v = 100.0 * x
    return f"{v:.3g} %" if v < 1000.0 else (f"{v:.0f} %" if v < 1e6 else f"{v:.1e} %")


@dataclass(frozen=True)
class TruncationEstimate:
    """The modal truncation's error of a chain's powers.

    Attributes
    ----------
    n_modes : dict
        Beam name -> elastic modes kept.
    frequency_hz : ndarray
        The frequencies compared [Hz].
    power_error : dict
        ``P1`` ... ``Pn`` -> the largest ``|P_modal - P_untruncated| / P_untruncated``;
        only the powers not zero by physics (:func:`zero_powers`).
    at_hz : dict
        The frequency of each of those largest errors [Hz].
    receptance_error : dict
        Beam name -> the largest ``||H_modal - H||_F / ||H||_F`` of the receptance
        between its ports that move (None: none does): which beam needs more modes.
    every_frequency : bool
        Every frequency of the result was compared (else a sample above
        ``interpolated_to_hz``: the errors are lower bounds).
    interpolated_to_hz : float or None
        The top of the part of the band where the left-out receptance was interpolated.
    """

    n_modes: dict
    frequency_hz: np.ndarray
    power_error: dict
    at_hz: dict
    receptance_error: dict
    every_frequency: bool
    interpolated_to_hz: float | None

    @property
    def worst(self) -> str | None:
        """The power (``P3``, say) furthest off (None: no power compared)."""
        return max(self.power_error, key=self.power_error.get, default=None)

    def summary(self) -> str:
        """``P5 at 338 Hz is 5.62 % off ...``: the worst power, in words."""
        k = self.worst
        where = ("" if self.every_frequency else
                 f" at least (the largest of the {self.frequency_hz.size} frequencies "
                 f"compared)")
        beams = ", ".join(f"{name} ({self.n_modes[name]} mode"
                          f"{'' if self.n_modes[name] == 1 else 's'}) "
                          + ("-" if e is None else percent(e))
                          for name, e in self.receptance_error.items())
        return (f"{k} at {self.at_hz[k]:.4g} Hz is {percent(self.power_error[k])} off the same "
                f"beams without modal truncation{where}; the beams' port receptances are up "
                f"to {beams} off")

    def warnings(self, threshold: float = TRUNCATION_WARN) -> list[str]:
        """One sentence when the worst power is more than ``threshold`` off, else ``[]``."""
        k = self.worst
        if k is None or not self.power_error[k] > threshold:
            return []
        return [f"modal truncation: {self.summary()}; more modes (--modes), or --method "
                f"full (with --elements and --degree that resolve the band)"]

    def to_dict(self) -> dict:
        """JSON-ready (frequencies in Hz, errors as fractions)."""
        return {"n_modes": dict(self.n_modes), "frequencies": int(self.frequency_hz.size),
                "every_frequency": bool(self.every_frequency),
                "interpolated_to_hz": self.interpolated_to_hz,
                "power_error": {k: float(v) for k, v in self.power_error.items()},
                "at_hz": {k: float(v) for k, v in self.at_hz.items()},
                "receptance_error": {k: (None if v is None else float(v))
                                     for k, v in self.receptance_error.items()}}


def check_frequencies(f: np.ndarray, spectra, n: int = CHECK_POINTS) -> np.ndarray:
    """Up to ``n`` of the frequencies ``f``: the peaks of the ``spectra`` (in dB, of
    prominence at least 0.5 dB, raised by factors of 2 until at most ``n / 2`` are
    left) and a log-spaced sample of the rest."""
    f = np.asarray(f, float)
    if f.size <= n:
        return f.copy()
    levels = [10.0 * np.log10(np.maximum(np.abs(np.asarray(p, float)), np.finfo(float).tiny))
              for p in spectra]
    prominence, peaks = 0.5, np.zeros(0, int)
    while levels:
        peaks = np.unique(np.concatenate([peak_indices(x, prominence) for x in levels]))
        if peaks.size <= n // 2:
            break
        prominence *= 2.0
    grid = np.searchsorted(f, np.geomspace(f[0], f[-1], n - peaks.size)).clip(0, f.size - 1)
    return f[np.unique(np.concatenate([peaks, grid]))]


#: A power whose largest value is below this fraction of P1's largest (-120 dB) is
#: taken as zero (round-off: a path whose ports neither move nor carry a force).
NEGLIGIBLE_POWER = 1e-12


def zero_powers(system: System, result, held: dict | None = None) -> set[int]:
    """The stages ``i`` (from 0) whose input power ``P_(i+1)`` is zero by physics: no
    stage from ``i`` on dissipates (an isolator's or a beam layer's loss factor above
    0), or a beam at or before ``i`` has every input port held, or one before ``i``
    every output port (:func:`pfa.power.held_ports`, or ``held`` if given: they pass no
    power), or the power is nowhere above :data:`NEGLIGIBLE_POWER` of P1's largest (isolators
    between two held ports carry no force, and their power is round-off: 7e-38 W
    against 0.03 W into a chain clamped at every port)."""
    zero, lossy = set(), False
    for i in reversed(range(system.n_stages)):
        s = system.stages[i]
        lossy = lossy or (isinstance(s, IsolatorSet) and s.loss_factor != 0.0) or (
            isinstance(s, BeamStage) and s.beam.is_lossy)
        if not lossy:
            zero.add(i)
    held = held_ports(system, result) if held is None else held
    for (i, side), mask in held.items():
        if mask.size and mask.all():
            zero.update(range(i if side == "input" else i + 1, system.n_stages))
    top = np.max(np.abs(result.power_w["P1"]))
    for i in range(system.n_stages):
        if not np.max(np.abs(result.power_w[f"P{i + 1}"])) > NEGLIGIBLE_POWER * top:
            zero.add(i)
    return zero


def reference_mesh(stage: BeamStage, modes_mesh: Mesh, scale: float = 1.0) -> Mesh:
    """The mesh of the untruncated reference: the modes' nodes (their end grading kept)
    and a node at every port (a node within ``1e-3 L`` of a port gives way to it), no
    element longer than ``L / (12 scale)``, of the modes' degree and at least
    :data:`pfa.full.DEFAULT_DEGREE`."""
    L = stage.beam.length
    ports = [*stage.inputs.x, *(stage.outputs.x if stage.outputs else ())]
    # (ports within 1e-9 L of each other or of an end share a node: a generated port at
    # x = 2.2e-309 m made an element of that length)
    ports = np.unique(np.round(np.clip(np.asarray(ports, float), 0.0, L) / L, 9)) * L
    keep = [x for x in modes_mesh.nodes if np.all(np.abs(ports - x) > 1e-3 * L)]
    cuts = np.unique(np.round(np.concatenate([[0.0, L], keep, ports]) / L, 9)) * L
    p = max(modes_mesh.p, DEFAULT_DEGREE)
    return Mesh(divided(cuts, L / (DEFAULT_ELEMENTS * max(scale, 1.0))), p, p - 1)


class _Beam:
    """One beam stage's modal receptance and its untruncated reference."""

    def __init__(self, stage: BeamStage, n_modes: int, fmax: float):
        from hsapt.solver import _rigid_modes

        sol = beam_modes(stage.beam, tuple(stage.edges), n_modes)
        pm = port_modes(stage, n_modes)
        self.phi = np.concatenate([pm.inputs, pm.outputs], axis=1)
        self.lam = pm.eigenvalues
        self.f_top = float(np.sqrt(max(self.lam.real.max(), 0.0)) / (2.0 * np.pi))
        self.f_cut = self.f_top / math.sqrt(POLE_MARGIN)
        mesh = reference_mesh(stage, sol.mesh, math.sqrt(fmax / self.f_top) if self.f_top else 1)
        K_full, M_full = mesh.assemble(Section.of(stage.beam))
        block, _ = mesh_block(stage, mesh, (K_full, M_full))
        self.C = sp.vstack([block.rows_in, block.rows_out]).tocsr()
        self.K, self.M = block.K, block.M
        fixed = mesh.fixed_dofs(*stage.edges)
        free = np.setdiff1d(np.arange(mesh.n_dofs), fixed)
        R, _ = _rigid_modes(mesh, Section.of(stage.beam), M_full, fixed)
        self.R = R[free]                   # M-orthonormal on the free dofs
        self.elastic = np.abs(self.lam) > 0.0

    def modal(self, omega: np.ndarray) -> np.ndarray:
        """The modal mobility ``i omega H_modal``, (F, P, P)."""
        return modal_mobility(self.lam, self.phi, omega)

    def left_out(self, f: np.ndarray) -> np.ndarray:
        """``Delta`` at ``f``, solved: the reference's elastic receptance (rigid-body modes
        deflated from the load and the solution) minus the kept elastic modes' sum."""
        w = 2.0 * np.pi * np.asarray(f, float)
        H = receptances(self.K, self.M, self.C, f, deflate=self.R)
        el = self.elastic
        return H - modal_mobility(self.lam[el], self.phi[el], w) / (1j * w)[:, None, None]

    def interpolated(self, f: np.ndarray):
        """``Delta`` at every ``f`` (one part of the band, below :attr:`f_cut`),
        interpolated in omega^2 from Chebyshev nodes and checked; None where it fails."""
        s = (2.0 * np.pi * f) ** 2
        mid, half = 0.5 * (s.max() + s.min()), 0.5 * (s.max() - s.min())
        for k in (NODES, 2 * NODES):
            t = np.cos(np.pi * (np.arange(k) + 0.5) / k)   # nodes on [-1, 1]
            t_check = np.array([0.5 * (t[k // 2 - 1] + t[k // 2]), 0.5 * (t[0] + t[1])])
            nodes = mid + half * np.concatenate([t, t_check])
            D = self.left_out(np.sqrt(nodes) / (2.0 * np.pi))
            P = D.shape[1]
            coef = np.linalg.solve(np.vander(t, k, increasing=True), D[:k].reshape(k, -1))
            at_check = (np.vander(t_check, k, increasing=True) @ coef).reshape(2, P, P)
            w = np.sqrt(nodes[k:])
            H = D[k:] + self.modal(w) / (1j * w)[:, None, None]
            miss = np.linalg.norm(at_check - D[k:], axis=(1, 2)) / np.linalg.norm(H, axis=(1, 2))
            if np.all(miss <= INTERPOLATION_RTOL):
                V = np.vander((s - mid) / half, k, increasing=True)
                return (V @ coef).reshape(f.size, P, P)
        return None


def truncation_estimate(system: System, result) -> TruncationEstimate | None:
    """The modal truncation's error of a modal power-flow result's powers (see the
    module docstring); None when there is nothing to compare (no beam, no power that
    is not zero by physics, or a result of a method without modes)."""
    if result.method not in ("progressive", "direct"):
        return None
    f_all = np.asarray(result.frequency_hz, float)
    beams = [s for s in system.stages if isinstance(s, BeamStage)]
    held = held_ports(system, result)
    zero = zero_powers(system, result, held)
    compared = [i for i in range(system.n_stages) if i not in zero]
    if not beams or not compared:
        return None
    kept = {s.name: (result.n_modes or {}).get(s.name) or system.beam_modes(s) for s in beams}
    terms = {s.name: _Beam(s, kept[s.name], float(f_all.max())) for s in beams}
    f_cut = min(b.f_cut for b in terms.values())
    low = f_all[f_all <= f_cut]
    parts = {}
    if low.size >= 3 and low.max() > low.min():
        parts = {name: b.interpolated(low) for name, b in terms.items()}
        if any(v is None for v in parts.values()):
            parts, low = {}, low[:0]
    elif low.size:
        parts = {name: b.left_out(low) for name, b in terms.items()}
    high = f_all[f_all > low.max()] if low.size else f_all
    spectra = [np.asarray(p)[np.isin(f_all, high)] for p in result.power_w.values()]
    checks = check_frequencies(high, spectra)
    f = np.concatenate([low, checks])
    left_out = {name: np.concatenate([parts[name], b.left_out(checks)]) if low.size
                else b.left_out(checks) for name, b in terms.items()}
    every = checks.size == high.size
    interpolated_to = float(low.max()) if low.size >= 3 else None
    return _compare(system, held, f, terms, left_out, kept, compared, every, interpolated_to)


def _compare(system, held, f, terms, left_out, kept, compared, every, interpolated_to):
    omega = 2.0 * np.pi * f
    iw = 1j * omega[:, None, None]
    modal, exact, rec_err = [], [], {}
    for i, s in enumerate(system.stages):
        if not isinstance(s, BeamStage):
            block = stage_mobility(s, omega, 0)
            modal.append(block)
            exact.append(block)
            continue
        b = terms[s.name]
        A = b.modal(omega)
        H = A / iw + left_out[s.name]
        modal.append(TwoPort.from_full(A, s.n_inputs))
        exact.append(TwoPort.from_full(iw * H, s.n_inputs))
        moving = ~np.concatenate([held.get((i, "input"), np.zeros(s.n_inputs, bool)),
                                  held.get((i, "output"), np.zeros(H.shape[1] - s.n_inputs,
                                                                   bool))])
        if moving.any():
            sub = np.ix_(np.arange(f.size), moving, moving)
            rec_err[s.name] = float(np.max(np.linalg.norm(left_out[s.name][sub], axis=(1, 2))
                                           / np.linalg.norm(H[sub], axis=(1, 2))))
        else:
            rec_err[s.name] = None
    forces = system.excitation.vector()
    r_modal, r_exact = progressive(modal, forces), progressive(exact, forces)
    err, at = {}, {}
    for i in compared:
        p, q = r_modal.input_power(i), r_exact.input_power(i)
        e = np.divide(np.abs(p - q), np.abs(q), out=np.zeros(f.size), where=q != 0)
        j = int(np.argmax(e))
        err[f"P{i + 1}"], at[f"P{i + 1}"] = float(e[j]), float(f[j])
    return TruncationEstimate(kept, f, err, at, rec_err, every, interpolated_to)
