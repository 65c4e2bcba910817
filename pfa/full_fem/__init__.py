"""The full system with the raft and base as plane FE models: an independent judge.

The machines are rigid bodies and the isolators spring-mass-spring (the
lumped blocks of :mod:`pfa.full`); each beam is the plane finite element
model of :mod:`fem`, its ports contact patches on the outer skin faces
(:mod:`fem.ports`); no modal truncation. In three modules:

* :mod:`pfa.full_fem.system`: the FE beams built and the coupled system
  solved, directly or with the reduced beams (:func:`build`, :func:`solve`,
  :func:`solve_port_direct`, the default mesh :func:`default_mesh`);
* :mod:`pfa.full_fem.hsapt_patch`: the same chain with HSAPT beams on the
  same contact patches, without modal truncation (what the footprint
  changes, by HSAPT alone);
* :mod:`pfa.full_fem.compare`: the comparisons with the progressive method
  (Fig. 5, the ``power_report`` study) and the footprint study.

See ``pfa/DERIVATION.md`` section 8.
"""

from .compare import (BANDS, band_powers, band_rel, compare_progressive, fig5_study,
                      patch_study, power_balance, power_report)
from .hsapt_patch import hsapt_patch_system, hsapt_port_receptance
from .system import (DEFAULT_ELEMENT, DEFAULT_PATCH, DEFAULT_PLANE, METHOD, FeSystem, build,
                     default_mesh, solve, solve_port_direct, stage_patch)

__all__ = ["solve", "default_mesh", "build", "FeSystem", "METHOD", "DEFAULT_ELEMENT",
           "DEFAULT_PLANE", "DEFAULT_PATCH", "BANDS", "band_powers", "compare_progressive",
           "patch_study", "power_balance", "hsapt_port_receptance", "fig5_study",
           "solve_port_direct", "stage_patch", "hsapt_patch_system", "power_report", "band_rel"]
