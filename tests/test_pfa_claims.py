"""Parameter studies and the Section 4 claims: the metrics, and the claims' plumbing."""

import inspect
import json

import numpy as np
import pytest

from pfa import power_flow
from pfa.claims import CLAIMS, ClaimMetric, evaluate_claims, takes_band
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


def test_every_claim_returns_its_metric_and_no_verdict(studies):
    results = evaluate_claims(studies)
    assert [r.name for r in results] == list(CLAIMS)
    for r in results:
        assert isinstance(r, ClaimMetric) and r.claim and r.metric and r.section and r.figure
        d = json.loads(json.dumps(r.to_dict()))
        assert d["value"] == (None if np.isnan(r.value) else r.value)
        # the verdict is the case file's: no threshold, comparison or pass flag here,
        # and no claim takes a threshold argument
        assert not {"threshold", "comparison", "passed"} & set(d)
        assert not any("threshold" in p for p in inspect.signature(CLAIMS[r.name]).parameters)
    by = {r.name: r for r in results}
    # the dissipation claim's value by another route: what the stages dissipate
    # (P1 - P3 = D1 + D2, the power balance)
    ref = studies.reference
    D = ref.dissipated_w
    by_stages = min(np.min((D["S1"] + D["S2"]) / ref.P(1)), np.min((D["S3"] + D["S4"]) / ref.P(3)))
    assert np.isclose(by["dissipation_along_chain"].value, by_stages, rtol=1e-9)
    assert 0 < by_stages < 1


def test_claim_bands_are_arguments(studies):
    fn = CLAIMS["s2_identical_above_20hz"]
    r = fn(studies)
    # the three S2 stiffnesses' P5 lie 22 dB apart (median) at 20-50 Hz, more above: not identical
    assert r.value > 22.0 and r.band_hz == (20.0, 1000.0)
    narrow = fn(studies, band_hz=(100.0, 200.0))
    assert narrow.band_hz == (100.0, 200.0) and narrow.value < r.value
    assert np.isclose(narrow.value, max_spread_db(F, list(studies["upper_isolator_stiffness"]
                                                         .spectra("P5").values()), (100, 200)))
    with pytest.raises(KeyError):
        evaluate_claims(studies, {"no_such_claim": {}})


def test_a_multi_band_claim_reads_the_papers_ranges_within_its_band(studies):
    whole = CLAIMS["base_core_less_than_raft_core"](studies)
    assert list(whole.details["per_band_db"]) == ["1-50 Hz", "50-300 Hz", "300-1000 Hz"]
    low = CLAIMS["base_core_less_than_raft_core"](studies, band_hz=(1.0, 50.0))
    assert list(low.details["per_band_db"]) == ["1-50 Hz"] and low.band_hz == (1.0, 50.0)
    assert low.value == whole.details["per_band_db"]["1-50 Hz"]
    # a band across two ranges clips both
    two = CLAIMS["core_modulus_changes_whole_range"](studies, band_hz=(20.0, 100.0))
    assert list(two.details["per_band_db"]) == ["20-50 Hz", "50-100 Hz"]
    assert not takes_band("p5_peak_near_650hz") and takes_band("core_modulus_changes_whole_range")


def test_the_650_hz_peak_is_the_first_raft_mode_and_its_loss_factor_is_not_small(studies):
    """The raft's free-free mode nearest the P5 peak near 650 Hz is its first
    flexural mode (599 Hz alone, stiffened by the mounts), whose loss factor is
    71 % of the core's: the paper's 'very small modal damping' is not found."""
    r = CLAIMS["peak_650_small_modal_loss_factor"](studies)
    assert r.details["mode_kind"] == "flexural" and 590 < r.details["mode_hz"] < 610
    assert 0.5 < r.value < 0.9


@pytest.mark.parametrize("band,message", [
    ("p5_peak_near_650hz = [600.0, 700.0]", "reads no band of its own"),
    ("no_such = [1.0, 2.0]", "no such claim"),
    ("core_loss_no_change_low = [50.0, 1.0]", "the lower"),
])
def test_a_case_file_band_for_a_claim_is_checked_when_read(tmp_path, band, message):
    from sandwich.errors import CaseError
    from cases.loader import CASES_DIR, load_case

    text = (CASES_DIR / "section4_raft.toml").read_text()
    anchor = 'frequencies = { points = 2000, quick_points = 500 }\n'
    assert text.count(anchor) == 1
    bad = tmp_path / "section4_raft.toml"
    bad.write_text(text.replace(anchor, anchor + f"bands = {{ {band} }}\n"))
    with pytest.raises(CaseError, match=message) as e:
        load_case(bad)
    assert "studies.claims.bands." + band.split()[0] in str(e.value)
    assert str(bad) in str(e.value)
