"""Validated model objects shared by every solver: materials, layers, beams, edges.

Everything is SI: Pa, kg/m^3, m. The objects are frozen dataclasses; the case
loader (:mod:`cases.loader`) builds them from TOML and is the only place that
validates user input. Solvers (:mod:`hsapt`, :mod:`fem`, :mod:`pfa`) take these
objects and never read files.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

__all__ = [
    "Material",
    "Layer",
    "Beam",
    "EDGE_CONDITIONS",
    "parse_edges",
    "edges_text",
]

#: The edge conditions every beam model understands, per end.
#:
#: ``free``
#:     nothing held; the core end face is traction free.
#: ``clamped``
#:     the whole end section held: both skins w = w' = u = 0 and the core end
#:     face held (in HSAPT: d tau_c / dx = 0, the core's vertical displacement
#:     vanishes over the depth).
#: ``clamped-skins``
#:     the skins held as in ``clamped``, the core end face free (tau_c = 0).
#: ``simply-supported``
#:     every point of the end section held vertically, free horizontally; no
#:     moment and no axial force in the skins.
EDGE_CONDITIONS = ("free", "clamped", "clamped-skins", "simply-supported")


@dataclass(frozen=True)
class Material:
    """An isotropic (or, with an independent ``G``, plane-orthotropic) solid.

    Parameters
    ----------
    name : str
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio, in (-1, 0.5).
    rho : float
        Density [kg/m^3].
    G : float, optional
        Shear modulus [Pa]; defaults to ``E / (2 (1 + nu))``.
    eta : float, optional
        Loss factor; the complex moduli are ``E (1 + i eta)``, ``G (1 + i eta)``.
    """

    name: str
    E: float
    nu: float
    rho: float
    G: float | None = None
    eta: float = 0.0

    def __post_init__(self):
        if self.G is None:
            object.__setattr__(self, "G", self.E / (2.0 * (1.0 + self.nu)))

    @property
    def E_complex(self) -> complex:
        """Complex Young's modulus ``E (1 + i eta)`` [Pa]."""
        return self.E * (1.0 + 1j * self.eta)

    @property
    def G_complex(self) -> complex:
        """Complex shear modulus ``G (1 + i eta)`` [Pa]."""
        return self.G * (1.0 + 1j * self.eta)

    @property
    def is_isotropic(self) -> bool:
        """True when ``G`` equals ``E / (2 (1 + nu))`` to 1e-9 relative."""
        return abs(self.G - self.E / (2.0 * (1.0 + self.nu))) <= 1e-9 * self.G

    def scaled(self, **factors: float) -> "Material":
        """A copy with properties multiplied by factors, e.g. ``scaled(G=10)``."""
        changes = {k: getattr(self, k) * f for k, f in factors.items()}
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class Layer:
    """One layer of a sandwich: a material and a thickness [m]."""

    material: Material
    thickness: float


@dataclass(frozen=True)
class Beam:
    """A three-layer sandwich beam: top skin, core, bottom skin.

    Parameters
    ----------
    name : str
    length : float
        Span L [m].
    width : float
        Width b [m]; the out-of-plane thickness of a plane model.
    top, core, bottom : Layer

    Examples
    --------
    >>> skin = Material("gc", E=36e9, nu=0.3, rho=4400.0)
    >>> foam = Material("pvc", E=50e6, nu=0.25, rho=52.06, G=20e6)
    >>> b = Beam("b", 0.3, 0.02, Layer(skin, 5e-4), Layer(foam, 0.01905), Layer(skin, 5e-4))
    >>> round(b.depth, 5)
    0.02005
    """

    name: str
    length: float
    width: float
    top: Layer
    core: Layer
    bottom: Layer

    @property
    def depth(self) -> float:
        """Total depth d_t + c + d_b [m]."""
        return self.top.thickness + self.core.thickness + self.bottom.thickness

    @property
    def mass_per_length(self) -> float:
        """Mass per unit length of the whole section [kg/m]."""
        return self.width * sum(l.thickness * l.material.rho for l in self.layers)

    @property
    def mass(self) -> float:
        """Total mass [kg]."""
        return self.mass_per_length * self.length

    @property
    def layers(self) -> tuple[Layer, Layer, Layer]:
        """(top, core, bottom)."""
        return (self.top, self.core, self.bottom)

    @property
    def is_lossy(self) -> bool:
        """True when any layer has a non-zero loss factor."""
        return any(l.material.eta != 0.0 for l in self.layers)

    @property
    def eta_max(self) -> float:
        """The largest layer loss factor (0 for an elastic beam)."""
        return max(l.material.eta for l in self.layers)

    def with_layer(self, which: str, *, material: Material | None = None,
                   thickness: float | None = None) -> "Beam":
        """A copy with one layer ('top', 'core' or 'bottom') changed."""
        old: Layer = getattr(self, which)
        new = Layer(material or old.material,
                    old.thickness if thickness is None else thickness)
        return dataclasses.replace(self, **{which: new})


def parse_edges(text: str) -> tuple[str, str]:
    """Parse an edge specification ``"BC"`` or ``"LEFT,RIGHT"``.

    Returns the pair (left, right); raises ``ValueError`` naming the bad part.

    Examples
    --------
    >>> parse_edges("clamped,free")
    ('clamped', 'free')
    >>> parse_edges("free")
    ('free', 'free')
    """
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) == 1:
        parts = parts * 2
    if len(parts) != 2:
        raise ValueError(f"expected BC or LEFT,RIGHT, got {text!r}")
    for p in parts:
        if p not in EDGE_CONDITIONS:
            raise ValueError(
                f"unknown edge condition {p!r}; choose from {', '.join(EDGE_CONDITIONS)}")
    return parts[0], parts[1]


def edges_text(edges: tuple[str, str]) -> str:
    """The edge pair as :func:`parse_edges` reads it (and ``--bc`` takes it).

    >>> edges_text(("free", "free")), edges_text(("clamped", "free"))
    ('free', 'clamped,free')
    """
    return edges[0] if edges[0] == edges[1] else f"{edges[0]},{edges[1]}"
