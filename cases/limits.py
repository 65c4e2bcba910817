"""What a request will cost, estimated from its sizes before anything is allocated.

The command line refuses a request whose estimated memory exceeds
``--max-memory`` (default :func:`default_max_memory`: 80 % of the memory
available now, ``MemAvailable`` of ``/proc/meminfo``), with the estimate in
the message, and says on stderr what a large but feasible one will cost
(:func:`admit`). The estimates are deliberately simple upper-end counts of
the largest arrays, in bytes (``b`` = 8 for real, 16 for complex numbers):

plane FE (:func:`fem_estimate`), ``n = 2 N`` unknowns of ``N`` nodes,
``E`` elements of ``e`` unknowns each, half bandwidth ``kd`` (nodes numbered
along the span: ``(s + 1)`` columns of ``2 c`` unknowns, ``c`` nodes in a
column, ``s`` = 2 for q9, 1 for the bilinear elements), ``ncv = max(2k + 1, 20)``
ARPACK vectors for ``k`` modes::

    memory = 48 E e^2                  (COO assembly of K and M, indices and values)
           + 48 * 2 n (2 s + 1)^2      (K, M, their shifted and restricted copies, CSR:
                                        12 bytes per entry, 2 (2s + 1)^2 entries a row)
           + b n (3 kd + 1)            (banded factor; LU for complex, Cholesky real)
           + 2 b n ncv                 (ARPACK's Krylov basis and the eigenvectors)

(time: ``50 E e^2 + n kd^2 + n ncv (12 kd + 3 ncv)`` multiply-adds, four times
as many complex).

HSAPT (:func:`hsapt_estimate`), ``n`` unknowns of a mesh of elements of
degree p, ``n_l = 5 p + 2`` local unknowns: the condensed pencil of
``n_c`` unknowns solved densely when small (``6 b n_c^2``; time ``2 n_c^3``), else
``48 ne n_l^2 + 4 b n n_l + 2 b n ncv``; for a lossy one, at least the dense
solve's ``6 b n_c^2`` up to ``hsapt.eigen.DENSE_FALLBACK`` unknowns (where no count
closes, the whole condensed pencil is solved densely; its time, rare, is not
counted).

power flow (:func:`power_estimate`), ``F`` frequencies, ``m`` modes per beam
(plus 3 rigid), ``P`` ports of a stage, ``N`` ports in all::

    memory = 16 F (2 sum_beams m + 6 sum_stages P^2 [+ 3 N^2, direct]) + HSAPT of each beam

and for the full model, per frequency, a sparse complex LU of the coupled
HSAPT matrices: ``4 * 16 n_tot n_l + 16 F N * 10``; for the full-fem model,
each beam's plane FE estimate (complex, 100 "modes" for its reduced basis
and the few factorizations at its expansion frequencies) plus the
coupled ports, ``16 F (6 sum P^2 + 3 N^2)``.

Time is estimated from the same counts with constants measured on the 2-core
reference machine (a few 1e-9 s per multiply-add), good to a factor of a few.
"""

from __future__ import annotations

import dataclasses
import math
import os
import sys
from dataclasses import dataclass

from sandwich.errors import COMMAND_LINE, CaseError, option_error

__all__ = ["Estimate", "parse_memory", "available_memory", "default_max_memory",
           "fem_estimate", "hsapt_estimate", "power_estimate", "admit", "format_bytes",
           "add_max_memory_option", "max_memory", "NOTE_BYTES", "NOTE_SECONDS",
           "study_estimate", "admit_studies"]

#: A feasible request above either of these is announced on stderr.
NOTE_BYTES = 1e9
NOTE_SECONDS = 30.0
#: A run says before it starts which of its studies will take longer than this for one
#: of its solves (a lossy core whose count needs the argument principle, say).
RUN_NOTE_SECONDS = 300.0
#: Fraction of the available memory a request may take by default.
DEFAULT_FRACTION = 0.8
#: Seconds per multiply-add of dense or banded linear algebra on the reference machine.
_FLOP = 1.5e-9

