"""Simply supported beams: the discretized HSAPT solver against the Navier
solution of the same functional, and that functional against the paper's
printed Appendix A."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from strategies import beams
from hsapt import navier_modes, solve
from hsapt.navier import navier_matrices
from hsapt.section import Section

SS = ("simply-supported", "simply-supported")


def navier_elastic(beam, n):
    """The lowest n non-zero Navier eigenvalues."""
    lam = [v for re, v, _ in navier_modes(beam, 3 * n) if re > 1e-6]
    return np.array(lam[:n])


@pytest.mark.parametrize("name", ["beam_b", "beam_b_lossy", "asymmetric_beam"])
def test_discretized_solver_matches_navier(name, request):
    beam = request.getfixturevalue(name)
    sol = solve(beam, SS, 12)
    exact = navier_elastic(beam, 12)
    lam = sol.eigenvalues[sol.elastic]
    rel = np.abs(lam - exact) / np.abs(exact)
    assert rel.max() < 1e-7, f"max relative eigenvalue error vs Navier {rel.max():.2e}"
    # and the frequencies and loss factors derived from them
    f_exact = np.sqrt(exact.real) / (2 * np.pi)
    assert np.allclose(sol.frequency_hz[sol.elastic], f_exact, rtol=1e-7, atol=0)
    assert np.allclose(sol.loss_factor[sol.elastic], exact.imag / exact.real, rtol=1e-6, atol=1e-12)


def test_simply_supported_has_one_rigid_mode_axial(beam_b):
    sol = solve(beam_b, SS, 4)
    assert sol.labels[0] == "rigid-axial"
    assert sol.kinds.count("rigid") == 1


def test_navier_matrices_against_appendix_a_with_its_misprints_corrected(beam_b):
    """Appendix A as printed, corrected as DERIVATION.md section 8 says, equals
    the matrices written from the energies."""
    s = Section.of(beam_b)
    n = 3
    k = n * np.pi / s.L
    mt, mb, mc, dt, db, b, c = s.m_t, s.m_b, s.m_c, s.d_t, s.d_b, s.b, s.c
    Ec, Gc = s.Ec.real, s.Gc.real
    EIt, EIb, EAt, EAb = s.EI_t.real, s.EI_b.real, s.EA_t.real, s.EA_b.real
    # --- as printed (rows/columns: w_t, w_b, u_t, u_b, tau_c)
    M_printed = np.array([
        [mt + mc * dt**2 * k**2 / 12 + mc / 3, mc / 6 - mc * dt * db * k**2 / 24, -mc * dt * k / 6, -mc * dt * k / 12, 0],
        [mc / 6 - mc * dt * db * k**2 / 24, mb - mc * db**2 * k**2 / 12 + mc / 3, mc * db * k / 12, mc * db * k / 6, 0],
        [mc * dt * k / 6, -mc * db * k / 12, -mt - mc / 3, -mc / 6, 0],
        [mc * dt * k / 12, -mc * db * k / 6, -mc / 6, -mb - mc / 3, 0],
        [0, 0, 0, 0, 0]])
    K_printed = np.array([
        [EIt * k**4 + b * Ec / c, -b * Ec / c, 0, 0, k * b * (c + dt) / 2],
        [-b * Ec / c, EIb * k**4 + b * Ec / c, 0, 0, k * b * (c + db) / 2],
        [0, 0, -EAt * k**2, 0, b],
        [0, 0, 0, -EAb * k**2, -b],
        [k * b * (c + dt) / 2, k * b * (c + db) / 2, -b, -b, c / Gc + c**3 * b / (12 * Ec * k**2)]])
    # --- the corrections
    M_fixed, K_fixed = M_printed.copy(), K_printed.copy()
    M_fixed[2:4] *= -1            # rows 3-4 printed with the opposite sign
    K_fixed[2:4] *= -1
    M_fixed[1, 1] = mb + mc * db**2 * k**2 / 12 + mc / 3   # M22 sign slip
    K_fixed[4, 3] = +b            # K54 sign
    K_fixed[4, 4] = -b * (c / Gc + c**3 * k**2 / (12 * Ec))  # K55: dimensions and sign
    K_ours, M_ours = navier_matrices(s.real(), n)
    assert np.allclose(M_ours, M_fixed, rtol=1e-14, atol=1e-14 * np.abs(M_fixed).max())
    assert np.allclose(K_ours.real, K_fixed, rtol=1e-14, atol=1e-14 * np.abs(K_fixed).max())
    # and the printed ones are not symmetric: they could not be a Rayleigh quotient
    assert not np.allclose(M_printed, M_printed.T)
    assert not np.allclose(K_printed, K_printed.T)


@given(beam=beams(), n=st.integers(0, 12))
def test_the_navier_eigenvalues_are_scipys_bit_for_bit(beam, n):
    """hsapt.navier.eigvals (LAPACK's ggev called directly, for speed) gives exactly
    scipy.linalg.eigvals's values on the condensed Navier pencils of generated beams,
    both ways round (the direct and the inverse pencil of ``_family``)."""
    import scipy.linalg as sla

    from hsapt.navier import eigvals

    K, M = navier_matrices(Section.of(beam), n)
    keep = [0, 1, 2, 3, 4] if n else [2, 3, 4]
    K, M = K[np.ix_(keep, keep)], M[np.ix_(keep, keep)]
    Kc = K[:-1, :-1] - np.outer(K[:-1, -1], K[:-1, -1]) / K[-1, -1]
    Md = M[:-1, :-1]
    for a, b in ((Kc, Md), (Md, Kc)):
        assert np.array_equal(eigvals(a, b), sla.eigvals(a, b), equal_nan=True)


def test_eigvals_at_infinite_and_undetermined_eigenvalues_are_scipys():
    import scipy.linalg as sla

    from hsapt.navier import eigvals

    a = np.diag([1.0, 2.0, 0.0]).astype(complex) + 1e-3j
    for b in (np.diag([1.0, 0.0, 0.0]), np.diag([1.0, 0.0, 1.0]), np.eye(3)):
        assert np.array_equal(eigvals(a, b), sla.eigvals(a, b), equal_nan=True)
        assert np.array_equal(eigvals(a.real, b), sla.eigvals(a.real, b), equal_nan=True)
