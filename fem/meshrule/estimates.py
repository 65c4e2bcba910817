"""Where the modes asked of a sandwich beam lie, and which waves propagate
there, from its section alone: the estimates the default FE mesh
(:mod:`fem.meshrule.rule`) is built on.

A sandwich dispersion estimate per unit width (thick faces, shear-flexible
core, no rotary inertia: Allen's partial deflections) places the highest mode
asked (:func:`wave_estimate`) and each skin's share of the bending there
(:func:`skin_bending_shares`); :func:`shear_lag_length` is the skins' slip
boundary layer, and :func:`roundoff_estimate` the error rounding alone makes
in the lowest eigenvalue of the plane model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sandwich.model import Beam

from ..constitutive import PLANES, LayerModuli
from .calibration import EPS, ROUNDOFF_FACTOR, SPECTRUM_MARGIN

__all__ = ["WaveEstimate", "wave_estimate", "shear_lag_length", "skin_bending_shares",
           "roundoff_estimate"]


def shear_lag_length(beam: Beam) -> float:
    """The length [m] over which the skins' relative axial slip decays from an
    end, ``1 / kappa``, ``kappa^2 = (G_c / t_c) (1 / (E_t t_t) + 1 / (E_b t_b))``
    (the formula of :func:`hsapt.solver.shear_lag_length`, repeated here: the FE
    package does not import HSAPT).

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> gc = Material("gc", 36e9, 0.3, 4400.0); pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    >>> b = Beam("b", 0.3, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 5e-4))
    >>> round(b.length / shear_lag_length(b), 2)
    3.24
    """
    t, c, b = beam.top, beam.core, beam.bottom
    k2 = c.material.G / c.thickness * (1.0 / (t.material.E * t.thickness)
                                       + 1.0 / (b.material.E * b.thickness))
    return 1.0 / math.sqrt(k2)


@dataclass(frozen=True)
class WaveEstimate:
    """Where the highest mode asked lies, from a sandwich dispersion estimate.

    Attributes
    ----------
    n_modes : int
    frequency_hz : float
        Upper estimate of the frequency of mode ``n_modes`` [Hz].
    k_along : float
        The largest wavenumber along the span among the waves that propagate
        at that frequency [rad/m].
    wave : str
        Which wave that is (``flexural``, ``top skin bending``, ``bottom skin
        bending``, ``core shear``).
    k_core : float
        Wavenumber of the through-thickness variation in the core [rad/m].
    """

    n_modes: int
    frequency_hz: float
    k_along: float
    wave: str
    k_core: float

    @property
    def half_wavelength(self) -> float:
        """pi / k_along [m]."""
        return math.pi / self.k_along


def _section(beam: Beam, plane: str):
    """Per unit width: skins' axial (A) and bending (D) stiffness and mass, core
    moduli, and the sandwich's D_0, D_f, S, m."""
    b = beam.width
    out = {}
    for name in ("top", "bottom"):
        layer = getattr(beam, name)
        m = LayerModuli.of(layer.material, plane)
        E1 = m.C11 - m.C12 ** 2 / m.C22  # a thin layer: sigma_yy = 0
        t = layer.thickness
        out[name] = dict(A=E1 * t * b, D=E1 * t ** 3 * b / 12, m=layer.material.rho * t * b, t=t)
    cm = LayerModuli.of(beam.core.material, plane)
    c = beam.core.thickness
    t_t, t_b = beam.top.thickness, beam.bottom.thickness
    d = c + 0.5 * (t_t + t_b)
    At, Ab = out["top"]["A"], out["bottom"]["A"]
    D0 = d * d * At * Ab / (At + Ab) + (cm.C11 - cm.C12 ** 2 / cm.C22) * c ** 3 * b / 12
    Df = out["top"]["D"] + out["bottom"]["D"]
    S = beam.core.material.G * b * d * d / c
    mc = beam.core.material.rho * c * b
    return out, dict(D0=D0, Df=Df, S=S, m=beam.mass_per_length, mc=mc, c=c,
                     C22=cm.C22 * b, G=beam.core.material.G, rho_c=beam.core.material.rho)


