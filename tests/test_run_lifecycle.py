"""A run's life and death (issue 13): no process outlives a killed run or
sweep, and the output directory is written as one unit (a failed or killed
rewrite leaves the previous output whole; stale exports and temporary files
go).  Processes are found by session id in /proc (Linux)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers_cases import copy_of_run, finished_run, kill_session, run_cli, session_processes

ROOT = Path(__file__).resolve().parent.parent
linux_only = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc (Linux)")


def snapshot(d: Path) -> dict:
    """Relative path -> bytes of every file under d."""
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


# ------------------------------------------------------------ point 2: one unit
@pytest.fixture(scope="module")
def first_run_template(tmp_path_factory, twin_stl) -> Path:
    """One finished run with the CalculiX deck (config, hull and output ``o``),
    copied by :func:`first_run`: one run per module instead of one per test."""
    return finished_run(tmp_path_factory.mktemp("first_run"), twin_stl,
                        extra="[output]\nformats = ['hdf5', 'calculix']\n")


@pytest.fixture
def first_run(tmp_path, first_run_template):
    """A finished run in tmp_path/o (a byte-for-byte copy of one run, its config
    in tmp_path): the output a later run must keep whole or replace."""
    cfg, out = copy_of_run(first_run_template, tmp_path)
    return cfg, out, snapshot(out)


@pytest.mark.parametrize("where", ["results", "report"])
def test_a_failed_rewrite_leaves_the_previous_output_whole(first_run, monkeypatch, capsys, where):
    """The run dies after the load cases (and results.h5) are written: the old
    directory is untouched, byte for byte, and no staging directory is left."""
    import swath_fe.report
    import swath_fe.results_file

    cfg, out, before = first_run
    cfg.write_text(cfg.read_text().replace("n = 8", "n = 10"))  # a different run: 10 stations

    def die(*a, **k):
        raise RuntimeError("disk full")

    if where == "results":
        monkeypatch.setattr(swath_fe.results_file, "write_results_hdf5", die)
    else:
        monkeypatch.setattr(swath_fe.report, "write_report", die)
    code, _, err = run_cli(capsys, "run", cfg, "--out", out, "--workers", 1, "--quiet")
    assert code == 1 and "disk full" in err
    assert snapshot(out) == before
    assert sorted(p.name for p in out.parent.iterdir() if p.name.startswith(".o")) == []


def test_rerun_with_fewer_formats_leaves_no_stale_export(first_run, capsys):
    cfg, out, before = first_run
    assert any(name.endswith(".inp") for name in before)  # the CalculiX deck of the first run
    cfg.write_text(cfg.read_text().replace("formats = ['hdf5', 'calculix']", "formats = ['hdf5']"))
    code, _, err = run_cli(capsys, "run", cfg, "--out", out, "--workers", 1, "--quiet")
    assert code == 0, err
    manifest = json.loads((out / "loadcases" / "manifest.json").read_text())
    listed = {"loadcases/" + f["path"] for e in manifest["exports"] for f in e["files"]}
    on_disk = {p for p in snapshot(out) if p.startswith("loadcases/")} - {"loadcases/manifest.json"}
    assert on_disk == listed and all(p.endswith(".h5") for p in listed)
    assert sorted(p.name for p in out.iterdir()) == ["hydrodynamics.nc", "loadcases", "report.html", "results.h5", "summary.json"]


def test_the_debris_of_a_killed_run_is_removed(first_run, capsys):
    cfg, out, before = first_run
    dead = 2 ** 22 + 12345  # above the default pid_max: never a live process
    stale = out.parent / f".o.staging-{dead}-x1y2z3"
    stale.mkdir()
    (stale / "summary.json").write_text("{}")
    (out / ".results.h5.abcd1234.h5").write_bytes(b"half")
    code, _, err = run_cli(capsys, "run", cfg, "--out", out, "--workers", 1, "--quiet")
    assert code == 0, err
    assert not stale.exists() and not (out / ".results.h5.abcd1234.h5").exists()


def test_out_through_a_symlink_replaces_the_target_directory(first_run, tmp_path, capsys):
    cfg, out, before = first_run
    link = tmp_path / "latest"
    link.symlink_to(out, target_is_directory=True)
    code, _, err = run_cli(capsys, "run", cfg, "--out", link, "--workers", 1, "--quiet")
    assert code == 0, err
    assert link.is_symlink() and link.resolve() == out.resolve()
    assert sorted(p.name for p in out.iterdir()) == ["hydrodynamics.nc", "loadcases", "report.html", "results.h5", "summary.json"]
    assert not [p for p in tmp_path.iterdir() if ".staging-" in p.name or ".retired-" in p.name]


KILL_AFTER_RESULTS = """
import os, sys
import swath_fe.results_file as rio
from swath_fe import cli
real = rio.write_results_hdf5
def write_then_die(*a, **k):
    real(*a, **k)
    os._exit(137)   # as if killed -9 in the middle of writing the outputs
