"""Beam mobilities by modal superposition: reciprocity, completeness, rigid-body limit;
beams solved side by side in forked processes."""

import os

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from cases.systems import BeamStage, Ports
from pfa import beam_mobility, beam_modes

from _pfa_common import section4

OMEGA = 2 * np.pi * np.array([3.0, 150.0, 598.0, 2000.0, 7000.0])


@pytest.mark.parametrize("name", ["raft", "base"])
def test_beam_mobility_is_reciprocal(name):
    """A12 = A21^T, A11 and A22 symmetric (unconjugated), with complex modes."""
    stage = section4().stage(name)
    if stage.outputs is None:   # give the base outputs too, on the other skin
        stage = BeamStage(stage.name, stage.beam, stage.edges, stage.inputs,
                          Ports("bottom", (0.04, 0.11, 0.29)))
    A = beam_mobility(stage, 30, OMEGA)
    scale = np.abs(A.full()).max(axis=(1, 2))[:, None, None]
    assert np.max(np.abs(A.A12 - np.swapaxes(A.A21, 1, 2)) / scale) < 1e-14
    assert np.max(np.abs(A.A11 - np.swapaxes(A.A11, 1, 2)) / scale) < 1e-14
    assert np.max(np.abs(A.A22 - np.swapaxes(A.A22, 1, 2)) / scale) < 1e-14
    # and the modes are complex: the test is not one of real symmetric matrices
    sol = beam_modes(stage.beam, stage.edges, 30)
    assert np.max(np.abs(sol.eigenvalues.imag)) > 1e-3 * np.max(np.abs(sol.eigenvalues.real))


@pytest.mark.parametrize("name", ["raft", "base"])
def test_modal_sum_over_every_mode_is_the_discrete_receptance(name):
    """With all modes of a coarse mesh, i w sum x x^T/(lambda - w^2) at the ports
    equals i w R (K - w^2 M)^-1 R^T of the same mesh: the normalisation, the
    rigid modes and the unconjugated transpose are right."""
    stage = section4().stage(name)
    elements, degree = 3, 5
    sol = beam_modes(stage.beam, stage.edges, 1, elements, degree)
    mesh = sol.mesh
    free = np.setdiff1d(np.arange(mesh.n_dofs), mesh.fixed_dofs(*stage.edges))
    n_mass = free.size - np.isin(free, mesh.field_dofs("tau")).sum()
    n_rigid = sol.kinds.count("rigid")
    n = n_mass - n_rigid
    sol = beam_modes(stage.beam, stage.edges, n, elements, degree)
    assert sol.n_modes == n_mass
    omega = OMEGA[OMEGA < 2 * np.pi * 2500]       # below the thickness cluster
    A = beam_mobility(stage, n, omega, elements=elements, degree=degree).full()
    K, M = mesh.assemble(sol.section)
    K, M = K.tocsr()[free][:, free], M.tocsr()[free][:, free]
    x = np.concatenate([stage.inputs.x, stage.outputs.x if stage.outputs else []])
    fields = [stage.inputs.field] * len(stage.inputs) + \
             ([stage.outputs.field] * len(stage.outputs) if stage.outputs else [])
    R = np.vstack([mesh.interpolation(f, [xi]).toarray()[:, free] for f, xi in zip(fields, x)])
    for k, w in enumerate(omega):
        # equilibrated (the unknowns mix m, rad and Pa): D (K - w^2 M) D
        Dw = (K - w ** 2 * M).tocsc().astype(complex)
        d = 1 / np.sqrt(np.abs(Dw.diagonal()))
        S = sp.diags(d)
        G = d[:, None] * spla.splu((S @ Dw @ S).tocsc()).solve(d[:, None] * R.T.astype(complex))
        Y = 1j * w * R @ G
        # 1e-8: the thickness modes (skins against each other on the core,
        # 5.26 kHz) come in clusters with relative eigenvalue gaps near 1e-6,
        # and the computed modes of a cluster are M-orthogonal only to ~1e-7;
        # below the cluster that shows at the 1e-10..1e-9 level (observed: raft
        # 1.3e-10 up to 600 Hz, 2.7e-9 at 2 kHz, 1.2e-8 at 7 kHz; base < 1e-11)
        assert np.max(np.abs(A[k] - Y)) < 1e-8 * np.max(np.abs(Y))


def test_free_raft_tends_to_a_rigid_body_at_low_frequency():
    """i w A -> 1/m + (x_a - L/2)(x_b - L/2)/J as w -> 0, with m the raft's
    mass and J = m L^2/12 + L J_section its pitch inertia about mid-span (the
    section's rotary inertia of the HSAPT kinematics: skin mid-lines and a core
    moving linearly through its depth, about the mass centre z0)."""
    stage = section4().stage("raft")
    beam = stage.beam
    b, L = beam.width, beam.length
    dt, c, db = beam.top.thickness, beam.core.thickness, beam.bottom.thickness
    mt, mb = beam.top.material.rho * b * dt, beam.bottom.material.rho * b * db
    rho_c = beam.core.material.rho
    zt, zb = dt / 2, dt + c + db / 2
    z0 = (mt * zt + rho_c * b * c * (dt + c / 2) + mb * zb) / beam.mass_per_length
    core = rho_c * b * ((dt + c - z0) ** 3 - (dt - z0) ** 3) / 3
    J = beam.mass * L ** 2 / 12 + L * (mt * (zt - z0) ** 2 + mb * (zb - z0) ** 2 + core)
    w = np.array([2 * np.pi * 1e-3])
    A = beam_mobility(stage, 20, w).full()[0] * 1j * w[0]
    x = np.concatenate([stage.inputs.x, stage.outputs.x]) - L / 2
    rigid = 1 / beam.mass + np.outer(x, x) / J
    assert np.max(np.abs(A - rigid)) < 1e-9 * np.max(np.abs(rigid))


def test_beam_modes_is_solved_once_however_it_is_called():
    from pfa.beams import _beam_modes

    stage = section4().stage("raft")
    _beam_modes.cache_clear()
    a = beam_modes(stage.beam, stage.edges, 3)
    b = beam_modes(stage.beam, list(stage.edges), 3, None, None)
    assert a is b and _beam_modes.cache_info().misses == 1


# ------------------------------------------------------ beams solved side by side
def test_beams_solved_side_by_side_are_those_solved_one_after_the_other():
    """``solve_beams(jobs=2)`` (the second beam in a forked child) gives beam_modes the
    same arrays, bit for bit, as solving both here."""
    from pfa.beams import _beam_modes, solve_beams

    system = section4()
    stages = [system.stage("raft"), system.stage("base")]
    requests = [(s.beam, s.edges, 12) for s in stages]
    _beam_modes.cache_clear()
    serial = [beam_modes(*r) for r in requests]
    _beam_modes.cache_clear()
    import pfa.beams
    pfa.beams._SOLVED.clear()
    solve_beams(requests, jobs=2)
    assert len(pfa.beams._READY) == 1  # the child's share, waiting for beam_modes
    forked = [beam_modes(*r) for r in requests]
    assert not pfa.beams._READY
    for a, b in zip(serial, forked):
        assert a is not b
        assert np.array_equal(a.eigenvalues, b.eigenvalues)
        assert np.array_equal(a.vectors, b.vectors)


def test_a_childs_warnings_come_back_and_its_failure_is_met_here(monkeypatch):
    """The child's share really is solved in the child (another pid), its warnings are
    issued again here, and a request the child fails on is solved, and fails, here."""
    import warnings

    import pfa.beams

    def fake(beam, edges, n, elements=None, degree=None):
        if beam.startswith("bad"):
            raise ValueError("no such beam")
        warnings.warn(f"a warning about {beam}", UserWarning)
        return (beam, os.getpid())

    monkeypatch.setattr(pfa.beams, "solve", fake)
    pfa.beams._beam_modes.cache_clear()
    tag = f"{os.getpid()}-{id(fake)}"
    here, there, bad = f"here-{tag}", f"there-{tag}", f"bad-{tag}"
    edges = ("free", "free")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pfa.beams.solve_beams([(here, edges, 3), (there, edges, 3)], jobs=2)
    assert sorted(str(w.message) for w in caught) == [f"a warning about {here}",
                                                      f"a warning about {there}"]
    assert pfa.beams.beam_modes(here, edges, 3) == (here, os.getpid())
    name, pid = pfa.beams.beam_modes(there, edges, 3)
    assert name == there and pid != os.getpid()
    with pytest.warns(UserWarning, match="a warning about ok-"):
        pfa.beams.solve_beams([(f"ok-{tag}", edges, 3), (bad, edges, 3)], jobs=2)
    assert not pfa.beams._READY   # the child failed: it sent nothing
    with pytest.raises(ValueError, match="no such beam"):
        pfa.beams.beam_modes(bad, edges, 3)
    pfa.beams._beam_modes.cache_clear()
