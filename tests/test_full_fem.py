"""The full system with plane FE beams on contact patches (pfa.full_fem, fem.ports).

Every tolerance is stated with its reason next to the assertion. Two numbers
recur:

* round-off of a sparse LU of a beam, ``cond(A) eps``: the FE beams' matrices
  span ``omega_max^2 / omega^2`` ~ 1e7 (q9 nodes 0.5 mm apart in 1 mm glass
  skins, against the frequencies asked) and a lightly damped resonance adds
  up to ``1/eta`` ~ 30, so forward errors of 1e-9 to 1e-8 are the floor of
  *any* double-precision solve of these models, direct or reduced;
* the reduced (Krylov) beams are stopped at a backward error of 1e-12
  (:func:`fem.ports.reduce_beam`), below that floor.
"""

import numpy as np

import fem
import pytest

from _pfa_common import section4
from sandwich.systems import BeamStage
from fem.ports import fe_beam, port_x_nodes
from pfa import full_fem

F400 = np.geomspace(1.0, 1000.0, 400)
#: Sampled frequencies for fast-vs-direct, fixed beforehand: log-spread over the
#: range, one below the isolation resonances, none placed on a peak on purpose.
SAMPLED = np.array([1.5, 4.7, 23.0, 150.0, 450.0, 950.0])


@pytest.fixture(scope="module")
def system():
    return section4()


@pytest.fixture(scope="module")
def fe(system):
    return full_fem.build(system, 1000.0)


@pytest.fixture(scope="module")
def fast400(system, fe):
    return full_fem.solve(system, F400, fe=fe)


@pytest.fixture(scope="module")
def sampled(system, fe):
    return (full_fem.solve(system, SAMPLED, fe=fe),
            full_fem.solve(system, SAMPLED, fe=fe, fast=False),
            full_fem.solve_port_direct(system, SAMPLED, fe=fe))


# ---------------------------------------------------------------- ports
def test_patch_load_is_the_resultant_of_a_uniform_traction(fe):
    # Round-off identities: the consistent load r^T F of a unit force spread
    # over the patch sums to the force (-1 on u_y: downwards) and its moment
    # about the patch centre vanishes (symmetric patch, none clipped here).
    fb = fe.beams["raft"]
    basis = fb.matrices.basis
    x = basis.doflocs[0, fb.free]
    for rows, xs in ((fb.rows_in, fb.stage.inputs.x), (fb.rows_out, fb.stage.outputs.x)):
        R = rows.toarray()
        assert np.allclose(R.sum(axis=1), -1.0, atol=1e-13, rtol=0)
        assert np.allclose(R @ x, -np.asarray(xs), atol=1e-13, rtol=0)
    # Every patch edge is a node column.
    sm = fb.matrices.smesh
    for xc in (*fb.stage.inputs.x, *fb.stage.outputs.x):
        for e in (xc - 0.005, xc + 0.005):
            assert np.min(np.abs(sm.x_nodes - e)) < 1e-12


def test_port_x_nodes_clips_patches_at_the_ends():
    x = port_x_nodes(0.3, [0.002, 0.15], 0.010, 0.01)
    assert x[0] == 0.0 and x[-1] == 0.3
    assert np.any(np.isclose(x, 0.007)) and np.any(np.isclose(x, 0.145))
    assert np.max(np.diff(x)) <= 0.01 * (1 + 1e-9)  # cuts are rounded to 1e-12 L


def test_fe_port_mobility_is_reciprocal(fe):
    # Direct solve: the patch rows are the same for load and response, so
    # R A^-1 R^T is symmetric exactly; the LU with pivoting is not, so the
    # asymmetry is its forward error: below 1e-9 of the largest entry (the
    # cond(A) eps floor, module docstring). Reduced model: sum phi phi^T,
    # symmetric to round-off of the products, 1e-13.
    w = 2 * np.pi * np.array([10.0, 600.0, 900.0])
    for name, fb in fe.beams.items():
        H = fb.receptance(w)
        asym = np.abs(H - H.transpose(0, 2, 1)).max(axis=(1, 2)) / np.abs(H).max(axis=(1, 2))
        assert asym.max() < 1e-9, name
        Hr = fb.reduce(1.0, 1000.0).receptance(w)
        asym_r = np.abs(Hr - Hr.transpose(0, 2, 1)).max(axis=(1, 2)) / np.abs(Hr).max(axis=(1, 2))
        assert asym_r.max() < 1e-13, name


