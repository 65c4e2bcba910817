"""Closed forms: the recursion's sign, a mass on an isolator, Eq. (6), Eqs. (7)-(12)."""

import numpy as np
import pytest

from sandwich.systems import Excitation, FrequencyGrid, IsolatorSet, MachineSet, System
from pfa import (TwoPort, direct, isolator_mobility, machine_mobility, power_flow, progressive,
                 rigid_point_mobility)
from pfa.isolators import isolator_matrices

OMEGA = 2 * np.pi * np.geomspace(0.5, 500.0, 301)


def one_port(values):
    """A terminal stage: one input, no output, mobility ``values`` (F,)."""
    F = values.shape[0]
    return TwoPort(values[:, None, None], np.zeros((F, 1, 0)), np.zeros((F, 0, 1)),
                   np.zeros((F, 0, 0)))


def test_mass_on_grounded_spring_settles_the_sign_of_the_recursion():
    """S1 a mass m, S2 a grounded spring k*: the equivalent mobility of S1 is
    1/(i w m + k*/(i w)). The recursion with the PLUS gives it to round-off;
    Eq. (2) as printed (a minus) gives 1/(i w m - k*/(i w))."""
    m, k = 3.0, 2.0e4 * (1 + 0.05j)
    w = OMEGA
    a = (1 / (1j * w * m))[:, None, None]
    chain = [TwoPort(a, a, a, a), one_port(1j * w / k)]
    closed = 1 / (1j * w * m + k / (1j * w))
    for solver in (progressive, direct):
        v = solver(chain, np.array([1.0])).v_in[0][:, 0]
        # A11 - A12 (A22 + s)^-1 A21 cancels: it loses log10(|a/s|) digits,
        # |a/s| = k / (w^2 m) < 1e3 on this grid, so 1e-12 is round-off.
        assert np.max(np.abs(v / closed - 1)) < 1e-12
    s = 1j * w / k
    a0 = a[:, 0, 0]
    printed = a0 - a0 * a0 / (a0 - s)                  # A11 - A12 [A22 - A^e]^-1 A21
    assert np.max(np.abs(printed / (1 / (1j * w * m - k / (1j * w))) - 1)) < 1e-12
    # ... which is wrong by more than 10 % up to twice the natural frequency, and
    # makes the lossy spring deliver power: Re(A^e) < 0 at every frequency
    below = w < 2 * np.sqrt(abs(k) / m)
    assert np.min(np.abs(printed[below] / closed[below] - 1)) > 0.1
    assert np.all(printed.real < 0) and np.all(closed.real > 0)


def mass_on_isolator(m=20.0, K=5.0e4, M=0.7, eta=0.08):
    machine = MachineSet("mass", (m,), (1.0,), ((0.0,),))
    iso = IsolatorSet("iso", 1, stiffness=K, mass=M, loss_factor=eta)
    return System("m_on_iso", (machine, iso), Excitation((2.0 + 0.5j,)),
                  FrequencyGrid(0.5, 500.0, 301), n_modes=1)


def closed_form_input_mobility(w, m, K, M, eta):
    k2 = 2 * K * (1 + 1j * eta)
    z_lower = 1j * w * M + k2 / (1j * w)           # isolator mass on its grounded spring
    z_iso = 1 / (1j * w / k2 + 1 / z_lower)        # top spring in series
    return 1 / (1j * w * m + z_iso)


@pytest.mark.parametrize("method", ["progressive", "direct", "full"])
def test_single_mass_on_an_isolator_input_power(method):
    """A mass on one isolator (2K*, M, 2K*) on rigid ground: the input power
    1/2 |F|^2 Re(Y) of the closed-form input mobility, and all of it dissipated
    in the isolator."""
    system = mass_on_isolator()
    f = system.frequency.values()
    r = power_flow(system, f, method=method)
    Y = closed_form_input_mobility(2 * np.pi * f, 20.0, 5.0e4, 0.7, 0.08)
    P = 0.5 * abs(2.0 + 0.5j) ** 2 * Y.real
    assert np.max(np.abs(r.P(1) / P - 1)) < 1e-11
    assert np.max(np.abs(r.P(2) / P - 1)) < 1e-11        # a rigid mass dissipates nothing
    assert np.max(np.abs(r.dissipated("S2") / P - 1)) < 1e-11


