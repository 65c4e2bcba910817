"""What a sweep or a Monte Carlo study collects at each point, computed with the
project's solvers.

Quantity kinds (``[[studies.NAME.quantities]]`` tables, read by
:func:`cases.uq.spec.read_quantity`), and the names of the numbers they give:

``modes``
    HSAPT modes of a beam with given edges: the frequency [Hz] and loss
    factor of the i-th elastic mode of a kind (``flexural``, ``axial``,
    ``thickness``, ``sliding``, ``mixed``, or ``elastic`` for every elastic
    mode in order): ``f_<beam>_<edges>_<kind>_<i>``, ``eta_<...>``.
``band_power``
    Band powers of a system's power spectra (progressive method, Eq. 2):
    the integral of P_k over a band [W Hz], ``P5_band_50_300``.
``peaks``
    Frequencies of the lowest peaks of a power spectrum standing out by a
    prominence [Hz], ``P5_peak_1``, ...; refined between the grid's
    frequencies by a parabola through 1 / P against f at the peak and its two
    neighbours (:func:`refined_peaks`). NaN when the spectrum has fewer peaks.
``beam_mass``
    A beam's mass [kg], ``mass_<beam>``: linear in its densities and
    thicknesses (the closed-form check of the statistics).

Beams' modes are computed by :func:`solve_modes`, once per distinct beam,
edges and number of modes (:func:`mode_key`), and handed to :func:`evaluate`,
which computes every quantity of one point from them: the engine makes the
modes their own tasks so that samples sharing a beam share its eigenproblem.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["ModesQuantity", "BandPowerQuantity", "PeaksQuantity", "MassQuantity",
           "QUANTITY_KINDS", "MODE_KINDS", "ModeSummary", "mode_key", "mode_requests",
           "solve_modes", "evaluate", "power_spectra", "refined_peaks", "band_name"]

#: The kinds of quantity a study can collect.
QUANTITY_KINDS = ("modes", "band_power", "peaks", "beam_mass")
#: Mode kinds a ``modes`` quantity can select (``elastic``: every elastic mode).
MODE_KINDS = ("elastic", "flexural", "axial", "thickness", "sliding", "mixed")


def _num(x: float) -> str:
    """A number for a quantity name: 50 -> '50', 0.5 -> '0p5'."""
    return f"{x:g}".replace(".", "p").replace("-", "m").replace("+", "")


def band_name(power: str, band: tuple[float, float]) -> str:
    """``P5_band_50_300``."""
    return f"{power}_band_{_num(band[0])}_{_num(band[1])}"


@dataclass(frozen=True)
class FrequencyPoints:
    """Log-spaced frequencies over the system's range: full and quick counts."""

    points: int | None = None        # None: the system's own
    quick_points: int | None = None  # None: min(points, 500)

    def values(self, system, quick: bool) -> np.ndarray:
        fg = system.frequency
        n = self.points or fg.points
        if quick:
            n = self.quick_points or min(n, 500)
        return np.geomspace(fg.fmin, fg.fmax, n)


@dataclass(frozen=True)
class ModesQuantity:
    beam: str
    edges: tuple[str, str]
    n_modes: int
    mode_kind: str
    indices: tuple[int, ...]
    label: str  # the <beam>_<edges> part of the names

    kind = "modes"

    def names(self) -> list[str]:
        return [f"{q}_{self.label}_{self.mode_kind}_{i}" for q in ("f", "eta")
                for i in self.indices]

    def units(self) -> list[str]:
        return ["Hz"] * len(self.indices) + [""] * len(self.indices)


@dataclass(frozen=True)
class BandPowerQuantity:
    system: str
    powers: tuple[str, ...]
    bands: tuple[tuple[float, float], ...]
    frequencies: FrequencyPoints = FrequencyPoints()

    kind = "band_power"

    def names(self) -> list[str]:
        return [band_name(p, b) for p in self.powers for b in self.bands]

    def units(self) -> list[str]:
        return ["W Hz"] * len(self.names())


@dataclass(frozen=True)
class PeaksQuantity:
    system: str
    power: str
    band: tuple[float, float]
    count: int
    prominence_db: float = 6.0
    frequencies: FrequencyPoints = FrequencyPoints()
    label: str = ""  # prefix; default the power's name

    kind = "peaks"

    def names(self) -> list[str]:
        return [f"{self.label or self.power}_peak_{i + 1}" for i in range(self.count)]

    def units(self) -> list[str]:
        return ["Hz"] * self.count


