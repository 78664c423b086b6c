"""Fault injection (issue 26, reliability part 2): each defect the issue
reports, reproduced as a careless or unlucky user would meet it, and the
behaviour that replaces it.

* user files in ``--out`` (dot-files, ``.git/``, files inside ``loadcases/``);
* malformed Nastran decks (``GRID*`` without continuation, ``INCLUDE``,
  unknown and geometry cards);
* inputs that gave wrong or falsely reassuring results (NaN keys, a neutral
  axis far above the deck);
* signals during every stage and writer, HDF5 included (exit 143 / 130
  within 2 s, previous output whole, no process left);
* a full disk (a writer raising ENOSPC, and a real 8 MB tmpfs where an
  unprivileged mount namespace is allowed);
* ``validate`` = ``run``'s checks before the analysis (a table of bad configs);
* bounds on the work a config may ask for;
* the ``--out`` lock; the sweep cache digest; ``sections``' PNG;
* no absolute path of the machine in any output file.

Runs use the shared fast config (tests/helpers_cases.py): about a second of
analysis.  Processes are found by session id in /proc (Linux).
"""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers_cases import copy_of_run, finished_run, kill_session, make_case, run_cli, session_processes

ROOT = Path(__file__).resolve().parent.parent
linux_only = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc (Linux)")


def snapshot(d: Path) -> dict:
    """Relative path -> bytes of every file under d."""
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def one_line_error(code, err, status=2):
    assert code == status, err
    lines = [ln for ln in err.splitlines() if ln.startswith("swath-fe: error: ")]
    assert len(lines) == 1, err
    return lines[0]


@pytest.fixture
def no_analysis(monkeypatch):
    """Fail the test if a run gets as far as the hydrodynamic analysis."""
    import swath_fe.analysis

    def boom(*a, **k):
        raise AssertionError("the analysis started before the inputs were checked")

    monkeypatch.setattr(swath_fe.analysis, "analyse", boom)


def fast_config(tmp_path, twin_stl, *, replace=(), extra="", name="twin.toml") -> Path:
    """The fast case with textual replacements ``(old, new)`` of its TOML."""
    cfg = make_case(tmp_path, twin_stl, extra=extra, name=name)
    text = cfg.read_text()
    for old, new in replace:
        assert old in text, old
        text = text.replace(old, new, 1)
    cfg.write_text(text)
    return cfg


@pytest.fixture(scope="module")
def first_run_template(tmp_path_factory, twin_stl) -> Path:
    """One finished run (config, hull and output ``o``), copied by :func:`first_run`."""
    return finished_run(tmp_path_factory.mktemp("first_run"), twin_stl)


@pytest.fixture
def first_run(tmp_path, first_run_template):
    """A finished run in tmp_path/o (the output a later run must not damage):
    a byte-for-byte copy of one run, with its config in tmp_path."""
    cfg, out = copy_of_run(first_run_template, tmp_path)
    return cfg, out, snapshot(out)


# ------------------------------------------------------------ defect 1: the user's files in --out
@pytest.mark.parametrize("own", [".git/config", ".env", "loadcases/my_model.inp", "loadcases/.notes"],
                         ids=["dot-git", "dot-env", "loadcases-inp", "loadcases-dotfile"])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_user_files_in_out_are_refused_and_kept(first_run, capsys, no_analysis, command, own):
    """On main (0071909) validate said OK and run deleted .git/, .env and
    loadcases/my_model.inp; now both refuse, naming the file, and nothing goes."""
    cfg, out, before = first_run
    f = out / own
    f.parent.mkdir(parents=True, exist_ok=True)
    f.write_text("the user's own")
    code, _, err = run_cli(capsys, command, cfg, "--out", out)
    line = one_line_error(code, err)
    assert repr(own.split("/")[0] + "/" if own.startswith(".git") else own) in line, line
    assert "choose a new or empty directory" in line
    assert f.read_text() == "the user's own"
    assert {k: v for k, v in snapshot(out).items() if k != own} == before


def test_own_outputs_and_their_temporaries_are_not_foreign(first_run):
    from swath_fe.files import foreign_files
    from swath_fe.pipeline import RUN_OUTPUTS

    cfg, out, before = first_run
    (out / ".results.h5.abcd1234.h5").write_bytes(b"half")  # a killed atomic write
    (out / "loadcases" / ".manifest.json.k3j4h5g6.json").write_bytes(b"half")
    assert foreign_files(out, RUN_OUTPUTS) == []
    (out / "loadcases" / "twin_old.inp").write_text("not in the manifest")
    assert foreign_files(out, RUN_OUTPUTS) == ["loadcases/twin_old.inp"]


# ------------------------------------------------------------ defect 2: Nastran decks
GRIDS = [(1, 0.0, 0.0, -5.48), (2, 1.0, 0.0, -5.48), (3, 1.0, 1.0, -5.48), (4, 0.0, 1.0, -5.48)]


def large_grids(grids=GRIDS, drop_continuation_of=None) -> str:
    out = ""
    for nid, x, y, z in grids:
        out += f"GRID*   {nid:>16d}{'':16s}{x:>16.8f}{y:>16.8f}\n"
        if nid != drop_continuation_of:
            out += f"*       {z:>16.8f}\n"
    return out


