"""Property: whatever the arguments and however a shipped case file is mangled, every
subcommand exits 0, 1 or 2 in bounded time, prints no traceback, and leaves no partial
or foreign file behind (Hypothesis; ``HYPOTHESIS_PROFILE=nightly`` for many more
examples)."""

import contextlib
import copy
import io
import json
import math
import re
import tempfile
import time
import tomllib
from pathlib import Path

from hypothesis import given, strategies as st

from cases.cli import main
from cases.loader import CASES_DIR

from _cli_common import STIFF, one_study_case

#: Seconds one command may take, however absurd its input.
BOUND = 60.0
SOURCES = {"modes": CASES_DIR / "appendix_b.toml", "power": CASES_DIR / "section4_raft.toml"}
BAD_VALUES = ["text", [], {}, True, math.nan, math.inf, -math.inf, 1e300, 1e-300, -1.0, 0,
              10 ** 9, 0.5, [1.0, "x"]]
_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


# ------------------------------------------------------------ a small TOML writer
def _key(k: str) -> str:
    return k if _BARE_KEY.match(k) else json.dumps(k)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))  # pragma: no cover


def dumps(data: dict) -> str:
    """TOML of ``data``: one ``key = inline value`` line per top-level key."""
    return "".join(f"{_key(k)} = {_value(v)}\n" for k, v in data.items())


# ------------------------------------------------------------ mutations
def _places(node, path=()):
    """(container, key) of every value in a TOML document."""
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for k, v in items:
        yield node, k
        if isinstance(v, (dict, list)):
            yield from _places(v, path + (k,))


@st.composite
def mutated_case(draw, text: str) -> str:
    """The case text with up to three keys deleted or renamed or values replaced, or cut."""
    if draw(st.integers(0, 9)) == 0:  # malformed TOML
        return text[:draw(st.integers(0, len(text)))]
    data = tomllib.loads(text)
    for _ in range(draw(st.sampled_from([0, 0, 1, 1, 2, 3]))):
        places = list(_places(data))
        node, key = places[draw(st.integers(0, len(places) - 1))]
        op = draw(st.sampled_from(["delete", "rename", "replace", "replace"]))
        if op == "delete":
            if isinstance(node, dict):
                del node[key]
            else:
                node.pop(key)
        elif op == "rename" and isinstance(node, dict):
            new = draw(st.sampled_from([key + "x", key[:-1], key.upper(), key[::-1]])) or "k"
            node[new] = node.pop(key)
        else:
            node[key] = copy.deepcopy(draw(st.sampled_from(BAD_VALUES)))  # never shared
    return dumps(data)


def _opt(draw, option: str, good, bad=()) -> list[str]:
    """``[option, value]`` or nothing; a good value (or none) four times as often as a bad one."""
    value = draw(st.sampled_from([None, *good] * 4 + list(bad)))
    return [] if value is None else [option, str(value)]


def _flag(draw, option: str) -> list[str]:
    return [option] if draw(st.booleans()) else []


@st.composite
def modes_argv(draw, case: Path, work: Path) -> list[str]:
    argv = ["modes", str(case), *(_opt(draw, "--beam", ["appendix_b", "appendix_b_lossy"],
                                       ["nope"]) or ["--beam", "appendix_b"])]
    argv += _opt(draw, "--bc", ["free", "clamped,free", "simply-supported"], ["hinged", "a,b,c"])
    argv += _opt(draw, "--modes", [1, 2, 3], [0, -1, 10 ** 6]) or ["--modes", "2"]
    json_ = _flag(draw, "--json")
    argv += json_ + (_opt(draw, "--shapes", [3], [0, 1]) if json_ else _opt(draw, "--shapes", [], [3]))
    if draw(st.booleans()):
        argv += ["--model", "fem"] + (_opt(draw, "--nx", [2, 6], [0, 10 ** 6]) or ["--nx", "4"])
        argv += _opt(draw, "--element", ["q4", "q9", "q4i"], ["q4-bbar", "q5"])
        argv += _opt(draw, "--ny-core", [1, 2], [-3])
        argv += _opt(draw, "--core", ["plane", "antiplane"], ["foam"])
        argv += _opt(draw, "--vtu", [work / "vtu"], [work / "foreign" / "keep.txt", work / "x" / "y"])
        argv += _opt(draw, "--elements", [], [3])
    else:
        argv += _opt(draw, "--elements", [2, 4], [1, 10 ** 7])
        argv += _opt(draw, "--degree", [3, 8], [2, 10 ** 4])
        argv += _opt(draw, "--nx", [], [10])
    return argv + _opt(draw, "--max-memory", ["2G"], ["200M", "lots", "0", "1k"])


