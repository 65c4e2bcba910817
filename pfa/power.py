"""Power flow of a system by one of three methods, and the result every caller reads.

``P_i = 1/2 Re(F_i^H v_i)`` (Eq. 1) is the time-averaged power into S_i through
its inputs: P1 the power the excitation puts in, P3 the power into the raft,
P5 into the base for the Section 4 chain. Each stage also reports the power
it dissipates:

* machines: zero (rigid bodies store energy, dissipate none);
* isolators: from their springs' stretch, ``(omega/2) Im(2K*) |F/2K*|^2`` per spring;
* beams: the balance of their port powers (progressive, direct), or
  ``(omega/2) Im(x^H K x)`` over the beam's dofs (full).

So ``P_i = P_{i+1} + D_i`` is a check for machines and isolators in every
method, and for beams in the full model.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sandwich.systems import BeamStage, IsolatorSet, MachineSet, System
from sandwich.threads import single_threaded

from .beams import beam_mobility
from .direct import direct
from .full import DEFAULT_DEGREE, DEFAULT_ELEMENTS, full_response
from .isolators import isolator_dissipation, isolator_mobility
from .machines import machine_mobility
from .progressive import progressive
from .response import ChainResponse
from .twoport import TwoPort

__all__ = ["METHODS", "PASSIVITY_RTOL", "PowerResult", "power_flow", "chain_mobilities",
           "stage_mobility", "held_ports", "held_port_warnings", "lossless_warnings"]

#: The solution methods of :func:`power_flow`.
METHODS = ("progressive", "direct", "full")

#: Negative dissipation a beam may show, relative to the apparent power at its ports
#: (:meth:`PowerResult.passivity_warnings`): round-off.
PASSIVITY_RTOL = 1e-9


@dataclass(frozen=True)
class PowerResult:
    """Power flow spectra of a system.

    Attributes
    ----------
    system : str
    method : str
        ``progressive``, ``direct`` or ``full``.
    frequency_hz : ndarray (F,)
    stage_names, stage_kinds : tuple of str
        In chain order; stage i (1-based) is ``S<i>``.
    power_w : dict
        ``"P1" ... "Pn"``: time-averaged power into each stage through its
        inputs [W], arrays (F,).
    dissipated_w : dict
        ``"S1" ... "Sn"``: power dissipated in each stage [W], arrays (F,).
    n_modes : dict
        Elastic modes per beam stage (None for the full model).
    discretization : dict
        The full model's beam meshes (empty for the modal methods).
    response : ChainResponse
        Complex port forces and velocities.
    """

    system: str
    method: str
    frequency_hz: np.ndarray
    stage_names: tuple
    stage_kinds: tuple
    power_w: dict
    dissipated_w: dict
    n_modes: dict
    discretization: dict = field(default_factory=dict)
    response: ChainResponse | None = field(default=None, repr=False)

    def P(self, i: int) -> np.ndarray:
        """Power into S_i (1-based) [W]."""
        return self.power_w[f"P{i}"]

    def dissipated(self, name: str) -> np.ndarray:
        """Power dissipated in a stage, by label (``S2``) or name (``upper_isolators``)."""
        if name in self.dissipated_w:
            return self.dissipated_w[name]
        return self.dissipated_w[f"S{self.stage_names.index(name) + 1}"]

    def passivity_warnings(self, rtol: float = PASSIVITY_RTOL) -> list[str]:
        """Where a beam gives out more power than it takes in, in words (none: ``[]``).

        Every stage of a chain is passive: its dissipated power ``D_i = P_i - P_(i+1)``
        is at least 0. Machines (0) and isolators (``eta >= 0``) are so by
        construction; a beam's modal mobility only when its modes are real (one loss
        factor in all its layers: each term of the modal sum is positive real). With
        complex modes the truncated sum may not be, below the first mode too: with 6
        modes a 0.25 m free-free raft of a lossy skin (eta 0.002) on an elastic core
        takes in -2.5e-13 W at 1 Hz, where the full model gives +3.36e-12 W
        (``tests/test_properties_power.py``). A beam's ``D_i`` counts as negative
        where it is below ``-rtol`` times the apparent power ``|F| |V| / 2`` at its
        ports, the round-off of a power in the modal methods. The full and the plane FE
        models are passive by construction (``K_I >= 0``) and get no warning: their
        port powers carry the round-off of a solve with ``K - omega^2 M``, amplified by
        its condition, which the ports' apparent power does not bound (the nightly
        profile found -5.75e-14 W into an elastic free-free raft of 0.2 mm skins at
        1.48 Hz, 2.0e-9 of its ports' apparent power).
        """
        resp = self.response
        if resp is None or self.method not in ("progressive", "direct"):
            return []
        out = []
        f = self.frequency_hz
        for i, kind in enumerate(self.stage_kinds):
            if kind != "beam":
                continue
            D = self.dissipated_w[f"S{i + 1}"]  # the port balance P_i - P_(i+1)
            scale = 0.5 * (np.sum(np.abs(resp.f_in[i]) * np.abs(resp.v_in[i]), axis=1)
                           + np.sum(np.abs(resp.f_out[i]) * np.abs(resp.v_out[i]), axis=1))
            bad = np.flatnonzero(D < -rtol * scale)
            if not bad.size:
                continue
            w = bad[np.argmin(D[bad])]
            label, name = f"S{i + 1}", self.stage_names[i]
            where = (f"{f[bad].min():.4g}-{f[bad].max():.4g} Hz" if bad.size > 1
                     else f"{f[bad[0]]:.4g} Hz")
            out.append(f"{label} ({name}) gives out more power than it takes in at {where} "
                       f"({bad.size} of {f.size} frequencies; at worst {-D[w]:.3g} W more, "
                       f"at {f[w]:.4g} Hz, where P{i + 1} = "
                       f"{self.power_w[f'P{i + 1}'][w]:.3g} W): its modal mobility, truncated "
                       f"at {self.n_modes.get(name)} modes, is not passive there (complex "
                       "modes: its layers' loss factors differ); more modes (--modes) or "
                       "--method full")
        return out

    def to_dict(self) -> dict:
        """JSON-ready: the ``power`` CLI contract (SI units, frequencies in Hz), but for
        its ``warnings``, which the CLI adds (:func:`held_port_warnings` needs the
        system, and :meth:`passivity_warnings`)."""
        return {
            "system": self.system,
            "method": self.method,
            "frequency_hz": self.frequency_hz.tolist(),
            "power_w": {k: v.tolist() for k, v in self.power_w.items()},
            "dissipated_w": {k: v.tolist() for k, v in self.dissipated_w.items()},
            "stages": [{"label": f"S{i + 1}", "name": n, "kind": k}
                       for i, (n, k) in enumerate(zip(self.stage_names, self.stage_kinds))],
            "n_modes": self.n_modes,
            "discretization": self.discretization,
        }


def lossless_warnings(system: System) -> list[str]:
    """A chain in which nothing dissipates, in words (none: ``[]``): every isolator's loss
    factor and every beam layer's is 0. Its steady-state power is then zero away from
    resonances (the forces and velocities are in quadrature), so the powers computed are
    round-off, signs included."""
    for s in system.stages:
        if isinstance(s, IsolatorSet) and s.loss_factor != 0.0:
            return []
        if isinstance(s, BeamStage) and s.beam.is_lossy:
            return []
    return ["no stage dissipates (every isolator's and every beam layer's loss factor is 0): "
            "the steady-state powers are zero and the values given are round-off"]


def held_ports(system: System, result: PowerResult, rtol: float = 1e-9) -> dict:
    """``(stage index, "input" | "output") -> bool mask``: the beam ports of ``result``
    that do not move at any frequency.

    A port counts as held where, at every frequency, its velocity is below ``rtol``
    times that of the beam's whole mass under the port's force, ``|v| omega m <= rtol
    |f|`` (the mode shapes of a clamped end are not exactly 0 there: 6e-38 m/s under
    1 N on the Section 4 base), and some frequency loads it. The last stage's outputs
    (grounded, held as the chain says) are not listed.
    """
    resp = result.response
    if resp is None:
        return {}
    out = {}
    omega = 2.0 * np.pi * np.asarray(result.frequency_hz, float)[:, None]
    for i, s in enumerate(system.stages):
        if not isinstance(s, BeamStage):
            continue
        for side, ports, v, f in (("input", s.inputs, resp.v_in[i], resp.f_in[i]),
                                  ("output", s.outputs, resp.v_out[i], resp.f_out[i])):
            if ports is None or not len(ports) or v.shape[1] != len(ports):
                continue
            if side == "output" and i == len(system.stages) - 1:
                continue
            loaded = np.abs(f) > 0.0
            out[(i, side)] = np.all(~loaded | (np.abs(v) * omega * s.beam.mass
                                               <= rtol * np.abs(f)), axis=0) & np.any(loaded,
                                                                                       axis=0)
    return out


def held_port_warnings(system: System, result: PowerResult, rtol: float = 1e-9) -> list[str]:
    """Beam ports that do not move at any frequency of ``result`` (:func:`held_ports`), in
    words (none: ``[]``).

    A port where the beam's edge holds the skin's deflection (at a clamped end, say)
    passes no power: the isolators there carry their force straight into the support.
    That is a valid chain, but rarely the one meant.
    """
    out = []
    for (i, side), held in held_ports(system, result, rtol).items():
        s = system.stages[i]
        ports = s.inputs if side == "input" else s.outputs
        still = [x for j, x in enumerate(ports.x) if held[j]]
        if not still:
            continue
        ends = [f"its {edge} {side_name} end" for end, edge, side_name in
                ((0.0, s.edges[0], "left"), (s.beam.length, s.edges[1], "right"))
                if end in still]
        at = (" and ".join(ends) + (" hold" if len(ends) > 1 else " holds") if ends
              else "its edges and ports hold")
        out.append(f"S{i + 1} ({s.name}): the {side} port(s) at x = "
                   f"{', '.join(f'{x:g}' for x in still)} m on the {ports.skin} skin do not "
                   f"move at any frequency ({at} them): no power passes through them")
    return out


def stage_mobility(stage, omega: np.ndarray, n_modes: int) -> TwoPort:
    """The two-port mobility of any stage over the angular frequencies ``omega``."""
    if isinstance(stage, MachineSet):
        return machine_mobility(stage, omega)
    if isinstance(stage, IsolatorSet):
        return isolator_mobility(stage, omega)
    if isinstance(stage, BeamStage):
        return beam_mobility(stage, n_modes, omega)
    raise TypeError(f"unknown stage {stage!r}")  # pragma: no cover


def chain_mobilities(system: System, omega: np.ndarray, n_modes: int | None = None) -> list[TwoPort]:
    """Mobilities of S_1 ... S_n; ``n_modes`` overrides the system's modes per beam."""
    out = []
    for s in system.stages:
        modes = (n_modes or system.beam_modes(s)) if isinstance(s, BeamStage) else 0
        out.append(stage_mobility(s, omega, modes))
    return out


