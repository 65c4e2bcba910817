"""Output paths: checked before any computation, written whole or not at all.

Every file the command line writes (``--csv``, ``--plot``, ``--vtu``, gold
files, a report directory) goes through this module:

* :func:`check_output_file` and :func:`check_output_dir` refuse, before any
  computation, a path whose folder is missing, is not a folder, or cannot be
  written (read-only file system, no permission), and a plot format that
  matplotlib cannot write;
* :func:`check_report_dir` refuses a ``--out`` folder that is not a previous
  report of this program (a report carries the manifest :data:`MANIFEST`,
  written by :func:`write_manifest`), and the current folder or one above it;
* :func:`atomic_file` writes a file under a temporary name beside it and
  renames it into place, so that a reader (or an interruption) never sees half
  a file; :func:`staging_dir` makes the temporary folder of a report.

New files and folders get the user's umask (``tempfile`` would make them
private).
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path
from typing import Iterator

from sandwich.errors import option_error

__all__ = ["MANIFEST", "check_output_file", "check_output_dir", "check_report_dir",
           "atomic_file", "staging_dir", "write_manifest", "read_manifest", "plot_formats"]

#: The file that marks a folder as a report of this program.
MANIFEST = ".sandwich-vv-report.json"
_PROGRAM = "sandwich-vv"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _describe(path: Path) -> str:
    """The first entries of a folder, for a message."""
    names = sorted(p.name + ("/" if p.is_dir() else "") for p in path.iterdir())
    shown = ", ".join(names[:4])
    return shown + (f" and {len(names) - 4} more" if len(names) > 4 else "")


def _writable_folder(folder: Path, option: str, what: str) -> None:
    """Refuse a folder that is missing, not a folder, or not writable."""
    if not folder.exists():
        raise option_error(option, f"the folder {folder} of {what} does not exist")
    if not folder.is_dir():
        raise option_error(option, f"{folder} (the folder of {what}) is not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        read_only = bool(os.statvfs(folder).f_flag & os.ST_RDONLY)
        reason = "read-only file system" if read_only else "permission denied"
        raise option_error(option, f"cannot write in {folder}: {reason}")


def plot_formats() -> tuple[str, ...]:
    """The file suffixes (without dot) matplotlib can write, e.g. ``png``, ``pdf``."""
    from matplotlib.backend_bases import FigureCanvasBase

    return tuple(sorted(FigureCanvasBase.get_supported_filetypes()))


def check_output_file(path: str | Path, option: str, *,
                      formats: tuple[str, ...] | None = None) -> Path:
    """Refuse, before any computation, a file that cannot be written.

    Parameters
    ----------
    path : path
        The file to be written (replaced when it exists).
    option : str
        The option that named it, for the message.
    formats : tuple of str, optional
        The allowed suffixes, without dot (e.g. :func:`plot_formats`).

    Returns
    -------
    Path

    Raises
    ------
    CaseError
        Naming ``option`` and the problem.
    """
    path = Path(path)
    if path.name in ("", ".", "..") or path.is_dir():
        raise option_error(option, f"{path} is a folder; name a file")
    if formats is not None:
        suffix = path.suffix.lower().lstrip(".")
        if suffix not in formats:
            raise option_error(option, f"cannot write the format {suffix or '(none)'!r} "
                                       f"of {path}; use one of {', '.join(formats)}")
    _writable_folder(path.parent, option, path.name)
    if path.exists() and not os.access(path, os.W_OK):
        raise option_error(option, f"cannot replace {path}: permission denied")
    return path


def check_output_dir(path: str | Path, option: str) -> Path:
    """Refuse, before any computation, a folder that cannot be written into.

    Parameters
    ----------
    path : path
        The folder (created later when missing: then its parent must exist).
    option : str
        The option that named it, for the message.

    Returns
    -------
    Path

    Raises
    ------
    CaseError
        Naming ``option`` and the problem.
    """
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise option_error(option, f"{path} exists and is not a folder")
        _writable_folder(path, option, "the output")
    else:
        _writable_folder(path.parent, option, path.name)
    return path


def read_manifest(folder: Path) -> dict | None:
    """The report manifest of ``folder``, or None when it is not a report of this program."""
    try:
        data = json.loads((folder / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("program") != _PROGRAM:
        return None
    if not isinstance(data.get("entries"), list):
        return None
    return data


def write_manifest(folder: str | Path) -> Path:
    """Mark ``folder`` as a report: ``MANIFEST`` listing its top-level entries."""
    folder = Path(folder)
    entries = sorted(p.name for p in folder.iterdir() if p.name != MANIFEST)
    path = folder / MANIFEST
    path.write_text(json.dumps({"program": _PROGRAM, "kind": "report", "format": 1,
                                "entries": entries}, indent=1) + "\n")
    return path


def check_report_dir(out: str | Path, option: str = "--out") -> Path:
    """Refuse a report folder that would lose a user's files when replaced.

    ``out`` may be missing (its parent must exist and be writable), empty, or
    a previous report of this program (it carries :data:`MANIFEST` and holds
    nothing the manifest does not list). Anything else, and the current
    folder or one above it, is refused.

    Returns
    -------
    Path
    """
    out = Path(out)
    here = Path.cwd().resolve()
    target = out.resolve()
    if target == here or target in here.parents:
        raise option_error(option, f"{out} is the current folder or one above it; name a "
                                   f"folder of its own for the report")
    if not out.exists():
        _writable_folder(out.parent, option, "the report")
        return out
    if not out.is_dir():
        raise option_error(option, f"{out} exists and is not a folder")
    if any(out.iterdir()):
        manifest = read_manifest(out)
        if manifest is None:
            raise option_error(option, f"{out} is not a report of sandwich-vv (it holds "
                                       f"{_describe(out)}); refusing to replace it: name a new "
                                       f"or empty folder, or a previous report")
        foreign = sorted({p.name for p in out.iterdir()} - set(manifest["entries"]) - {MANIFEST})
        if foreign:
            raise option_error(option, f"{out} holds {', '.join(foreign)}, which is not part of "
                                       f"its report; refusing to replace it")
    _writable_folder(out.parent, option, "the report")
    return out


@contextlib.contextmanager
def atomic_file(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (same suffix) that becomes ``path`` on success.

    On any exception, an interruption included, the temporary file is removed
    and ``path`` is left as it was.

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> with atomic_file(d / "a.txt") as tmp:
    ...     _ = tmp.write_text("whole")
    >>> (d / "a.txt").read_text(), sorted(p.name for p in d.iterdir())
    ('whole', ['a.txt'])
    """
    path = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.tmp-", suffix=path.suffix,
                                dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def staging_dir(out: Path) -> Path:
    """A new empty folder beside ``out`` with the user's umask, to be renamed to ``out``."""
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    os.chmod(staging, 0o777 & ~_umask())
    return staging
