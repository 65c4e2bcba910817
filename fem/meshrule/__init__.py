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

The package in three parts: :mod:`fem.meshrule.calibration`, the constants
and the study that set them; :mod:`fem.meshrule.estimates`, where the modes
asked lie and which waves propagate there, from the beam's section alone; and
:mod:`fem.meshrule.rule`, the default mesh and the adequacy warnings.
"""

from .calibration import (BILINEAR_FACTOR, CLAMPED_FACTOR, LOCKING, MAX_DOFS, Q9_BENDING_ASPECT,
                          Q9_CORE_PER_HALF_WAVE, Q9_PER_HALF_WAVE, Q9_PER_SHEAR_LAG,
                          Q9_SKIN_ASPECT, Q9_SKIN_PER_HALF_WAVE, TARGET, TARGET_Q4I)
from .estimates import (WaveEstimate, roundoff_estimate, shear_lag_length, skin_bending_shares,
                        wave_estimate)
from .rule import MeshPlan, adequacy, default_mesh, dofs, mesh_plan, negative_loss_factor_warning

__all__ = ["default_mesh", "mesh_plan", "adequacy", "MeshPlan", "WaveEstimate",
           "wave_estimate", "shear_lag_length", "roundoff_estimate", "skin_bending_shares",
           "dofs", "negative_loss_factor_warning", "Q9_PER_HALF_WAVE", "CLAMPED_FACTOR",
           "Q9_PER_SHEAR_LAG", "Q9_SKIN_ASPECT", "Q9_BENDING_ASPECT", "Q9_CORE_PER_HALF_WAVE",
           "Q9_SKIN_PER_HALF_WAVE", "BILINEAR_FACTOR", "MAX_DOFS", "TARGET", "TARGET_Q4I",
           "LOCKING"]
