"""The ``sandwich-vv power`` subcommand: power flow spectra of a system of a case file.

Registered by :mod:`cases.cli` (``add_power_parser``); kept here so that the
power flow's options live with the power flow.

``--json`` prints one object, ``{"frequency_hz": [...], "power_w": {"P1": [...],
...}, "dissipated_w": {"S1": [...], ...}, "stages": [...], "warnings": [...], ...}``,
P<i> the time-averaged power into substructure i [W], frequencies log-spaced [Hz];
``warnings`` (also on stderr) names a beam port that does not move
(:func:`pfa.power.held_port_warnings`), a beam that gives out more power than it
takes in (:meth:`pfa.power.PowerResult.passivity_warnings`) and, for the modal
methods, powers more than 10 % off the same beams without modal truncation; for
``--method full``, powers that move by more than 1 % on a mesh of twice the
elements (:func:`pfa.resolution.full_resolution_warnings`).
``truncation`` (the modal methods; null for the full ones) is that estimate
(:func:`pfa.truncation.truncation_estimate`): ``power_error`` and ``at_hz`` per
``P<i>`` not zero by physics (the largest relative error over the frequencies, and
where), ``receptance_error`` per beam (null: none of its ports moves),
``n_modes``, ``frequencies`` (how many were compared), ``every_frequency`` (false:
a sample above ``interpolated_to_hz``, the errors lower bounds) and
``interpolated_to_hz``; null too where nothing is to compare (no beam, or no power
that is not zero by physics: a chain in which nothing dissipates) and with
``--no-truncation-check``.
With ``--method full-fem`` (every beam a plane FE model, :mod:`pfa.full_fem`)
the object also has ``"mesh"``: each beam's FE discretization.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from sandwich.errors import CaseError, option_error
from cases.limits import add_max_memory_option, admit, max_memory, power_estimate
from cases.outputs import atomic_file, check_output_file, plot_formats
from cases.fem_cli import MESH_OPTIONS
from cases.schema import MAGNITUDE

__all__ = ["add_power_parser", "cmd_power", "select_system", "format_power_table", "write_csv"]

METHOD_CHOICES = ("progressive", "direct", "full", "full-fem")
#: (attribute, option) of the full-fem options: the fem mesh options of
#: :mod:`cases.fem_cli` (the same definitions) and the footprint.
FEM_POWER_OPTIONS = MESH_OPTIONS + (("patch", "--patch"),)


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
                   help="progressive (Eq. 2), direct (coupled solve of the same mobilities), "
                        "full (no modal truncation) or full-fem (no modal truncation, every "
                        "beam a plane finite element model, its ports contact patches); "
                        "default progressive")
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
    from cases import fem_cli

    g = fem_cli.add_arguments(
        p, title="full-fem model (--method full-fem), every beam alike", plane_default="stress",
        nx_help="elements along the span at least (default: per beam, converged for the "
                "highest frequency asked, pfa.full_fem.default_mesh)", vtu=False)
    g.add_argument("--patch", type=float, metavar="M",
                   help="contact footprint of every port [m], overriding the case's "
                        "'patch' keys (default: the key, else 0.010)")
    p.add_argument("--jobs", type=int, metavar="N",
                   help="solve the beams' modes (modal methods) in up to N processes side by "
                        "side (default: one per beam, at most the machine's cores; 1: none)")
    p.add_argument("--no-truncation-check", action="store_true",
                   help="modal methods: skip the estimate of the modal truncation's error "
                        "(the same beams solved without it, pfa.truncation; 0.1-0.3 s, "
                        "seconds for a band past the modes)")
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
    if args.jobs is not None and args.jobs < 1:
        raise option_error("--jobs", f"must be at least 1, got {args.jobs}")
    if args.degree is not None and args.degree < 3:
        raise option_error("--degree", f"must be at least 3, got {args.degree}")
    if args.method != "full" and (args.elements or args.degree):
        raise option_error("--elements" if args.elements else "--degree",
                            "applies to --method full only")
    fem_given = [opt for attr, opt in FEM_POWER_OPTIONS if getattr(args, attr) is not None]
    if args.method != "full-fem" and fem_given:
        raise option_error(fem_given[0], "applies to --method full-fem only")
    fem = None
    if args.method == "full-fem":
        from cases.fem_cli import check_fem_options

        if args.modes is not None:
            raise option_error("--modes", "does not apply to --method full-fem (no modal "
                                          "truncation)")
        element, plane, core = check_fem_options(args, plane_default="stress")
        if args.patch is not None and not (args.patch > 0 and np.isfinite(args.patch)):
            raise option_error("--patch", f"must be a positive length in m, got {args.patch:g}")
        fem = {"element": element, "plane": plane, "core": core, "nx": args.nx,
               "ny_skin": args.ny_skin, "ny_core": args.ny_core, "patch": args.patch}
    if args.csv:
        check_output_file(args.csv, "--csv")
    if args.plot:
        check_output_file(args.plot, "--plot", formats=plot_formats())
    case = load_case(args.case)
    system = select_system(case, args.system)
    fmin, fmax, points = _frequencies(args, system)
    if fem is not None:
        for stage in system.stages:
            if stage.kind == "beam" and args.patch is not None and args.patch > stage.beam.length:
                raise option_error("--patch", f"is longer than beam {stage.name!r} "
                                              f"({stage.beam.length:g} m): {args.patch:g} m")
    _admit(args, system, points, fmax, fem)
    f = np.geomspace(fmin, fmax, points)
    options = {}
    if args.elements:
        options["elements"] = args.elements
    if args.degree:
        options["degree"] = args.degree
    try:
        if fem is not None:
            from pfa import full_fem

            result = full_fem.solve(system, f, **fem)
        else:
            if args.method in ("progressive", "direct"):
                _solve_beams(system, args.modes, args.jobs)
            result = power_flow(system, f, method=args.method, n_modes=args.modes, **options)
    except ValueError as exc:   # e.g. more modes than a beam's mesh has
        raise option_error("--modes" if args.modes else "--method", str(exc)) from None
    from pfa.power import held_port_warnings, lossless_warnings

    truncation = None   # (None too where nothing is to compare: a lossless chain, say)
    if args.method in ("progressive", "direct") and not args.no_truncation_check:
        from pfa.truncation import truncation_estimate

        truncation = truncation_estimate(system, result)
    warnings = (held_port_warnings(system, result) + lossless_warnings(system)
                + result.passivity_warnings() + (truncation.warnings() if truncation else []))
    if args.method == "full":
        from pfa.full import DEFAULT_DEGREE, DEFAULT_ELEMENTS
        from pfa.resolution import full_resolution_warnings

        warnings += full_resolution_warnings(system, result, args.elements or DEFAULT_ELEMENTS,
                                             args.degree or DEFAULT_DEGREE)
    for w in warnings:
        print(f"sandwich-vv: warning: {w}", file=sys.stderr)
    if args.csv:
        write_csv(result, args.csv)
    if args.plot:
        from cases.power_plot import plot_power

        with atomic_file(args.plot) as tmp:
            plot_power({args.method: result}, tmp,
                       title=f"{system.title or system.name} ({args.method})")
    if args.json:
        out = {"case": str(args.case), **result.to_dict(), "warnings": warnings,
               "truncation": truncation.to_dict() if truncation else None}
        if fem is not None:
            out["mesh"] = result.discretization["beams"]
        # json.dumps, not json.dump: only the one-shot call uses the C encoder
        # (22 000 floats: 0.01 s against 0.17 s)
        sys.stdout.write(json.dumps(out) + "\n")
    else:
        print(format_power_table(result, case_name=str(args.case), truncation=truncation))
    return 0


def _solve_beams(system, n_modes: int | None, jobs: int | None) -> None:
    """The modal methods' beam modes, solved side by side (:func:`pfa.beams.solve_beams`):
    ``jobs`` processes, by default one per beam up to the machine's cores."""
    from pfa.beams import solve_beams

    requests = [(s.beam, tuple(s.edges), n_modes or system.beam_modes(s))
                for s in system.stages if s.kind == "beam"]
    solve_beams(requests, jobs=jobs if jobs is not None else (os.cpu_count() or 1))