@dataclass(frozen=True)
class MassQuantity:
    beam: str

    kind = "beam_mass"

    def names(self) -> list[str]:
        return [f"mass_{self.beam}"]

    def units(self) -> list[str]:
        return ["kg"]


# ====================================================================== modes
@dataclass(frozen=True)
class ModeSummary:
    """What a point needs of a beam's modes: eigenvalues [rad^2/s^2], kinds,
    and mode shapes at the requested ports, ``fields[(field, x)]`` (n_modes, len(x)); and
    the solution's warnings (what ``sandwich-vv modes`` prints on stderr for that beam:
    a negative loss factor, completeness not established), which the study's report lists."""

    eigenvalues: np.ndarray
    kinds: tuple[str, ...]
    fields: dict
    warnings: tuple[str, ...] = ()


def mode_key(beam, edges, n_modes: int) -> str:
    """A deterministic name of the eigenproblem: the beam's every value, the
    edges and the number of modes (equal beams give equal keys)."""
    text = repr((beam, tuple(edges), int(n_modes)))
    return "modes-" + hashlib.sha1(text.encode()).hexdigest()[:20]


def mode_requests(model, quantities) -> dict[str, tuple]:
    """The eigenproblems one point needs: ``key -> (beam, edges, n_modes, requests)``,
    ``requests`` the sorted (field, x) port samples wanted of the shapes."""
    out: dict[str, list] = {}

    def want(beam, edges, n, req=()):
        k = mode_key(beam, edges, n)
        entry = out.setdefault(k, [beam, tuple(edges), int(n), set()])
        entry[3].update(req)

    from cases.systems import BeamStage

    for q in quantities:
        if isinstance(q, ModesQuantity):
            want(model.beams[q.beam], q.edges, q.n_modes)
        elif isinstance(q, (BandPowerQuantity, PeaksQuantity)):
            system = model.sections["systems"][q.system]
            for s in system.stages:
                if isinstance(s, BeamStage):
                    req = {(s.inputs.field, tuple(s.inputs.x))}
                    if s.outputs is not None:
                        req.add((s.outputs.field, tuple(s.outputs.x)))
                    want(s.beam, s.edges, system.beam_modes(s), req)
    return {k: (b, e, n, tuple(sorted(r))) for k, (b, e, n, r) in out.items()}


def solve_modes(beam, edges, n_modes: int, requests: tuple = ()) -> ModeSummary:
    """HSAPT modes of a beam (every rigid-body mode and ``n_modes`` elastic
    ones), summarised for :func:`evaluate`."""
    from hsapt import solve

    sol = solve(beam, tuple(edges), int(n_modes))
    fields = {(name, tuple(x)): sol.field(name, np.asarray(x, dtype=float))
              for name, x in requests}
    return ModeSummary(np.asarray(sol.eigenvalues), tuple(sol.kinds), fields,
                       tuple(sol.warnings or ()))


# ================================================================ evaluation
def power_spectra(system, f: np.ndarray, modes: dict) -> dict[str, np.ndarray]:
    """P1 ... Pn of a system by the progressive method (Eq. 2), the beams'
    mobilities from the given mode summaries (``mode_key -> ModeSummary``).

    The same algebra as :func:`pfa.power_flow` with ``method="progressive"``
    (the same mobilities, :func:`pfa.progressive.progressive`), fed with modes
    computed once per distinct beam.
    """
    from cases.systems import BeamStage
    from pfa.beams import modal_mobility
    from pfa.power import stage_mobility
    from pfa.progressive import progressive
    from pfa.twoport import TwoPort

    omega = 2.0 * np.pi * np.asarray(f, dtype=float)
    blocks = []
    for s in system.stages:
        if isinstance(s, BeamStage):
            ms = modes[mode_key(s.beam, s.edges, system.beam_modes(s))]
            phi_in = ms.fields[(s.inputs.field, tuple(s.inputs.x))]
            if s.outputs is None:
                phi_out = np.zeros((ms.eigenvalues.size, 0), dtype=phi_in.dtype)
            else:
                phi_out = ms.fields[(s.outputs.field, tuple(s.outputs.x))]
            phi = np.concatenate([phi_in, phi_out], axis=1)
            blocks.append(TwoPort.from_full(modal_mobility(ms.eigenvalues, phi, omega),
                                            phi_in.shape[1]))
        else:
            blocks.append(stage_mobility(s, omega, 0))
    resp = progressive(blocks, system.excitation.vector())
    return {f"P{i + 1}": resp.input_power(i) for i in range(system.n_stages)}


