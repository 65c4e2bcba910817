"""The FE full system against the HSAPT progressive method (Eq. 2), and why
they differ: band powers and the power balance, the Fig. 5 comparison
(:func:`compare_progressive`, :func:`fig5_study`), the footprint study
(:func:`patch_study`) and everything the ``power_report`` study checks
(:func:`power_report`).
"""

from __future__ import annotations

import numpy as np

from sandwich.systems import BeamStage, System
from fem.ports import DEFAULT_PATCH

from ..metrics import BANDS  # the paper's low, medium and high ranges
from ..power import PowerResult
from .hsapt_patch import hsapt_patch_system
from .system import DEFAULT_ELEMENT, default_mesh, solve, stage_patch

__all__ = ["BANDS", "band_powers", "power_balance", "compare_progressive", "patch_study",
           "fig5_study", "band_rel", "power_report"]

#: The frequency bands [Hz] of the Fig. 5 comparison (those of the claims' metrics).


def band_powers(result: PowerResult, bands=BANDS) -> dict:
    """Band integrals ``int P df`` [W Hz] of every P_i and every D_i (trapezoidal
    on the result's grid), ``{key: [per band]}``."""
    f = result.frequency_hz
    out = {}
    for key, p in {**result.power_w, **result.dissipated_w}.items():
        vals = []
        for lo, hi in bands:
            m = (f >= lo * (1 - 1e-12)) & (f <= hi * (1 + 1e-12))
            vals.append(float(np.trapezoid(p[m], f[m])))
        out[key] = vals
    return out


def power_balance(result: PowerResult) -> float:
    """``max |P_i - P_(i+1) - D_i| / max P_1`` over stages and frequencies (the
    last stage passes nothing on)."""
    n = len(result.stage_names)
    scale = float(np.max(np.abs(result.power_w["P1"])))
    worst = 0.0
    for i in range(n):
        nxt = result.power_w[f"P{i + 2}"] if i + 1 < n else 0.0
        d = result.power_w[f"P{i + 1}"] - nxt - result.dissipated_w[f"S{i + 1}"]
        worst = max(worst, float(np.max(np.abs(d))) / scale)
    return worst


def _peaks(f: np.ndarray, p: np.ndarray, prominence_db: float = 3.0):
    """Peaks of a spectrum (prominence in dB), each refined by the parabola
    through its grid maximum and the two neighbours in (log f, dB): frequency
    [Hz] and level [dB] between grid points."""
    from ..metrics import peak_indices

    db = 10 * np.log10(np.maximum(p, 1e-300))
    idx = peak_indices(db, prominence_db)
    lf = np.log(f)
    ym, y0, yp = db[idx - 1], db[idx], db[idx + 1]
    curv = ym - 2 * y0 + yp
    delta = np.where(curv < 0, 0.5 * (ym - yp) / np.where(curv < 0, curv, -1.0), 0.0)
    delta = np.clip(delta, -1.0, 1.0)
    step = np.where(delta >= 0, lf[np.minimum(idx + 1, f.size - 1)] - lf[idx],
                    lf[idx] - lf[idx - 1])
    return np.exp(lf[idx] + delta * step), y0 - 0.25 * (ym - yp) * delta


