"""The reader of the ``[systems.NAME]`` section of a case file (the data: :mod:`sandwich.systems`)."""

from __future__ import annotations

import math

import numpy as np

from sandwich.model import Beam, parse_edges
from sandwich.systems import (SKINS, STAGE_KINDS, BeamStage, Excitation, FrequencyGrid, IsolatorSet,
                              MachineSet, Ports, Stage, System, check_chain)

from .loader import Case, register_section
from .schema import Table

__all__ = ["read_systems"]


# ---------------------------------------------------------------- reader
def read_systems(table: Table, case: Case) -> dict[str, System]:
    """Reader of the ``[systems.NAME]`` section (registered with the loader)."""
    return {name: _system(name, t, case) for name, t in table.subtables().items()}


_SYSTEM_KEYS = ("title", "description", "n_modes", "frequency_hz", "excitation", "assumptions",
                "stages")
_STAGE_KEYS = {
    "machines": ("kind", "name", "masses", "inertias", "mount_offsets", "force_offsets", "centres"),
    "isolators": ("kind", "name", "count", "stiffness", "mass", "loss_factor"),
    "beam": ("kind", "name", "beam", "edges", "inputs", "outputs", "n_modes", "patch"),
}


def _reject_unknown(t: Table, allowed) -> None:
    """A typo is reported as the unknown key it is, before any key it hides."""
    for key in t.keys():
        if key not in allowed:
            raise t.error(key, f"unknown key; expected one of {', '.join(allowed)}")


def _system(name: str, t: Table, case: Case) -> System:
    _reject_unknown(t, _SYSTEM_KEYS)
    title = t.string("title", default=name)
    t.mark_used("description")
    n_modes = t.integer("n_modes", minimum=1)
    freq = _frequency(t.table("frequency_hz"))
    assumptions = {}
    if t.has("assumptions"):
        a = t.table("assumptions")
        assumptions = {k: a.string(k) for k in a.keys()}
        a.finish()
    stage_tables = t.tables("stages")
    if not stage_tables:
        raise t.error("stages", "missing: a system needs at least one [[...stages]] table")
    stages, names = [], set()
    for st in stage_tables:
        stage = _stage(st, case)
        if stage.name in names:
            raise st.error("name", f"duplicate stage name {stage.name!r}")
        names.add(stage.name)
        stages.append(stage)
    for i in range(len(stages) - 1):
        a, b = stages[i], stages[i + 1]
        if a.n_outputs != b.n_inputs:
            raise stage_tables[i + 1].error(
                "", f"stage {b.name!r} has {b.n_inputs} inputs but the stage before it, "
                    f"{a.name!r}, has {a.n_outputs} outputs")
    _check_mount_geometry(stages, stage_tables)
    excitation = _excitation(t.table("excitation"), stages[0])
    t.finish()
    return System(name=name, stages=tuple(stages), excitation=excitation, frequency=freq,
                  n_modes=n_modes, title=title, assumptions=assumptions)


def _frequency(t: Table) -> FrequencyGrid:
    fmin = t.number("min", positive=True)
    fmax = t.number("max", positive=True)
    points = t.integer("points", minimum=2)
    if not fmax > fmin:
        raise t.error("max", f"must exceed min ({fmin:g} Hz), got {fmax:g}")
    t.finish()
    return FrequencyGrid(fmin, fmax, points)


def _excitation(t: Table, first: Stage) -> Excitation:
    forces = t.numbers("forces", length=first.n_inputs)
    phases = t.numbers("phases_deg", default=[0.0] * len(forces), length=len(forces))
    t.finish()
    return Excitation(tuple(complex(f * np.exp(1j * math.radians(p)))
                            for f, p in zip(forces, phases)))


def _stage(t: Table, case: Case) -> Stage:
    kind = t.string("kind", choices=STAGE_KINDS)
    _reject_unknown(t, _STAGE_KEYS[kind])
    name = t.string("name")
    reader = {"machines": _machines, "isolators": _isolators, "beam": _beam_stage}[kind]
    stage = reader(name, t, case)
    t.finish()
    return stage


def _machines(name: str, t: Table, case: Case) -> MachineSet:
    masses = t.numbers("masses", positive=True, min_length=1)
    n = len(masses)
    inertias = t.numbers("inertias", positive=True, length=n)
    raw = t.raw("mount_offsets")
    if not isinstance(raw, list) or len(raw) != n:
        raise t.error("mount_offsets", f"must be a list of {n} lists (one per machine)")
    offsets = []
    for i, row in enumerate(raw):
        key = f"mount_offsets[{i}]"
        if not isinstance(row, list) or not row:
            raise t.error(key, "must be a non-empty list of numbers (offsets in m)")
        for j, v in enumerate(row):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise t.error(f"{key}[{j}]", f"must be a finite number, got {v!r}")
        offsets.append(tuple(float(v) for v in row))
    force_offsets = tuple(t.numbers("force_offsets", default=[0.0] * n, length=n))
    centres = t.numbers("centres", default=None, length=n) if t.has("centres") else None
    return MachineSet(name, tuple(masses), tuple(inertias), tuple(offsets), force_offsets,
                      None if centres is None else tuple(centres))


def _isolators(name: str, t: Table, case: Case) -> IsolatorSet:
    return IsolatorSet(name, count=t.integer("count", minimum=1),
                       stiffness=t.number("stiffness", positive=True),
                       mass=t.number("mass", positive=True),
                       loss_factor=t.number("loss_factor", default=0.0, nonnegative=True))


def _beam_stage(name: str, t: Table, case: Case) -> BeamStage:
    beam_name = t.string("beam")
    if beam_name not in case.beams:
        raise t.error("beam", f"undefined beam {beam_name!r}; defined are "
                              f"{', '.join(case.beams) or 'none'}")
    beam = case.beams[beam_name]
    edges = t.apply("edges", parse_edges)
    inputs = _ports(t.table("inputs"), beam)
    outputs = _ports(t.table("outputs"), beam) if t.has("outputs") else None
    n_modes = t.integer("n_modes", minimum=1) if t.has("n_modes") else None
    patch = None
    if t.has("patch"):
        patch = t.number("patch", positive=True)
        t.check("patch", patch <= beam.length,
                f"the contact footprint must not be longer than the beam "
                f"({beam.length:g} m), got {patch:g} m")
    return BeamStage(name, beam, edges, inputs, outputs, n_modes, patch)


def _ports(t: Table, beam: Beam) -> Ports:
    skin = t.string("skin", choices=SKINS)
    x = t.numbers("x", min_length=1)
    for i, xi in enumerate(x):
        if not 0.0 <= xi <= beam.length:
            raise t.error(f"x[{i}]", f"must lie on the beam, in [0, {beam.length:g}] m; got {xi!r}")
    t.finish()
    return Ports(skin, tuple(x))


def _check_mount_geometry(stages, tables) -> None:
    """Machines with ``centres`` must stand, through one isolator stage, over
    the next beam's input positions."""
    for i, s in enumerate(stages[:-2]):
        if s.kind != "machines" or s.centres is None:
            continue
        iso, beam = stages[i + 1], stages[i + 2]
        if iso.kind != "isolators" or beam.kind != "beam":
            continue
        for j, (xm, xb) in enumerate(zip(s.mount_positions, beam.inputs.x)):
            if abs(xm - xb) > 1e-9:
                raise tables[i + 2].error(
                    f"inputs.x[{j}]", f"is {xb:g} m but mount {j} of {s.name!r} stands at "
                                      f"centre + offset = {xm:g} m")


register_section("systems", read_systems)
