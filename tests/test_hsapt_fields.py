"""The through-depth core field of an HSAPT mode and the mass of the modes' own
fields (hsapt.fields): kinematics exact to round-off, the discrete shear
compatibility, and, against the exact plane-elasticity solution with HSAPT's
core, the share of HSAPT's frequency gap that the field's kinetic energy
explains."""

from __future__ import annotations

import numpy as np
import pytest

import hsapt
from fem.exact import simply_supported_modes
from hsapt.fields import core_displacements, plane_mass, skin_poisson_coupling
from sandwich.model import Beam, Layer, Material

SS = ("simply-supported", "simply-supported")
AL = Material("aluminium", 70e9, 0.33, 2700.0, G=26315789473.684208)


def thin_skinned(eta=0.0):
    """0.26 mm skins on a 15.6 mm, 5 MPa core: the nightly profile's beam."""
    return Beam("thin", 1.0, 0.0625, Layer(AL, 2.6e-4),
                Layer(Material("core", 5e6, 0.0, 30.0, G=2.5e6, eta=eta), 0.015625),
                Layer(AL, 2.6e-4))


def asymmetric_heavy_core():
    gc = Material("gc", 36e9, 0.3, 4400.0)
    return Beam("heavy", 0.4, 0.02, Layer(gc, 1e-3),
                Layer(Material("foam", 8e6, 0.3, 300.0, eta=0.2), 0.05), Layer(AL, 5e-4))


@pytest.mark.parametrize("beam", [thin_skinned(), asymmetric_heavy_core()], ids=["thin", "heavy"])
def test_the_core_field_meets_the_skins_and_shears_uniformly(beam):
    """w_c equals the skins' deflections on the core's faces and u_c the bottom
    face of the top skin exactly; u_c meets the top face of the bottom skin as
    closely as the discrete modes meet HSAPT's tau equation, which the Galerkin
    solution holds weakly (pointwise, 6.4e-5 of the faces' displacement in the
    heavy core's fourth mode, 1.2e-6 on the thin-skinned beam); and the shear strain du_c/dz + dw_c/dx is tau / G at every depth
    (central differences, to their truncation error)."""
    h = hsapt.solve(beam, ("free", "clamped"), 4)
    s = h.section
    x = np.linspace(0.013, beam.length - 0.017, 23)
    z = np.array([0.0, 0.3, 0.55, 1.0]) * s.c
    u, w = core_displacements(h, x, z)
    wt, wb = h.field("wt", x), h.field("wb", x)
    utf = h.field("ut", x) - 0.5 * s.d_t * h.field("wt", x, 1)
    ubf = h.field("ub", x) + 0.5 * s.d_b * h.field("wb", x, 1)
    scale = np.abs(utf).max() + np.abs(ubf).max()
    np.testing.assert_allclose(w[:, :, 0], wt, rtol=0, atol=1e-14 * np.abs(wt).max())
    np.testing.assert_allclose(w[:, :, -1], wb, rtol=0, atol=1e-14 * np.abs(wb).max())
    np.testing.assert_allclose(u[:, :, 0], utf, rtol=0, atol=1e-14 * scale)
    assert np.abs(u[:, :, -1] - ubf).max() < 1e-4 * scale
    dz, dx = 1e-6 * s.c, 1e-6 * beam.length
    up, _ = core_displacements(h, x, z[1:3] + dz)
    um, _ = core_displacements(h, x, z[1:3] - dz)
    _, wp = core_displacements(h, x + dx, z[1:3])
    _, wm = core_displacements(h, x - dx, z[1:3])
    gamma = (up - um) / (2 * dz) + (wp - wm) / (2 * dx)
    tau = h.field("tau", x)[:, :, None] / s.Gc
    assert np.abs(gamma - tau).max() < 1e-6 * np.abs(tau).max()


def test_the_mass_of_rigid_motions_and_of_the_linear_field():
    """A free-free beam's rigid translation carries no shear: its field's mass is
    HSAPT's, 1 to round-off; the rotation adds exactly the skins' rotary inertia
    (the core's field of a rigid rotation is linear, as HSAPT's)."""
    beam = thin_skinned()
    h = hsapt.solve(beam, ("free", "free"), 3)
    T = plane_mass(h)
    i = h.labels.index("rigid-translation")
    assert abs(T[i, i] - 1.0) < 1e-13
    j = h.labels.index("rigid-rotation")
    x = np.linspace(0, beam.length, 4001)
    rotary = sum(l.material.rho * l.thickness ** 3 / 12 for l in (beam.top, beam.bottom))
    slope2 = beam.width * rotary * np.trapezoid(h.field("wt", x, 1)[j] ** 2, x)
    assert abs(T[j, j] - 1.0 - slope2) < 1e-14 and slope2 > 1e-8
    np.testing.assert_allclose(T, T.T, rtol=0, atol=1e-14)


def stiff_thin_core():
    """1.95 mm skins on a 3 mm, 360 MPa core: the skins carry much of the shear."""
    return Beam("stiff", 1.0, 0.0625, Layer(AL, 1.953125e-3),
                Layer(Material("core", 359816298.0, 0.0, 34.0, G=179908149.0), 3e-3),
                Layer(AL, 1.953125e-3))


@pytest.mark.parametrize("beam, left_max", [(thin_skinned(), 0.15), (asymmetric_heavy_core(), 0.6),
                                            (stiff_thin_core(), 0.06)],
                         ids=["thin", "heavy", "stiff"])
