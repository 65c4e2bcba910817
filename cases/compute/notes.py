"""The sentences the modal tables' notes share: the completeness of their modes."""

from __future__ import annotations

__all__ = ["completeness_note", "with_completeness", "convergence_solutions"]


def completeness_note(solutions) -> str:
    """What each solution behind a table shows about its list of modes.

    Parameters
    ----------
    solutions : sequence of (str, ModalSolution or Completeness or None)
        A name for each solution (``"HSAPT"``, ``"FE q9 120 x (1+4+1)"``) and
        the solution, or its :class:`sandwich.spectrum.Completeness`.

    Returns
    -------
    str
        ``"Completeness of the modes: HSAPT: complete: ...; FE ...: ..."``.

    Examples
    --------
    >>> from sandwich.spectrum import Completeness
    >>> completeness_note([("HSAPT", Completeness("sturm", 4e8, 13, 13, 13))])
    'Completeness of the modes: HSAPT: complete: 13 eigenvalues below 3183.1 Hz by sturm, 13 found, 13 listed.'
    """
    parts = []
    for name, sol in solutions:
        c = getattr(sol, "completeness", sol)
        parts.append(f"{name}: {c.sentence() if c is not None else 'completeness not established'}")
    return "Completeness of the modes: " + "; ".join(parts) + "."


def with_completeness(note: str, solutions) -> str:
    """``note`` followed by :func:`completeness_note` of ``solutions``."""
    return (note + " " if note else "") + completeness_note(solutions)


def convergence_solutions(cs, label: str = "FE") -> list:
    """(name, Completeness) of every mesh of a :class:`fem.convergence.ConvergenceStudy`."""
    return [(f"{label} {nx}x({ns}+{nc}+{ns})", c) for (nx, ns, nc), c in zip(cs.meshes, cs.completeness)]
