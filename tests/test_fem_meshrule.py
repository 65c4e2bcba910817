"""The default FE mesh follows the beam (:mod:`fem.meshrule`), and meshes that
cannot resolve the modes asked are flagged.

References are the exact plane-elasticity modes of the simply supported beam
(:mod:`fem.exact`), on a coarse root-bracketing grid (``n_grid``) to keep
the file fast: every test checks that the exact solution found as many modes
as the FE model, and pairs modes by the nearest complex eigenvalue.
"""

import dataclasses
import doctest

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import fem
from sandwich.model import Beam, Layer, Material
from fem import meshrule as mr
from fem.exact import simply_supported_modes
from sandwich.spectrum import IncompleteSpectrum

SS = ("simply-supported", "simply-supported")

SKINS = {
    "steel": Material("steel", 200e9, 0.3, 7800.0),
    "aluminium": Material("aluminium", 70e9, 0.33, 2700.0),
    "glass_epoxy": Material("glass_epoxy", 25e9, 0.28, 1900.0, eta=0.004),
    "cfrp": Material("cfrp", 70e9, 0.3, 1600.0, eta=0.002),
    "glass_ceramic": Material("glass_ceramic", 36e9, 0.3, 4400.0),
}


def sandwich(L, top, t_t, core, c, bottom, t_b, width=0.02, name="b"):
    return Beam(name, L, width, Layer(SKINS[top], t_t), Layer(core, c), Layer(SKINS[bottom], t_b))


def foam(E, G, rho, eta, nu=0.3):
    return Material("foam", E, nu, rho, G=G, eta=eta)


def errors_against_exact(beam, n_modes, mesh=None, element="q9", n_grid=150):
    """(relative frequency errors, relative loss-factor errors) of the FE modes on
    ``mesh`` (default: the rule's), simply supported; loss factors relative to
    ``max(|eta_exact|, 0.01 max eta_layer)``, as :data:`fem.meshrule.TARGET`."""
    nx, ns, nc = mesh or mr.default_mesh(element, n_modes, beam, SS)
    s = fem.solve(beam, SS, n_modes, element=element, nx=nx, ny_skin=ns, ny_core=nc)
    lam = s.eigenvalues[s.elastic]
    f_max = 1.1 * float(np.sqrt(lam[-1].real)) / (2 * np.pi)
    exact = simply_supported_modes(beam, f_max, n_grid=n_grid)
    assert len(exact) >= n_modes
    lam_ex = np.array([m.eigenvalue for m in exact])
    pair = [int(np.argmin(np.abs(lam_ex - x))) for x in lam]
    assert len(set(pair)) == n_modes
    f_ex = np.array([exact[i].frequency_hz for i in pair])
    eta_ex = np.array([exact[i].loss_factor for i in pair])
    # 1e-14: below it no double-precision eigensolve resolves a loss factor (Im lambda /
    # Re lambda, Im lambda carrying eps |lambda|); the exact solution's own floor is far
    # below it (a core of eta 2e-313, the nightly profile's: 1.2e-31 for a loss factor
    # that the FE model, whose K_I is exactly eta K_R, gives as 3e-313)
    floor = max(0.01 * max(l.material.eta for l in beam.layers), 1e-14)
    return (s.frequency_hz[s.elastic] / f_ex - 1,
            (s.loss_factor[s.elastic] - eta_ex) / np.maximum(np.abs(eta_ex), floor))


