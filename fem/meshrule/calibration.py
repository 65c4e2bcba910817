"""The calibrated constants of the default FE mesh (:mod:`fem.meshrule`), and
the study that set them.

The study (``benchmarks/meshrule_study.py``)
---------------------------------------------
Target, q9, simply supported, against the exact plane-elasticity solution
(:mod:`fem.exact`): every requested frequency within 1e-3 relative, every
loss factor within 1e-2 (of ``max(|eta|, 0.01 max eta_layer)``); modes
paired by the nearest complex eigenvalue. Eight beams across the documented
ranges (L, top skin / core E, G, rho, eta, c / bottom skin):

==============  ==========================================================
appB            0.3 m, glass-ceramic 0.5 / 50, 20 MPa, 52, 0.05, 19 mm / same
asym            0.5 m, Al 1.2 / 80, 25 MPa, 80, 0.08, 15 mm / glass-epoxy 0.6
thin_long       2 m, Al 0.2 / 5, 2 MPa, 30, 0.5, 3 mm / CFRP 0.2
thick_short     0.1 m, steel 5 / 500, 180 MPa, 300, 0.1, 60 mm / steel 5
stiff_thin      1 m, steel 0.5 / 500, 150 MPa, 200, 0.02, 10 mm / Al 2
soft_thick      0.5 m, CFRP 1 / 5, 1.5 MPa, 40, 0.3, 60 mm / CFRP 1
gfrp_mid        1 m, glass-epoxy 2 / 100, 35 MPa, 100, 0.05, 30 mm / same
short_thinskin  0.1 m, Al 0.2 / 20, 8 MPa, 60, 0.2, 3 mm / glass-ceramic 0.2
==============  ==========================================================

* Elements per half-wavelength: with 4 (the first draft) the 10th
  frequency was off by up to 7.3e-3 (soft_thick; 6.3e-3 short_thinskin),
  falling like h^2.5-2.9 (1.5x: 2.7e-3, 2x: 1.3e-3); hence 10. A beam
  Hypothesis found (1 m, 3.9 mm steel skins on a 31 mm, 5 MPa core: skins
  bending on their own, ``s_b`` = 0.64) kept 2.6e-3 at 10.5 per
  half-wave and 5.3e-4 at 21, hence the ``(1 + s_b)`` factor and the
  bending aspect cap (its 4th mode: 1.3e-3 with the cap alone, 5.4e-4 with
  both).
* Through the core: soft_thick, 40 modes, 5 core layers (2 per half-wave)
  1.6e-3, 10 layers 8.4e-4; appB 2 layers 1.7e-3 and eta 9.3e-3, 5 layers
  1.5e-4: hence 3 per half-wave. Through the skins: thick_short (5 mm steel),
  10 modes, one layer 2.9e-3 whatever the core layers, two layers 2.8e-4:
  hence 6 per half-wave through a skin.
* Skin aspect: thin_long (L / t = 10^4), 10 modes: h / t = 100: 3.9e-4,
  40: 1.7e-4, 20: 3.6e-5; stiff_thin h / t = 100: 1.2e-4. The cap of 100
  keeps the aspect from mattering at 1e-3.
* With the rule (final constants), largest errors over the requested modes:

  ==============  =================  =================  ==================
  beam            10 modes: df, deta  mesh               40 modes: df, deta
  ==============  =================  =================  ==================
  appB            2.5e-4, 1.2e-4     (103, 1, 2)        6.1e-5, 7.4e-5 (388, 1, 7)
  asym            2.2e-4, 4.1e-4     (111, 1, 2)
  thin_long       4.0e-4, 8.9e-4     (101, 1, 2)
  thick_short     2.8e-4, 2.3e-4     (66, 2, 7)
  stiff_thin      1.0e-4, 1.9e-4     (104, 1, 2)        2.9e-4, 5.4e-4 (527, 1, 2)
  soft_thick      3.9e-4, 4.3e-4     (136, 1, 4)        2.6e-4, 9.0e-5 (344, 1, 8)
  gfrp_mid        6.3e-5, 9.5e-5     (104, 1, 2)
  short_thinskin  3.8e-4, 7.3e-4     (123, 1, 2)        2.8e-4, 3.5e-4 (548, 1, 3)
  ==============  =================  =================  ==================

  And 40 random beams across the documented ranges (log-uniform skin and
  core thicknesses and core E, G / E 0.25-0.45, rho 30-300, eta 0-0.5, any
  two skins, L 0.1-2 m, 1-12 modes; seed 2026): every frequency within
  4.8e-4, every loss factor within 1.0e-3.

  (40 modes of thick_short are not in the table: :mod:`fem.exact` itself
  fails there, its transfer-matrix product overflowing, with duplicated and
  missed roots above about 17 kHz.)
* Clamped and free ends, against the same beam on a mesh twice as fine in
  every direction, 10 modes: free-free within 8.4e-4 (soft_thick; others
  1.2e-4 to 5.4e-4). Clamped ends converge at about order 2 (the corner
  singularity): with the free-end rule clamped-clamped differed by up to
  2.1e-3 (thin_long), 1.2e-3 (soft_thick), 1.1e-3 (stiff_thin); with 1.8
  times more 8.2e-4, 3.7e-4, 3.6e-4; with ``CLAMPED_FACTOR`` = 2.2 5.8e-4
  (thin_long) and 2.6e-4 (stiff_thin), so an error of about 8e-4 at order
  1.7. Cantilever (clamped-free) within 4.3e-4, except thin_long: 2.1e-3 at
  199 elements and 1.5e-3 at 111, not converging: rounding (below).
* Rounding. The plane model of a slender beam is ill-conditioned: the
  stiffest element mode through a skin lies ``lambda_max / lambda_1`` above
  the first eigenvalue, and shift-invert loses that many digits. Appendix B
  stretched to 5 m: the first frequency's error is 3e-5 to 7e-5, erratic
  under refinement (nx = 54, 109, 218); 20 m: 1.2e-2, -2.1e-2, -1.6e-2
  (nx = 216, 433, 866); the estimate ``0.6 eps lambda_max / lambda_1`` is
  5.3e-5 and 1.4e-2. At 100 m it is 8 (free ends: the negative loss factors
  and 50 % errors of issue 9 come from here, not only from the mesh). No
  mesh cures it; :func:`fem.meshrule.adequacy` says so above 1e-3. Within the documented
  ranges it bites for a 2 m cantilever with 0.2 mm skins on a 3 mm core
  (estimate 3.2e-3; measured above).
* Bilinear elements (twice q9's elements in every direction, the same
  nodes), 10 modes, appB / asym / soft_thick: q4i 3.6e-3 / 1.4e-3 / 1.1e-3
  in frequency, loss factors within 6.3e-4: the stated target for q4i is
  5e-3 and 1e-2. q4 3.2e-2 / 6.1e-2 / 1.0e-1 (loss factors up to 0.18),
  q4-bbar 3.1e-2 (appB) and 8.7e-2 (soft_thick): they lock in the bending
  of the skins, the default mesh has no target for them, and
  :func:`fem.meshrule.adequacy` says so for every q4 or q4-bbar mesh.
* Clamped and free-end figures above were measured before the
  ``(1 + s_b)`` factor was added, which only adds elements.
"""