def test_the_first_order_terms_explain_hsapts_gap_to_the_exact_plane_model(beam, left_max):
    """Cross-model, closed form: simply supported, plane stress, the exact plane
    elasticity with HSAPT's own (antiplane) core (fem.exact) against HSAPT, mode
    by mode, and the two first-order terms computed from HSAPT's mode
    (test_properties_modal.first_order_shift): the core field's inertia (HSAPT's
    kinetic energy is that of a core moving linearly between its faces; the
    mode's own field, quadratic w_c and cubic u_c, carries less), the skins'
    shear compliance (shear-rigid in HSAPT) and the skins' Poisson effect (they
    keep their thickness in HSAPT).

    * On the thin-skinned soft core the inertia term is the gap (9e-6 to 3e-4),
      to 12-14.4 % of it: what is left is negative in every mode, the field's
      relaxation (before the Poisson term, +1.6e-6 to +3.7e-6, was computed, it
      cancelled part of that: 4-13 %);
    * on the 50 mm, 300 kg/m^3 core (gaps 0.2 to 3.5 %) it overshoots by up to
      58 %: the core's field relaxes under its own inertia nearly as much;
    * on the thin stiff core HSAPT lies above the plane model (gaps -1.6e-5 to
      -2.3e-4), which the skins' shear and Poisson effect explain to 4.6-4.8 %
      (the shear alone to 28-30 %).

    In every mode the sign is right and the remainder lies within the
    allowance the property gives it (cross_model_bound)."""
    from test_properties_modal import cross_model_bound, first_order_shift

    h = hsapt.solve(beam, SS, 6)
    shift = first_order_shift(h)
    exact = [m for m in simply_supported_modes(beam, 1.5 * h.frequency_hz[-1], plane="stress",
                                               core="antiplane", n_max=4)
             if m.branch == 0 and m.n > 0]
    flex = [i for i in h.elastic if h.kinds[i] == "flexural"][:4]
    assert len(exact) == len(flex) == 4
    left = []
    for m, i in zip(exact, flex):
        gap = m.frequency_hz / h.frequency_hz[i] - 1
        assert gap * shift[i] > 0, (m.n, gap, shift[i])
        left.append(abs(gap - shift[i]) / abs(gap))
        skins, core = cross_model_bound(beam, m.n * np.pi / beam.length,
                                        2 * np.pi * h.frequency_hz[i])
        assert abs(gap - shift[i]) < skins + core, (m.n, gap, shift[i], skins, core)
    assert max(left) < left_max, left


def poisson_beam():
    """1.08 mm skins on a 23.4 mm, 100 MPa core: the nightly profile's Poisson beam
    (test_properties_modal.test_the_antiplane_bound_on_a_poisson_remainder, once a
    strict xfail)."""
    return Beam("poisson", 1.0, 0.0625, Layer(AL, 0.00107740179064118),
                Layer(Material("core", 100181347.0, 0.0, 30.0, G=50090673.5), 0.0234375),
                Layer(AL, 0.00107740179064118))


def _skins_without_poisson(beam):
    def layer(l):
        m = l.material
        return Layer(Material(m.name, m.E, 0.0, m.rho, G=m.G, eta=m.eta), l.thickness)
    return Beam(beam.name, beam.length, beam.width, layer(beam.top), beam.core, layer(beam.bottom))


@pytest.mark.parametrize("beam", [thin_skinned(), asymmetric_heavy_core(), stiff_thin_core(),
                                  poisson_beam()], ids=["thin", "heavy", "stiff", "poisson"])
def test_the_skins_poisson_term_is_the_exact_plane_models_own_nu_effect(beam):
    """Cross-model, closed form: the exact plane-stress solution with HSAPT's core
    (simply supported) for the beam as it is and with its skins' nu set to 0 (the
    same E and G; HSAPT is the same for both) differ by the skins' Poisson effect
    alone, and :func:`hsapt.fields.skin_poisson_coupling` computes it from HSAPT's
    mode: 98-99 % of it on the thin-skinned and the Poisson beams, 84-85 % on 1.95 mm
    skins over a 3 mm core (the thick skins' own normal stress, left out); on the
    asymmetric heavy core 99 % in modes 1 and 2, 122 % in mode 4 (an effect of
    -2.5e-6), and 1.3e-7 off in mode 3, where the effect (-1.2e-7) changes sign.
    Declared: a ratio in [0.8, 1.25] where the effect exceeds 1e-6, else within 2e-7."""
    h = hsapt.solve(beam, SS, 6)
    P = skin_poisson_coupling(h)
    flex = [i for i in h.elastic if h.kinds[i] == "flexural"][:4]
    top = 1.5 * h.frequency_hz[-1]
    f = {}
    for key, b in (("nu", beam), ("zero", _skins_without_poisson(beam))):
        f[key] = [m.frequency_hz for m in simply_supported_modes(
            b, top, plane="stress", core="antiplane", n_max=4) if m.branch == 0 and m.n > 0]
    assert len(flex) == len(f["nu"]) == len(f["zero"]) == 4
    for j, i in enumerate(flex):
        effect = f["nu"][j] / f["zero"][j] - 1
        term = 0.5 * P[i].real / h.eigenvalues[i].real
        if abs(effect) > 1e-6:
            assert 0.8 <= term / effect <= 1.25, (j + 1, effect, term)
        else:
            assert abs(term - effect) < 2e-7, (j + 1, effect, term)