def compare_progressive(system: System, frequency_hz=None, *, fe_result: PowerResult | None = None,
                        n_modes: int | None = None, bands=BANDS, **fe_options) -> dict:
    """The FE full system against the HSAPT progressive method (Eq. 2).

    Parameters
    ----------
    system : System
    frequency_hz : array_like, optional
        Default: 400 log-spaced points over the system's range.
    fe_result : PowerResult, optional
        A :func:`solve` result on that grid (computed when not given, with
        ``fe_options``).
    n_modes : int, optional
        Modes per beam of the progressive method (default the system's).

    Returns
    -------
    dict
        ``bands``; ``band_rel[key]``: FE / progressive - 1 of the band
        integral, per band, for P1, P3, P5 and every S<i> that dissipates;
        ``pointwise_db[key]``: the largest |10 log10(FE / progressive)| per
        band; ``p5_peaks``: the P5 peaks (prominence 3 dB, each refined
        between grid points by a parabola in (log f, dB)) of each method and
        the pairs (nearest in log frequency) with their frequency ratio and
        level difference [dB]; ``power_balance``: of the FE system
        (:func:`power_balance`); ``fe``, ``progressive``: the two results.
    """
    from ..power import power_flow

    if frequency_hz is None:
        g = system.frequency
        frequency_hz = np.geomspace(g.fmin, g.fmax, 400)
    f = np.asarray(frequency_hz, float)
    fe_result = fe_result or solve(system, f, **fe_options)
    prog = power_flow(system, f, method="progressive", n_modes=n_modes)
    bf, bp = band_powers(fe_result, bands), band_powers(prog, bands)
    keys = ["P1", "P3", "P5"] + [k for k in fe_result.dissipated_w
                                 if np.any(fe_result.dissipated_w[k] != 0)]
    band_rel = {k: [bf[k][j] / bp[k][j] - 1 for j in range(len(bands))] for k in keys}
    pointwise = {}
    for k in keys:
        a = fe_result.power_w.get(k, fe_result.dissipated_w.get(k))
        b = prog.power_w.get(k, prog.dissipated_w.get(k))
        db = np.abs(10 * np.log10(a / b))
        pointwise[k] = [float(db[(f >= lo) & (f <= hi)].max()) for lo, hi in bands]
    ffe, dfe = _peaks(f, fe_result.power_w["P5"])
    fpr, dpr = _peaks(f, prog.power_w["P5"])
    pairs = []
    for fp, dp in zip(fpr, dpr):
        if ffe.size:
            j = int(np.argmin(np.abs(np.log(ffe / fp))))
            pairs.append({"progressive_hz": float(fp), "fe_hz": float(ffe[j]),
                          "frequency_ratio": float(ffe[j] / fp),
                          "level_db": float(dfe[j] - dp)})
    return {"bands": [list(b) for b in bands], "band_rel": band_rel, "pointwise_db": pointwise,
            "p5_peaks": {"fe_hz": ffe.tolist(), "progressive_hz": fpr.tolist(), "pairs": pairs},
            "power_balance": power_balance(fe_result), "fe": fe_result, "progressive": prog}


def patch_study(system: System, patches=(0.005, 0.010, 0.020), frequency_hz=None, *,
                reference: float = DEFAULT_PATCH, bands=BANDS, **fe_options) -> dict:
    """How the FE system's powers depend on the contact footprint.

    The mesh is the default one for the smallest patch, the same for every
    patch (only the patch rows and the nodes at the patch edges change), so the
    differences are the footprint's, not the mesh's.

    Returns
    -------
    dict
        ``patches``; ``band[patch][key]``: band integrals of P1, P3, P5;
        ``band_rel[patch][key]``: relative to the ``reference`` patch, per band;
        ``results``: the PowerResults by patch.
    """
    if frequency_hz is None:
        g = system.frequency
        frequency_hz = np.geomspace(g.fmin, g.fmax, 400)
    f = np.asarray(frequency_hz, float)
    patches = sorted(set(float(p) for p in patches) | {float(reference)})
    element = fe_options.get("element", DEFAULT_ELEMENT)
    meshes = {s.name: default_mesh(s, float(f.max()), element=element, patch=min(patches))
              for s in system.stages if isinstance(s, BeamStage)}
    nx = max(m[0] for m in meshes.values())
    ns = max(m[1] for m in meshes.values())
    nc = max(m[2] for m in meshes.values())
    opts = {"nx": nx, "ny_skin": ns, "ny_core": nc, **fe_options}
    results = {p: solve(system, f, patch=p, **opts) for p in patches}
    band = {p: {k: v for k, v in band_powers(r, bands).items()
                if k in ("P1", "P3", "P5") or np.any(r.dissipated_w.get(k, 0) != 0)}
            for p, r in results.items()}
    rel = {p: {k: [band[p][k][j] / band[reference][k][j] - 1 for j in range(len(bands))]
               for k in band[p]} for p in patches}
    return {"patches": patches, "bands": [list(b) for b in bands], "band": band,
            "band_rel": rel, "mesh": {"nx": nx, "ny_skin": ns, "ny_core": nc},
            "results": results}