#: Accuracy the default q9 mesh aims at (simply supported, against :mod:`fem.exact`):
#: every requested frequency within ``freq`` relative and every loss factor
#: within ``eta`` relative (of ``max(|eta_exact|, 0.01 max eta_layer)``).
TARGET = {"freq": 1e-3, "eta": 1e-2}

#: q9 elements per half-wavelength of the shortest wave at the highest frequency asked.
Q9_PER_HALF_WAVE = 10.0
#: With a clamped end (``clamped`` or ``clamped-skins``) the stress is singular at
#: the corners of the end face and q9 converges at about order 2: this many
#: times more elements per half-wavelength.
CLAMPED_FACTOR = 2.2
#: q9 elements per shear-lag length (the skins' slip boundary layer at clamped or free ends).
Q9_PER_SHEAR_LAG = 2.0
#: Largest q9 element length over the thinnest skin's thickness.
Q9_SKIN_ASPECT = 100.0
#: Largest q9 element length over a skin's thickness, times that skin's share of
#: the flexural stiffness by its own bending (:func:`fem.meshrule.skin_bending_shares`): thick
#: skins on a soft core bend on their own, where q9 with one layer locks.
Q9_BENDING_ASPECT = 2.0
#: q9 element layers through the core per half-wavelength of the through-thickness
#: variation (the core's shear wave, or the decay of the shortest wave along the span).
Q9_CORE_PER_HALF_WAVE = 3.0
#: q9 element layers through the thicker skin per half-wavelength of the same
#: variation (thick skins on a stiff core need two layers sooner than the core
#: rule would say: 5 mm steel skins at 14 kHz).
Q9_SKIN_PER_HALF_WAVE = 6.0
#: At least this many q9 layers through the core, and through each skin.
Q9_MIN_CORE, Q9_MIN_SKIN = 2, 1
#: The bilinear elements (q4, q4-bbar, q4i) get this many times q9's elements in
#: every direction (the same nodes).
BILINEAR_FACTOR = 2
#: The estimated frequency of mode n is the lower of the n-th flexural mode and
#: this factor times the n-th frequency counted over every branch
#: (:func:`fem.meshrule.estimates._nth_branch_frequency`).
SPECTRUM_MARGIN = 1.25
#: Elements with no accuracy target: they lock (see the study above).
LOCKING = ("q4", "q4-bbar")
#: Accuracy the default q4i mesh aims at (looser: it is bilinear).
TARGET_Q4I = {"freq": 5e-3, "eta": 1e-2}
#: Machine epsilon, and the factor of the rounding estimate
#: (:func:`fem.meshrule.roundoff_estimate`).
EPS, ROUNDOFF_FACTOR = 2.2e-16, 0.6
#: Largest number of unknowns of a default mesh (2 per node).
MAX_DOFS = 300_000
