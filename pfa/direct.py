"""The direct solve: all substructures coupled at once (dual assembly), the judge of Eq. (2).

The uncoupled mobilities of S_1 ... S_n form one block-diagonal mobility Y
over every port of the chain (each stage's inputs, then its outputs). The
port forces ``g`` are the external forces ``f`` (on the inputs of S_1) plus
interface forces ``-B^T mu``, where each row of the signed Boolean matrix B
joins an output of S_i (+1) to the matching input of S_{i+1} (-1), or holds a
grounded output of S_n (+1). That form satisfies equilibrium at every
interface by construction: the force on S_{i+1} at the input is ``+mu``, on S_i
at the output ``-mu``. Compatibility ``B v = 0`` with ``v = Y g`` fixes mu:

    (B Y B^T) mu = B Y f,      g = f - B^T mu,      v = Y g.

This is the classical dual (Lagrange-multiplier) assembly of frequency-based
substructuring. It shares no algebra with the recursion: it solves one linear
system of all interface forces per frequency (batched over frequency), and
returns every port's force and velocity, so that the progressive result can
be checked against it to round-off.
"""

from __future__ import annotations

import numpy as np

from .response import ChainResponse
from .twoport import TwoPort

__all__ = ["direct", "boolean_matrix"]


def boolean_matrix(blocks: list[TwoPort]) -> tuple[np.ndarray, list[tuple[slice, slice]]]:
    """The signed Boolean matrix B (n_constraints, n_ports) and each stage's
    (input, output) slices in the global port vector."""
    slices, start = [], 0
    for b in blocks:
        s_in = slice(start, start + b.n_inputs)
        s_out = slice(s_in.stop, s_in.stop + b.n_outputs)
        slices.append((s_in, s_out))
        start = s_out.stop
    rows = []
    for i, b in enumerate(blocks):
        out = np.arange(slices[i][1].start, slices[i][1].stop)
        nxt = (np.arange(slices[i + 1][0].start, slices[i + 1][0].stop)
               if i + 1 < len(blocks) else None)
        for j, o in enumerate(out):
            r = np.zeros(start)
            r[o] = 1.0
            if nxt is not None:
                r[nxt[j]] = -1.0
            rows.append(r)
    B = np.array(rows).reshape(len(rows), start)
    return B, slices


def direct(blocks: list[TwoPort], forces: np.ndarray) -> ChainResponse:
    """Port forces and velocities of a chain by one coupled solve per frequency.

    Same arguments and result as :func:`pfa.progressive.progressive`.
    """
    B, slices = boolean_matrix(blocks)
    F = blocks[0].n_freq
    N = B.shape[1]
    Y = np.zeros((F, N, N), dtype=complex)
    for b, (s_in, s_out) in zip(blocks, slices):
        s = slice(s_in.start, s_out.stop)
        Y[:, s, s] = b.full()
    f = np.zeros((F, N), dtype=complex)
    f[:, slices[0][0]] = np.broadcast_to(np.asarray(forces, dtype=complex),
                                         (F, blocks[0].n_inputs))
    if B.shape[0]:
        YBt = Y @ B.T                                   # (F, N, c)
        S = B @ YBt                                     # (F, c, c)
        rhs = B @ (Y @ f[..., None])                    # (F, c, 1)
        mu = np.linalg.solve(S, rhs)[..., 0]
        g = f - mu @ B
    else:
        g = f
    v = np.einsum("fij,fj->fi", Y, g)
    return ChainResponse([g[:, si] for si, _ in slices], [v[:, si] for si, _ in slices],
                         [g[:, so] for _, so in slices], [v[:, so] for _, so in slices])