def test_grid_star_without_continuation_is_refused(tmp_path):
    """On main node 1 came out at z = 0 instead of -5.48 (every load case on it wrong)."""
    from swath_fe.loadcases import read_target_mesh

    good = tmp_path / "good.bdf"
    good.write_text("BEGIN BULK\n" + large_grids() + "CQUAD4,1,1,1,2,3,4\nENDDATA\n")
    assert read_target_mesh(good).points[:, 2] == pytest.approx([-5.48] * 4)
    bad = tmp_path / "bad.bdf"
    bad.write_text("BEGIN BULK\n" + large_grids(drop_continuation_of=1) + "CQUAD4,1,1,1,2,3,4\nENDDATA\n")
    with pytest.raises(ValueError, match=r"bad\.bdf:2: GRID\* card without its continuation line.*X3"):
        read_target_mesh(bad)


def test_include_is_read_relative_to_the_including_file(tmp_path, caplog):
    from swath_fe.loadcases import read_target_mesh

    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "nodes.bdf").write_text(large_grids())
    (tmp_path / "parts" / "shell.bdf").write_text("INCLUDE 'nodes.bdf'\nCQUAD4,1,7,1,2,3,4\nPSHELL,7,1,.01\n")
    main = tmp_path / "model.bdf"
    main.write_text("SOL 101\nCEND\nBEGIN BULK\nINCLUDE 'parts/\n  shell.bdf'\nENDDATA\n")
    tm = read_target_mesh(main)
    assert tm.points.shape == (4, 3) and tm.points[:, 2] == pytest.approx([-5.48] * 4)
    assert tm.thickness == pytest.approx([0.01])
    (tmp_path / "parts" / "nodes.bdf").unlink()
    with pytest.raises(ValueError, match=r"shell\.bdf:1: INCLUDE 'nodes\.bdf': no such file"):
        read_target_mesh(main)


def test_unknown_cards_are_counted_and_geometry_cards_refused(tmp_path, caplog):
    from swath_fe.loadcases import read_target_mesh

    deck = tmp_path / "m.bdf"
    body = large_grids() + "CQUAD4,1,1,1,2,3,4\n"
    deck.write_text("BEGIN BULK\n" + body + "SPC1,1,123456,1\nFOO,1\nFOO,2\nBAR9,3\nENDDATA\n")
    with caplog.at_level("WARNING", logger="swath_fe"):
        read_target_mesh(deck)
    msgs = [r.getMessage() for r in caplog.records if "not read" in r.getMessage()]
    assert len(msgs) == 1 and "3 card(s) of 2 kind(s) not read (FOO x2, BAR9 x1)" in msgs[0]
    deck.write_text("BEGIN BULK\n" + body + "CORD2R,5,0,0.,0.,0.,0.,0.,1.\n,1.,0.,0.\nENDDATA\n")
    with pytest.raises(ValueError, match=r"m\.bdf:11: card CORD2R is not supported: it changes where the nodes"):
        read_target_mesh(deck)


# ------------------------------------------------------------ defects 3, 6, 8: validate = run before the analysis
BAD_CONFIGS = {
    # name: (replacements of the fast TOML, extra TOML, text of the message)
    "negative-GM": ((("z_g = 0.0", "z_g = 2.9"),), "", "GM_T = "),
    "mass-mismatch": ((("z_g = 0.0", "z_g = 0.0\ntotal_mass = 1.0e4"),), "", "mass.total_mass = 10000 kg differs"),
    "roll-gyration-split": ((("z_g = 0.0", "z_g = 0.0\nradius_of_gyration_roll = 500.0"),), "",
                            "mass.radius_of_gyration_roll = 500.0 m need a strut fraction"),
    "gap-damping-nan": ((("adapt = false", "adapt = false\ngap_damping = nan"),), "",
                        "frequencies.gap_damping = nan: must be a finite number"),
    "tolerance-nan": ((("n_panels = 30", "n_panels = 30\ntolerance = nan"),), "",
                      "stations.tolerance = nan: must be a finite number"),
    "tiny-jonswap-tp": ((), '[[sea_states]]\nspectrum = "jonswap"\nhs = 2.0\ntp = 0.05\n',
                        "sea_states[1] ('JONSWAP Hs=2 m Tp=0.05 s gamma=3.3', tp = 0.05 s): 100.0% of its wave "
                        "energy lies outside the frequency grid"),
    "neutral-axis-1000": ((("neutral_axis_height = 3.0", "neutral_axis_height = 1000.0"),), "",
                          "crossdeck.neutral_axis_height = 1000.0 m lies outside the hull"),
    "stations-1e8": ((("n = 8", "n = 100000000"),), "", "stations.n = 100000000"),
    "panels-1e5": ((("n_panels = 30", "n_panels = 100000"),), "", "stations.n_panels = 100000"),
    "phase-step-0.001": ((), "[load_cases]\nphase_step_deg = 0.001\n", "load_cases.phase_step_deg = 0.001"),
    "3d-panels-1e6": ((), "[hydro]\npanels = 1000000\n", "hydro.panels = 1000000"),
}