def test_reduced_beam_matches_the_direct_port_receptance(fe):
    # Every entry of the port receptance, reduced against one LU per frequency,
    # relative to the largest entry at that frequency: 1e-8, the floor of the
    # direct solve itself (module docstring). Plus the reduced model's own
    # claim: its backward error is below the tolerance asked.
    w = 2 * np.pi * SAMPLED
    for name, fb in fe.beams.items():
        rb = fb.reduce(1.0, 1000.0)
        assert rb.estimate < 1e-12
        Hd, Hr = fb.receptance(w), rb.receptance(w)
        err = np.abs(Hd - Hr).max(axis=(1, 2)) / np.abs(Hd).max(axis=(1, 2))
        assert err.max() < 1e-8, (name, err)


def test_patch_mobility_against_hsapt_point_mobility_at_low_frequency(system):
    # The clamped base at 20 Hz (its first mode is at 344 Hz: quasi-static).
    # The plane FE model with 10 mm patches differs from HSAPT's point
    # mobility by what separates the two theories, each part computed by the
    # model that has it:
    #   (a) the footprint: HSAPT's own patch-averaged mobility against its
    #       point mobility;
    #   (b) the core's in-plane stiffness, which HSAPT leaves out: the FE
    #       model with the plane core against the FE model with HSAPT's
    #       antiplane core (same mesh, same patch);
    #   (c) what remains, the plane skins against HSAPT's Euler-Bernoulli
    #       skins ((t/L)^2 ~ 1e-5) and the FE mesh error (its default mesh
    #       resolves frequencies to 1e-4; compliance under a patch, with the
    #       traction jump at the patch edges, allowed ten times that): 1e-3.
    # By the triangle inequality |FE - HSAPT_point| <= (a) + (b) + (c).
    base = system.stage("base")
    f = np.array([20.0])
    Hp = np.diag(full_fem.hsapt_port_receptance(base, f)[0])
    Ha = np.diag(full_fem.hsapt_port_receptance(base, f, patch=0.010)[0])
    nx, ns, nc = full_fem.default_mesh(base, 1000.0)
    w = 2 * np.pi * f
    Hfe = np.diag(fe_beam(base, nx=nx, ny_skin=ns, ny_core=nc).receptance(w)[0])
    Han = np.diag(fe_beam(base, nx=nx, ny_skin=ns, ny_core=nc, core="antiplane").receptance(w)[0])
    bound = np.abs(Ha - Hp) + np.abs(Hfe - Han) + 1e-3 * np.abs(Hp)
    assert np.all(np.abs(Hfe - Hp) <= bound)
    # and the footprint is not negligible: the bound is not just (c)
    assert np.all(np.abs(Ha - Hp) > 1e-3 * np.abs(Hp))


# ---------------------------------------------------------------- the system
def test_fast_path_equals_the_direct_solve(sampled):
    # Every interface power relative to itself, every dissipated power
    # relative to the input power at that frequency (the scale of the power
    # balance; a dissipated power that is a tiny fraction of P1, the raft's
    # while it moves as a rigid body, is computed by the direct solve from
    # x^H Im(K) x with x dominated by the rigid motion, where the cancellation
    # loses the digits its value lacks): 1e-8, the bound and the floor
    # of the direct solve (module docstring).
    fast, direct, ports = sampled
    for k in fast.power_w:
        assert np.max(np.abs(fast.power_w[k] / direct.power_w[k] - 1)) < 1e-8, k
        # and the second direct reference (beams' exact port mobilities coupled
        # by pfa.direct, rigid modes in closed form), the same bound
        assert np.max(np.abs(fast.power_w[k] / ports.power_w[k] - 1)) < 1e-8, k
    for k in fast.dissipated_w:
        d = np.abs(fast.dissipated_w[k] - direct.dissipated_w[k]) / direct.power_w["P1"]
        assert np.max(d) < 1e-8, k


def test_power_balance_to_round_off(fast400, sampled):
    # P_i = P_(i+1) + D_i with D_i from the springs (isolators) and from
    # (omega/2) Im(x^H K x) (beams), independent of the port powers. In the
    # reduced system it is an identity of the saddle-point solution: round-off
    # of a solve of a few hundred unknowns with condition up to ~1e5 -> 1e-10
    # of the largest input power. The direct solve: its cond(A) eps floor, 1e-8.
    assert full_fem.power_balance(fast400) < 1e-10
    assert full_fem.power_balance(sampled[1]) < 1e-8
    for i in range(1, 6):
        assert np.all(fast400.power_w[f"P{i}"] > 0)


