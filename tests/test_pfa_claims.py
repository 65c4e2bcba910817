"""Parameter studies and the Section 4 claims: the metrics, and the claims' plumbing."""

import json

import numpy as np
import pytest

from pfa import power_flow
from pfa.claims import CLAIMS, ClaimResult, evaluate_claims
from pfa.metrics import (band_change_db, band_power, max_spread_db, mean_spread_db,
                         peak_frequencies, settle_frequency)
from pfa.studies import STUDIES, Studies, study

from _pfa_common import section4

F = np.geomspace(1.0, 1000.0, 500)


@pytest.fixture(scope="module")
def studies():
    return Studies(section4(), frequencies_hz=F, n_modes=30)


def test_metrics_on_known_spectra():
    f = np.geomspace(1.0, 1000.0, 3001)
    a = 1 / np.abs(1 - (f / 30) ** 2 + 0.05j) ** 2 + 1 / np.abs(1 - (f / 300) ** 2 + 0.02j) ** 2
    b = a * 10 ** 0.3                                       # exactly +3 dB everywhere
    assert np.isclose(max_spread_db(f, [a, b], (1, 1000)), 3.0, atol=1e-12)
    assert np.isclose(mean_spread_db(f, [a, b, a], (10, 100)), 3.0, atol=1e-12)
    assert np.isclose(band_change_db(f, a, b, (5, 50)), 3.0, atol=1e-12)
    assert np.allclose(peak_frequencies(f, a), [30, 300], rtol=2e-3)
    assert np.allclose(peak_frequencies(f, a, band=(100, 1000)), [300], rtol=2e-3)
    lin = np.linspace(0.0, 2.0, 101)
    assert np.isclose(band_power(lin, 3 * lin ** 0, (0.5, 1.5)), 3.0)
    c = np.where(f < 200, b, a)                               # differs below 200 Hz only
    assert np.isclose(settle_frequency(f, [a, c], 1.0, (1, 1000)), f[f >= 200][0])
    assert settle_frequency(f, [a, b], 1.0, (1, 1000)) == f[-1]   # never agree
    with pytest.raises(ValueError, match="fewer than two"):
        band_power(f, a, (2000, 3000))


def test_study_variants_change_only_their_parameter():
    s = section4()
    st = study(s, "raft_core_thickness", (0.02, 0.08), frequencies_hz=[10.0, 100.0], n_modes=10)
    assert st.labels == ("20 mm", "80 mm") and st.reference == 0
    # the 80 mm raft: only the core changed; 80 mm of foam adds its mass
    raft = s.stage("raft").beam
    thick = raft.with_layer("core", thickness=0.08)
    assert np.isclose(thick.mass - raft.mass, 0.06 * 0.03 * 0.3 * 52.06)
    st2 = study(s, "raft_core_shear_modulus", frequencies_hz=[10.0], n_modes=10)
    assert st2.values == (0.1, 1.0, 10.0) and st2.reference == 1
    assert np.allclose(st2.results[1].P(5), power_flow(s, [10.0], n_modes=10).P(5), rtol=1e-12)
    assert set(STUDIES) == {"raft_core_thickness", "raft_skin_thickness", "base_core_thickness",
                            "base_skin_thickness", "raft_skin_modulus", "raft_core_shear_modulus",
                            "upper_isolator_stiffness", "lower_isolator_stiffness",
                            "raft_core_loss_factor"}


def test_every_claim_returns_a_complete_result(studies):
    results = evaluate_claims(studies)
    assert [r.name for r in results] == list(CLAIMS)
    for r in results:
        assert isinstance(r, ClaimResult) and r.claim and r.metric
        assert r.comparison in ("<=", ">=", "<", ">", "==", "in")
        json.dumps(r.to_dict())
    # some claims are physics the model must satisfy; they pass
    by = {r.name: r for r in results}
    assert by["dissipation_along_chain"].passed
    # its value by another route: what the stages dissipate (P1 - P3 = D1 + D2, the power balance)
    ref = studies.reference
    D = ref.dissipated_w
    by_stages = min(np.min((D["S1"] + D["S2"]) / ref.P(1)), np.min((D["S3"] + D["S4"]) / ref.P(3)))
    assert np.isclose(by["dissipation_along_chain"].value, by_stages, rtol=1e-9)
    assert 0 < by_stages < 1


def test_claim_thresholds_and_bands_are_arguments(studies):
    fn = CLAIMS["s2_identical_above_20hz"]
    r = fn(studies)
    # the three S2 stiffnesses' P5 lie 22 dB apart (median) at 20-50 Hz, more above: not identical
    assert r.value > 22.0 and not r.passed
    assert r.band_hz == (20.0, 1000.0) and r.threshold == 1.0
    loose = fn(studies, threshold=1e3, band_hz=(100.0, 200.0))
    assert loose.passed and loose.band_hz == (100.0, 200.0) and loose.value < r.value
    with pytest.raises(KeyError):
        evaluate_claims(studies, {"no_such_claim": {}})


def test_the_650_hz_peak_is_the_first_raft_mode_and_its_loss_factor_is_not_small(studies):
    """The raft's free-free mode nearest the P5 peak near 650 Hz is its first
    flexural mode (599 Hz alone, stiffened by the mounts), whose loss factor is
    71 % of the core's: the paper's 'very small modal damping' is not found."""
    r = CLAIMS["peak_650_small_modal_loss_factor"](studies)
    assert r.details["mode_kind"] == "flexural" and 590 < r.details["mode_hz"] < 610
    assert 0.5 < r.value < 0.9 and not r.passed
