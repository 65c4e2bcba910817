"""The ``sweep`` and ``monte_carlo`` study tables of a case file: reading and validation.

Every key is checked with the project's strict reader (:class:`cases.schema.Table`):
an unknown key, a bad value, a parameter path that does not lead to a number
of the case, a beam or system the case does not have, raise
:class:`~sandwich.errors.CaseError` with the file and the exact key path
(``studies.mc.parameters[2].cov``).

A sweep::

    [studies.s2_stiffness]
    type = "sweep"
    combine = "product"                       # or "zip" (lists of one length)
    [[studies.s2_stiffness.parameters]]
    path = "systems.section4.stages[1].stiffness"
    name = "K2"                               # optional; default the path
    scale = [0.1, 1.0, 10.0]                  # multiples of the case's value; or
    # values = [2e3, 2e4, 2e5]                # the values themselves; or
    # range = { min = 2e3, max = 2e5, points = 9, spacing = "log" }   # or "linear"
    [[studies.s2_stiffness.quantities]]
    kind = "band_power"                       # see cases.uq.quantities
    system = "section4"
    powers = ["P1", "P3", "P5"]
    bands = [[1.0, 50.0], [50.0, 300.0], [300.0, 1000.0]]

A Monte Carlo study::

    [studies.mc]
    type = "monte_carlo"
    samples = 1024                            # the full run
    quick_samples = 256                       # --quick (default min(samples, 256))
    design = "sobol"                          # or "lhs" (scipy.stats.qmc, scrambled)
    seed = 14
    percentiles = [5, 50, 95]                 # default
    histogram_bins = 30                       # default
    correlation = [[1.0, 0.7], [0.7, 1.0]]    # optional, parameters' order (Gaussian copula)
    sensitivity = { method = "sobol", base_samples = 256, quick_base_samples = 32 }  # optional
    [[studies.mc.parameters]]
    path = "materials.core.E"
    name = "E_core"
    distribution = "lognormal"                # normal, lognormal, uniform, truncated_normal
    cov = 0.15                                # or std; mean defaults to the case's value
    # min = ..., max = ...                    # uniform; truncated_normal (either or both)

Quantity tables (``[[studies.NAME.quantities]]``), by ``kind``:

* ``modes``: ``beam``, ``edges`` (default ``"free"``), ``n_modes`` (default 20),
  ``mode_kind`` (default ``"elastic"``), ``indices`` (1-based, default ``[1]``);
* ``band_power``: ``system``, ``powers`` (default ``["P1", "P3", "P5"]``), ``bands``,
  ``frequencies = { points, quick_points }`` (default the system's grid; quick 500);
* ``peaks``: ``system``, ``power`` (default ``"P5"``), ``band`` (default the
  system's range), ``count`` (default 3), ``prominence_db`` (default 6),
  ``frequencies``, ``name`` (prefix, default the power);
* ``beam_mass``: ``beam``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
import numpy as np

from sandwich.errors import CaseError
from sandwich.model import parse_edges
from ..schema import Table
from .design import COMBINE, DESIGNS, DISTRIBUTIONS, Distribution, check_correlation
from .params import get_value, validate
from .quantities import (MODE_KINDS, QUANTITY_KINDS, BandPowerQuantity, FrequencyPoints,
                         MassQuantity, ModesQuantity, PeaksQuantity)
from .stats import STAT_NAMES, percentile_name

__all__ = ["Parameter", "Sensitivity", "SweepSpec", "MonteCarloSpec", "read_sweep",
           "read_monte_carlo", "validate_study", "quantity_names", "STUDY_KINDS"]

#: The study types of this package.
STUDY_KINDS = ("sweep", "monte_carlo")
#: Keys of a study table that the caller (``cases.studies``) reads.
_COMMON_KEYS = ("type", "title", "description", "checks")


@dataclass(frozen=True)
class Parameter:
    """A varied number of the case: its key path, a name, the case's value,
    and the sweep's values or the Monte Carlo distribution."""

    path: str
    name: str
    nominal: float | None
    values: tuple[float, ...] | None = None
    distribution: Distribution | None = None


