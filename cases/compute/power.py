"""Power-flow study types: Fig. 5 with the method checks, and Figs 6-10 with the
paper's Section 4 claims."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..loader import Case
from ..results import ResultFigure, ResultTable, RunContext, StudyResult
from ..schema import Table
from .base import StudyType

__all__ = ["PowerSpectra", "PowerClaims"]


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
    from pfa.claims import HIGH, LOW, MEDIUM

    return {"low": LOW, "medium": MEDIUM, "high": (HIGH[0], min(HIGH[1], float(f[-1]))),
            "below_raft_mode": (float(f[0]), first_elastic_hz)}


# ====================================================================== Fig 5
@dataclass(frozen=True)
class SpectraParams:
    system: str
    grid: Grid
    full_grid: Grid


class PowerSpectra(StudyType):
    """Fig. 5: P1, P3, P5 of the system by the progressive method, judged by the
    direct solve of the same mobilities (to round-off), by the power balance of
    every machine and isolator stage (to round-off), and by the full model
    without modal truncation (band powers below the raft's first elastic mode)."""

    name = "power_spectra"

    def read_params(self, t: Table, case: Case) -> SpectraParams:
        name = _read_system(t, case)
        system = case.sections["systems"][name]
        return SpectraParams(name, _read_grid(t, "frequencies", system, 400),
                             _read_grid(t, "full_model_frequencies", system, 100))

    def quantities(self, p) -> frozenset[str]:
        return frozenset({"progressive_vs_direct.max_rel", "power_balance.max_rel",
                          "full_vs_progressive.P1_band_rel", "full_vs_progressive.P5_band_rel",
                          "band_power", "truncation.pointwise_ratio"})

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
            note=f"Bands: the paper's low, medium and high frequency ranges as pfa.claims defines "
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
        from pfa.claims import CLAIMS

        name = _read_system(t, case)
        system = case.sections["systems"][name]
        grid = _read_grid(t, "frequencies", system, 500)
        bt = t.table("bands", default={})
        bands = {}
        for claim in bt.keys():
            if claim not in CLAIMS:
                raise bt.error(claim, f"no such claim; claims are {', '.join(CLAIMS)}")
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
        from pfa.claims import CLAIMS
        from pfa.studies import STUDIES, Studies
        from reports.figures import spectra_plot

        p: ClaimsParams = spec.params
        system = case.sections["systems"][p.system]
        res = StudyResult(spec.id, spec.title, spec.description)
        studies = Studies(system, frequencies_hz=p.grid.values(system, ctx.quick))
        rows = []
        for name, fn in CLAIMS.items():
            kwargs = {}
            if name in p.bands:
                kwargs["bands" if name == "base_core_less_than_raft_core" else "band_hz"] = p.bands[name]
            c = fn(studies, **kwargs)
            res.add(f"claim.{name}", [c.value], [""], c.unit)
            rows.append({"claim": name, "section": c.section, "figure": c.figure,
                         "the paper says": c.claim, "metric": c.metric,
                         "band [Hz]": f"{c.band_hz[0]:g}-{c.band_hz[1]:g}", "value": c.value,
                         "unit": c.unit, "pfa default threshold": f"{c.comparison} {c.threshold}"})
        res.add("claims.values", [r["value"] for r in rows], [r["claim"] for r in rows])
        res.tables.append(ResultTable("The Section 4 claims as metrics", pd.DataFrame(rows),
                                      f"{spec.name}_claims",
                                      note="Each claim's pass/fail is the check below with the same "
                                           "name; the thresholds are declared in the case file."))
        f = studies.frequencies_hz
        for sname, sspec in STUDIES.items():
            s = studies[sname]
            path, relp = ctx.figure_path(f"{spec.name}_{sname}.png")
            spectra_plot(path, f, s.spectra("P5"), title=f"{s.title}: P5")
            res.figures.append(ResultFigure(s.title, relp, f"Power into the base, P5. Varied: "
                                            f"{s.parameter}. {sspec.assumption}".strip()))
        return res