_UNITS = {"": 1, "k": 1e3, "m": 1e6, "g": 1e9, "t": 1e12,
          "kib": 2 ** 10, "mib": 2 ** 20, "gib": 2 ** 30, "tib": 2 ** 40,
          "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12, "b": 1}


@dataclass(frozen=True)
class Estimate:
    """Estimated peak memory [bytes] and run time [s] of a request."""

    bytes: float
    seconds: float

    def __add__(self, other: "Estimate") -> "Estimate":
        return Estimate(self.bytes + other.bytes, self.seconds + other.seconds)

    def text(self) -> str:
        return f"about {format_bytes(self.bytes)} of memory and {_format_seconds(self.seconds)}"


def format_bytes(n: float) -> str:
    """``1.5 GB``, ``300 MB`` (decimal units).

    >>> format_bytes(1.5e9), format_bytes(3e5), format_bytes(2e16)
    ('1.5 GB', '0.3 MB', '2e+04 TB')
    """
    for unit, size in (("TB", 1e12), ("GB", 1e9)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n / 1e6:.3g} MB"


def _format_seconds(s: float) -> str:
    if s < 120:
        return f"{s:.2g} s"
    if s < 7200:
        return f"{s / 60:.3g} min"
    return f"{s / 3600:.3g} h"


def parse_memory(text: str) -> int:
    """Bytes from ``4G``, ``500MB``, ``2GiB``, ``1e9`` (k, M, G, T decimal; KiB ... binary).

    >>> parse_memory("4G"), parse_memory("2GiB"), parse_memory("1.5e9")
    (4000000000, 2147483648, 1500000000)
    """
    s = str(text).strip().lower().replace(" ", "")
    num = s.rstrip("kmgtib")
    unit = s[len(num):]
    try:
        value = float(num) * _UNITS[unit]
    except (KeyError, ValueError):
        raise ValueError(f"expected a size such as 4G, 500M or 2GiB, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"must be a positive size, got {text!r}")
    return int(value)


def available_memory() -> int:
    """Physical memory available now [bytes]: ``MemAvailable`` of /proc/meminfo,
    else free pages from ``os.sysconf``."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - exotic systems
        return 2 ** 34


def default_max_memory() -> int:
    """The default ``--max-memory``: 80 % of :func:`available_memory`."""
    return int(DEFAULT_FRACTION * available_memory())


# ------------------------------------------------------------------ estimates
#: From this largest layer loss factor no bound closes a lossy list's count (the window
#: count needs ``eta < 2 q = 1``, :func:`sandwich.window.window_edges`; the continuation
#: relative gaps of ``eta / 2`` in the spectrum): the argument-principle count does, a
#: sparse complex factorization a sample (:mod:`sandwich.contour`).
ARGUMENT_ETA = 1.0

#: Its samples, for the time estimate: 676 on a 0.6 m beam of 0.5 mm CFRP skins on a
#: 20 mm foam core of loss factor 3 (FE q9 60 x (2+4+2), 10 modes; 54 s with COLAMD's
#: factorizations, 16 s of CPU with the symmetric mode's), 64 at 0.5 (a
#: 2 m beam, HSAPT, 13 modes): the eigenvalues past the cut spread up the contour's side
#: as the loss factor grows.
ARGUMENT_SAMPLES = 700


def _argument_flops(eta_max: float, n: int, kd: int) -> float:
    """The argument count's factorizations (complex, banded-like), where it is certain."""
    return ARGUMENT_SAMPLES * 4.0 * n * kd * kd if eta_max >= ARGUMENT_ETA else 0.0


def fem_estimate(element: str, nx: int, ny_skin: int, ny_core: int, n_modes: int,
                 lossy: bool, eta_max: float = 0.0) -> Estimate:
    """Memory and time of a plane FE modal solve (formula in the module docstring);
    ``eta_max``, the largest layer loss factor, adds the argument count's factorizations
    from :data:`ARGUMENT_ETA`."""
    ny = 2 * ny_skin + ny_core
    quadratic = element == "q9"
    s = 2 if quadratic else 1
    column = s * ny + 1                       # nodes in one column
    nodes = (s * nx + 1) * column
    n = 2 * nodes
    e = 18 if quadratic else 12 if element == "q4i" else 8
    n_el = nx * ny
    kd = (s + 1) * 2 * column
    b = 16 if lossy else 8
    ncv = max(2 * n_modes + 1, 20)
    nnz = 2 * n * (2 * s + 1) ** 2           # an unknown couples to (2s + 1)^2 nodes
    memory = (48.0 * n_el * e * e + 4 * 12.0 * nnz
              + b * n * (3 * kd + 1) + 2.0 * b * n * ncv)
    flops = (n_el * e * e * 50.0 + n * kd * kd * (4 if lossy else 1)
             + n * ncv * (12.0 * kd + 3.0 * ncv) * (4 if lossy else 1)
             + _argument_flops(eta_max, n, kd))
    return Estimate(memory, flops * _FLOP)


def _hsapt_sizes(elements: int, degree: int) -> tuple[int, int, int]:
    """(unknowns, condensed unknowns, local unknowns) of an HSAPT mesh."""
    n = 7 * (elements + 1) + elements * (5 * degree - 12)
    n_tau = (elements + 1) + elements * (degree - 2)
    return n, n - n_tau, 5 * degree + 2


def hsapt_estimate(elements: int, degree: int, n_modes: int, lossy: bool,
                   eta_max: float = 0.0) -> Estimate:
    """Memory and time of an HSAPT modal solve (formula in the module docstring;
    ``eta_max`` as :func:`fem_estimate`'s)."""
    from hsapt.eigen import DENSE_FALLBACK, DENSE_LIMIT

    n, nc, nl = _hsapt_sizes(elements, degree)
    b = 16 if lossy else 8
    assembly = 48.0 * elements * nl * nl + 8.0 * elements * nl * degree * 4
    if nc <= DENSE_LIMIT[1 if lossy else 0]:
        return Estimate(assembly + 6.0 * b * nc * nc,
                        (elements * nl * nl * 20.0 + 2.0 * nc ** 3 * (4 if lossy else 1)) * _FLOP)
    ncv = max(2 * n_modes + 1, 20)
    memory = assembly + 4.0 * b * n * nl + 2.0 * b * n * ncv
    if lossy and nc <= DENSE_FALLBACK:  # the dense solve where no count closes
        memory = max(memory, assembly + 6.0 * b * nc * nc)
    flops = ((elements * nl * nl * 20.0 + n * nl * nl
              + n * ncv * (12.0 * nl + 3.0 * ncv)) * (4 if lossy else 1)
             + _argument_flops(eta_max, n, nl))
    return Estimate(memory, flops * _FLOP)


def _beam_stages(system):
    return [s for s in system.stages if s.kind == "beam"]


def _ports(stage) -> int:
    return stage.n_inputs + stage.n_outputs


def power_estimate(system, n_points: int, n_modes: int | None, method: str, *,
                   elements: int | None = None, degree: int | None = None,
                   fmax_hz: float | None = None, element: str = "q9", nx: int | None = None,
                   ny_skin: int | None = None, ny_core: int | None = None,
                   patch: float | None = None) -> Estimate:
    """Memory and time of a power-flow request (formula in the module docstring).

    ``n_modes`` overrides the modes per beam (None: each stage's or the
    system's); ``elements`` and ``degree`` are the full model's; ``element``,
    ``nx``, ``ny_skin``, ``ny_core``, ``patch`` the full-fem model's (meshes
    not given: :func:`pfa.full_fem.default_mesh` for ``fmax_hz``, default the
    system's highest frequency).
    """
    from hsapt.solver import default_mesh

    F = n_points
    P2 = sum(_ports(s) ** 2 for s in system.stages)
    N = sum(_ports(s) for s in system.stages)
    beams = _beam_stages(system)
    if method == "full-fem":
        from pfa.full_fem import default_mesh as fe_mesh

        fmax = system.frequency.fmax if fmax_hz is None else fmax_hz
        total = Estimate(16.0 * F * (6 * P2 + 3 * N * N), F * N ** 3 * 4 * _FLOP)
        for s in beams:
            dnx, dns, dnc = ((None, None, None) if nx and ny_skin and ny_core
                             else fe_mesh(s, fmax, element=element, patch=patch))
            # the FE beam: its assembly, a complex factor (one alive at a time)
            # and the reduced basis (a few hundred vectors: fem_estimate's
            # ARPACK term with 100 "modes"; its time counts the factorizations)
            one = fem_estimate(element, nx or dnx, ny_skin or dns, ny_core or dnc, 100, True)
            total = total + one
        return total
    if method == "full":
        from pfa.full import DEFAULT_DEGREE, DEFAULT_ELEMENTS

        p = degree or DEFAULT_DEGREE
        n_tot = nl_max = 0
        for s in beams:
            ne = (elements or DEFAULT_ELEMENTS) + _ports(s) + 1
            n, _, nl = _hsapt_sizes(ne, p)
            n_tot, nl_max = n_tot + n, max(nl_max, nl)
        memory = 4 * 16.0 * n_tot * nl_max * 2 + 16.0 * F * N * 10 + 16.0 * F * P2 * 6
        return Estimate(memory, F * (n_tot * nl_max ** 2 * 2 + N ** 3) * _FLOP)
    coupled = 3 * N * N if method == "direct" else 0   # the direct solve's (F, N, N) system
    total = Estimate(16.0 * F * (6 * P2 + coupled), F * (P2 + N ** 3) * 4 * _FLOP)
    for s in beams:
        m = n_modes or s.n_modes or system.n_modes
        ne, p = default_mesh(m, s.beam)
        total = total + hsapt_estimate(ne, p, m, s.beam.is_lossy)
        total = total + Estimate(16.0 * F * (m + 3) * 2, 2.0 * F * (m + 3) * _ports(s) ** 2 * _FLOP)
    return total


def admit(estimate: Estimate, max_memory: int, what: str, *, key: str,
          source: str = COMMAND_LINE, announce: bool = True) -> None:
    """Refuse a request beyond ``max_memory``; announce a large one on stderr.

    Parameters
    ----------
    estimate : Estimate
    max_memory : int
        Bytes the request may take (``--max-memory``).
    what : str
        The request in words, e.g. ``"a q9 mesh of 100000 x 6 elements"``.
    key : str
        The option (or case-file key) that sets the size, named in the refusal.
    source : str
        ``"command line"`` or the case file.
    announce : bool
        Print a note when the request is large but feasible.

    Raises
    ------
    CaseError
        When the estimate exceeds ``max_memory``.
    """
    if estimate.bytes > max_memory:
        raise CaseError(source, key, f"{what} needs {estimate.text()}, more than the "
                                     f"{format_bytes(max_memory)} allowed (--max-memory; "
                                     f"default 80 % of the available memory)")
    if announce and (estimate.bytes > NOTE_BYTES or estimate.seconds > NOTE_SECONDS):
        print(f"sandwich-vv: note: {what} will take {estimate.text()}", file=sys.stderr,
              flush=True)


def add_max_memory_option(parser) -> None:
    """The ``--max-memory`` option of every subcommand."""
    parser.add_argument("--max-memory", metavar="SIZE", help="refuse a request estimated to need "
                        "more memory than SIZE (e.g. 4G, 500M, 2GiB; default 80 %% of the memory "
                        "available now)")


def max_memory(args) -> int:
    """Bytes from ``--max-memory`` (default :func:`default_max_memory`)."""
    text = getattr(args, "max_memory", None)
    if text is None:
        return default_max_memory()
    try:
        return parse_memory(text)
    except ValueError as exc:
        raise option_error("--max-memory", str(exc)) from None


# ------------------------------------------------------------ studies of a run
def _objects(obj, kind, depth: int = 0):
    """Every instance of ``kind`` inside dataclasses, dicts, lists and tuples of ``obj``."""
    if isinstance(obj, kind):
        yield obj
    elif depth > 6:
        return
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            yield from _objects(getattr(obj, f.name), kind, depth + 1)
    elif isinstance(obj, dict):
        for v in obj.values():
            yield from _objects(v, kind, depth + 1)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            yield from _objects(v, kind, depth + 1)


def study_estimate(case, spec) -> Estimate:
    """The largest FE mesh (as q9, lossy, 30 modes), HSAPT solve (the study's ``*modes``
    parameters, lossy) or power-flow grid of a study."""
    from hsapt.solver import default_mesh

    from .compute.femcfg import FemMesh
    from .compute.power import Grid

    worst = Estimate(0.0, 0.0)
    params = spec.params
    beam = _study_beam(case, spec)
    eta = beam.eta_max if beam is not None else 0.0
    if dataclasses.is_dataclass(params):
        for f in dataclasses.fields(params):
            m = getattr(params, f.name)
            if f.name.endswith("modes") and isinstance(m, int) and not isinstance(m, bool):
                # the study's beam's default mesh (it follows the beam: thin or soft skins
                # need thousands of elements), and a beam report's refinement check, every
                # element halved and two degrees up
                ne, p = default_mesh(m, beam)
                meshes = [(ne, p)] + ([(2 * ne, p + 2)] if spec.type == "beam_report" else [])
                for ne_, p_ in meshes:
                    worst = max(worst, hsapt_estimate(ne_, p_, m, True, eta), key=_larger)
    for m in _objects(spec.params, FemMesh):
        e = fem_estimate("q9", m.nx, m.ny_skin, m.ny_core, 30, True, eta)
        worst = max(worst, e, key=_larger)
    points = max([g.points for g in _objects(spec.params, Grid)] or [0])
    for system in case.sections.get("systems", {}).values():
        if points or spec.type.startswith("power"):
            e = power_estimate(system, max(points, system.frequency.points), None, "direct")
            worst = max(worst, e, key=_larger)
    return worst


def _study_beam(case, spec):
    """The beam a study names (its ``beam`` parameter), or None."""
    name = getattr(spec.params, "beam", None)
    return case.beams.get(name) if isinstance(name, str) else None


def _larger(e: Estimate) -> tuple[float, float]:
    """The larger of two estimates: by memory, then by time."""
    return (e.bytes, e.seconds)


def admit_studies(cases: list, quick: bool, parallel: int, max_memory: int) -> None:
    """Refuse a study that cannot fit (``parallel`` of them at once) in ``max_memory``."""
    for c in cases:
        for name, spec in c.sections.get("studies", {}).items():
            e = study_estimate(c, spec)
            what = f"the study {name!r}" + (f" ({parallel} at once, --jobs)" if parallel > 1
                                             else "")
            admit(Estimate(e.bytes * parallel, e.seconds), max_memory, what,
                  key=spec.key_path, source=str(c.path), announce=False)
            if e.seconds > RUN_NOTE_SECONDS:  # one solve of it: say so before the run
                beam = _study_beam(c, spec)
                eta = beam.eta_max if beam is not None else 0.0
                why = (f": a loss factor of {eta:g} leaves the lossy modes' completeness to the "
                       f"argument-principle count, hundreds of sparse factorizations a solve"
                       if eta >= ARGUMENT_ETA else "")
                print(f"sandwich-vv: note: {c.path.name}: one solve of the study {name!r} "
                      f"will take {_format_seconds(e.seconds)} (estimated){why}",
                      file=sys.stderr, flush=True)
