"""Shared helpers of the history tests (imported, not collected): synthetic runs,
report directories and a PostgreSQL server of the tests' own."""

from __future__ import annotations

import copy
import glob
import json
import os
import shutil
import socket
import subprocess
import tempfile
from pathlib import Path

#: A fixed report (the one committed at e3d6e23: 565 checks, 77 KNOWN), so that these
#: tests do not move when ``reports/latest`` is regenerated.
LATEST = Path(__file__).resolve().parent / "data" / "report_e3d6e23"

PROVENANCE = {
    "date_utc": "2026-12-01T02:00:00+00:00", "git_commit": "a" * 40, "git_dirty": False,
    "python": "3.11.7", "packages": {"sandwich-vv": "0.1.0", "numpy": "2.4.6"},
    "machine": {"platform": "Linux", "processor": "x86_64", "cpus": 2, "node": "ci"},
    "command": "sandwich-vv run --out report",
}


def row(rid: str, status: str = "PASS", computed=100.0, reference=100.0, error=0.0,
        tolerance=None, case: str = "beam", study: str = "modes", message: str = "") -> dict:
    """One check row as in summary.json; ``rid`` is ``check[label]`` within case.study."""
    check, _, label = rid.partition("[")
    return {"id": f"{case}.{study}.{rid}", "case": case, "study": study, "check": check,
            "quantity": "hsapt.f", "label": label.rstrip("]"), "reference_kind": "published",
            "reference": reference, "computed": computed, "error": error,
            "tolerance": tolerance if tolerance is not None else {"rel": 0.01},
            "status": status, "expect": "agree", "because": None, "note": "",
            "message": message}


def summary(rows: list[dict], *, quick: bool = False, seconds: float = 12.5,
            provenance: dict | None = None) -> dict:
    """A summary.json dict of these rows."""
    counts = {s.lower(): sum(r["status"] == s for r in rows) for s in ("PASS", "FAIL", "KNOWN", "SKIP")}
    counts["checks"] = len(rows)
    return {"summary": counts, "quick": quick, "seconds": seconds, "cases": [],
            "checks": copy.deepcopy(rows), "provenance": copy.deepcopy(provenance or PROVENANCE)}


def write_report_dir(path: Path, summ: dict) -> Path:
    """A minimal report directory (summary.json, provenance.json) of a summary."""
    path.mkdir(parents=True)
    (path / "summary.json").write_text(json.dumps(summ, indent=1))
    (path / "provenance.json").write_text(json.dumps(summ["provenance"], indent=1))
    return path


def latest_summary() -> dict:
    """The committed full report's summary.json."""
    return json.loads((LATEST / "summary.json").read_text())


# ------------------------------------------------------------------ PostgreSQL
def pg_bindir() -> Path | None:
    """A directory holding PostgreSQL's initdb and pg_ctl (PATH first, then Debian's)."""
    found = shutil.which("pg_ctl")
    candidates = ([Path(os.path.realpath(found)).parent] if found else []) + \
        [Path(p) for p in sorted(glob.glob("/usr/lib/postgresql/*/bin"), reverse=True)]
    for d in candidates:
        if (d / "initdb").exists() and (d / "pg_ctl").exists():
            return d
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class PostgresServer:
    """A throwaway PostgreSQL server on 127.0.0.1, its data in a temporary folder.

    PostgreSQL refuses to run as root: as root, the server runs as the
    ``postgres`` user (Debian's package creates it) through ``runuser``.
    """

    def __init__(self, bindir: Path):
        self.bindir = bindir
        self.base = Path(tempfile.mkdtemp(prefix="svv-pg-"))
        self.data = self.base / "data"
        self.port = _free_port()
        self.prefix: list[str] = []
        if os.geteuid() == 0:
            shutil.chown(self.base, user="postgres")
            self.prefix = ["runuser", "-u", "postgres", "--"]

    def _run(self, *args: str) -> None:
        subprocess.run([*self.prefix, *args], check=True, capture_output=True, text=True,
                       timeout=120)

    def start(self) -> None:
        self._run(str(self.bindir / "initdb"), "-D", str(self.data), "-A", "trust", "-U", "svv",
                  "-E", "UTF8", "--no-sync")
        opts = (f"-k {self.base} -p {self.port} -c listen_addresses=127.0.0.1 -c fsync=off "
                "-c max_connections=40")
        self._run(str(self.bindir / "pg_ctl"), "-D", str(self.data), "-o", opts,
                  "-l", str(self.base / "log"), "-w", "-t", "60", "start")

    def stop(self) -> None:
        try:
            self._run(str(self.bindir / "pg_ctl"), "-D", str(self.data), "-m", "fast", "-w", "stop")
        finally:
            shutil.rmtree(self.base, ignore_errors=True)

    def createdb(self, name: str) -> str:
        """A new database; its URL."""
        self._run(str(self.bindir / "createdb"), "-h", "127.0.0.1", "-p", str(self.port),
                  "-U", "svv", name)
        return f"postgresql://svv@127.0.0.1:{self.port}/{name}"


# ------------------------------------------------------------------ parallel writers
def _writer(url: str, summ: dict, each: int, barrier, queue) -> None:
    from cases.history import record_run

    try:
        barrier.wait(timeout=60)
        queue.put([record_run(summ, db=url, command=f"writer {os.getpid()}") for _ in range(each)])
    except BaseException as exc:  # reported to the test, which fails on it
        queue.put(f"{type(exc).__name__}: {exc}")


def parallel_record(url: str, summ: dict, *, workers: int = 4, each: int = 3) -> list:
    """Run ids recorded by ``workers`` processes at once, ``each`` runs apiece, into a
    database none of them has opened before (so they also race to create its schema)."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    barrier, queue = ctx.Barrier(workers), ctx.Queue()
    procs = [ctx.Process(target=_writer, args=(url, summ, each, barrier, queue))
             for _ in range(workers)]
    for p in procs:
        p.start()
    results = [queue.get(timeout=300) for _ in procs]
    for p in procs:
        p.join(timeout=60)
    return results