@dataclass(frozen=True)
class Sensitivity:
    """Sobol indices (SALib) on a Saltelli design of ``base_samples`` (d + 2) points."""

    method: str
    base_samples: int
    quick_base_samples: int
    num_resamples: int = 200


@dataclass(frozen=True)
class SweepSpec:
    parameters: tuple[Parameter, ...]
    combine: str
    quantities: tuple
    key_path: str = ""

    kind = "sweep"


@dataclass(frozen=True)
class MonteCarloSpec:
    parameters: tuple[Parameter, ...]
    samples: int
    quick_samples: int
    design: str
    seed: int
    quantities: tuple
    correlation: tuple | None = None
    percentiles: tuple[float, ...] = (5.0, 50.0, 95.0)
    histogram_bins: int = 30
    sensitivity: Sensitivity | None = None
    key_path: str = ""

    kind = "monte_carlo"

    @property
    def distributions(self) -> list[Distribution]:
        return [p.distribution for p in self.parameters]

    def n_samples(self, quick: bool = False, override: int | None = None) -> int:
        if override is not None:
            return int(override)
        return self.quick_samples if quick else self.samples


# ====================================================================== readers
def read_sweep(t: Table, case) -> SweepSpec:
    """Read a ``sweep`` study's own keys (the caller reads type, title,
    description, checks and calls ``finish``)."""
    combine = t.string("combine", default="product", choices=COMBINE)
    params = tuple(_sweep_parameter(pt, case) for pt in _parameter_tables(t))
    _unique_names(t, params)
    if combine == "zip":
        n = {len(p.values) for p in params}
        if len(n) > 1:
            raise t.error("combine", f"zip needs value lists of one length; they have "
                                     f"{', '.join(str(len(p.values)) for p in params)}")
    quantities = read_quantities(t, case)
    return SweepSpec(params, combine, quantities, t.path)


def read_monte_carlo(t: Table, case) -> MonteCarloSpec:
    """Read a ``monte_carlo`` study's own keys (as :func:`read_sweep`)."""
    samples = t.integer("samples", minimum=2)
    quick = t.integer("quick_samples", default=min(samples, 256), minimum=2)
    design = t.string("design", default="sobol", choices=DESIGNS)
    seed = t.integer("seed", minimum=0, maximum=2**32 - 1)  # numpy seeds: 32 bits
    percentiles = tuple(t.numbers("percentiles", default=[5.0, 50.0, 95.0], min_length=1))
    for i, q in enumerate(percentiles):
        if not 0.0 <= q <= 100.0:
            raise t.error(f"percentiles[{i}]", f"must lie in [0, 100], got {q!r}")
    bins = t.integer("histogram_bins", default=30, minimum=1)
    params = tuple(_mc_parameter(pt, case) for pt in _parameter_tables(t))
    _unique_names(t, params)
    correlation = None
    if t.has("correlation"):
        raw = t.raw("correlation")
        d = len(params)
        if not isinstance(raw, list) or len(raw) != d:
            raise t.error("correlation", f"must be a list of {d} rows (one per parameter)")
        rows = []
        for i, row in enumerate(raw):
            rt = Table({"row": row}, t.source, t.key_path("correlation"))
            rows.append(tuple(rt.numbers("row", length=d)))
        try:
            check_correlation(np.array(rows), d)
        except ValueError as exc:
            raise t.error("correlation", str(exc)) from None
        correlation = tuple(rows)
    sens = None
    if t.has("sensitivity"):
        st = t.table("sensitivity")
        method = st.string("method", default="sobol", choices=("sobol",))
        base = st.integer("base_samples", minimum=2)
        qbase = st.integer("quick_base_samples", default=min(base, 32), minimum=2)
        for key, v in (("base_samples", base), ("quick_base_samples", qbase)):
            if v & (v - 1):
                raise st.error(key, f"must be a power of two (Saltelli's design), got {v}")
        resamples = st.integer("num_resamples", default=200, minimum=10)
        st.finish()
        sens = Sensitivity(method, base, qbase, resamples)
    quantities = read_quantities(t, case)
    return MonteCarloSpec(params, samples, quick, design, seed, quantities, correlation,
                          percentiles, bins, sens, t.path)


