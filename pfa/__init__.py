"""Power flow of a floating sandwich raft isolation system (Sections 2 and 4 of the paper).

Substructures as two-port mobilities over frequency (:mod:`pfa.machines`,
:mod:`pfa.isolators`, :mod:`pfa.beams`), joined by the progressive
equivalent-mobility method of Eq. (2) (:mod:`pfa.progressive`), checked by a
direct coupled solve of the same mobilities (:mod:`pfa.direct`), by a full
model without modal truncation (:mod:`pfa.full`), and by the full system with
the raft and base as plane FE models on contact patches (:mod:`pfa.full_fem`);
the modal methods' truncation error is estimated for any chain by
:mod:`pfa.truncation`. The derivation, with the sign convention, is in
``DERIVATION.md`` beside this file.

Examples
--------
A 10 kg machine on one lossy mount on a free-free sandwich raft:

>>> import numpy as np
>>> from pfa import power_flow
>>> from sandwich.model import Beam, Layer, Material
>>> from sandwich.systems import (BeamStage, Excitation, FrequencyGrid, IsolatorSet,
...                               MachineSet, Ports, System)
>>> skin = Material("glass_ceramic", E=36e9, nu=0.3, rho=4400.0)
>>> foam = Material("pvc", E=50e6, nu=0.25, rho=52.06, G=20e6, eta=0.05)
>>> raft = Beam("raft", 0.3, 0.03, Layer(skin, 1e-3), Layer(foam, 0.02), Layer(skin, 1e-3))
>>> system = System("demo", (MachineSet("machine", (10.0,), (0.1,), ((0.0,),)),
...                          IsolatorSet("mount", 1, 1e4, 0.1, 0.05),
...                          BeamStage("raft", raft, ("free", "free"), Ports("top", (0.15,)))),
...                 Excitation((1.0,)), FrequencyGrid(1.0, 1000.0, 100), n_modes=10)
>>> r = power_flow(system, [5.0, 50.0])
>>> sorted(r.power_w)
['P1', 'P2', 'P3']
>>> bool(np.allclose(r.P(2) - r.P(3), r.dissipated("mount"), rtol=1e-9))   # the mount's share
True
"""

from sandwich.lazy import lazy_exports

# The light modules (numpy only) load now; the functions ``direct`` and
# ``progressive`` share their modules' names, and importing them here makes the
# names mean the functions whatever is imported later.
from .direct import direct
from .progressive import equivalent_mobilities, progressive
from .response import ChainResponse
from .twoport import TwoPort

# The rest loads on first use (PEP 562): every ``sandwich-vv`` command imports
# cases.power_cli to build its parser, and ``modes`` should not pay for hsapt, the
# beams' mobilities or scipy.signal.
_LAZY = {
    **dict.fromkeys(("beam_mobility", "beam_modes", "modal_mobility", "port_modes"), "beams"),
    **dict.fromkeys(("build_full_model", "full_response"), "full"),
    **dict.fromkeys(("isolator_dissipation", "isolator_mobility"), "isolators"),
    **dict.fromkeys(("machine_mobility", "rigid_point_mobility"), "machines"),
    **dict.fromkeys(("METHODS", "PowerResult", "chain_mobilities", "power_flow",
                     "stage_mobility"), "power"),
    **dict.fromkeys(("STUDIES", "Studies", "Study", "study"), "studies"),
    **dict.fromkeys(("CLAIMS", "ClaimMetric", "evaluate_claims"), "claims"),
    **dict.fromkeys(("TruncationEstimate", "truncation_estimate"), "truncation"),
}

__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

__all__ = [
    "power_flow", "PowerResult", "METHODS", "chain_mobilities", "stage_mobility",
    "TwoPort", "ChainResponse", "progressive", "equivalent_mobilities", "direct",
    "machine_mobility", "rigid_point_mobility", "isolator_mobility", "isolator_dissipation",
    "beam_mobility", "beam_modes", "modal_mobility", "port_modes",
    "build_full_model", "full_response",
    "Study", "Studies", "STUDIES", "study", "ClaimMetric", "CLAIMS", "evaluate_claims",
    "TruncationEstimate", "truncation_estimate",
]