@pytest.mark.parametrize("case", list(BAD_CONFIGS), ids=list(BAD_CONFIGS))
def test_validate_refuses_what_run_refuses_before_its_analysis(tmp_path, twin_stl, capsys, monkeypatch, case):
    """On main, validate passed negative GM, a mass mismatch, the roll-gyration
    split, gap_damping = nan and a tiny JONSWAP tp, and run failed on them
    3-5 s later (or recorded empty statistics); the work bounds were not
    checked at all.  Now validate and run give the same one-line message,
    naming the file and the key, and run stops before its analysis."""
    import swath_fe.analysis

    replace, extra, text = BAD_CONFIGS[case]
    cfg = fast_config(tmp_path, twin_stl, replace=replace, extra=extra)
    t0 = time.monotonic()
    v_line = one_line_error(*run_cli(capsys, "validate", cfg)[::2])
    t_validate = time.monotonic() - t0
    assert text in v_line and str(cfg.resolve()) in v_line, v_line

    def boom(*a, **k):
        raise AssertionError("the analysis started")

    monkeypatch.setattr(swath_fe.analysis, "analyse", boom)
    r_line = one_line_error(*run_cli(capsys, "run", cfg, "--out", tmp_path / "o", "--workers", 1)[::2])
    assert r_line == v_line
    assert not (tmp_path / "o").exists()
    assert t_validate < 20.0  # a bound on work is refused before the work (stations.n = 1e8 sliced for 40 s)


@pytest.mark.parametrize("case", ["good", "gm"])
def test_run_calls_the_same_pre_analysis_check(tmp_path, twin_stl, monkeypatch, case):
    """Structural parity: analyse() starts with check_before_analysis, the
    function check_inputs (validate) calls; a problem it finds is raised by
    both with the same text."""
    import swath_fe.analysis as an
    from swath_fe.config import load_config
    from swath_fe.pipeline import InputError, check_inputs

    cfg = load_config(fast_config(tmp_path, twin_stl, replace=(("z_g = 0.0", "z_g = 2.9"),) if case == "gm" else ()))
    calls = []
    real = an.check_before_analysis

    def spy(*a, **k):
        calls.append(k.get("source"))
        return real(*a, **k)

    monkeypatch.setattr(an, "check_before_analysis", spy)
    if case == "gm":
        with pytest.raises(InputError, match="GM_T") as from_validate:
            check_inputs(cfg)
        with pytest.raises(ValueError, match="GM_T") as from_analysis:
            an.analyse(cfg.hull(), cfg.settings(workers=1), cfg.mass(), source=str(cfg.path))
        assert str(from_validate.value) == str(from_analysis.value)
    else:
        inputs = check_inputs(cfg)
        an.analyse(inputs.hull, inputs.settings.__class__(**{**inputs.settings.__dict__, "workers": 1}),
                   inputs.mass, source=str(cfg.path))
    assert calls == [str(cfg.path)] * 2


def test_nan_anywhere_is_refused_with_its_key(tmp_path):
    """Central: every float of every table (and of tables added later)."""
    from swath_fe.config import check_finite

    check_finite({"a": {"b": [1.0, 2.0]}, "c": 3})
    with pytest.raises(ValueError, match=r"cfg: a\.b\[1\] = inf: must be a finite number"):
        check_finite({"a": {"b": [1.0, float("inf")]}}, source="cfg")
    with pytest.raises(ValueError, match=r"cfg: future_table\.new_key = nan"):
        check_finite({"future_table": {"new_key": float("nan")}}, source="cfg")


def test_neutral_axis_above_an_unmeshed_deck_is_accepted(tmp_path, twin_stl, capsys):
    """The catamaran example's mesh has no deck (top 4 m, axis 5 m): accepted."""
    cfg = fast_config(tmp_path, twin_stl, replace=(("neutral_axis_height = 3.0", "neutral_axis_height = 5.0"),))
    code, out, err = run_cli(capsys, "validate", cfg)
    assert code == 0, err


# ------------------------------------------------------------ defect 7: no absolute path in any output
def test_no_absolute_path_in_any_output(tmp_path, twin_stl, capsys):
    """On main summary.json, results.h5, loadcases/*.h5 and manifest.json held
    the config's and the hull's absolute paths."""
    from swath_fe.files import sha256_file

    work = tmp_path / "private" / "projects"
    work.mkdir(parents=True)
    cfg = make_case(work, twin_stl, extra="[output]\nformats = ['hdf5', 'calculix', 'nastran', 'meshio']\n")
    out = tmp_path / "o"
    code, _, err = run_cli(capsys, "run", cfg, "--out", out, "--workers", 1, "--quiet")
    assert code == 0, err
    needles = {str(tmp_path).encode(), str(tmp_path.resolve()).encode(), str(work).encode(), str(Path.cwd()).encode()}
    files = snapshot(out)
    assert len(files) > 10
    for rel, data in files.items():
        for needle in needles:
            assert needle not in data, f"{rel} holds {needle!r}"
    doc = json.loads(files["summary.json"])
    assert doc["inputs"]["config"] == "../private/projects/twin.toml"
    assert doc["inputs"]["hull_file"] == "twin.stl"
    assert doc["inputs"]["hull_sha256"] == sha256_file(work / "twin.stl")
    meta = json.loads(files["loadcases/manifest.json"])["metadata"]["inputs"]
    assert meta["hull"] == "twin.stl" and meta["hull_sha256"] == sha256_file(work / "twin.stl")
    assert meta["config"] == "twin.toml" and meta["config_sha256"] == doc["inputs"]["config_sha256"]


