"""The FE model against closed-form solutions (reference kind: closed form).

1. A homogeneous bar with nu = 0: its axial modes (u_x(x) through the whole
   depth, u_y = 0) are exact eigenvectors of the bilinear discretization,
   whose eigenvalues then follow the 1D dispersion relation of linear
   elements with a consistent mass,
   ``omega^2 = (6 c^2 / h^2) (1 - cos k h) / (2 + cos k h)``, k = n pi / L:
   to round-off, for q4, q4-bbar and q4i.
2. The simply supported sandwich against the exact plane-elasticity solution
   of :mod:`fem.exact` (separation of variables, no mesh), elastic and lossy,
   plane strain and plane stress: every mode below 5.3 kHz, whatever its kind.
"""

import numpy as np
import pytest

import fem
from sandwich.model import Beam, Layer, Material
from fem.exact import simply_supported_modes


@pytest.mark.parametrize("lossy", [False, True])
def test_the_stacked_exponential_is_scipys(beam_b, lossy):
    """:func:`fem.exact.expm_stack` (scaling and squaring, [13/13] Pade, each matrix its
    own scaling) against ``scipy.linalg.expm`` matrix by matrix: on the transfer
    matrices of the Appendix B layers, real and lossy, over 0-20 kHz and wave numbers
    up to n = 40 (1-norms 2e-3 to 72), and against the closed form on random normal
    matrices of 1-norms 1e-3 to 40 (2 x 2 to 6 x 6): within ``2e-14 ||A||_1`` relative
    (the round-off grows with the norm; measured 4e-14 on the layers)."""
    import scipy.linalg as sla

    from fem.exact import _layers, expm_stack

    layers = _layers(beam_b, "strain", lossy)
    scale = max(max(abs(l[0]), abs(l[2])) for l in layers)
    w = (2 * np.pi * np.linspace(0.0, 2e4, 25)) ** 2
    stacks = []
    for k in np.pi / beam_b.length * np.array([0, 1, 7, 40]):
        for C11, C12, C22, G, rho, d in layers:
            A = np.zeros((w.size, 4, 4), dtype=complex if lossy else float)
            A[:, 0, 1], A[:, 0, 2], A[:, 1, 0], A[:, 1, 3] = -k, scale / G, k * C12 / C22, \
                scale / C22
            A[:, 2, 0] = (k * k * (C11 - C12 * C12 / C22) - rho * w) / scale
            A[:, 2, 3], A[:, 3, 1], A[:, 3, 2] = -k * C12 / C22, -rho * w / scale, k
            stacks.append(A * d)
    worst = 0.0  # the relative difference over the round-off a norm allows, 2e-14 ||A||_1

    def within(A, E, ref):
        allowed = 2e-14 * np.maximum(1.0, np.abs(A).sum(axis=-2).max(axis=-1))
        return np.max(np.linalg.norm(E - ref, axis=(1, 2)) / np.linalg.norm(ref, axis=(1, 2))
                      / allowed)

    for A in stacks:
        worst = max(worst, within(A, expm_stack(A), np.array([sla.expm(a) for a in A])))
    # normal matrices Q T Q^H (Q unitary; T diagonal, or real 2 x 2 blocks [[a, w], [-w, a]]),
    # whose exponential Q exp(T) Q^H is known in closed form
    rng = np.random.default_rng(3)
    A, ref = [], []
    for m in (2, 4, 6):
        for _ in range(40):
            size = 10.0 ** rng.uniform(-3, 1.6) / np.sqrt(2)
            a, w = rng.uniform(-size, size, (2, m))
            if lossy:
                Q = np.linalg.qr(rng.standard_normal((m, m)) + 1j * rng.standard_normal((m, m)))[0]
                T, ET = np.diag(a + 1j * w), np.diag(np.exp(a + 1j * w))
            else:
                Q = np.linalg.qr(rng.standard_normal((m, m)))[0]
                blocks = [(np.array([[a[b], w[b]], [-w[b], a[b]]]),
                           np.exp(a[b]) * np.array([[np.cos(w[b]), np.sin(w[b])],
                                                    [-np.sin(w[b]), np.cos(w[b])]]))
                          for b in range(0, m, 2)]
                T, ET = (sla.block_diag(*[blk[i] for blk in blocks]) for i in (0, 1))
            A.append(Q @ T @ Q.conj().T)
            ref.append(Q @ ET @ Q.conj().T)
        worst = max(worst, within(np.array(A[-40:]), expm_stack(np.array(A[-40:])),
                                  np.array(ref[-40:])))
    assert worst < 1.0, worst


