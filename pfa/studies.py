"""The parameter studies of Figs 6-10: the system's spectra for each variant of one parameter.

Each study changes one thing and recomputes the power flow of every variant
(same frequencies, same method, same modes). Values the paper gives are used
as given (core thickness 20 to 80 mm; skin modulus and core shear modulus
x0.1, x1, x10 of 36 GPa and 20 MPa; isolator stiffness ratios 0.1, 1, 10);
values it does not give are documented assumptions (the skin thicknesses,
the intermediate core thicknesses, the core loss factors).

Examples
--------
>>> from cases.loader import load_case, CASES_DIR
>>> system = load_case(CASES_DIR / "section4_raft.toml").sections["systems"]["section4"]
>>> s = study(system, "upper_isolator_stiffness", frequencies_hz=[5.0, 50.0], n_modes=10)
>>> s.labels
('K/Kref = 0.1', 'K/Kref = 1', 'K/Kref = 10')
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import numpy as np

from sandwich.systems import System

from .power import PowerResult, power_flow

__all__ = ["Study", "StudySpec", "STUDIES", "study", "Studies"]


@dataclass(frozen=True)
class Study:
    """The spectra of each variant of one parameter.

    Attributes
    ----------
    name, title, figure : str
    parameter : str
        What is varied, with its unit.
    values : tuple of float
    labels : tuple of str
    reference : int
        Index of the variant with the case's own value.
    results : tuple of PowerResult
    """

    name: str
    title: str
    figure: str
    parameter: str
    values: tuple
    labels: tuple
    reference: int
    results: tuple

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.results[0].frequency_hz

    def spectra(self, key: str = "P5") -> dict[str, np.ndarray]:
        """label -> the power ``key`` of that variant [W]."""
        return {lab: r.power_w[key] for lab, r in zip(self.labels, self.results)}


@dataclass(frozen=True)
class StudySpec:
    """How to build the variants of one study."""

    name: str
    title: str
    figure: str
    parameter: str
    stage: str
    defaults: tuple
    label: Callable[[float], str]
    modify: Callable          # (stage, value) -> stage
    assumption: str = ""


def _skins(stage, **change):
    beam = stage.beam
    for which in ("top", "bottom"):
        beam = beam.with_layer(which, **{k: (v(getattr(beam, which)) if callable(v) else v)
                                         for k, v in change.items()})
    return stage.with_beam(beam)


def _core(stage, **change):
    beam = stage.beam
    core = beam.core
    new = {k: (v(core) if callable(v) else v) for k, v in change.items()}
    return stage.with_beam(beam.with_layer("core", **new))


def _mm(v):
    return f"{1e3 * v:g} mm"


STUDIES: dict[str, StudySpec] = {s.name: s for s in (
    StudySpec("raft_core_thickness", "Fig. 6a: core thickness of the raft", "6a",
              "raft core thickness [m]", "raft", (0.020, 0.040, 0.060, 0.080), _mm,
              lambda st, v: _core(st, thickness=v),
              "20 and 80 mm from the paper; 40 and 60 mm in between (not given)"),
    StudySpec("raft_skin_thickness", "Fig. 6b: skin thickness of the raft", "6b",
              "raft skin thickness, both skins [m]", "raft", (0.0005, 0.0010, 0.0020), _mm,
              lambda st, v: _skins(st, thickness=v),
              "not given: half and twice the 1.0 mm reference"),
    StudySpec("base_core_thickness", "Fig. 7a: core thickness of the base", "7a",
              "base core thickness [m]", "base", (0.020, 0.040, 0.060, 0.080), _mm,
              lambda st, v: _core(st, thickness=v),
              "not given: the raft's 20-80 mm of Fig. 6a"),
    StudySpec("base_skin_thickness", "Fig. 7b: skin thickness of the base", "7b",
              "base skin thickness, both skins [m]", "base", (0.0005, 0.0010, 0.0020), _mm,
              lambda st, v: _skins(st, thickness=v),
              "not given: half and twice the 1.0 mm reference"),
    StudySpec("raft_skin_modulus", "Fig. 8a: skin modulus of the raft (Eref = 36 GPa)", "8a",
              "raft skin Young's modulus / 36 GPa", "raft", (0.1, 1.0, 10.0),
              lambda v: f"E/Eref = {v:g}",
              lambda st, v: _skins(st, material=lambda l: l.material.scaled(E=v))),
    StudySpec("raft_core_shear_modulus", "Fig. 8b: core shear modulus of the raft (Gref = 20 MPa)",
              "8b", "raft core shear modulus / 20 MPa", "raft", (0.1, 1.0, 10.0),
              lambda v: f"G/Gref = {v:g}",
              lambda st, v: _core(st, material=lambda l: l.material.scaled(G=v)),
              "only G is scaled; the core's transverse E stays 50 MPa"),
    StudySpec("upper_isolator_stiffness", "Fig. 9a: stiffness of the isolators S2 (Kref = 20 N/mm)",
              "9a", "S2 isolator stiffness / Kref", "upper_isolators", (0.1, 1.0, 10.0),
              lambda v: f"K/Kref = {v:g}", lambda st, v: st.scaled(stiffness=v)),
    StudySpec("lower_isolator_stiffness", "Fig. 9b: stiffness of the isolators S4 (Kref = 40 N/mm)",
              "9b", "S4 isolator stiffness / Kref", "lower_isolators", (0.1, 1.0, 10.0),
              lambda v: f"K/Kref = {v:g}", lambda st, v: st.scaled(stiffness=v)),
    StudySpec("raft_core_loss_factor", "Fig. 10: core loss factor of the raft", "10",
              "raft core loss factor", "raft", (0.005, 0.05, 0.5),
              lambda v: f"eta = {v:g}",
              lambda st, v: _core(st, material=lambda l: dataclasses.replace(l.material, eta=v)),
              "not given: a decade either side of the 0.05 reference, as in Figs 8-9"),
)}


def study(system: System, name: str, values=None, *, frequencies_hz=None,
          n_modes: int | None = None, method: str = "progressive",
          stage: str | None = None) -> Study:
    """Run one parameter study (a key of :data:`STUDIES`).

    Parameters
    ----------
    system : System
    name : str
    values : sequence of float, optional
        The parameter values; default ``STUDIES[name].defaults``.
    frequencies_hz, n_modes, method
        As for :func:`pfa.power_flow`.
    stage : str, optional
        The stage varied; default ``STUDIES[name].stage``.
    """
    spec = STUDIES[name]
    values = tuple(spec.defaults if values is None else values)
    target = stage or spec.stage
    original = system.stage(target)
    results = tuple(power_flow(system.replace_stage(target, spec.modify(original, v)),
                               frequencies_hz, method=method, n_modes=n_modes)
                    for v in values)
    ref = _reference_index(spec, original, values)
    return Study(spec.name, spec.title, spec.figure, spec.parameter, values,
                 tuple(spec.label(v) for v in values), ref, results)


def _reference_index(spec: StudySpec, stage, values) -> int:
    """The variant equal to the case itself (or the nearest to it)."""
    probe = {"raft_core_thickness": lambda s: s.beam.core.thickness,
             "base_core_thickness": lambda s: s.beam.core.thickness,
             "raft_skin_thickness": lambda s: s.beam.top.thickness,
             "base_skin_thickness": lambda s: s.beam.top.thickness,
             "raft_core_loss_factor": lambda s: s.beam.core.material.eta}.get(spec.name)
    target = 1.0 if probe is None else probe(stage)
    v = np.asarray(values, float)
    return int(np.argmin(np.abs(np.log(np.clip(v, 1e-300, None)) - np.log(max(target, 1e-300)))))


class Studies:
    """Studies of one system computed once, on demand, and shared by the claims.

    Parameters
    ----------
    system : System
    frequencies_hz, n_modes, method
        As for :func:`pfa.power_flow`; the system's grid and modes by default.
    values : dict, optional
        study name -> parameter values, overriding the defaults.
    """

    def __init__(self, system: System, *, frequencies_hz=None, n_modes=None,
                 method="progressive", values: dict | None = None):
        self.system = system
        self.frequencies_hz = (system.frequency.values() if frequencies_hz is None
                               else np.asarray(frequencies_hz, float))
        self.n_modes = n_modes
        self.method = method
        self.values = dict(values or {})
        self._cache: dict[str, Study] = {}
        self._base: PowerResult | None = None

    def __getitem__(self, name: str) -> Study:
        if name not in self._cache:
            self._cache[name] = study(self.system, name, self.values.get(name),
                                      frequencies_hz=self.frequencies_hz,
                                      n_modes=self.n_modes, method=self.method)
        return self._cache[name]

    @property
    def reference(self) -> PowerResult:
        """The power flow of the system itself."""
        if self._base is None:
            self._base = power_flow(self.system, self.frequencies_hz, method=self.method,
                                    n_modes=self.n_modes)
        return self._base