# ------------------------------------------------------------ defect 10: one run per --out
def test_a_second_run_into_a_locked_out_is_refused(first_run, capsys, no_analysis):
    """On main two runs into one --out both reported success; the first's output was gone."""
    from swath_fe.files import output_lock

    cfg, out, before = first_run
    t0 = time.monotonic()
    with output_lock(out):
        for command in ("validate", "run"):
            line = one_line_error(*run_cli(capsys, command, cfg, "--out", out)[::2])
            assert f"another swath-fe run (process {os.getpid()}) is writing this directory" in line
    assert time.monotonic() - t0 < 5.0
    assert snapshot(out) == before
    assert not (out.parent / ".o.lock").exists()  # released and removed


def test_a_stale_lock_of_a_dead_process_is_taken_over(first_run, capsys):
    from swath_fe.files import lock_holder

    cfg, out, before = first_run
    stale = out.parent / ".o.lock"
    stale.write_text(f"{2 ** 22 + 12345}\n")  # above the default pid_max: no live process, no flock held
    assert lock_holder(out) is None
    code, _, err = run_cli(capsys, "run", cfg, "--out", out, "--workers", 1, "--quiet")
    assert code == 0, err
    assert not stale.exists()


# ------------------------------------------------------------ defect 11: the sweep cache digest
def test_an_edited_cache_entry_is_evaluated_again(tmp_path, monkeypatch, caplog):
    """On main an edited peak_M (still a number) was shown as 'cached'."""
    import swath_fe.sweep as sweep
    from test_reliability import FakeEvaluate, sweep_file

    spec = sweep.load_sweep(sweep_file(tmp_path))
    fake = FakeEvaluate()
    monkeypatch.setattr(sweep, "evaluate_variant", fake)
    out = tmp_path / "o"
    first = sweep.run_sweep(spec, out, workers=1)
    f = out / "cache" / f"{first[0]['hash']}.json"
    entry = json.loads(f.read_text())
    assert entry["digest"] == sweep.entry_digest(entry)
    entry["results"]["peak_M"] *= 10.0  # a plausible number, the wrong one
    f.write_text(json.dumps(entry))
    fake.calls.clear()
    again = sweep.run_sweep(spec, out, workers=1)
    assert fake.calls == [first[0]["name"]]
    assert again[0]["results"]["peak_M"] == first[0]["results"]["peak_M"] and not again[0].get("cached")
    assert again[1].get("cached")
    assert any("does not match its digest" in r.getMessage() for r in caplog.records)


# ------------------------------------------------------------ defect 12: sections' PNG
def test_sections_png_goes_beside_the_hull_or_where_out_says(tmp_path, twin_stl, capsys, monkeypatch):
    hull = tmp_path / "hulls" / "twin.stl"
    hull.parent.mkdir()
    hull.write_bytes(twin_stl.read_bytes())
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    code, out, err = run_cli(capsys, "sections", hull, "--n", 6)
    assert code == 0, err
    assert (hull.parent / "twin_sections.png").is_file() and list(elsewhere.iterdir()) == []
    figs = tmp_path / "figs"
    figs.mkdir()
    code, out, err = run_cli(capsys, "sections", hull, "--n", 6, "--out", figs)
    assert code == 0, err and (figs / "twin_sections.png").is_file()
    code, out, err = run_cli(capsys, "sections", hull, "--n", 6, "--out", figs / "named.png")
    assert code == 0, err and (figs / "named.png").is_file()


# ------------------------------------------------------------ acceptance: a bad --out in under 1 s
def test_a_bad_out_is_refused_without_importing_the_stack(tmp_path, twin_stl):
    """On main validate imported the whole stack first (1.6-4 s)."""
    cfg = make_case(tmp_path, twin_stl)
    taken = tmp_path / "taken"
    taken.write_text("a file")
    probe = ("import sys, time; t0 = time.monotonic(); from swath_fe import cli; "
             f"code = cli.main(['validate', {str(cfg)!r}, '--out', {str(taken)!r}]); "
             "heavy = sorted(m for m in ('swath_fe.analysis', 'swath_fe.geometry', 'swath_fe.config', 'scipy', "
             "'h5py', 'matplotlib', 'jsonschema', 'trimesh', 'numpy') if m in sys.modules); "
             "print(code, round(time.monotonic() - t0, 3), heavy)")
    import resource

    best = None
    for _ in range(3):
        # CPU time of the child, interpreter start included: the wall time
        # depends on how busy the machine is (2 cores, shared)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60, env=_env())
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        best = cpu if best is None else min(best, cpu)
        code, _, heavy = proc.stdout.strip().split(" ", 2)
        assert code == "2" and heavy == "[]", proc.stdout + proc.stderr
        assert "is a file, not a directory" in proc.stderr
    assert best < 1.0, f"a bad --out took {best:.2f} s of CPU (interpreter start included)"