def fig5_study(system: System, frequency_hz=None, *, patches=(0.005, 0.010, 0.020),
               variants=(("antiplane_core", {"core": "antiplane"}),
                         ("plane_strain", {"plane": "strain"})),
               bands=BANDS) -> dict:
    """The FE full system against the HSAPT progressive method, and why they differ.

    ``model``: :func:`compare_progressive` with the defaults (q9, plane stress,
    10 mm patches); each of ``variants`` the same with one option changed (the
    core with HSAPT's antiplane idealisation: what the core's in-plane stiffness
    contributes; plane strain against plane stress); ``patch``: :func:`patch_study`.
    JSON-ready (the PowerResults are left out; ``model_result`` keeps the FE one).
    """
    if frequency_hz is None:
        g = system.frequency
        frequency_hz = np.geomspace(g.fmin, g.fmax, 400)
    f = np.asarray(frequency_hz, float)

    def strip(c):
        return {k: v for k, v in c.items() if k not in ("fe", "progressive")}

    base = compare_progressive(system, f, bands=bands)
    out = {"frequency_hz": [float(f.min()), float(f.max()), int(f.size)],
           "bands": [list(b) for b in bands], "model": strip(base),
           "mesh": base["fe"].discretization}
    for name, opts in variants:
        out[name] = strip(compare_progressive(system, f, bands=bands, **opts))
    ps = patch_study(system, patches, f, bands=bands)
    out["patch"] = {k: v for k, v in ps.items() if k != "results"}
    out["patch"]["band"] = {str(p): v for p, v in ps["band"].items()}
    out["patch"]["band_rel"] = {str(p): v for p, v in ps["band_rel"].items()}
    out["model_result"] = base["fe"]
    return out



def _keys(result: PowerResult) -> list[str]:
    """P1, the power into every beam stage, and every stage's dissipation (for
    Section 4: P1, P3, P5, S2 ... S5), leaving out a power that is zero to
    round-off (below 1e-9 of max P1: the power into an undamped last beam,
    the dissipation of rigid machines), whose ratios would be noise."""
    floor = 1e-9 * float(np.max(np.abs(result.power_w["P1"])))
    ps = ["P1"] + [f"P{i + 1}" for i, kind in enumerate(result.stage_kinds)
                   if kind == "beam" and i > 0]
    ds = list(result.dissipated_w)
    return ([k for k in ps if np.max(np.abs(result.power_w[k])) > floor]
            + [k for k in ds if np.max(np.abs(result.dissipated_w[k])) > floor])


def band_rel(a: PowerResult, b: PowerResult, keys, bands=BANDS) -> dict:
    """``{key: [a / b - 1 of the band integral, per band]}``."""
    ba, bb = band_powers(a, bands), band_powers(b, bands)
    return {k: [ba[k][j] / bb[k][j] - 1 for j in range(len(bands))] for k in keys}


def _pointwise_db(a: PowerResult, b: PowerResult, keys, bands) -> dict:
    f = a.frequency_hz
    out = {}
    for k in keys:
        va = a.power_w.get(k, a.dissipated_w.get(k))
        vb = b.power_w.get(k, b.dissipated_w.get(k))
        db = np.abs(10 * np.log10(va / vb))
        out[k] = [float(db[(f >= lo) & (f <= hi)].max()) for lo, hi in bands]
    return out


def _pairs(a: PowerResult, b: PowerResult, key: str) -> list:
    """The peaks of ``key`` of ``b`` (prominence 3 dB, refined), each paired with
    the nearest (in log f) peak of ``a``: frequency ratio a / b, level a - b [dB]."""
    f = a.frequency_hz
    fa, da = _peaks(f, a.power_w[key])
    fb, db = _peaks(f, b.power_w[key])
    pairs = []
    for fp, dp in zip(fb, db):
        if fa.size:
            j = int(np.argmin(np.abs(np.log(fa / fp))))
            pairs.append({"reference_hz": float(fp), "hz": float(fa[j]),
                          "frequency_ratio": float(fa[j] / fp), "level_db": float(da[j] - dp)})
    return pairs


