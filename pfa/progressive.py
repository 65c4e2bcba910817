"""The progressive equivalent-mobility method, Eq. (2), vectorised over frequency.

Convention: every force is the one applied *on* the substructure it acts
on, all positive in the same direction (downwards), as Eqs. (3)-(12) are
written (an isolator has ``A12 = +1/(i omega M)``). Joining the outputs of S_i
to the inputs of S_{i+1}:

* equilibrium: the force on S_i at its outputs is minus the force on S_{i+1}
  at its inputs, ``F_i^out = -F_{i+1}``;
* compatibility: ``v_i^out = v_{i+1}``.

With ``A^e_{i+1}`` the equivalent mobility of S_{i+1} loaded by everything
beyond it, ``v_{i+1} = A^e_{i+1} F_{i+1}``, and ``v_i^out = A21 F_i - A22 F_{i+1}``:

    F_{i+1} = T_i F_i,         T_i = (A22_i + A^e_{i+1})^{-1} A21_i,
    v_i     = A^e_i F_i,       A^e_i = A11_i - A12_i (A22_i + A^e_{i+1})^{-1} A21_i.

The bracket carries a PLUS. Eq. (2) as printed has ``[A22 - A^e]``: that is
the recursion for output forces counted as exerted *by* S_i (``A12``, ``A22``
of opposite sign), mixed with blocks written for forces *on* S_i. For a mass
on a grounded spring the printed form gives ``1/(i omega m - k/(i omega))``
instead of ``1/(i omega m + k/(i omega))`` (``tests/test_pfa_closed_forms.py``).

End of the chain: a last stage with no outputs has ``A^e_n = A11_n``; one with
outputs has them grounded (``A^e_{n+1} = 0``, the paper's start value), so
``A^e_n = A11 - A12 A22^{-1} A21``. There is no prescribed base motion here
(the ``N^v`` terms of Eq. (2) vanish with ``v_{n+1} = 0``).

One backward sweep (the ``A^e_i`` and ``T_i``) and one forward sweep (the
``F_i``), each a batched solve over the frequency axis: no Python loop over
frequencies.
"""

from __future__ import annotations

import numpy as np

from .response import ChainResponse
from .twoport import TwoPort

__all__ = ["equivalent_mobilities", "progressive"]


def equivalent_mobilities(blocks: list[TwoPort]) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Backward sweep: ``A^e_i`` (F, p_i, p_i) and ``T_i`` (F, q_i, p_i) for every stage."""
    n = len(blocks)
    Ae = [None] * n
    T = [None] * n
    F = blocks[0].n_freq
    last = blocks[-1]
    next_Ae = np.zeros((F, last.n_outputs, last.n_outputs), dtype=complex)
    for i in range(n - 1, -1, -1):
        b = blocks[i]
        if b.n_outputs == 0:
            T[i] = np.zeros((F, 0, b.n_inputs), dtype=complex)
            Ae[i] = b.A11
        else:
            T[i] = np.linalg.solve(b.A22 + next_Ae, b.A21)
            Ae[i] = b.A11 - b.A12 @ T[i]
        next_Ae = Ae[i]
    return Ae, T


def progressive(blocks: list[TwoPort], forces: np.ndarray) -> ChainResponse:
    """Port forces and velocities of a chain by the progressive method.

    Parameters
    ----------
    blocks : list of TwoPort
        Mobilities of S_1 ... S_n over the same frequencies.
    forces : ndarray (p_1,) or (F, p_1)
        Forces applied on S_1 at its inputs [N].

    Returns
    -------
    ChainResponse

    Examples
    --------
    A 2 kg mass on a grounded spring of 1e4 N/m (the spring: one input, no output):

    >>> w = np.array([50.0])
    >>> a = (1 / (1j * w * 2.0))[:, None, None]
    >>> spring = TwoPort((1j * w / 1e4)[:, None, None], np.zeros((1, 1, 0)),
    ...                  np.zeros((1, 0, 1)), np.zeros((1, 0, 0)))
    >>> r = progressive([TwoPort(a, a, a, a), spring], np.array([1.0]))
    >>> bool(np.isclose(r.v_in[0][0, 0], 1 / (1j * 50 * 2 + 1e4 / (1j * 50))))
    True
    """
    Ae, T = equivalent_mobilities(blocks)
    F = blocks[0].n_freq
    f = np.broadcast_to(np.asarray(forces, dtype=complex), (F, blocks[0].n_inputs))
    f_in, v_in, f_out, v_out = [], [], [], []
    for i, b in enumerate(blocks):
        f_in.append(f)
        v_in.append(_apply(Ae[i], f))
        f_next = _apply(T[i], f)
        f_out.append(-f_next)
        f = f_next
    for i, b in enumerate(blocks):
        v_out.append(v_in[i + 1] if i + 1 < len(blocks)
                     else np.zeros((F, b.n_outputs), dtype=complex))
    return ChainResponse(f_in, v_in, f_out, v_out)


def _apply(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Batched matrix-vector product (F, m, n) x (F, n) -> (F, m)."""
    return np.einsum("fij,fj->fi", A, x)