def test_result_contract(fast400, fe):
    d = fast400.to_dict()
    assert d["method"] == "full-fem"
    assert set(d["power_w"]) == {"P1", "P2", "P3", "P4", "P5"}
    assert set(d["dissipated_w"]) == {"S1", "S2", "S3", "S4", "S5"}
    assert [s["kind"] for s in d["stages"]] == ["machines", "isolators", "beam", "isolators",
                                                "beam"]
    mesh = d["discretization"]["beams"]
    assert mesh["raft"]["nx"] == fe.beams["raft"].matrices.smesh.nx
    assert mesh["raft"]["reduced_dofs"] < mesh["raft"]["dofs"] / 20
    assert np.all(fast400.dissipated_w["S1"] == 0)


def test_mesh_convergence_of_p5_at_the_first_raft_and_base_resonances(system):
    # P5 at the first elastic resonances of the raft and of the base (HSAPT's
    # frequencies: fixed points, not the FE peaks), direct solve, on the
    # default mesh and on meshes refined 1.5 and 2 times in every direction.
    # Converging: the change from the 1.5x to the 2x mesh is smaller than
    # from the default to the 2x mesh; and the default mesh is within 1 % of
    # the finest: at a resonance of loss factor eta ~ 0.035 a frequency error
    # de/f moves P by about (2 de/f / eta)^2 on the peak and 2 (2 de/f) / eta on
    # its flanks; the default mesh's de/f ~ 1e-4 gives 0.6 %.
    from pfa.beams import beam_modes

    f = []
    for name in ("raft", "base"):
        st = system.stage(name)
        sol = beam_modes(st.beam, tuple(st.edges), 2)
        f.append(np.sqrt(sol.eigenvalues[np.asarray(sol.kinds) != "rigid"][0].real) / (2 * np.pi))
    f = np.array(f)
    # the default meshes (raft 72, base 84 along the span, 4 core layers), then
    # both beams with 1.5 and 2 times the base's 84 and 6 and 8 core layers
    p5 = [full_fem.solve(system, f, fast=False).power_w["P5"]]
    for s, nc in ((1.5, 6), (2.0, 8)):
        r = full_fem.solve(system, f, nx=int(round(s * 84)), ny_core=nc, fast=False)
        p5.append(r.power_w["P5"])
    p5 = np.array(p5)
    d_coarse = np.abs(p5[0] / p5[2] - 1)
    d_mid = np.abs(p5[1] / p5[2] - 1)
    assert np.all(d_mid < d_coarse)
    assert np.all(d_coarse < 1e-2)


def test_default_mesh_rule(system):
    raft, base = system.stage("raft"), system.stage("base")
    # Up to 1 kHz: HSAPT has 4 raft modes (599-1702 Hz) and 5 base modes
    # (344-1799 Hz) below 2 kHz. fem.solver.default_mesh for them: the free raft
    # gets the span-only nx = 12 (n + 2) = 72; the clamped base gets more than
    # 12 (n + 2) = 84, since the rule that follows the beam puts 2.2 times as
    # many elements per half-wavelength by a clamped end (fem.meshrule); one
    # element through each skin, 4 through the core.
    assert full_fem.default_mesh(raft, 1000.0) == (72, 1, 4)
    assert full_fem.default_mesh(base, 1000.0) == fem.default_mesh("q9", 5, base.beam,
                                                                   ("clamped", "clamped"))
    assert full_fem.default_mesh(base, 1000.0)[0] > 84
    # Up to 100 Hz: no mode below 200 Hz, n = 1, nx = 40, raised to two q9
    # elements per 10 mm patch over the 300 mm span: 60.
    assert full_fem.default_mesh(raft, 100.0) == (60, 1, 4)
    # A bilinear element: twice the elements of q9 (fem.solver) and four per patch.
    assert full_fem.default_mesh(raft, 100.0, element="q4") == (120, 2, 8)
    assert full_fem.default_mesh(raft, 100.0, patch=0.002) == (300, 1, 4)