@st.composite
def power_argv(draw, case: Path, work: Path) -> list[str]:
    argv = ["power", str(case)]
    argv += _opt(draw, "--points", [2, 3, 5], [1, 10 ** 8]) or ["--points", "4"]
    argv += _opt(draw, "--system", ["section4"], ["nope"])
    method = draw(st.sampled_from(["progressive", "direct", "full"] * 3 + ["magic"]))
    argv += ["--method", method]
    argv += _opt(draw, "--modes", [1, 3], [0, 10 ** 5])
    argv += _opt(draw, "--fmin", ["1", "100"], ["nan", "inf", "-1", "0"])
    argv += _opt(draw, "--fmax", ["2000"], ["50", "1e300"])
    if method == "full":
        argv += _opt(draw, "--elements", [2], [0, 10 ** 5]) + _opt(draw, "--degree", [3, 6], [2])
    argv += _opt(draw, "--csv", [work / "p.csv"], [work / "missing" / "p.csv", work / "foreign"])
    argv += _opt(draw, "--plot", [work / "p.png"], [work / "p.xyz", work / "missing" / "p.png"])
    argv += _flag(draw, "--json")
    return argv + _opt(draw, "--max-memory", ["2G"], ["200M", "lots", "1k"])


@st.composite
def run_argv(draw, case: Path, work: Path) -> list[str]:
    out = draw(st.sampled_from([work / "rep", work / "report_before"] * 3
                               + [work / "foreign", ".", work / "foreign" / "keep.txt",
                                  work / "no" / "rep"]))
    argv = ["run", str(case), "--quick", "--no-progress", "--out", str(out)]
    argv += _opt(draw, "--jobs", [1], [0, -2])
    if draw(st.integers(0, 3)) == 0:
        argv.append("--regen-gold")
    return argv + _opt(draw, "--max-memory", ["2G"], ["1k"])


ARGV = {"modes": modes_argv, "power": power_argv, "run": run_argv}


# ------------------------------------------------------------ the property
def snapshot(folder: Path) -> dict[str, bytes | None]:
    """Every path under ``folder`` (but bytecode caches) and the bytes of its files."""
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None)
            for p in folder.rglob("*") if "__pycache__" not in p.parts}


def _setup(work: Path) -> Path:
    """A foreign folder and a previous report in the working folder."""
    (work / "foreign").mkdir()
    (work / "foreign" / "keep.txt").write_text("a user's file")
    from cases.outputs import write_manifest

    (work / "report_before").mkdir()
    (work / "report_before" / "report.md").write_text("previous")
    write_manifest(work / "report_before")
    return work


#: What each subcommand may add or change, besides nothing (relative to the work folder).
OUTPUTS = {"modes": ("vtu",), "power": ("p.csv", "p.png"),
           "run": ("rep", "report_before", "gold")}

def shipped_data() -> dict[str, bytes | None]:
    """The case files, templates and gold files shipped under cases/ (not the code)."""
    return {k: v for k, v in snapshot(CASES_DIR).items() if not k.endswith(".py")}


SHIPPED = shipped_data()


@given(data=st.data(), command=st.sampled_from(sorted(ARGV)))
def test_any_misuse_exits_0_1_or_2_cleanly(data, command):
    with tempfile.TemporaryDirectory() as tmp, contextlib.chdir(tmp):
        work = _setup(Path(tmp))
        if command == "run":
            source = one_study_case(work, STIFF, name="mini").read_text()
        else:
            source = SOURCES[command].read_text()
        case = work / "case.toml"
        case.write_text(data.draw(mutated_case(source), label="case file"))
        argv = data.draw(ARGV[command](case, work), label="argv")
        before = snapshot(work)
        out, err = io.StringIO(), io.StringIO()
        t0 = time.perf_counter()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
        elapsed = time.perf_counter() - t0
        after = snapshot(work)
        msg = err.getvalue()
        assert code in (0, 1, 2), msg
        assert elapsed < BOUND, argv
        assert "Traceback" not in msg and "Traceback" not in out.getvalue()
        if code == 2:  # one line of ours (or argparse's usage and its error line)
            assert msg.strip().splitlines()[-1].startswith("sandwich-vv"), msg
        changed = {k for k in set(before) | set(after) if before.get(k, 0) != after.get(k, 0)}
        assert not [k for k in changed if ".tmp-" in k or ".old-" in k], changed
        assert after["foreign/keep.txt"] == b"a user's file"
        allowed = OUTPUTS[command] if code in (0, 1) else ()
        assert all(k.split("/")[0] in allowed for k in changed), (code, changed, msg)
        if "report_before" in changed:  # replaced whole, by a report
            assert (work / "report_before" / "summary.json").exists()


def test_the_shipped_cases_are_untouched():
    """Run after the property test: no example wrote into cases/ (gold included)."""
    assert shipped_data() == SHIPPED