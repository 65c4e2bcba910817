"""What is analysed, below every solver: materials, layers, beams, edge conditions,
systems of stages, modal solutions (kinds, MAC, pairing), errors, and the proofs
that a list of modes is complete (:mod:`sandwich.spectrum`).

Imports only numpy and scipy, and each module only when it is used: reading a
case file (``sandwich.model``, ``sandwich.errors``) loads no linear algebra.
"""
