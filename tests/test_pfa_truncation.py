"""The modal truncation's estimated error (:mod:`pfa.truncation`): against the full
model (no modes, its own mesh and coupling), falling with the modes, exact where it
is solved, its fallback, and the ``power`` command's report of it."""

import json

import numpy as np
import pytest
from hypothesis import example, given, settings

from pfa import power_flow
from pfa.truncation import CHECK_POINTS, TRUNCATION_WARN, truncation_estimate
from sandwich.model import Beam, Layer, Material
from sandwich.systems import (BeamStage, Excitation, FrequencyGrid, IsolatorSet, MachineSet, Ports,
                              System)

from _pfa_common import F400, SECTION4, section4
from strategies import budget, chains, describe


def estimate(system, f, n_modes=None):
    r = power_flow(system, f, n_modes=n_modes)
    return r, truncation_estimate(system, f, list(r.power_w.values()), n_modes=n_modes)


def test_the_estimate_is_the_full_models_pointwise_difference(section4_full):
    """Section 4 with its 60 modes a beam, 400 frequencies: the estimate (the left-out
    modes interpolated, every frequency) against the largest pointwise difference of
    the progressive method from the full model, an independent code (Lagrange-coupled
    substructures on their own converged mesh), for every P_i, and where. Observed:
    the same four digits (the modes' mesh and the full one differ by far less)."""
    r, est = estimate(section4(), F400)
    assert est.basis == "interpolated" and est.frequency_hz.size == F400.size
    for k, p in section4_full.power_w.items():
        e = np.abs(r.power_w[k] - p) / p
        assert est.power_error[k] == pytest.approx(e.max(), rel=1e-3), k
        assert est.at_hz[k] == F400[np.argmax(e)], k
    assert 0.02 < est.power_error[est.worst] < TRUNCATION_WARN   # 3-6 %: no warning
    assert est.warnings() == []


def test_the_estimate_falls_with_the_modes_kept():
    f = np.geomspace(1.0, 1000.0, 200)
    worst, rec = [], []
    for n in (10, 30, 60):
        _, est = estimate(section4(), f, n)
        assert est.basis == "interpolated" and est.n_modes == {"raft": n, "base": n}
        worst.append(est.power_error[est.worst])
        rec.append(max(est.receptance_error.values()))
    assert all(a > 2 * b for a, b in zip(worst, worst[1:])), worst
    assert all(a > 2 * b for a, b in zip(rec, rec[1:])), rec
    assert worst[0] > 0.3 and worst[-1] < 0.06


def test_modes_left_out_inside_the_band_fall_back_to_solved_checks():
    """Two elastic modes a beam and a band to 5 kHz: the modes left out lie inside it,
    their receptance cannot be interpolated, and the estimate is solved at the check
    frequencies (a lower bound on the pointwise maximum, said so)."""
    f = np.geomspace(1.0, 5000.0, 300)
    _, est = estimate(section4(), f, 2)
    assert est.basis == "checked" and est.frequency_hz.size <= CHECK_POINTS
    assert set(est.frequency_hz) <= set(f)
    (w,) = est.warnings()
    assert "at least" in w and f"{est.frequency_hz.size} frequencies checked" in w


def test_where_it_is_solved_the_estimate_is_exact():
    """One frequency: no interpolation, the untruncated receptance solved there; the
    same at that frequency as the estimate over the whole band."""
    f = np.geomspace(1.0, 1000.0, 200)
    _, est = estimate(section4(), f, 30)
    k = est.worst
    _, one = estimate(section4(), np.array([est.at_hz[k]]), 30)
    assert one.basis == "checked"
    assert one.power_error[k] == pytest.approx(est.power_error[k], rel=1e-6)