def refined_peaks(f: np.ndarray, p: np.ndarray, band: tuple[float, float],
                  prominence_db: float = 6.0) -> np.ndarray:
    """Frequencies [Hz] of the peaks of ``p`` standing out by ``prominence_db``
    (scipy's prominence on the level in dB) within the band, each refined by
    the vertex of the parabola through ``1 / p`` against f at the peak's grid
    point and its two neighbours: exact for a Lorentzian peak, and within
    1e-7 of the input-power peak of a single-degree-of-freedom isolator on
    400 log-spaced frequencies per three decades (1e-9 on 2000).

    Examples
    --------
    >>> f = np.geomspace(1, 100, 400)
    >>> p = 1 / np.abs(1 - (f / 10.01) ** 2 + 0.02j) ** 2
    >>> np.round(refined_peaks(f, p, (1, 100)), 3)
    array([10.01])
    """
    from pfa.metrics import peak_indices

    p = np.asarray(p, dtype=float)
    f = np.asarray(f, dtype=float)
    idx = peak_indices(10.0 * np.log10(p), prominence_db)
    y = 1.0 / p
    out = []
    for i in idx:
        # vertex of the parabola through three points of 1/p against f
        # (unequal spacing allowed); exact for a Lorentzian peak
        x0, x1, x2 = f[i - 1], f[i], f[i + 1]
        d1 = (y[i] - y[i - 1]) / (x1 - x0)
        d2 = (y[i + 1] - y[i]) / (x2 - x1)
        a = (d2 - d1) / (x2 - x0)
        xv = 0.5 * (x0 + x1) - d1 / (2.0 * a) if a > 0 else x1
        out.append(float(min(max(xv, x0), x2)))
    out = np.array(out)
    return out[(out >= band[0]) & (out <= band[1])]


def evaluate(model, quantities, modes: dict, quick: bool = False) -> dict[str, float]:
    """Every quantity of one point, as ``name -> value`` in the quantities' order.

    Parameters
    ----------
    model : cases.loader.Case
        The validated case of this point.
    quantities : sequence
        Quantity specifications (this module's dataclasses).
    modes : dict
        ``mode_key -> ModeSummary`` for every eigenproblem of
        :func:`mode_requests`.
    quick : bool
        Use the quantities' quick frequency grids.
    """
    from pfa.metrics import band_power

    out: dict[str, float] = {}
    spectra: dict = {}

    def spectrum(system_name: str, grid: FrequencyPoints):
        k = (system_name, grid)
        if k not in spectra:
            system = model.sections["systems"][system_name]
            f = grid.values(system, quick)
            spectra[k] = (f, power_spectra(system, f, modes))
        return spectra[k]

    for q in quantities:
        if isinstance(q, ModesQuantity):
            ms = modes[mode_key(model.beams[q.beam], q.edges, q.n_modes)]
            lam = ms.eigenvalues
            sel = [i for i, k in enumerate(ms.kinds)
                   if k != "rigid" and (q.mode_kind == "elastic" or k == q.mode_kind)]
            fs, etas = [], []
            for j in q.indices:
                if j <= len(sel):
                    l = complex(lam[sel[j - 1]])
                    fs.append(math.sqrt(max(l.real, 0.0)) / (2.0 * math.pi))
                    etas.append(l.imag / l.real if l.real > 0 else 0.0)
                else:
                    fs.append(math.nan)
                    etas.append(math.nan)
            out.update(zip(q.names(), fs + etas))
        elif isinstance(q, BandPowerQuantity):
            f, P = spectrum(q.system, q.frequencies)
            for name, (pk, band) in zip(q.names(), [(p, b) for p in q.powers for b in q.bands]):
                out[name] = band_power(f, P[pk], band)
        elif isinstance(q, PeaksQuantity):
            f, P = spectrum(q.system, q.frequencies)
            peaks = refined_peaks(f, P[q.power], q.band, q.prominence_db)
            vals = [float(peaks[i]) if i < peaks.size else math.nan for i in range(q.count)]
            out.update(zip(q.names(), vals))
        elif isinstance(q, MassQuantity):
            out[q.names()[0]] = float(model.beams[q.beam].mass)
        else:  # pragma: no cover - the spec reader makes only the kinds above
            raise TypeError(f"unknown quantity {q!r}")
    return out
