"""The ``sweep`` and ``monte_carlo`` study types: :mod:`cases.uq` in a case file.

``read_params`` is :func:`cases.uq.spec.read_sweep` /
:func:`~cases.uq.spec.read_monte_carlo` (every key validated when the file is
read, with its key path), the declared quantities are
:func:`cases.uq.spec.quantity_names` (so a check naming
``P5_band_50_300.p95`` is refused at read time if the study gives no such
statistic), and ``run`` is :func:`cases.uq.run_sweep` /
:func:`~cases.uq.run_monte_carlo` on the run's engine
(:attr:`cases.results.RunContext.engine`; ``inline`` without one). A Monte
Carlo study also gives ``design.samples``, the number of samples it actually
ran (``samples``, ``quick_samples`` or ``--samples``), so that a check of the
number of finite results can follow the effective N::

    [[studies.mc.checks]]
    id = "no_sample_lost"
    quantity = "P5_band_50_300.n"
    reference = "design.samples"
    reference_kind = "closed-form"
    tolerance = { abs = 0.5 }

Results: every quantity of the study output; its DataFrames as tables (the
statistics, the Sobol indices, a sweep's points; a Monte Carlo study's samples
as a table when there are at most :data:`MAX_SAMPLE_ROWS`); its figure data
drawn by :func:`reports.uq_figures.panels_plot`, one PNG per kind.
"""

from __future__ import annotations

import math

from ..loader import Case
from ..results import ResultFigure, ResultTable, RunContext, StudyResult
from ..schema import Table
from .base import StudyType

__all__ = ["Sweep", "MonteCarlo", "MAX_SAMPLE_ROWS", "SAMPLES_QUANTITY"]

#: A Monte Carlo study's samples go into the report as a table up to this many.
MAX_SAMPLE_ROWS = 64
#: The quantity holding a Monte Carlo study's effective number of samples.
SAMPLES_QUANTITY = "design.samples"

_TITLES = {"histogram": "Histograms of the outputs (mean: solid; percentiles: dashed)",
           "convergence": "Convergence of the mean with the number of samples (± 2 sem)",
           "sensitivity_bars": "Sobol indices: first order S1 and total ST (bootstrap 95 % "
                               "intervals)",
           "sweep_curve": "The outputs over the sweep"}


def _engine(ctx: RunContext):
    if ctx.engine is not None:
        return ctx.engine, False
    from ..uq import INLINE, Engine

    return Engine(INLINE), True


def _add_quantities(res: StudyResult, out) -> None:
    for name, q in out.quantities.items():
        res.add(name, q["values"], q["labels"], q["unit"])


def _draw(res: StudyResult, spec, out, ctx: RunContext, eng=None) -> None:
    """The study's figures, one PNG per kind. On a cluster (``eng`` with a client)
    each is drawn by a worker and returned as bytes, side by side (the workers are
    idle once the points are done, and drawing is most of a quick study's time in
    this process; and the runner runs its sweeps and Monte Carlo studies in threads
    there, where pyplot must not draw); inline here otherwise. The same PNG either
    way."""
    items, where = [], []
    for kind in ("histogram", "convergence", "sensitivity_bars", "sweep_curve"):
        data = [d for d in out.figures if d["kind"] == kind]
        if not data:
            continue
        items.append((data, f"{spec.title}: {kind.replace('_', ' ')}"))
        where.append((kind, *ctx.figure_path(f"{spec.name}_{kind}.png")))
    if eng is not None and getattr(eng, "client", None) is not None:
        pngs = eng.map(_render_task, items, key_prefix=f"figure-{spec.name}",
                       labels=[f"figure {spec.name}_{k}" for k, _, _ in where], priority=2)
    else:
        pngs = [_render_task(item) for item in items]
    for (kind, path, rel), png in zip(where, pngs):
        with open(path, "wb") as f:
            f.write(png)
        res.figures.append(ResultFigure(_TITLES[kind], rel, _caption(kind, out)))


def _render_task(item: tuple) -> bytes:
    """One figure's PNG (module level: workers import it by name)."""
    from reports.uq_figures import panels_png

    data, title = item
    return panels_png(data, title=title)


def _caption(kind: str, out) -> str:
    d = out.provenance.get("design", {})
    if out.kind == "sweep":
        return f"{d.get('points')} points ({d.get('combine')})."
    text = f"{d.get('samples')} samples ({d.get('method')} design, seed {d.get('seed')})."
    if kind == "sensitivity_bars":
        text = (f"Saltelli design of {d.get('sensitivity_samples')} points (SALib)."
                + (" The parameters are correlated: the indices are those of the copula's "
                   "independent factors, in the order of the parameters." if
                   d.get("correlated") else ""))
    return text


def _engine_note(prov: dict) -> str:
    run = prov.get("run", {})
    workers = prov.get("workers") or []
    where = (f"scheduler {prov.get('scheduler')}, {len(workers)} worker(s)" if workers
             else "in the runner's process (inline)")
    return (f"Engine: {prov.get('engine')} ({prov.get('kind')}), {where}; {run.get('points')} "
            f"points, {run.get('eigenproblems')} distinct eigenproblems, "
            f"{run.get('seconds', math.nan):.1f} s.")


