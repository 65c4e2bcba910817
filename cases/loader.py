"""Case files (TOML, SI units) to validated model objects.

A case file declares materials and beams (and, for the power flow and the
runner, systems, studies and checks: see those modules). The loader is strict:
an unknown or missing key, a value out of range or a reference to an undefined
material stops with a :class:`~sandwich.errors.CaseError` that names the file and
the key path.

Examples
--------
>>> import pathlib, tempfile
>>> text = '''
... [materials.gc]
... E = 36e9
... nu = 0.3
... rho = 4400.0
... [materials.pvc]
... E = 50e6
... G = 20e6
... nu = 0.25
... rho = 52.06
... [beams.b]
... length = 0.3
... width = 0.02
... top = { material = "gc", thickness = 0.0005 }
... core = { material = "pvc", thickness = 0.01905 }
... bottom = { material = "gc", thickness = 0.0005 }
... '''
>>> p = pathlib.Path(tempfile.mkdtemp()) / "c.toml"
>>> _ = p.write_text(text)
>>> case = load_case(p)
>>> case.beams["b"].core.material.G
20000000.0
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from sandwich.errors import CaseError
from sandwich.model import Beam, Layer, Material
from .schema import Table

__all__ = ["Case", "load_case", "load_case_data", "read_toml", "register_section",
           "shipped_cases", "CASES_DIR"]

#: Folder of the shipped case files.
CASES_DIR = Path(__file__).resolve().parent


@dataclass
class Case:
    """A loaded case file.

    ``materials`` and ``beams`` are always present; other sections (``systems``,
    ``studies``, ``checks`` ...) are parsed by the readers that registered for
    them with :func:`register_section` and stored in ``sections``.
    """

    path: Path
    title: str
    description: str
    materials: dict[str, Material]
    beams: dict[str, Beam]
    sections: dict[str, Any] = field(default_factory=dict)
    raw: dict = field(default_factory=dict, repr=False)

    @property
    def name(self) -> str:
        return self.path.stem

    def beam(self, name: str | None) -> Beam:
        """The beam called ``name``; with ``None``, the only beam of the case."""
        if name is None:
            if len(self.beams) == 1:
                return next(iter(self.beams.values()))
            raise CaseError(str(self.path), "beams",
                            f"the case has {len(self.beams)} beams "
                            f"({', '.join(self.beams) or 'none'}); name one with --beam")
        try:
            return self.beams[name]
        except KeyError:
            raise CaseError(str(self.path), f"beams.{name}",
                            f"no such beam; the case has {', '.join(self.beams) or 'none'}") from None


# A reader for a further top-level section: (table, case so far) -> parsed value.
SectionReader = Callable[[Table, Case], Any]
_SECTION_READERS: dict[str, SectionReader] = {}


def register_section(name: str, reader: SectionReader) -> None:
    """Declare a top-level table name and the function that reads it."""
    _SECTION_READERS[name] = reader


def read_toml(path: str | Path) -> dict:
    """Read a TOML file; a missing file or bad syntax is a CaseError."""
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise CaseError(str(path), "", "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(str(path), "", f"cannot read: {exc}") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(str(path), "", f"malformed TOML: {exc}") from None


def load_case(path: str | Path) -> Case:
    """Load and validate a case file."""
    path = Path(path)
    return load_case_data(read_toml(path), path)


def load_case_data(data: dict, path: str | Path) -> Case:
    """Validate the data of a case file already read (a dict as from TOML).

    ``path`` names the file in error messages and gives the case its name.
    Used by parameter studies, which change values of the data and validate
    the result exactly as a file is validated.
    """
    _load_section_readers()
    path = Path(path)
    top = Table(data, str(path), "")
    case_info = top.table("case", default={})
    title = case_info.string("title", default=path.stem)
    description = case_info.string("description", default="")
    case_info.mark_used(*[k for k in case_info.keys() if k in ("reference", "notes")])
    case_info.finish()

    materials = {name: _material(name, t) for name, t in top.table("materials").subtables().items()}
    if not materials:
        raise top.error("materials", "must define at least one material")
    beams = {}
    if top.has("beams"):
        for name, t in top.table("beams").subtables().items():
            beams[name] = _beam(name, t, materials)
    case = Case(path=path, title=title, description=description, materials=materials,
                beams=beams, raw=data)
    for key in top.keys():
        if key in ("case", "materials", "beams"):
            continue
        reader = _SECTION_READERS.get(key)
        if reader is None:
            known = ", ".join(["case", "materials", "beams", *sorted(_SECTION_READERS)])
            raise top.error(key, f"unknown section; known sections are {known}")
        top.mark_used(key)
        case.sections[key] = reader(top.table(key), case)
    top.finish()
    return case


#: The ranges of values the solvers can carry in double precision, and beyond
#: which a value is surely a mistake (SI units). A layer's moduli may span
#: ``MAX_STIFFNESS_RATIO`` between the stiffest and the softest layer (HSAPT's
#: and the FE model's matrices mix them; beyond it the factorisations lose every
#: digit), its thicknesses ``MAX_ASPECT`` against each other and the span.
MODULUS_RANGE = (1e2, 1e13)      # Pa: soft gels to diamond
DENSITY_RANGE = (1e-2, 1e5)      # kg/m^3: aerogels to beyond osmium
LENGTH_RANGE = (1e-6, 1e4)       # m: coatings to very long beams
MAX_LOSS_FACTOR = 10.0
MAX_STIFFNESS_RATIO = 1e10
MAX_ASPECT = 1e4


def _in_range(t: Table, key: str, value: float, bounds: tuple[float, float], unit: str) -> float:
    lo, hi = bounds
    if not lo <= value <= hi:
        raise t.error(key, f"{value:g} {unit} is outside the range this program computes "
                           f"with, [{lo:g}, {hi:g}] {unit}")
    return value


def _material(name: str, t: Table) -> Material:
    E = _in_range(t, "E", t.number("E", positive=True), MODULUS_RANGE, "Pa")
    nu = t.number("nu", open_range=(-1.0, 0.5))
    rho = _in_range(t, "rho", t.number("rho", positive=True), DENSITY_RANGE, "kg/m^3")
    G = (_in_range(t, "G", t.number("G", positive=True), MODULUS_RANGE, "Pa")
         if t.has("G") else None)
    eta = t.number("eta", default=0.0, nonnegative=True)
    if eta > MAX_LOSS_FACTOR:
        raise t.error("eta", f"must be at most {MAX_LOSS_FACTOR:g}, got {eta!r}")
    t.finish()
    return Material(name=name, E=E, nu=nu, rho=rho, G=G, eta=eta)


def _layer(t: Table, materials: dict[str, Material]) -> Layer:
    mat_name = t.string("material")
    if mat_name not in materials:
        raise t.error("material", f"undefined material {mat_name!r}; defined are "
                                  f"{', '.join(materials)}")
    thickness = _in_range(t, "thickness", t.number("thickness", positive=True), LENGTH_RANGE, "m")
    t.finish()
    return Layer(materials[mat_name], thickness)


def _beam(name: str, t: Table, materials: dict[str, Material]) -> Beam:
    length = _in_range(t, "length", t.number("length", positive=True), LENGTH_RANGE, "m")
    width = _in_range(t, "width", t.number("width", positive=True), LENGTH_RANGE, "m")
    tables = {k: t.table(k) for k in ("top", "core", "bottom")}
    layers = {k: _layer(lt, materials) for k, lt in tables.items()}
    t.finish()
    _check_proportions(t, tables, layers, length)
    return Beam(name=name, length=length, width=width, **layers)


class CaseWarning(UserWarning):
    """A case file's value that is valid but implausible (the command line prints it as
    ``sandwich-vv: warning: FILE: KEY: ...``; the computation goes on)."""


def _skins_softer_than_the_core(tables: dict[str, Table], layers: dict[str, Layer]) -> None:
    """Warn when a skin's modulus is below the core's: a sandwich beam's skins are the
    stiff layers (HSAPT's model: beams bonded to a soft core), and a skin in kPa or MPa
    typed for GPa needs a mesh of thousands of elements to come out at all."""
    import warnings

    core = layers["core"].material.E
    for k in ("top", "bottom"):
        E = layers[k].material.E
        if E < core:
            err = tables[k].error("material", f"the {k} skin's E = {E:g} Pa is below the core's "
                                              f"{core:g} Pa: not a sandwich beam (stiff skins, "
                                              f"a soft core), or a modulus not in Pa?")
            warnings.warn(CaseWarning(str(err)), stacklevel=2)


def _check_proportions(t: Table, tables: dict[str, Table], layers: dict[str, Layer],
                       length: float) -> None:
    """Refuse layers whose moduli or thicknesses double precision cannot resolve together."""
    _skins_softer_than_the_core(tables, layers)
    moduli = {(k, m): getattr(l.material, m) for k, l in layers.items() for m in ("E", "G")}
    (k_hi, m_hi), hi = max(moduli.items(), key=lambda kv: kv[1])
    (k_lo, m_lo), lo = min(moduli.items(), key=lambda kv: kv[1])
    if hi > MAX_STIFFNESS_RATIO * lo:
        raise tables[k_lo].error("material", f"its {m_lo} = {lo:g} Pa is {hi / lo:.2g} times "
                                 f"softer than the {k_hi} layer's {m_hi} = {hi:g} Pa; the "
                                 f"solvers resolve at most {MAX_STIFFNESS_RATIO:g}")
    thick = max(layers, key=lambda j: layers[j].thickness)
    for k, l in layers.items():
        if not l.thickness * MAX_ASPECT >= length:
            # name the key that is most likely wrong: a span of hundreds of metres is a
            # length in millimetres, not a thin layer
            if length > 50.0:
                raise t.error("length", f"{length:g} m is more than {MAX_ASPECT:g} times the {k} "
                                        f"layer's thickness {l.thickness:g} m, which the solvers "
                                        f"cannot resolve (a length in mm? lengths are in m)")
            raise tables[k].error("thickness", f"{l.thickness:g} m is thinner than a "
                                  f"{MAX_ASPECT:g}th of the span ({length:g} m); the solvers "
                                  f"cannot resolve it")
        if not l.thickness * MAX_ASPECT >= layers[thick].thickness:
            raise tables[k].error("thickness", f"{l.thickness:g} m is thinner than a "
                                  f"{MAX_ASPECT:g}th of the {thick} layer's "
                                  f"{layers[thick].thickness:g} m (in m: a thickness in mm?); "
                                  f"the solvers cannot resolve it")
        if l.thickness > MAX_ASPECT * length:
            raise t.error("length", f"{length:g} m is shorter than a {MAX_ASPECT:g}th of the "
                                    f"{k} layer's thickness")


def shipped_cases() -> list[Path]:
    """The case files shipped under ``cases/``, sorted by name."""
    return sorted(p for p in CASES_DIR.glob("*.toml"))


#: Modules that register readers for further top-level sections when imported
#: (``systems`` for the power flow, ``studies``/``checks`` for the runner).
SECTION_MODULES = ("cases.systems", "cases.studies")


def _load_section_readers() -> None:
    """Import the modules that register further sections.

    Kept lazy so that ``cases.loader`` has no import-time dependency on them; a
    module that is not there yet simply registers nothing.
    """
    import importlib

    for module in SECTION_MODULES:
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise
