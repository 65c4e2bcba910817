"""What the power-flow solvers promise for every chain a user may build, as properties.

Chains are drawn by :func:`strategies.chains`: 1-4 machines, each on 1-2
mounts, on isolators with random K, M and eta, on a generated beam with its
ports anywhere on either skin; then nothing, isolators on a second beam, or
isolators on rigid ground; every edge pair. On each:

* the progressive recursion equals the direct coupled solve to 1e-9;
* reciprocity: every stage's full mobility is symmetric, and so is the
  chain's input mobility between the excitation points;
* power balance ``P_i = P_(i+1) + D_i`` where D is computed independently
  (machines: zero; isolators: from their springs' stretch);
* passivity ``P_i >= P_(i+1) >= 0``;

and, with the beams made rigid, the closed form of rigid machines on
isolators on a rigid body (a lumped mass-spring system solved directly).
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from hsapt.solver import _elastic_twin
from pfa import chain_mobilities, direct, power_flow, progressive
from pfa.beams import beam_mobility, beam_modes
from sandwich.model import Beam, Layer, Material
from sandwich.systems import (BeamStage, Excitation, FrequencyGrid, IsolatorSet, MachineSet, Ports,
                              System)

from strategies import beams, budget, chains, describe

F = np.geomspace(1.0, 2000.0, 40)


def rel(a, b):
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def _example_chain():
    """Found by the property: a lossy-core beam (eta 0.25) on 6-16 modes, the band
    to 2 kHz far past its 6th mode (151 Hz): P_3 < 0, P_4 > P_3."""
    al = Material("aluminium", 70e9, 0.33, 2700.0)
    core = Material("core", 5e6, 0.0, 30.0, G=2.5e6, eta=0.25)
    beam = Beam("found", 2.0, 0.03, Layer(al, 0.00390625), Layer(core, 0.03125),
                Layer(al, 0.00390625))
    ms = MachineSet("machines", (10.0,), (0.1,), ((0.0,),))
    stages = (ms, IsolatorSet("upper", 1, 1e4, 0.5, 0.05),
              BeamStage("raft", beam, ("free", "free"), Ports("top", (0.7,))))
    return System("found", stages, Excitation((1.0,)), FrequencyGrid(1.0, 2000.0, 40), n_modes=6)


def _reactive_chain():
    """Found by the nightly profile: an elastic beam under a 12.75 kg machine on a soft
    isolator. Above the isolation frequency the power in is 1.5e7 times below the
    apparent power at the machine (1.35 kHz); P_2 came out 1.3e-9 of P_1 above P_1
    (8.8e-17 of the apparent power: round-off), where the passivity check allowed
    1e-9 of P_1."""
    al = Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208)
    core = Material("core", 5e6, 0.125, 30.0, G=694444.4444444444)
    beam = Beam("generated", 0.203125, 0.03125, Layer(al, 0.00390625), Layer(core, 0.003),
                Layer(al, 0.00390625))
    stages = (MachineSet("machines", (12.75,), (0.19921875,), ((0.0,),), (0.0,)),
              IsolatorSet("upper", 1, 1000.0, 0.125, 0.03125),
              BeamStage("raft", beam, ("free", "free"), Ports("top", (0.0,))))
    return System("generated", stages, Excitation((1 + 1j,)), FrequencyGrid(1.0, 2000.0, 40),
                  n_modes=6)


def _clamped_port_chain():
    """Found by the nightly profile: every port of the raft at its clamped end, so that
    no power passes into it, and the apparent power there, by which the checks divided,
    is 0 too (0 / 0); and a force of 1.8e-132 N."""
    al = Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208)
    core = Material("core", 5e6, 0.0, 30.0, G=2.5e6)
    beam = Beam("generated", 1.0, 0.0625, Layer(al, 0.00390625), Layer(core, 0.03125),
                Layer(al, 0.00390625))
    stages = (MachineSet("machines", (1.0,), (0.015625,), ((0.0, 0.0),), (0.0,)),
              IsolatorSet("upper", 2, 1000.0, 1.0, 0.25),
              BeamStage("raft", beam, ("clamped", "free"), Ports("top", (0.0, 0.0)),
                        Ports("top", (0.0,))),
              IsolatorSet("lower", 1, 1000.0, 1.0, 0.25),
              BeamStage("base", beam, ("free", "free"), Ports("top", (0.0,))))
    return System("generated", stages, Excitation((1.8338362625599033e-132j,)),
                  FrequencyGrid(1.0, 2000.0, 40), n_modes=6)


def _real_modes(beam: Beam) -> bool:
    """Every layer of the beam has the same loss factor (or none): ``K = (1 + i eta)
    K_R``, so its modes are the elastic ones and its eigenvalues ``(1 + i eta)
    lambda``."""
    return len({layer.material.eta for layer in beam.layers}) == 1


def _complex_mode_raft(eta_skin: float = 0.002) -> Beam:
    al = Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208)
    core = Material("core", 5e6, 0.0, 30.0, G=2.5e6)
    return Beam("generated", 0.25, 0.0625, Layer(al, 0.00390625), Layer(core, 0.03125),
                Layer(dataclasses.replace(al, eta=eta_skin), 0.00390625))


def _complex_mode_chain(n_modes: int = 6):
    """Found by the nightly profile: a 0.25 m free-free raft, its bottom skin lossy (eta
    0.002) on an elastic core, at the end of a machine on a lossy isolator. Its 6-mode
    modal mobility took in negative power below its first mode: P_3 = -2.5e-13 W at
    1 Hz, where 60 modes give +3.29e-12 W and the full model +3.36e-12 W."""
    stages = (MachineSet("machines", (1.0,), (0.015625,), ((0.0,),), (0.0,)),
              IsolatorSet("upper", 1, 1000.0, 1.0, 0.25),
              BeamStage("raft", _complex_mode_raft(), ("free", "free"), Ports("top", (0.0,))))
    return System("generated", stages, Excitation((1.0,)), FrequencyGrid(1.0, 2000.0, 40),
                  n_modes=n_modes)


@settings(deadline=None, max_examples=budget(6))
@given(chain=chains(isolator_eta_min=0.01))
@example(chain=(_example_chain(), "beam"))
@example(chain=(_reactive_chain(), "beam"))
@example(chain=(_clamped_port_chain(), "beam-beam"))
@example(chain=(_complex_mode_chain(), "beam"))
def test_generated_chains_are_consistent_reciprocal_balanced_and_passive(chain):
    """Progressive == direct (every power to 1e-9 of the apparent power
    ``|F| |V| / 2`` at its ports, a power's round-off scale; every port force and
    velocity to 1e-9); every stage's mobility and the chain's input mobility
    symmetric; ``P_i = P_(i+1) + D_i`` for machines and isolators; and
    ``P_i >= P_(i+1) >= 0`` (to 1e-9 of the same apparent powers:
    ``_reactive_chain``) at every frequency where every beam has real modes (its
    layers share one loss factor), with no passivity warning.
    With complex modes the truncated modal mobility need not be passive (each
    term's real part is indefinite, and the omitted modes make up for it only
    when there are enough of them): the property found P_3 < 0 at 196 Hz on a
    beam whose 6th mode is at 151 Hz (``_example_chain``; and see
    ``test_truncated_lossy_mobility_is_passive_only_below_its_modes``), and at
    1 Hz on a raft of a lossy skin on an elastic core (``_complex_mode_chain``,
    ``test_complex_modes_converge_slowly_in_the_dissipated_power``).
    The isolators are lossy (eta >= 0.01) so that there is power to compare."""
    system, shape = chain
    why = f"{shape}: " + "; ".join(describe(s.beam) for s in system.stages
                                   if isinstance(s, BeamStage))
    p = power_flow(system, F, method="progressive")
    d = power_flow(system, F, method="direct")
    n = system.n_stages
    P1 = p.P(1)
    assert np.all(P1 > 0), why
    # progressive == direct, powers and every port force and velocity. A power is
    # the real part of F^* V / 2, so its round-off is relative to the apparent power
    # sum |F| |V| / 2 at the same ports, not to the power itself: above the
    # resonances the reactive part dominates by decades (a generated chain had
    # P1 / apparent = 1e-7 at its tail, where the two methods' P1 differ by 1e-9 of
    # P1 and 1e-16 of the apparent power). Without dividing by it: a port at a clamped
    # end does not move, and there both powers and the apparent power are 0
    # (_clamped_port_chain).
    S = [0.5 * np.sum(np.abs(f) * np.abs(v), axis=1)
         for f, v in zip(p.response.f_in, p.response.v_in)] + [np.zeros(F.size)]
    for i in range(n):
        k = f"P{i + 1}"
        assert np.all(np.abs(p.power_w[k] - d.power_w[k]) <= 1e-9 * S[i]), (why, k)
    for a, b in zip(p.response.f_in + p.response.v_in, d.response.f_in + d.response.v_in):
        if a.size:
            assert rel(a, b) < 1e-9, why
    # reciprocity: each stage, and the chain's input mobility between the excitation points
    omega = 2 * np.pi * F
    blocks = chain_mobilities(system, omega)
    for b in blocks:
        A = b.full()
        assert np.max(np.abs(A - np.swapaxes(A, 1, 2))) <= 1e-12 * np.max(np.abs(A)), why
    m = system.stages[0].n_inputs
    Y = np.stack([progressive(blocks, np.eye(m)[j]).v_in[0] for j in range(m)], axis=2)
    assert np.max(np.abs(Y - np.swapaxes(Y, 1, 2))) <= 1e-9 * np.max(np.abs(Y)), why
    # power balance where D is independent of the powers
    P = [p.P(i) for i in range(1, n + 1)] + [np.zeros(F.size)]
    for i, s in enumerate(system.stages):
        if isinstance(s, (MachineSet, IsolatorSet)):
            D = p.dissipated(f"S{i + 1}")
            # on the scale of the apparent powers in and out (as above)
            assert np.all(np.abs(P[i] - P[i + 1] - D) <= 1e-9 * (S[i] + S[i + 1])), (why, i)
            assert np.all(D >= -1e-12 * P1), (why, i)
        if isinstance(s, MachineSet):
            assert np.all(p.dissipated(f"S{i + 1}") == 0.0)
    # passivity, to 1e-9 of the apparent powers (far above an isolator's resonance the
    # power in is decades below them, and so is its round-off: _reactive_chain, 1.5e7),
    # of the modal model at every frequency where every beam's layers share one loss factor:
    # real modes, each term of the modal sum positive real. With complex modes (the
    # layers' loss factors differ) only to the modal sum's truncation error, which
    # nothing here bounds: with 6 modes a raft of a lossy skin on an elastic core took in
    # negative power at 1 Hz (_complex_mode_chain), and a lossy core's raft above its
    # retained modes (_example_chain). (The full model, passive by construction, is not
    # asked here: its port powers carry the round-off of a solve with K - omega^2 M,
    # amplified by its condition, which the ports' apparent power does not bound:
    # -5.75e-14 W into an elastic free-free raft of 0.2 mm skins at 1.48 Hz, 2.0e-9 of
    # its ports' apparent power.)
    if all(_real_modes(s.beam) for s in system.stages if isinstance(s, BeamStage)):
        for i in range(n):
            assert np.all(P[i + 1] <= P[i] + 1e-9 * (S[i] + S[i + 1])), (why, i + 1)
            assert np.all(P[i + 1] >= -1e-9 * S[i + 1]), (why, i + 1)
        assert p.passivity_warnings() == d.passivity_warnings() == [], why


def test_truncated_lossy_mobility_is_passive_only_below_its_modes():
    """The beam of ``_example_chain``: its truncated 4-port mobility has a
    Hermitian part with a negative eigenvalue (it would deliver power) just
    below its 16th mode and above; with 40 modes, none up to 2 kHz; and passive
    below half the highest retained mode in every case."""
    beam = _example_chain().stages[2].beam
    f = np.geomspace(1.0, 2000.0, 400)
    for n, active in ((6, True), (16, True), (40, False)):
        stage = BeamStage("b", beam, ("free", "free"), Ports("top", (0.0, 0.7, 1.3, 2.0)))
        A = beam_mobility(stage, n, 2 * np.pi * f).A11
        H = 0.5 * (A + np.conj(np.swapaxes(A, 1, 2)))
        ev = np.linalg.eigvalsh(H)[:, 0] / np.abs(A).max(axis=(1, 2))
        f_top = float(beam_modes(beam, ("free", "free"), n).frequency_hz[-1])
        assert bool(np.any(ev < -1e-3)) == active, n
        assert np.all(ev[f <= 0.5 * f_top] > -1e-12), n


def test_complex_modes_converge_slowly_in_the_dissipated_power():
    """The raft of ``_complex_mode_chain`` (a lossy skin on an elastic core: complex
    modes), alone at the end of the chain: the power it takes in at 1 Hz, far below its
    first mode, is what it dissipates. The full model gives 3.36e-12 W; 6 and 12 modes
    get its sign wrong, 24 modes come within 20 %, 60 within 3 %. The same raft with
    one loss factor in every layer (real modes) is passive with 6 modes at every
    frequency."""
    f = np.geomspace(1.0, 2000.0, 40)
    full = power_flow(_complex_mode_chain(), f, method="full").P(3)
    assert full[0] == pytest.approx(3.36e-12, rel=0.01) and np.all(full > 0)
    for n, low, high in ((6, -np.inf, 0.0), (12, -np.inf, 0.0), (24, 0.8, 1.2),
                         (60, 0.97, 1.03)):
        P3 = power_flow(_complex_mode_chain(n), f, method="progressive").P(3)
        assert low < P3[0] / full[0] < high, n
    # and the result says so, in words, where it is not passive (pfa.power.PowerResult)
    warned = power_flow(_complex_mode_chain(6), f, method="progressive").passivity_warnings()
    assert len(warned) == 1 and warned[0].startswith("S3 (raft) gives out more power")
    assert "truncated at 6 modes" in warned[0] and "--method full" in warned[0]
    assert power_flow(_complex_mode_chain(60), f, method="progressive").passivity_warnings() == []
    proportional = _complex_mode_chain()
    raft = proportional.stages[2]
    beam = raft.beam
    same = beam.with_layer("top", material=dataclasses.replace(beam.top.material, eta=0.002))
    same = same.with_layer("core", material=dataclasses.replace(beam.core.material, eta=0.002))
    assert _real_modes(same) and not _real_modes(beam)
    chain = dataclasses.replace(proportional,
                                stages=proportional.stages[:2] + (raft.with_beam(same),))
    p = power_flow(chain, f, method="progressive")
    S3 = 0.5 * np.sum(np.abs(p.response.f_in[2]) * np.abs(p.response.v_in[2]), axis=1)
    assert np.all(p.P(3) >= -1e-9 * S3) and np.all(p.P(3) > 0)
    assert p.passivity_warnings() == []


# --------------------------------------------------------------- rigid beams
def stiffened(beam: Beam, factor: float) -> Beam:
    """The beam with every modulus times ``factor`` (frequencies times its root)."""
    for which in ("top", "core", "bottom"):
        mat = getattr(beam, which).material
        beam = beam.with_layer(which, material=mat.scaled(E=factor, G=factor))
    return beam


def rigid_body(beam: Beam):
    """Mass and pitch inertia about the centre of mass of the beam as a rigid
    body, with HSAPT's kinematics of a rotation: the skins (Euler-Bernoulli:
    no rotary inertia of their own, a relative 12 (t/L)^2 < 1e-3 here) move
    axially by their distance from the mass centroid, the core linearly through
    its depth."""
    b, L = beam.width, beam.length
    t, c, s = beam.bottom, beam.core, beam.top
    z_b = 0.5 * t.thickness
    z_c0, z_c1 = t.thickness, t.thickness + c.thickness
    z_t = z_c1 + 0.5 * s.thickness
    mu = [t.material.rho * t.thickness, c.material.rho * c.thickness, s.material.rho * s.thickness]
    zbar = (mu[0] * z_b + mu[1] * 0.5 * (z_c0 + z_c1) + mu[2] * z_t) / sum(mu)
    core = c.material.rho * ((z_c1 - zbar) ** 3 - (z_c0 - zbar) ** 3) / 3.0
    jz = mu[0] * (z_b - zbar) ** 2 + core + mu[2] * (z_t - zbar) ** 2
    m = beam.mass
    return m, m * L ** 2 / 12.0 + b * L * jz


def lumped_closed_form(system, omega):
    """Port velocities of machines on isolators on a rigid free body, grounded
    through isolators or floating: ``(K* - omega^2 M) x = F`` on the lumped
    coordinates (machine heave and pitch, isolator masses, body heave and
    pitch). Returns the machines' input velocities (F, n_machines)."""
    ms, up, beam_stage = system.stages[:3]
    lower = system.stages[3] if len(system.stages) > 3 else None
    nm = ms.n_machines
    mb, Jb = rigid_body(beam_stage.beam)
    xc = 0.5 * beam_stage.beam.length
    n_up, n_low = up.count, 0 if lower is None else lower.count
    N = 2 * nm + n_up + n_low + 2
    ib = 2 * nm + n_up + n_low            # body heave, pitch
    Mm = np.zeros(N)
    for k in range(nm):
        Mm[2 * k], Mm[2 * k + 1] = ms.masses[k], ms.inertias[k]
    Mm[2 * nm:2 * nm + n_up] = up.mass
    if lower is not None:
        Mm[2 * nm + n_up:ib] = lower.mass
    Mm[ib], Mm[ib + 1] = mb, Jb
    K = np.zeros((N, N), dtype=complex)

    def spring(a, b, k):     # a, b: coefficient vectors of the two ends' displacements
        d = a - b
        K[:] += k * np.outer(d, d)

    def point(index, offset):
        v = np.zeros(N)
        v[index], v[index + 1] = 1.0, offset
        return v

    mounts = [(k, s) for k in range(ms.n_machines) for s in ms.mount_offsets[k]]
    for l, ((k, s), x) in enumerate(zip(mounts, beam_stage.inputs.x)):
        mass = np.eye(N)[2 * nm + l]
        spring(point(2 * k, s), mass, 2 * up.stiffness_complex)
        spring(mass, point(ib, x - xc), 2 * up.stiffness_complex)
    if lower is not None:
        for l, x in enumerate(beam_stage.outputs.x):
            mass = np.eye(N)[2 * nm + n_up + l]
            spring(point(ib, x - xc), mass, 2 * lower.stiffness_complex)
            spring(mass, np.zeros(N), 2 * lower.stiffness_complex)
    f = np.zeros(N, dtype=complex)
    v = np.empty((omega.size, nm), dtype=complex)
    for k in range(nm):
        f[2 * k] = system.excitation.forces[k]
        f[2 * k + 1] = system.excitation.forces[k] * ms.force_offsets[k]
    for i, w in enumerate(omega):
        x = np.linalg.solve(K - w ** 2 * np.diag(Mm), f)
        v[i] = 1j * w * np.array([x[2 * k] + ms.force_offsets[k] * x[2 * k + 1]
                                  for k in range(nm)])
    return v


