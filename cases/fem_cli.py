"""The ``--model fem`` options of ``sandwich-vv modes`` and the solve behind them.

:mod:`cases.cli` calls :func:`add_arguments` when it builds its parser and
:func:`solve_from_args` for ``--model fem``; :func:`check_model_options`
refuses options of one model given to the other. Importing this module
imports nothing heavy (scikit-fem loads on the first solve).
"""

from __future__ import annotations

import argparse
import sys

from sandwich.errors import option_error

__all__ = ["add_arguments", "check_fem_options", "solve_from_args", "check_model_options",
           "FEM_OPTIONS", "MESH_OPTIONS"]

#: (attribute, option) of the fem-only options.
FEM_OPTIONS = (("element", "--element"), ("plane", "--plane"), ("nx", "--nx"),
               ("ny_skin", "--ny-skin"), ("ny_core", "--ny-core"), ("core", "--core"),
               ("vtu", "--vtu"))
_HSAPT_OPTIONS = (("elements", "--elements"), ("degree", "--degree"))
#: The fem options that the ``power`` subcommand shares (no ``--vtu``).
MESH_OPTIONS = FEM_OPTIONS[:-1]


def add_arguments(parser: argparse.ArgumentParser, *, title: str = "fem discretization (--model fem)",
                  plane_default: str = "strain", nx_help: str | None = None,
                  vtu: bool = True) -> argparse._ArgumentGroup:
    """Add the fem option group to a parser (``modes``; ``power`` reuses it
    with its own title and defaults, and without ``--vtu``)."""
    g = parser.add_argument_group(title)
    g.add_argument("--element", metavar="E",
                   help="q4 | q4-bbar | q4i | q9 (default q9): bilinear with full "
                        "integration (CalculiX CPE4), with B-bar (Abaqus CPE4), with "
                        "incompatible modes (CPE4I), or biquadratic")
    g.add_argument("--plane", metavar="P", help=f"strain | stress (default {plane_default})")
    g.add_argument("--nx", type=int, metavar="N", help=nx_help or "elements along the span "
                   "(default: converged for --modes; the paper's mesh is 150 1 10)")
    g.add_argument("--ny-skin", type=int, metavar="N", help="element layers through each skin")
    g.add_argument("--ny-core", type=int, metavar="N", help="element layers through the core")
    g.add_argument("--core", metavar="C", help="plane | antiplane (default plane): the core as "
                   "a plane elastic body, or with HSAPT's idealisation (no in-plane normal "
                   "stress), a diagnostic of what HSAPT leaves out")
    if vtu:
        g.add_argument("--vtu", metavar="DIR", help="write the mesh and the mode shapes to "
                       "DIR/*.vtu (ParaView)")
    return g


def check_fem_options(args, *, plane_default: str = "strain") -> tuple[str, str, str]:
    """(element, plane, core) of the fem options, each checked; ``--nx``,
    ``--ny-skin``, ``--ny-core`` at least 1."""
    from fem.constitutive import PLANES, check_core
    from fem.elements import ELEMENTS

    element = args.element or "q9"
    plane = args.plane or plane_default
    if element not in ELEMENTS:
        raise option_error("--element", f"unknown element {element!r}; choose from {', '.join(ELEMENTS)}")
    if plane not in PLANES:
        raise option_error("--plane", f"unknown plane {plane!r}; choose from {', '.join(PLANES)}")
    core = args.core or "plane"
    try:
        check_core(core, element)
    except ValueError as exc:
        raise option_error("--core", str(exc)) from None
    for attr, option in (("nx", "--nx"), ("ny_skin", "--ny-skin"), ("ny_core", "--ny-core")):
        value = getattr(args, attr)
        if value is not None and value < 1:
            raise option_error(option, f"must be at least 1, got {value}")
    return element, plane, core


def check_model_options(args) -> None:
    """Refuse an option that belongs to the other model."""
    own, other = ((_HSAPT_OPTIONS, FEM_OPTIONS) if args.model == "hsapt"
                  else (FEM_OPTIONS, _HSAPT_OPTIONS))
    for attr, option in other:
        if getattr(args, attr, None) is not None:
            raise option_error(option, f"is not an option of --model {args.model}")


def solve_from_args(args, beam, edges):
    """Validate the fem options, solve, and write ``--vtu`` if asked."""
    check_model_options(args)
    element, plane, core = check_fem_options(args)
    if args.vtu:
        from cases.outputs import check_output_dir

        check_output_dir(args.vtu, "--vtu")
    from fem.solver import default_mesh, solve

    _admit(args, beam, element, default_mesh(element, args.modes, beam, tuple(edges), plane))
    if args.plane is None and any(l.material.nu != 0.0 for l in beam.layers):
        # the default is the paper's model's (ABAQUS CPE4); against HSAPT it differs by
        # the skins' E / (1 - nu^2), a few % (the runner's reports take plane stress)
        print("sandwich-vv: note: plane strain, the default (the paper's CPE4 model); "
              "HSAPT's skins are plane-stress beams, a few % softer: --plane stress compares "
              "like with like", file=sys.stderr, flush=True)
    try:
        solution = solve(beam, edges, args.modes, element=element, plane=plane, nx=args.nx,
                         ny_skin=args.ny_skin, ny_core=args.ny_core, core=core)
    except ValueError as exc:
        raise option_error("--modes", str(exc)) from None
    if args.vtu:
        from .vtu import write_vtu

        try:
            write_vtu(solution, args.vtu)
        except OSError as exc:
            raise option_error("--vtu", f"cannot write to {args.vtu}: {exc.strerror or exc}") from None
    return solution


def _admit(args, beam, element: str, defaults: tuple[int, int, int]) -> None:
    """Refuse a mesh that cannot fit in ``--max-memory`` (:func:`cases.limits.fem_estimate`)."""
    from cases.limits import admit, fem_estimate, max_memory

    given = (args.nx, args.ny_skin, args.ny_core)
    nx, ns, nc = (d if g is None else g for g, d in zip(given, defaults))
    key = next((opt for g, opt in zip(given, ("--nx", "--ny-skin", "--ny-core")) if g is not None),
               "--modes")
    admit(fem_estimate(element, nx, ns, nc, args.modes, beam.is_lossy, beam.eta_max),
          max_memory(args),
          f"a {element} mesh of {nx} x ({ns}+{nc}+{ns}) elements for {args.modes} modes",
          key=key)
