"""CalculiX 2.20 as a peer: the same plane mesh as ``fem`` in a ``*FREQUENCY`` step.

Writes the nodes and CPE4 elements of :class:`fem.SandwichMesh` (the same node
coordinates and connectivity as our q4 mesh), one solid section per layer with
the beam width as the out-of-plane thickness, and reads the eigenfrequencies
back from the ``.dat`` file. CalculiX expands each CPE4 into a fully
integrated C3D8 brick (no B-bar), so its numbers are those of our ``q4`` on
the same mesh. Used by the benchmark only; tests do not need CalculiX.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np

from fem.mesh import LAYERS, SandwichMesh

__all__ = ["ccx_available", "write_input", "run_ccx", "read_frequencies"]


def ccx_available() -> str | None:
    """Path of the ``ccx`` executable, or None."""
    return shutil.which("ccx")


def end_nodes(smesh: SandwichMesh, edge: str, end: str) -> np.ndarray:
    """0-based nodes of one end face that an edge condition holds (q4 mesh)."""
    p = smesh.mesh.p
    x0 = 0.0 if end == "left" else smesh.beam.length
    on = np.abs(p[0] - x0) < 1e-9 * smesh.beam.length
    if edge == "clamped-skins":
        y, yi = p[1], smesh.interfaces
        eps = 1e-9 * smesh.beam.depth
        on &= (y <= yi[1] + eps) | (y >= yi[2] - eps)
    return np.flatnonzero(on)


def write_input(smesh: SandwichMesh, path: Path, n_modes: int, plane: str = "strain",
                edges: tuple[str, str] = ("free", "free")) -> Path:
    """Write a CalculiX input deck ``path`` (``.inp``) for the lowest modes."""
    beam = smesh.beam
    etype = {"strain": "CPE4", "stress": "CPS4"}[plane]
    p, t = smesh.mesh.p, smesh.mesh.t
    lines = ["*HEADING", f"sandwich-vv fem peer: {beam.name} {smesh.nx}x{smesh.ny}", "*NODE"]
    lines += [f"{i + 1}, {x:.12e}, {y:.12e}" for i, (x, y) in enumerate(p.T)]
    # CalculiX wants counter-clockwise nodes; skfem's tensor mesh runs clockwise
    for layer in LAYERS:
        cells = smesh.layer_elements(layer)
        lines.append(f"*ELEMENT, TYPE={etype}, ELSET=E{layer.upper()}")
        for e in cells:
            n = t[::-1, e] + 1
            lines.append(f"{e + 1}, {n[0]}, {n[1]}, {n[2]}, {n[3]}")
    for layer in LAYERS:
        mat = getattr(beam, layer).material
        lines.append(f"*MATERIAL, NAME=M{layer.upper()}")
        if mat.is_isotropic:
            lines += ["*ELASTIC", f"{mat.E:.10e}, {mat.nu:.10e}"]
        else:
            E, nu, G = mat.E, mat.nu, mat.G
            lines += ["*ELASTIC, TYPE=ENGINEERING CONSTANTS",
                      f"{E:.10e}, {E:.10e}, {E:.10e}, {nu:.10e}, {nu:.10e}, {nu:.10e}, {G:.10e}, {G:.10e},",
                      f"{G:.10e}"]
        lines += ["*DENSITY", f"{mat.rho:.10e}"]
        lines += [f"*SOLID SECTION, ELSET=E{layer.upper()}, MATERIAL=M{layer.upper()}",
                  f"{beam.width:.10e}"]
    bc = []
    for end, edge in zip(("left", "right"), edges):
        if edge == "free":
            continue
        dofs = "2, 2" if edge == "simply-supported" else "1, 2"
        bc += [f"{n + 1}, {dofs}" for n in end_nodes(smesh, edge, end)]
    if bc:
        lines += ["*BOUNDARY"] + bc
    lines += ["*STEP", "*FREQUENCY", f"{n_modes}", "*END STEP", ""]
    path = Path(path)
    path.write_text("\n".join(lines))
    return path


def run_ccx(inp: Path, env: dict | None = None) -> float:
    """Run ``ccx`` on a deck (in the environment ``env``, default this one's);
    return the wall time [s]."""
    inp = Path(inp)
    t = time.perf_counter()
    subprocess.run(["ccx", "-i", inp.stem], cwd=inp.parent, check=True, env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t


def read_frequencies(inp: Path) -> np.ndarray:
    """Eigenfrequencies [Hz] from the ``.dat`` file of a ``*FREQUENCY`` run."""
    text = Path(inp).with_suffix(".dat").read_text()
    block = text.split("E I G E N V A L U E   O U T P U T")[1]
    block = block.split("P A R T I C I P A T I O N")[0]
    rows = re.findall(r"^\s*(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$", block, re.M)
    return np.array([float(r[3]) for r in rows])


GOLD = Path(__file__).resolve().parents[1] / "cases" / "gold" / "calculix_appendix_b_paper_mesh.json"


def write_gold(path: Path = GOLD, workdir: Path | None = None) -> dict:
    """Run CalculiX on the paper's mesh (q4 = CPE4, plane strain) of the
    Appendix B beam for three edge conditions and store the elastic
    frequencies as a peer reference for ``tests/test_fem_paper.py``.
    Regenerate on purpose only (``python benchmarks/fem_bench.py --write-gold``)."""
    import json
    import tempfile

    from cases.loader import CASES_DIR, load_case

    beam = load_case(CASES_DIR / "appendix_b.toml").beams["appendix_b"]
    smesh = SandwichMesh.of(beam, 150, 1, 10)
    workdir = Path(workdir or tempfile.mkdtemp(prefix="ccx_gold_"))
    version = subprocess.run(["ccx", "-v"], capture_output=True, text=True).stdout.strip()
    out = {"source": "CalculiX " + version.replace("This is Version ", "") +
                     " (Debian calculix-ccx), *FREQUENCY, CPE4 plane strain, written by "
                     "benchmarks/ccx_peer.py write_gold()",
           "beam": "cases/appendix_b.toml appendix_b", "mesh": [150, 1, 10],
           "frequencies_hz": {}}
    for bc in ("free", "clamped", "clamped-skins"):
        n_rigid = 3 if bc == "free" else 0
        inp = write_input(smesh, workdir / f"gold_{bc}.inp", 13 + n_rigid, edges=(bc, bc))
        run_ccx(inp)
        out["frequencies_hz"][bc] = [float(v) for v in read_frequencies(inp)[n_rigid:]]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1) + "\n")
    return out
