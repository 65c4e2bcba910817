"""Sweeps and Monte Carlo studies of a case: the entry points.

:func:`run_sweep` and :func:`run_monte_carlo` take a case (a path, raw case
data or a loaded case) and a study specification (a validated spec of
:mod:`cases.uq.spec` or the study's TOML table as a dict), build one
validated case per point (:mod:`cases.uq.params`), run the points on an
:class:`~cases.uq.engine.Engine` and return a :class:`StudyOutput`: plain
data (pandas DataFrames, dicts of lists) and the data of the figures
(histograms, sensitivity bars, sweep curves, convergence of the mean), no
plotting.

Examples
--------
>>> from cases.loader import CASES_DIR
>>> spec = {"type": "sweep", "parameters": [
...     {"path": "materials.pvc_lossy.rho", "values": [50.0, 100.0]}],
...     "quantities": [{"kind": "beam_mass", "beam": "raft"}]}
>>> out = run_sweep(CASES_DIR / "section4_raft.toml", spec, scheduler="inline")
>>> [round(m, 6) for m in out.points["mass_raft"]]
[0.0882, 0.0972]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from sandwich.errors import CaseError
from .design import grid, monte_carlo_design, saltelli_design
from .engine import Engine, PointJob
from .params import read_case_source, set_values, strip_studies, validate
from .spec import MonteCarloSpec, SweepSpec, quantity_names, validate_study
from .stats import STAT_NAMES, convergence, histogram, percentile_name, sobol_indices, summary

__all__ = ["StudyOutput", "run_sweep", "run_monte_carlo"]


@dataclass
class StudyOutput:
    """What a sweep or a Monte Carlo study gives, as plain data.

    Attributes
    ----------
    kind : str
        ``"sweep"`` or ``"monte_carlo"``.
    points : pandas.DataFrame
        One row per point, in the design's order: the parameters (columns by
        their names) and every output.
    quantities : dict
        What checks can refer to: ``name -> {"values", "labels", "unit"}``
        (a sweep: one value per grid point; Monte Carlo: the statistics,
        ``P5_band_50_300.p95``, and Sobol indices, ``...S1.<parameter>``).
    statistics : pandas.DataFrame or None
        Monte Carlo: one row per output (and per parameter, with its exact
        mean and standard deviation), the statistics as columns.
    sensitivity : pandas.DataFrame or None
        Monte Carlo with sensitivity: one row per (output, parameter), columns
        S1, S1_conf, ST, ST_conf.
    sensitivity_points : pandas.DataFrame or None
        The Saltelli design's points and outputs.
    convergence : dict
        Monte Carlo: ``output -> {"n", "mean", "sem"}``.
    figures : list of dict
        Figure data: ``kind`` one of ``histogram``, ``sensitivity_bars``,
        ``convergence``, ``sweep_curve``, with the numbers to draw.
    provenance : dict
        The engine (scheduler address, workers), the design and the run's
        counts and seconds.
    """

    kind: str
    points: Any
    quantities: dict
    statistics: Any = None
    sensitivity: Any = None
    sensitivity_points: Any = None
    convergence: dict = field(default_factory=dict)
    figures: list = field(default_factory=list)
    provenance: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready."""
        def frame(df):
            return None if df is None else df.to_dict(orient="list")

        return {"kind": self.kind, "points": frame(self.points), "quantities": self.quantities,
                "statistics": frame(self.statistics), "sensitivity": frame(self.sensitivity),
                "convergence": self.convergence, "figures": self.figures,
                "provenance": self.provenance, "units": self.units}


# ==================================================================== helpers
def _prepare(case, spec, kind: str, name: str):
    src = read_case_source(case)
    base = validate(src.data, src.source)
    if isinstance(spec, dict):
        spec = validate_study(spec, base, source=src.source, key_path=f"studies.{name}")
    want = SweepSpec if kind == "sweep" else MonteCarloSpec
    if not isinstance(spec, want):
        raise TypeError(f"expected a {kind} study, got {type(spec).__name__}")
    return src, base, spec


def _models(src, spec, rows: list[dict], what: str) -> list:
    import dataclasses

    out = []
    model_data = strip_studies(src.data)   # the studies do not change the model
    for i, values in enumerate(rows):
        data = set_values(model_data, values, source=src.source)
        try:
            # the raw data stays here: a task needs the model objects only
            out.append(dataclasses.replace(validate(data, src.source), raw={}))
        except CaseError as exc:
            text = ", ".join(f"{k} = {v:.6g}" for k, v in values.items())
            raise CaseError(exc.source, exc.key,
                            f"{exc.problem} ({what} {i} of {spec.key_path or 'the study'}: "
                            f"{text})") from None
    return out


def _engine(engine, scheduler, client, n_workers):
    if engine is not None:
        return engine, False
    return Engine(scheduler, client=client, n_workers=n_workers), True