# ------------------------------------------------------------ defect 5: a full disk
@pytest.mark.parametrize("where", ["results", "exports"])
def test_no_space_left_is_one_line_naming_the_file(first_run, capsys, monkeypatch, where):
    """On main: "internal error: ExportError ... manifest: <the removed staging
    directory>" or a bare "[Errno 28] No space left on device"."""
    import swath_fe.results_file
    from swath_fe.files import atomic_path
    from swath_fe_plugins import hdf5_loadcases

    cfg, out, before = first_run
    cfg.write_text(cfg.read_text().replace("n = 8", "n = 10"))

    def full(path):
        with atomic_path(path) as tmp:
            tmp.write_bytes(b"x" * 1000)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))  # as h5py and write() raise it: no file name

    if where == "results":
        monkeypatch.setattr(swath_fe.results_file, "write_results_hdf5", lambda a, path, **k: full(path))
        name = out / "results.h5"
    else:
        def export(self, case_set, out_dir, *, basename, **k):
            full(Path(out_dir) / f"{basename}.h5")

        monkeypatch.setattr(hdf5_loadcases.HDF5Exporter, "export", export)
        name = out / "loadcases" / "twin.h5"
    code, _, err = run_cli(capsys, "run", cfg, "--out", out, "--workers", 1, "--quiet")
    line = one_line_error(code, err, status=1)
    assert line == (f"swath-fe: error: {name}: No space left on device (free some space or choose another --out; "
                    "the previous output, if any, is kept)")
    assert "staging" not in err and "internal error" not in err
    assert snapshot(out) == before
    assert not [p for p in out.parent.iterdir() if ".staging-" in p.name]


FULL_DISK_SCRIPT = r"""
set -e
mount -t tmpfs -o size=8m swath-fe-test "$MNT"
cp "$CFG_DIR"/twin.toml "$CFG_DIR"/twin.stl "$MNT"/
"$PY" -m swath_fe.cli run "$MNT"/twin.toml --out "$MNT"/o --workers 1 --quiet > /dev/null 2>&1
(cd "$MNT"/o && find . -type f -exec sha256sum {} + | sort) > "$MNT"/before.txt
sed -i 's/^n = 8$/n = 10/' "$MNT"/twin.toml
free=$(df -k --output=avail "$MNT" | tail -1)
dd if=/dev/zero of="$MNT"/filler bs=1k count=$((free - KEEP_KB)) 2>/dev/null || true
set +e
"$PY" -m swath_fe.cli run "$MNT"/twin.toml --out "$MNT"/o --workers 1 --quiet > /dev/null 2> "$MNT"/err.txt
echo "exit $?"
cat "$MNT"/err.txt | grep -v '^warning' | tail -3
(cd "$MNT"/o && find . -type f -exec sha256sum {} + | sort) > "$MNT"/after.txt
cmp -s "$MNT"/before.txt "$MNT"/after.txt && echo "previous output whole"
ls -a "$MNT"
"""


@linux_only
@pytest.mark.slow
@pytest.mark.parametrize("keep_kb", [300, 2048, 4096])
def test_a_real_full_disk(tmp_path, twin_stl, keep_kb):
    """A real small file system (tmpfs in an unprivileged user and mount
    namespace, where the machine allows one): a clean one-line error, no
    segfault, the previous output whole.  (On main: exit 139 with 2 MB free.)"""
    if subprocess.run(["unshare", "-rm", "true"], capture_output=True).returncode != 0:
        pytest.skip("no unprivileged mount namespace here")
    make_case(tmp_path, twin_stl)
    mnt = tmp_path / "mnt"
    mnt.mkdir()
    env = dict(os.environ, MNT=str(mnt), CFG_DIR=str(tmp_path), PY=sys.executable, KEEP_KB=str(keep_kb),
               PYTHONPATH=os.pathsep.join([str(ROOT), str(ROOT / "plugins"), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run(["unshare", "-rm", "sh", "-c", FULL_DISK_SCRIPT], capture_output=True, text=True,
                          env=env, timeout=600)
    text = proc.stdout
    assert proc.returncode == 0, proc.stderr + text
    status = int(text.split("exit ")[1].split()[0])
    assert status in (0, 1), text  # 139 was a segfault
    if status == 1:
        errors = [ln for ln in text.splitlines() if ln.startswith("swath-fe: error:")]
        assert len(errors) == 1 and "No space left on device" in errors[0] and "internal error" not in errors[0], text
        assert "previous output whole" in text, text
        assert ".staging-" not in text, text


# ------------------------------------------------------------ defect 4: signals during every stage
SLOW_STAGE = r"""
import importlib, os, signal, sys, time, weakref
from pathlib import Path
mod_name, fn_name, marker, swallow = sys.argv[1:5]
from swath_fe import cli
mod = importlib.import_module(mod_name)
obj = mod
*owners, attr = fn_name.split(".")
for o in owners:
    obj = getattr(obj, o)
real = getattr(obj, attr)

class Victim:
    pass

def deliver_in_a_weakref_callback():
    # The signal is handled while a weakref callback runs, as in h5py's
    # object registry: the interpreter prints "Exception ignored in ..." and
    # drops the exception.
    def callback(ref):
        os.kill(os.getpid(), signal.SIGTERM)
        sum(range(1000))
    v = Victim()
    keep = weakref.ref(v, callback)
    del v

def slow(*a, **k):
    Path(marker).write_text("in stage")
    t0 = time.monotonic()
    if swallow == "1":
        deliver_in_a_weakref_callback()
    while True:  # the real stage, again and again, until a signal stops it (or 30 s)
        r = real(*a, **k)
        if time.monotonic() - t0 > 30:
            return r

import functools
setattr(obj, attr, functools.wraps(real)(slow))  # the signature kept: exporters are checked by it
sys.exit(cli.main(sys.argv[5:]))
"""

STAGES = {
    "analysis": ("swath_fe.analysis", "analyse"),
    "exports": ("swath_fe.exporters", "export"),
    "hdf5-exporter": ("swath_fe_plugins.hdf5_loadcases", "HDF5Exporter.export"),
    "results.h5": ("swath_fe.results_file", "write_results_hdf5"),
    "report": ("swath_fe.report", "write_report"),
}


def _env():
    return dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), str(ROOT / "plugins"),
                                                         os.environ.get("PYTHONPATH", "")]))