def _admit(args, system, n_points: int, fmax: float, fem: dict | None = None) -> None:
    """Refuse a request that cannot fit in ``--max-memory`` (:func:`cases.limits.power_estimate`),
    naming the option whose size costs most."""
    fem = fem or {}
    mesh_keys = ("nx", "ny_skin", "ny_core", "patch")

    def estimate(points=2, modes=None, elements=None, degree=None, **mesh):
        opts = {"element": fem.get("element", "q9"), **mesh} if args.method == "full-fem" else {}
        return power_estimate(system, points, modes, args.method, elements=elements,
                              degree=degree, fmax_hz=fmax, **opts)

    est = estimate(n_points, args.modes, args.elements, args.degree,
                   **{k: fem.get(k) for k in mesh_keys})
    alone = {"--points": estimate(points=n_points) if args.points else None,
             "--modes": estimate(modes=args.modes) if args.modes else None,
             "--elements": estimate(elements=args.elements) if args.elements else None,
             "--degree": estimate(degree=args.degree) if args.degree else None}
    for k in mesh_keys:
        if fem.get(k) is not None:
            alone["--" + k.replace("_", "-")] = estimate(**{k: fem[k]})
    given = {k: e.bytes for k, e in alone.items() if e is not None}
    key = max(given, key=given.get) if given else "--method"
    modes = args.modes or system.n_modes
    what = (f"{args.method} power flow at {n_points} frequencies"
            + ("" if args.method in ("full", "full-fem") else f" with {modes} modes per beam"))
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


def format_power_table(result, case_name: str = "", truncation=None) -> str:
    """A readable summary: per stage, the peak and the band-integrated power (and the
    modal truncation's estimated error, :class:`pfa.truncation.TruncationEstimate`)."""
    import numpy as np

    f = result.frequency_hz
    lines = [
        f"{case_name}: system {result.system}, method {result.method}, "
        f"{f.size} frequencies {f[0]:g}-{f[-1]:g} Hz (log-spaced)",
    ]
    if result.n_modes and any(v is not None for v in result.n_modes.values()):
        lines.append("  modes per beam: " + ", ".join(f"{k} {v}" for k, v in result.n_modes.items()))
    if result.method == "full-fem":
        lines.append("  plane FE beams: " + "; ".join(
            f"{k} {d['element']} {d['nx']} x ({d['ny_skin']}+{d['ny_core']}+{d['ny_skin']}), "
            f"plane {d['plane']}, core {d['core']}, patch {1000 * d['patch_m']:g} mm"
            for k, d in result.discretization["beams"].items()))
    elif result.discretization:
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
    if truncation is not None:
        from pfa.truncation import percent

        where = ("every frequency" if truncation.every_frequency else
                 f"{truncation.frequency_hz.size} of the frequencies, a lower bound")
        lines.append(f"  modal truncation ({where}): {truncation.summary()}; "
                     + ", ".join(f"{p} {percent(v)}" for p, v in truncation.power_error.items()))
    return "\n".join(lines)
