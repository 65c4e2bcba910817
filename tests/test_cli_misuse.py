"""The command line under misuse: nothing lost, refused up front, messages that lead the
right way (issue 10). Signals and tracebacks in real processes: test_cli_signals.py."""

import json
import os
import stat
import time

import pytest

from cases import limits, outputs
from cases.checks import GoldFile
from cases.loader import CASES_DIR
from cases.outputs import MANIFEST, atomic_file, write_manifest

from _cli_common import STIFF, one_study_case

APPENDIX_B = CASES_DIR / "appendix_b.toml"
SECTION4 = CASES_DIR / "section4_raft.toml"
ASYMMETRIC = CASES_DIR / "asymmetric_beam.toml"
FAST_FEM = ["--model", "fem", "--nx", "4", "--ny-skin", "1", "--ny-core", "1", "--modes", "1"]


def leftovers(folder):
    """Temporary files or folders of this program anywhere under ``folder``."""
    return sorted(str(p) for p in folder.rglob("*") if ".tmp-" in p.name or ".old-" in p.name)


def no_computation(monkeypatch):
    """Make any study, modal solve or power flow fail the test loudly."""
    import cases.runner
    import hsapt
    import pfa.power

    def boom(*a, **k):
        raise AssertionError("computed although the request should have been refused")

    monkeypatch.setattr(cases.runner, "_run_study", boom)
    monkeypatch.setattr(hsapt, "solve", boom)
    monkeypatch.setattr(pfa.power, "power_flow", boom)


# ------------------------------------------------------------ --out: nothing lost
def test_out_refuses_a_folder_that_is_not_a_report(tmp_path, cli, monkeypatch):
    case = one_study_case(tmp_path, STIFF)
    project = tmp_path / "benchmarks"
    project.mkdir()
    (project / "bench.py").write_text("print('mine')\n")
    (project / "data").mkdir()
    no_computation(monkeypatch)
    code, out, err = cli("run", case, "--out", project, "--no-progress")
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "--out" in err and str(project) in err
    assert "bench.py" in err and "data/" in err and "not a report" in err
    assert (project / "bench.py").read_text() == "print('mine')\n"
    assert leftovers(tmp_path) == []


def test_out_refuses_a_report_holding_a_foreign_file(tmp_path, cli, monkeypatch):
    case = one_study_case(tmp_path, STIFF)
    rep = tmp_path / "rep"
    rep.mkdir()
    (rep / "report.md").write_text("old")
    write_manifest(rep)
    (rep / "my_notes.txt").write_text("added by hand")
    no_computation(monkeypatch)
    code, _, err = cli("run", case, "--out", rep, "--no-progress")
    assert code == 2 and "my_notes.txt" in err and "not part of its report" in err
    assert (rep / "my_notes.txt").read_text() == "added by hand"


@pytest.mark.parametrize("target", [".", "..", "./"])
def test_out_refuses_the_current_folder_and_its_parents(tmp_path, cli, monkeypatch, target):
    case = one_study_case(tmp_path, STIFF)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    no_computation(monkeypatch)
    code, _, err = cli("run", case, "--out", target, "--no-progress")
    assert code == 2 and "current folder" in err and "--out" in err
    assert err.count("\n") == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mini.toml", "work"]


def test_report_carries_its_manifest_and_the_users_umask(tmp_path, cli):
    case = one_study_case(tmp_path, STIFF)
    rep = tmp_path / "rep"
    old = os.umask(0o022)
    try:
        code, _, _ = cli("run", case, "--out", rep, "--no-progress")
    finally:
        os.umask(old)
    assert code == 0
    assert stat.S_IMODE(rep.stat().st_mode) == 0o755
    manifest = json.loads((rep / MANIFEST).read_text())
    assert manifest["program"] == "sandwich-vv"
    assert set(manifest["entries"]) == {p.name for p in rep.iterdir()} - {MANIFEST}
    assert {"summary.json", "index.html", "figures"} <= set(manifest["entries"])
    # a second run replaces its own report
    code, _, _ = cli("run", case, "--out", rep, "--no-progress")
    assert code == 0 and leftovers(tmp_path) == []


def test_committed_report_is_marked_as_a_report():
    latest = CASES_DIR.parent / "reports" / "latest"
    manifest = outputs.read_manifest(latest)
    assert manifest is not None
    assert {p.name for p in latest.iterdir()} - {MANIFEST} <= set(manifest["entries"])