@pytest.mark.slow  # the whole Fig. 5 FE comparison, 11 s: the slow tier
def test_fig5_study_quantifies_the_differences(system):
    # The comparison the report's Fig. 5 study reads, on the shipped grid's
    # range with 200 points. What is asserted are identities and the
    # explanation, not the sizes of the differences (those are reported):
    study = full_fem.fig5_study(system, np.geomspace(1.0, 1000.0, 200))
    m = study["model"]
    # identities: the base is the last stage, it dissipates what enters it
    assert np.allclose(m["band_rel"]["S5"], m["band_rel"]["P5"], rtol=0, atol=1e-9)
    assert m["power_balance"] < 1e-10
    # every P5 peak of the progressive method has an FE partner within two
    # grid steps (the grid's ratio is 1000^(1/199) = 1.035)
    step = 1000.0 ** (1 / 199)
    for p in m["p5_peaks"]["pairs"]:
        assert step ** -2 < p["frequency_ratio"] < step ** 2
    # The explanation of the raft's dissipation: HSAPT takes point loads on an
    # Euler-Bernoulli skin (the limit of a vanishing footprint), so the FE
    # model's difference from it must shrink as the patch shrinks, band by band.
    rel = study["patch"]["band_rel"]
    d3 = {p: (1 + np.asarray(m["band_rel"]["S3"])) * (1 + np.asarray(rel[p]["S3"])) - 1
          for p in rel}
    assert np.all(np.abs(d3["0.005"]) < np.abs(d3["0.01"]))
    assert np.all(np.abs(d3["0.01"]) < np.abs(d3["0.02"]))
    for key in ("antiplane_core", "plane_strain"):
        assert set(study[key]["band_rel"]) == set(m["band_rel"])


def test_docstring_examples():
    import doctest

    import fem.ports

    result = doctest.testmod(fem.ports)
    assert result.attempted > 0 and result.failed == 0


def test_reduction_error_is_quadratic_in_the_residual(fe):
    # DERIVATION 8.3: for the Galerkin projection of the complex symmetric A,
    # H - H_r = rho^T A^-1 rho exactly, rho = R^T - A V Y. Checked on a
    # deliberately poor model (built for 1-2 Hz only: expansion at 1, 1.41 and
    # 2 Hz), where H - H_r is large at 450 Hz: the identity to 1e-6 of
    # |H - H_r| (the floor 1e-9 of the direct solves over a difference of at
    # least 1e-3 of H).
    fb = fe.beams["raft"]
    rb = fb.reduce(1.0, 2.0, tol=1.0)
    w = 2 * np.pi * 450.0
    A = fb.dynamic_stiffness(w)
    B = fb.rows.T.toarray().astype(complex)
    Y = np.linalg.solve(rb.K - w ** 2 * rb.M, rb.rows.T)
    rho = B - A @ (rb.V @ Y)
    dH = fb.receptance(w)[0] - rb.rows @ Y
    identity = rho.T @ fb.solve(w, rho)
    assert np.abs(dH).max() > 1e-3 * np.abs(rb.rows @ Y).max()   # a poor model indeed
    assert np.abs(dH - identity).max() < 1e-6 * np.abs(dH).max()


def test_reduced_beam_is_passive_and_exact_on_rigid_motion(fe):
    # Im Kr = V^T Im(K) V is positive semidefinite (the core's loss): its
    # eigenvalues above -1e-12 of the largest (round-off of the projection);
    # the rigid rows and columns are exactly zero; Mr is the identity to 1e-12
    # (V is M-orthonormal by two passes of Gram-Schmidt).
    rb = fe.beams["raft"].reduce(1.0, 1000.0)
    ev = np.linalg.eigvalsh(0.5 * (rb.K.imag + rb.K.imag.T))
    assert ev.min() > -1e-12 * ev.max()
    assert rb.n_rigid == 3 and np.all(rb.K[:3] == 0) and np.all(rb.K[:, :3] == 0)
    assert np.abs(rb.M - np.eye(rb.n_dofs)).max() < 1e-12


