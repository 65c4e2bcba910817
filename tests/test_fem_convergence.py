"""Mesh convergence: observed orders, Richardson extrapolation, GCI, defaults.

Meshes are refined by two in every direction. Where the exact
plane-elasticity solution exists (simply supported ends, :mod:`fem.exact`),
the observed order of the three-grid study is checked against the order of
the true errors, and the grid convergence index against the true error.

* q4, q4-bbar and q4i converge at order 2 on the Appendix B beam.
* q9 converges at order 4 once its elements are not much longer than the
  skins are thick. In the 0.5 mm skins of the Appendix B beam, meshes of
  practical size are still short of that (q9's parasitic bending-shear in the
  thin stiff skins): the order observed there is about 3, which the test
  prints and pins; a sandwich with 2 mm skins shows order 4 on meshes of the
  same size.
* Clamped ends make the stress singular at the corners of the end face: the
  observed order drops, and the test shows it against the simply supported
  beam on the same meshes.
"""

import numpy as np
import pytest

import fem
from sandwich.model import Beam, Layer, Material
from fem.convergence import observed_order
from fem.exact import simply_supported_modes

SS = ("simply-supported", "simply-supported")


def thick_skin_sandwich():
    """Aluminium skins 2 mm on a 10 mm foam core, L = 0.2 m (our own beam)."""
    al = Material("aluminium", 70e9, 0.33, 2700.0)
    foam = Material("foam", 200e6, 0.3, 100.0, G=60e6)
    return Beam("thick_skins", 0.2, 0.02, Layer(al, 2e-3), Layer(foam, 10e-3), Layer(al, 2e-3))


def report(study, exact_hz):
    """Per mode (finest error, extrapolated error, true orders between meshes)."""
    rows = []
    for m in study.modes:
        f = np.array(m.frequencies_hz)
        e = f / exact_hz[m.index] - 1
        e_ext = m.extrapolated_hz / exact_hz[m.index] - 1
        true_orders = np.log2(np.abs(e[:-1] / e[1:]))
        rows.append((e[-1], e_ext, true_orders))
    return rows


def test_observed_order_formula():
    # f = 1 + C h^p on h = 1, 1/2, 1/4 (constant ratio) and on h = 1, 0.6, 0.25 (not)
    for h, p in (((1.0, 0.5, 0.25), 2.0), ((1.0, 0.6, 0.25), 3.3)):
        f = [1.0 + 0.1 * x ** p for x in h]
        got, s = observed_order((f[2], f[1], f[0]), h[1] / h[2], h[0] / h[1])
        assert got == pytest.approx(p, rel=1e-10) and s == 1


@pytest.mark.parametrize("element", ["q4", "q4-bbar", "q4i"])
def test_bilinear_elements_converge_at_order_two(beam_b, element):
    exact = np.array([m.frequency_hz for m in simply_supported_modes(beam_b, 2000.0)])
    study = fem.convergence_study(beam_b, SS, 4, element, [(40, 1, 4), (80, 2, 8), (160, 4, 16)])
    rows = report(study, exact)
    for m, (e_fine, e_ext, true_orders) in zip(study.modes, rows):
        assert m.kind == "flexural" and not m.oscillatory
        assert abs(m.order - 2.0) < 0.1
        assert abs(true_orders[-1] - 2.0) < 0.1
        assert abs(e_fine) < m.gci          # the GCI bounds the true error
        assert abs(e_ext) < 0.2 * abs(e_fine)  # Richardson removes most of it


def test_q9_converges_at_order_four_where_elements_are_not_longer_than_the_skins():
    beam = thick_skin_sandwich()
    exact = np.array([m.frequency_hz for m in simply_supported_modes(beam, 3000.0)])
    study = fem.convergence_study(beam, SS, 3, "q9", [(40, 1, 2), (80, 2, 4), (160, 4, 8)])
    rows = report(study, exact)
    for m, (e_fine, e_ext, true_orders) in zip(study.modes, rows):
        assert abs(m.order - 4.0) < 0.3
        assert abs(true_orders[-1] - 4.0) < 0.3
        assert abs(e_fine) < m.gci
        assert abs(e_ext) < 0.2 * abs(e_fine)


#: The three q9 meshes of the Appendix B studies below (refined by two in every direction).
THIN_SKIN_MESHES = [(20, 1, 2), (40, 2, 4), (80, 4, 8)]


@pytest.fixture(scope="module")
def q9_ss_study(beam_b):
    """q9, simply supported, 6 modes on THIN_SKIN_MESHES: the study two tests below read
    (computed once)."""
    return fem.convergence_study(beam_b, SS, 6, "q9", THIN_SKIN_MESHES)


def test_q9_in_the_thin_skins_of_appendix_b_is_preasymptotic(beam_b, q9_ss_study):
    """Non-regression of a finding: order about 3, not 4; the true order still
    falls with refinement (3.0, then 2.7), so the GCI with Roache's factor 1.25
    *under*-estimates the true error of the finest mesh, by up to about 10 %:
    here a GCI is not a bound. (Mode 1 is not checked: its finest error,
    3e-8, is where rounding in the assembly moves the observed orders.)"""
    exact = np.array([m.frequency_hz for m in simply_supported_modes(beam_b, 3000.0)])
    study = q9_ss_study
    rows = report(study, exact)
    for m, (e_fine, e_ext, true_orders) in zip(study.modes, rows):
        if m.index == 0:
            continue
        assert 2.7 < m.order < 3.5
        assert true_orders[-1] < true_orders[0] < 3.3
        assert 0.9 < abs(e_fine) / m.gci < 1.3


def test_clamped_ends_converge_more_slowly_than_simply_supported_ones(beam_b, q9_ss_study):
    ss = q9_ss_study
    cl = fem.convergence_study(beam_b, ("clamped", "clamped"), 6, "q9", THIN_SKIN_MESHES)
    for a, b in zip(ss.modes, cl.modes):
        assert b.order < a.order - 0.8, "\n" + ss.table() + "\n" + cl.table()


@pytest.mark.parametrize("n_modes", [10, 20])
def test_default_q9_mesh_is_converged_to_1e_4(beam_b, n_modes):
    exact = simply_supported_modes(beam_b, 12000.0)
    sol = fem.solve(beam_b, SS, n_modes)
    assert sol.discretization["element"] == "q9"
    f = sol.frequency_hz[sol.elastic]
    f_exact = np.array([m.frequency_hz for m in exact[:n_modes]])
    err = f / f_exact - 1
    assert np.all(np.abs(err) < 1e-4), \
        f"default mesh {fem.default_mesh('q9', n_modes, beam_b, SS)}: errors {err}"


def test_default_q9_mesh_with_clamped_ends(beam_b):
    """Clamped ends: the default mesh is within 3e-4 of a mesh twice as fine in
    every direction (with the order of about 2 that the corners allow, its own
    error is then below about 4e-4)."""
    nx, ns, nc = fem.default_mesh("q9", 10, beam_b, ("clamped", "clamped"))
    edges = ("clamped", "clamped")
    coarse = fem.solve(beam_b, edges, 10)
    fine = fem.solve(beam_b, edges, 10, nx=2 * nx, ny_skin=2 * ns, ny_core=2 * nc)
    change = coarse.frequency_hz / fine.frequency_hz - 1
    assert np.all((change > 0) & (change < 3e-4)), \
        f"default mesh {(nx, ns, nc)} against twice as fine - 1: {change}"
