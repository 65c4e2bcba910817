"""Sweeps and Monte Carlo studies (in-process engine) against closed forms."""

import math

import numpy as np
import pytest

from _uq_common import SDOF_K, SDOF_PEAK, frames_identical, sdof_case, sdof_peak_hz
from cases.loader import CASES_DIR, load_case, read_toml
from cases.uq.study import run_monte_carlo, run_sweep

RAFT = CASES_DIR / "section4_raft.toml"
INLINE = {"scheduler": "inline"}

# the raft: mass = w L (t_top rho_s + t_core rho_c + t_bottom rho_s), linear in the densities
W, L, TS, TC = 0.030, 0.300, 0.0010, 0.020
A_S, A_C = W * L * 2 * TS, W * L * TC           # d mass / d rho_skin, d mass / d rho_core
SIG_S, SIG_C = 200.0, 5.0


def _linear_mc(**extra):
    spec = {"type": "monte_carlo", "samples": 1024, "seed": 5, "design": "sobol",
            "parameters": [
                {"path": "materials.glass_ceramic.rho", "name": "rho_s", "distribution": "normal",
                 "std": SIG_S},
                {"path": "materials.pvc_lossy.rho", "name": "rho_c", "distribution": "normal",
                 "std": SIG_C}],
            "quantities": [{"kind": "beam_mass", "beam": "raft"}]}
    spec.update(extra)
    return spec


def test_sweep_of_a_linear_quantity_is_exact():
    spec = {"type": "sweep", "combine": "product", "parameters": [
        {"path": "materials.glass_ceramic.rho", "name": "rho_s", "values": [2000.0, 4400.0]},
        {"path": "materials.pvc_lossy.rho", "name": "rho_c",
         "range": {"min": 40.0, "max": 200.0, "points": 3}}],
        "quantities": [{"kind": "beam_mass", "beam": "raft"}]}
    out = run_sweep(RAFT, spec, **INLINE)
    rows = out.points
    assert list(rows["rho_c"]) == [40.0, 120.0, 200.0, 40.0, 120.0, 200.0]
    exact = A_S * rows["rho_s"] + A_C * rows["rho_c"]
    assert np.allclose(rows["mass_raft"], exact, rtol=1e-14, atol=0)
    fig = out.figures[0]
    assert fig["kind"] == "sweep_curve" and [s["label"] for s in fig["series"]] == \
        ["rho_c=40", "rho_c=120", "rho_c=200"]


def test_monte_carlo_of_a_linear_quantity_matches_the_closed_form():
    """Correlated normal densities (rho 0.5): the mass is normal with mean
    a.mu and variance a^T C a; and Sobol indices, independent inputs, are
    a_i^2 s_i^2 / sum_j a_j^2 s_j^2 (first order and total alike)."""
    out = run_monte_carlo(RAFT, _linear_mc(correlation=[[1.0, 0.5], [0.5, 1.0]]), **INLINE)
    st = out.statistics.set_index("name")
    mean = A_S * 4400.0 + A_C * 52.06
    var = (A_S * SIG_S) ** 2 + (A_C * SIG_C) ** 2 + 2 * 0.5 * A_S * A_C * SIG_S * SIG_C
    assert st.loc["mass_raft", "n"] == 1024
    assert abs(st.loc["mass_raft", "mean"] - mean) < 0.1 * st.loc["mass_raft", "sem"]
    assert st.loc["mass_raft", "std"] == pytest.approx(math.sqrt(var), rel=0.01)
    z95 = 1.6448536269514722   # the 95th percentile of a normal: a tenth of sigma (its
    assert out.quantities["mass_raft.p95"]["values"][0] == pytest.approx(   # estimate's
        mean + z95 * math.sqrt(var), abs=0.1 * math.sqrt(var))               # MC std 0.07 s)
    # each sample exactly
    assert np.allclose(out.points["mass_raft"], A_S * out.points["rho_s"]
                       + A_C * out.points["rho_c"], rtol=1e-14, atol=0)
    # the convergence of the mean: its standard error falls like 1/sqrt(N)
    conv = out.convergence["mass_raft"]
    assert conv["n"][-1] == 1024
    assert conv["sem"][0] / conv["sem"][-1] == pytest.approx(math.sqrt(1024 / 8), rel=0.5)

    out = run_monte_carlo(RAFT, _linear_mc(sensitivity={"base_samples": 512}), **INLINE)
    v_s, v_c = (A_S * SIG_S) ** 2, (A_C * SIG_C) ** 2
    sens = out.sensitivity.set_index("parameter")
    for p, share in (("rho_s", v_s / (v_s + v_c)), ("rho_c", v_c / (v_s + v_c))):
        assert sens.loc[p, "S1"] == pytest.approx(share, abs=0.01)
        assert sens.loc[p, "ST"] == pytest.approx(share, abs=0.01)
    assert out.quantities["mass_raft.S1.rho_c"]["values"][0] == sens.loc["rho_c", "S1"]
    kinds = {f["kind"] for f in out.figures}
    assert kinds == {"histogram", "convergence", "sensitivity_bars"}


