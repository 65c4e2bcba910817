"""The names of the plane FE model's choices, importable without scikit-fem.

The one source of the element, plane and core-model names: :mod:`fem.elements`
and :mod:`fem.constitutive` use them, and so does the harness when it reads a
case file (:mod:`cases.compute.femcfg`), which must stay cheap.
"""

__all__ = ["ELEMENTS", "PLANES", "CORE_MODELS", "ANTIPLANE_REFUSED"]

#: Element names, as the command line spells them.
ELEMENTS = ("q4", "q4-bbar", "q4i", "q9")

#: Plane idealisations.
PLANES = ("strain", "stress")

#: Idealisations of the core: full plane elasticity, or antiplane (HSAPT's core).
CORE_MODELS = ("plane", "antiplane")

#: The elements that cannot take the antiplane core, and why.
ANTIPLANE_REFUSED = {
    "q4-bbar": "its volumetric-deviatoric split needs an isotropic layer",
    "q4i": "its incompatible mode u_x (1 - xi^2) strains only eps_xx, which the antiplane "
           "core does not resist (a zero-energy internal mode)",
}
