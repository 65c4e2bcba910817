"""The Section 4 chain: progressive == direct, power balance, full model agreement."""

import numpy as np
import pytest

from sandwich.systems import BeamStage
from pfa import beam_mobility, power_flow, progressive, stage_mobility
from pfa.beams import beam_modes

from _pfa_common import band_integral, every_other, max_rel, section4

F = np.geomspace(1.0, 1000.0, 400)


@pytest.fixture(scope="module")
def results():
    s = section4()
    return {m: power_flow(s, F, method=m, n_modes=30) for m in ("progressive", "direct")}


@pytest.fixture(scope="module")
def full(section4_full):
    """``power_flow(section4(), F[::2], method="full")``: the session's full-model result
    at F, at every other frequency (bit for bit the same: each frequency is solved alone)."""
    assert np.array_equal(section4_full.frequency_hz, F)
    return every_other(section4_full)


def test_progressive_equals_direct_to_round_off(results):
    p, d = results["progressive"], results["direct"]
    for k in p.power_w:
        assert max_rel(p.power_w[k], d.power_w[k]) < 1e-9, k
    # and every port force and velocity, not only the powers
    for a, b in zip(p.response.f_in + p.response.v_in, d.response.f_in + d.response.v_in):
        assert np.max(np.abs(a - b) / np.abs(b).max(axis=1, keepdims=True)) < 1e-9


def test_direct_satisfies_equilibrium_and_compatibility(results):
    r = results["direct"].response
    for i in range(r.n_stages - 1):
        scale_f, scale_v = np.abs(r.f_in[i + 1]).max(), np.abs(r.v_in[i + 1]).max()
        assert np.max(np.abs(r.f_out[i] + r.f_in[i + 1])) < 1e-12 * scale_f
        assert np.max(np.abs(r.v_out[i] - r.v_in[i + 1])) < 1e-9 * scale_v


@pytest.mark.parametrize("method", ["progressive", "direct", "full"])
def test_power_balance_stage_by_stage(method, results, full):
    """P_i = P_{i+1} + D_i: the machines dissipate nothing, the isolators what
    their springs' stretch gives, computed from the forces alone; in the full
    model the beams what (w/2) x^H Im(K) x gives over their own dofs."""
    r = full if method == "full" else results[method]
    P = [r.P(i) for i in range(1, 6)]
    D = [r.dissipated(f"S{i}") for i in range(1, 6)]
    stages = range(5) if method == "full" else (0, 1, 3)   # modal beams: D is the balance
    for i in stages:
        out = P[i + 1] if i + 1 < 5 else 0.0
        assert np.max(np.abs(P[i] - out - D[i]) / P[i]) < 1e-9, f"S{i + 1}"
    assert np.all(D[0] == 0.0)
    for i in (1, 3):      # the isolators take a real share
        assert np.min(D[i] / P[i]) > 1e-4
    # the input power ends up dissipated, nowhere else
    assert max_rel(sum(D), P[0]) < 1e-9


def test_power_decreases_along_the_chain(results):
    r = results["progressive"]
    for i in range(1, 5):
        assert np.all(r.P(i + 1) <= r.P(i) * (1 + 1e-12)), f"P{i + 1} > P{i}"
    assert np.all(r.P(5) > 0)


def test_progressive_with_every_mode_of_a_mesh_equals_the_full_model_of_that_mesh():
    """The modal model's only approximation is truncation: with every mode of
    the full model's own beam mesh (12 elements of degree 4, ports at nodes),
    the progressive method reproduces the full model."""
    s = section4()
    f = np.geomspace(1.0, 1000.0, 60)
    w = 2 * np.pi * f
    blocks = []
    for st in s.stages:
        if isinstance(st, BeamStage):
            n = {"raft": 147, "base": 138}[st.name]       # every mode of the mesh
            sol = beam_modes(st.beam, st.edges, n, 12, 4)
            assert sol.n_modes == {"raft": 150, "base": 138}[st.name]
            blocks.append(beam_mobility(st, n, w, elements=12, degree=4))
        else:
            blocks.append(stage_mobility(st, w, 0))
    r = progressive(blocks, s.excitation.vector())
    full = power_flow(s, f, method="full", elements=12, degree=4)
    assert full.discretization["raft"]["elements"] == 12
    # 1e-7: the clustered thickness modes' orthogonality (test_pfa_beam_mobility); observed 5e-9
    for i in range(5):
        assert max_rel(r.input_power(i), full.P(i + 1)) < 1e-7


