"""The ``sandwich-vv power`` subcommand: power flow spectra of a system of a case file.

Registered by :mod:`cases.cli` (``add_power_parser``); kept here so that the
power flow's options live with the power flow.

``--json`` prints one object, ``{"frequency_hz": [...], "power_w": {"P1": [...],
...}, "dissipated_w": {"S1": [...], ...}, "stages": [...], ...}``, P<i> the
time-averaged power into substructure i [W], frequencies log-spaced [Hz].
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from sandwich.errors import CaseError, option_error
from cases.limits import add_max_memory_option, admit, max_memory, power_estimate
from cases.outputs import atomic_file, check_output_file, plot_formats
from cases.schema import MAGNITUDE

__all__ = ["add_power_parser", "cmd_power", "select_system", "format_power_table", "write_csv"]

METHOD_CHOICES = ("progressive", "direct", "full")


def add_power_parser(sub) -> argparse.ArgumentParser:
    """Add the ``power`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "power", help="power flow spectra of a floating raft system",
        description="Time-averaged power into every substructure of a system of a case "
                    "file, by the progressive method of Eq. (2), the direct coupled solve, "
                    "or the full model without modal truncation.")
    p.add_argument("case", type=Path, help="case file (TOML)")
    p.add_argument("--system", help="system name in the case (default: the only system)")
    p.add_argument("--method", default="progressive", choices=METHOD_CHOICES,
                   help="progressive (Eq. 2), direct (coupled solve of the same mobilities) "
                        "or full (no modal truncation); default progressive")
    g = p.add_argument_group("frequencies (default: the case's grid), log-spaced")
    g.add_argument("--fmin", type=float, metavar="F", help="lowest frequency [Hz]")
    g.add_argument("--fmax", type=float, metavar="F", help="highest frequency [Hz]")
    g.add_argument("--points", type=int, metavar="N", help="number of frequencies")
    p.add_argument("--modes", type=int, metavar="N",
                   help="elastic modes per beam for the modal methods (default: the case's)")
    f = p.add_argument_group("full model discretization, per beam")
    f.add_argument("--elements", type=int, metavar="N",
                   help="at least N elements over the span, nodes at every port (default 12)")
    f.add_argument("--degree", type=int, metavar="P",
                   help="degree of the deflections, >= 3 (default 10)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--csv", type=Path, metavar="FILE", help="write the spectra as CSV")
    p.add_argument("--plot", type=Path, metavar="FILE.png",
                   help="plot the spectra to a PNG (or any format matplotlib writes: .pdf, .svg ...)")
    add_max_memory_option(p)
    p.set_defaults(func=cmd_power)
    return p


def select_system(case, name: str | None):
    """The system ``name`` of a loaded case; with None, its only system."""
    systems = case.sections.get("systems", {})
    if not systems:
        raise CaseError(str(case.path), "systems", "the case defines no [systems.NAME] table")
    if name is None:
        if len(systems) == 1:
            return next(iter(systems.values()))
        raise CaseError(str(case.path), "systems",
                        f"the case has {len(systems)} systems ({', '.join(systems)}); "
                        f"name one with --system")
    if name not in systems:
        raise CaseError(str(case.path), f"systems.{name}",
                        f"no such system; the case has {', '.join(systems)}")
    return systems[name]


def _frequencies(args, system) -> tuple[float, float, int]:
    """(fmin, fmax, points) of the request, checked (allocated later: points may be huge)."""
    import numpy as np

    g = system.frequency
    fmin = g.fmin if args.fmin is None else args.fmin
    fmax = g.fmax if args.fmax is None else args.fmax
    points = g.points if args.points is None else args.points
    for opt, v in (("--fmin", fmin), ("--fmax", fmax)):
        if not (v > 0 and np.isfinite(v)):
            raise option_error(opt, f"must be a positive frequency in Hz, got {v:g}")
        if not MAGNITUDE[0] <= v <= MAGNITUDE[1]:  # as in a case file: omega^2 must not overflow
            raise option_error(opt, f"must lie in [{MAGNITUDE[0]:g}, {MAGNITUDE[1]:g}] Hz, "
                                    f"got {v:g}")
    if not fmax > fmin:
        raise option_error("--fmax", f"must exceed the lowest frequency ({fmin:g} Hz), "
                                      f"got {fmax:g}")
    if points < 2:
        raise option_error("--points", f"must be at least 2, got {points}")
    return fmin, fmax, points


def cmd_power(args) -> int:
    import numpy as np

    from cases.loader import load_case
    from pfa.power import power_flow

    if args.modes is not None and args.modes < 1:
        raise option_error("--modes", f"must be at least 1, got {args.modes}")
    if args.elements is not None and args.elements < 1:
        raise option_error("--elements", f"must be at least 1, got {args.elements}")
    if args.degree is not None and args.degree < 3:
        raise option_error("--degree", f"must be at least 3, got {args.degree}")
    if args.method != "full" and (args.elements or args.degree):
        raise option_error("--elements" if args.elements else "--degree",
                            "applies to --method full only")
    if args.csv:
        check_output_file(args.csv, "--csv")
    if args.plot:
        check_output_file(args.plot, "--plot", formats=plot_formats())
    case = load_case(args.case)
    system = select_system(case, args.system)
    fmin, fmax, points = _frequencies(args, system)
    _admit(args, system, points)
    f = np.geomspace(fmin, fmax, points)
    options = {}
    if args.elements:
        options["elements"] = args.elements
    if args.degree:
        options["degree"] = args.degree
    try:
        result = power_flow(system, f, method=args.method, n_modes=args.modes, **options)
    except ValueError as exc:   # e.g. more modes than a beam's mesh has
        raise option_error("--modes" if args.modes else "--method", str(exc)) from None
    if args.csv:
        write_csv(result, args.csv)
    if args.plot:
        from cases.power_plot import plot_power

        with atomic_file(args.plot) as tmp:
            plot_power({args.method: result}, tmp,
                       title=f"{system.title or system.name} ({args.method})")
    if args.json:
        json.dump({"case": str(args.case), **result.to_dict()}, sys.stdout)
        sys.stdout.write("\n")
    else:
        print(format_power_table(result, case_name=str(args.case)))
    return 0


def _admit(args, system, n_points: int) -> None:
    """Refuse a request that cannot fit in ``--max-memory`` (:func:`cases.limits.power_estimate`),
    naming the option whose size costs most."""
    def estimate(points=2, modes=None, elements=None, degree=None):
        return power_estimate(system, points, modes, args.method, elements=elements,
                              degree=degree)

    est = estimate(n_points, args.modes, args.elements, args.degree)
    alone = {"--points": estimate(points=n_points) if args.points else None,
             "--modes": estimate(modes=args.modes) if args.modes else None,
             "--elements": estimate(elements=args.elements) if args.elements else None,
             "--degree": estimate(degree=args.degree) if args.degree else None}
    given = {k: e.bytes for k, e in alone.items() if e is not None}
    key = max(given, key=given.get) if given else "--method"
    modes = args.modes or system.n_modes
    what = (f"{args.method} power flow at {n_points} frequencies"
            + ("" if args.method == "full" else f" with {modes} modes per beam"))
    admit(est, max_memory(args), what, key=key)


def write_csv(result, path: Path) -> None:
    """Columns: frequency_hz, P1_w ... Pn_w, D_S1_w ... D_Sn_w."""
    import numpy as np

    keys = list(result.power_w)
    dkeys = list(result.dissipated_w)
    header = ["frequency_hz", *(f"{k}_w" for k in keys), *(f"D_{k}_w" for k in dkeys)]
    data = np.column_stack([result.frequency_hz, *(result.power_w[k] for k in keys),
                            *(result.dissipated_w[k] for k in dkeys)])
    try:
        with atomic_file(path) as tmp:
            np.savetxt(tmp, data, delimiter=",", header=",".join(header), comments="",
                       fmt="%.10e")
    except OSError as exc:
        raise option_error("--csv", f"cannot write {path}: {exc.strerror or exc}") from None


def format_power_table(result, case_name: str = "") -> str:
    """A readable summary: per stage, the peak and the band-integrated power."""
    import numpy as np

    f = result.frequency_hz
    lines = [
        f"{case_name}: system {result.system}, method {result.method}, "
        f"{f.size} frequencies {f[0]:g}-{f[-1]:g} Hz (log-spaced)",
    ]
    if result.n_modes and any(v is not None for v in result.n_modes.values()):
        lines.append("  modes per beam: " + ", ".join(f"{k} {v}" for k, v in result.n_modes.items()))
    if result.discretization:
        lines.append("  full model: " + "; ".join(
            f"{k} {d['elements']} elements of degree {d['degree_w']}"
            for k, d in result.discretization.items()))
    total_in = np.trapezoid(result.P(1), f)
    lines += ["", f"  {'':<4} {'stage':<18} {'kind':<10} {'peak P [W]':>11} {'at [Hz]':>9} "
                  f"{'int P df [W Hz]':>16} {'dissipated':>11}"]
    for i, (name, kind) in enumerate(zip(result.stage_names, result.stage_kinds)):
        P = result.P(i + 1)
        k = int(np.argmax(P))
        d = np.trapezoid(result.dissipated_w[f"S{i + 1}"], f) / total_in
        lines.append(f"  P{i + 1:<3} {name:<18} {kind:<10} {P[k]:>11.4e} {f[k]:>9.2f} "
                     f"{np.trapezoid(P, f):>16.6e} {100 * d:>10.2f}%")
    lines.append("  (dissipated: share of the band-integrated input power P1)")
    return "\n".join(lines)