def signal_in_stage(first_run, tmp_path, stage, sig, *, swallow=False, second=False):
    """Run ``swath-fe run`` into the existing output with ``stage`` slowed
    down; once it is in that stage send ``sig`` to the main process only.
    Returns (exit status, seconds from the signal to the exit, stderr,
    processes of the session left 2 s after the exit)."""

    cfg, out, before = first_run
    cfg.write_text(cfg.read_text().replace("n = 8", "n = 10"))  # a different run
    mod, fn = STAGES[stage]
    marker = tmp_path / "marker"
    err_path = tmp_path / "stderr.txt"
    argv = [sys.executable, "-c", SLOW_STAGE, mod, fn, str(marker), "1" if swallow else "0",
            "run", str(cfg), "--out", str(out), "--workers", "2" if stage == "analysis" else "1", "--quiet"]
    with open(err_path, "wb") as err:
        proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=err, start_new_session=True, env=_env())
    sid = proc.pid
    try:
        t0 = time.monotonic()
        while not marker.exists():
            if proc.poll() is not None or time.monotonic() - t0 > 120:
                pytest.fail(f"never reached {stage} (exit {proc.poll()}): {err_path.read_text()[-2000:]}")
            time.sleep(0.05)
        if swallow:
            time.sleep(1.0)  # the swallowed signal; the stage goes on, as on main
            if second:
                t_sig = time.monotonic()
                os.kill(proc.pid, sig)
            else:
                t_sig = time.monotonic() - 1.0
        else:
            time.sleep(0.3)
            t_sig = time.monotonic()
            os.kill(proc.pid, sig)
        try:
            code = proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            code = None
        elapsed = time.monotonic() - t_sig
        t1 = time.monotonic()
        left = session_processes(sid)
        while left and time.monotonic() - t1 < 2.0:
            time.sleep(0.1)
            left = session_processes(sid)
        return code, elapsed, err_path.read_text(), left
    finally:
        kill_session(sid, proc)


@linux_only
@pytest.mark.parametrize("stage", ["analysis", "hdf5-exporter", "results.h5", "report"])
def test_sigterm_in_each_stage(first_run, tmp_path, stage):
    """SIGTERM at any stage: exit 143 within 2 s, the previous output whole
    (byte for byte), no staging directory and no process left."""
    cfg, out, before = first_run
    code, elapsed, err, left = signal_in_stage(first_run, tmp_path, stage, signal.SIGTERM)
    assert code == 143, err[-2000:]
    assert elapsed < 2.0, f"{elapsed:.2f} s from SIGTERM to the exit"
    assert err.strip().splitlines()[-1] == "swath-fe: error: terminated by SIGTERM"
    assert left == []
    assert snapshot(out) == before
    assert not [p for p in out.parent.iterdir() if ".staging-" in p.name or p.name == ".o.lock"]


@linux_only
@pytest.mark.parametrize("stage", ["exports", pytest.param("results.h5", marks=pytest.mark.slow)])
def test_sigterm_swallowed_by_a_library_callback_still_stops_the_run(first_run, tmp_path, stage):
    """On main a SIGTERM handled inside h5py's weakref callback was dropped
    ("Exception ignored ... Terminated: 15"), later SIGTERMs were ignored, and
    the run replaced the previous output and exited 0 (5 of 7 tries).  Now the
    interrupt is recorded and raised again before the next file takes its
    place."""
    cfg, out, before = first_run
    code, elapsed, err, left = signal_in_stage(first_run, tmp_path, stage, signal.SIGTERM, swallow=True)
    assert "Exception ignored" in err  # the library callback did drop it
    assert code == 143, err[-2000:]
    assert elapsed < 3.0, f"{elapsed:.2f} s from the swallowed SIGTERM to the exit"
    assert left == []
    assert snapshot(out) == before


def test_a_signal_that_a_library_turned_into_another_error_ends_the_run_as_the_signal(first_run, monkeypatch,
                                                                                       capsys):
    """A SIGTERM in the report stage, while matplotlib imported its Agg
    extension, left the module half registered: the run ended with "internal
    error: ImportError: generic_type: type "RendererAgg" is already
    registered!" and exit 1 (a fresh-clone CI run of 3d07d84, 1 in 1,323).  The
    signal came first, so the run ends as terminated: 143 and its one line,
    the error behind it in --verbose's traceback only."""
    from swath_fe import cli
    from swath_fe.files import note_interrupt
    from swath_fe.signals import Terminated

    cfg, out, before = first_run

    def command(args):
        note_interrupt(Terminated(signal.SIGTERM))  # what the handler records as it raises
        raise ImportError('generic_type: type "RendererAgg" is already registered!')

    monkeypatch.setattr(cli, "cmd_validate", command)
    code, _, err = run_cli(capsys, "validate", cfg, "--out", out)
    assert code == 143
    assert err.strip().splitlines() == ["swath-fe: error: terminated by SIGTERM"]
    with pytest.raises(Terminated) as info:
        cli.main(["validate", str(cfg), "--out", str(out), "--verbose"])
    assert isinstance(info.value.__cause__, ImportError)
    # an error with no signal before it stays what it is
    monkeypatch.setattr(cli, "cmd_validate", lambda args: (_ for _ in ()).throw(ImportError("no module")))
    code, _, err = run_cli(capsys, "validate", cfg, "--out", out)
    assert code == 1 and "internal error: ImportError: no module" in err
    assert snapshot(out) == before