def validate_study(data: dict, case, *, source: str | None = None,
                   key_path: str = "study") -> SweepSpec | MonteCarloSpec:
    """Validate a whole study table (a dict as from TOML) against a case.

    ``case`` is a :class:`~cases.loader.Case` or raw case data; ``key_path``
    (``studies.NAME``) prefixes every key in messages. The keys ``title``,
    ``description`` and ``checks`` are left to the case's study reader.
    """
    from ..loader import Case

    if not isinstance(case, Case):
        case = validate(case, source or "case")
    source = source or str(case.path)
    t = Table(data, source, key_path)
    kind = t.string("type", choices=STUDY_KINDS)
    t.mark_used(*[k for k in _COMMON_KEYS if t.has(k)])
    spec = (read_sweep if kind == "sweep" else read_monte_carlo)(t, case)
    t.finish()
    return spec


# ------------------------------------------------------------------ parameters
def _parameter_tables(t: Table) -> list[Table]:
    tables = t.tables("parameters")
    if not tables:
        raise t.error("parameters", "missing: give at least one [[...parameters]] table")
    return tables


def _nominal(pt: Table, case) -> tuple[str, float | None]:
    path = pt.string("path")
    try:
        value = get_value(case.raw, path, source=pt.source)
    except CaseError as exc:
        raise pt.error("path", f"{path!r}: {exc.key}: {exc.problem}") from None
    if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))):
        raise pt.error("path", f"{path!r} holds {type(value).__name__}, not a number")
    return path, None if value is None else float(value)


def _check_settable(pt: Table, case, path: str, trial: float) -> None:
    """A path to a key absent from the case (an optional key such as ``eta``)
    must be one the loader accepts: try it with a value of the parameter."""
    from .params import set_values

    try:
        validate(set_values(case.raw, {path: trial}, source=pt.source), pt.source)
    except CaseError as exc:
        if exc.key == path:
            raise pt.error("path", f"{path!r}: {exc.problem}") from None


def _sweep_parameter(pt: Table, case) -> Parameter:
    path, nominal = _nominal(pt, case)
    name = pt.string("name", default=path)
    forms = [k for k in ("values", "scale", "range") if pt.has(k)]
    if len(forms) != 1:
        raise pt.error("values", "give exactly one of values, scale (multiples of the case's "
                                 "value) or range")
    form = forms[0]
    if form == "values":
        values = pt.numbers("values", min_length=1)
    elif form == "scale":
        if nominal is None:
            raise pt.error("scale", f"{path!r} has no value in the case to scale; give values")
        values = [nominal * s for s in pt.numbers("scale", min_length=1)]
    else:
        rt = pt.table("range")
        lo, hi = rt.number("min"), rt.number("max")
        n = rt.integer("points", minimum=2)
        spacing = rt.string("spacing", default="linear", choices=("linear", "log"))
        if not hi > lo:
            raise rt.error("max", f"must exceed min ({lo:g}), got {hi:g}")
        if spacing == "log" and not lo > 0:
            raise rt.error("min", f"must be positive for log spacing, got {lo!r}")
        rt.finish()
        values = (np.geomspace(lo, hi, n) if spacing == "log" else np.linspace(lo, hi, n)).tolist()
    if nominal is None:
        _check_settable(pt, case, path, float(values[0]))
    pt.finish()
    return Parameter(path, name, nominal, values=tuple(float(v) for v in values))


