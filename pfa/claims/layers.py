"""The claims of Sections 4.1-4.4 (Figs 5-8): the power spectra along the chain, and
what the raft's and the base's layers (thickness, moduli) do to them."""

from __future__ import annotations

from ..metrics import (LOW, MEDIUM, HIGH, PROMINENCE_DB, band_change_db, band_mask,
                       max_spread_db, mean_spread_db, peak_frequencies)
from ..studies import Studies
from ._common import ClaimMetric, grid_band, metric, paper_bands, spectra


# ---------------------------------------------------------------- 4.1, Fig. 5
def p1_three_peaks(studies: Studies, *, band_hz=None,
                  prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
    """Sec. 4.1: P1 has three pronounced peaks."""
    band = grid_band(studies, band_hz)
    r = studies.reference
    peaks = peak_frequencies(r.frequency_hz, r.P(1), band, prominence_db)
    return metric("p1_three_peaks", "4.1", "5",
                  "the input power flow spectrum P1 is relatively simple in form with three "
                  "pronounced peaks corresponding to the natural frequencies of the isolation "
                  "system",
                  f"number of peaks of P1 standing out by >= {prominence_db:g} dB",
                  len(peaks), band, "", peaks_hz=peaks)


def transmitted_more_peaks(studies: Studies, *, band_hz=None,
                           prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
    """Sec. 4.1: P3, P5 have more peaks than P1 (P1 is less sensitive to frequency)."""
    band = grid_band(studies, band_hz)
    r = studies.reference
    n = {k: len(peak_frequencies(r.frequency_hz, r.power_w[k], band, prominence_db))
         for k in ("P1", "P3", "P5")}
    return metric("transmitted_more_peaks", "4.1", "5",
                  "the transmission spectra P3 and P5 vary significantly with the exciting "
                  "frequencies ...; the number of peaks indicate that the total input power "
                  "spectrum P1 is less sensitive than the total transmitted power spectrum",
                  f"peaks of P5 minus peaks of P1 (prominence >= {prominence_db:g} dB)",
                  n["P5"] - n["P1"], band, "", peak_counts=n)


def dissipation_along_chain(studies: Studies, *, band_hz=None) -> ClaimMetric:
    """Sec. 4.1: P1 > P3 > P5, the differences being dissipated."""
    band = grid_band(studies, band_hz)
    r = studies.reference
    m = band_mask(r.frequency_hz, band)
    a = (r.P(1) - r.P(3)) / r.P(1)
    b = (r.P(3) - r.P(5)) / r.P(3)
    value = min(a[m].min(), b[m].min())
    return metric("dissipation_along_chain", "4.1", "5",
                  "the difference between them [P1, P3, P5] indicates the energy dissipated "
                  "in this raft isolation system",
                  "smallest of (P1 - P3)/P1 and (P3 - P5)/P3 over the band", value, band, "", min_p1_p3=a[m].min(), min_p3_p5=b[m].min())


# ---------------------------------------------------------------- 4.2, Fig. 6
def raft_core_thickness_lowers_p5_low(studies: Studies, *, band_hz=LOW) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["raft_core_thickness"]
    sp = spectra(s)
    f = s.frequency_hz
    steps = [band_change_db(f, a, b, band) for a, b in zip(sp[:-1], sp[1:])]
    return metric("raft_core_thickness_lowers_p5_low", "4.2", "6a",
                  "an increase in core thickness of the sandwich raft increases its stiffness, "
                  "thus reducing the power transmitted to the foundation at low-frequency ranges",
                  f"change of the band power of P5, core {s.labels[0]} -> {s.labels[-1]}",
                  band_change_db(f, sp[0], sp[-1], band), band, "dB",
                  steps_db=dict(zip([f"{a} -> {b}" for a, b in zip(s.labels[:-1], s.labels[1:])],
                                     steps)))


def raft_core_thickness_alters_peaks_medium(studies: Studies, *, band_hz=MEDIUM) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["raft_core_thickness"]
    return metric("raft_core_thickness_alters_peaks_medium", "4.2", "6a",
                  "[an increase in core thickness] alters resonant peaks at medium-frequency "
                  "ranges", "largest level difference of P5 between the core thicknesses",
                  max_spread_db(s.frequency_hz, spectra(s), band), band, "dB")


def raft_skin_thickness_no_effect_low(studies: Studies, *, band_hz=LOW) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["raft_skin_thickness"]
    return metric("raft_skin_thickness_no_effect_low", "4.2", "6b",
                  "the change in thickness of the skin materials does not affect the power "
                  "spectrum at low-frequency ranges",
                  "largest level difference of P5 between the skin thicknesses",
                  max_spread_db(s.frequency_hz, spectra(s), band), band, "dB")


def raft_skin_thickness_lowers_p5_mid_high(studies: Studies, *, band_hz=(MEDIUM[0], HIGH[1])) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["raft_skin_thickness"]
    sp = spectra(s)
    f = s.frequency_hz
    steps = [band_change_db(f, a, b, band) for a, b in zip(sp[:-1], sp[1:])]
    return metric("raft_skin_thickness_lowers_p5_mid_high", "4.2", "6b",
                  "from medium-frequency ranges to high-frequency ranges, the transmitted power "
                  "spectrum decreases prominently with the increase of skin thickness",
                  f"change of the band power of P5, skins {s.labels[0]} -> {s.labels[-1]}",
                  band_change_db(f, sp[0], sp[-1], band), band, "dB",
                  steps_db=steps)


# ---------------------------------------------------------------- 4.3, Fig. 7
def base_core_thickness_affects_p5(studies: Studies, *, band_hz=None) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["base_core_thickness"]
    return metric("base_core_thickness_affects_p5", "4.3", "7a",
                  "similar to the result of Fig. 6a, the core thickness changes [of the base] "
                  "also affect the transmitted power",
                  "level difference of P5 between the base core thicknesses, mean over log f",
                  mean_spread_db(s.frequency_hz, spectra(s), band), band, "dB")


def base_core_less_than_raft_core(studies: Studies, *, band_hz=None) -> ClaimMetric:
    bands = paper_bands(studies, band_hz)
    base, raft = studies["base_core_thickness"], studies["raft_core_thickness"]
    f = base.frequency_hz
    per = {f"{lo:g}-{hi:g} Hz": mean_spread_db(f, spectra(base), (lo, hi))
           - mean_spread_db(f, spectra(raft), (lo, hi)) for lo, hi in bands}
    return metric("base_core_less_than_raft_core", "4.3", "7a",
                  "change in the power flow spectrum of the foundation is less significant than "
                  "that of the floating raft in the whole frequency range",
                  "largest over the bands of (mean level spread of P5, base core study) minus "
                  "(the same, raft core study)", max(per.values()),
                  (bands[0][0], bands[-1][1]), "dB", per_band_db=per)


def base_skin_thickness_little_effect(studies: Studies, *, band_hz=None) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["base_skin_thickness"]
    return metric("base_skin_thickness_little_effect", "4.3", "7b",
                  "the change in thickness of the skin material [of the base] does not affect "
                  "much on power spectrum in the whole frequency ranges",
                  "level difference of P5 between the base skin thicknesses, mean over log f",
                  mean_spread_db(s.frequency_hz, spectra(s), band), band, "dB")


def base_skin_not_more_effective_than_raft_skin(studies: Studies, *, band_hz=HIGH) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    base, raft = studies["base_skin_thickness"], studies["raft_skin_thickness"]
    f = base.frequency_hz
    b = band_change_db(f, spectra(base)[0], spectra(base)[-1], band)
    r = band_change_db(f, spectra(raft)[0], spectra(raft)[-1], band)
    return metric("base_skin_not_more_effective_than_raft_skin", "4.3", "7b",
                  "even though there are power decreases at high frequencies, the power "
                  "reduction is not much more effective than that of the floating raft",
                  "change of the band power of P5 thinnest -> thickest skins, base minus raft",
                  b - r, band, "dB", base_db=b, raft_db=r)


# ---------------------------------------------------------------- 4.4, Fig. 8
def raft_skin_modulus_little_effect(studies: Studies, *, band_hz=None) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["raft_skin_modulus"]
    return metric("raft_skin_modulus_little_effect", "4.4", "8a",
                  "even though the modulus changes by a ten-fold margin there is little effect "
                  "on the power flow spectrum",
                  "level difference of P5 between E/Eref = 0.1, 1, 10, mean over log f",
                  mean_spread_db(s.frequency_hz, spectra(s), band), band, "dB",
                  max_db=max_spread_db(s.frequency_hz, spectra(s), band))


def raft_core_more_effective_than_skin(studies: Studies, *, band_hz=None) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    g, e = studies["raft_core_shear_modulus"], studies["raft_skin_modulus"]
    f = g.frequency_hz
    sg, se = mean_spread_db(f, spectra(g), band), mean_spread_db(f, spectra(e), band)
    return metric("raft_core_more_effective_than_skin", "4.4", "8b",
                  "property change of the core material is more effective than that of the "
                  "skin material",
                  "mean level spread of P5, G x0.1..x10 minus E x0.1..x10", sg - se, band, "dB", core_db=sg, skin_db=se)


def core_modulus_changes_whole_range(studies: Studies, *, band_hz=None) -> ClaimMetric:
    bands = paper_bands(studies, band_hz)
    g = studies["raft_core_shear_modulus"]
    per = {f"{lo:g}-{hi:g} Hz": mean_spread_db(g.frequency_hz, spectra(g), (lo, hi))
           for lo, hi in bands}
    return metric("core_modulus_changes_whole_range", "5", "8b",
                  "when different properties of core material of floating raft are used, the "
                  "power spectrum varies in whole frequency range",
                  "smallest over the bands of the mean level spread of P5, G x0.1..x10",
                  min(per.values()), (bands[0][0], bands[-1][1]), "dB",
                  per_band_db=per)