@settings(deadline=None, max_examples=budget(5))
@given(chain=chains(beam_strategy=beams(L_min=0.1, L_max=1.0, lossy=False), edges=("free", "free"),
                    shapes=("beam", "beam-ground"), n_modes=(4, 8), isolator_eta_min=0.02))
def test_with_rigid_beams_the_chain_is_masses_on_springs(chain):
    """The beam of the chain made rigid: every modulus multiplied by a factor
    ``s`` (the same modes, eigenvalues times s) until (a) the isolators'
    stiffness is at most 1e-5 of the beam's first modal stiffness
    ``m_b omega_1^2``, and the band stops at ``f_1 / 100``. The power flow is
    then that of the lumped system of rigid machines on isolators on a rigid
    free body (the beam's mass and pitch inertia), floating or on rigid
    ground. What the beam's elasticity leaves: its compliance in series with
    the isolators, a relative stiffness change eps <= 1e-5 that moves a
    resonance by eps / 2 and the response near it by about eps / eta_iso
    (isolator loss factors >= 0.02: 5e-4); the residual flexibility of the
    elastic modes, ``(f / f_1)^2 <= 1e-4``; so the velocities and powers agree
    within 2e-3. (Found: an undamped chain (every eta 0) has no power to
    compare, and a stiff isolator on a light beam moves the resonance by more
    than the band of an undamped peak: hence the two conditions.)"""
    system, shape = chain
    stage = system.stages[2]
    sol = beam_modes(stage.beam, stage.edges, 1)
    w1 = 2 * math.pi * float(sol.frequency_hz[sol.elastic[0]])
    k_iso = sum(s.stiffness * s.count for s in system.stages if isinstance(s, IsolatorSet))
    factor = max(1e4, 1e5 * k_iso / (stage.beam.mass * w1 ** 2))
    stages = list(system.stages)
    stages[2] = stage.with_beam(stiffened(stage.beam, factor))
    system = type(system)(system.name, tuple(stages), system.excitation, system.frequency,
                          system.n_modes)
    f1 = math.sqrt(factor) * w1 / (2 * math.pi)
    f = np.geomspace(0.5, min(2000.0, f1 / 100.0), 30)
    r = power_flow(system, f, method="progressive")
    v = lumped_closed_form(system, 2 * np.pi * f)
    forces = np.asarray(system.excitation.forces)
    P1 = 0.5 * np.real(np.conj(forces)[None, :] * v).sum(axis=1)
    why = (shape, describe(stages[2].beam), f1)
    assert rel(r.response.v_in[0], v) < 2e-3, why
    assert rel(r.P(1), P1) < 2e-3, why
