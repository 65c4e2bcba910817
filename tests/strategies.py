"""Hypothesis strategies shared by the property tests: every beam a user may bring.

The ranges are those of issue 9: skins 0.2-5 mm of steel, aluminium,
glass-epoxy, CFRP or glass-ceramic, top and bottom drawn independently; cores
3-60 mm with E 5-500 MPa, an independent G, nu, rho 30-300 kg/m^3 and
eta 0-0.5; lengths 0.1-2 m; every pair of edge conditions (asymmetric ones
included); 1-40 modes. Strategies take narrower bounds where a property can
only afford part of the range (the caller says why).
"""

from __future__ import annotations

from hypothesis import strategies as st

from sandwich.model import EDGE_CONDITIONS, Beam, Layer, Material

#: Skin materials: (E [Pa], nu, rho [kg/m^3]) of typical grades.
SKIN_MATERIALS = {
    "steel": (205e9, 0.30, 7850.0),
    "aluminium": (70e9, 0.33, 2700.0),
    "glass_epoxy": (25e9, 0.28, 1900.0),
    "cfrp": (120e9, 0.30, 1600.0),
    "glass_ceramic": (36e9, 0.30, 4400.0),
}

EDGE_PAIRS = [(a, b) for a in EDGE_CONDITIONS for b in EDGE_CONDITIONS]

#: Rigid-body modes each pair of edges admits (axial, translation, rotation):
#: free-free all three; one end simply supported and the other free: axial and
#: the rotation about the support; both simply supported: axial only; any
#: clamped end (skins held axially) none.
RIGID_COUNT = {
    frozenset(["free"]): 3,
    frozenset(["free", "simply-supported"]): 2,
    frozenset(["simply-supported"]): 1,
}


def rigid_count(edges) -> int:
    return RIGID_COUNT.get(frozenset(edges), 0)