def test_out_with_a_missing_parent_is_refused_before_computing(tmp_path, cli, monkeypatch):
    case = one_study_case(tmp_path, STIFF)
    no_computation(monkeypatch)
    code, _, err = cli("run", case, "--out", tmp_path / "no" / "such" / "rep")
    assert code == 2 and "does not exist" in err and "--out" in err
    assert not (tmp_path / "no").exists()


# ------------------------------------------------------------ output paths, up front
@pytest.mark.parametrize("option, name, words", [
    ("--plot", "p.xyz", "format 'xyz'"),
    ("--plot", "p", "format '(none)'"),
    ("--csv", "missing/p.csv", "does not exist"),
    ("--plot", "missing/p.png", "does not exist"),
    ("--csv", "afile/p.csv", "is not a folder"),
    ("--csv", ".", "is a folder"),
])
def test_power_output_paths_are_checked_before_computing(tmp_path, cli, monkeypatch,
                                                         option, name, words):
    (tmp_path / "afile").write_text("")
    monkeypatch.chdir(tmp_path)
    no_computation(monkeypatch)
    code, out, err = cli("power", SECTION4, "--points", "3", option, name)
    assert code == 2 and out == "" and option in err and words in err, err
    assert err.count("\n") == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_read_only_file_system_is_exit_2_with_one_line(tmp_path, cli, monkeypatch):
    # no read-only mount in a test: the kernel's answers are simulated
    class ReadOnly:
        f_flag = os.ST_RDONLY

    monkeypatch.setattr(outputs.os, "access", lambda *a: False)
    monkeypatch.setattr(outputs.os, "statvfs", lambda p: ReadOnly())
    no_computation(monkeypatch)
    code, _, err = cli("power", SECTION4, "--points", "3", "--csv", tmp_path / "p.csv")
    assert code == 2 and "read-only file system" in err and "--csv" in err
    code, _, err = cli("modes", APPENDIX_B, "--beam", "appendix_b", *FAST_FEM,
                       "--vtu", tmp_path / "vtu")
    assert code == 2 and "read-only file system" in err and "--vtu" in err
    assert list(tmp_path.iterdir()) == []


def test_vtu_with_a_missing_parent_is_refused_before_solving(tmp_path, cli, monkeypatch):
    import fem.solver

    monkeypatch.setattr(fem.solver, "solve", lambda *a, **k: pytest.fail("solved"))
    code, _, err = cli("modes", APPENDIX_B, "--beam", "appendix_b", *FAST_FEM,
                       "--vtu", tmp_path / "a" / "b")
    assert code == 2 and "--vtu" in err and "does not exist" in err
    assert list(tmp_path.iterdir()) == []


def test_outputs_are_written_whole_with_the_umask(tmp_path, cli):
    csv, png, vtu = tmp_path / "p.csv", tmp_path / "p.svg", tmp_path / "vtu"
    old = os.umask(0o022)
    try:
        code, _, err = cli("power", SECTION4, "--points", "3", "--modes", "4",
                           "--csv", csv, "--plot", png)
        assert code == 0, err
        code, _, err = cli("modes", APPENDIX_B, "--beam", "appendix_b", *FAST_FEM,
                           "--vtu", vtu)
        assert code == 0, err
    finally:
        os.umask(old)
    assert png.read_text().lstrip().startswith("<?xml")
    assert csv.read_text().count("\n") == 4
    assert stat.S_IMODE(csv.stat().st_mode) == 0o644
    assert [p.suffix for p in vtu.iterdir()] == [".vtu"]
    assert leftovers(tmp_path) == []


def test_atomic_file_keeps_the_old_file_when_interrupted(tmp_path):
    target = tmp_path / "gold.json"
    target.write_text('{"full": {"a": 1.0}}')
    with pytest.raises(KeyboardInterrupt):
        with atomic_file(target) as tmp:
            tmp.write_text('{"full": {"a": ')  # half a file, then Ctrl-C
            raise KeyboardInterrupt
    assert target.read_text() == '{"full": {"a": 1.0}}'
    assert list(tmp_path.iterdir()) == [target]


