"""Default FE meshes that follow the beam, and warnings for meshes that cannot
resolve the modes asked.

:func:`default_mesh` (``(nx, ny_skin, ny_core)``) replaces a rule that ignored
the beam (``nx = max(40, 12 (n + 2))``): on Appendix B stretched to 100 m that
mesh made elements 1400 times as long as the skins are thick. The rule here
estimates where the highest mode asked lies (:func:`wave_estimate`: the n-th
mode lies at or below the n-th flexural one, and at most ``SPECTRUM_MARGIN``
times the n-th frequency counted over approximate flexural, axial, sliding,
thickness and core-layer branches) and the shortest wave that propagates
there (flexural; each skin bending on the core's transverse stiffness above
its thickness resonance; the core's shear wave). For q9, nx is the largest of

* ``Q9_PER_HALF_WAVE (1 + s_b)`` elements per half-wavelength of that wave,
  times ``CLAMPED_FACTOR`` with a clamped end (``s_b``: the skins' share of
  the flexural stiffness by their own bending, :func:`skin_bending_shares`);
* ``Q9_PER_SHEAR_LAG`` per shear-lag length (:func:`shear_lag_length`);
* element length at most ``Q9_SKIN_ASPECT`` times the thinnest skin, and at
  most ``Q9_BENDING_ASPECT / s_i`` times skin i (its bending share ``s_i``);
* 20;

through the core ``Q9_CORE_PER_HALF_WAVE`` layers, and through the thicker
skin ``Q9_SKIN_PER_HALF_WAVE`` layers, per half-wavelength of the
through-thickness variation (``max(k_along, omega sqrt(rho_c / G_c))``); at
least 2 and 1. Bilinear elements get ``BILINEAR_FACTOR`` = 2 times as many
in every direction. A mesh is cut at ``MAX_DOFS`` unknowns, with warnings.
:func:`adequacy` says, for any mesh, which of these it falls short of, with
the ``--nx``/``--ny-core`` that would do, and (:func:`roundoff_estimate`)
when the beam is too slender for the plane model in double precision.

The study (``benchmarks/meshrule_study.py``)
---------------------------------------------
Target, q9, simply supported, against the exact plane-elasticity solution
(:mod:`fem.exact`): every requested frequency within 1e-3 relative, every
loss factor within 1e-2 (of ``max(|eta|, 0.01 max eta_layer)``); modes
paired by the nearest complex eigenvalue. Eight beams across the documented
ranges (L, top skin / core E, G, rho, eta, c / bottom skin):

==============  ==========================================================
appB            0.3 m, glass-ceramic 0.5 / 50, 20 MPa, 52, 0.05, 19 mm / same
asym            0.5 m, Al 1.2 / 80, 25 MPa, 80, 0.08, 15 mm / glass-epoxy 0.6
thin_long       2 m, Al 0.2 / 5, 2 MPa, 30, 0.5, 3 mm / CFRP 0.2
thick_short     0.1 m, steel 5 / 500, 180 MPa, 300, 0.1, 60 mm / steel 5
stiff_thin      1 m, steel 0.5 / 500, 150 MPa, 200, 0.02, 10 mm / Al 2
soft_thick      0.5 m, CFRP 1 / 5, 1.5 MPa, 40, 0.3, 60 mm / CFRP 1
gfrp_mid        1 m, glass-epoxy 2 / 100, 35 MPa, 100, 0.05, 30 mm / same
short_thinskin  0.1 m, Al 0.2 / 20, 8 MPa, 60, 0.2, 3 mm / glass-ceramic 0.2
==============  ==========================================================

* Elements per half-wavelength: with 4 (the first draft) the 10th
  frequency was off by up to 7.3e-3 (soft_thick; 6.3e-3 short_thinskin),
  falling like h^2.5-2.9 (1.5x: 2.7e-3, 2x: 1.3e-3); hence 10. A beam
  Hypothesis found (1 m, 3.9 mm steel skins on a 31 mm, 5 MPa core: skins
  bending on their own, ``s_b`` = 0.64) kept 2.6e-3 at 10.5 per
  half-wave and 5.3e-4 at 21, hence the ``(1 + s_b)`` factor and the
  bending aspect cap (its 4th mode: 1.3e-3 with the cap alone, 5.4e-4 with
  both).
* Through the core: soft_thick, 40 modes, 5 core layers (2 per half-wave)
  1.6e-3, 10 layers 8.4e-4; appB 2 layers 1.7e-3 and eta 9.3e-3, 5 layers
  1.5e-4: hence 3 per half-wave. Through the skins: thick_short (5 mm steel),
  10 modes, one layer 2.9e-3 whatever the core layers, two layers 2.8e-4:
  hence 6 per half-wave through a skin.
* Skin aspect: thin_long (L / t = 10^4), 10 modes: h / t = 100: 3.9e-4,
  40: 1.7e-4, 20: 3.6e-5; stiff_thin h / t = 100: 1.2e-4. The cap of 100
  keeps the aspect from mattering at 1e-3.
* With the rule (final constants), largest errors over the requested modes:

  ==============  =================  =================  ==================
  beam            10 modes: df, deta  mesh               40 modes: df, deta
  ==============  =================  =================  ==================
  appB            2.5e-4, 1.2e-4     (103, 1, 2)        6.1e-5, 7.4e-5 (388, 1, 7)
  asym            2.2e-4, 4.1e-4     (111, 1, 2)
  thin_long       4.0e-4, 8.9e-4     (101, 1, 2)
  thick_short     2.8e-4, 2.3e-4     (66, 2, 7)
  stiff_thin      1.0e-4, 1.9e-4     (104, 1, 2)        2.9e-4, 5.4e-4 (527, 1, 2)
  soft_thick      3.9e-4, 4.3e-4     (136, 1, 4)        2.6e-4, 9.0e-5 (344, 1, 8)
  gfrp_mid        6.3e-5, 9.5e-5     (104, 1, 2)
  short_thinskin  3.8e-4, 7.3e-4     (123, 1, 2)        2.8e-4, 3.5e-4 (548, 1, 3)
  ==============  =================  =================  ==================

  And 40 random beams across the documented ranges (log-uniform skin and
  core thicknesses and core E, G / E 0.25-0.45, rho 30-300, eta 0-0.5, any
  two skins, L 0.1-2 m, 1-12 modes; seed 2026): every frequency within
  4.8e-4, every loss factor within 1.0e-3.

  (40 modes of thick_short are not in the table: :mod:`fem.exact` itself
  fails there, its transfer-matrix product overflowing, with duplicated and
  missed roots above about 17 kHz.)
* Clamped and free ends, against the same beam on a mesh twice as fine in
  every direction, 10 modes: free-free within 8.4e-4 (soft_thick; others
  1.2e-4 to 5.4e-4). Clamped ends converge at about order 2 (the corner
  singularity): with the free-end rule clamped-clamped differed by up to
  2.1e-3 (thin_long), 1.2e-3 (soft_thick), 1.1e-3 (stiff_thin); with 1.8
  times more 8.2e-4, 3.7e-4, 3.6e-4; with ``CLAMPED_FACTOR`` = 2.2 5.8e-4
  (thin_long) and 2.6e-4 (stiff_thin), so an error of about 8e-4 at order
  1.7. Cantilever (clamped-free) within 4.3e-4, except thin_long: 2.1e-3 at
  199 elements and 1.5e-3 at 111, not converging: rounding (below).
* Rounding. The plane model of a slender beam is ill-conditioned: the
  stiffest element mode through a skin lies ``lambda_max / lambda_1`` above
  the first eigenvalue, and shift-invert loses that many digits. Appendix B
  stretched to 5 m: the first frequency's error is 3e-5 to 7e-5, erratic
  under refinement (nx = 54, 109, 218); 20 m: 1.2e-2, -2.1e-2, -1.6e-2
  (nx = 216, 433, 866); the estimate ``0.6 eps lambda_max / lambda_1`` is
  5.3e-5 and 1.4e-2. At 100 m it is 8 (free ends: the negative loss factors
  and 50 % errors of issue 9 come from here, not only from the mesh). No
  mesh cures it; :func:`adequacy` says so above 1e-3. Within the documented
  ranges it bites for a 2 m cantilever with 0.2 mm skins on a 3 mm core
  (estimate 3.2e-3; measured above).
* Bilinear elements (twice q9's elements in every direction, the same
  nodes), 10 modes, appB / asym / soft_thick: q4i 3.6e-3 / 1.4e-3 / 1.1e-3
  in frequency, loss factors within 6.3e-4: the stated target for q4i is
  5e-3 and 1e-2. q4 3.2e-2 / 6.1e-2 / 1.0e-1 (loss factors up to 0.18),
  q4-bbar 3.1e-2 (appB) and 8.7e-2 (soft_thick): they lock in the bending
  of the skins, the default mesh has no target for them, and
  :func:`adequacy` says so for every q4 or q4-bbar mesh.
* Clamped and free-end figures above were measured before the
  ``(1 + s_b)`` factor was added, which only adds elements.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sandwich.model import Beam

from .constitutive import PLANES, LayerModuli
from .elements import ELEMENTS

__all__ = ["default_mesh", "mesh_plan", "adequacy", "MeshPlan", "WaveEstimate",
           "wave_estimate", "shear_lag_length", "roundoff_estimate", "skin_bending_shares",
           "dofs", "negative_loss_factor_warning", "Q9_PER_HALF_WAVE", "CLAMPED_FACTOR",
           "Q9_PER_SHEAR_LAG", "Q9_SKIN_ASPECT", "Q9_BENDING_ASPECT", "Q9_CORE_PER_HALF_WAVE",
           "Q9_SKIN_PER_HALF_WAVE", "BILINEAR_FACTOR", "MAX_DOFS", "TARGET", "TARGET_Q4I",
           "LOCKING"]

#: Accuracy the default q9 mesh aims at (simply supported, against :mod:`fem.exact`):
#: every requested frequency within ``freq`` relative and every loss factor
#: within ``eta`` relative (of ``max(|eta_exact|, 0.01 max eta_layer)``).
TARGET = {"freq": 1e-3, "eta": 1e-2}

#: q9 elements per half-wavelength of the shortest wave at the highest frequency asked.
Q9_PER_HALF_WAVE = 10.0
#: With a clamped end (``clamped`` or ``clamped-skins``) the stress is singular at
#: the corners of the end face and q9 converges at about order 2: this many
#: times more elements per half-wavelength.
CLAMPED_FACTOR = 2.2
#: q9 elements per shear-lag length (the skins' slip boundary layer at clamped or free ends).
Q9_PER_SHEAR_LAG = 2.0
#: Largest q9 element length over the thinnest skin's thickness.
Q9_SKIN_ASPECT = 100.0
#: Largest q9 element length over a skin's thickness, times that skin's share of
#: the flexural stiffness by its own bending (:func:`skin_bending_shares`): thick
#: skins on a soft core bend on their own, where q9 with one layer locks.
Q9_BENDING_ASPECT = 2.0
#: q9 element layers through the core per half-wavelength of the through-thickness
#: variation (the core's shear wave, or the decay of the shortest wave along the span).
Q9_CORE_PER_HALF_WAVE = 3.0
#: q9 element layers through the thicker skin per half-wavelength of the same
#: variation (thick skins on a stiff core need two layers sooner than the core
#: rule would say: 5 mm steel skins at 14 kHz).
Q9_SKIN_PER_HALF_WAVE = 6.0
#: At least this many q9 layers through the core, and through each skin.
Q9_MIN_CORE, Q9_MIN_SKIN = 2, 1
#: The bilinear elements (q4, q4-bbar, q4i) get this many times q9's elements in
#: every direction (the same nodes).
BILINEAR_FACTOR = 2
#: The estimated frequency of mode n is the lower of the n-th flexural mode and
#: this factor times the n-th frequency counted over every branch
#: (:func:`_nth_branch_frequency`).
SPECTRUM_MARGIN = 1.25
#: Elements with no accuracy target: they lock (see the module docstring).
LOCKING = ("q4", "q4-bbar")
#: Accuracy the default q4i mesh aims at (looser: it is bilinear).
TARGET_Q4I = {"freq": 5e-3, "eta": 1e-2}
#: Machine epsilon, and the factor of the rounding estimate (:func:`roundoff_estimate`).
EPS, ROUNDOFF_FACTOR = 2.2e-16, 0.6
#: Largest number of unknowns of a default mesh (2 per node).
MAX_DOFS = 300_000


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


def dofs(element: str, nx: int, ny_skin: int, ny_core: int) -> int:
    """Number of unknowns (2 per node, before the edge conditions) of a mesh."""
    ny = 2 * ny_skin + ny_core
    if element == "q9":
        return 2 * (2 * nx + 1) * (2 * ny + 1)
    return 2 * (nx + 1) * (ny + 1)


@dataclass(frozen=True)
class MeshPlan:
    """A default mesh and why it is what it is.

    Attributes
    ----------
    element : str
    mesh : (int, int, int)
        (nx, ny_skin, ny_core).
    wave : WaveEstimate
    nx_needs : dict
        The element count along the span each criterion asks for (q9
        elements, before the bilinear factor): ``half-wave``, ``shear-lag``,
        ``skin aspect``, ``skin bending``, ``minimum``.
    dofs : int
        Unknowns of the mesh.
    capped : bool
        True when :data:`MAX_DOFS` made the mesh coarser than the criteria ask.
    warnings : list of str
        :func:`adequacy` of the mesh: empty unless capped, or the beam too
        slender for the FE model in double precision (:func:`roundoff_estimate`).
    """

    element: str
    mesh: tuple[int, int, int]
    wave: WaveEstimate
    nx_needs: dict
    dofs: int
    capped: bool
    warnings: list = field(default_factory=list)


def skin_bending_shares(beam: Beam, k: float, plane: str = "strain") -> dict:
    """Share of each skin's own bending in the flexural stiffness at wavenumber
    k, ``D_i / (D_f + D_0 S / (S + k^2 D_0))`` (the partial deflections of
    :func:`_flexural_omega2`)."""
    skins, sec = _section(beam, plane)
    D0, Df, S = sec["D0"], sec["Df"], sec["S"]
    total = Df + D0 * S / (S + k * k * D0)
    return {name: skins[name]["D"] / total for name in ("top", "bottom")}


def _skin_bending_need(beam: Beam, w: "WaveEstimate", plane: str) -> int:
    """nx for element length at most ``Q9_BENDING_ASPECT / share_i`` times
    the thickness of each skin i (q9's parasitic shear in a skin bending on
    its own)."""
    k = _flexural_k((2 * math.pi * w.frequency_hz) ** 2, _section(beam, plane)[1])
    shares = skin_bending_shares(beam, k, plane)
    return max(math.ceil(beam.length * shares[name]
                         / (Q9_BENDING_ASPECT * getattr(beam, name).thickness))
               for name in ("top", "bottom"))


def _requirements(beam: Beam, n_modes: int, edges, plane: str):
    """What q9 needs: (nx_needs, ny_skin, ny_core, wave)."""
    w = wave_estimate(beam, n_modes, edges, plane)
    L = beam.length
    t_min = min(beam.top.thickness, beam.bottom.thickness)
    s_b = sum(skin_bending_shares(beam, _flexural_k((2 * math.pi * w.frequency_hz) ** 2,
                                                    _section(beam, plane)[1]), plane).values())
    per_half = Q9_PER_HALF_WAVE * (1.0 + s_b) * (
        CLAMPED_FACTOR if any(e in ("clamped", "clamped-skins") for e in edges) else 1.0)
    needs = {"half-wave": math.ceil(per_half * L / w.half_wavelength),
             "shear-lag": math.ceil(Q9_PER_SHEAR_LAG * L / shear_lag_length(beam)),
             "skin aspect": math.ceil(L / (Q9_SKIN_ASPECT * t_min)),
             "skin bending": _skin_bending_need(beam, w, plane),
             "minimum": 20}
    kc = w.k_core
    ny_core = max(Q9_MIN_CORE,
                  math.ceil(Q9_CORE_PER_HALF_WAVE * beam.core.thickness * kc / math.pi))
    t_max = max(beam.top.thickness, beam.bottom.thickness)
    ny_skin = max(Q9_MIN_SKIN, math.ceil(Q9_SKIN_PER_HALF_WAVE * t_max * kc / math.pi))
    return needs, ny_skin, ny_core, w


def mesh_plan(element: str, n_modes: int, beam: Beam, edges=("free", "free"),
              plane: str = "strain", max_dofs: int = MAX_DOFS) -> MeshPlan:
    """The default mesh with its reasons and cost (see :func:`default_mesh`)."""
    if element not in ELEMENTS:
        raise ValueError(f"unknown element {element!r}; choose from {', '.join(ELEMENTS)}")
    if n_modes < 1:
        raise ValueError("n_modes must be at least 1")
    needs, ns, nc, w = _requirements(beam, n_modes, edges, plane)
    nx = max(needs.values())
    f = 1 if element == "q9" else BILINEAR_FACTOR
    nx, ns, nc = f * nx, f * ns, f * nc
    capped = False
    if dofs(element, nx, ns, nc) > max_dofs:
        capped = True
        per_column = dofs(element, 1, ns, nc) - dofs(element, 0, ns, nc)
        nx = max(1, (max_dofs - dofs(element, 0, ns, nc)) // per_column)
    mesh = (int(nx), int(ns), int(nc))
    warn = adequacy(element, *mesh, beam, n_modes=n_modes, edges=edges, plane=plane)
    return MeshPlan(element, mesh, w, needs, dofs(element, *mesh), capped, warn)


def default_mesh(element: str, n_modes: int, beam: Beam, edges=("free", "free"),
                 plane: str = "strain") -> tuple[int, int, int]:
    """(nx, ny_skin, ny_core) for the lowest ``n_modes`` elastic modes of ``beam``.

    For q9, the largest of (see the module docstring for the study behind
    the constants)

    * ``Q9_PER_HALF_WAVE (1 + s_b)`` elements per half-wavelength of the
      shortest wave at the estimated frequency of mode ``n_modes``
      (:func:`wave_estimate`), ``s_b`` the skins' share of the flexural
      stiffness by their own bending there (:func:`skin_bending_shares`;
      q9 with one layer through a skin is slower in bending than in
      stretching);
    * ``Q9_PER_SHEAR_LAG`` per shear-lag length (:func:`shear_lag_length`);
    * element length at most ``Q9_SKIN_ASPECT`` times the thinnest skin;
    * element length at most ``Q9_BENDING_ASPECT / s_i`` times skin i's
      thickness, ``s_i`` its share of the flexural stiffness by its own
      bending at that frequency (:func:`skin_bending_shares`);
    * 20;

    along the span; through the core ``Q9_CORE_PER_HALF_WAVE`` layers per
    half-wavelength of the through-thickness variation (at least
    ``Q9_MIN_CORE``), and ``Q9_SKIN_PER_HALF_WAVE`` through each skin (at
    least one). With a clamped end, ``CLAMPED_FACTOR`` times more per
    half-wavelength along the span.
    The bilinear elements get ``BILINEAR_FACTOR`` times as many in every
    direction. No mesh has more than ``MAX_DOFS`` unknowns: beyond, nx is cut
    and :func:`adequacy` says what the mesh cannot resolve
    (:func:`mesh_plan` returns the reasons, the cost and those warnings).

    Parameters
    ----------
    element : str
        ``q4``, ``q4-bbar``, ``q4i`` or ``q9``.
    n_modes : int
        Number of elastic modes asked.
    beam : Beam
    edges : (str, str)
        Edge conditions (simply supported at both ends needs a little less).
    plane : str
        ``strain`` or ``stress``.

    Returns
    -------
    (int, int, int)

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> gc = Material("gc", 36e9, 0.3, 4400.0); pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    >>> b = Beam("b", 0.3, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 5e-4))
    >>> default_mesh("q9", 10, b)
    (113, 1, 3)
    """
    return mesh_plan(element, n_modes, beam, edges, plane).mesh


def adequacy(element: str, nx: int, ny_skin: int, ny_core: int, beam: Beam, *,
             n_modes: int, edges=("free", "free"), plane: str = "strain") -> list[str]:
    """Warnings, phrased for a user, for a mesh that cannot resolve the modes asked.

    A mesh is flagged when it has fewer elements than the default rule asks
    along the span for any of its criteria (per half-wavelength of the
    highest mode, per shear-lag length, skin aspect ratio) or through the
    core: below those the study of the module docstring no longer shows the
    target accuracy :data:`TARGET`.

    Parameters
    ----------
    element : str
    nx, ny_skin, ny_core : int
    beam : Beam
    n_modes : int
        Number of elastic modes asked.
    edges : (str, str)
    plane : str

    Returns
    -------
    list of str
        Empty when the mesh is adequate.

    Examples
    --------
    >>> from sandwich.model import Beam, Layer, Material
    >>> gc = Material("gc", 36e9, 0.3, 4400.0); pvc = Material("pvc", 50e6, 0.25, 52.06, G=20e6)
    >>> b = Beam("b", 100.0, 0.02, Layer(gc, 5e-4), Layer(pvc, 0.01905), Layer(gc, 5e-4))
    >>> for w in adequacy("q9", 144, 1, 8, b, n_modes=10):
    ...     print(w.split(";")[0])
    the mesh has 0.13 q9 elements per shear-lag length (92.6 mm, over which the skins' slip decays from an end)
    the elements are 1.39e+03 times as long as the thinnest skin is thick (0.5 mm)
    this beam is too slender for the plane FE model in double precision: rounding alone may move the lowest frequency by about 2 relative (the stiffest element mode through the thickness lies 1e+16 times above the lowest eigenvalue)
    """
    if element not in ELEMENTS:
        raise ValueError(f"unknown element {element!r}; choose from {', '.join(ELEMENTS)}")
    needs, ns, nc, w = _requirements(beam, n_modes, edges, plane)
    f = 1 if element == "q9" else BILINEAR_FACTOR
    L = beam.length
    h = L / nx
    out = []
    tgt = f"{TARGET['freq']:g} in frequency"
    per_half = nx / f * w.half_wavelength / L
    if nx < f * needs["half-wave"]:
        need = f * needs["half-wave"] * w.half_wavelength / L
        out.append(f"the mesh has {per_half:.2g} {element} elements per half-wavelength of "
                   f"mode {n_modes} (about {w.frequency_hz:.4g} Hz; {w.wave} wave, half-wavelength "
                   f"{1e3 * w.half_wavelength:.3g} mm); at least {need:.3g} are needed "
                   f"for {tgt}: use --nx {f * needs['half-wave']} or more")
    if nx < f * needs["shear-lag"]:
        sl = shear_lag_length(beam)
        out.append(f"the mesh has {nx * sl / L:.2g} {element} elements per shear-lag length "
                   f"({1e3 * sl:.3g} mm, over which the skins' slip decays from an end); at "
                   f"least {f * Q9_PER_SHEAR_LAG:g} are needed: use --nx {f * needs['shear-lag']} "
                   f"or more")
    t_min = min(beam.top.thickness, beam.bottom.thickness)
    if nx < f * needs["skin aspect"]:
        out.append(f"the elements are {h / t_min:.3g} times as long as the thinnest skin is "
                   f"thick ({1e3 * t_min:.3g} mm); at most {Q9_SKIN_ASPECT / f:g} for {element}: "
                   f"use --nx {f * needs['skin aspect']} or more")
    if nx < f * needs["skin bending"]:
        out.append(f"the skins bend on their own in mode {n_modes} and the elements are too long "
                   f"for {element} to follow it without locking: use --nx {f * needs['skin bending']} "
                   f"or more")
    if ny_core < f * nc:
        out.append(f"the mesh has {ny_core} {element} element layers through the core; "
                   f"mode {n_modes} (about {w.frequency_hz:.4g} Hz) needs {f * nc}: "
                   f"use --ny-core {f * nc} or more")
    if ny_skin < f * ns:
        out.append(f"the mesh has {ny_skin} {element} element layers through a skin; "
                   f"mode {n_modes} needs {f * ns}: use --ny-skin {f * ns} or more")
    if element in LOCKING:
        out.append(f"{element} locks in the bending of thin skins: on the default mesh its "
                   f"frequencies were 3 to 10 % off the exact ones (10 modes, three beams); "
                   f"use q9 (or q4i) for numbers to trust")
    r = roundoff_estimate(beam, ny_skin, ny_core, edges, plane)
    if r > TARGET["freq"]:
        out.append(f"this beam is too slender for the plane FE model in double precision: "
                   f"rounding alone may move the lowest frequency by about {r:.1g} relative "
                   f"(the stiffest element mode through the thickness lies "
                   f"{r / (ROUNDOFF_FACTOR * EPS):.1g} times above the lowest eigenvalue); "
                   f"no mesh cures this (finer layers make it worse): "
                   f"use the beam model (--model hsapt)")
    return out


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
    ``EPS * lambda_max / lambda_1``; see the module docstring.
    """
    _, sec = _section(beam, plane)
    lam_max = 0.0
    for name, n in (("top", ny_skin), ("bottom", ny_skin), ("core", ny_core)):
        layer = getattr(beam, name)
        m = LayerModuli.of(layer.material, plane)
        lam_max = max(lam_max, m.C11 / layer.material.rho / (layer.thickness / n) ** 2)
    k1 = _first_mode_half_waves(edges) * math.pi / beam.length
    return ROUNDOFF_FACTOR * EPS * lam_max / _flexural_omega2(k1, sec)


def negative_loss_factor_warning(loss_factors, mesh_warnings=()) -> list[str]:
    """A warning for every negative modal loss factor (physically impossible
    for passive layers: the mesh, or the eigensolver, has failed), with the
    mesh warnings as the likely cause when there are any.

    Examples
    --------
    >>> negative_loss_factor_warning([0.01, -0.002, 0.03])
    ['mode 2 has a negative loss factor (-0.002): not physical for passive layers; refine the mesh']
    """
    out = []
    cause = "; the mesh is too coarse (see above)" if mesh_warnings else "; refine the mesh"
    for i, eta in enumerate(loss_factors):
        if eta < 0:
            out.append(f"mode {i + 1} has a negative loss factor ({eta:.3g}): not physical "
                       f"for passive layers{cause}")
    return out