def sigterm_once(script: str, d: Path, marker: str):
    """Run ``python -c script d``, send SIGTERM once ``d / marker`` exists;
    (exit status, seconds from the signal to the exit, stderr)."""
    proc = subprocess.Popen([sys.executable, "-c", script, str(d)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, env=_env())
    t0 = time.monotonic()
    while not (d / marker).exists():
        assert proc.poll() is None and time.monotonic() - t0 < 60, proc.stderr.read().decode()[-2000:]
        time.sleep(0.01)
    t_sig = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    return proc.returncode, time.monotonic() - t_sig, err.decode()


SLOW_IMPORT = r"""
import sys, time
from pathlib import Path
from swath_fe import cli
d = Path(sys.argv[1])
sys.path.insert(0, str(d))
(d / "slow_module.py").write_text(
    "import time\nfrom pathlib import Path\nt0 = time.monotonic()\n"
    f"Path({str(d / 'importing')!r}).write_text('')\n"
    "while time.monotonic() - t0 < 1.0:\n    sum(range(100))\n"
    f"Path({str(d / 'imported')!r}).write_text('')\n")
def command(args):
    import slow_module  # noqa: F401
    from swath_fe.files import write_text_atomic
    # never in place: the signal is raised when the import is done (within
    # swath_fe.signals.DEFER_SECONDS), and before that at the latest by the next write
    write_text_atomic(d / "after", "")
    time.sleep(5)
    return 0
cli.cmd_validate = command
sys.exit(cli.main(["validate", str(d / "none.toml")]))
"""


@linux_only
def test_sigterm_during_an_import_is_raised_when_the_import_is_done(tmp_path):
    """A signal handled inside an import is held until the import is done (an
    exception raised there leaves a C extension half set up: see the test
    above), then raised at once: the module was imported whole, the command
    wrote nothing after it, exit 143 with its one line."""
    code, elapsed, err = sigterm_once(SLOW_IMPORT, tmp_path, "importing")
    assert code == 143, err[-2000:]
    assert err.strip().splitlines()[-1] == "swath-fe: error: terminated by SIGTERM"
    assert (tmp_path / "imported").exists() and not (tmp_path / "after").exists()
    assert elapsed < 2.0, f"{elapsed:.2f} s from SIGTERM to the exit (the import takes 1 s)"


COMMAND_IN_AN_IMPORT = r"""
import sys
from pathlib import Path
import swath_fe.signals
swath_fe.signals.MAX_DEFER_SECONDS = 0.5
d = Path(sys.argv[1])
sys.path.insert(0, str(d))
(d / "runs_at_import.py").write_text(
    "import sys, time\nfrom pathlib import Path\nfrom swath_fe import cli\n"
    "def command(args):\n"
    f"    Path({str(d / 'running')!r}).write_text('')\n"
    "    t0 = time.monotonic()\n"
    "    while time.monotonic() - t0 < 20:\n        sum(range(100))\n"
    "    return 0\n"
    "cli.cmd_validate = command\n"
    f"sys.exit(cli.main(['validate', {str(d / 'none.toml')!r}]))\n")
import runs_at_import  # noqa: F401  the whole command inside an import
"""


@linux_only
def test_sigterm_is_held_for_an_import_at_most_max_defer_seconds(tmp_path):
    """A command run from a module's top level runs inside an import from start
    to end: the signal is held for MAX_DEFER_SECONDS (0.5 s here), then raised."""
    code, elapsed, err = sigterm_once(COMMAND_IN_AN_IMPORT, tmp_path, "running")
    assert code == 143, err[-2000:]
    assert 0.4 < elapsed < 3.0, f"{elapsed:.2f} s from SIGTERM to the exit (held 0.5 s)"


@linux_only
def test_a_second_sigterm_is_not_ignored(first_run, tmp_path):
    """The signal is swallowed, and the stage would go on for 30 s: a second
    SIGTERM (timeout, a batch scheduler) ends the process at once."""
    cfg, out, before = first_run
    code, elapsed, err, left = signal_in_stage(first_run, tmp_path, "report", signal.SIGTERM, swallow=True,
                                               second=True)
    assert code == 143 and elapsed < 2.0, (code, elapsed, err[-2000:])
    assert left == []
    assert snapshot(out) == before


@linux_only
@pytest.mark.slow
def test_ctrl_c_in_the_hdf5_export(first_run, tmp_path):
    cfg, out, before = first_run
    code, elapsed, err, left = signal_in_stage(first_run, tmp_path, "hdf5-exporter", signal.SIGINT)
    assert code == 130 and elapsed < 2.0, (code, elapsed, err[-2000:])
    assert err.strip().splitlines()[-1] == "swath-fe: error: interrupted"
    assert left == [] and snapshot(out) == before


# ------------------------------------------------------------ defect 9: messages that say what to do
def test_load_case_warnings_come_with_the_summary(tmp_path, twin_stl, capsys):
    """The catamaran's "46 wetted faces have normals opposite" warning came
    after the final summary:/results:/report: lines; the mapping's warnings
    are now also notes of the summary, printed in its table before them."""
    cfg = make_case(tmp_path, twin_stl)
    code, out, err = run_cli(capsys, "run", cfg, "--out", tmp_path / "o", "--workers", 1, "--quiet")
    assert code == 0, err
    lines = out.splitlines()
    warn = [i for i, ln in enumerate(lines) if ln.startswith("warning: load cases: ")]
    assert warn and "target points lie farther than 5%" in lines[warn[0]]
    assert max(warn) < min(i for i, ln in enumerate(lines) if ln.startswith("summary: "))
    doc = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert any(n.startswith("warning: load cases: ") for n in doc["notes"])


def _hull_variants(tmp_path):
    import numpy as np
    import trimesh

    from helpers_geometry import PrismaticTwin

    v, f = PrismaticTwin(n_arc=32).mesh()
    port = f[v[f][:, :, 1].min(axis=1) > 0]
    used = np.unique(port)
    centre = v[used].copy()
    centre[:, 1] -= centre[:, 1].mean()
    idx = -np.ones(len(v), dtype=int)
    idx[used] = np.arange(len(used))
    tri = tmp_path / "trimaran.stl"
    trimesh.Trimesh(np.vstack([v, centre]), np.vstack([f, idx[port] + len(v)]), process=False).export(tri)
    shifted = v.copy()
    shifted[:, 1] += 0.4 * np.sign(shifted[:, 1])
    shifted[:, 2] -= 0.3
    dup = tmp_path / "hull_and_copy.stl"
    trimesh.Trimesh(np.vstack([v, shifted]), np.vstack([f, f + len(v)]), process=False).export(dup)
    metres = tmp_path / "metres.stl"
    trimesh.Trimesh(v, f, process=False).export(metres)
    return tri, dup, metres


def test_placement_messages_name_the_problem(tmp_path):
    """Three hulls were called 'a monohull'; a hull plus a shifted copy was
    blamed on the struts and the draft; a 40 m hull in metres read as mm got
    the hint "set hull.units = 'in'" alone."""
    from swath_fe.config import place_hull

    tri, dup, metres = _hull_variants(tmp_path)
    with pytest.raises(ValueError, match=r"3 hulls side by side .* for a trimaran, analyse the two side hulls"):
        place_hull(tri)
    with pytest.raises(ValueError, match=r"the mesh intersects itself: .* contours that cross .* shifted copy"):
        place_hull(dup)
    with pytest.raises(ValueError, match=r"is the file in m or ft or in\? set hull\.units = 'm' \(40 m long\) or hull\.units = 'ft'"):
        place_hull(metres, units="mm")
    assert place_hull(metres).twin


def test_worker_warnings_are_one_line():
    """Pool workers printed Python's two-line warnings (file:line and the
    source line "  coarse = solve(...)") on the shared stderr."""
    code = ("import os, warnings; from swath_fe.procpool import worker_init; worker_init(os.getppid()); "
            "warnings.warn('coarse level   differs')")  # what every pool worker runs first
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(), timeout=60)
    assert proc.stderr == "warning: coarse level differs\n"