FIXED = {
    # Appendix B with its lossy core, 6 modes
    "appendix_b": (sandwich(0.3, "glass_ceramic", 5e-4, foam(50e6, 20e6, 52.06, 0.05, 0.25),
                            0.01905, "glass_ceramic", 5e-4), 6),
    # unequal skins on a 60 mm soft, very lossy core (the slowest to converge in the study)
    "soft_thick_core": (sandwich(0.5, "cfrp", 1e-3, foam(5e6, 1.5e6, 40.0, 0.3, 0.4), 0.06,
                                 "cfrp", 1e-3), 5),
    # 0.1 m, 0.2 mm skins on a 3 mm core: short waves, the thinnest skins
    "short_thin_skins": (sandwich(0.1, "aluminium", 2e-4, foam(20e6, 8e6, 60.0, 0.2, 0.25), 3e-3,
                                  "glass_ceramic", 2e-4), 5),
    # 2 m, 0.2 mm skins: skin aspect L / t = 10^4 (the aspect cap and shear lag govern)
    "long_thin": (sandwich(2.0, "aluminium", 2e-4, foam(5e6, 2e6, 30.0, 0.5, 0.25), 3e-3,
                           "cfrp", 2e-4), 4),
}


@pytest.mark.parametrize("case", list(FIXED))
def test_default_q9_mesh_meets_the_target_against_the_exact_solution(case):
    beam, n = FIXED[case]
    ef, ee = errors_against_exact(beam, n)
    assert np.abs(ef).max() < mr.TARGET["freq"]
    assert np.abs(ee).max() < mr.TARGET["eta"]


@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(L=st.floats(0.1, 2.0), top=st.sampled_from(list(SKINS)), bottom=st.sampled_from(list(SKINS)),
       t_t=st.floats(2e-4, 5e-3), t_b=st.floats(2e-4, 5e-3), c=st.floats(3e-3, 0.06),
       E=st.floats(5e6, 500e6), g_ratio=st.floats(0.25, 0.45), rho=st.floats(30.0, 300.0),
       eta=st.floats(0.0, 0.5), n=st.integers(1, 4))
@example(L=1.0, top="steel", bottom="steel", t_t=0.00390625, t_b=0.00390625, c=0.03125,
         E=5e6, g_ratio=0.25, rho=30.0, eta=2.2250738585e-313, n=1)  # nightly: the loss
# factor's error measured against the exact solution's round-off (fixed: the 1e-14 floor)
def test_default_q9_mesh_meets_the_target_on_beams_across_the_documented_ranges(
        L, top, bottom, t_t, t_b, c, E, g_ratio, rho, eta, n):
    beam = sandwich(L, top, t_t, foam(E, g_ratio * E, rho, eta), c, bottom, t_b)
    ef, ee = errors_against_exact(beam, n)
    assert np.abs(ef).max() < mr.TARGET["freq"]
    assert np.abs(ee).max() < mr.TARGET["eta"]


def test_coarse_mesh_is_flagged_and_really_is_too_coarse():
    beam, n = FIXED["soft_thick_core"]
    coarse = (20, 1, 2)
    warnings = mr.adequacy("q9", *coarse, beam, n_modes=n, edges=SS)
    assert any("4 q9 elements per half-wavelength of mode 5" in w for w in warnings)
    assert any("--nx" in w for w in warnings)
    ef, _ = errors_against_exact(beam, n, coarse)
    assert np.abs(ef).max() > mr.TARGET["freq"]
    assert mr.adequacy("q9", *mr.default_mesh("q9", n, beam, SS), beam, n_modes=n, edges=SS) == []


def test_the_100_m_beam_is_flagged_whatever_the_mesh():
    """Issue 9's beam: Appendix B stretched to 100 m. The old default (144, 1, 8)
    makes elements 1400 times as long as the skins are thick and misses the
    shear lag; but no mesh would do: the lowest eigenvalue lies 1e16 below the
    stiffest element mode through the skins, beyond double precision. The rule
    says so rather than return a mesh silently."""
    b, _ = FIXED["appendix_b"]
    long = dataclasses.replace(b, length=100.0)
    old = (144, 1, 8)
    warnings = mr.adequacy("q9", *old, long, n_modes=10)
    assert any("times as long as the thinnest skin" in w for w in warnings)
    assert any("per shear-lag length" in w for w in warnings)
    assert any("too slender for the plane FE model" in w for w in warnings)
    plan = mr.mesh_plan("q9", 10, long)
    assert not plan.capped and plan.dofs <= mr.MAX_DOFS
    assert plan.mesh[0] >= 100.0 / (mr.Q9_SKIN_ASPECT * 5e-4)
    assert [w for w in plan.warnings if "too slender" in w] == plan.warnings != []
    assert mr.roundoff_estimate(long, 1, 2, ("free", "free")) > 1.0