def test_gold_is_written_atomically(tmp_path, monkeypatch):
    path = tmp_path / "gold" / "c.json"
    g = GoldFile(path)
    g.set("full", "c.s.k", 2.5)
    g.write()
    assert json.loads(path.read_text())["full"] == {"c.s.k": 2.5}

    def interrupted(self, text, *a, **k):
        raise KeyboardInterrupt

    g.set("full", "c.s.k", 3.5)
    monkeypatch.setattr(type(path), "write_text", interrupted)
    with pytest.raises(KeyboardInterrupt):
        g.write()
    monkeypatch.undo()
    assert json.loads(path.read_text())["full"] == {"c.s.k": 2.5}
    assert [p.name for p in path.parent.iterdir()] == ["c.json"]


def test_a_malformed_gold_file_is_bad_input(tmp_path, cli):
    case = one_study_case(tmp_path, STIFF)
    (tmp_path / "gold").mkdir()
    (tmp_path / "gold" / "mini.json").write_text("{not json")
    code, _, err = cli("run", case, "--out", tmp_path / "rep", "--no-progress")
    assert code == 2 and "mini.json" in err and "not a gold file" in err
    assert not (tmp_path / "rep").exists() and leftovers(tmp_path) == []


# ------------------------------------------------------------ sizes
@pytest.mark.parametrize("argv, option", [
    (["power", SECTION4, "--modes", "100000", "--points", "3"], "--modes"),
    (["power", SECTION4, "--points", "100000000"], "--points"),
    (["power", SECTION4, "--method", "full", "--elements", "100000", "--degree", "60",
      "--points", "3"], "--elements"),
    (["modes", APPENDIX_B, "--beam", "appendix_b", "--model", "fem", "--nx", "100000"], "--nx"),
    (["modes", APPENDIX_B, "--beam", "appendix_b", "--elements", "100000", "--degree", "200"],
     "--elements"),
])
def test_impossible_sizes_are_refused_at_once_with_the_estimate(cli, monkeypatch, argv,
                                                                option):
    monkeypatch.setattr(limits, "available_memory", lambda: 16 * 10 ** 9)
    no_computation(monkeypatch)
    t0 = time.perf_counter()
    code, out, err = cli(*argv)
    assert time.perf_counter() - t0 < 10
    assert code == 2 and out == "" and err.count("\n") == 1
    assert option in err and "needs about" in err and "more than the 12.8 GB allowed" in err


def test_max_memory_lowers_the_limit_and_is_checked(cli, monkeypatch):
    no_computation(monkeypatch)
    code, _, err = cli("power", SECTION4, "--points", "20000", "--max-memory", "50M")
    assert code == 2 and "more than the 50 MB allowed" in err and "--points" in err
    code, _, err = cli("power", SECTION4, "--points", "3", "--max-memory", "lots")
    assert code == 2 and "--max-memory" in err and "4G" in err


def test_a_large_feasible_request_says_what_it_costs(capsys):
    limits.admit(limits.Estimate(3e9, 5.0), 10 ** 10, "a big mesh", key="--nx")
    err = capsys.readouterr().err
    assert err == "sandwich-vv: note: a big mesh will take about 3 GB of memory and 5 s\n"
    limits.admit(limits.Estimate(1e6, 0.1), 10 ** 10, "a small mesh", key="--nx")
    assert capsys.readouterr().err == ""


def test_estimates_grow_with_the_sizes_and_match_the_formula():
    small = limits.fem_estimate("q9", 100, 1, 4, 10, False)
    big = limits.fem_estimate("q9", 1000, 1, 4, 10, False)
    assert 9 < big.bytes / small.bytes < 11  # linear in the span's elements
    assert limits.fem_estimate("q9", 100, 1, 4, 10, True).bytes > small.bytes
    # q4, 10 x (1+1+1): 44 nodes, n = 88, kd = 2 * 2 * 4 = 16, 30 elements of 8 unknowns
    e = limits.fem_estimate("q4", 10, 1, 1, 5, False)
    assert e.bytes == 48 * 30 * 64 + 48 * 2 * 88 * 9 + 8 * 88 * 49 + 2 * 8 * 88 * 20
    assert limits.parse_memory("2GiB") == 2 ** 31 and limits.parse_memory("0.5G") == 5 * 10 ** 8


def test_run_refuses_a_study_too_big_for_memory(tmp_path, cli, monkeypatch):
    case = one_study_case(tmp_path, STIFF)
    no_computation(monkeypatch)
    code, _, err = cli("run", case, "--out", tmp_path / "rep", "--max-memory", "1M")
    assert code == 2 and str(case) in err and "studies.table2_clamped" in err
    assert "needs about" in err and not (tmp_path / "rep").exists()


