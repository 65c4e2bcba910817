"""SIGTERM and SIGINT really sent to a running ``sandwich-vv``: one line, exit 143 / 130,
no temporary folder, the previous report intact, no worker left; and no traceback on
bad input in a real process."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cases.loader import CASES_DIR
from cases.outputs import write_manifest

APPENDIX_B = CASES_DIR / "appendix_b.toml"
SECTION4 = CASES_DIR / "section4_raft.toml"
TIMEOUT = 120


def start(*argv, cwd: Path) -> subprocess.Popen:
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", PYTHONUNBUFFERED="1")
    return subprocess.Popen([sys.executable, "-m", "cases.cli", *map(str, argv)], cwd=cwd,
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def wait_for_line(proc: subprocess.Popen, words: str) -> list[str]:
    """Read stderr until a line holding ``words``; the lines read."""
    lines, t0 = [], time.monotonic()
    while time.monotonic() - t0 < TIMEOUT:
        line = proc.stderr.readline()
        if not line:
            break
        lines.append(line)
        if words in line:
            return lines
    proc.kill()
    pytest.fail(f"no line with {words!r} on stderr: {''.join(lines)}")


def finish(proc: subprocess.Popen) -> tuple[int, str]:
    _, rest = proc.communicate(timeout=TIMEOUT)
    return proc.returncode, rest


def processes_mentioning(text: str) -> list[int]:
    """Live processes whose command line mentions ``text`` (left-over workers)."""
    found = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
                state = (d / "stat").read_text().split()[2]
            except OSError:
                continue
            if text in cmd and state != "Z":
                found.append(int(d.name))
    return found


def previous_report(tmp_path: Path) -> Path:
    rep = tmp_path / "rep"
    rep.mkdir()
    (rep / "report.md").write_text("the previous report\n")
    write_manifest(rep)
    return rep


@pytest.mark.parametrize("sig, status, jobs, group", [
    (signal.SIGTERM, 143, "1", False),
    # the other three in the slow tier (which CI runs): 1.5-3 s each of real runs
    pytest.param(signal.SIGINT, 130, "1", False, marks=pytest.mark.slow),
    pytest.param(signal.SIGTERM, 143, "2", False, marks=pytest.mark.slow),
    # Ctrl-C in a terminal: the whole process group
    pytest.param(signal.SIGINT, 130, "2", True, marks=pytest.mark.slow),
])
def test_run_interrupted_keeps_the_previous_report(tmp_path, sig, status, jobs, group):
    rep = previous_report(tmp_path)
    proc = start("run", APPENDIX_B, "--quick", "--out", rep, "--jobs", jobs, cwd=tmp_path)
    wait_for_line(proc, "studies")
    time.sleep(0.5)  # inside the first studies
    (os.killpg if group else os.kill)(proc.pid, sig)
    code, err = finish(proc)
    assert code == status, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert lines[-1].startswith(f"sandwich-vv: interrupted ({sig.name})")
    assert not any(line.startswith("sandwich-vv:") for line in lines[:-1])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]
    assert (rep / "report.md").read_text() == "the previous report\n"
    assert processes_mentioning(str(rep)) == []


def test_modes_vtu_interrupted_leaves_no_folder(tmp_path):
    vtu = tmp_path / "vtu"
    # a mesh big enough for a note on stderr (then about 10 s of solving)
    proc = start("modes", APPENDIX_B, "--beam", "appendix_b", "--model", "fem", "--nx", "3000",
                 "--modes", "10", "--vtu", vtu, cwd=tmp_path)
    wait_for_line(proc, "note:")
    proc.send_signal(signal.SIGTERM)
    code, err = finish(proc)
    assert code == 143 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_power_csv_interrupted_leaves_no_file(tmp_path):
    csv = tmp_path / "p.csv"
    proc = start("power", SECTION4, "--method", "full", "--points", "40000", "--csv", csv,
                 cwd=tmp_path)
    wait_for_line(proc, "note:")
    proc.send_signal(signal.SIGINT)
    code, err = finish(proc)
    assert code == 130 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("sig,status", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_power_interrupted_while_a_child_solves_a_beam_leaves_no_child(tmp_path, sig, status):
    """``power --jobs 2`` forks a child for the second beam; interrupted while both
    solve, the command exits as ever and the child is gone (killed, and reaped)."""
    csv = tmp_path / "forked.csv"
    proc = start("power", SECTION4, "--modes", "250", "--points", "20", "--jobs", "2",
                 "--csv", csv, cwd=tmp_path)
    t0 = time.monotonic()
    while len(processes_mentioning(str(csv))) < 2:   # the parent and its child
        assert proc.poll() is None and time.monotonic() - t0 < TIMEOUT, "no child was forked"
        time.sleep(0.02)
    proc.send_signal(sig)
    proc.wait(timeout=TIMEOUT)   # not communicate(): a live child would hold the pipes open
    left = processes_mentioning(str(csv))
    code, err = finish(proc)
    assert code == status and "Traceback" not in err, err
    assert left == []
    assert list(tmp_path.iterdir()) == []

@pytest.mark.parametrize("argv", [
    ["modes", "no_such.toml"],
    ["power", SECTION4, "--points", "100000000"],
    ["run", "--out", "."],
    ["modes", APPENDIX_B, "--beam", "appendix_b", "--shapes", "3"],
    ["power", SECTION4, "--plot", "x.nope", "--points", "3"],
])
def test_bad_input_in_a_real_process_is_one_line_and_exit_2(tmp_path, argv):
    proc = start(*argv, cwd=tmp_path)
    code, err = finish(proc)
    assert code == 2 and "Traceback" not in err
    assert err.count("\n") == 1 and err.startswith("sandwich-vv: error: ")
    assert list(tmp_path.iterdir()) == []


def test_sigint_inside_exec_of_a_string_still_exits_130(tmp_path):
    """CPython 3.11 under ``python -m`` exits by SIGINT (-2) after any KeyboardInterrupt
    that ended an ``exec`` of a string, even one caught (a dataclass made at import when
    Ctrl-C fell: 9 of 60 interrupted ``power`` runs on a loaded machine). The handler's
    :class:`cases.interrupt.Interrupted` is caught the same and leaves the status 130."""
    (tmp_path / "probe.py").write_text(
        "import os, signal, sys\n"
        "from cases.interrupt import signals_as_exceptions\n"
        "with signals_as_exceptions():\n"
        "    try:\n"
        "        exec('os.kill(os.getpid(), signal.SIGINT)\\nfor _ in range(10**7): pass')\n"
        "    except KeyboardInterrupt as exc:\n"
        "        print(type(exc).__name__, file=sys.stderr)\n"
        "raise SystemExit(130)\n")
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1]))
    proc = subprocess.run([sys.executable, "-m", "probe"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=TIMEOUT)
    assert (proc.returncode, proc.stderr) == (130, "Interrupted\n")
