"""Whether the full model's beam mesh resolves a result's band.

The full model (:mod:`pfa.full`) is the modal methods' reference, but its beams' mesh
(``--elements``, ``--degree``; default 12 elements of degree 10) is fixed, not made
for the band: converged to 1e-6 on the Section 4 case up to 1 kHz, off by a factor of
395 in P5 at 40 kHz (a reviewer's band of 1-40 kHz, against 60 elements of degree
16). :func:`full_resolution_warnings` solves the same chain on a mesh of twice the
elements and two degrees more at a few of the result's frequencies in the upper half
of its band (log scale; the spectra's peaks and a log-spaced sample,
:func:`pfa.truncation.check_frequencies`) and says so when a power moves by more than
:data:`REFINE_RTOL`. Only the upper half: a mesh that does not resolve a band fails at
its top, while the bottom of a floating chain's band is limited by the solve's
conditioning, not by the mesh (the power into a free raft of a lossy skin at 1 Hz,
3e-12 W of nearly quadrature amplitudes, moved by 26 % on the refined mesh).
"""

from __future__ import annotations

import numpy as np

from sandwich.systems import System

__all__ = ["full_resolution_warnings", "REFINE_RTOL", "REFINE_CHECKS"]

#: A power moving by more than this on the refined mesh is a warning.
REFINE_RTOL = 0.01
#: Frequencies solved on the refined mesh.
REFINE_CHECKS = 8


def full_resolution_warnings(system: System, result, elements: int, degree: int) -> list[str]:
    """One sentence when the full ``result`` (its mesh: ``elements``, ``degree``) moves by
    more than :data:`REFINE_RTOL` on the refined mesh at some check frequency, else
    ``[]``. Powers zero by physics (:func:`pfa.truncation.zero_powers`) are not
    compared."""
    if result.method != "full":
        return []
    from .power import power_flow
    from .truncation import check_frequencies, percent, zero_powers

    f_all = np.asarray(result.frequency_hz, float)
    upper = f_all >= np.sqrt(f_all[0] * f_all[-1])
    f = check_frequencies(f_all[upper], [np.asarray(p)[upper] for p in result.power_w.values()],
                          REFINE_CHECKS)
    fine = power_flow(system, f, method="full", elements=2 * elements, degree=degree + 2)
    at = np.searchsorted(f_all, f)
    zero = zero_powers(system, result)
    worst = (0.0, "", 0.0)
    for i in range(system.n_stages):
        if i in zero:
            continue
        k = f"P{i + 1}"
        q = fine.power_w[k]
        e = np.divide(np.abs(result.power_w[k][at] - q), np.abs(q), out=np.zeros(f.size),
                      where=q != 0)
        j = int(np.argmax(e))
        if e[j] > worst[0]:
            worst = (float(e[j]), k, float(f[j]))
    if not worst[0] > REFINE_RTOL:
        return []
    e, k, fk = worst
    return [f"the full model's mesh ({elements} elements of degree {degree} a beam) does not "
            f"resolve the band: {k} at {fk:.4g} Hz moves by {percent(e)} on {2 * elements} "
            f"elements of degree {degree + 2} (the largest of {f.size} frequencies checked); "
            f"--elements and --degree"]
