"""A third-party solver's frequencies on the paper's mesh (the Table 2 peer file)."""

from __future__ import annotations

import json

from .base import edges_text

__all__ = ["read_peer"]


def read_peer(path: str, edges, paper_mesh) -> dict:
    """A third-party solver's frequencies on the paper's mesh, from a JSON file
    beside the case (written by ``benchmarks/fem_bench.py --write-gold``).

    Read when the study runs, so that a copy of the case elsewhere still loads;
    a missing or mismatched file makes the peer checks fail with the reason.

    Returns
    -------
    dict
        ``source`` (str) and ``frequencies_hz`` (list of float) for ``edges``.

    Raises
    ------
    OSError, ValueError
        The file cannot be read, has no frequencies for these edges, or is
        for another mesh.
    """
    with open(path) as fh:
        data = json.loads(fh.read())
    bc = edges_text(edges)
    freqs = data.get("frequencies_hz", {}).get(bc)
    if freqs is None:
        raise ValueError(f"{path} has no frequencies for the edges {bc!r}")
    if list(data.get("mesh", [])) != [paper_mesh.nx, paper_mesh.ny_skin, paper_mesh.ny_core]:
        raise ValueError(f"{path} is for the mesh {data.get('mesh')}, not the paper mesh")
    return {"source": data.get("source", path), "frequencies_hz": [float(v) for v in freqs]}
