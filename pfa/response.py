"""The forces and velocities at every port of a chain: what every solver returns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ChainResponse"]


@dataclass(frozen=True)
class ChainResponse:
    """Port forces and velocities of a chain S_1 ... S_n over frequency.

    All forces are those applied *on* the substructure named, at the port
    named; forces and velocities are vertical, positive downwards, complex
    amplitudes of ``e^{i omega t}``.

    Attributes
    ----------
    f_in, v_in : list of ndarray (F, p_i)
        Forces [N] and velocities [m/s] at the inputs of each S_i.
    f_out, v_out : list of ndarray (F, q_i)
        At the outputs. Across an interface ``f_out[i] = -f_in[i + 1]``
        (equilibrium) and ``v_out[i] = v_in[i + 1]`` (compatibility); on a
        grounded last stage ``v_out = 0`` and ``f_out`` is the ground's reaction.
    """

    f_in: list
    v_in: list
    f_out: list
    v_out: list

    @property
    def n_stages(self) -> int:
        return len(self.f_in)

    def input_power(self, i: int) -> np.ndarray:
        """``P_i = 1/2 Re(F_i^H v_i)`` at the inputs of stage i (0-based), (F,) [W]: Eq. (1)."""
        return 0.5 * np.real(np.sum(np.conj(self.f_in[i]) * self.v_in[i], axis=1))

    def output_power(self, i: int) -> np.ndarray:
        """Power delivered *by* stage i at its outputs, (F,) [W]."""
        return -0.5 * np.real(np.sum(np.conj(self.f_out[i]) * self.v_out[i], axis=1))