class Sweep(StudyType):
    """A case at every point of a grid of its parameters (:func:`cases.uq.run_sweep`)."""

    name = "sweep"

    def read_params(self, t: Table, case: Case):
        from ..uq.spec import read_sweep

        return read_sweep(t, case)

    def quantities(self, params) -> frozenset[str]:
        from ..uq.spec import quantity_names

        return quantity_names(params)

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        from ..uq import run_sweep

        res = StudyResult(spec.id, spec.title, spec.description)
        eng, own = _engine(ctx)
        try:
            out = run_sweep(case, spec.params, engine=eng, quick=ctx.quick, name=spec.name,
                            progress=_progress(ctx, spec))
            _draw(res, spec, out, ctx, eng)
        finally:
            if own:
                eng.close()
        _add_quantities(res, out)
        _note_point_warnings(out)
        res.tables.append(ResultTable("The sweep's points and outputs", out.points,
                                      f"{spec.name}_points",
                                      note="One row per point; units: " + _units(out) + "."))
        res.notes.append(_engine_note(out.provenance))
        return res


class MonteCarlo(StudyType):
    """A case at N samples of distributions of its parameters
    (:func:`cases.uq.run_monte_carlo`)."""

    name = "monte_carlo"

    def read_params(self, t: Table, case: Case):
        from ..uq.spec import read_monte_carlo

        return read_monte_carlo(t, case)

    def quantities(self, params) -> frozenset[str]:
        from ..uq.spec import quantity_names

        return quantity_names(params) | {SAMPLES_QUANTITY}

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        from ..uq import run_monte_carlo

        res = StudyResult(spec.id, spec.title, spec.description)
        eng, own = _engine(ctx)
        try:
            out = run_monte_carlo(case, spec.params, engine=eng, quick=ctx.quick,
                                  progress=_progress(ctx, spec),
                                  samples=ctx.samples, name=spec.name)
            _draw(res, spec, out, ctx, eng)
        finally:
            if own:
                eng.close()
        _add_quantities(res, out)
        _note_point_warnings(out)
        n = out.provenance["design"]["samples"]
        res.add(SAMPLES_QUANTITY, [n], ["design"])
        res.tables.append(ResultTable("Statistics of the parameters and the outputs",
                                      out.statistics, f"{spec.name}_statistics",
                                      note=f"{n} samples; sem = std / sqrt(n). Parameters: the "
                                           f"sample's statistics beside the distribution's "
                                           f"exact mean and standard deviation."))
        if out.sensitivity is not None:
            res.tables.append(ResultTable("Sobol indices", out.sensitivity,
                                          f"{spec.name}_sobol",
                                          note=_caption("sensitivity_bars", out)))
        if len(out.points) <= MAX_SAMPLE_ROWS:
            res.tables.append(ResultTable("The samples and their outputs", out.points,
                                          f"{spec.name}_samples",
                                          note="Units: " + _units(out) + "."))
        else:
            res.notes.append(f"The {len(out.points)} samples are not tabulated here (more than "
                             f"{MAX_SAMPLE_ROWS}); `cases.uq.run_monte_carlo` gives them.")
        if ctx.samples is not None:
            res.notes.append(f"--samples {ctx.samples}: the case file's "
                             f"{'quick_samples' if ctx.quick else 'samples'} "
                             f"({spec.params.n_samples(ctx.quick)}) overridden; non-regression "
                             f"values recorded at that N differ at this one.")
        res.notes.append(_engine_note(out.provenance))
        return res


#: Warned eigenproblems of a study listed one by one in its report; the rest in one line.
MAX_WARNED_PROBLEMS = 10


def _note_point_warnings(out) -> None:
    """The warnings of the eigenproblems the study's points solved (what ``sandwich-vv
    modes`` prints for those beams), into the study's list (:func:`cases.cache.note_warnings`):
    each warned eigenproblem named by its beam, edges and number of modes and by the
    points that used it, up to :data:`MAX_WARNED_PROBLEMS`; the count of the others."""
    from sandwich.model import edges_text

    from ..cache import note_warnings

    warned = out.provenance.get("run", {}).get("warnings") or []
    for p in warned[:MAX_WARNED_PROBLEMS]:
        pts = p["points"]
        where = pts[0] + (f" and {len(pts) - 1} more point{'s' if len(pts) > 2 else ''}"
                          if len(pts) > 1 else "")
        note_warnings(f"HSAPT, {p['beam']} {edges_text(p['edges'])}, {p['n_modes']} modes, at "
                      f"{where}", p["warnings"])
    rest = warned[MAX_WARNED_PROBLEMS:]
    if rest:
        n_pts = len({x for p in rest for x in p["points"]})
        note_warnings("HSAPT", [f"{len(rest)} more eigenproblems of the study's points warned "
                                f"too (at {n_pts} points), not listed here"])


def _units(out) -> str:
    return ", ".join(f"{k} [{u}]" for k, u in out.units.items() if u) or "none"


def _progress(ctx, spec):
    """Points done of N with an ETA on stderr, when the run shows progress."""
    if not ctx.progress:
        return None
    from ..uq.engine import stderr_progress

    return stderr_progress(f"{spec.name}: points")
