"""What is analysed, below every solver: modal spectra and the proofs of their completeness.

Imports only numpy and scipy. (Materials, beams, systems and modal solutions
move here from ``cases`` with the layers redesign.)
"""

from .spectrum import Completeness, IncompleteSpectrum, certify, lowest_complete, negative_count

__all__ = ["Completeness", "IncompleteSpectrum", "certify", "lowest_complete", "negative_count"]
