"""Each claim of the paper's Section 4 (and its conclusions) as the number that decides it.

A claim function reads the spectra of :class:`pfa.studies.Studies`, computes
one metric over a frequency band, and returns a :class:`ClaimMetric`: the
paper's words, what the number is, the number, and the numbers behind it.
Whether it supports the claim is the case file's to say: its check on
``claim.<name>`` declares the threshold, fixed before any result from the
paper's words (``cases/section4_raft.toml``: 1 dB, the smallest difference one
can see on the paper's log plots, for "identical" and "alters"; 3 dB for
"prominently"), and a claim our computation does not support fails there and
says by how much.

What defines a metric stays here, as keyword arguments with the paper's
defaults: its band (``band_hz``; the paper's low, medium and high ranges are
:data:`pfa.metrics.BANDS`), the prominence of a peak
(:data:`pfa.metrics.PROMINENCE_DB`), the frequency a peak is sought near.

The claims live in :mod:`pfa.claims.layers` (Secs 4.1-4.4) and
:mod:`pfa.claims.mounts` (Secs 4.5, 4.6 and 5).
"""

from __future__ import annotations

import inspect

from ..studies import Studies
from ._common import ClaimMetric
from .layers import (base_core_less_than_raft_core, base_core_thickness_affects_p5,
                     base_skin_not_more_effective_than_raft_skin,
                     base_skin_thickness_little_effect, core_modulus_changes_whole_range,
                     dissipation_along_chain, p1_three_peaks,
                     raft_core_more_effective_than_skin, raft_core_thickness_alters_peaks_medium,
                     raft_core_thickness_lowers_p5_low, raft_skin_modulus_little_effect,
                     raft_skin_thickness_lowers_p5_mid_high, raft_skin_thickness_no_effect_low,
                     transmitted_more_peaks)
from .mounts import (core_loss_effect_near_100hz, core_loss_no_change_low,
                     core_loss_reduces_peaks_mid_high, isolator_power_inverse_to_stiffness,
                     isolator_stiffness_keeps_pattern, p5_peak_near_650hz,
                     peak_650_not_avoided_by_damping, peak_650_small_modal_loss_factor,
                     raft_core_more_effective_than_base_core, s2_fundamental_near_10hz,
                     s2_identical_above_20hz, s2_stiffness_alters_fundamental,
                     s4_alters_below_50hz, s4_changes_reach_higher_than_s2,
                     s4_identical_above_50hz)

__all__ = ["ClaimMetric", "CLAIMS", "evaluate_claims", "takes_band"]

#: Every claim, in the paper's order: name -> function(studies, **options) -> ClaimMetric.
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

__all__ += list(CLAIMS)


def takes_band(name: str) -> bool:
    """Whether the claim ``name`` reads a band that its caller may set (``band_hz``)."""
    return "band_hz" in inspect.signature(CLAIMS[name]).parameters


def evaluate_claims(studies: Studies, options: dict | None = None) -> list[ClaimMetric]:
    """Every claim of :data:`CLAIMS`, in order; ``options`` maps a claim name to its
    keyword arguments (its band, a peak's prominence ...)."""
    options = options or {}
    unknown = set(options) - set(CLAIMS)
    if unknown:
        raise KeyError(f"unknown claims {', '.join(sorted(unknown))}")
    return [fn(studies, **options.get(name, {})) for name, fn in CLAIMS.items()]