def _units(spec) -> dict:
    return {n: u for q in spec.quantities for n, u in zip(q.names(), q.units())}


def _outputs(spec) -> list[str]:
    return [n for q in spec.quantities for n in q.names()]


def _run(src, spec, rows_by_design: list[tuple[str, list[dict]]], quick: bool, engine, scheduler,
         client, n_workers, progress):
    jobs, labels, bounds = [], [], []
    for what, rows in rows_by_design:
        models = _models(src, spec, rows, what)
        start = len(jobs)
        jobs += [PointJob(m, spec.quantities, quick) for m in models]
        labels += [f"{what} {i} of {spec.key_path or 'the study'}" for i in range(len(rows))]
        bounds.append((start, len(jobs)))
    eng, own = _engine(engine, scheduler, client, n_workers)
    try:
        results, run_stats = eng.run_points(jobs, progress=progress, labels=labels)
        prov = eng.provenance()
    finally:
        if own:
            eng.close()
    prov["run"] = run_stats
    return [results[a:b] for a, b in bounds], prov


def _frame(params, rows: list[dict], results: list[dict], outputs: list[str]):
    import pandas as pd

    cols = {p.name: [r[p.path] for r in rows] for p in params}
    for o in outputs:
        cols[o] = [res[o] for res in results]
    return pd.DataFrame(cols)


# ====================================================================== sweep
def run_sweep(case, spec, *, scheduler: str | None = None, client=None, engine: Engine | None = None,
              n_workers: int | None = None, quick: bool = False,
              progress: Callable[[int, int, float], None] | None = None,
              name: str = "sweep") -> StudyOutput:
    """Run a sweep: the case at every point of the grid.

    Parameters
    ----------
    case : str, Path, dict or Case
        The case file, its raw data, or the loaded case.
    spec : SweepSpec or dict
        The study; a dict is the study's TOML table, validated here (key
        paths ``studies.<name>....`` in messages).
    scheduler, client, engine, n_workers
        Where to run (:class:`~cases.uq.engine.Engine`): by default a new
        LocalCluster, one worker per core; ``scheduler="tcp://HOST:PORT"``
        a running cluster; ``"inline"`` this process; or an open engine.
    quick : bool
        The quantities' quick frequency grids.
    progress : callable, optional
        ``progress(done, total, eta_seconds)``.

    Returns
    -------
    StudyOutput
        ``points``: one row per grid point (the product's last parameter
        varying fastest); ``quantities``: each output over the points.
    """
    src, base, spec = _prepare(case, spec, "sweep", name)
    values = {p.path: list(p.values) for p in spec.parameters}
    rows = grid(values, spec.combine)
    (results,), prov = _run(src, spec, [("point", rows)], quick, engine, scheduler, client,
                            n_workers, progress)
    outputs, units = _outputs(spec), _units(spec)
    df = _frame(spec.parameters, rows, results, outputs)
    labels = [", ".join(f"{p.name}={r[p.path]:.6g}" for p in spec.parameters) for r in rows]
    quantities = {o: {"values": [res[o] for res in results], "labels": labels, "unit": units[o]}
                  for o in outputs}
    figures = [_sweep_curve(spec, rows, results, o, units[o]) for o in outputs]
    prov["design"] = {"kind": "sweep", "combine": spec.combine, "points": len(rows)}
    assert set(quantities) == set(quantity_names(spec))
    return StudyOutput("sweep", df, quantities, figures=figures, provenance=prov, units=units)


def _sweep_curve(spec: SweepSpec, rows, results, output: str, unit: str) -> dict:
    """One curve over the first parameter per combination of the others."""
    first, others = spec.parameters[0], spec.parameters[1:]
    series: dict[str, dict] = {}
    for r, res in zip(rows, results):
        label = ", ".join(f"{p.name}={r[p.path]:.4g}" for p in others) if others \
            and spec.combine == "product" else output
        s = series.setdefault(label, {"label": label, "x": [], "y": []})
        s["x"].append(r[first.path])
        s["y"].append(res[output])
    x = [v for s in series.values() for v in s["x"]]
    log_x = min(x) > 0 and max(x) / min(x) >= 10
    return {"kind": "sweep_curve", "output": output, "unit": unit, "x_name": first.name,
            "x_path": first.path, "log_x": bool(log_x), "series": list(series.values())}