def power_report(system: System, frequency_hz, *, variants: bool = True,
                 patches=(0.005, 0.020), bands=BANDS, patch: float | None = None) -> dict:
    """Everything the ``power_report`` study checks: the FE full system
    (:func:`solve`, defaults) against the HSAPT progressive method, and the
    computations that explain where they differ.

    Returns
    -------
    dict
        ``fe``, ``progressive``, ``hsapt_patch``, ``hsapt_point``: the results
        (the two HSAPT ones by :func:`hsapt_patch_system`, no modal truncation);
        ``keys`` (:func:`_keys`); ``peak_key``: the last power of ``keys``
        (P5 for Section 4);
        ``bands``; ``power_balance`` (of the FE system);
        ``vs_progressive``, ``vs_hsapt_patch``, ``footprint`` (HSAPT patch /
        point), ``truncation`` (HSAPT point / progressive): band ratios - 1 by
        key; ``pointwise_db``: largest |10 log10(FE / progressive)| per band,
        the P keys; ``pairs``: the peaks of ``peak_key``, progressive, paired
        with the FE's; with ``variants``: ``antiplane`` (FE with HSAPT's core
        idealisation against the HSAPT patch system, band ratios - 1),
        ``plane_strain_pairs`` (its peaks against the progressive ones) and
        ``plane_strain_vs_progressive``; with ``patches``: ``patch_fe[a]``,
        ``patch_hsapt[a]``: per key and band the band power at footprint ``a``
        over that at the system's own footprint, - 1, of the FE and of the
        HSAPT patch systems, and ``patch[a]`` their difference (the FE's
        footprint effect beyond HSAPT's); the FE meshes are then the default
        mesh for the smallest footprint, the same for all.
    """
    from ..power import power_flow

    f = np.asarray(frequency_hz, float)
    fe = solve(system, f, patch=patch)
    prog = power_flow(system, f, method="progressive")
    keys = _keys(fe)
    peak_key = [k for k in keys if k[0] == "P"][-1]
    hp = hsapt_patch_system(system, f, patch=patch)
    hq = hsapt_patch_system(system, f, point=True)
    out = {"fe": fe, "progressive": prog, "hsapt_patch": hp, "hsapt_point": hq,
           "keys": keys, "peak_key": peak_key, "bands": [list(b) for b in bands],
           "power_balance": power_balance(fe),
           "vs_progressive": band_rel(fe, prog, keys, bands),
           "vs_hsapt_patch": band_rel(fe, hp, keys, bands),
           "footprint": band_rel(hp, hq, keys, bands),
           "truncation": band_rel(hq, prog, keys, bands),
           "pointwise_db": _pointwise_db(fe, prog, [k for k in keys if k[0] == "P"], bands),
           "pairs": _pairs(fe, prog, peak_key)}
    if variants:
        anti = solve(system, f, core="antiplane", patch=patch)
        out["antiplane"] = band_rel(anti, hp, keys, bands)
        out["antiplane_pairs"] = _pairs(anti, prog, peak_key)
        strain = solve(system, f, plane="strain", patch=patch)
        out["plane_strain_pairs"] = _pairs(strain, prog, peak_key)
        out["plane_strain_vs_progressive"] = band_rel(strain, prog, keys, bands)
    if patches:
        beams = [s for s in system.stages if isinstance(s, BeamStage)]
        own = {stage_patch(s, patch) for s in beams}
        if len(own) != 1:
            raise ValueError("the patch study needs one footprint for every beam")
        ref = own.pop()
        every = sorted(set(float(p) for p in patches) | {ref})
        meshes = [default_mesh(s, float(f.max()), patch=min(every)) for s in beams]
        mesh = {"nx": max(m[0] for m in meshes), "ny_skin": max(m[1] for m in meshes),
                "ny_core": max(m[2] for m in meshes)}
        fes = {a: solve(system, f, patch=a, **mesh) for a in every}
        hs = {a: (hp if a == ref else hsapt_patch_system(system, f, patch=a)) for a in every}
        out.update(patch={}, patch_fe={}, patch_hsapt={}, patch_reference=ref, patch_mesh=mesh)
        for a in every:
            if a == ref:
                continue
            rf, rh = band_rel(fes[a], fes[ref], keys, bands), band_rel(hs[a], hs[ref], keys, bands)
            out["patch_fe"][a], out["patch_hsapt"][a] = rf, rh
            out["patch"][a] = {k: [rf[k][j] - rh[k][j] for j in range(len(bands))] for k in keys}
    return out