def test_exact_solution_knows_the_axial_bar_mode():
    st = Material("st", 200e9, 0.0, 7800.0)
    bar = Beam("bar", 1.0, 0.01, Layer(st, 0.01), Layer(st, 0.01), Layer(st, 0.01))
    modes = simply_supported_modes(bar, 6000.0, plane="stress")
    c = np.sqrt(200e9 / 7800.0)
    axial = [m for m in modes if m.n and abs(m.frequency_hz / (m.n * c / 2) - 1) < 1e-9]
    assert [m.n for m in axial] == [1, 2]  # below 6 kHz (c / 2L = 2532 Hz)


@pytest.mark.parametrize("element", ["q4", "q4-bbar", "q4i"])
def test_bilinear_axial_modes_follow_the_discrete_dispersion_relation(element):
    st = Material("st", 70e9, 0.0, 2700.0)
    bar = Beam("bar", 0.5, 0.01, Layer(st, 1e-3), Layer(st, 4e-3), Layer(st, 1e-3))
    nx = 20
    sol = fem.solve(bar, ("free", "free"), 12, element=element, plane="stress", nx=nx,
                    ny_skin=1, ny_core=2)
    f_axial = np.sort([sol.frequency_hz[i] for i in sol.elastic if sol.kinds[i] == "axial"])
    c2, h = 70e9 / 2700.0, bar.length / nx
    n = np.arange(1, f_axial.size + 1)
    kh = n * np.pi / nx
    f_discrete = np.sqrt(6 * c2 / h ** 2 * (1 - np.cos(kh)) / (2 + np.cos(kh))) / (2 * np.pi)
    assert f_axial.size >= 2
    assert np.max(np.abs(f_axial / f_discrete - 1)) < 1e-10, f"axial modes {f_axial}"
    # and they converge to c n / 2L from above
    assert np.all(f_axial > n * np.sqrt(c2) / (2 * bar.length))


@pytest.mark.parametrize("beam_name, plane", [("beam_b", "strain"), ("beam_b_lossy", "strain"),
                                              ("beam_b_lossy", "stress")])
def test_simply_supported_sandwich_against_exact_plane_elasticity(request, beam_name, plane):
    beam = request.getfixturevalue(beam_name)
    exact = simply_supported_modes(beam, 5300.0, plane=plane)
    sol = fem.solve(beam, ("simply-supported", "simply-supported"), len(exact), element="q9",
                    plane=plane, nx=160, ny_skin=1, ny_core=4)
    el = sol.elastic
    dev_f, dev_eta = [], []
    for m, i in zip(exact, el):
        df = sol.frequency_hz[i] / m.frequency_hz - 1
        de = sol.loss_factor[i] / m.loss_factor - 1 if m.loss_factor else sol.loss_factor[i]
        dev_f.append(df)
        dev_eta.append(de)
    kinds = {sol.kinds[i] for i in el}
    assert {"flexural", "axial", "sliding"} <= kinds  # all kinds of mode, not only bending
    assert len(exact) == 14
    assert np.max(np.abs(dev_f)) < 1e-4
    assert np.max(np.abs(dev_eta)) < 2e-4


def test_the_antiplane_core_needs_a_highest_wave_number(asymmetric_beam):
    """Its core modes fall below any frequency at large wave numbers."""
    from fem.exact import simply_supported_modes

    with pytest.raises(ValueError, match="n_max"):
        simply_supported_modes(asymmetric_beam, 1000.0, core="antiplane")
    modes = simply_supported_modes(asymmetric_beam, 1000.0, core="antiplane", n_max=3)
    assert {m.n for m in modes} <= {0, 1, 2, 3}