def _flexural_omega2(k: float, sec) -> float:
    """omega^2 of the sandwich's flexural wave of wavenumber k (thick faces,
    shear-flexible core, no rotary inertia: Allen's partial deflections)."""
    D0, Df, S, m = sec["D0"], sec["Df"], sec["S"], sec["m"]
    return k ** 4 * (Df + D0 * S / (S + k * k * D0)) / m


def _flexural_k(omega2: float, sec) -> float:
    """Inverse of :func:`_flexural_omega2` (it increases with k)."""
    lo, hi = 0.0, 1.0
    while _flexural_omega2(hi, sec) < omega2:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _flexural_omega2(mid, sec) < omega2 else (lo, mid)
        if hi - lo <= 1e-12 * hi:
            break
    return hi


def _nth_branch_frequency(beam: Beam, n: int, plane: str) -> float:
    """The n-th lowest frequency [Hz] of a simply supported beam counted over
    approximate branches, each at the wavenumbers ``j pi / L``: flexural
    (:func:`_flexural_omega2`), axial (skins together), sliding and thickness
    (skins against each other on the core's shear and transverse stiffness,
    each skin carrying a third of the core's mass) and the core's own layer
    modes between the skins (shear and compressional, ``m pi / c`` across
    its depth, m >= 1)."""
    skins, sec = _section(beam, plane)
    L, c, b = beam.length, sec["c"], beam.width
    cm = LayerModuli.of(beam.core.material, plane)
    rho_c = beam.core.material.rho
    mt, mb = (skins[s]["m"] + sec["mc"] / 3 for s in ("top", "bottom"))
    A = skins["top"]["A"] + skins["bottom"]["A"]
    Dr = max(skins["top"]["D"] / mt, skins["bottom"]["D"] / mb)
    Ar = max(skins["top"]["A"] / mt, skins["bottom"]["A"] / mb)
    slide = sec["G"] * b / c * (1 / mt + 1 / mb)
    thick = sec["C22"] / c * (1 / mt + 1 / mb)
    w2 = []
    for j in range(0, n + 1):
        k = j * math.pi / L
        if j:
            w2 += [_flexural_omega2(k, sec), k * k * A / sec["m"]]
        w2 += [slide + k * k * Ar, thick + k ** 4 * Dr]
        for m in range(1, n + 1):
            ky = m * math.pi / c
            w2 += [(ky * ky * cm.G + k * k * cm.C11) / rho_c,
                   (ky * ky * cm.C22 + k * k * cm.G) / rho_c]
    w2 = sorted(w2)
    return math.sqrt(w2[n - 1]) / (2 * math.pi)


def wave_estimate(beam: Beam, n_modes: int, edges=("free", "free"),
                  plane: str = "strain") -> WaveEstimate:
    """Estimate the highest frequency asked and the shortest waves there.

    The n-th elastic mode lies at or below the n-th flexural one (axial,
    sliding and thickness modes only interleave below it), whose wavenumber
    is ``(n + delta) pi / L`` (``delta = 0`` simply supported at both ends, 1
    otherwise, conservatively). Its frequency is taken from the sandwich
    flexural dispersion (thick faces, shear-flexible core, no rotary inertia;
    the plane model's flexural branch lies below it, so this errs high), or,
    when lower, ``SPECTRUM_MARGIN`` times the (n + delta)-th frequency counted
    over every approximate branch (:func:`_nth_branch_frequency`; where
    thickness and core modes crowd the spectrum, as in short thick beams,
    the flexural bound alone was 1.7 MHz for the 40th mode of a beam whose
    40th mode is at 30 kHz). At
    that frequency the shortest waves along the span are the largest of

    * the flexural wavenumber itself;
    * each skin's own bending wave on the core's transverse stiffness,
      ``k^4 = (omega^2 m_s' - C22_c / c) / D_s`` with ``m_s' = m_s + m_c / 3``,
      once it propagates (above the skins' thickness resonance);
    * the core's shear wave ``omega sqrt(rho_c / G_c)``.

    Through the core the variation has the wavenumber
    ``max(k_along, omega sqrt(rho_c / G_c))``: the core's shear wave across
    its depth, or the decay of the shortest wave away from the skins.

    Parameters
    ----------
    beam : Beam
    n_modes : int
    edges : (str, str)
    plane : str

    Returns
    -------
    WaveEstimate

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> gc = Material("gc", 36e9, 0.3, 4400.0); pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    >>> b = Beam("b", 0.3, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 5e-4))
    >>> w = wave_estimate(b, 1, ("simply-supported", "simply-supported"))
    >>> round(w.frequency_hz), w.wave        # exact plane strain: 324.6 Hz
    (325, 'flexural')
    """
    if plane not in PLANES:
        raise ValueError(f"unknown plane {plane!r}; choose from {', '.join(PLANES)}")
    skins, sec = _section(beam, plane)
    delta = 0 if tuple(edges) == ("simply-supported", "simply-supported") else 1
    k_n = (n_modes + delta) * math.pi / beam.length
    w2 = min(_flexural_omega2(k_n, sec),
             (SPECTRUM_MARGIN * 2 * math.pi * _nth_branch_frequency(beam, n_modes + delta, plane)) ** 2)
    cands = {"flexural": _flexural_k(w2, sec),
             "core shear": math.sqrt(w2 * sec["rho_c"] / sec["G"])}
    spring = sec["C22"] / sec["c"]
    for name in ("top", "bottom"):
        s = skins[name]
        excess = w2 * (s["m"] + sec["mc"] / 3) - spring
        if excess > 0:
            cands[f"{name} skin bending"] = (excess / s["D"]) ** 0.25
    wave = max(cands, key=cands.get)
    k = cands[wave]
    return WaveEstimate(n_modes=int(n_modes), frequency_hz=math.sqrt(w2) / (2 * math.pi),
                        k_along=k, wave=wave, k_core=max(k, cands["core shear"]))


