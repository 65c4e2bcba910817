"""Power-flow systems: a chain of substructures, its excitation and its frequency grid.

A :class:`System` is an ordered chain ``S_1, S_2, ..., S_n`` of substructures
(:class:`MachineSet`, :class:`IsolatorSet`, :class:`BeamStage`). Each has input
ports and output ports; the outputs of ``S_i`` are joined one to one, in order,
to the inputs of ``S_{i+1}``. The excitation acts on the inputs of ``S_1``.
When the last substructure has output ports they are held fixed (grounded).

Every quantity is SI: m, kg, kg m^2, N/m, N; frequencies in Hz. Velocities
and forces at the ports are vertical and positive *downwards*, the convention
of :mod:`hsapt` and of the paper.

The case-file section, read by :func:`cases.systems.read_systems`::

    [systems.section4]
    title = "..."
    n_modes = 60                        # elastic modes per beam
    frequency_hz = { min = 1.0, max = 1000.0, points = 2000 }   # log-spaced
    excitation = { forces = [1.0, 2.0], phases_deg = [0.0, 0.0] }
    assumptions = { n_modes = "why", ... }                      # optional, text

    [[systems.section4.stages]]
    kind = "machines"
    name = "machines"
    masses = [50.0, 30.0]
    inertias = [0.0208, 0.0125]
    mount_offsets = [[-0.025, 0.025], [-0.025, 0.025]]
    centres = [0.075, 0.225]            # optional: checked against the raft positions

    [[systems.section4.stages]]
    kind = "isolators"
    name = "upper_isolators"
    count = 4
    stiffness = 20e3                    # N/m, K of one isolator
    mass = 0.5
    loss_factor = 0.05

    [[systems.section4.stages]]
    kind = "beam"
    name = "raft"
    beam = "raft"                       # a [beams.*] table of the same file
    edges = "free"
    inputs = { skin = "top", x = [0.05, 0.10, 0.20, 0.25] }
    outputs = { skin = "bottom", x = [0.075, 0.15, 0.225] }   # omit on the last beam
    patch = 0.010                       # optional: contact footprint of every port [m],
                                        # used by the plane FE model (method full-fem) only

Examples
--------
>>> iso = IsolatorSet("S2", count=2, stiffness=2e4, mass=0.5, loss_factor=0.05)
>>> iso.n_inputs, iso.n_outputs
(2, 2)
>>> iso.stiffness_complex
(20000+1000j)
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Union

import numpy as np

from .model import Beam, parse_edges

__all__ = ["MachineSet", "IsolatorSet", "Ports", "BeamStage", "Stage", "Excitation",
           "FrequencyGrid", "System", "check_chain", "SKINS", "STAGE_KINDS"]

#: The skins a beam port can sit on.
SKINS = ("top", "bottom")
#: The kinds of substructure a chain is made of.
STAGE_KINDS = ("machines", "isolators", "beam")


@dataclass(frozen=True)
class MachineSet:
    """Rigid machines, each a mass with a pitch inertia on its own mounts (Eqs. 3-6).

    Each machine moves vertically and pitches in the plane of the beam. Its
    inputs are the points where the excitation acts (``force_offsets`` from its
    centre of mass, default the centre itself); its outputs are its mounts
    (``mount_offsets``, signed distances along x from the centre of mass).
    The inputs are ordered machine by machine; so are the outputs.

    Parameters
    ----------
    name : str
    masses : tuple of float
        m_k [kg].
    inertias : tuple of float
        J_k, moments of inertia about the centre of mass for pitch [kg m^2].
    mount_offsets : tuple of tuple of float
        Signed x offsets of each machine's mounts from its centre of mass [m].
    force_offsets : tuple of float, optional
        Signed x offset of the excitation point of each machine [m]; zero by default.
    centres : tuple of float, optional
        x of each centre of mass on the beam the mounts stand on (through one
        isolator stage) [m]; when given, the reader checks the beam's input
        positions against ``centres + mount_offsets``.
    """

    name: str
    masses: tuple[float, ...]
    inertias: tuple[float, ...]
    mount_offsets: tuple[tuple[float, ...], ...]
    force_offsets: tuple[float, ...] | None = None
    centres: tuple[float, ...] | None = None
    kind: str = field(default="machines", init=False)

    def __post_init__(self):
        if self.force_offsets is None:
            object.__setattr__(self, "force_offsets", (0.0,) * len(self.masses))

    @property
    def n_machines(self) -> int:
        return len(self.masses)

    @property
    def n_inputs(self) -> int:
        return self.n_machines

    @property
    def n_outputs(self) -> int:
        return sum(len(m) for m in self.mount_offsets)

    @property
    def mount_positions(self) -> tuple[float, ...] | None:
        """Absolute x of every mount, machine by machine, when ``centres`` are known."""
        if self.centres is None:
            return None
        return tuple(c + s for c, offs in zip(self.centres, self.mount_offsets) for s in offs)


@dataclass(frozen=True)
class IsolatorSet:
    """Identical isolators side by side (Eqs. 7-12).

    Each isolator is a spring ``2 K*``, a mass ``M`` and a spring ``2 K*`` in
    series, ``K* = K (1 + i eta)``: its static stiffness is ``K``. Input ``l``
    and output ``l`` are the two ends of isolator ``l``.

    Parameters
    ----------
    name : str
    count : int
    stiffness : float
        K of one isolator [N/m].
    mass : float
        M of one isolator [kg], positive (a massless spring has no two-port mobility).
    loss_factor : float
        eta of the isolator material.
    """

    name: str
    count: int
    stiffness: float
    mass: float
    loss_factor: float = 0.0
    kind: str = field(default="isolators", init=False)

    @property
    def n_inputs(self) -> int:
        return self.count

    @property
    def n_outputs(self) -> int:
        return self.count

    @property
    def stiffness_complex(self) -> complex:
        """K* = K (1 + i eta) [N/m]."""
        return self.stiffness * (1.0 + 1j * self.loss_factor)

    def scaled(self, stiffness: float = 1.0) -> "IsolatorSet":
        """A copy with the stiffness multiplied by a factor."""
        return dataclasses.replace(self, stiffness=self.stiffness * stiffness)


@dataclass(frozen=True)
class Ports:
    """Points on one skin of a beam: ``skin`` ('top' or 'bottom') and x [m]."""

    skin: str
    x: tuple[float, ...]

    @property
    def field(self) -> str:
        """The :mod:`hsapt` field name of the skin's deflection, ``wt`` or ``wb``."""
        return "wt" if self.skin == "top" else "wb"

    def __len__(self) -> int:
        return len(self.x)


