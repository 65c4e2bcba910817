"""The two-port mobility of one substructure over a frequency axis (Eq. 3).

With ``F_1`` the forces applied *on* the substructure at its input ports and
``F_2`` those applied *on* it at its output ports (every force and velocity
vertical, positive downwards),

    v_1 = A11 F_1 + A12 F_2,
    v_2 = A21 F_1 + A22 F_2.

Each block carries a leading frequency axis: ``A11`` is (n_freq, p, p),
``A12`` (n_freq, p, q), ``A21`` (n_freq, q, p), ``A22`` (n_freq, q, q), with p
inputs and q outputs (q = 0 for the last substructure of a chain that ends
free of further substructures).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TwoPort", "diagonal"]


@dataclass(frozen=True)
class TwoPort:
    """Mobility blocks of one substructure, batched over frequency.

    Parameters
    ----------
    A11, A12, A21, A22 : ndarray of complex
        Shapes (F, p, p), (F, p, q), (F, q, p), (F, q, q) [m/(N s)].

    Examples
    --------
    >>> w = np.array([10.0])
    >>> a = (1 / (1j * w * 2.0))[:, None, None]      # a 2 kg mass, one port each side
    >>> TwoPort(a, a, a, a).full().shape
    (1, 2, 2)
    """

    A11: np.ndarray
    A12: np.ndarray
    A21: np.ndarray
    A22: np.ndarray

    def __post_init__(self):
        F, p, p2 = self.A11.shape
        q = self.A22.shape[1]
        if (p != p2 or self.A12.shape != (F, p, q) or self.A21.shape != (F, q, p)
                or self.A22.shape != (F, q, q)):
            raise ValueError("inconsistent two-port block shapes: "
                             f"{self.A11.shape}, {self.A12.shape}, {self.A21.shape}, "
                             f"{self.A22.shape}")

    @property
    def n_freq(self) -> int:
        return self.A11.shape[0]

    @property
    def n_inputs(self) -> int:
        return self.A11.shape[1]

    @property
    def n_outputs(self) -> int:
        return self.A22.shape[1]

    def full(self) -> np.ndarray:
        """The whole mobility ``[[A11, A12], [A21, A22]]``, (F, p + q, p + q)."""
        top = np.concatenate([self.A11, self.A12], axis=2)
        bottom = np.concatenate([self.A21, self.A22], axis=2)
        return np.concatenate([top, bottom], axis=1)

    @classmethod
    def from_full(cls, A: np.ndarray, n_inputs: int) -> "TwoPort":
        """Split a (F, p + q, p + q) mobility after its first ``n_inputs`` ports."""
        p = n_inputs
        return cls(A[:, :p, :p], A[:, :p, p:], A[:, p:, :p], A[:, p:, p:])


def diagonal(values: np.ndarray, n: int) -> np.ndarray:
    """(F, n, n) diagonal matrices with ``values`` (F,) on every diagonal entry."""
    out = np.zeros((values.shape[0], n, n), dtype=complex)
    idx = np.arange(n)
    out[:, idx, idx] = values[:, None]
    return out
