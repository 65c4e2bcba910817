"""The default FE mesh of a sandwich beam (:func:`default_mesh`,
:func:`mesh_plan`), and warnings for meshes that cannot resolve the modes
asked (:func:`adequacy`, :func:`negative_loss_factor_warning`).

The criteria are those of :mod:`fem.meshrule` applied to the estimates of
:mod:`fem.meshrule.estimates`, with the constants of
:mod:`fem.meshrule.calibration` (where the study behind them is).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sandwich.model import Beam

from ..elements import ELEMENTS
from .calibration import (BILINEAR_FACTOR, CLAMPED_FACTOR, EPS, LOCKING, MAX_DOFS,
                          Q9_BENDING_ASPECT, Q9_CORE_PER_HALF_WAVE, Q9_MIN_CORE, Q9_MIN_SKIN,
                          Q9_PER_HALF_WAVE, Q9_PER_SHEAR_LAG, Q9_SKIN_ASPECT,
                          Q9_SKIN_PER_HALF_WAVE, ROUNDOFF_FACTOR, TARGET)
from .estimates import (WaveEstimate, _flexural_k, _section, roundoff_estimate,
                        shear_lag_length, skin_bending_shares, wave_estimate)

__all__ = ["default_mesh", "mesh_plan", "adequacy", "MeshPlan", "dofs",
           "negative_loss_factor_warning"]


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

    For q9, the largest of (see :mod:`fem.meshrule.calibration` for the study
    behind the constants)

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
    core: below those the study of :mod:`fem.meshrule.calibration` no longer shows the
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
