"""Section properties of a sandwich beam as the HSAPT model sees it.

Sign convention (the paper's, Frostig's): x along the span, z and w
positive *downwards*; the top skin is the upper one; the core coordinate
z_c runs from 0 at the top face of the core to c at its bottom face.
"""

from __future__ import annotations

from dataclasses import dataclass

from sandwich.model import Beam

__all__ = ["Section"]


@dataclass(frozen=True)
class Section:
    """Per-unit-length properties of a three-layer beam (complex moduli).

    Attributes
    ----------
    b : width [m]; d_t, d_b : skin thicknesses; c : core thickness [m].
    EA_t, EA_b : skin axial rigidities E* b d [N].
    EI_t, EI_b : skin bending rigidities E* b d^3 / 12 [N m^2].
    Ec, Gc : complex transverse Young's and shear moduli of the core [Pa].
    m_t, m_b, m_c : masses per unit length of the skins and of the core [kg/m].
    """

    L: float
    b: float
    d_t: float
    d_b: float
    c: float
    EA_t: complex
    EA_b: complex
    EI_t: complex
    EI_b: complex
    Ec: complex
    Gc: complex
    m_t: float
    m_b: float
    m_c: float

    @classmethod
    def of(cls, beam: Beam) -> "Section":
        b = beam.width
        t, k, m = beam.top, beam.core, beam.bottom
        Et, Eb = t.material.E_complex, m.material.E_complex
        return cls(
            L=beam.length, b=b, d_t=t.thickness, d_b=m.thickness, c=k.thickness,
            EA_t=Et * b * t.thickness, EA_b=Eb * b * m.thickness,
            EI_t=Et * b * t.thickness ** 3 / 12.0, EI_b=Eb * b * m.thickness ** 3 / 12.0,
            Ec=k.material.E_complex, Gc=k.material.G_complex,
            m_t=t.material.rho * b * t.thickness, m_b=m.material.rho * b * m.thickness,
            m_c=k.material.rho * b * k.thickness,
        )

    @property
    def is_complex(self) -> bool:
        return any(complex(v).imag != 0.0 for v in
                   (self.EA_t, self.EA_b, self.EI_t, self.EI_b, self.Ec, self.Gc))

    @property
    def a_t(self) -> float:
        """Lever (c + d_t)/2 of the top skin's slope in the core's shear compatibility."""
        return 0.5 * (self.c + self.d_t)

    @property
    def a_b(self) -> float:
        """Lever (c + d_b)/2 of the bottom skin's slope."""
        return 0.5 * (self.c + self.d_b)

    @property
    def z_t(self) -> float:
        """Depth of the top skin's mid-line below the top surface [m]."""
        return 0.5 * self.d_t

    @property
    def z_b(self) -> float:
        """Depth of the bottom skin's mid-line below the top surface [m]."""
        return self.d_t + self.c + 0.5 * self.d_b

    @property
    def mass_per_length(self) -> float:
        return self.m_t + self.m_b + self.m_c

    def real(self) -> "Section":
        """The same section with the storage moduli only (loss factors dropped)."""
        from dataclasses import replace
        return replace(self, EA_t=complex(self.EA_t).real, EA_b=complex(self.EA_b).real,
                       EI_t=complex(self.EI_t).real, EI_b=complex(self.EI_b).real,
                       Ec=complex(self.Ec).real, Gc=complex(self.Gc).real)