@single_threaded
def power_flow(system: System, frequencies_hz: np.ndarray | None = None,
               method: str = "progressive", n_modes: int | None = None, *,
               elements: int = DEFAULT_ELEMENTS, degree: int = DEFAULT_DEGREE) -> PowerResult:
    """Power flow spectra of a system.

    Parameters
    ----------
    system : System
    frequencies_hz : array_like, optional
        Default: the system's frequency grid.
    method : {"progressive", "direct", "full"}
        The progressive recursion of Eq. (2); the same mobilities coupled in
        one solve; or the full model without modal truncation.
    n_modes : int, optional
        Elastic modes per beam for the modal methods (default: the system's).
    elements, degree : int
        The full model's beam discretization (:func:`pfa.full.beam_mesh`).

    Returns
    -------
    PowerResult
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; choose from {', '.join(METHODS)}")
    f = system.frequency.values() if frequencies_hz is None else np.asarray(frequencies_hz, float)
    if f.ndim != 1 or f.size == 0 or np.any(f <= 0):
        raise ValueError("frequencies must be a non-empty list of positive values [Hz]")
    omega = 2.0 * np.pi * f
    names = tuple(s.name for s in system.stages)
    kinds = tuple(s.kind for s in system.stages)
    disc = {}
    if method == "full":
        resp, diss, disc = full_response(system, omega, elements=elements, degree=degree)
        modes = {s.name: None for s in system.stages if isinstance(s, BeamStage)}
    else:
        blocks = chain_mobilities(system, omega, n_modes)
        solver = progressive if method == "progressive" else direct
        resp = solver(blocks, system.excitation.vector())
        diss = _dissipation(system, omega, resp)
        modes = {s.name: (n_modes or system.beam_modes(s))
                 for s in system.stages if isinstance(s, BeamStage)}
    power = {f"P{i + 1}": resp.input_power(i) for i in range(system.n_stages)}
    dissipated = {f"S{i + 1}": d for i, d in enumerate(diss)}
    return PowerResult(system.name, method, f, names, kinds, power, dissipated, modes, disc, resp)


def _dissipation(system: System, omega: np.ndarray, resp: ChainResponse) -> list[np.ndarray]:
    out = []
    for i, s in enumerate(system.stages):
        if isinstance(s, MachineSet):
            out.append(np.zeros(omega.size))
        elif isinstance(s, IsolatorSet):
            out.append(isolator_dissipation(s, omega, resp.f_in[i], resp.f_out[i]))
        else:
            out.append(resp.input_power(i) - resp.output_power(i))
    return out
