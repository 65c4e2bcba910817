"""Where a run came from: versions, commit, date, machine, command."""

from __future__ import annotations

import datetime as _dt
import os
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path

from sandwich.fpenv import describe

__all__ = ["collect"]

PACKAGES = ("sandwich-vv", "numpy", "scipy", "scikit-fem", "meshio", "pandas", "matplotlib")


def _git(args, cwd):
    try:
        r = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, timeout=10)
        return r.stdout.strip() if r.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        return None


def collect(argv: list[str] | None = None) -> dict:
    repo = Path(__file__).resolve().parents[1]
    versions = {}
    for p in PACKAGES:
        try:
            versions[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            versions[p] = None
    commit = _git(["rev-parse", "HEAD"], repo)
    dirty = _git(["status", "--porcelain", "--untracked-files=no"], repo)
    return {
        "date_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "git_commit": commit,
        "git_dirty": bool(dirty) if dirty is not None else None,
        "python": sys.version.split()[0],
        "packages": versions,
        "machine": {
            "platform": platform.platform(),
            "processor": platform.machine(),
            "cpus": os.cpu_count(),
            "node": platform.node(),
            # the BLAS kernels and SIMD loops: on another CPU the same code gives
            # results that differ in round-off (sandwich.fpenv)
            "floating_point": describe(),
        },
        "command": " ".join(["sandwich-vv", *(argv or [])]),
    }
