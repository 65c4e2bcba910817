"""How far the modal methods' answer is from the beams without modal truncation.

The progressive and direct methods take each beam's mobility as a sum over its
``n_modes`` lowest elastic modes (and its rigid-body modes, :mod:`pfa.beams`). That
truncation is their only approximation, and it is not small by itself: the modes
left out carry the static flexibility of a skin under a point force, which for a
soft core converges slowly with the modes kept. The paper's Section 4 chain with its
own 60 modes a beam is up to 3-6 % off the untruncated model pointwise, on resonance
flanks; with 30 modes 15-27 %, with 10 modes 41-58 % (P1-P5, 2000 frequencies,
1-1000 Hz).

:func:`truncation_estimate` measures it for any chain at every frequency of a
result. The receptance between a beam's ports is, on the mesh of its modes,

    H(omega) = sum_(n <= N) x_n x_n^T / (lambda_n - omega^2) + Delta(omega^2),

``Delta`` the modes left out. Where those lie above the band (the highest mode
kept, and so every one left out, at least twice the band's top frequency:
:data:`POLE_MARGIN`) ``Delta`` is a smooth function of ``s = omega^2``, its
Taylor terms falling as ``(s / lambda_(N+1))^k``; it is taken exactly at
:data:`NODES` Chebyshev nodes in ``s`` over the band (one sparse solve of the beam's
HSAPT model each, :func:`pfa.full.port_receptance`, on the modes' own mesh, so that
the modes kept cancel exactly) and interpolated between them; the interpolation is
checked against two more solves (between nodes, in the middle of the band and near
its top), and taken when it is within :data:`INTERPOLATION_RTOL` of ``||H||``
there (else with twice the nodes, then not at all). The chain's powers with the
corrected receptances, by the same recursion, against the modal ones: the estimate
is of the truncation alone, at every frequency, for every power not zero by physics
(:func:`compared_powers`). Where the interpolation is not taken (modes left out inside
or near the band), the untruncated receptances are solved
at :data:`CHECK_POINTS` of the frequencies instead (the spectra's peaks and a
log-spaced sample), and the estimate is a lower bound on the pointwise maximum.

The cost is 5-10 sparse solves a beam plus one recursion over the frequencies
(0.1 s for the Section 4 case against its 0.75 s of modal power flow).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sandwich.systems import BeamStage, IsolatorSet, System

from .beams import beam_modes, modal_mobility, port_modes
from .full import port_receptance
from .metrics import peak_indices
from .progressive import progressive
from .twoport import TwoPort

__all__ = ["TruncationEstimate", "truncation_estimate", "check_frequencies", "compared_powers",
           "CHECK_POINTS", "NODES", "POLE_MARGIN", "INTERPOLATION_RTOL", "TRUNCATION_WARN"]

#: Chebyshev nodes in omega^2 of the left-out modes' receptance (doubled once if needed).
NODES = 3
#: The interpolated receptance of the left-out modes is taken when within this of
#: ``||H||_F`` at the two checks.
INTERPOLATION_RTOL = 1e-4
#: Interpolate only when the highest mode kept (and so every mode left out) has
#: ``Re lambda`` at least this times ``omega_max^2`` (its frequency twice the band's top):
#: a pole of the left-out receptance at ``lambda`` lies at ``t0 >= 7`` on the
#: interpolation's scale ``[-1, 1]``, its Bernstein ellipse ``rho = t0 + sqrt(t0^2 - 1)
#: >= 13.9``, and Chebyshev interpolation of it at k nodes errs by about ``rho^-k``
#: (4e-4 at 3 nodes, 1.4e-7 at 6). A property found a thin skin's cluster of local modes
#: from 1.0 to 1.9 times the band's top that two checks between the nodes did not see.
POLE_MARGIN = 4.0
#: Check frequencies when it is not (half at the spectra's peaks, the rest log-spaced).
CHECK_POINTS = 48
#: A power this far off the untruncated beams at some frequency is a warning
#: (10 %: 0.41 dB).
TRUNCATION_WARN = 0.10


@dataclass(frozen=True)
class TruncationEstimate:
    """The modal truncation's error of a chain's powers.

    Attributes
    ----------
    n_modes : dict
        Beam name -> elastic modes kept.
    frequency_hz : ndarray
        The frequencies where it was measured [Hz]: every frequency of the result,
        or the check frequencies (``basis == "checked"``).
    power_error : dict
        ``P1`` ... ``Pn`` -> the largest ``|P_modal - P_untruncated| / P_untruncated``;
        only the powers not zero by physics (:func:`compared_powers`).
    at_hz : dict
        ``P1`` ... ``Pn`` -> the frequency of that largest error [Hz].
    receptance_error : dict
        Beam name -> the largest ``||H_modal - H||_F / ||H||_F`` of the receptance
        between its ports: which beam needs more modes.
    basis : str
        ``"interpolated"`` (the left-out modes' receptance interpolated, every
        frequency) or ``"checked"`` (solved at the check frequencies only: a lower
        bound on the pointwise maximum).
    """

    n_modes: dict
    frequency_hz: np.ndarray
    power_error: dict
    at_hz: dict
    receptance_error: dict
    basis: str

    @property
    def worst(self) -> str | None:
        """The power (``P3``, say) furthest off (None: no power compared)."""
        return max(self.power_error, key=self.power_error.get, default=None)

    def warnings(self, threshold: float = TRUNCATION_WARN) -> list[str]:
        """One sentence when the worst power is more than ``threshold`` off, else ``[]``."""
        k = self.worst
        if k is None or not self.power_error[k] > threshold:
            return []
        beams = ", ".join(f"{name} ({self.n_modes[name]} modes) {100 * e:.2g} %"
                          for name, e in self.receptance_error.items())
        where = ("" if self.basis == "interpolated" else
                 f" at least: the largest of {self.frequency_hz.size} frequencies checked")
        return [f"modal truncation: {k} at {self.at_hz[k]:.4g} Hz is "
                f"{100 * self.power_error[k]:.3g} % off the same beams without modal "
                f"truncation{where} (port receptances off by up to {beams}); more modes "
                f"(--modes) or --method full"]

    def to_dict(self) -> dict:
        """JSON-ready (frequencies in Hz, errors as fractions)."""
        return {"basis": self.basis, "n_modes": dict(self.n_modes),
                "frequencies": int(self.frequency_hz.size),
                "power_error": {k: float(v) for k, v in self.power_error.items()},
                "at_hz": {k: float(v) for k, v in self.at_hz.items()},
                "receptance_error": {k: float(v) for k, v in self.receptance_error.items()}}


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


def compared_powers(system: System) -> list[int]:
    """The stages ``i`` (from 0) whose input power ``P_(i+1)`` is not zero by physics:
    some stage from ``i`` on dissipates (an isolator's or a beam layer's loss factor
    above 0). Into a chain's lossless tail the steady-state power is zero and the
    values computed are round-off, whose relative error means nothing (a property
    found an elastic raft at the end of a chain "54 times off")."""
    out, lossy = [], False
    for i in reversed(range(system.n_stages)):
        s = system.stages[i]
        lossy = lossy or (isinstance(s, IsolatorSet) and s.loss_factor != 0.0) or (
            isinstance(s, BeamStage) and s.beam.is_lossy)
        if lossy:
            out.append(i)
    return out[::-1]


def _left_out(stage: BeamStage, sol, phi: np.ndarray, eigenvalues: np.ndarray,
              f: np.ndarray) -> np.ndarray:
    """The receptance of the modes left out at ``f``, solved: ``H - H_modal``."""
    w = 2.0 * np.pi * f
    return (port_receptance(stage, f, sol.mesh)
            - modal_mobility(eigenvalues, phi, w) / (1j * w)[:, None, None])


def _interpolated(stage, sol, phi, eigenvalues, f: np.ndarray):
    """The left-out modes' receptance at every ``f``, interpolated in omega^2 from
    Chebyshev nodes and checked (module docstring); None where it fails."""
    s = (2.0 * np.pi * f) ** 2
    mid, half = 0.5 * (s.max() + s.min()), 0.5 * (s.max() - s.min())
    if not (half > 0 and eigenvalues.real.max() >= POLE_MARGIN * s.max()):
        return None
    for k in (NODES, 2 * NODES):
        t = np.cos(np.pi * (np.arange(k) + 0.5) / k)   # nodes on [-1, 1]
        t_check = np.array([0.5 * (t[k // 2 - 1] + t[k // 2]), 0.5 * (t[0] + t[1])])
        nodes = mid + half * np.concatenate([t, t_check])
        D = _left_out(stage, sol, phi, eigenvalues, np.sqrt(nodes) / (2.0 * np.pi))
        P = D.shape[1]
        coef = np.linalg.solve(np.vander(t, k, increasing=True), D[:k].reshape(k, -1))
        at_check = (np.vander(t_check, k, increasing=True) @ coef).reshape(2, P, P)
        w_check = np.sqrt(nodes[k:])
        H_check = D[k:] + modal_mobility(eigenvalues, phi, w_check) / (1j * w_check)[:, None,
                                                                                        None]
        miss = np.linalg.norm(at_check - D[k:], axis=(1, 2)) / np.linalg.norm(H_check,
                                                                                axis=(1, 2))
        if np.all(miss <= INTERPOLATION_RTOL):
            V = np.vander((s - mid) / half, k, increasing=True)
            return (V @ coef).reshape(f.size, P, P)
    return None


def truncation_estimate(system: System, frequency_hz, spectra=(),
                        n_modes: int | None = None) -> TruncationEstimate:
    """The modal truncation's error of a chain's powers (see the module docstring).

    Parameters
    ----------
    system : System
    frequency_hz : array_like
        The frequencies of the result being judged [Hz].
    spectra : sequence of arrays, optional
        That result's ``P_i`` on ``frequency_hz``, whose peaks are checked if the
        interpolation fails.
    n_modes : int or dict, optional
        Elastic modes per beam (default: the system's), as the result used; a dict
        by beam name (``PowerResult.n_modes``).
    """
    f = np.asarray(frequency_hz, float)
    beams = [s for s in system.stages if isinstance(s, BeamStage)]
    given = n_modes if isinstance(n_modes, dict) else {}
    kept = {s.name: given.get(s.name) or (None if given else n_modes) or system.beam_modes(s)
            for s in beams}
    parts = {}
    for s in beams:
        sol = beam_modes(s.beam, tuple(s.edges), kept[s.name])
        pm = port_modes(s, kept[s.name])
        phi = np.concatenate([pm.inputs, pm.outputs], axis=1)
        parts[s.name] = (sol, phi, pm.eigenvalues)
    basis, left_out = "interpolated", {}
    for s in beams:
        sol, phi, lam = parts[s.name]
        D = _interpolated(s, sol, phi, lam, f)
        if D is None:
            basis = "checked"
            break
        left_out[s.name] = D
    if basis == "checked":
        f = check_frequencies(f, spectra)
        left_out = {s.name: _left_out(s, *parts[s.name], f) for s in beams}
    return _compare(system, f, parts, left_out, kept, basis)


def _compare(system, f, parts, left_out, kept, basis) -> TruncationEstimate:
    from .power import stage_mobility   # (pfa.power imports this module)

    omega = 2.0 * np.pi * f
    iw = 1j * omega[:, None, None]
    modal, exact, rec_err = [], [], {}
    for s in system.stages:
        if not isinstance(s, BeamStage):
            block = stage_mobility(s, omega, 0)
            modal.append(block)
            exact.append(block)
            continue
        _, phi, lam = parts[s.name]
        A = modal_mobility(lam, phi, omega)
        H = A / iw + left_out[s.name]
        modal.append(TwoPort.from_full(A, s.n_inputs))
        exact.append(TwoPort.from_full(iw * H, s.n_inputs))
        rec_err[s.name] = float(np.max(np.linalg.norm(left_out[s.name], axis=(1, 2))
                                       / np.linalg.norm(H, axis=(1, 2))))
    forces = system.excitation.vector()
    r_modal, r_exact = progressive(modal, forces), progressive(exact, forces)
    err, at = {}, {}
    for i in compared_powers(system):
        p, q = r_modal.input_power(i), r_exact.input_power(i)
        e = np.divide(np.abs(p - q), np.abs(q), out=np.zeros(f.size), where=q != 0)
        j = int(np.argmax(e))
        err[f"P{i + 1}"], at[f"P{i + 1}"] = float(e[j]), float(f[j])
    return TruncationEstimate(kept, f, err, at, rec_err, basis)