def _mc_parameter(pt: Table, case) -> Parameter:
    path, nominal = _nominal(pt, case)
    name = pt.string("name", default=path)
    kind = pt.string("distribution", choices=DISTRIBUTIONS)
    if nominal is None and not pt.has("mean") and kind != "uniform":
        _check_settable(pt, case, path, 1.0)
    try:
        if kind == "uniform":
            dist = Distribution.uniform(pt.number("min"), pt.number("max"))
        else:
            if pt.has("mean"):
                mean = pt.number("mean")
            elif nominal is None:
                raise pt.error("mean", f"missing: {path!r} has no value in the case to "
                                       f"take as the mean")
            else:
                mean = nominal
            forms = [k for k in ("std", "cov") if pt.has(k)]
            if len(forms) != 1:
                raise pt.error("std", "give exactly one of std and cov (std / |mean|)")
            spread = {forms[0]: pt.number(forms[0], positive=True)}
            if kind == "normal":
                dist = Distribution.normal(mean, **spread)
            elif kind == "lognormal":
                if not mean > 0:
                    raise pt.error("mean", f"a lognormal parameter needs a positive mean, "
                                           f"got {mean!r}")
                dist = Distribution.lognormal(mean, **spread)
            else:
                lo = pt.number("min", default=-math.inf)
                hi = pt.number("max", default=math.inf)
                if not (pt.has("min") or pt.has("max")):
                    raise pt.error("min", "a truncated normal needs min, max or both")
                dist = Distribution.truncated_normal(mean, **spread, low=lo, high=hi)
    except ValueError as exc:
        raise pt.error("distribution", str(exc)) from None
    if nominal is None:
        _check_settable(pt, case, path, dist.mean)
    pt.finish()
    return Parameter(path, name, nominal, distribution=dist)


def _unique_names(t: Table, params) -> None:
    seen = {}
    for i, p in enumerate(params):
        if p.name in seen:
            raise t.error(f"parameters[{i}].name", f"duplicate parameter name {p.name!r}")
        if p.path in {q.path for q in params[:i]}:
            raise t.error(f"parameters[{i}].path", f"{p.path!r} is varied twice")
        seen[p.name] = i


# ------------------------------------------------------------------ quantities
def read_quantities(t: Table, case) -> tuple:
    tables = t.tables("quantities")
    if not tables:
        raise t.error("quantities", "missing: give at least one [[...quantities]] table")
    out, names = [], {}
    for qt in tables:
        q = read_quantity(qt, case)
        for n in q.names():
            if n in names:
                raise qt.error("", f"gives {n!r}, as does the quantity {names[n]}")
            names[n] = qt.path
        out.append(q)
    return tuple(out)


def _system(qt: Table, case):
    systems = case.sections.get("systems", {})
    name = qt.string("system")
    if name not in systems:
        raise qt.error("system", f"no system {name!r} in the case; it has "
                                 f"{', '.join(systems) or 'none'}")
    return name, systems[name]


def _beam(qt: Table, case) -> str:
    name = qt.string("beam")
    if name not in case.beams:
        raise qt.error("beam", f"no beam {name!r} in the case; it has "
                               f"{', '.join(case.beams) or 'none'}")
    return name


def _frequencies(qt: Table, system) -> FrequencyPoints:
    g = qt.table("frequencies", default={})
    points = g.integer("points", default=None, minimum=2) if g.has("points") else None
    quick = g.integer("quick_points", default=None, minimum=2) if g.has("quick_points") else None
    g.finish()
    return FrequencyPoints(points, quick)


def _band(qt: Table, key: str, raw, system) -> tuple[float, float]:
    bt = Table({"band": raw}, qt.source, qt.path)
    lo, hi = bt.numbers("band", length=2, positive=True)
    fg = system.frequency
    if not lo < hi:
        raise qt.error(key, "the band's first frequency must be the lower")
    if lo < fg.fmin * (1 - 1e-12) or hi > fg.fmax * (1 + 1e-12):
        raise qt.error(key, f"[{lo:g}, {hi:g}] Hz must lie within the system's frequency range "
                            f"[{fg.fmin:g}, {fg.fmax:g}] Hz")
    return float(lo), float(hi)


