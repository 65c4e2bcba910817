"""The claims of Sections 4.5, 4.6 and 5 (Figs 9-10): the isolators' stiffness, the
core's damping and the P5 peak near 650 Hz, and the conclusions."""

from __future__ import annotations

import math

import numpy as np

from ..beams import beam_modes
from ..metrics import (HIGH, LOW, MEDIUM, PROMINENCE_DB, band_change_db, max_spread_db,
                       peak_frequencies, peak_levels_db, settle_frequency)
from ..studies import Studies
from ._common import ClaimMetric, grid_band, metric, spectra


# ---------------------------------------------------------------- 4.5, Fig. 9
def _fundamental(r, band, prominence_db):
    pk = peak_frequencies(r.frequency_hz, r.P(5), band, prominence_db)
    return float(pk[0]) if pk.size else float("nan")


def s2_fundamental_near_10hz(studies: Studies, *, band_hz=None,
                             prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["upper_isolator_stiffness"]
    f0 = _fundamental(s.results[s.reference], band, prominence_db)
    return metric("s2_fundamental_near_10hz", "4.5", "9a",
                  "the fundamental frequency of around 10 Hz",
                  "frequency of the lowest peak of P5 (reference stiffness)", f0, band, "Hz")


def s2_stiffness_alters_fundamental(studies: Studies, *, band_hz=None,
                                    prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["upper_isolator_stiffness"]
    f0 = [_fundamental(r, band, prominence_db) for r in s.results]
    return metric("s2_stiffness_alters_fundamental", "4.5", "9a",
                  "the fundamental frequency of around 10 Hz is altered as the stiffness of the "
                  "isolator changes",
                  f"lowest P5 peak at {s.labels[-1]} over the one at {s.labels[0]}",
                  f0[-1] / f0[0], band, "", fundamentals_hz=dict(zip(s.labels, f0)))


def _identical_above(studies, name, claim_name, fig, claim, band):
    band = grid_band(studies, band)
    s = studies[name]
    return metric(claim_name, "4.5", fig, claim,
                  "largest level difference of P5 between the stiffness ratios 0.1, 1, 10",
                  max_spread_db(s.frequency_hz, spectra(s), band), band, "dB")


def s2_identical_above_20hz(studies: Studies, *, band_hz=(20.0, HIGH[1])) -> ClaimMetric:
    return _identical_above(studies, "upper_isolator_stiffness", "s2_identical_above_20hz", "9a",
                            "however after 20 Hz, the three curves of power spectrum are identical",
                            band_hz)


def s4_alters_below_50hz(studies: Studies, *, band_hz=LOW) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = studies["lower_isolator_stiffness"]
    return metric("s4_alters_below_50hz", "4.5", "9b",
                  "in lower-frequency range the resonant peaks dominated by isolators are "
                  "altered as the stiffness of the isolator changes up to 50 Hz",
                  "largest level difference of P5 between the stiffness ratios 0.1, 1, 10",
                  max_spread_db(s.frequency_hz, spectra(s), band), band, "dB")


def s4_identical_above_50hz(studies: Studies, *, band_hz=(50.0, HIGH[1])) -> ClaimMetric:
    return _identical_above(studies, "lower_isolator_stiffness", "s4_identical_above_50hz", "9b",
                            "however above the frequency of 50 Hz the resonant peaks of the three "
                            "power spectrum are identical", band_hz)


def s4_changes_reach_higher_than_s2(studies: Studies, *, band_hz=None,
                                    tolerance_db: float = 1.0) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s2, s4 = studies["upper_isolator_stiffness"], studies["lower_isolator_stiffness"]
    f = s2.frequency_hz
    f2 = settle_frequency(f, spectra(s2), tolerance_db, band)
    f4 = settle_frequency(f, spectra(s4), tolerance_db, band)
    return metric("s4_changes_reach_higher_than_s2", "4.5", "9b",
                  "since the stiffness of the isolators in substructure 4 is higher than that in "
                  "substructure 2, the change of fundamental frequency ranges are shifted to "
                  "higher-frequency ranges",
                  f"frequency above which the S4 variants agree within {tolerance_db:g} dB, over "
                  "the same for S2 (the band's top when they never agree)",
                  f4 / f2, band, "", s2_settles_hz=f2, s4_settles_hz=f4)


def isolator_power_inverse_to_stiffness(studies: Studies, *, band_hz=None) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    slopes = {}
    for name in ("upper_isolator_stiffness", "lower_isolator_stiffness"):
        s = studies[name]
        sp = spectra(s)
        slopes[name] = (band_change_db(s.frequency_hz, sp[0], sp[-1], band)
                        / (10 * np.log10(s.values[-1] / s.values[0])))
    return metric("isolator_power_inverse_to_stiffness", "4.5", "9",
                  "contrary to the results of sandwich beam structure, transmitted power changes "
                  "in inverse proportion to the change of the stiffness of the isolators "
                  "(read literally: stiffer isolators, less P5; the sentence is ambiguous)",
                  "larger of the log-log slopes d log(band power of P5) / d log(K), S2 and S4",
                  max(slopes.values()), band, "", slopes=slopes)


def isolator_stiffness_keeps_pattern(studies: Studies, *, band_hz=(MEDIUM[0], HIGH[1]),
                                     prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
    band = grid_band(studies, band_hz)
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
    return metric("isolator_stiffness_keeps_pattern", "5", "9",
                  "the stiffness change of isolators does not affect the pattern of power "
                  "spectrum in medium- and high-frequency ranges",
                  "largest relative shift of a P5 peak of the reference to the nearest peak of "
                  "any stiffness variant (S2 and S4)", value, band, "",
                  shifts=shifts)


# ---------------------------------------------------------------- 4.6, Fig. 10
def _loss_study(studies):
    return studies["raft_core_loss_factor"]


def core_loss_reduces_peaks_mid_high(studies: Studies, *, band_hz=(MEDIUM[0], HIGH[1]),
                                     prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
    band = grid_band(studies, band_hz)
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
    return metric("core_loss_reduces_peaks_mid_high", "4.6", "10",
                  "increasing the loss factor of the core material reduces the resonant peaks "
                  "of the transmitted power flow spectra in the medium- to high-frequency ranges",
                  f"smallest reduction of a P5 peak, {s.labels[0]} -> {s.labels[-1]} "
                  "(the largest level change over the reference's peaks)", value, band, "dB", peak_changes_db=changes)


def core_loss_no_change_low(studies: Studies, *, band_hz=LOW) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = _loss_study(studies)
    return metric("core_loss_no_change_low", "4.6", "10",
                  "at low-frequencies ranges, changes in the transmitted powers cannot be observed",
                  "largest level difference of P5 between the core loss factors",
                  max_spread_db(s.frequency_hz, spectra(s), band), band, "dB")


def core_loss_effect_near_100hz(studies: Studies, *, band_hz=(89.1, 112.2)) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    s = _loss_study(studies)
    return metric("core_loss_effect_near_100hz", "4.6", "10",
                  "the damping effect can be seen in the medium-frequency range at about 100 Hz",
                  "largest level difference of P5 between the core loss factors in the "
                  "one-third octave about 100 Hz",
                  max_spread_db(s.frequency_hz, spectra(s), band), band, "dB")


def _peak_near(studies, target, prominence_db, window=0.25):
    r = studies.reference
    f = r.frequency_hz
    pk = peak_frequencies(f, r.P(5), (target * (1 - window), target * (1 + window)),
                          prominence_db)
    if pk.size == 0:
        return float("nan")
    return float(pk[np.argmin(np.abs(pk - target))])


def p5_peak_near_650hz(studies: Studies, *, target_hz: float = 650.0,
                       prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
    f = studies.frequencies_hz
    pk = peak_frequencies(f, studies.reference.P(5), None, prominence_db)
    near = float(pk[np.argmin(np.abs(pk - target_hz))]) if pk.size else float("nan")
    return metric("p5_peak_near_650hz", "4.6", "10",
                  "there is a pronounced peak observed in the transmitted power spectrum in P5 "
                  "at about 650 Hz",
                  f"relative distance from {target_hz:g} Hz of the nearest P5 peak standing out "
                  f"by >= {prominence_db:g} dB", abs(near / target_hz - 1),
                  (float(f[0]), float(f[-1])), "", peak_hz=near)


def peak_650_small_modal_loss_factor(studies: Studies, *, target_hz: float = 650.0,
                                     prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
    system = studies.system
    raft = system.stage("raft")
    sol = beam_modes(raft.beam, tuple(raft.edges), studies.n_modes or system.beam_modes(raft))
    near = _peak_near(studies, target_hz, prominence_db)
    centre = near if not math.isnan(near) else target_hz
    el = sol.elastic
    i = int(el[np.argmin(np.abs(sol.frequency_hz[el] - centre))])
    eta_core = raft.beam.core.material.eta
    ratio = sol.loss_factor[i] / eta_core if eta_core > 0 else float("nan")
    return metric("peak_650_small_modal_loss_factor", "4.6", "10",
                  "this is because the modal damping of the sandwich raft beam corresponding to "
                  "the symmetric vibration mode of the beam is very small",
                  "loss factor of the free-free raft mode nearest the peak over the core's loss "
                  "factor", ratio, (centre, centre), "",
                  peak_hz=near, mode_index=i + 1, mode_hz=float(sol.frequency_hz[i]),
                  mode_kind=sol.kinds[i], mode_loss_factor=float(sol.loss_factor[i]),
                  core_loss_factor=eta_core)


def peak_650_not_avoided_by_damping(studies: Studies, *, target_hz: float = 650.0,
                                    prominence_db: float = PROMINENCE_DB) -> ClaimMetric:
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
    return metric("peak_650_not_avoided_by_damping", "4.6", "10",
                  "this resonant peak cannot be avoided by increasing damping only in the "
                  "high-frequency ranges",
                  f"change of the P5 peak level near {target_hz:g} Hz, "
                  f"{s.labels[s.reference]} -> {s.labels[-1]}", value,
                  (near, near), "dB", peak_hz=near, peak_levels_db=levels)


# ---------------------------------------------------------------- conclusions
def raft_core_more_effective_than_base_core(studies: Studies, *, band_hz=None) -> ClaimMetric:
    band = grid_band(studies, band_hz)
    raft, base = studies["raft_core_thickness"], studies["base_core_thickness"]
    f = raft.frequency_hz
    r = band_change_db(f, spectra(raft)[0], spectra(raft)[-1], band)
    b = band_change_db(f, spectra(base)[0], spectra(base)[-1], band)
    return metric("raft_core_more_effective_than_base_core", "5", "6a, 7a",
                  "increasing thickness of the core material of sandwich type floating raft "
                  "decreases transmitted power more effectively than that of foundation",
                  "change of the band power of P5 with core 20 -> 80 mm, raft minus base",
                  r - b, band, "dB", raft_db=r, base_db=b)