# ------------------------------------------------------------ absurd values, read time
@pytest.mark.parametrize("old, new, key, words", [
    ("thickness = 0.0005 }", "thickness = 1e-300 }", "beams.appendix_b.top.thickness",
     "beyond the magnitudes"),
    ("thickness = 0.0005 }", "thickness = 1e-9 }", "beams.appendix_b.top.thickness",
     "outside the range"),
    ("E = 36e9", "E = 1e300", "materials.glass_ceramic.E", "beyond the magnitudes"),
    ("E = 36e9", "E = 1e14", "materials.glass_ceramic.E", "outside the range"),
    # a span in mm names the length, not the layer it dwarfs (it named top.thickness)
    ("length = 0.300", "length = 300.0", "beams.appendix_b.length", "a length in mm?"),
    ("thickness = 0.0005 }", "thickness = 2e-5 }", "beams.appendix_b.top.thickness",
     "thinner than a 10000th of the span (0.3 m)"),
    ("rho = 4400.0", "rho = 1e-5", "materials.glass_ceramic.rho", "outside the range"),
])
def test_absurd_values_are_refused_when_the_file_is_read(tmp_path, cli, old, new, key, words):
    text = APPENDIX_B.read_text()
    assert old in text
    p = tmp_path / "absurd.toml"
    p.write_text(text.replace(old, new, 1))
    code, out, err = cli("modes", p, "--beam", "appendix_b", "--modes", "2")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert str(p) in err and key in err and words in err, err


def test_layer_stiffness_ratio_beyond_double_precision_is_refused(tmp_path, cli):
    text = APPENDIX_B.read_text()
    for old, new in (("E = 36e9        # Pa (Table 1)", "E = 5e12"),
                     ("G = 20e6        # Pa (Table 1)", "G = 1e2")):
        assert old in text
        text = text.replace(old, new, 1)
    p = tmp_path / "ratio.toml"
    p.write_text(text)
    code, _, err = cli("modes", p, "--beam", "appendix_b", "--modes", "2")
    assert code == 2 and "beams.appendix_b.core.material" in err
    assert "its G = 100 Pa is 5e+10 times softer than the top layer's E = 5e+12 Pa" in err


@pytest.mark.parametrize("option, value", [("--fmax", "1e300"), ("--fmin", "1e-300")])
def test_absurd_frequencies_are_refused(cli, option, value):
    code, _, err = cli("power", SECTION4, "--points", "3", option, value)
    assert code == 2 and option in err and "must lie in [1e-30, 1e+30] Hz" in err


def test_absurd_counts_are_refused_when_the_file_is_read(tmp_path, cli):
    text = SECTION4.read_text()
    p = tmp_path / "s4.toml"
    p.write_text(text.replace("n_modes = 60", "n_modes = 100000000", 1))
    code, _, err = cli("power", p, "--points", "3")
    assert code == 2 and "systems.section4.n_modes" in err and "at most 1,000,000" in err


# ------------------------------------------------------------ messages
def test_missing_gold_names_the_case_and_regen_writes_only_its_gold(tmp_path, cli):
    case = one_study_case(tmp_path, """
[[studies.table2_clamped.checks]]
id = "gold"
quantity = "hsapt.axial_f"
reference_kind = "non-regression"
tolerance = { rel = 1e-9 }
""")
    shipped = {p.name: p.read_bytes() for p in (CASES_DIR / "gold").iterdir()}
    code, out, _ = cli("run", case, "--out", tmp_path / "r1", "--no-progress", "--quick")
    assert code == 1
    assert f"`sandwich-vv run {case} --regen-gold --quick`" in out
    code, _, err = cli("run", "--regen-gold", "--quick", "--out", tmp_path / "r2")
    assert code == 2 and "--regen-gold" in err and "name them" in err
    assert not (tmp_path / "r2").exists()
    code, _, _ = cli("run", case, "--out", tmp_path / "r3", "--no-progress", "--quick",
                     "--regen-gold")
    assert code == 0
    assert list(json.loads((tmp_path / "gold" / "mini.json").read_text())["quick"]) == [
        "mini.table2_clamped.gold[axial1]"]
    assert {p.name: p.read_bytes() for p in (CASES_DIR / "gold").iterdir()} == shipped