@dataclass(frozen=True)
class BeamStage:
    """A sandwich beam with ports on its skins (Eqs. 13-19).

    Parameters
    ----------
    name : str
    beam : Beam
    edges : (str, str)
        Left and right edge conditions (:data:`sandwich.model.EDGE_CONDITIONS`).
    inputs : Ports
    outputs : Ports, optional
        None for the last beam of a chain (no further substructure).
    n_modes : int, optional
        Elastic modes of this beam; the system's ``n_modes`` when None.
    patch : float, optional
        Contact footprint of every port along the span [m], for the plane FE
        model (:mod:`fem.ports`; a plane model cannot take a point load). None:
        :data:`fem.ports.DEFAULT_PATCH` (10 mm, the reason given there). The
        beam models of :mod:`pfa` (HSAPT) take point ports and ignore it.
    """

    name: str
    beam: Beam
    edges: tuple[str, str]
    inputs: Ports
    outputs: Ports | None = None
    n_modes: int | None = None
    patch: float | None = None
    kind: str = field(default="beam", init=False)

    @property
    def n_inputs(self) -> int:
        return len(self.inputs)

    @property
    def n_outputs(self) -> int:
        return 0 if self.outputs is None else len(self.outputs)

    def with_beam(self, beam: Beam) -> "BeamStage":
        return dataclasses.replace(self, beam=beam)


Stage = Union[MachineSet, IsolatorSet, BeamStage]


@dataclass(frozen=True)
class Excitation:
    """Complex force amplitudes [N] on the inputs of the first substructure,
    ``f e^{i omega t}``, the same at every frequency."""

    forces: tuple[complex, ...]

    def vector(self) -> np.ndarray:
        return np.asarray(self.forces, dtype=complex)


@dataclass(frozen=True)
class FrequencyGrid:
    """``points`` log-spaced frequencies from ``fmin`` to ``fmax`` [Hz]."""

    fmin: float
    fmax: float
    points: int

    def values(self) -> np.ndarray:
        return np.geomspace(self.fmin, self.fmax, self.points)


@dataclass(frozen=True)
class System:
    """A chain of substructures S_1 ... S_n with its excitation.

    Parameters
    ----------
    name : str
    stages : tuple of Stage
        In chain order; ``S_i`` is ``stages[i - 1]``.
    excitation : Excitation
    frequency : FrequencyGrid
    n_modes : int
        Elastic modes per beam (rigid-body modes are always added).
    title : str
    assumptions : dict of str to str
        What the case states that its source does not give, and why.
    """

    name: str
    stages: tuple
    excitation: Excitation
    frequency: FrequencyGrid
    n_modes: int
    title: str = ""
    assumptions: dict = field(default_factory=dict, compare=False, hash=False)

    def __post_init__(self):
        check_chain(self.stages, len(self.excitation.forces))

    @property
    def n_stages(self) -> int:
        return len(self.stages)

    @property
    def labels(self) -> list[str]:
        """``S1``, ``S2``, ... in chain order."""
        return [f"S{i + 1}" for i in range(self.n_stages)]

    def index(self, name: str) -> int:
        """Position (0-based) of the stage called ``name`` (or ``S<i>``)."""
        for i, s in enumerate(self.stages):
            if s.name == name or f"S{i + 1}" == name:
                return i
        raise KeyError(f"no stage {name!r}; stages are "
                       f"{', '.join(s.name for s in self.stages)}")

    def stage(self, name: str) -> Stage:
        return self.stages[self.index(name)]

    def replace_stage(self, name: str, new: Stage) -> "System":
        """A copy with one stage replaced (for parameter studies)."""
        i = self.index(name)
        stages = self.stages[:i] + (new,) + self.stages[i + 1:]
        return dataclasses.replace(self, stages=stages)

    def beam_modes(self, stage: BeamStage) -> int:
        return stage.n_modes if stage.n_modes is not None else self.n_modes


def check_chain(stages, n_forces: int) -> None:
    """Raise ValueError when the port counts of neighbouring stages differ."""
    if not stages:
        raise ValueError("a system needs at least one stage")
    if n_forces != stages[0].n_inputs:
        raise ValueError(f"the excitation has {n_forces} forces but the first stage "
                         f"{stages[0].name!r} has {stages[0].n_inputs} inputs")
    for a, b in zip(stages[:-1], stages[1:]):
        if a.n_outputs != b.n_inputs:
            raise ValueError(f"stage {a.name!r} has {a.n_outputs} outputs but the next stage "
                             f"{b.name!r} has {b.n_inputs} inputs")
