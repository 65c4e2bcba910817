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
"""

from __future__ import annotations

from dataclasses import dataclass

from cases.model import Material

__all__ = ["LayerModuli", "PLANES"]

#: Plane idealisations.
PLANES = ("strain", "stress")


@dataclass(frozen=True)
class LayerModuli:
    """The real (storage) moduli of one layer [Pa] and its density [kg/m^3].

    Examples
    --------
    >>> m = LayerModuli.of(Material("steel", 200e9, 0.3, 7800.0), "stress")
    >>> round(m.lam / 1e9, 3), round(m.mu / 1e9, 3), m.d
    (65.934, 76.923, 2)
    """

    lam: float
    mu: float
    G: float
    rho: float
    d: int

    @classmethod
    def of(cls, material: Material, plane: str) -> "LayerModuli":
        E, nu = material.E, material.nu
        if plane == "strain":
            lam, d = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), 3
        elif plane == "stress":
            lam, d = E * nu / (1.0 - nu * nu), 2
        else:
            raise ValueError(f"unknown plane {plane!r}; choose from {', '.join(PLANES)}")
        return cls(lam=lam, mu=E / (2.0 * (1.0 + nu)), G=material.G, rho=material.rho, d=d)

    @property
    def kappa(self) -> float:
        """Volumetric modulus of the B-bar split, ``lam + 2 mu / d`` [Pa]."""
        return self.lam + 2.0 * self.mu / self.d

    def params(self) -> dict:
        """Keyword parameters for the forms of :mod:`fem.forms`."""
        return {"lam": self.lam, "mu": self.mu, "G": self.G, "kappa": self.kappa,
                "d": float(self.d), "rho": self.rho}