# ================================================================ Monte Carlo
def run_monte_carlo(case, spec, *, scheduler: str | None = None, client=None,
                    engine: Engine | None = None, n_workers: int | None = None,
                    quick: bool = False, samples: int | None = None,
                    progress: Callable[[int, int, float], None] | None = None,
                    name: str = "monte_carlo") -> StudyOutput:
    """Run a Monte Carlo study: the case at N samples of the parameters.

    Parameters
    ----------
    case, spec, scheduler, client, engine, n_workers, progress
        As :func:`run_sweep` (``spec`` a MonteCarloSpec or the TOML table).
    quick : bool
        ``quick_samples`` (and the sensitivity's quick base samples, the
        quantities' quick frequency grids) instead of the full profile.
    samples : int, optional
        Override the number of samples of the plain design (``--samples``).

    Returns
    -------
    StudyOutput
        ``points``: the N samples and their outputs; ``statistics``;
        ``convergence`` of the mean with N; with a ``sensitivity`` table the
        Sobol indices (``sensitivity``, and the Saltelli design's points).
    """
    src, base, spec = _prepare(case, spec, "monte_carlo", name)
    if samples is not None and samples < 2:
        raise CaseError("command line", "--samples", f"must be at least 2, got {samples}")
    n = spec.n_samples(quick, samples)
    dists = spec.distributions
    R = None if spec.correlation is None else np.array(spec.correlation)
    X = monte_carlo_design(dists, n, method=spec.design, seed=spec.seed, correlation=R)
    paths = [p.path for p in spec.parameters]
    rows = [dict(zip(paths, map(float, x))) for x in X]
    designs = [("sample", rows)]
    problem = None
    if spec.sensitivity is not None:
        nb = spec.sensitivity.quick_base_samples if quick else spec.sensitivity.base_samples
        Xs, problem = saltelli_design(dists, nb, seed=spec.seed, correlation=R)
        srows = [dict(zip(paths, map(float, x))) for x in Xs]
        designs.append(("sensitivity sample", srows))
    res, prov = _run(src, spec, designs, quick, engine, scheduler, client, n_workers, progress)
    outputs, units = _outputs(spec), _units(spec)
    df = _frame(spec.parameters, rows, res[0], outputs)

    stat_cols = list(STAT_NAMES) + [percentile_name(q) for q in spec.percentiles]
    stat_rows, quantities, conv, figures = [], {}, {}, []
    for p, dist in zip(spec.parameters, dists):
        s = summary(df[p.name].to_numpy(), spec.percentiles)
        stat_rows.append({"name": p.name, "role": "parameter", "unit": "", **s,
                          "exact mean": dist.mean, "exact std": dist.std,
                          "distribution": dist.describe()})
    for o in outputs:
        v = df[o].to_numpy(dtype=float)
        s = summary(v, spec.percentiles)
        stat_rows.append({"name": o, "role": "output", "unit": units[o], **s})
        for k in stat_cols:
            quantities[f"{o}.{k}"] = {"values": [s[k]], "labels": [o], "unit":
                                      "" if k == "n" else units[o]}
        conv[o] = convergence(v)
        h = histogram(v, spec.histogram_bins)
        figures.append({"kind": "histogram", "output": o, "unit": units[o], **h,
                        "mean": s["mean"], "percentiles": {percentile_name(q): s[percentile_name(q)]
                                                           for q in spec.percentiles}})
        figures.append({"kind": "convergence", "output": o, "unit": units[o], **conv[o]})
    import pandas as pd

    statistics = pd.DataFrame(stat_rows)
    sens_df = sens_points = None
    if problem is not None:
        sens_points = _frame(spec.parameters, designs[1][1], res[1], outputs)
        sens_rows = []
        for o in outputs:
            idx = sobol_indices(problem, sens_points[o].to_numpy(dtype=float), seed=spec.seed,
                                num_resamples=spec.sensitivity.num_resamples)
            for j, p in enumerate(spec.parameters):
                sens_rows.append({"output": o, "parameter": p.name,
                                  **{k: idx[k][j] for k in ("S1", "S1_conf", "ST", "ST_conf")}})
                quantities[f"{o}.S1.{p.name}"] = {"values": [idx["S1"][j]], "labels": [o],
                                                  "unit": ""}
                quantities[f"{o}.ST.{p.name}"] = {"values": [idx["ST"][j]], "labels": [o],
                                                  "unit": ""}
            figures.append({"kind": "sensitivity_bars", "output": o,
                            "parameters": [p.name for p in spec.parameters], **idx,
                            "correlated": spec.correlation is not None})
        sens_df = pd.DataFrame(sens_rows)
    prov["design"] = {"kind": "monte_carlo", "method": spec.design, "seed": spec.seed,
                      "samples": n, "quick": quick,
                      "sensitivity_samples": 0 if problem is None else len(designs[1][1]),
                      "correlated": spec.correlation is not None}
    assert set(quantities) == set(quantity_names(spec))
    return StudyOutput("monte_carlo", df, quantities, statistics=statistics,
                       sensitivity=sens_df, sensitivity_points=sens_points, convergence=conv,
                       figures=figures, provenance=prov, units=units)

