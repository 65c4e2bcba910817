"""The modal truncation's estimated error (:mod:`pfa.truncation`): against the full
model (no modes, its own mesh and coupling), falling with the modes, exact where it
is solved, its fallback, and the ``power`` command's report of it."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given, settings

from cases.loader import load_case
from pfa import power_flow
from pfa.beams import beam_modes
from pfa.truncation import CHECK_POINTS, TRUNCATION_WARN, truncation_estimate
from sandwich.model import Beam, Layer, Material
from sandwich.systems import (BeamStage, Excitation, FrequencyGrid, IsolatorSet, MachineSet, Ports,
                              System)

from _pfa_common import F400, SECTION4, section4
from strategies import budget, chains, describe


def estimate(system, f, n_modes=None):
    r = power_flow(system, f, n_modes=n_modes)
    return r, truncation_estimate(system, r)


def test_the_estimate_is_the_full_models_pointwise_difference(section4_full):
    """Section 4 with its 60 modes a beam, 400 frequencies: the estimate (the left-out
    modes interpolated, every frequency) against the largest pointwise difference of
    the progressive method from the full model, an independent code (Lagrange-coupled
    substructures on their own converged mesh), for every P_i, and where. Observed:
    the same four digits (the modes' mesh and the full one differ by far less)."""
    r, est = estimate(section4(), F400)
    assert est.every_frequency and est.interpolated_to_hz == F400[-1]
    assert est.frequency_hz.size == F400.size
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
        assert est.interpolated_to_hz == f[-1] and est.n_modes == {"raft": n, "base": n}
        worst.append(est.power_error[est.worst])
        rec.append(max(est.receptance_error.values()))
    assert all(a > 2 * b for a, b in zip(worst, worst[1:])), worst
    assert all(a > 2 * b for a, b in zip(rec, rec[1:])), rec
    assert worst[0] > 0.3 and worst[-1] < 0.06


def test_modes_left_out_inside_the_band_are_solved_at_check_frequencies():
    """Two elastic modes a beam and a band to 5 kHz: the modes left out lie inside it;
    below half the highest kept mode's frequency their receptance is interpolated,
    above it solved at the check frequencies (a lower bound, said so)."""
    f = np.geomspace(1.0, 5000.0, 300)
    _, est = estimate(section4(), f, 2)
    top = min(np.sqrt(beam_modes(s.beam, s.edges, 2).eigenvalues.real.max()) / (2 * np.pi)
              for s in section4().stages if isinstance(s, BeamStage))
    assert est.interpolated_to_hz == f[f <= top / 2][-1]
    assert not est.every_frequency
    assert np.sum(f <= top / 2) < est.frequency_hz.size <= np.sum(f <= top / 2) + CHECK_POINTS
    assert set(est.frequency_hz) <= set(f)
    (w,) = est.warnings()
    assert f"at least (the largest of the {est.frequency_hz.size} frequencies compared)" in w


def test_a_band_past_half_the_modes_is_interpolated_below_and_solved_above():
    """The reviewer's find: 40 modes, a band to 4763 Hz; the worst error (13 %, at 339
    Hz) lies in the part below half the highest kept mode, where the estimate is
    interpolated, and the few frequencies above are all solved."""
    s = section4()
    f = np.geomspace(1.0, 4763.0, 600)
    r, est = estimate(s, f, 40)
    assert est.every_frequency and est.interpolated_to_hz < f[-1]
    full = power_flow(s, f[(f > 300) & (f < 400)], method="full")
    sub = np.isin(f, full.frequency_hz)
    e = np.abs(r.power_w["P5"][sub] / full.power_w["P5"] - 1)
    assert est.power_error["P5"] == pytest.approx(e.max(), rel=1e-3)
    assert est.warnings()


def test_where_it_is_solved_the_estimate_is_exact():
    """One frequency: no interpolation, the untruncated receptance solved there; the
    same at that frequency as the estimate over the whole band."""
    f = np.geomspace(1.0, 1000.0, 200)
    _, est = estimate(section4(), f, 30)
    k = est.worst
    _, one = estimate(section4(), np.array([est.at_hz[k]]), 30)
    assert one.interpolated_to_hz is None and one.every_frequency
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
    assert set(est.power_error) == {"P1", "P2"} and est.every_frequency
    full = power_flow(system, f, method="full")
    r = power_flow(system, f)
    e = np.abs(r.power_w["P1"] / full.power_w["P1"] - 1)
    assert est.power_error["P1"] == pytest.approx(e.max(), rel=1e-3)


def _denormal_port_chain():
    """Found by the property: a port at x = 2.2e-309 m made the reference mesh an
    element of that length (NaN matrices, an exactly singular factor)."""
    system = _elastic_tail_chain()
    st = system.stage("raft")
    core = dataclasses.replace(st.beam.core.material, eta=0.1)
    raft = dataclasses.replace(st, beam=st.beam.with_layer("core", material=core),
                               inputs=Ports("top", (2.225073858507203e-309,)))
    return system.replace_stage("raft", raft)


@settings(deadline=None, max_examples=budget(4))
@given(chain=chains(isolator_eta_min=0.01))
@example(chain=(_elastic_tail_chain(), "beam"))
@example(chain=(_denormal_port_chain(), "beam"))
def test_generated_chains_interpolated_estimate_equals_the_solved_one(chain):
    """For any chain: at the frequency of each power's worst error, where the left-out
    modes were interpolated, the estimate equals the untruncated beams solved there (to
    1 % of it and 1e-3: the interpolation's 1e-4 of the receptance amplified by the
    chain)."""
    system, shape = chain
    why = f"{shape}: " + "; ".join(describe(s.beam) for s in system.stages
                                   if isinstance(s, BeamStage))
    f = np.geomspace(1.0, 2000.0, 40)
    _, est = estimate(system, f)
    assert all(v >= 0 for v in est.power_error.values()), why
    for k in est.power_error:
        if est.interpolated_to_hz is None or est.at_hz[k] > est.interpolated_to_hz:
            continue   # (solved there already)
        _, one = estimate(system, np.array([est.at_hz[k]]))
        if one is None or k not in one.power_error:
            continue   # (zero by physics at that frequency alone: -120 dB below P1)
        # e = |p - q| / |q| moves by (1 + e) |dq / q| with the exact power q, and dq / q
        # is the interpolation's 1e-4 of ||H|| amplified by how small q is in the chain
        # (the nightly profile: a raft's P3 at 4e-4 of its modal value, e = 2332 against
        # 2326 solved, 2.3e-3 apart): 1 % of e and 1e-3, the accuracy a 10 % warning needs
        assert abs(one.power_error[k] - est.power_error[k]) <= 1e-2 * one.power_error[k] + 1e-3, \
            (why, k, one.power_error[k], est.power_error[k])


def test_power_reports_the_truncation(cli):
    code, out, err = cli("power", SECTION4, "--fmin", "2", "--fmax", "500", "--points", "40",
                         "--modes", "20", "--json")
    assert code == 0, err
    data = json.loads(out)
    t = data["truncation"]
    assert t["every_frequency"] and t["interpolated_to_hz"] == pytest.approx(500.0)
    assert t["frequencies"] == 40
    assert t["n_modes"] == {"raft": 20, "base": 20}
    assert set(t["power_error"]) == set(t["at_hz"]) == {"P1", "P2", "P3", "P4", "P5"}
    assert set(t["receptance_error"]) == {"raft", "base"}
    worst = max(t["power_error"], key=t["power_error"].get)
    assert t["power_error"][worst] > TRUNCATION_WARN
    (w,) = data["warnings"]
    assert w.startswith(f"modal truncation: {worst} at ") and "--modes" in w
    assert "(20 modes)" in w
    assert err.strip() == f"sandwich-vv: warning: {w}"
    # the text table says it in one line
    code, out, err = cli("power", SECTION4, "--points", "40", "--modes", "20")
    assert code == 0 and "modal truncation (every frequency): P" in out


@pytest.mark.parametrize("argv", [("--no-truncation-check",), ("--method", "full")])
def test_power_without_a_truncation_estimate(cli, argv):
    code, out, err = cli("power", SECTION4, "--points", "20", "--modes", "10", "--json", *argv)
    assert code == 0, err
    data = json.loads(out)
    assert data["truncation"] is None and data["warnings"] == [] and err == ""


DATA = Path(__file__).parent / "data"


def _system(name):
    return next(iter(load_case(DATA / name).sections["systems"].values()))


def test_ports_between_the_modes_mesh_nodes_and_thin_skins():
    """A reviewer's chain: 0.2 mm bottom skins under the ports, the ports between the
    nodes of the modes' mesh. The reference solves on a mesh with a node at every
    port (a point force kinks the skin there): against the full model (its own mesh,
    its own coupling) to 1 % of the error, at the same frequency (observed 0.2 %;
    on the modes' mesh itself it was 9 % low, 71 % against 78 %)."""
    system = _system("truncation_offgrid_thin_skin.toml")
    f = np.geomspace(1.0, 1000.0, 150)
    r, est = estimate(system, f)
    full = power_flow(system, f, method="full")
    for k in ("P3", "P5"):
        e = np.abs(r.power_w[k] / full.power_w[k] - 1)
        assert est.power_error[k] == pytest.approx(e.max(), rel=1e-2), k
        assert est.at_hz[k] == f[np.argmax(e)], k
    assert est.power_error["P5"] > 0.5 and est.warnings()


def test_powers_through_held_ports_are_not_compared():
    """A reviewer's chain: the raft's outputs and the base's inputs at clamped ends. P4
    (7e-38 W) and P5 are round-off: not compared, and the base, whose every port is
    held, has no receptance error; P1-P3 are, within 1.2 %: no warning (it warned
    "P5 21 % off")."""
    system = _system("truncation_clamped_ports.toml")
    r, est = estimate(system, np.geomspace(1.0, 1000.0, 100))
    assert set(est.power_error) == {"P1", "P2", "P3"}
    assert est.receptance_error["base"] is None and est.receptance_error["raft"] > 0
    assert est.power_error[est.worst] < 0.02 and est.warnings() == []


def test_full_method_says_when_its_mesh_does_not_resolve_the_band(cli):
    """The full model's fixed mesh (12 elements of degree 10) is converged on Section 4
    to 1 kHz, not at 40 kHz (a reviewer: P5 off by a factor of 395 against 60 elements
    of degree 16): the same chain on twice the elements and two degrees more at a few
    frequencies says so; on the case's own band nothing moves by 1 %."""
    code, out, err = cli("power", SECTION4, "--method", "full", "--fmin", "1000", "--fmax",
                         "40000", "--points", "30", "--json")
    assert code == 0, err
    (w,) = json.loads(out)["warnings"]
    assert w.startswith("the full model's mesh (12 elements of degree 10 a beam) does not "
                        "resolve the band: P") and "on 24 elements of degree 12" in w
    code, out, err = cli("power", SECTION4, "--method", "full", "--fmin", "1000", "--fmax",
                         "40000", "--points", "30", "--elements", "60", "--degree", "16",
                         "--json")
    assert code == 0 and json.loads(out)["warnings"] == [], err
