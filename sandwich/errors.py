"""The one error type a user's mistake in a case file or on the command line raises.

A :class:`CaseError` names the file, the key path inside it and the problem, so
that the command line can print one line and exit with status 2 instead of a
traceback.
"""

from __future__ import annotations

__all__ = ["CaseError", "option_error", "COMMAND_LINE"]

#: The ``source`` of an error in a command-line option.
COMMAND_LINE = "command line"


class CaseError(Exception):
    """Bad input: a case file, a key inside it, or a command-line option.

    Parameters
    ----------
    source : str
        The file (or ``"command line"``) the bad value came from.
    key : str
        Dotted key path, e.g. ``"beams.appendix_b.top.thickness"``; empty when
        the problem concerns the whole file (malformed TOML, say).
    problem : str
        What is wrong, in words a user can act on.

    Examples
    --------
    >>> str(CaseError("a.toml", "materials.pvc.E", "must be positive, got -1"))
    'a.toml: materials.pvc.E: must be positive, got -1'
    """

    def __init__(self, source: str, key: str, problem: str):
        self.source = str(source)
        self.key = key
        self.problem = problem
        super().__init__(self.message)

    @property
    def message(self) -> str:
        parts = [self.source]
        if self.key:
            parts.append(self.key)
        parts.append(self.problem)
        return ": ".join(parts)

    def __str__(self) -> str:  # pragma: no cover - trivial
        return self.message


def option_error(option: str, problem: str) -> CaseError:
    """The error for a bad command-line option (the one helper every CLI module uses).

    Parameters
    ----------
    option : str
        The option as typed, e.g. ``"--modes"``.
    problem : str
        What is wrong with its value.

    Returns
    -------
    CaseError
        To be raised by the caller.

    Examples
    --------
    >>> str(option_error("--modes", "must be at least 1, got 0"))
    'command line: --modes: must be at least 1, got 0'
    """
    return CaseError(COMMAND_LINE, option, problem)