def test_any_system_asymmetric_raft_and_clipped_patch(system):
    # Nothing in the solver is specific to Section 4: the raft replaced by the
    # asymmetric beam of cases/asymmetric_beam.toml (aluminium over
    # glass-epoxy, lossy skin, foam core; 0.5 m long, the ports where they
    # were), the base's outer lower isolator moved to 2 mm from the clamped
    # end so that its patch is clipped to 7 mm. The same identities hold:
    # fast = direct to 1e-8 (as above), the balance to 1e-10 (reduced) and
    # 1e-8 (direct).
    #
    # The direct reference here is solve_port_direct (each beam's port
    # receptance with its rigid modes in closed form, coupled by pfa.direct).
    # The saddle-point direct solve was the reference first and differed by
    # 5e-8 at 3 Hz: it factors this longer, stiffer-skinned floating raft's
    # nearly singular block with the rest and loses digits there; the two
    # direct solves differ by as much (asserted below, 1e-6), while the fast
    # path, whose rigid block is exact, agrees with the port-direct one.
    import dataclasses

    from cases.loader import CASES_DIR, load_case
    from cases.systems import Ports

    asym = load_case(CASES_DIR / "asymmetric_beam.toml").beams["asymmetric"]
    raft = system.stage("raft").with_beam(asym)
    base = system.stage("base")
    base = dataclasses.replace(base, inputs=Ports("top", (0.002, 0.150, 0.225)))
    raft = dataclasses.replace(raft, outputs=Ports("bottom", (0.002, 0.150, 0.225)))
    s = system.replace_stage("raft", raft).replace_stage("base", base)
    f = np.array([3.0, 80.0, 700.0])
    fe = full_fem.build(s, 1000.0)
    # the clipped patch carries the whole force (over all unknowns; the part on
    # the clamped end's nodes goes straight into the support)
    from fem.ports import patch_rows

    fb = fe.beams["base"]
    full = patch_rows(fb.matrices, "top", base.inputs.x, fb.patch).toarray()
    assert np.allclose(full.sum(axis=1), -1.0, atol=1e-13, rtol=0)
    assert np.allclose(full @ fb.matrices.basis.doflocs[0], [-0.0035, -0.150, -0.225],
                       atol=1e-13, rtol=0)   # the clipped patch's centre is 3.5 mm
    fast = full_fem.solve(s, f, fe=fe)
    direct = full_fem.solve_port_direct(s, f, fe=fe)
    saddle = full_fem.solve(s, f, fe=fe, fast=False)
    for k in fast.power_w:
        assert np.max(np.abs(fast.power_w[k] / direct.power_w[k] - 1)) < 1e-8, k
        assert np.max(np.abs(saddle.power_w[k] / direct.power_w[k] - 1)) < 1e-6, k
    assert full_fem.power_balance(fast) < 1e-10
    assert full_fem.power_balance(saddle) < 1e-8


def test_the_backward_error_at_an_elastic_models_own_resonance_is_its_limit():
    """An undamped reduced model's natural frequencies are candidates of the greedy
    search; where ``lam - omega^2`` rounds to exactly 0 the error must be its limit there
    (the mode's backward error as an eigenpair), not inf: inf made an elastic beam's FE
    system fail on one CPU and pass on another, by lam's last bits. An exact model (V the
    whole space) has a round-off error at, beside and away from its resonance."""
    from fem.reduction import _backward_errors

    rng = np.random.default_rng(7)
    k = np.array([0.0, 3.7e4, 2.9e6, 6.1e7])       # a rigid mode, three elastic ones
    K, M, B = np.diag(k), np.eye(4), rng.standard_normal((4, 2))
    X = np.eye(4, dtype=complex)                     # the exact model's modes, X^T M X = I
    phi = (B.T @ X)                                  # (P, k): the modes at the ports
    T = np.linalg.qr(np.hstack([B, K, M]), mode="r").astype(complex)
    Tv = np.eye(4, dtype=complex)
    w2 = np.array([k[2], k[2] * (1 + 1e-9), 0.5 * k[2], k[3]])
    assert np.any(k[None, :] - w2[:, None] == 0.0)   # the exact resonance is hit
    res = _backward_errors(k.astype(complex), X, phi, w2, T, Tv, float(k.max()), 1.0,
                           float(np.linalg.norm(B)))
    assert np.all(np.isfinite(res)) and res.max() < 1e-14, res
    # a model missing a mode: the error at the resonance it misplaces is large, not none
    res_poor = _backward_errors(np.array([0.0, 3.7e4, 2.5e6, 6.1e7], complex), X, phi,
                                np.array([2.5e6]), T, Tv, float(k.max()), 1.0,
                                float(np.linalg.norm(B)))
    assert res_poor[0] > 1e-3