def _elastic_tail_chain():
    """Found by the property: an elastic raft (every layer's eta 0) at the end of a chain
    takes in zero power (P3, round-off: "54 times off"); its 6 modes reach 3.5 kHz, and
    a cluster of the thin bottom skin's local modes from 3.55 kHz, 1.8 times the band's
    top, fooled the interpolation's two checks (no interpolation now below twice)."""
    al = Material("aluminium", 70e9, 0.33, 2700.0)
    core = Material("core", 5e6, 0.0, 30.0, G=2.5e6)
    beam = Beam("found", 0.25, 0.0625, Layer(al, 0.00390625), Layer(core, 0.015625),
                Layer(al, 0.0002))
    stages = (MachineSet("machines", (1.0,), (0.015625,), ((0.0,),)),
              IsolatorSet("upper", 1, 1000.0, 1.0, 0.25),
              BeamStage("raft", beam, ("free", "free"), Ports("top", (0.0,))))
    return System("found", stages, Excitation((1.0,)), FrequencyGrid(1.0, 2000.0, 40), n_modes=6)


def test_a_lossless_tail_is_not_compared_and_modes_near_the_band_are_solved():
    system = _elastic_tail_chain()
    f = np.geomspace(1.0, 2000.0, 40)
    _, est = estimate(system, f)
    assert set(est.power_error) == {"P1", "P2"} and est.basis == "checked"
    full = power_flow(system, f, method="full")
    r = power_flow(system, f)
    e = np.abs(r.power_w["P1"] / full.power_w["P1"] - 1)
    assert est.power_error["P1"] == pytest.approx(e.max(), rel=1e-3)


@settings(deadline=None, max_examples=budget(4))
@given(chain=chains(isolator_eta_min=0.01))
@example(chain=(_elastic_tail_chain(), "beam"))
def test_generated_chains_interpolated_estimate_equals_the_solved_one(chain):
    """For any chain whose left-out modes could be interpolated: at the frequency of
    its worst power, the estimate equals the untruncated beams solved there (to 1e-3
    of it, the interpolation's 1e-4 of the receptance amplified by the chain)."""
    system, shape = chain
    why = f"{shape}: " + "; ".join(describe(s.beam) for s in system.stages
                                   if isinstance(s, BeamStage))
    f = np.geomspace(1.0, 2000.0, 40)
    _, est = estimate(system, f)
    assert all(v >= 0 for v in est.power_error.values()), why
    if est.basis != "interpolated":
        return
    for k in est.power_error:
        _, one = estimate(system, np.array([est.at_hz[k]]))
        assert abs(one.power_error[k] - est.power_error[k]) <= 1e-3 * one.power_error[k] + 1e-9, \
            (why, k, one.power_error[k], est.power_error[k])


def test_power_reports_the_truncation(cli):
    code, out, err = cli("power", SECTION4, "--fmin", "2", "--fmax", "500", "--points", "40",
                         "--modes", "20", "--json")
    assert code == 0, err
    data = json.loads(out)
    t = data["truncation"]
    assert t["basis"] == "interpolated" and t["frequencies"] == 40
    assert t["n_modes"] == {"raft": 20, "base": 20}
    assert set(t["power_error"]) == set(t["at_hz"]) == {"P1", "P2", "P3", "P4", "P5"}
    assert set(t["receptance_error"]) == {"raft", "base"}
    worst = max(t["power_error"], key=t["power_error"].get)
    assert t["power_error"][worst] > TRUNCATION_WARN
    (w,) = data["warnings"]
    assert w.startswith(f"modal truncation: {worst} at ") and "--modes" in w
    assert err.strip() == f"sandwich-vv: warning: {w}"
    # the text table says it in one line
    code, out, err = cli("power", SECTION4, "--points", "40", "--modes", "20")
    assert code == 0 and "modal truncation, against the same beams without it" in out


@pytest.mark.parametrize("argv", [("--no-truncation-check",), ("--method", "full")])
def test_power_without_a_truncation_estimate(cli, argv):
    code, out, err = cli("power", SECTION4, "--points", "20", "--modes", "10", "--json", *argv)
    assert code == 0, err
    data = json.loads(out)
    assert data["truncation"] is None and data["warnings"] == [] and err == ""