def _powers(qt: Table, key: str, names: list[str], system) -> None:
    valid = [f"P{i + 1}" for i in range(system.n_stages)]
    for i, p in enumerate(names):
        if p not in valid:
            raise qt.error(f"{key}[{i}]" if key == "powers" else key,
                           f"no power {p!r}; the system has {', '.join(valid)}")


def read_quantity(qt: Table, case):
    kind = qt.string("kind", choices=QUANTITY_KINDS)
    if kind == "modes":
        beam = _beam(qt, case)
        edges = qt.apply("edges", parse_edges, default="free")
        n_modes = qt.integer("n_modes", default=20, minimum=1)
        mode_kind = qt.string("mode_kind", default="elastic", choices=MODE_KINDS)
        raw = qt.raw("indices", [1])
        if not isinstance(raw, list) or not raw or not all(
                isinstance(i, int) and not isinstance(i, bool) and i >= 1 for i in raw):
            raise qt.error("indices", f"must be a list of whole numbers >= 1, got {raw!r}")
        if max(raw) > n_modes:
            raise qt.error("indices", f"asks for mode {max(raw)} of a kind but only {n_modes} "
                                      f"elastic modes are solved (n_modes)")
        label = beam + "_" + (edges[0] if edges[0] == edges[1] else f"{edges[0]}_{edges[1]}")
        q = ModesQuantity(beam, edges, n_modes, mode_kind, tuple(raw), label.replace("-", "_"))
    elif kind == "band_power":
        name, system = _system(qt, case)
        powers = qt.strings("powers", default=["P1", "P3", "P5"][:system.n_stages])
        _powers(qt, "powers", powers, system)
        raw = qt.raw("bands")
        if not isinstance(raw, list) or not raw:
            raise qt.error("bands", "must be a list of [from, to] pairs [Hz]")
        bands = tuple(_band(qt, f"bands[{i}]", b, system) for i, b in enumerate(raw))
        q = BandPowerQuantity(name, tuple(powers), bands, _frequencies(qt, system))
    elif kind == "peaks":
        name, system = _system(qt, case)
        power = qt.string("power", default=f"P{system.n_stages}")
        _powers(qt, "power", [power], system)
        fg = system.frequency
        band = _band(qt, "band", qt.raw("band", [fg.fmin, fg.fmax]), system)
        count = qt.integer("count", default=3, minimum=1)
        prom = qt.number("prominence_db", default=6.0, positive=True)
        label = qt.string("name", default="")
        q = PeaksQuantity(name, power, band, count, prom, _frequencies(qt, system), label)
    else:
        q = MassQuantity(_beam(qt, case))
    qt.finish()
    return q


# ------------------------------------------------------------------ names
def quantity_names(spec: SweepSpec | MonteCarloSpec) -> frozenset[str]:
    """Every quantity name a check can refer to.

    A sweep gives each output with one value per grid point
    (``P5_band_50_300``). A Monte Carlo study gives each output's statistics,
    ``<output>.<stat>`` with stat one of mean, std, sem, min, max, n and the
    percentiles (``p05``, ``p50``, ``p95``), and with a sensitivity table its
    Sobol indices ``<output>.S1.<parameter>``, ``<output>.ST.<parameter>``.
    """
    outputs = [n for q in spec.quantities for n in q.names()]
    if isinstance(spec, SweepSpec):
        return frozenset(outputs)
    stats = list(STAT_NAMES) + [percentile_name(q) for q in spec.percentiles]
    names = {f"{o}.{s}" for o in outputs for s in stats}
    if spec.sensitivity is not None:
        for o in outputs:
            for p in spec.parameters:
                names.update({f"{o}.S1.{p.name}", f"{o}.ST.{p.name}"})
    return frozenset(names)