def _unit(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def skins(draw, t_min=0.2e-3, t_max=5e-3, lossy=True):
    name = draw(st.sampled_from(sorted(SKIN_MATERIALS)))
    E, nu, rho = SKIN_MATERIALS[name]
    eta = draw(st.sampled_from([0.0, 0.0, 0.002, 0.01])) if lossy else 0.0
    t = draw(_unit(t_min, t_max))
    return Layer(Material(name, E, nu, rho, eta=eta), t)


@st.composite
def cores(draw, t_min=3e-3, t_max=60e-3, eta_max=0.5, lossy=True):
    E = draw(_unit(5e6, 500e6))
    nu = draw(_unit(0.0, 0.45))
    # an independent G, from a third of the isotropic value to the isotropic one
    G = E / (2 * (1 + nu)) * draw(_unit(0.3, 1.0))
    rho = draw(_unit(30.0, 300.0))
    eta = draw(st.one_of(st.just(0.0), _unit(0.0, eta_max))) if lossy else 0.0
    t = draw(_unit(t_min, t_max))
    return Layer(Material("core", E, nu, rho, G=G, eta=eta), t)


@st.composite
def beams(draw, L_min=0.1, L_max=2.0, lossy=True, core_eta_max=0.5, skin_t_max=5e-3,
          core_t_max=60e-3):
    """A sandwich beam of the documented ranges (different top and bottom skins)."""
    top = draw(skins(t_max=skin_t_max, lossy=lossy))
    bottom = draw(skins(t_max=skin_t_max, lossy=lossy))
    core = draw(cores(t_max=core_t_max, eta_max=core_eta_max, lossy=lossy))
    L = draw(_unit(L_min, L_max))
    width = draw(_unit(0.01, 0.1))
    return Beam("generated", L, width, top, core, bottom)


def edge_pairs():
    return st.sampled_from(EDGE_PAIRS)


def describe(beam: Beam) -> str:
    """A line naming the generated beam (for assertion messages)."""
    t, c, b = beam.top, beam.core, beam.bottom
    return (f"L={beam.length:.4g} top={t.material.name} {1e3 * t.thickness:.3g} mm "
            f"core {1e3 * c.thickness:.3g} mm E={c.material.E:.3g} G={c.material.G:.3g} "
            f"rho={c.material.rho:.3g} eta={c.material.eta:.3g} "
            f"bottom={b.material.name} {1e3 * b.thickness:.3g} mm")


def budget(n: int) -> int:
    """Examples for a property: ``n`` in the default profile (kept fast), the
    profile's own ``max_examples`` in any other (``HYPOTHESIS_PROFILE=nightly``:
    a thousand per property)."""
    import os

    from hypothesis import settings

    if os.environ.get("HYPOTHESIS_PROFILE", "default") == "default":
        return n
    return settings.default.max_examples


# ------------------------------------------------------------- power-flow chains
@st.composite
def machine_sets(draw, max_machines=4):
    from sandwich.systems import MachineSet

    n = draw(st.integers(1, max_machines))
    masses = tuple(draw(_unit(1.0, 100.0)) for _ in range(n))
    inertias = tuple(m * draw(_unit(1e-4, 2e-2)) for m in masses)
    mounts = tuple(tuple(draw(_unit(-0.1, 0.1)) for _ in range(draw(st.integers(1, 2))))
                   for _ in range(n))
    forces = tuple(draw(_unit(-0.05, 0.05)) for _ in range(n))
    return MachineSet("machines", masses, inertias, mounts, force_offsets=forces)


@st.composite
def isolator_sets(draw, count, name="isolators", eta_min=0.0):
    from sandwich.systems import IsolatorSet

    return IsolatorSet(name, count, stiffness=draw(_unit(1e3, 1e6)), mass=draw(_unit(0.05, 2.0)),
                       loss_factor=draw(_unit(eta_min, 0.3)))


@st.composite
def ports(draw, n, length):
    from sandwich.systems import Ports

    return Ports(draw(st.sampled_from(["top", "bottom"])),
                 tuple(draw(_unit(0.0, length)) for _ in range(n)))


@st.composite
def chains(draw, beam_strategy=None, shapes=("beam", "beam-beam", "beam-ground"),
           edges=None, n_modes=(6, 16), isolator_eta_min=0.0):
    """A chain: machines (1-4, each on 1-2 mounts) on isolators on a beam, then
    either nothing, isolators on a second beam, or isolators on rigid ground;
    ports anywhere on either skin. Returns (System, shape)."""
    from sandwich.systems import BeamStage, Excitation, FrequencyGrid, System

    if beam_strategy is None:
        beam_strategy = beams(L_min=0.2, L_max=2.0, core_eta_max=0.3)
    shape = draw(st.sampled_from(shapes))
    ms = draw(machine_sets())
    stages = [ms, draw(isolator_sets(ms.n_outputs, "upper", isolator_eta_min))]
    raft = draw(beam_strategy)
    e1 = edges or draw(edge_pairs())
    inp = draw(ports(ms.n_outputs, raft.length))
    if shape == "beam":
        stages.append(BeamStage("raft", raft, e1, inp))
    else:
        q = draw(st.integers(1, 4))
        out = draw(ports(q, raft.length))
        stages.append(BeamStage("raft", raft, e1, inp, out))
        stages.append(draw(isolator_sets(q, "lower", isolator_eta_min)))
        if shape == "beam-beam":
            base = draw(beam_strategy)
            stages.append(BeamStage("base", base, edges or draw(edge_pairs()),
                                    draw(ports(q, base.length))))
    # each part 0 or 1e-3 to 2 N: powers go as |F|^2, and a force of 2.5e-166 N (drawn
    # once) gave an input power of 0, below the smallest double
    part = st.one_of(st.just(0.0), _unit(1e-3, 2.0), _unit(-2.0, -1e-3))
    forces = tuple(complex(draw(part), draw(part)) or 1.0 for _ in range(ms.n_machines))
    n = draw(st.integers(*n_modes))
    system = System("generated", tuple(stages), Excitation(forces), FrequencyGrid(1.0, 2000.0, 40),
                    n_modes=n)
    return system, shape


# ------------------------------------------------------ synthetic pencils
def hysteretic_pencil(seed, n, layers, eta_max, rank_deficient=False):
    """``K_R = sum K_l``, ``K_I = sum eta_l K_l``, ``K_l = B_l B_l^T`` (PSD, of
    random rank), M SPD; one layer carries ``eta_max`` exactly."""
    import numpy as np

    rng = np.random.default_rng(seed)
    Ks, etas = [], []
    for l in range(layers):
        r = int(rng.integers(1, n + 1))
        B = rng.normal(size=(n, r)) * rng.uniform(0.2, 3.0)
        Ks.append(B @ B.T)
        etas.append(eta_max if l == 0 else float(rng.uniform(0.0, eta_max)))
    KR = sum(Ks)
    if not rank_deficient:
        C = rng.normal(size=(n, n))
        KR = KR + 0.05 * C @ C.T  # an elastic (loss-free) layer of full rank
    KI = sum(e * K for e, K in zip(etas, Ks))
    A = rng.normal(size=(n, n))
    M = A @ A.T / n + np.eye(n)
    return 0.5 * (KR + KR.T), 0.5 * (KI + KI.T), M
