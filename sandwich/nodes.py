"""Mesh nodes along a span that must fall on given points (ports, patch edges)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["divided"]


def divided(cuts, hmax: float) -> np.ndarray:
    """Nodes from ``cuts[0]`` to ``cuts[-1]`` with every cut a node: each interval between
    consecutive cuts (increasing) divided into equal elements no longer than ``hmax``.

    Examples
    --------
    >>> divided([0.0, 0.25, 1.0], 0.3).round(4).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    cuts = np.asarray(cuts, float)
    nodes = [cuts[0]]
    for a, b in zip(cuts[:-1], cuts[1:]):
        n = max(1, math.ceil((b - a) / hmax - 1e-9))
        nodes.extend(np.linspace(a, b, n + 1)[1:])
    out = np.asarray(nodes)
    out[-1] = cuts[-1]
    return out