def test_a_run_that_evaluated_no_check_fails(tmp_path, cli):
    no_checks = one_study_case(tmp_path, "", name="none")
    code, _, err = cli("run", no_checks, "--out", tmp_path / "r1", "--no-progress")
    assert code == 1 and "no checks ran" in err
    assert json.loads((tmp_path / "r1" / "summary.json").read_text())["summary"]["checks"] == 0
    all_skipped = one_study_case(tmp_path, STIFF + "quick = false\n", name="skipped")
    code, out, err = cli("run", all_skipped, "--out", tmp_path / "r2", "--no-progress",
                         "--quick")
    assert code == 1 and "0 pass, 0 fail, 0 known disagreements, 10 skipped" in out
    assert "no checks ran" in err


@pytest.mark.parametrize("argv, words", [
    (["--shapes", "5"], "needs --json"),
    (["--json", "--shapes", "0"], "at least 2"),
    (["--json", "--shapes", "1"], "at least 2"),
])
def test_shapes_misuse_is_an_error(cli, argv, words):
    code, out, err = cli("modes", APPENDIX_B, "--beam", "appendix_b", "--modes", "2",
                         *argv)
    assert code == 2 and out == "" and "--shapes" in err and words in err


def test_unknown_key_hints_the_key_meant(tmp_path, cli):
    p = tmp_path / "c.toml"
    p.write_text(APPENDIX_B.read_text().replace('[case]\ntitle', '[case]\ntitel', 1))
    code, _, err = cli("modes", p, "--beam", "appendix_b", "--modes", "2")
    assert code == 2 and "case.titel: unknown key (did you mean 'title'?)" in err


def test_an_unknown_key_with_no_near_one_lists_the_keys_there_are(tmp_path, cli):
    text = (CASES_DIR / "section4_raft.toml").read_text()
    assert "frequency_hz = { min = 1.0, max = 1000.0, points = 2000 }" in text
    p = tmp_path / "c.toml"
    p.write_text(text.replace("points = 2000 }", 'points = 2000, spacing = "linear" }', 1))
    code, _, err = cli("power", p, "--json")
    assert code == 2 and ("systems.section4.frequency_hz.spacing: unknown key; the keys here "
                          "are max, min, points") in err, err


def test_unknown_key_hints_an_optional_key_too(tmp_path, cli):
    text = (CASES_DIR / "appendix_b.toml").read_text()
    p = tmp_path / "c.toml"
    p.write_text(text.replace("tolerance = { rel = ", "tolerance = { relx = ", 1))
    code, _, err = cli("modes", p, "--beam", "appendix_b", "--modes", "2")
    assert code == 2 and ".tolerance.relx: unknown key (did you mean 'rel'?)" in err, err


def test_error_key_paths_are_exact(tmp_path, cli):
    text = ASYMMETRIC.read_text()
    good = "meshes = [[60, 1, 2], [120, 2, 4], [240, 4, 8]]"
    assert good in text
    text = text.replace(good, "meshes = [[60, 1, 2], [120, 2], [240, 4, 8]]", 1)
    p = tmp_path / "a.toml"
    p.write_text(text)
    code, _, err = cli("run", p, "--out", tmp_path / "rep")
    assert code == 2
    assert "studies.report.fem.meshes[1]: must be [nx, ny_skin, ny_core]" in err, err


def test_skins_softer_than_the_core_are_warned_once_and_computed(tmp_path, cli):
    """A valid but implausible beam (a skin modulus typed in MPa, say): a warning naming
    the file and the key, once, and the computation goes on (exit 0)."""
    template = CASES_DIR / "templates" / "sandwich_beam.toml"
    text = template.read_text()
    assert "E = 70e9" in text
    p = tmp_path / "soft_skins.toml"
    p.write_text(text.replace("E = 70e9", "E = 70e6", 1))
    code, out, err = cli("modes", p, "--modes", "1", "--elements", "4", "--degree", "8")
    assert code == 0 and out
    lines = [ln for ln in err.splitlines() if "warning" in ln]
    assert len(lines) == 2, err  # top and bottom, once each
    assert f"sandwich-vv: warning: {p}: beams.my_beam.top.material: the top skin's E = " \
           f"7e+07 Pa is below the core's 9e+07 Pa" in lines[0]