def skin_bending_shares(beam: Beam, k: float, plane: str = "strain") -> dict:
    """Share of each skin's own bending in the flexural stiffness at wavenumber
    k, ``D_i / (D_f + D_0 S / (S + k^2 D_0))`` (the partial deflections of
    :func:`_flexural_omega2`)."""
    skins, sec = _section(beam, plane)
    D0, Df, S = sec["D0"], sec["Df"], sec["S"]
    total = Df + D0 * S / (S + k * k * D0)
    return {name: skins[name]["D"] / total for name in ("top", "bottom")}


def _first_mode_half_waves(edges) -> float:
    """k_1 L / pi of the first elastic flexural mode of an Euler-Bernoulli beam
    with these ends (rounded down: 0.59 clamped-free, 1.0 simply supported,
    1.25 simply supported with free or clamped, 1.5 free-free or clamped-clamped)."""
    held = {"clamped": "c", "clamped-skins": "c", "free": "f", "simply-supported": "s"}
    a, b = sorted(held[e] for e in edges)
    return {("c", "f"): 0.59, ("s", "s"): 1.0, ("c", "s"): 1.25, ("f", "s"): 1.25,
            ("c", "c"): 1.5, ("f", "f"): 1.5}[(a, b)]


def roundoff_estimate(beam: Beam, ny_skin: int, ny_core: int, edges=("free", "free"),
                      plane: str = "strain") -> float:
    """Relative error of the lowest eigenvalue from rounding alone, estimated
    as ``ROUNDOFF_FACTOR * EPS * lambda_max / lambda_1``.

    ``lambda_max = max_layers C11 / (rho h_y^2)`` (``h_y`` the layer's
    element height) stands for the stiffest element mode, ``lambda_1`` the
    lowest flexural one at the first mode's wavenumber of an
    Euler-Bernoulli beam with the same ends (:func:`_first_mode_half_waves`). A slender beam's
    stiffness matrix is ill-conditioned: the eigensolver's shift-invert loses
    about ``log10(lambda_max / lambda_1)`` digits. Measured on the Appendix B
    section stretched to 5 m and 20 m (q9, one element through each skin),
    the lowest frequency's error, erratic under refinement, is 0.3-0.6 times
    ``EPS * lambda_max / lambda_1``; see :mod:`fem.meshrule.calibration`.
    """
    _, sec = _section(beam, plane)
    lam_max = 0.0
    for name, n in (("top", ny_skin), ("bottom", ny_skin), ("core", ny_core)):
        layer = getattr(beam, name)
        m = LayerModuli.of(layer.material, plane)
        lam_max = max(lam_max, m.C11 / layer.material.rho / (layer.thickness / n) ** 2)
    k1 = _first_mode_half_waves(edges) * math.pi / beam.length
    return ROUNDOFF_FACTOR * EPS * lam_max / _flexural_omega2(k1, sec)
