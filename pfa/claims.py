"""Each claim of the paper's Section 4 (and its conclusions) as a numeric check.

A claim function reads the spectra of :class:`pfa.studies.Studies`, computes
one metric, compares it with a threshold over a frequency band, and returns
a :class:`ClaimResult`. Thresholds and bands are arguments (the runner reads
them from a case file); their defaults are fixed here, before any result,
from the paper's own words:

* Bands. The paper names no band edges. It calls the raft and base rigid
  "up to 50 Hz" (Sec. 4.5) and places "the medium-frequency range at about
  100 Hz" (Sec. 4.6); the first elastic base and raft modes lie near 344 and
  599 Hz. So ``LOW = (1, 50)``, ``MEDIUM = (50, 300)``, ``HIGH = (300, 1000)`` Hz.
* Levels. The paper's figures are log plots over many decades of power; a
  difference of 1 dB (26 %) is about the smallest one can see on them. "No
  change", "identical", "little effect": at most ``NO_CHANGE_DB = 1`` dB;
  "alters", "affects", "decreases": at least ``CHANGE_DB = 1`` dB; "decreases
  prominently", "cannot be avoided": 3 dB (a factor of two).
* Peaks: a peak stands out by at least ``PROMINENCE_DB = 6`` dB (a factor of
  four in power) from the spectrum around it.

Every claim quotes the paper; a claim our computation does not support fails
and says by how much (``value`` against ``threshold``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .beams import beam_modes
from .metrics import (band_change_db, band_mask, max_spread_db, mean_spread_db,
                      peak_frequencies, peak_levels_db, settle_frequency)
from .studies import Studies

__all__ = ["ClaimResult", "CLAIMS", "evaluate_claims", "LOW", "MEDIUM", "HIGH", "BANDS",
           "NO_CHANGE_DB", "CHANGE_DB", "PROMINENCE_DB"]

LOW = (1.0, 50.0)
MEDIUM = (50.0, 300.0)
HIGH = (300.0, 1000.0)
BANDS = (LOW, MEDIUM, HIGH)
NO_CHANGE_DB = 1.0
CHANGE_DB = 1.0
PROMINENCE_DB = 6.0


@dataclass(frozen=True)
class ClaimResult:
    """One claim of the paper checked numerically.

    Attributes
    ----------
    name : str
    section, figure : str
    claim : str
        The paper's words.
    metric : str
        What ``value`` is, in words.
    value : float
    threshold : float or (float, float)
    comparison : str
        ``<=``, ``>=``, ``<``, ``>``, ``==`` or ``in`` (a closed interval).
    passed : bool
    band_hz : (float, float)
    unit : str
    details : dict
        The numbers behind the metric (per variant, per band ...).
    reference_kind : str
        ``published``: the reference is the paper's statement.
    """

    name: str
    section: str
    figure: str
    claim: str
    metric: str
    value: float
    threshold: object
    comparison: str
    passed: bool
    band_hz: tuple
    unit: str = ""
    details: dict = field(default_factory=dict)
    reference_kind: str = "published"

    def to_dict(self) -> dict:
        return {"name": self.name, "section": self.section, "figure": self.figure,
                "claim": self.claim, "metric": self.metric, "value": _num(self.value),
                "threshold": (list(self.threshold) if isinstance(self.threshold, tuple)
                              else self.threshold),
                "comparison": self.comparison, "passed": self.passed,
                "band_hz": list(self.band_hz), "unit": self.unit,
                "details": _jsonable(self.details), "reference_kind": self.reference_kind}


def _num(v):
    v = float(v)
    return None if math.isnan(v) else v


def _jsonable(d):
    if isinstance(d, dict):
        return {str(k): _jsonable(v) for k, v in d.items()}
    if isinstance(d, (list, tuple, np.ndarray)):
        return [_jsonable(v) for v in d]
    if isinstance(d, (np.floating, float)):
        return _num(d)
    if isinstance(d, np.integer):
        return int(d)
    return d


def _compare(value, threshold, comparison) -> bool:
    value = float(value)
    if math.isnan(value):
        return False
    if comparison == "in":
        lo, hi = threshold
        return lo <= value <= hi
    return {"<=": value <= threshold, ">=": value >= threshold, "<": value < threshold,
            ">": value > threshold, "==": value == threshold}[comparison]


def _result(name, section, figure, claim, metric, value, threshold, comparison, band,
            unit="", **details) -> ClaimResult:
    return ClaimResult(name, section, figure, claim, metric, float(value), threshold,
                       comparison, _compare(value, threshold, comparison), tuple(band),
                       unit, details)


def _grid_band(studies: Studies, band):
    f = studies.frequencies_hz
    if band is None:
        return (float(f[0]), float(f[-1]))
    return (max(band[0], float(f[0])), min(band[1], float(f[-1])))


def _spectra(study, key="P5"):
    return list(study.spectra(key).values())


# ---------------------------------------------------------------- 4.1, Fig. 5
def p1_three_peaks(studies: Studies, *, threshold: float = 3, band_hz=None,
                   prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    """Sec. 4.1: P1 has three pronounced peaks."""
    band = _grid_band(studies, band_hz)
    r = studies.reference
    peaks = peak_frequencies(r.frequency_hz, r.P(1), band, prominence_db)
    return _result("p1_three_peaks", "4.1", "5",
                   "the input power flow spectrum P1 is relatively simple in form with three "
                   "pronounced peaks corresponding to the natural frequencies of the isolation "
                   "system",
                   f"number of peaks of P1 standing out by >= {prominence_db:g} dB",
                   len(peaks), threshold, "==", band, "", peaks_hz=peaks)


def transmitted_more_peaks(studies: Studies, *, threshold: float = 0, band_hz=None,
                           prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    """Sec. 4.1: P3, P5 have more peaks than P1 (P1 is less sensitive to frequency)."""
    band = _grid_band(studies, band_hz)
    r = studies.reference
    n = {k: len(peak_frequencies(r.frequency_hz, r.power_w[k], band, prominence_db))
         for k in ("P1", "P3", "P5")}
    return _result("transmitted_more_peaks", "4.1", "5",
                   "the transmission spectra P3 and P5 vary significantly with the exciting "
                   "frequencies ...; the number of peaks indicate that the total input power "
                   "spectrum P1 is less sensitive than the total transmitted power spectrum",
                   f"peaks of P5 minus peaks of P1 (prominence >= {prominence_db:g} dB)",
                   n["P5"] - n["P1"], threshold, ">", band, "", peak_counts=n)


def dissipation_along_chain(studies: Studies, *, threshold: float = 0.0,
                            band_hz=None) -> ClaimResult:
    """Sec. 4.1: P1 > P3 > P5, the differences being dissipated."""
    band = _grid_band(studies, band_hz)
    r = studies.reference
    m = band_mask(r.frequency_hz, band)
    a = (r.P(1) - r.P(3)) / r.P(1)
    b = (r.P(3) - r.P(5)) / r.P(3)
    value = min(a[m].min(), b[m].min())
    return _result("dissipation_along_chain", "4.1", "5",
                   "the difference between them [P1, P3, P5] indicates the energy dissipated "
                   "in this raft isolation system",
                   "smallest of (P1 - P3)/P1 and (P3 - P5)/P3 over the band", value, threshold,
                   ">", band, "", min_p1_p3=a[m].min(), min_p3_p5=b[m].min())


# ---------------------------------------------------------------- 4.2, Fig. 6
def raft_core_thickness_lowers_p5_low(studies: Studies, *, threshold: float = -CHANGE_DB,
                                      band_hz=LOW) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["raft_core_thickness"]
    sp = _spectra(s)
    f = s.frequency_hz
    steps = [band_change_db(f, a, b, band) for a, b in zip(sp[:-1], sp[1:])]
    return _result("raft_core_thickness_lowers_p5_low", "4.2", "6a",
                   "an increase in core thickness of the sandwich raft increases its stiffness, "
                   "thus reducing the power transmitted to the foundation at low-frequency ranges",
                   f"change of the band power of P5, core {s.labels[0]} -> {s.labels[-1]}",
                   band_change_db(f, sp[0], sp[-1], band), threshold, "<=", band, "dB",
                   steps_db=dict(zip([f"{a} -> {b}" for a, b in zip(s.labels[:-1], s.labels[1:])],
                                     steps)))


def raft_core_thickness_alters_peaks_medium(studies: Studies, *, threshold: float = CHANGE_DB,
                                            band_hz=MEDIUM) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["raft_core_thickness"]
    return _result("raft_core_thickness_alters_peaks_medium", "4.2", "6a",
                   "[an increase in core thickness] alters resonant peaks at medium-frequency "
                   "ranges", "largest level difference of P5 between the core thicknesses",
                   max_spread_db(s.frequency_hz, _spectra(s), band), threshold, ">=", band, "dB")


def raft_skin_thickness_no_effect_low(studies: Studies, *, threshold: float = NO_CHANGE_DB,
                                      band_hz=LOW) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["raft_skin_thickness"]
    return _result("raft_skin_thickness_no_effect_low", "4.2", "6b",
                   "the change in thickness of the skin materials does not affect the power "
                   "spectrum at low-frequency ranges",
                   "largest level difference of P5 between the skin thicknesses",
                   max_spread_db(s.frequency_hz, _spectra(s), band), threshold, "<=", band, "dB")


def raft_skin_thickness_lowers_p5_mid_high(studies: Studies, *, threshold: float = -3.0,
                                           band_hz=(MEDIUM[0], HIGH[1])) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["raft_skin_thickness"]
    sp = _spectra(s)
    f = s.frequency_hz
    steps = [band_change_db(f, a, b, band) for a, b in zip(sp[:-1], sp[1:])]
    return _result("raft_skin_thickness_lowers_p5_mid_high", "4.2", "6b",
                   "from medium-frequency ranges to high-frequency ranges, the transmitted power "
                   "spectrum decreases prominently with the increase of skin thickness",
                   f"change of the band power of P5, skins {s.labels[0]} -> {s.labels[-1]}",
                   band_change_db(f, sp[0], sp[-1], band), threshold, "<=", band, "dB",
                   steps_db=steps)


# ---------------------------------------------------------------- 4.3, Fig. 7
def base_core_thickness_affects_p5(studies: Studies, *, threshold: float = CHANGE_DB,
                                   band_hz=None) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["base_core_thickness"]
    return _result("base_core_thickness_affects_p5", "4.3", "7a",
                   "similar to the result of Fig. 6a, the core thickness changes [of the base] "
                   "also affect the transmitted power",
                   "level difference of P5 between the base core thicknesses, mean over log f",
                   mean_spread_db(s.frequency_hz, _spectra(s), band), threshold, ">=", band, "dB")


def base_core_less_than_raft_core(studies: Studies, *, threshold: float = 0.0,
                                  bands=BANDS) -> ClaimResult:
    base, raft = studies["base_core_thickness"], studies["raft_core_thickness"]
    f = base.frequency_hz
    per = {f"{lo:g}-{hi:g} Hz": mean_spread_db(f, _spectra(base), (lo, hi))
           - mean_spread_db(f, _spectra(raft), (lo, hi)) for lo, hi in bands}
    return _result("base_core_less_than_raft_core", "4.3", "7a",
                   "change in the power flow spectrum of the foundation is less significant than "
                   "that of the floating raft in the whole frequency range",
                   "largest over the bands of (mean level spread of P5, base core study) minus "
                   "(the same, raft core study)", max(per.values()), threshold, "<",
                   (bands[0][0], bands[-1][1]), "dB", per_band_db=per)


def base_skin_thickness_little_effect(studies: Studies, *, threshold: float = NO_CHANGE_DB,
                                      band_hz=None) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["base_skin_thickness"]
    return _result("base_skin_thickness_little_effect", "4.3", "7b",
                   "the change in thickness of the skin material [of the base] does not affect "
                   "much on power spectrum in the whole frequency ranges",
                   "level difference of P5 between the base skin thicknesses, mean over log f",
                   mean_spread_db(s.frequency_hz, _spectra(s), band), threshold, "<=", band, "dB")


def base_skin_not_more_effective_than_raft_skin(studies: Studies, *, threshold: float = -CHANGE_DB,
                                                band_hz=HIGH) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    base, raft = studies["base_skin_thickness"], studies["raft_skin_thickness"]
    f = base.frequency_hz
    b = band_change_db(f, _spectra(base)[0], _spectra(base)[-1], band)
    r = band_change_db(f, _spectra(raft)[0], _spectra(raft)[-1], band)
    return _result("base_skin_not_more_effective_than_raft_skin", "4.3", "7b",
                   "even though there are power decreases at high frequencies, the power "
                   "reduction is not much more effective than that of the floating raft",
                   "change of the band power of P5 thinnest -> thickest skins, base minus raft",
                   b - r, threshold, ">=", band, "dB", base_db=b, raft_db=r)


# ---------------------------------------------------------------- 4.4, Fig. 8
def raft_skin_modulus_little_effect(studies: Studies, *, threshold: float = NO_CHANGE_DB,
                                    band_hz=None) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["raft_skin_modulus"]
    return _result("raft_skin_modulus_little_effect", "4.4", "8a",
                   "even though the modulus changes by a ten-fold margin there is little effect "
                   "on the power flow spectrum",
                   "level difference of P5 between E/Eref = 0.1, 1, 10, mean over log f",
                   mean_spread_db(s.frequency_hz, _spectra(s), band), threshold, "<=", band, "dB",
                   max_db=max_spread_db(s.frequency_hz, _spectra(s), band))


def raft_core_more_effective_than_skin(studies: Studies, *, threshold: float = 0.0,
                                       band_hz=None) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    g, e = studies["raft_core_shear_modulus"], studies["raft_skin_modulus"]
    f = g.frequency_hz
    sg, se = mean_spread_db(f, _spectra(g), band), mean_spread_db(f, _spectra(e), band)
    return _result("raft_core_more_effective_than_skin", "4.4", "8b",
                   "property change of the core material is more effective than that of the "
                   "skin material",
                   "mean level spread of P5, G x0.1..x10 minus E x0.1..x10", sg - se, threshold,
                   ">", band, "dB", core_db=sg, skin_db=se)


def core_modulus_changes_whole_range(studies: Studies, *, threshold: float = CHANGE_DB,
                                     bands=BANDS) -> ClaimResult:
    g = studies["raft_core_shear_modulus"]
    per = {f"{lo:g}-{hi:g} Hz": mean_spread_db(g.frequency_hz, _spectra(g), (lo, hi))
           for lo, hi in bands}
    return _result("core_modulus_changes_whole_range", "5", "8b",
                   "when different properties of core material of floating raft are used, the "
                   "power spectrum varies in whole frequency range",
                   "smallest over the bands of the mean level spread of P5, G x0.1..x10",
                   min(per.values()), threshold, ">=", (bands[0][0], bands[-1][1]), "dB",
                   per_band_db=per)


# ---------------------------------------------------------------- 4.5, Fig. 9
def _fundamental(r, band, prominence_db):
    pk = peak_frequencies(r.frequency_hz, r.P(5), band, prominence_db)
    return float(pk[0]) if pk.size else float("nan")


def s2_fundamental_near_10hz(studies: Studies, *, threshold=(10.0 / 1.5, 15.0), band_hz=None,
                             prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["upper_isolator_stiffness"]
    f0 = _fundamental(s.results[s.reference], band, prominence_db)
    return _result("s2_fundamental_near_10hz", "4.5", "9a",
                   "the fundamental frequency of around 10 Hz",
                   "frequency of the lowest peak of P5 (reference stiffness)", f0, threshold,
                   "in", band, "Hz")


def s2_stiffness_alters_fundamental(studies: Studies, *, threshold: float = 1.05, band_hz=None,
                                    prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["upper_isolator_stiffness"]
    f0 = [_fundamental(r, band, prominence_db) for r in s.results]
    return _result("s2_stiffness_alters_fundamental", "4.5", "9a",
                   "the fundamental frequency of around 10 Hz is altered as the stiffness of the "
                   "isolator changes",
                   f"lowest P5 peak at {s.labels[-1]} over the one at {s.labels[0]}",
                   f0[-1] / f0[0], threshold, ">=", band, "", fundamentals_hz=dict(zip(s.labels, f0)))


def _identical_above(studies, name, claim_name, fig, claim, threshold, band):
    band = _grid_band(studies, band)
    s = studies[name]
    return _result(claim_name, "4.5", fig, claim,
                   "largest level difference of P5 between the stiffness ratios 0.1, 1, 10",
                   max_spread_db(s.frequency_hz, _spectra(s), band), threshold, "<=", band, "dB")


def s2_identical_above_20hz(studies: Studies, *, threshold: float = NO_CHANGE_DB,
                            band_hz=(20.0, HIGH[1])) -> ClaimResult:
    return _identical_above(studies, "upper_isolator_stiffness", "s2_identical_above_20hz", "9a",
                            "however after 20 Hz, the three curves of power spectrum are identical",
                            threshold, band_hz)


def s4_alters_below_50hz(studies: Studies, *, threshold: float = CHANGE_DB,
                         band_hz=LOW) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = studies["lower_isolator_stiffness"]
    return _result("s4_alters_below_50hz", "4.5", "9b",
                   "in lower-frequency range the resonant peaks dominated by isolators are "
                   "altered as the stiffness of the isolator changes up to 50 Hz",
                   "largest level difference of P5 between the stiffness ratios 0.1, 1, 10",
                   max_spread_db(s.frequency_hz, _spectra(s), band), threshold, ">=", band, "dB")


def s4_identical_above_50hz(studies: Studies, *, threshold: float = NO_CHANGE_DB,
                            band_hz=(50.0, HIGH[1])) -> ClaimResult:
    return _identical_above(studies, "lower_isolator_stiffness", "s4_identical_above_50hz", "9b",
                            "however above the frequency of 50 Hz the resonant peaks of the three "
                            "power spectrum are identical", threshold, band_hz)


def s4_changes_reach_higher_than_s2(studies: Studies, *, threshold: float = 1.0, band_hz=None,
                                    tolerance_db: float = NO_CHANGE_DB) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s2, s4 = studies["upper_isolator_stiffness"], studies["lower_isolator_stiffness"]
    f = s2.frequency_hz
    f2 = settle_frequency(f, _spectra(s2), tolerance_db, band)
    f4 = settle_frequency(f, _spectra(s4), tolerance_db, band)
    return _result("s4_changes_reach_higher_than_s2", "4.5", "9b",
                   "since the stiffness of the isolators in substructure 4 is higher than that in "
                   "substructure 2, the change of fundamental frequency ranges are shifted to "
                   "higher-frequency ranges",
                   f"frequency above which the S4 variants agree within {tolerance_db:g} dB, over "
                   "the same for S2 (the band's top when they never agree)",
                   f4 / f2, threshold, ">", band, "", s2_settles_hz=f2, s4_settles_hz=f4)


def isolator_power_inverse_to_stiffness(studies: Studies, *, threshold: float = 0.0,
                                        band_hz=None) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    slopes = {}
    for name in ("upper_isolator_stiffness", "lower_isolator_stiffness"):
        s = studies[name]
        sp = _spectra(s)
        slopes[name] = (band_change_db(s.frequency_hz, sp[0], sp[-1], band)
                        / (10 * np.log10(s.values[-1] / s.values[0])))
    return _result("isolator_power_inverse_to_stiffness", "4.5", "9",
                   "contrary to the results of sandwich beam structure, transmitted power changes "
                   "in inverse proportion to the change of the stiffness of the isolators "
                   "(read literally: stiffer isolators, less P5; the sentence is ambiguous)",
                   "larger of the log-log slopes d log(band power of P5) / d log(K), S2 and S4",
                   max(slopes.values()), threshold, "<", band, "", slopes=slopes)


def isolator_stiffness_keeps_pattern(studies: Studies, *, threshold: float = 0.05,
                                     band_hz=(MEDIUM[0], HIGH[1]),
                                     prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    shifts = {}
    for name in ("upper_isolator_stiffness", "lower_isolator_stiffness"):
        s = studies[name]
        f = s.frequency_hz
        ref = peak_frequencies(f, s.results[s.reference].P(5), band, prominence_db)
        for lab, r in zip(s.labels, s.results):
            pk = peak_frequencies(f, r.P(5), band, prominence_db)
            if ref.size == 0 or pk.size == 0:
                shifts[f"{name} {lab}"] = float("nan")
                continue
            shifts[f"{name} {lab}"] = float(max(np.min(np.abs(pk / fr - 1)) for fr in ref))
    value = max(shifts.values()) if shifts else float("nan")
    return _result("isolator_stiffness_keeps_pattern", "5", "9",
                   "the stiffness change of isolators does not affect the pattern of power "
                   "spectrum in medium- and high-frequency ranges",
                   "largest relative shift of a P5 peak of the reference to the nearest peak of "
                   "any stiffness variant (S2 and S4)", value, threshold, "<=", band, "",
                   shifts=shifts)


# ---------------------------------------------------------------- 4.6, Fig. 10
def _loss_study(studies):
    return studies["raft_core_loss_factor"]


def core_loss_reduces_peaks_mid_high(studies: Studies, *, threshold: float = -CHANGE_DB,
                                     band_hz=(MEDIUM[0], HIGH[1]),
                                     prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = _loss_study(studies)
    f = s.frequency_hz
    ref = peak_frequencies(f, s.results[s.reference].P(5), band, prominence_db)
    if ref.size == 0:
        changes = {}
        value = float("nan")
    else:
        lo = peak_levels_db(f, s.results[0].P(5), ref)
        hi = peak_levels_db(f, s.results[-1].P(5), ref)
        changes = {f"{fr:.1f} Hz": d for fr, d in zip(ref, hi - lo)}
        value = float(np.max(hi - lo))
    return _result("core_loss_reduces_peaks_mid_high", "4.6", "10",
                   "increasing the loss factor of the core material reduces the resonant peaks "
                   "of the transmitted power flow spectra in the medium- to high-frequency ranges",
                   f"smallest reduction of a P5 peak, {s.labels[0]} -> {s.labels[-1]} "
                   "(the largest level change over the reference's peaks)", value, threshold,
                   "<=", band, "dB", peak_changes_db=changes)


def core_loss_no_change_low(studies: Studies, *, threshold: float = NO_CHANGE_DB,
                            band_hz=LOW) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = _loss_study(studies)
    return _result("core_loss_no_change_low", "4.6", "10",
                   "at low-frequencies ranges, changes in the transmitted powers cannot be observed",
                   "largest level difference of P5 between the core loss factors",
                   max_spread_db(s.frequency_hz, _spectra(s), band), threshold, "<=", band, "dB")


def core_loss_effect_near_100hz(studies: Studies, *, threshold: float = CHANGE_DB,
                                band_hz=(89.1, 112.2)) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    s = _loss_study(studies)
    return _result("core_loss_effect_near_100hz", "4.6", "10",
                   "the damping effect can be seen in the medium-frequency range at about 100 Hz",
                   "largest level difference of P5 between the core loss factors in the "
                   "one-third octave about 100 Hz",
                   max_spread_db(s.frequency_hz, _spectra(s), band), threshold, ">=", band, "dB")


def _peak_near(studies, target, prominence_db, window=0.25):
    r = studies.reference
    f = r.frequency_hz
    pk = peak_frequencies(f, r.P(5), (target * (1 - window), target * (1 + window)),
                          prominence_db)
    if pk.size == 0:
        return float("nan")
    return float(pk[np.argmin(np.abs(pk - target))])


def p5_peak_near_650hz(studies: Studies, *, threshold: float = 0.10, target_hz: float = 650.0,
                       prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    f = studies.frequencies_hz
    pk = peak_frequencies(f, studies.reference.P(5), None, prominence_db)
    near = float(pk[np.argmin(np.abs(pk - target_hz))]) if pk.size else float("nan")
    return _result("p5_peak_near_650hz", "4.6", "10",
                   "there is a pronounced peak observed in the transmitted power spectrum in P5 "
                   "at about 650 Hz",
                   f"relative distance from {target_hz:g} Hz of the nearest P5 peak standing out "
                   f"by >= {prominence_db:g} dB", abs(near / target_hz - 1), threshold, "<=",
                   (float(f[0]), float(f[-1])), "", peak_hz=near)


def peak_650_small_modal_loss_factor(studies: Studies, *, threshold: float = 0.1,
                                     target_hz: float = 650.0,
                                     prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    system = studies.system
    raft = system.stage("raft")
    sol = beam_modes(raft.beam, tuple(raft.edges), studies.n_modes or system.beam_modes(raft))
    near = _peak_near(studies, target_hz, prominence_db)
    centre = near if not math.isnan(near) else target_hz
    el = sol.elastic
    i = int(el[np.argmin(np.abs(sol.frequency_hz[el] - centre))])
    eta_core = raft.beam.core.material.eta
    ratio = sol.loss_factor[i] / eta_core if eta_core > 0 else float("nan")
    return _result("peak_650_small_modal_loss_factor", "4.6", "10",
                   "this is because the modal damping of the sandwich raft beam corresponding to "
                   "the symmetric vibration mode of the beam is very small",
                   "loss factor of the free-free raft mode nearest the peak over the core's loss "
                   "factor", ratio, threshold, "<=", (centre, centre), "",
                   peak_hz=near, mode_index=i + 1, mode_hz=float(sol.frequency_hz[i]),
                   mode_kind=sol.kinds[i], mode_loss_factor=float(sol.loss_factor[i]),
                   core_loss_factor=eta_core)


def peak_650_not_avoided_by_damping(studies: Studies, *, threshold: float = -3.0,
                                    target_hz: float = 650.0,
                                    prominence_db: float = PROMINENCE_DB) -> ClaimResult:
    s = _loss_study(studies)
    near = _peak_near(studies, target_hz, prominence_db)
    f = s.frequency_hz
    if math.isnan(near):
        value = float("nan")
        levels = {}
    else:
        L = {lab: float(peak_levels_db(f, r.P(5), [near])[0])
             for lab, r in zip(s.labels, s.results)}
        levels = L
        value = L[s.labels[-1]] - L[s.labels[s.reference]]
    return _result("peak_650_not_avoided_by_damping", "4.6", "10",
                   "this resonant peak cannot be avoided by increasing damping only in the "
                   "high-frequency ranges",
                   f"change of the P5 peak level near {target_hz:g} Hz, "
                   f"{s.labels[s.reference]} -> {s.labels[-1]}", value, threshold, ">=",
                   (near, near), "dB", peak_hz=near, peak_levels_db=levels)


# ---------------------------------------------------------------- conclusions
def raft_core_more_effective_than_base_core(studies: Studies, *, threshold: float = 0.0,
                                            band_hz=None) -> ClaimResult:
    band = _grid_band(studies, band_hz)
    raft, base = studies["raft_core_thickness"], studies["base_core_thickness"]
    f = raft.frequency_hz
    r = band_change_db(f, _spectra(raft)[0], _spectra(raft)[-1], band)
    b = band_change_db(f, _spectra(base)[0], _spectra(base)[-1], band)
    return _result("raft_core_more_effective_than_base_core", "5", "6a, 7a",
                   "increasing thickness of the core material of sandwich type floating raft "
                   "decreases transmitted power more effectively than that of foundation",
                   "change of the band power of P5 with core 20 -> 80 mm, raft minus base",
                   r - b, threshold, "<", band, "dB", raft_db=r, base_db=b)


#: Every claim, in the paper's order: name -> function(studies, **options).
CLAIMS = {fn.__name__: fn for fn in (
    p1_three_peaks, transmitted_more_peaks, dissipation_along_chain,
    raft_core_thickness_lowers_p5_low, raft_core_thickness_alters_peaks_medium,
    raft_skin_thickness_no_effect_low, raft_skin_thickness_lowers_p5_mid_high,
    base_core_thickness_affects_p5, base_core_less_than_raft_core,
    base_skin_thickness_little_effect, base_skin_not_more_effective_than_raft_skin,
    raft_skin_modulus_little_effect, raft_core_more_effective_than_skin,
    core_modulus_changes_whole_range,
    s2_fundamental_near_10hz, s2_stiffness_alters_fundamental, s2_identical_above_20hz,
    s4_alters_below_50hz, s4_identical_above_50hz, s4_changes_reach_higher_than_s2,
    isolator_power_inverse_to_stiffness, isolator_stiffness_keeps_pattern,
    core_loss_reduces_peaks_mid_high, core_loss_no_change_low, core_loss_effect_near_100hz,
    p5_peak_near_650hz, peak_650_small_modal_loss_factor, peak_650_not_avoided_by_damping,
    raft_core_more_effective_than_base_core,
)}

__all__ += list(CLAIMS)


def evaluate_claims(studies: Studies, options: dict | None = None) -> list[ClaimResult]:
    """Every claim of :data:`CLAIMS`; ``options`` maps a claim name to its keyword
    arguments (thresholds, bands)."""
    options = options or {}
    unknown = set(options) - set(CLAIMS)
    if unknown:
        raise KeyError(f"unknown claims {', '.join(sorted(unknown))}")
    return [fn(studies, **options.get(name, {})) for name, fn in CLAIMS.items()]