rio.write_results_hdf5 = write_then_die
sys.exit(cli.main(sys.argv[1:]))
"""


def test_kill_in_the_middle_of_writing(first_run):
    """A process killed after writing some of the new outputs: the old output
    stays whole; its staging directory goes with the next run."""
    cfg, out, before = first_run
    cfg.write_text(cfg.read_text().replace("n = 8", "n = 10"))
    proc = subprocess.run([sys.executable, "-c", KILL_AFTER_RESULTS, "run", str(cfg), "--out", str(out),
                           "--workers", "1", "--quiet"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 137, proc.stderr
    assert snapshot(out) == before
    left = [p for p in out.parent.iterdir() if p.name.startswith(".o.staging-")]
    assert len(left) == 1 and (left[0] / "results.h5").exists()
    proc = subprocess.run([sys.executable, "-m", "swath_fe.cli", "run", str(cfg), "--out", str(out),
                           "--workers", "1", "--quiet"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert not left[0].exists()
    assert json.loads((out / "summary.json").read_text())["hull"]["n_wet_stations"] == 10


# ------------------------------------------------------------ point 1: no orphans
def kill_and_check(argv, sig, tmp_path, *, min_workers=2, timeout_start=240.0, grace=5.0):
    """Start ``swath-fe argv`` in its own session, wait until its pool workers
    run, send ``sig`` to the main process only (as ``timeout``, a scheduler or
    ``kill`` do), and return (exit status, stderr, processes left after
    ``grace`` s)."""
    err_path = tmp_path / "stderr.txt"
    with open(err_path, "wb") as err:
        proc = subprocess.Popen([sys.executable, "-m", "swath_fe.cli", *map(str, argv)], stdout=subprocess.DEVNULL,
                                stderr=err, start_new_session=True)
    sid = proc.pid
    try:
        t0 = time.monotonic()
        while True:
            workers = [p for p in session_processes(sid) if p[1] == proc.pid and "spawn_main" in p[2]]
            if len(workers) >= min_workers:
                break
            if proc.poll() is not None or time.monotonic() - t0 > timeout_start:
                pytest.fail(f"no pool workers appeared (exit {proc.poll()}): {err_path.read_text()[-2000:]}")
            time.sleep(0.1)
        time.sleep(1.0)  # let them get to work
        os.kill(proc.pid, sig)
        code = proc.wait(timeout=60)
        t1 = time.monotonic()
        left = session_processes(sid)
        while left and time.monotonic() - t1 < grace:
            time.sleep(0.1)
            left = session_processes(sid)
        return code, err_path.read_text(), left
    finally:
        kill_session(sid, proc)  # never leave strays behind, even when the test fails


RUN_ARGV = ["run", ROOT / "examples" / "swath4.toml", "--workers", "2", "--no-adapt", "--quiet"]

SWEEP_TOML = """
[sweep]
base = "swath4"
z_g = 0.97536
neutral_axis_height = 6.4008
[sweep.parameters]
separation = [20.0, 22.0, 24.0, 26.0]
[sweep.settings]
n_stations = 16
n_frequencies = 60
adapt = false
"""


@linux_only
@pytest.mark.parametrize("sig", [signal.SIGKILL, pytest.param(signal.SIGTERM, marks=pytest.mark.slow)],
                         ids=["kill-9", "sigterm"])
def test_killed_run_leaves_no_process(tmp_path, sig):
    out = tmp_path / "o"
    code, err, left = kill_and_check([*RUN_ARGV, "--out", out], sig, tmp_path)
    assert left == [], f"left behind after {signal.Signals(sig).name}: {left}"
    assert code == -sig if sig == signal.SIGKILL else code == 128 + sig
    if sig == signal.SIGTERM:
        assert err.strip().splitlines()[-1] == "swath-fe: error: terminated by SIGTERM"
        assert not out.exists() and not list(tmp_path.glob(".o.*"))  # nothing half-written


@linux_only
@pytest.mark.parametrize("sig", [signal.SIGTERM, pytest.param(signal.SIGKILL, marks=pytest.mark.slow)],
                         ids=["sigterm", "kill-9"])
def test_killed_sweep_leaves_no_process(tmp_path, sig):
    sweep = tmp_path / "spiral.toml"
    sweep.write_text(SWEEP_TOML)
    code, err, left = kill_and_check(["sweep", sweep, "--out", tmp_path / "o", "--workers", "2", "--quiet"], sig,
                                     tmp_path)
    assert left == [], f"left behind after {signal.Signals(sig).name}: {left}"
    assert code == -sig if sig == signal.SIGKILL else code == 128 + sig


def test_library_export_removes_what_the_new_manifest_does_not_list(tmp_path):
    """swath_fe.exporters.export into a directory that holds an earlier export:
    the earlier decks not in the new manifest and killed writers' temporary
    files go; other files stay."""
    from test_exporters import box_mesh, make_case_set

    from swath_fe import exporters as ex

    cs = make_case_set(*box_mesh(thickness=0.008))
    ex.export(cs, tmp_path, formats=["hdf5", "calculix", "nastran"], basename="ship")
    old = {p.name for p in tmp_path.iterdir()}
    assert any(n.endswith(".inp") for n in old) and any(n.endswith(".bdf") for n in old)
    (tmp_path / ".ship.h5.k3j4h5g6.h5").write_bytes(b"half")  # a killed atomic write
    (tmp_path / "README.txt").write_text("the analyst's own file")
    report = ex.export(cs, tmp_path, formats=["hdf5"], basename="ship")
    listed = {f["path"] for e in json.loads(report.manifest.read_text())["exports"] for f in e["files"]}
    assert {p.name for p in tmp_path.iterdir()} == listed | {"manifest.json", "README.txt"}