def test_sdof_resonance_moves_with_sqrt_k():
    spec = {"type": "sweep", "parameters": [
        {"path": "systems.sdof.stages[1].stiffness", "name": "K", "scale": [1.0, 4.0, 9.0]}],
        "quantities": [SDOF_PEAK]}
    out = run_sweep(sdof_case(), spec, **INLINE)
    f = out.points["P1_peak_1"].to_numpy()
    assert f[0] == pytest.approx(sdof_peak_hz(SDOF_K), rel=1e-6)
    assert f[1:] / f[0] == pytest.approx([2.0, 3.0], rel=1e-8)


def test_sdof_resonance_is_lognormal_when_k_is():
    """K lognormal (cov 0.2) -> f = c sqrt(K): ln f normal with sigma_ln(K) / 2."""
    cov = 0.2
    spec = {"type": "monte_carlo", "samples": 512, "seed": 2, "parameters": [
        {"path": "systems.sdof.stages[1].stiffness", "name": "K", "distribution": "lognormal",
         "cov": cov}], "quantities": [SDOF_PEAK]}
    out = run_monte_carlo(sdof_case(), spec, **INLINE)
    K, f = out.points["K"].to_numpy(), out.points["P1_peak_1"].to_numpy()
    assert np.allclose(f, [sdof_peak_hz(k) for k in K], rtol=1e-6, atol=0)
    s_ln = math.sqrt(math.log1p(cov ** 2))
    mu_ln = math.log(SDOF_K) - s_ln ** 2 / 2
    c = sdof_peak_hz(1.0)
    mean_f = c * math.exp(mu_ln / 2 + (s_ln / 2) ** 2 / 2)
    std_f = mean_f * math.sqrt(math.expm1((s_ln / 2) ** 2))
    st = out.statistics.set_index("name").loc["P1_peak_1"]
    assert abs(st["mean"] - mean_f) < 0.2 * st["sem"]
    assert st["std"] == pytest.approx(std_f, rel=0.01)
    assert np.std(np.log(f), ddof=1) == pytest.approx(s_ln / 2, rel=0.01)


def test_seeded_runs_are_bitwise_reproducible_and_report_progress():
    seen = []
    spec = {"type": "monte_carlo", "samples": 40, "seed": 9, "design": "lhs", "parameters": [
        {"path": "systems.sdof.stages[1].stiffness", "distribution": "uniform", "min": 5e3,
         "max": 2e4}], "quantities": [SDOF_PEAK]}
    a = run_monte_carlo(sdof_case(400), spec, progress=lambda d, n, eta: seen.append((d, n)),
                        **INLINE)
    b = run_monte_carlo(sdof_case(400), spec, **INLINE)
    assert frames_identical(a.points, b.points)
    assert seen == [(i + 1, 40) for i in range(40)]
    c = run_monte_carlo(sdof_case(400), spec, samples=16, **INLINE)
    assert len(c.points) == 16


def test_band_powers_equal_the_power_flow_and_beams_are_solved_once():
    import pfa
    from pfa.metrics import band_power

    spec = {"type": "sweep", "parameters": [
        {"path": "systems.section4.stages[1].stiffness", "name": "K2", "scale": [0.5, 1.0, 2.0]}],
        "quantities": [{"kind": "band_power", "system": "section4", "powers": ["P1", "P5"],
                        "bands": [[1.0, 50.0], [300.0, 1000.0]],
                        "frequencies": {"points": 800}},
                       {"kind": "modes", "beam": "raft", "n_modes": 60, "mode_kind": "flexural",
                        "indices": [1, 2]}]}
    out = run_sweep(RAFT, spec, **INLINE)
    assert out.provenance["run"] == {**out.provenance["run"], "points": 3, "eigenproblems": 2}
    system = load_case(RAFT).sections["systems"]["section4"]
    f = np.geomspace(1.0, 1000.0, 800)
    ref = pfa.power_flow(system, f)
    assert out.points["P5_band_300_1000"][1] == band_power(f, ref.power_w["P5"], (300.0, 1000.0))
    assert out.points["P1_band_1_50"][1] == band_power(f, ref.power_w["P1"], (1.0, 50.0))
    # the beam does not change with K2: nor do its modes (599 Hz, README)
    assert set(out.points["f_raft_free_flexural_1"]) == {out.points["f_raft_free_flexural_1"][0]}
    assert out.points["f_raft_free_flexural_1"][0] == pytest.approx(598.78, abs=0.01)


def test_shipped_uq_case_runs_a_few_samples():
    data = read_toml(CASES_DIR / "uq_raft.toml")
    spec = dict(data["studies"]["scatter"])
    spec.pop("sensitivity")
    out = run_monte_carlo(data, spec, samples=3, quick=True, name="scatter", **INLINE)
    assert len(out.points) == 3
    assert out.provenance["run"]["eigenproblems"] == 4   # the raft per sample, the base once
    st = out.statistics.set_index("name")
    assert st.loc["P5_band_50_300", "n"] == 3
    assert 500.0 < st.loc["f_raft_free_flexural_1", "mean"] < 700.0
