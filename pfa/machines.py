"""Rigid machines (substructure S1): mobility, Eqs. (3)-(6), and lumped matrices.

Kinematics (w, forces positive downwards, x along the raft). A machine of
mass m and pitch inertia J about its centre of mass moves with the vertical
displacement W of its centre and a small rotation theta = dw/dx, so a point
at the signed offset s from the centre moves by ``w(s) = W + s theta``. A
vertical force f at s does virtual work ``f (dW + s dtheta)``: it is the
generalised force ``(f, s f)`` on ``(W, theta)``. Newton's laws,
``-omega^2 m W = sum f_k`` and ``-omega^2 J theta = sum s_k f_k``, give the
velocity ``v = i omega w`` at offset s_i under a force at s_j:

    A_ij = (1 / (i omega)) (1/m + s_i s_j / J).

The paper's Eq. (6) is this with the two mounts on *opposite* sides of the
centre, s_1 = -b_1 and s_2 = +b_2: the off-diagonal entry is
``1/m - b_1 b_2 / J``. Two mounts on the same side give ``1/m + b_1 b_2 / J``.
Its second diagonal entry is printed ``1/m + b_1^2/J`` and must read
``1/m + b_2^2/J`` (the same when b_1 = b_2, as in Section 4). With the forces at
the centres (s = 0) the input blocks reduce to Eqs. (4)-(5).

A rigid body stores kinetic energy but dissipates nothing: the time-averaged
power into it is zero, ``Re(g^H A g) = 0`` for every force vector g since A is
1/(i omega) times a real symmetric matrix.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from sandwich.systems import MachineSet

from .twoport import TwoPort

__all__ = ["machine_mobility", "rigid_point_mobility", "machine_matrices"]


def rigid_point_mobility(mass: float, inertia: float, s_a: np.ndarray, s_b: np.ndarray,
                         omega: np.ndarray) -> np.ndarray:
    """Mobility (F, len(s_a), len(s_b)) between points at offsets s_a and s_b of
    one rigid body: ``(1/m + s_a s_b / J) / (i omega)``."""
    s_a, s_b = np.asarray(s_a, float), np.asarray(s_b, float)
    static = 1.0 / mass + np.outer(s_a, s_b) / inertia
    return static[None, :, :] / (1j * np.asarray(omega, float))[:, None, None]


def machine_mobility(machines: MachineSet, omega: np.ndarray) -> TwoPort:
    """The two-port mobility of a set of rigid machines.

    Inputs are the excitation points (one per machine), outputs the mounts,
    machine by machine; machines are not coupled to each other.

    Examples
    --------
    >>> ms = MachineSet("S1", (50.0,), (0.02,), ((-0.025, 0.025),))
    >>> A = machine_mobility(ms, np.array([2 * np.pi]))
    >>> bool(np.isclose(A.A22[0, 0, 1] * 1j * 2 * np.pi, 1 / 50 - 0.025 ** 2 / 0.02))
    True
    """
    omega = np.asarray(omega, float)
    p, q = machines.n_inputs, machines.n_outputs
    F = omega.size
    A = np.zeros((F, p + q, p + q), dtype=complex)
    start = 0
    for k, (m, J, offs) in enumerate(zip(machines.masses, machines.inertias,
                                         machines.mount_offsets)):
        pts = np.concatenate([[machines.force_offsets[k]], offs])
        idx = np.concatenate([[k], p + start + np.arange(len(offs))])
        A[:, idx[:, None], idx[None, :]] = rigid_point_mobility(m, J, pts, pts, omega)
        start += len(offs)
    return TwoPort.from_full(A, p)


def machine_matrices(machines: MachineSet):
    """Lumped matrices of the machines for the full model.

    Returns
    -------
    K, M : sparse (2 n, 2 n)
        Zero stiffness; mass ``diag(m_k, J_k)`` on the dofs ``(W_k, theta_k)``.
    inputs, outputs : sparse (p, 2 n), (q, 2 n)
        Rows giving the displacement at each excitation point and each mount.
    """
    n = machines.n_machines
    M = sp.diags(np.ravel(np.column_stack([machines.masses, machines.inertias])))
    K = sp.csr_matrix((2 * n, 2 * n), dtype=complex)
    rows_in = sp.lil_matrix((n, 2 * n))
    rows_out = sp.lil_matrix((machines.n_outputs, 2 * n))
    j = 0
    for k, offs in enumerate(machines.mount_offsets):
        rows_in[k, 2 * k] = 1.0
        rows_in[k, 2 * k + 1] = machines.force_offsets[k]
        for s in offs:
            rows_out[j, 2 * k] = 1.0
            rows_out[j, 2 * k + 1] = s
            j += 1
    return K, sp.csr_matrix(M), rows_in.tocsr(), rows_out.tocsr()
