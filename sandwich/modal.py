"""What every modal solver returns, and the model-independent tools that read it.

A :class:`ModalSolution` holds complex eigenvalues ``lambda_n`` [rad^2/s^2]
and evaluates mass-normalised skin mode shapes anywhere along the span. From
those, with the same definitions for every model:

* ``f_n = sqrt(Re lambda_n) / (2 pi)`` [Hz] and ``eta_n = Im lambda_n / Re lambda_n``
  (Eq. 36 of the paper);
* the *kind* of each mode (:func:`classify`);
* the modal assurance criterion between two sets of shapes and a pairing of
  the modes of two models by it (:func:`mac_matrix`, :func:`pair_modes`).

Nothing here knows any physics of a particular model, so that ``hsapt`` and
``fem`` can each be judged by the other through it.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from .model import Beam

__all__ = ["SkinShapes", "ModalSolution", "classify", "KINDS", "KIND_THRESHOLD",
           "mac_matrix", "pair_modes", "classify_fractions", "skin_lever", "orientation_signs", "ModePair", "frequency_hz", "loss_factor",
           "negative_loss_warnings"]

#: Mode kinds, with their definitions (see :func:`classify`).
KINDS = ("flexural", "axial", "thickness", "sliding", "rigid", "mixed")

#: A mode is of one kind when that pattern holds at least this fraction of the
#: skins' kinetic energy (see :func:`classify`); otherwise it is ``mixed``.
KIND_THRESHOLD = 0.6


def frequency_hz(eigenvalues: np.ndarray) -> np.ndarray:
    """f = sqrt(Re lambda) / (2 pi) [Hz]; a tiny negative Re lambda (rigid) gives 0."""
    lam = np.asarray(eigenvalues)
    return np.sqrt(np.clip(lam.real, 0.0, None)) / (2.0 * np.pi)


def loss_factor(eigenvalues: np.ndarray) -> np.ndarray:
    """eta = Im lambda / Re lambda; 0 where Re lambda is 0 (rigid modes)."""
    lam = np.asarray(eigenvalues, dtype=complex)
    out = np.zeros(lam.shape)
    nz = lam.real > 0
    out[nz] = lam.imag[nz] / lam.real[nz]
    return out


@dataclass(frozen=True)
class SkinShapes:
    """Skin mid-line displacements of several modes at points x.

    ``w_t, w_b, u_t, u_b`` are arrays (n_modes, n_points), complex in general;
    w is positive downwards (the paper's convention), u along x.
    """

    x: np.ndarray
    w_t: np.ndarray
    w_b: np.ndarray
    u_t: np.ndarray
    u_b: np.ndarray

    def stacked(self, components=("w_t", "w_b", "u_t", "u_b")) -> np.ndarray:
        """(n_modes, n_components * n_points) concatenation for MAC."""
        return np.concatenate([getattr(self, c) for c in components], axis=1)

    def select(self, index) -> "SkinShapes":
        return SkinShapes(self.x, self.w_t[index], self.w_b[index], self.u_t[index],
                          self.u_b[index])


class ModalSolution(ABC):
    """Modes of a beam from one model.

    Subclasses fill the attributes and implement :meth:`skin_shapes`.

    Attributes
    ----------
    model : str
        ``"hsapt"`` or ``"fem"``.
    beam : Beam
    edges : (str, str)
        Left and right edge conditions.
    eigenvalues : ndarray of complex
        lambda_n [rad^2/s^2] in ascending order of Re lambda, rigid modes first.
    labels : list of str
        ``rigid-axial``, ``rigid-translation``, ``rigid-rotation`` for rigid
        modes, else the kind.
    discretization : dict
        What the model was discretized with (JSON-ready).
    completeness : sandwich.spectrum.Completeness or None
        How the list was shown to hold the lowest modes with none missing.
    warnings : list of str
        What the user must know about these numbers (a mesh that cannot
        resolve the modes asked, a negative loss factor); empty when none.
    """

    model: str
    beam: Beam
    edges: tuple[str, str]
    eigenvalues: np.ndarray
    labels: list[str]
    discretization: dict
    completeness = None
    warnings: tuple = ()

    @abstractmethod
    def skin_shapes(self, x: np.ndarray) -> SkinShapes:
        """Mass-normalised skin displacements of every mode at points x [m]."""

    # ------------------------------------------------------------ derived
    @property
    def n_modes(self) -> int:
        return len(self.eigenvalues)

    @property
    def frequency_hz(self) -> np.ndarray:
        return frequency_hz(self.eigenvalues)

    @property
    def loss_factor(self) -> np.ndarray:
        return loss_factor(self.eigenvalues)

    @property
    def kinds(self) -> list[str]:
        return ["rigid" if l.startswith("rigid") else l for l in self.labels]

    @property
    def elastic(self) -> np.ndarray:
        """Indices of the elastic (non-rigid) modes."""
        return np.array([i for i, k in enumerate(self.kinds) if k != "rigid"], dtype=int)

    def sample_points(self, n: int = 201) -> np.ndarray:
        return np.linspace(0.0, self.beam.length, n)

    def kind_fractions(self, n_points: int = 201) -> list[dict[str, float]]:
        lever = skin_lever(self.beam)
        return [classify_fractions(s, lever) for s in _split(self.skin_shapes(self.sample_points(n_points)))]

    def to_dict(self) -> dict:
        """JSON-ready summary: the ``modes`` list of the CLI contract and metadata."""
        fr = self.kind_fractions()
        f, eta = self.frequency_hz, self.loss_factor
        modes = []
        for i, lam in enumerate(self.eigenvalues):
            modes.append({
                "index": i + 1,
                "frequency_hz": float(f[i]),
                "loss_factor": float(eta[i]),
                "kind": self.kinds[i],
                "label": self.labels[i],
                "eigenvalue": [float(lam.real), float(lam.imag)],
                "kind_fractions": {k: round(v, 6) for k, v in fr[i].items()},
            })
        return {
            "model": self.model,
            "beam": self.beam.name,
            "bc": list(self.edges),
            "discretization": self.discretization,
            "completeness": None if self.completeness is None else self.completeness.to_dict(),
            "warnings": list(self.warnings),
            "modes": modes,
        }


def negative_loss_warnings(solution: "ModalSolution") -> list[str]:
    """A warning for every elastic mode with a negative loss factor.

    With every layer's loss modulus non-negative, ``Im K`` is positive
    semi-definite and every eigenvalue of the discrete pencil has
    ``Im lambda >= 0``: a negative loss factor is an error of the computation
    (round-off of a mode that barely shears a lossy layer, or a mesh that
    cannot carry the mode), never physics.
    """
    eta = solution.loss_factor
    out = []
    for i in np.flatnonzero(eta < 0.0):
        if solution.labels and solution.labels[i].startswith("rigid"):
            continue
        out.append(f"mode {i + 1} ({solution.frequency_hz[i]:.6g} Hz) has a negative loss factor "
                   f"{eta[i]:.3g}: with non-negative layer loss factors this is a numerical "
                   "error, not damping (at round-off size, read it as 0)")
    return out


# ---------------------------------------------------------------- kinds
def classify_fractions(shapes: SkinShapes, lever: float) -> dict[str, float]:
    """Fractions of the four skin motion patterns of one mode.

    The skins' velocities split into four orthogonal patterns:

    * ``flexural``: mean deflection (w_t + w_b)/2 (skins move vertically together);
    * ``thickness``: half difference (w_t - w_b)/2 (vertically against each other);
    * ``axial``: mean axial displacement (u_t + u_b)/2 (horizontally together);
    * ``sliding``: the part of (u_t - u_b)/2 that the bending slope does not
      explain (horizontally against each other).

    In a flexural mode the skins also slide against each other by the rotation
    of the section: at most u_t - u_b = h w', with ``lever`` h the distance
    between the skin mid-lines (plane sections, z downwards), less where the
    core shears. The least-squares multiple ``a w'`` of the slope in
    (u_t - u_b)/2, with ``a`` clipped to [0, h/2], is that bending-induced
    part and counts as flexural; the rest is sliding.

    Each fraction is the pattern's squared L2 norm along the span over the sum
    of the four (for equal skins: its share of the skins' kinetic energy), so
    the four add up to one. ``shapes`` holds one mode (arrays of shape
    (n_points,)) sampled on a uniform grid.
    """
    x = shapes.x
    wt, wb, ut, ub = (np.asarray(a, dtype=complex).ravel() for a in
                      (shapes.w_t, shapes.w_b, shapes.u_t, shapes.u_b))
    wf = 0.5 * (wt + wb)
    wth = 0.5 * (wt - wb)
    ua = 0.5 * (ut + ub)
    us = 0.5 * (ut - ub)
    # part of the sliding explained by the rotation of the section (least squares)
    slope = np.gradient(wf, x)
    denom = np.vdot(slope, slope).real
    coef = (np.vdot(slope, us) / denom).real if denom > 0 else 0.0
    us_bend = float(np.clip(coef, 0.0, 0.5 * lever)) * slope
    us_free = us - us_bend
    energy = {
        "flexural": _sq(wf) + _sq(us_bend),
        "thickness": _sq(wth),
        "axial": _sq(ua),
        "sliding": _sq(us_free),
    }
    total = sum(energy.values())
    if total == 0:
        return {k: 0.0 for k in energy}
    return {k: v / total for k, v in energy.items()}


def classify(shapes: SkinShapes, lever: float, threshold: float = KIND_THRESHOLD) -> str:
    """The kind of one mode: the dominant pattern, or ``mixed`` below the threshold."""
    fr = classify_fractions(shapes, lever)
    kind, share = max(fr.items(), key=lambda kv: kv[1])
    return kind if share >= threshold else "mixed"


def orientation_signs(shapes: SkinShapes, fraction: float = 0.5) -> np.ndarray:
    """The sign (+-1) of each mode that makes it point the conventional way.

    Scanning the samples in the order of :meth:`SkinShapes.stacked` (w_t, w_b,
    u_t, u_b, each along x), the first one whose magnitude reaches ``fraction``
    of the mode's largest gets a positive real part. Unlike "the largest sample
    is positive", this does not flip with round-off for modes whose largest
    samples are equal and opposite (an antisymmetric mode of a symmetric beam).
    """
    s = shapes.stacked()
    mag = np.abs(s)
    first = np.argmax(mag >= fraction * mag.max(axis=1, keepdims=True), axis=1)
    sign = np.sign(s[np.arange(s.shape[0]), first].real)
    sign[sign == 0] = 1.0
    return sign


def skin_lever(beam: Beam) -> float:
    """Distance between the skin mid-lines, d_t/2 + c + d_b/2 [m]."""
    return 0.5 * beam.top.thickness + beam.core.thickness + 0.5 * beam.bottom.thickness


def _sq(a: np.ndarray) -> float:
    return float(np.vdot(a, a).real)


def _split(s: SkinShapes) -> list[SkinShapes]:
    return [s.select(i) for i in range(s.w_t.shape[0])]


# ---------------------------------------------------------------- MAC
def mac_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """MAC_ij = |a_i^H b_j|^2 / ((a_i^H a_i)(b_j^H b_j)) for rows a_i, b_j."""
    a = np.atleast_2d(a)
    b = np.atleast_2d(b)
    num = np.abs(np.conj(a) @ b.T) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=1), np.sum(np.abs(b) ** 2, axis=1))
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(den > 0, num / den, 0.0)
    return out


@dataclass(frozen=True)
class ModePair:
    """Mode ``i`` of the first model paired with mode ``j`` of the second."""

    i: int
    j: int
    mac: float


def pair_modes(first: ModalSolution, second: ModalSolution, *, n_points: int = 201,
               components=("w_t", "w_b", "u_t", "u_b"), min_mac: float = 0.0,
               include_rigid: bool = False) -> list[ModePair]:
    """Pair the modes of two models by the MAC of their skin shapes.

    Shapes are sampled at ``n_points`` common points along the span and the
    ``components`` (any of ``w_t, w_b, u_t, u_b``) concatenated. The pairs are
    the one-to-one assignment of largest total MAC (the Hungarian method,
    ``scipy.optimize.linear_sum_assignment``; with unequal numbers of modes, as
    many pairs as the smaller model has): where two modes of one model share a
    shape with one of the other, it does not let the first good pair steal a
    mode that a second pair needs, as taking pairs by decreasing MAC would.
    Pairs below ``min_mac`` are dropped. Returned in the order of the first
    model's modes.
    """
    if abs(first.beam.length - second.beam.length) > 1e-12 * first.beam.length:
        raise ValueError("the two solutions are of beams of different lengths")
    x = np.linspace(0.0, first.beam.length, n_points)
    ia = first.elastic if not include_rigid else np.arange(first.n_modes)
    ib = second.elastic if not include_rigid else np.arange(second.n_modes)
    A = first.skin_shapes(x).stacked(components)[ia]
    B = second.skin_shapes(x).stacked(components)[ib]
    mac = mac_matrix(A, B)
    from scipy.optimize import linear_sum_assignment

    rows, cols = linear_sum_assignment(mac, maximize=True)
    pairs = [ModePair(int(ia[r]), int(ib[c]), float(mac[r, c]))
             for r, c in zip(rows, cols) if mac[r, c] >= min_mac]
    return sorted(pairs, key=lambda p: p.i)