def test_full_model_is_converged_in_its_discretization(full):
    """The default full mesh (12 elements of degree 10 per beam, nodes at the
    ports) against a finer one (24 of degree 12), over the whole spectrum."""
    fine = power_flow(section4(), F[::8], method="full", elements=24, degree=12)
    for k in ("P1", "P3", "P5"):
        assert max_rel(full.power_w[k][::4], fine.power_w[k]) < 1e-6, k


def test_full_against_progressive_below_the_first_raft_mode(full):
    """Band-integrated P1 and P5 from 1 Hz to the raft's first elastic mode
    (599 Hz, free-free): the progressive method with the case's 60 modes per
    beam against the full model.

    Tolerance 1 %: the only difference is the flexibility of the modes left
    out (the 61st raft mode is near 12 kHz, 20 times the band), and it must
    shrink as modes are added: the difference at 60 modes is bounded by
    twice the change from 60 to 120 modes (Richardson, the error falling at
    least as fast as 1/N; test_pfa_convergence shows about 1/N^2)."""
    s = section4()
    raft = s.stage("raft")
    f_raft = beam_modes(raft.beam, raft.edges, 60).frequency_hz
    f1 = float(f_raft[3])                      # after the three rigid-body modes
    assert 590.0 < f1 < 610.0
    f = full.frequency_hz
    p60 = power_flow(s, f, n_modes=60)
    p120 = power_flow(s, f, n_modes=120)
    for k in ("P1", "P5"):
        ref = band_integral(f, full.power_w[k], 1.0, f1)
        e60 = band_integral(f, p60.power_w[k], 1.0, f1) / ref - 1
        e120 = band_integral(f, p120.power_w[k], 1.0, f1) / ref - 1
        assert abs(e60) < 1e-2, (k, e60)
        assert abs(e60) <= 2 * abs(e60 - e120), (k, e60, e120)
        assert abs(e120) < abs(e60)


@pytest.mark.parametrize("f_hz", [1.0, 598.0])
def test_the_full_models_scaling_on_its_pattern_is_d_a_d(f_hz):
    """FullModel.equilibrated, formed on the pattern, is ``D A D`` of the sparse
    products (to the last bit but for the order of two multiplications): a unit
    diagonal on the dofs, each multiplier's constraint row of largest entry 1; and
    the solve through it satisfies ``A x = b`` to round-off."""
    import scipy.sparse as sp

    from pfa.full import build_full_model

    m = build_full_model(section4())
    w = 2 * np.pi * f_hz
    As, d = m.equilibrated(w)
    A = sp.csc_matrix((m.K.data - w ** 2 * m.M.data, m.K.indices, m.K.indptr), shape=m.K.shape)
    ref = (sp.diags(d) @ A @ sp.diags(d)).tocsc()
    assert abs(As - ref).max() <= 1e-15 * abs(ref).max()
    n = m.n_dofs
    assert np.allclose(np.abs(As.diagonal()[:n]), 1.0, rtol=1e-14, atol=0)
    assert np.allclose(abs(As[n:, :n]).max(axis=1).toarray().ravel(), 1.0, rtol=1e-14, atol=0)
    x = m.solve(w)
    b = np.concatenate([m.f_ext, np.zeros(m.n_constraints)])
    assert np.abs(A @ x - b).max() <= 1e-10 * (abs(A) @ np.abs(x)).max()