def test_machine_mobility_is_eq_6_with_mounts_on_opposite_sides():
    """Eq. (6) from rigid-body kinematics: mounts at s = -b1 and +b2 couple with
    1/m - b1 b2 / J; the second diagonal entry is 1/m + b2^2/J (printed b1^2)."""
    m1, m2, J1, J2 = 50.0, 30.0, 0.021, 0.0125
    b1, b2, b3, b4 = 0.025, 0.040, 0.030, 0.020
    ms = MachineSet("S1", (m1, m2), (J1, J2), ((-b1, b2), (-b3, b4)))
    w = OMEGA[:3]
    A = machine_mobility(ms, w)
    iw = (1j * w)[:, None, None]
    A22 = np.zeros((3, 4, 4), complex)
    A22[:, :2, :2] = np.array([[1 / m1 + b1 ** 2 / J1, 1 / m1 - b1 * b2 / J1],
                               [1 / m1 - b1 * b2 / J1, 1 / m1 + b2 ** 2 / J1]])
    A22[:, 2:, 2:] = np.array([[1 / m2 + b3 ** 2 / J2, 1 / m2 - b3 * b4 / J2],
                               [1 / m2 - b3 * b4 / J2, 1 / m2 + b4 ** 2 / J2]])
    A12 = np.array([[1 / m1, 1 / m1, 0, 0], [0, 0, 1 / m2, 1 / m2]])
    A11 = np.diag([1 / m1, 1 / m2])
    assert np.allclose(A.A22 * iw, A22, rtol=1e-14, atol=0)                  # Eq. (6)
    assert np.allclose(A.A12 * iw, A12[None], rtol=1e-14, atol=0)            # Eq. (5)
    assert np.allclose(A.A21, np.swapaxes(A.A12, 1, 2), rtol=1e-14, atol=0)
    assert np.allclose(A.A11 * iw, A11[None], rtol=1e-14, atol=0)            # Eq. (4)
    # both mounts on the same side of the centre: the coupling term changes sign
    same = rigid_point_mobility(m1, J1, [b1, b2], [b1, b2], w) * iw
    assert np.isclose(same[0, 0, 1].real, 1 / m1 + b1 * b2 / J1, rtol=1e-14)


def test_machine_mobility_against_newton_for_a_pitching_block():
    """Independent check: a force at the left mount alone, Newton's laws solved
    for (W, theta), then the right mount's velocity."""
    m, J, s1, s2 = 50.0, 0.021, -0.025, 0.025
    w = 2 * np.pi * 7.0
    W = 1.0 / (-w ** 2 * m)            # -w^2 m W = f
    theta = s1 * 1.0 / (-w ** 2 * J)   # -w^2 J theta = s1 f
    v_right = 1j * w * (W + s2 * theta)
    A = machine_mobility(MachineSet("m", (m,), (J,), ((s1, s2),)), np.array([w]))
    assert np.isclose(A.A22[0, 1, 0], v_right, rtol=1e-14)


def test_rigid_machines_absorb_no_average_power():
    ms = MachineSet("S1", (50.0, 30.0), (0.021, 0.0125), ((-0.025, 0.025), (-0.025, 0.025)))
    A = machine_mobility(ms, OMEGA).full()
    g = np.random.default_rng(0).normal(size=(OMEGA.size, 6)) * (1 + 0.3j)
    p = np.einsum("fi,fij,fj->f", g.conj(), A, g)
    assert np.max(np.abs(p.real)) < 1e-14 * np.max(np.abs(p))


def test_isolator_mobility_is_the_inverse_of_its_lumped_dynamic_stiffness():
    """Eqs. (7)-(12) against the 3-dof chain (end, mass, end) with springs 2K*:
    the mobility between the ends is i w [K - w^2 M]^-1 restricted to them."""
    iso = IsolatorSet("S2", 2, stiffness=2.0e4, mass=0.5, loss_factor=0.05)
    K, M, top, bottom = isolator_matrices(iso)
    A = isolator_mobility(iso, OMEGA)
    ends = np.concatenate([top.indices, bottom.indices])   # rows are unit vectors
    for k, w in enumerate(OMEGA[::50]):
        D = (K - w ** 2 * M).toarray()
        Y = 1j * w * np.linalg.inv(D)[np.ix_(ends, ends)]
        assert np.allclose(A.full()[k * 50], Y, rtol=1e-12, atol=1e-12 * np.abs(Y).max())


def test_isolator_static_stiffness_is_K():
    """Two springs 2K in series: at low frequency the isolator transmits like K."""
    iso = IsolatorSet("S", 1, stiffness=3.0e4, mass=1e-3, loss_factor=0.0)
    w = np.array([1e-2])
    A = isolator_mobility(iso, w)
    # a grounded isolator (output held): input mobility A11 - A12 A22^-1 A21 -> i w / K
    a = A.A11[0, 0, 0] - A.A12[0, 0, 0] ** 2 / A.A22[0, 0, 0]
    assert np.isclose(a, 1j * w[0] / 3.0e4, rtol=1e-9)
