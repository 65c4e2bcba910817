"""In-plane elastic moduli of a layer, in plane strain or plane stress.

A layer is isotropic in its normal stresses (Young's modulus E, Poisson's
ratio nu) with an in-plane shear modulus G that may be independent of E and nu
(a plane-orthotropic layer with E_x = E_y = E, as the case files allow). In
Voigt form, with ``eps = (eps_xx, eps_yy, gamma_xy)``,

    sigma_xx = (lam + 2 mu) eps_xx + lam eps_yy
    sigma_yy = lam eps_xx + (lam + 2 mu) eps_yy
    tau_xy   = G gamma_xy

with ``mu = E / (2 (1 + nu))`` and

* plane strain (eps_zz = 0): ``lam = E nu / ((1 + nu)(1 - 2 nu))``;
* plane stress (sigma_zz = 0): ``lam = E nu / (1 - nu^2)``.

For the B-bar element the normal part is split into a volumetric and a
deviatoric part in ``d`` dimensions (d = 3 in plane strain, where eps_zz = 0
takes part in the dilatation; d = 2 in plane stress):

    lam tr^2 + 2 mu (eps_xx^2 + eps_yy^2) = kappa tr^2 + 2 mu (eps_xx^2 + eps_yy^2 - tr^2 / d),

``tr = eps_xx + eps_yy`` and ``kappa = lam + 2 mu / d`` (the bulk modulus in
plane strain). Every modulus is real: a layer's loss factor scales all of
them by ``(1 + i eta)`` and is applied to the assembled layer matrix
(:mod:`fem.assembly`).

The forms take the normal stiffness as ``C11, C12, C22`` (``sigma_xx = C11
eps_xx + C12 eps_yy``, ``sigma_yy = C12 eps_xx + C22 eps_yy``): for the layers
above ``C11 = C22 = lam + 2 mu`` and ``C12 = lam``. A core may instead be given
the *antiplane* idealisation of sandwich theory, which is HSAPT's
(Frostig's core carries no in-plane normal stress and no Poisson coupling):

    sigma_xx = 0,    sigma_yy = E eps_yy,    tau_xy = G gamma_xy,

``C11 = C12 = 0``, ``C22 = E``, in either plane idealisation. With it the
plane model and HSAPT differ only by the skins (Euler-Bernoulli beams in
HSAPT, plane bodies here) and the core's transverse Poisson effects, which
isolates how much of a disagreement is the core's in-plane stiffness.
The antiplane continuum is not elliptic, though: a short wave of u_x along
the span with a matching u_y strains the core only by O(1/k), so a mesh of
it has spurious core modes whose frequencies fall like 1/nx (for the
Appendix B beam on 216 elements along the span, about 2.9 kHz). Compare
only modes that pair by MAC, below that cluster; it is a diagnostic, not a
model of a real core.
"""

from __future__ import annotations

from dataclasses import dataclass

from sandwich.model import Beam, Material

from .names import ANTIPLANE_REFUSED, CORE_MODELS, PLANES

__all__ = ["LayerModuli", "PLANES", "CORE_MODELS", "ANTIPLANE_REFUSED", "check_core",
           "layer_moduli"]


def check_core(core: str, element: str) -> None:
    """Raise ValueError for an unknown core model, or an element that cannot take it."""
    if core not in CORE_MODELS:
        raise ValueError(f"unknown core model {core!r}; choose from {', '.join(CORE_MODELS)}")
    if core == "antiplane" and element in ANTIPLANE_REFUSED:
        raise ValueError(f"the antiplane core needs q4 or q9, not {element}: "
                         f"{ANTIPLANE_REFUSED[element]}")


def layer_moduli(beam: Beam, layer: str, plane: str, core: str = "plane") -> "LayerModuli":
    """The moduli of one layer of a beam (``bottom``, ``core`` or ``top``): the
    core's antiplane idealisation when ``core == "antiplane"``."""
    material = getattr(beam, layer).material
    if layer == "core" and core == "antiplane":
        return LayerModuli.antiplane_core(material, plane)
    return LayerModuli.of(material, plane)


@dataclass(frozen=True)
class LayerModuli:
    """The real (storage) moduli of one layer [Pa] and its density [kg/m^3].

    ``lam`` and ``mu`` are those of an isotropic layer (the B-bar split uses
    them); ``C11, C12, C22`` give the normal stiffness the plain forms and
    :mod:`fem.exact` use; ``antiplane`` marks HSAPT's core idealisation, for
    which ``lam`` and ``mu`` have no meaning.

    Examples
    --------
    >>> m = LayerModuli.of(Material("steel", 200e9, 0.3, 7800.0), "stress")
    >>> round(m.lam / 1e9, 3), round(m.mu / 1e9, 3), m.d
    (65.934, 76.923, 2)
    >>> a = LayerModuli.antiplane_core(Material("foam", 80e6, 0.3, 80.0, G=25e6), "stress")
    >>> a.C11, a.C12, a.C22 / 1e6, a.G / 1e6
    (0.0, 0.0, 80.0, 25.0)
    """

    lam: float
    mu: float
    G: float
    rho: float
    d: int
    C11: float
    C12: float
    C22: float
    antiplane: bool = False

    @classmethod
    def of(cls, material: Material, plane: str) -> "LayerModuli":
        E, nu = material.E, material.nu
        if plane == "strain":
            lam, d = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), 3
        elif plane == "stress":
            lam, d = E * nu / (1.0 - nu * nu), 2
        else:
            raise ValueError(f"unknown plane {plane!r}; choose from {', '.join(PLANES)}")
        mu = E / (2.0 * (1.0 + nu))
        return cls(lam=lam, mu=mu, G=material.G, rho=material.rho, d=d,
                   C11=lam + 2.0 * mu, C12=lam, C22=lam + 2.0 * mu)

    @classmethod
    def antiplane_core(cls, material: Material, plane: str) -> "LayerModuli":
        """HSAPT's core: ``sigma_xx = 0``, ``sigma_yy = E eps_yy``, ``tau = G gamma``."""
        if plane not in PLANES:
            raise ValueError(f"unknown plane {plane!r}; choose from {', '.join(PLANES)}")
        return cls(lam=0.0, mu=0.0, G=material.G, rho=material.rho, d=3 if plane == "strain" else 2,
                   C11=0.0, C12=0.0, C22=material.E, antiplane=True)

    @property
    def kappa(self) -> float:
        """Volumetric modulus of the B-bar split, ``lam + 2 mu / d`` [Pa]."""
        return self.lam + 2.0 * self.mu / self.d

    def params(self) -> dict:
        """Keyword parameters for the forms of :mod:`fem.forms`."""
        return {"lam": self.lam, "mu": self.mu, "G": self.G, "kappa": self.kappa,
                "C11": self.C11, "C12": self.C12, "C22": self.C22,
                "d": float(self.d), "rho": self.rho}