def test_no_math_domain_error_when_the_added_mass_is_negative(caplog):
    """Demihulls 10x farther apart gave "math domain error": the uncoupled
    period's estimate beyond the grid took sqrt(C / (M + A)) with M + A < 0."""
    import numpy as np

    from swath_fe.motions import uncoupled_periods

    omega = np.array([0.5, 1.0, 1.5])
    M, C = np.array([[1.0]]), np.array([[0.5]])
    A = np.full((3, 1, 1), -2.0)  # M + A = -1 everywhere: f = C / (M + A) - omega^2 < 0, no root
    with caplog.at_level("WARNING", logger="swath_fe"):
        out, extra = uncoupled_periods(omega, M, A, C, ("heave",))
    assert np.isnan(out["heave"]) and extra == []
    assert any("heave natural period (uncoupled) not found" in r.getMessage() and "lambda_over_bm" in r.getMessage()
               for r in caplog.records)
    # A positive inertia and the root below the grid: still estimated there, w_n = sqrt(C / M) exactly.
    A[:] = 0.0
    out, extra = uncoupled_periods(omega + 0.5, M, A, C, ("heave",))
    assert out["heave"] == pytest.approx(2 * np.pi / np.sqrt(0.5), rel=1e-12) and extra == ["heave"]


def test_a_failed_exporter_is_one_line_without_the_staging_directory(first_run, capsys, monkeypatch):
    """On main: "internal error: ExportError ... manifest: <a path in the
    already removed staging directory>"."""
    from swath_fe_plugins import hdf5_loadcases

    cfg, out, before = first_run

    def broken(self, case_set, out_dir, *, basename, **k):
        raise RuntimeError(f"cannot encode a case in {out_dir}")

    monkeypatch.setattr(hdf5_loadcases.HDF5Exporter, "export", broken)
    code, _, err = run_cli(capsys, "run", cfg, "--out", out, "--workers", 1, "--quiet")
    line = one_line_error(code, err, status=1)
    # the plugin and the files it was writing are named, the paths are the output's, not the stage's
    assert line == (f"swath-fe: error: 1 exporter(s) failed ('hdf5' (swath_fe_plugins.hdf5_loadcases:HDF5Exporter) "
                    f"writing {out / 'loadcases' / 'twin'}* (.h5): RuntimeError: cannot encode a case in "
                    f"{out / 'loadcases'}); nothing written, the previous output is kept")
    assert snapshot(out) == before