def test_the_slenderness_warning_is_real():
    """At 20 m the rounding estimate (1.4e-2, simply supported) exceeds the
    target, and the rule's own mesh indeed misses the exact first frequency
    by more than the target (1e-2 to 2e-2 measured, erratic under
    refinement); at 2 m (1.4e-6) it does not warn."""
    b, _ = FIXED["appendix_b"]
    long = dataclasses.replace(b, length=20.0)
    plan = mr.mesh_plan("q9", 1, long, SS)
    assert any("too slender" in w for w in plan.warnings)
    try:
        ef, _ = errors_against_exact(long, 1)
    except IncompleteSpectrum as exc:
        # the eigensolver's pairs are not eigenpairs to 1 % (rounding): refused, not returned
        assert "residual" in str(exc)
    else:
        assert abs(ef[0]) > mr.TARGET["freq"]
    short = dataclasses.replace(b, length=2.0)
    assert mr.mesh_plan("q9", 1, short, SS).warnings == []


def test_negative_loss_factors_are_never_silent():
    eta = np.array([0.012, -0.04, 0.0013])
    w = mr.negative_loss_factor_warning(eta, ["a mesh warning"])
    assert len(w) == 1 and "mode 2" in w[0] and "-0.04" in w[0] and "too coarse" in w[0]
    assert mr.negative_loss_factor_warning(np.abs(eta)) == []


def test_the_dof_cap_cuts_nx_and_says_so():
    beam, _ = FIXED["short_thin_skins"]
    plan = mr.mesh_plan("q9", 40, beam, max_dofs=5000)
    assert plan.capped and plan.dofs <= 5000
    assert any("per half-wavelength of mode 40" in w for w in plan.warnings)


def test_bilinear_elements_get_twice_q9_in_every_direction():
    beam, _ = FIXED["appendix_b"]
    nx, ns, nc = mr.default_mesh("q9", 10, beam)
    assert mr.default_mesh("q4i", 10, beam) == (2 * nx, 2 * ns, 2 * nc)
    assert mr.adequacy("q4i", nx, ns, nc, beam, n_modes=10)   # q9's mesh is too coarse for q4i
    assert mr.adequacy("q4i", *mr.default_mesh("q4i", 10, beam), beam, n_modes=10) == []
    assert any("locks" in w for w in mr.adequacy("q4", *mr.default_mesh("q4", 10, beam), beam,
                                                 n_modes=10))


@pytest.mark.parametrize("case", ["appendix_b", "soft_thick_core"])
def test_default_q4i_mesh_meets_its_looser_target(case):
    beam, n = FIXED[case]
    ef, ee = errors_against_exact(beam, n, element="q4i")
    assert np.abs(ef).max() < mr.TARGET_Q4I["freq"]
    assert np.abs(ee).max() < mr.TARGET_Q4I["eta"]


def test_wave_estimate_errs_high_on_the_frequency_of_the_highest_mode():
    """The estimated frequency of mode n is an upper estimate (mesh on the safe
    side) within a factor 1.35 of the exact one, on the fixed beams."""
    for beam, n in FIXED.values():
        w = mr.wave_estimate(beam, n, SS)
        exact = simply_supported_modes(beam, 1.4 * w.frequency_hz, n_grid=150)
        f_n = exact[n - 1].frequency_hz
        assert 0.97 * f_n < w.frequency_hz < 1.35 * f_n


@pytest.mark.parametrize("module", [mr.estimates, mr.rule])
def test_docstring_examples(module):
    result = doctest.testmod(module)
    assert result.attempted > 0 and result.failed == 0
