"""Power-flow study types: Fig. 5 with the method checks (and, with a ``full_fem``
table, the FE full system against them), Figs 6-10 with the paper's Section 4
claims, and ``power_report``: the FE full-system check of any system."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..loader import Case
from ..results import ResultFigure, ResultTable, RunContext, StudyResult
from ..schema import Table
from .base import StudyType

__all__ = ["PowerSpectra", "PowerClaims", "PowerReport"]


def _read_system(t: Table, case: Case) -> str:
    systems = case.sections.get("systems", {})
    name = t.string("system")
    if name not in systems:
        raise t.error("system", f"no system {name!r} in the case; it has "
                                f"{', '.join(systems) or 'none'}")
    return name


@dataclass(frozen=True)
class Grid:
    """Log-spaced frequencies of a full and of a quick run."""

    points: int
    quick_points: int

    def values(self, system, quick: bool) -> np.ndarray:
        fg = system.frequency
        return np.geomspace(fg.fmin, fg.fmax, self.quick_points if quick else self.points)


def _read_grid(t: Table, key: str, system, default_quick: int) -> Grid:
    g = t.table(key, default={})
    points = g.integer("points", default=system.frequency.points, minimum=2)
    quick = g.integer("quick_points", default=min(points, default_quick), minimum=2)
    g.finish()
    return Grid(points, quick)


def _bands(first_elastic_hz: float, f: np.ndarray) -> dict:
    from pfa.metrics import HIGH, LOW, MEDIUM

    return {"low": LOW, "medium": MEDIUM, "high": (HIGH[0], min(HIGH[1], float(f[-1]))),
            "below_raft_mode": (float(f[0]), first_elastic_hz)}


def _note_power_warnings(system, result, label: str) -> None:
    """What ``sandwich-vv power`` warns about for ``result`` (ports that do not move, a beam
    that gives out power, a modal truncation more than 10 % off), and its beams' modal solutions' own warnings, into the running
    study's (:func:`cases.cache.note_warnings`; the modes come from the solve's cache)."""
    from pfa.power import held_port_warnings, lossless_warnings

    from ..cache import beam_modes, note_warnings

    for s in system.stages:
        n = (result.n_modes or {}).get(s.name)
        if s.kind == "beam" and n:
            beam_modes(s.beam, s.edges, n)  # (notes the solution's warnings)
    note_warnings(label, held_port_warnings(system, result) + lossless_warnings(system)
                  + result.passivity_warnings())
    from pfa.truncation import truncation_estimate

    estimate = truncation_estimate(system, result)
    note_warnings(label, estimate.warnings() if estimate is not None else [])


# ====================================================================== Fig 5
@dataclass(frozen=True)
class SpectraParams:
    system: str
    grid: Grid
    full_grid: Grid
    fe: "FeParams | None" = None


class PowerSpectra(StudyType):
    """Fig. 5: P1, P3, P5 of the system by the progressive method, judged by the
    direct solve of the same mobilities (to round-off), by the power balance of
    every machine and isolator stage (to round-off), and by the full model
    without modal truncation (band powers below the raft's first elastic mode)."""

    name = "power_spectra"

    def read_params(self, t: Table, case: Case) -> SpectraParams:
        name = _read_system(t, case)
        system = case.sections["systems"][name]
        fe = None
        if t.has("full_fem"):
            ft = t.table("full_fem")
            fe = _read_fe(ft, system)
            ft.finish()
        return SpectraParams(name, _read_grid(t, "frequencies", system, 400),
                             _read_grid(t, "full_model_frequencies", system, 100), fe)

    def quantities(self, p) -> frozenset[str]:
        own = frozenset({"progressive_vs_direct.max_rel", "power_balance.max_rel",
                         "full_vs_progressive.P1_band_rel", "full_vs_progressive.P5_band_rel",
                         "band_power", "truncation.pointwise_ratio"})
        return own | FE_QUANTITIES if p.fe is not None else own

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        import pandas as pd  # (loaded when a study runs, not when a case is read)
        import pfa
        from pfa.beams import beam_modes
        from pfa.metrics import band_power
        from reports.figures import spectra_plot

        p: SpectraParams = spec.params
        system = case.sections["systems"][p.system]
        res = StudyResult(spec.id, spec.title, spec.description)
        f = p.grid.values(system, ctx.quick)
        prog = pfa.power_flow(system, f, method="progressive")
        dire = pfa.power_flow(system, f, method="direct")
        _note_power_warnings(system, prog, f"power flow of {p.system}, progressive, "
                                           f"{f.size} frequencies")
        keys = sorted(prog.power_w, key=lambda k: int(k[1:]))
        rel = max(float(np.max(np.abs(prog.power_w[k] - dire.power_w[k]) / np.abs(dire.power_w[k])))
                  for k in keys)
        res.add("progressive_vs_direct.max_rel", [rel], ["all P, all f"])
        balance = []
        for i, kind in enumerate(prog.stage_kinds[:-1]):
            if kind in ("machines", "isolators"):
                Pi, Pn = prog.power_w[f"P{i + 1}"], prog.power_w[f"P{i + 2}"]
                D = prog.dissipated_w[f"S{i + 1}"]
                balance.append(float(np.max(np.abs(Pi - Pn - D) / np.abs(Pi))))
        res.add("power_balance.max_rel", [max(balance)], ["machines and isolators"])

        # the full model on its own (coarser) grid, against progressive on the same grid
        ff = p.full_grid.values(system, ctx.quick)
        full = pfa.power_flow(system, ff, method="full")
        prog_f = pfa.power_flow(system, ff, method="progressive")
        raft = next(s for s in system.stages if s.kind == "beam" and "free" in s.edges)
        m = beam_modes(raft.beam, raft.edges, 1)
        f_el = float(m.frequency_hz[m.elastic][0])
        bands = _bands(f_el, f)
        lo, hi = bands["below_raft_mode"]
        for k in ("P1", "P5"):
            a, b = band_power(ff, prog_f.power_w[k], (lo, hi)), band_power(ff, full.power_w[k], (lo, hi))
            res.add(f"full_vs_progressive.{k}_band_rel", [a / b - 1], [f"{lo:g}-{hi:.0f} Hz"])
        # why the modal and the full model differ: modal truncation. With twice the
        # modes the pointwise difference must shrink (the omitted modes' flexibility).
        n_modes = system.n_modes
        prog_2n = pfa.power_flow(system, ff, method="progressive", n_modes=2 * n_modes)
        band_rows = []
        names, vals = [], []
        worst = {}
        for k in ("P1", "P3", "P5"):
            for bname, band in bands.items():
                v = band_power(f, prog.power_w[k], band)
                a = band_power(ff, prog_f.power_w[k], band)
                b = band_power(ff, full.power_w[k], band)
                mk = (ff >= band[0]) & (ff <= band[1])
                d_n = float(np.max(np.abs(prog_f.power_w[k][mk] / full.power_w[k][mk] - 1)))
                d_2n = float(np.max(np.abs(prog_2n.power_w[k][mk] / full.power_w[k][mk] - 1)))
                worst[(k, bname)] = (d_n, d_2n)
                band_rows.append({
                    "power": k, "band": bname, "from [Hz]": band[0], "to [Hz]": band[1],
                    f"progressive, {f.size} f [W Hz]": v,
                    f"progressive, {ff.size} f [W Hz]": a, f"full, {ff.size} f [W Hz]": b,
                    "progressive/full - 1 (same grid)": a / b - 1,
                    f"max pointwise |prog/full - 1|, {n_modes} modes": d_n,
                    f"same, {2 * n_modes} modes": d_2n})
                names.append(f"{k}-{bname}")
                vals.append(v)
        res.add("band_power", vals, names, "W Hz")
        elastic = [(k, b) for k in ("P1", "P3", "P5") for b in ("medium", "high")]
        res.add("truncation.pointwise_ratio",
                [worst[kb][1] / worst[kb][0] for kb in elastic], [f"{k}-{b}" for k, b in elastic])
        res.tables.append(ResultTable(
            "Band-integrated power (integral of P over f): progressive and full model",
            pd.DataFrame(band_rows), f"{spec.name}_bands",
            note=f"Bands: the paper's low, medium and high frequency ranges as pfa.metrics defines "
                 f"them, and the band below the raft's first elastic mode ({f_el:.0f} Hz, "
                 f"free-free). Compare the models on the same grid ({ff.size} frequencies): on "
                 f"coarser grids a band integral over sharp resonances carries quadrature error "
                 f"of its own (the {f.size}- and {ff.size}-point progressive columns differ by "
                 f"that alone). The remaining difference is modal truncation: the "
                 f"{n_modes}-mode model lacks the static flexibility of the omitted modes, so its "
                 f"resonances sit slightly high and on their flanks it differs pointwise from the "
                 f"full model by the percentages shown; with {2 * n_modes} modes the pointwise "
                 f"difference shrinks (the 'truncation' check). Full model: {full.discretization}."))
        path, relp = ctx.figure_path(f"{spec.name}.png")
        series = {f"{k} progressive": prog.power_w[k] for k in ("P1", "P3", "P5")}
        spectra_plot(path, f, series, title="Fig. 5: power flow spectra")
        res.figures.append(ResultFigure("Fig. 5: input power P1 and transmitted powers P3, P5", relp,
                                        f"Progressive method, {prog.n_modes} modes per beam, "
                                        f"{f.size} log-spaced frequencies."))
        path, relp = ctx.figure_path(f"{spec.name}_full.png")
        series = {}
        for k in ("P1", "P5"):
            series[f"{k} progressive"] = prog_f.power_w[k]
            series[f"{k} full model"] = full.power_w[k]
        spectra_plot(path, ff, series, title="Progressive (modal) against the full model")
        res.figures.append(ResultFigure("Progressive method against the full model", relp,
                                        "The full model has no modal truncation: HSAPT p-elements "
                                        "for both beams, lumped machines and isolators."))
        if p.fe is not None:
            _fe_comparison(system, p.fe, ctx, res, spec.name)
        return res


# ====================================================================== Figs 6-10
@dataclass(frozen=True)
class ClaimsParams:
    system: str
    grid: Grid
    bands: dict


class PowerClaims(StudyType):
    """Figs 6-10: the parameter studies (P5 of every variant) and the paper's
    Section 4 claims about them, each as a metric (``claim.<name>``) that the
    case file's checks compare with the claim's threshold."""

    name = "power_claims"

    def read_params(self, t: Table, case: Case) -> ClaimsParams:
        from pfa.claims import CLAIMS, takes_band

        name = _read_system(t, case)
        system = case.sections["systems"][name]
        grid = _read_grid(t, "frequencies", system, 500)
        bt = t.table("bands", default={})
        bands = {}
        for claim in bt.keys():
            if claim not in CLAIMS:
                raise bt.error(claim, f"no such claim; claims are {', '.join(CLAIMS)}")
            if not takes_band(claim):
                raise bt.error(claim, "this claim's metric reads no band of its own (it follows "
                                      "a peak); claims with a band are "
                                      + ", ".join(n for n in CLAIMS if takes_band(n)))
            band = bt.numbers(claim, length=2, positive=True)
            bt.check(claim, band[0] < band[1], "the band's first frequency must be the lower")
            bands[claim] = tuple(band)
        bt.finish()
        return ClaimsParams(name, grid, bands)

    def quantities(self, p) -> frozenset[str]:
        from pfa.claims import CLAIMS

        return frozenset({f"claim.{name}" for name in CLAIMS} | {"claims.values"})

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        import pandas as pd  # (loaded when a study runs, not when a case is read)
        from pfa.claims import evaluate_claims
        from pfa.studies import STUDIES, Studies
        from reports.figures import spectra_plot

        p: ClaimsParams = spec.params
        system = case.sections["systems"][p.system]
        res = StudyResult(spec.id, spec.title, spec.description)
        studies = Studies(system, frequencies_hz=p.grid.values(system, ctx.quick))
        rows = []
        for c in evaluate_claims(studies, {n: {"band_hz": b} for n, b in p.bands.items()}):
            res.add(f"claim.{c.name}", [c.value], [""], c.unit)
            rows.append({"claim": c.name, "section": c.section, "figure": c.figure,
                         "the paper says": c.claim, "metric": c.metric,
                         "band [Hz]": f"{c.band_hz[0]:g}-{c.band_hz[1]:g}", "value": c.value,
                         "unit": c.unit})
        res.add("claims.values", [r["value"] for r in rows], [r["claim"] for r in rows])
        res.tables.append(ResultTable("The Section 4 claims as metrics", pd.DataFrame(rows),
                                      f"{spec.name}_claims",
                                      note="Each claim's pass/fail is the check below with the same "
                                           "name; the thresholds are declared in the case file."))
        f = studies.frequencies_hz
        from ..cache import note_warnings

        _note_power_warnings(system, studies.reference, f"power flow of {p.system}, "
                                                        f"{studies.method}, {f.size} frequencies")
        for sname, sspec in STUDIES.items():
            s = studies[sname]
            for label, r in zip(s.labels, s.results):
                note_warnings(f"power flow of {p.system}, {s.title}: {label}",
                              r.passivity_warnings())
            path, relp = ctx.figure_path(f"{spec.name}_{sname}.png")
            spectra_plot(path, f, s.spectra("P5"), title=f"{s.title}: P5")
            res.figures.append(ResultFigure(s.title, relp, f"Power into the base, P5. Varied: "
                                            f"{s.parameter}. {sspec.assumption}".strip()))
        return res


# ====================================================================== FE full system
@dataclass(frozen=True)
class FeParams:
    """The FE full-system comparison: its grid, and the explanatory computations
    (variants of the FE model, other footprints) with whether quick runs do them."""

    grid: Grid
    variants: bool
    patches: tuple
    quick_extras: bool


#: The quantities of the FE comparison (``fe.`` prefix).
FE_QUANTITIES = frozenset({
    "fe.power_balance", "fe.vs_progressive.band_rel", "fe.vs_hsapt_patch.band_rel",
    "fe.footprint.band_rel", "fe.truncation.band_rel", "fe.vs_progressive.pointwise_db",
    "fe.peaks.frequency_rel", "fe.peaks.level_db", "fe.antiplane.band_rel",
    "fe.antiplane.peaks.frequency_rel", "fe.plane_strain.peaks.frequency_rel",
    "fe.plane_strain.band_rel", "fe.patch.band_rel", "fe.patch.hsapt_band_rel",
    "fe.patch.excess_rel", "fe.band_power"})


def _read_fe(t: Table, system) -> FeParams:
    grid = _read_grid(t, "frequencies", system, 400)
    variants = t.boolean("variants", default=True)
    patches = t.numbers("patches", default=[0.005, 0.020], positive=True)
    for i, a in enumerate(patches):
        for s in system.stages:
            if s.kind == "beam":
                t.check("patches", a <= s.beam.length,
                        f"patches[{i}] = {a:g} m is longer than beam {s.name!r} "
                        f"({s.beam.length:g} m)")
    quick_extras = t.boolean("quick_extras", default=False)
    return FeParams(grid, variants, tuple(float(a) for a in patches), quick_extras)


def _fe_comparison(system, fp: FeParams, ctx: RunContext, res: StudyResult, stem: str) -> None:
    """The FE full system against the HSAPT progressive method, and why they differ:
    the quantities ``fe.*``, their table and a figure (:func:`pfa.full_fem.power_report`)."""
    import pandas as pd
    from pfa import full_fem
    from reports.figures import spectra_plot

    f = fp.grid.values(system, ctx.quick)
    extras = fp.quick_extras or not ctx.quick
    r = full_fem.power_report(system, f, variants=fp.variants and extras,
                              patches=fp.patches if extras else ())
    bands = [tuple(b) for b in r["bands"]]
    keys = r["keys"]
    blabel = [f"{lo:g}-{hi:g} Hz" for lo, hi in bands]
    rows = [(k, j) for k in keys for j in range(len(bands))]
    labels = [f"{k} {blabel[j]}" for k, j in rows]

    def flat(d):
        return [d[k][j] for k, j in rows]

    nan = [float("nan")] * len(rows)
    res.add("fe.power_balance", [r["power_balance"]], ["all stages, all f"])
    for name in ("vs_progressive", "vs_hsapt_patch", "footprint", "truncation"):
        res.add(f"fe.{name}.band_rel", flat(r[name]), labels)
    pk = [k for k in keys if k[0] == "P"]
    res.add("fe.vs_progressive.pointwise_db",
            [r["pointwise_db"][k][j] for k in pk for j in range(len(bands))],
            [f"{k} {blabel[j]}" for k in pk for j in range(len(bands))], "dB")
    plabels = [f"{r['peak_key']} {p['reference_hz']:.1f} Hz" for p in r["pairs"]]
    res.add("fe.peaks.frequency_rel", [p["frequency_ratio"] - 1 for p in r["pairs"]], plabels)
    res.add("fe.peaks.level_db", [p["level_db"] for p in r["pairs"]], plabels, "dB")
    fb = full_fem.band_powers(r["fe"], bands)
    res.add("fe.band_power", flat(fb), labels, "W Hz")
    # the explanations; NaN where not computed (their checks are quick = false)
    if "antiplane" in r:
        res.add("fe.antiplane.band_rel", flat(r["antiplane"]), labels)
        res.add("fe.antiplane.peaks.frequency_rel",
                [p["frequency_ratio"] - 1 for p in r["antiplane_pairs"]],
                [f"{r['peak_key']} {p['reference_hz']:.1f} Hz" for p in r["antiplane_pairs"]])
        res.add("fe.plane_strain.peaks.frequency_rel",
                [p["frequency_ratio"] - 1 for p in r["plane_strain_pairs"]],
                [f"{r['peak_key']} {p['reference_hz']:.1f} Hz" for p in r["plane_strain_pairs"]])
        res.add("fe.plane_strain.band_rel", flat(r["plane_strain_vs_progressive"]), labels)
    else:
        for name in ("fe.antiplane.band_rel", "fe.plane_strain.band_rel"):
            res.add(name, nan, labels)
        for name in ("fe.antiplane.peaks.frequency_rel", "fe.plane_strain.peaks.frequency_rel"):
            res.add(name, [float("nan")] * len(plabels), plabels)
    others = [a for a in sorted(set(fp.patches)) if a != full_fem.stage_patch(
        next(s for s in system.stages if s.kind == "beam"))]
    plab = [f"{k} {1000 * a:g} mm {blabel[j]}" for a in others for k, j in rows]
    if r.get("patch"):
        for name, src in (("band_rel", "patch_fe"), ("hsapt_band_rel", "patch_hsapt"),
                          ("excess_rel", "patch")):
            res.add(f"fe.patch.{name}", [r[src][a][k][j] for a in others for k, j in rows], plab)
    else:
        for name in ("band_rel", "hsapt_band_rel", "excess_rel"):
            res.add(f"fe.patch.{name}", [float("nan")] * len(plab), plab)

    table = []
    for k, j in rows:
        row = {"power": k, "band": blabel[j], "FE [W Hz]": fb[k][j],
               "FE / progressive - 1": r["vs_progressive"][k][j],
               "FE / HSAPT patch - 1": r["vs_hsapt_patch"][k][j],
               "HSAPT patch / point - 1 (footprint)": r["footprint"][k][j],
               "HSAPT point / progressive - 1 (truncation)": r["truncation"][k][j]}
        if "antiplane" in r:
            row["FE antiplane core / HSAPT patch - 1"] = r["antiplane"][k][j]
            row["FE plane strain / progressive - 1"] = r["plane_strain_vs_progressive"][k][j]
        for a in others if r.get("patch") else ():
            row[f"FE {1000 * a:g} mm / own - 1"] = r["patch_fe"][a][k][j]
            row[f"HSAPT {1000 * a:g} mm / own - 1"] = r["patch_hsapt"][a][k][j]
        table.append(row)
    mesh = "; ".join(f"{n}: {d['element']} {d['nx']} x ({d['ny_skin']}+{d['ny_core']}+"
                     f"{d['ny_skin']}), plane {d['plane']}, patch {1000 * d['patch_m']:g} mm, "
                     f"{d['dofs']} dofs reduced to {d.get('reduced_dofs')}"
                     for n, d in r["fe"].discretization["beams"].items())
    res.tables.append(ResultTable(
        "FE full system against the HSAPT progressive method: band powers", pd.DataFrame(table),
        f"{stem}_fe_bands",
        note=f"{f.size} log-spaced frequencies. FE: every beam a plane finite element model with "
             f"its ports on contact patches (pfa.full_fem; {mesh}). HSAPT patch / point: the "
             f"beams as HSAPT models without modal truncation, ports on the same patches or on "
             f"points (pfa.full_fem.hsapt_patch_system): their ratio is the footprint's effect "
             f"by HSAPT itself, and 'HSAPT point / progressive' the progressive method's modal "
             f"truncation; FE / progressive - 1 is (to first order) their sum plus what the "
             f"plane model adds (the core's in-plane stiffness: the antiplane column removes "
             f"it). Power balance of the FE system: {r['power_balance']:.2e} of max P1."))
    peak_rows = [{"peak of": r["peak_key"], "progressive [Hz]": p["reference_hz"],
                  "FE [Hz]": p["hz"], "FE / progressive - 1": p["frequency_ratio"] - 1,
                  "level FE - progressive [dB]": p["level_db"]} for p in r["pairs"]]
    if "antiplane" in r:
        for row, pa, ps in zip(peak_rows, r["antiplane_pairs"], r["plane_strain_pairs"]):
            row["FE antiplane / progressive - 1"] = pa["frequency_ratio"] - 1
            row["FE plane strain / progressive - 1"] = ps["frequency_ratio"] - 1
    res.tables.append(ResultTable(
        f"FE full system against the HSAPT progressive method: peaks of {r['peak_key']}",
        pd.DataFrame(peak_rows), f"{stem}_fe_peaks",
        note="Peaks of prominence >= 3 dB, each refined between grid points by the parabola "
             "through the three highest points in (log f, dB); each progressive peak paired "
             "with the nearest FE peak."))
    path, relp = ctx.figure_path(f"{stem}_fe.png")
    series = {}
    for k in pk:
        series[f"{k} progressive"] = r["progressive"].power_w[k]
        series[f"{k} FE"] = r["fe"].power_w[k]
    spectra_plot(path, f, series, title="HSAPT progressive against the FE full system")
    res.figures.append(ResultFigure("HSAPT progressive method against the FE full system", relp,
                                    f"The FE full system: {mesh}."))


@dataclass(frozen=True)
class ReportParams:
    system: str
    fe: FeParams


class PowerReport(StudyType):
    """The independent power-flow check of any system: the FE full system
    (every beam a plane FE model, no modal truncation) against the HSAPT
    progressive method, with the computations that explain the differences
    (HSAPT with the same contact patches; the FE model with HSAPT's core
    idealisation and in plane strain; other footprints). Parameters: ``system``;
    optional ``frequencies = { points, quick_points }`` (default 400, 400),
    ``variants`` (default true), ``patches`` [m] (default [0.005, 0.020]),
    ``quick_extras`` (the variants and footprints also in ``--quick`` runs;
    default false)."""

    name = "power_report"

    def read_params(self, t: Table, case: Case) -> ReportParams:
        name = _read_system(t, case)
        return ReportParams(name, _read_fe(t, case.sections["systems"][name]))

    def quantities(self, p) -> frozenset[str]:
        return FE_QUANTITIES

    def run(self, case: Case, spec, ctx: RunContext) -> StudyResult:
        p: ReportParams = spec.params
        system = case.sections["systems"][p.system]
        res = StudyResult(spec.id, spec.title, spec.description)
        _fe_comparison(system, p.fe, ctx, res, spec.name)
        return res
