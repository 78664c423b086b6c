"""Runs that fail cleanly (issue 13): every input checked before the analysis,
implausible placements named, odd mesh files told apart, sweeps validated and
their cache verified, warnings prefixed.

The kill tests and the output staging are in tests/test_run_lifecycle.py.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest
import trimesh

from helpers_cases import make_case, run_cli
from helpers_geometry import PrismaticTwin
from swath_fe import cli

ROOT = Path(__file__).resolve().parent.parent
SWATH4_STL = ROOT / "examples" / "swath4.stl"

@pytest.fixture
def no_analysis(monkeypatch):
    """Fail the test if a run gets as far as the hydrodynamic analysis."""
    import swath_fe.analysis

    def boom(*a, **k):
        raise AssertionError("the analysis started before the inputs were checked")

    monkeypatch.setattr(swath_fe.analysis, "analyse", boom)


def one_line_usage_error(code, out, err):
    assert code == 2, err
    assert out == ""
    assert err.startswith("swath-fe: error: ") and err.count("\n") == 1, err
    return err


# ------------------------------------------------------------ point 3: inputs before the analysis
@pytest.mark.parametrize("command", ["validate", "run"])
def test_out_is_a_file(tmp_path, twin_stl, capsys, no_analysis, command):
    cfg = make_case(tmp_path, twin_stl)
    target = tmp_path / "taken"
    target.write_text("not a directory")
    err = one_line_usage_error(*run_cli(capsys, command, cfg, "--out", target))
    assert f"--out '{target}': is a file, not a directory" in err


@pytest.mark.parametrize("command", ["validate", "run"])
def test_out_in_a_read_only_directory(tmp_path, twin_stl, capsys, no_analysis, command):
    cfg = make_case(tmp_path, twin_stl)
    if os.geteuid() == 0:
        out = Path("/sys/kernel/swath-fe-out")  # sysfs refuses new files even to root
        if not Path("/sys/kernel").is_dir():
            pytest.skip("no /sys/kernel for a read-only directory")
    else:
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o555)
        out = ro / "out"
    err = one_line_usage_error(*run_cli(capsys, command, cfg, "--out", out))
    assert f"--out '{out}': cannot write in" in err and "Permission denied" in err


def test_out_with_foreign_files_is_refused(tmp_path, twin_stl, capsys, no_analysis):
    """The output directory is replaced as a whole: never one that holds the user's own files."""
    cfg = make_case(tmp_path, twin_stl)
    d = tmp_path / "mine"
    d.mkdir()
    (d / "notes.txt").write_text("keep me")
    err = one_line_usage_error(*run_cli(capsys, "run", cfg, "--out", d))
    assert "'notes.txt'" in err and "choose a new or empty directory" in err
    assert (d / "notes.txt").read_text() == "keep me"


@pytest.mark.parametrize(
    "extra, text",
    [
        ("[output]\nformats = []\n", "output.formats = []: the load cases need at least one exporter"),
        ("[load_cases]\ntarget_mesh = 'deck_model.inp'\n",
         "load_cases.target_mesh = 'deck_model.inp': no such file"),
        ("[load_cases]\ntarget_mesh = 'twin.stl'\n", "load_cases.target_mesh = 'twin.stl': unknown mesh format '.stl'"),
        ("[load_cases]\nresponse = ['crossdeck_midpiont', 'M']\n",
         "load_cases.response[0] = 'crossdeck_midpiont': not a cut location (did you mean 'crossdeck_midpoint'?)"),
        ("[load_cases]\nresponse = ['crossdeck_midpoint', 'Q']\n",
         "load_cases.response[1] = 'Q': not a load component; choose from V2, V3, M"),
    ],
    ids=["formats-empty", "target-missing", "target-format", "response-cut", "response-component"],
)
@pytest.mark.parametrize("command", ["validate", "run"])
def test_load_case_inputs_fail_at_once(tmp_path, twin_stl, capsys, no_analysis, command, extra, text):
    cfg = make_case(tmp_path, twin_stl, extra=extra)
    err = one_line_usage_error(*run_cli(capsys, command, cfg, "--out", tmp_path / "o"))
    assert f"{cfg.resolve()}: " in err and text in err
    assert not (tmp_path / "o").exists()


def test_formats_empty_is_fine_without_load_cases(tmp_path, twin_stl, capsys):
    cfg = make_case(tmp_path, twin_stl, extra="[output]\nformats = []\n[load_cases]\nenabled = false\n")
    code, out, err = run_cli(capsys, "validate", cfg)
    assert code == 0, err


def test_unreadable_target_mesh_fails_at_once(tmp_path, twin_stl, capsys, no_analysis):
    cfg = make_case(tmp_path, twin_stl, extra="[load_cases]\ntarget_mesh = 'model.inp'\n")
    (tmp_path / "model.inp").write_text("*HEADING\nnothing here\n")
    err = one_line_usage_error(*run_cli(capsys, "run", cfg, "--out", tmp_path / "o"))
    assert "load_cases.target_mesh = 'model.inp': " in err


@pytest.mark.parametrize("command", ["validate", "run"])
def test_empty_hull_file(tmp_path, twin_stl, capsys, no_analysis, command):
    cfg = make_case(tmp_path, twin_stl)
    (tmp_path / "twin.stl").write_bytes(b"")
    err = one_line_usage_error(*run_cli(capsys, command, cfg, "--out", tmp_path / "o"))
    assert "hull.file = 'twin.stl': the file" in err and "is empty (0 bytes)" in err


def test_config_name_with_a_space_runs_and_names_the_exports(tmp_path, twin_stl, capsys):
    """The export basename is the config name with the characters a file name
    must not hold replaced (it used to fail after the whole analysis)."""
    cfg = make_case(tmp_path, twin_stl, name="my ship (v2).toml")
    code, out, err = run_cli(capsys, "run", cfg, "--out", tmp_path / "o", "--workers", 1, "--quiet")
    assert code == 0, err
    manifest = json.loads((tmp_path / "o" / "loadcases" / "manifest.json").read_text())
    assert manifest["basename"] == "my_ship__v2_"
    files = [f["path"] for e in manifest["exports"] for f in e["files"]]
    assert files and all(Path(p).name.startswith("my_ship__v2_") for p in files)


# ------------------------------------------------------------ point 4: monohulls, implausible placement
SWATH4_HULL = 'file = "swath4.stl"\ntranslate = [-43.83024, 0.0, 0.0]\ntwin = true\n{more}'
SWATH4_TOML = """
[hull]
{hull}
[mass]
z_g = 0.97536
[crossdeck]
neutral_axis_height = 6.4008
"""


def swath4_case(tmp_path, hull_lines: str, *, stl: Path = SWATH4_STL) -> Path:
    (tmp_path / "swath4.stl").write_bytes(stl.read_bytes())
    p = tmp_path / "s4.toml"
    p.write_text(SWATH4_TOML.format(hull=hull_lines), encoding="utf-8")
    return p


@pytest.mark.parametrize(
    "draft, text",
    [
        (0.5, "hull.draft = 0.5 m puts the waterline below the struts (they span 4."),
        (3.0, "hull.draft = 3.0 m puts the waterline below the struts"),
        (16.0, "hull.draft = 16.0 m puts the waterline above the underside of the cross deck (13."),
        (18.0, "hull.draft = 18.0 m puts the waterline above the top of the mesh (16.86 m above the mesh's z = 0)"),
    ],
)
def test_implausible_draft_names_the_key_and_the_height(tmp_path, capsys, draft, text):
    """SWATH 4 (examples/swath4.stl: keel at z = 0, struts from about 4.3 m,
    deck underside at 13.0 m and top at 16.86 m above it; Table 4 draft 8.53 m)."""
    cfg = swath4_case(tmp_path, SWATH4_HULL.format(more=f"draft = {draft}\n"))
    err = one_line_usage_error(*run_cli(capsys, "validate", cfg))
    assert text in err


def test_the_table4_draft_is_accepted(tmp_path, capsys):
    cfg = swath4_case(tmp_path, SWATH4_HULL.format(more="draft = 8.5344\n"))
    code, out, err = run_cli(capsys, "validate", cfg)
    assert code == 0, err


def test_hull_in_mm_without_units(tmp_path, capsys):
    m = trimesh.load(SWATH4_STL, process=False)
    mm = tmp_path / "mm.stl"
    trimesh.Trimesh(np.asarray(m.vertices) * 1000.0, m.faces, process=False).export(mm)
    hull = 'file = "swath4.stl"\ntranslate = [-43830.24, 0.0, 0.0]\ndraft = 8534.4\n'
    cfg = swath4_case(tmp_path, hull, stl=mm)
    err = one_line_usage_error(*run_cli(capsys, "validate", cfg))
    assert "overall length 87660.5 m is implausible" in err
    assert "hull.units = 'm'; is the file in mm? set hull.units = 'mm'" in err
    # ... and with the unit set, it is SWATH 4 again
    cfg.write_text(SWATH4_TOML.format(hull=hull.replace("draft = 8534.4", "units = 'mm'\ndraft = 8.5344")
                                      .replace("-43830.24", "-43.83024")))
    code, out, err = run_cli(capsys, "validate", cfg)
    assert code == 0, err


def test_monohull_is_rejected_up_front(tmp_path, capsys, no_analysis):
    box = trimesh.creation.box(extents=(40.0, 8.0, 6.0))
    box.apply_translation((0.0, 0.0, 1.0))  # 2 m draft
    path = tmp_path / "barge.stl"
    box.export(path)
    cfg = tmp_path / "barge.toml"
    cfg.write_text(SWATH4_TOML.format(hull='file = "barge.stl"\n'))
    err = one_line_usage_error(*run_cli(capsys, "run", cfg, "--out", tmp_path / "o"))
    assert "a monohull" in err and "twin hulls (SWATH, catamaran) only" in err


def test_twin_false_is_rejected(tmp_path, twin_stl, capsys, no_analysis):
    cfg = make_case(tmp_path, twin_stl)
    cfg.write_text(cfg.read_text().replace("twin = true", "twin = false"))
    err = one_line_usage_error(*run_cli(capsys, "run", cfg, "--out", tmp_path / "o"))
    assert "not a twin hull (hull.twin = false" in err


# ------------------------------------------------------------ point 5: odd STL headers and garbage
def test_ascii_stl_with_a_latin1_header_byte_reads(tmp_path, twin_stl):
    """trimesh decodes such a file with charset_normalizer (a dependency now)."""
    from swath_fe.geometry import Hull

    v, f = PrismaticTwin(n_arc=16).mesh()
    text = trimesh.Trimesh(v, f, process=False).export(file_type="stl_ascii").encode("ascii")
    latin = tmp_path / "latin1.stl"
    latin.write_bytes(text.replace(b"solid", "solid caf\xe9 hull".encode("latin-1"), 1))
    with pytest.raises(UnicodeDecodeError):
        latin.read_bytes().decode("utf-8")
    hull = Hull.from_file(latin)
    ref = Hull.from_mesh(v, f)
    assert hull.faces.shape == ref.faces.shape
    assert hull.hydrostatics().volume == pytest.approx(ref.hydrostatics().volume, rel=1e-6)


def test_binary_garbage_is_told_apart(tmp_path):
    from swath_fe.geometry import Hull

    junk = tmp_path / "junk.stl"
    junk.write_bytes(np.random.default_rng(1).bytes(5000))
    with pytest.raises(ValueError) as info:
        Hull.from_file(junk)
    msg = str(info.value)
    assert "not an STL: no 'solid ... facet' text, and as binary STL its header's" in msg
    assert "but the file has 5000" in msg
    broken = tmp_path / "broken.stl"
    broken.write_bytes(b"solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n")
    with pytest.raises(ValueError, match=r"ASCII STL \('solid \.\.\. facet' found\) that does not parse"):
        Hull.from_file(broken)


# ------------------------------------------------------------ point 8: warnings
def test_warnings_carry_a_prefix_and_one_line(monkeypatch, capsys):
    import logging
    import warnings

    def fake_validate(args):
        logging.getLogger("swath_fe.somewhere").warning("first line\nsecond line")
        warnings.warn("a python warning", UserWarning)
        logging.getLogger("swath_fe.somewhere").info("not shown without --verbose")
        return 0

    monkeypatch.setattr(cli, "cmd_validate", fake_validate)
    code, out, err = run_cli(capsys, "validate", "whatever.toml")
    assert code == 0
    assert err.splitlines() == ["warning: first line second line", "warning: a python warning"]


# ------------------------------------------------------------ point 7: sweeps
SWEEP = """
[sweep]
base = "swath4"
z_g = 0.97536
neutral_axis_height = 6.4008
[sweep.parameters]
separation = [20.0, 26.0]
[sweep.settings]
n_stations = 8
n_panels = 24
n_frequencies = 16
adapt = false
{settings}
[[sweep.sea_states]]
{sea}
"""
PM = 'spectrum = "pierson-moskowitz"\nhs = 4.0'


def sweep_file(tmp_path, *, settings="", sea=PM, name="sweep.toml"):
    p = tmp_path / name
    p.write_text(SWEEP.format(settings=settings, sea=sea), encoding="utf-8")
    return p


@pytest.mark.parametrize(
    "settings, sea, text",
    [
        ("workers = 2", PM, "sweep.settings.workers = 2: each variant runs in one process; give the number of "
                            "parallel variants with `swath-fe sweep --workers N`"),
        ("", PM.replace("n_stations", "x"), None),  # control: valid
        ("n_stations_x = 3", PM, "unknown key sweep.settings.n_stations_x"),
        ("gap_damping = -1.0", PM, "sweep.settings.gap_damping = -1.0: must be >= 0"),
        ("", 'spectrum = "jonswap"\nhs = 4.0', "missing required key sweep.sea_states[0].tp for spectrum 'jonswap'"),
        ("", 'spectrum = "pm"\nhs = 4.0', "sweep.sea_states[0].spectrum = 'pm': must be one of"),
        ("", 'spectrum = "pierson-moskowitz"\nhs = -4.0', "sweep.sea_states[0].hs = -4.0: must be a finite number > 0"),
        ("", 'spectrum = "pierson-moskowitz"\nhs = 4.0\nperiod = 9.0', "unknown key sweep.sea_states[0].period"),
        ("", 'spectrum = "pierson-moskowitz"\nhs = 4.0\ntp = 9.0',
         "sweep.sea_states[0].tp = 9.0 is not allowed for spectrum 'pierson-moskowitz'"),
    ],
    ids=["workers", "valid", "unknown-setting", "gap-damping", "jonswap-no-tp", "spectrum", "hs", "sea-key", "pm-tp"],
)
def test_sweep_files_are_validated_like_configs(tmp_path, settings, sea, text):
    from swath_fe.sweep import load_sweep

    path = sweep_file(tmp_path, settings=settings, sea=sea)
    if text is None:
        assert len(load_sweep(path).variants) == 2
        return
    with pytest.raises(ValueError) as info:
        load_sweep(path)
    assert text in str(info.value) and str(path) in str(info.value)


def test_sweep_n_stations_needs_four(tmp_path):
    from swath_fe.sweep import load_sweep

    path = sweep_file(tmp_path)
    path.write_text(path.read_text().replace("n_stations = 8", "n_stations = 2"))
    with pytest.raises(ValueError, match=r"sweep\.settings\.n_stations = 2: must be >= 4"):
        load_sweep(path)


def test_sweep_hull_variants_are_checked_when_loaded(tmp_path):
    from swath_fe.sweep import load_sweep

    (tmp_path / "s4.stl").write_bytes(SWATH4_STL.read_bytes())
    (tmp_path / "empty.stl").write_bytes(b"")
    base = "[sweep]\nz_g = 1.0\nneutral_axis_height = 6.4\n"
    p = tmp_path / "h.toml"
    p.write_text(base + "[[sweep.hulls]]\nfile = 'empty.stl'\n")
    with pytest.raises(ValueError, match=r"sweep\.hulls\[0\]\.file = 'empty\.stl': the file is empty"):
        load_sweep(p)
    p.write_text(base + "[[sweep.hulls]]\nfile = 's4.stl'\ntranslate = [-43.83024, 0.0, 0.0]\ndraft = 16.0\n")
    with pytest.raises(ValueError, match=r"sweep\.hulls\[0\]\.draft = 16\.0 m puts the waterline above the underside"):
        load_sweep(p)


@pytest.mark.parametrize("opt", ["--workers", "--dask-workers"])
def test_sweep_bad_worker_count_is_a_usage_error(tmp_path, capsys, opt):
    path = sweep_file(tmp_path)
    err = one_line_usage_error(*run_cli(capsys, "sweep", path, "--out", tmp_path / "o", opt, -1))
    assert f"{opt} must be >= 1, got -1" in err


def test_sweep_bad_file_is_a_usage_error(tmp_path, capsys):
    path = sweep_file(tmp_path, settings="workers = 2")
    one_line_usage_error(*run_cli(capsys, "sweep", path, "--out", tmp_path / "o"))


class FakeEvaluate:
    """Stands in for evaluate_variant: fails the variants named in ``fail``,
    and records every call (no hydrodynamics: the cache logic is under test)."""

    def __init__(self, fail=()):
        self.fail = set(fail)
        self.calls = []

    def __call__(self, variant):
        self.calls.append(variant["name"])
        out = {"name": variant["name"], "inputs": variant}
        if variant["name"] in self.fail:
            out["error"] = "ValueError: the transverse metacentric height GM_T = -1 m is not positive"
        else:
            sep = variant["parameters"]["separation"]
            out["results"] = {k: float(sep) for k in ("peak_M", "lambda_peak_M", "peak_V2", "lambda_peak_V2",
                                                       "peak_V3", "lambda_peak_V3", "heave_period", "roll_period",
                                                       "displacement")}
        return out


def test_failed_variants_are_retried_and_shown_as_such(tmp_path, monkeypatch, capsys):
    import swath_fe.sweep as sweep

    path = sweep_file(tmp_path)
    out = tmp_path / "o"
    bad = "swath4_separation=20"
    fake = FakeEvaluate(fail={bad})
    monkeypatch.setattr(sweep, "evaluate_variant", fake)
    code, text, err = run_cli(capsys, "sweep", path, "--out", out, "--workers", 1, "--quiet")
    assert code == 0 and fake.calls == [bad, "swath4_separation=26"]
    assert "failed: ValueError" in text
    # The rerun evaluates the failure again (the cause may be fixed), not the success.
    fake.calls.clear()
    code, text, err = run_cli(capsys, "sweep", path, "--out", out, "--workers", 1, "--quiet")
    assert fake.calls == [bad]
    rows = {line.split()[0]: line for line in text.splitlines() if line.startswith("swath4_")}
    assert "failed (retried): ValueError" in rows[bad] and rows["swath4_separation=26"].endswith("cached")
    # Once fixed, the retry succeeds.
    fake.fail.clear()
    fake.calls.clear()
    code, text, err = run_cli(capsys, "sweep", path, "--out", out, "--workers", 1, "--quiet")
    rows = [line for line in text.splitlines() if line.startswith("swath4_")]
    assert fake.calls == [bad] and len(rows) == 2 and not any("failed" in r for r in rows)
    # --keep-failed shows a cached failure instead of retrying it.
    fake.fail.add("swath4_separation=26")
    for f in (out / "cache").glob("*.json"):
        f.unlink()
    run_cli(capsys, "sweep", path, "--out", out, "--workers", 1, "--quiet")
    fake.calls.clear()
    code, text, err = run_cli(capsys, "sweep", path, "--out", out, "--workers", 1, "--quiet", "--keep-failed")
    assert fake.calls == []
    assert "failed (cached; rerun without --keep-failed to retry)" in text


@pytest.mark.parametrize(
    "damage",
    [
        lambda e: {"name": e["name"], "hash": e["hash"], "inputs": e["inputs"]},  # valid JSON, no results
        lambda e: {**e, "results": {**e["results"], "peak_M": "big"}},
        lambda e: {**e, "inputs": {**e["inputs"], "z_g": 5.0}},
        lambda e: {**e, "hash": "0" * 20},
        lambda e: [1, 2, 3],
    ],
    ids=["no-results", "non-number", "other-inputs", "other-hash", "not-an-object"],
)
def test_wrong_cache_entries_are_recomputed(tmp_path, monkeypatch, caplog, damage):
    import swath_fe.sweep as sweep

    spec = sweep.load_sweep(sweep_file(tmp_path))
    fake = FakeEvaluate()
    monkeypatch.setattr(sweep, "evaluate_variant", fake)
    out = tmp_path / "o"
    first = sweep.run_sweep(spec, out, workers=1)
    key = first[0]["hash"]
    f = out / "cache" / f"{key}.json"
    f.write_text(json.dumps(damage(json.loads(f.read_text()))))
    fake.calls.clear()
    again = sweep.run_sweep(spec, out, workers=1)
    assert fake.calls == [first[0]["name"]]
    assert again[0]["results"] == first[0]["results"] and not again[0].get("cached")
    assert again[1].get("cached")
    assert any("is not a result of variant" in r.getMessage() for r in caplog.records)


# ------------------------------------------------------------ point 6: large targets, same answers
@pytest.fixture(scope="module")
def small_analysis():
    from swath_fe.analysis import AnalysisSettings, analyse
    from swath_fe.geometry import Hull
    from swath_fe.mass import MassConfig

    v, f = PrismaticTwin(n_arc=48).mesh()
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=4, n_panels=40, n_frequencies=4, workers=1, adapt=False)
    return analyse(Hull.from_mesh(v, f, source="prismatic twin"), st, MassConfig(z_g=0.0))


def test_grid_projection_equals_the_search_over_every_panel(small_analysis):
    """The candidate-grid search of the contour projection picks the same panel,
    foot and distance as a search over every panel: points on and near the
    contour, far off it (outside the grid), with and without normals, some
    pointing the wrong way."""
    from swath_fe.loadcases import contour_search, section_data

    fd = section_data.frequency_data(small_analysis, None)
    geom = next(iter(contour_search.section_geometries(fd).values()))
    rng = np.random.default_rng(7)
    for side in geom.sides.values():
        K = side.a.shape[0]
        n = 20000
        k = rng.integers(0, K, n)
        q = side.a[k] + rng.random(n)[:, None] * side.d[k] + rng.normal(0.0, 0.05, (n, 2))
        q[::10] += rng.normal(0.0, 3.0, (q[::10].shape[0], 2))  # inside the hull, in the gap, far away
        nq = side.out[k] + rng.normal(0.0, 0.5, (n, 2))
        nq[::13] *= -1.0
        for normals in (None, nq):
            fast = side._nearest(q, normals, geom.size ** 2)
            # the reference: every panel for every point
            qy, qz = q[:, 0], q[:, 1]
            uy = uz = use = None
            if normals is not None:
                nn = np.hypot(normals[:, 0], normals[:, 1])
                use = nn > 0.3
                inv = np.where(use, 1.0 / np.where(nn > 0, nn, 1.0), 0.0)
                uy, uz = normals[:, 0] * inv, normals[:, 1] * inv
            t, d2, score, _ = side._score(qy, qz, side.a[:, 0], side.a[:, 1], side.d[:, 0], side.d[:, 1], side.L2,
                                          side.out[:, 0], side.out[:, 1], uy, uz, use, geom.size ** 2)
            j = np.argmin(score, axis=1)
            r = np.arange(n)
            np.testing.assert_array_equal(fast[0], j)
            np.testing.assert_array_equal(fast[1], t[r, j])
            np.testing.assert_array_equal(fast[2], d2[r, j])
        assert np.count_nonzero(side._count > 0) > 0  # the grid was used, not only the fallback


def test_a_kept_contour_geometry_projects_like_a_new_one(small_analysis):
    """The contour geometries are kept between the calls inside one load-case
    build (contour_search.geometry_scope; one per panel set, its candidate grid
    filled as points come): asked again there, the same object, and nothing
    kept after the scope; its projections, after other points filled its
    grid, are those of a geometry built new; other panels get their own."""
    from dataclasses import replace

    from swath_fe.loadcases import contour_search, section_data

    fd = section_data.frequency_data(small_analysis, None)
    with contour_search.geometry_scope():
        first = contour_search.section_geometries(fd)
        again = contour_search.section_geometries(fd)
        with contour_search.geometry_scope():  # a nested scope keeps the outer one's
            inner = contour_search.section_geometries(fd)
        assert all(inner[k] is first[k] for k in first)
        kept = contour_search.section_geometries(fd)
    after = contour_search.section_geometries(fd)  # outside every scope: built new, kept by nobody
    assert list(first) == list(again) and all(again[k] is first[k] and kept[k] is first[k] for k in first)
    assert all(after[k] is not first[k] for k in first)
    geom = next(iter(first.values()))
    rng = np.random.default_rng(11)
    side = geom.sides["pos"]
    near = side.a[rng.integers(0, side.a.shape[0], 500)] + rng.normal(0.0, 0.05, (500, 2))
    geom.project(near + rng.normal(0.0, 1.0, near.shape))  # other points first: more of the grid filled
    fresh = contour_search.section_geometry(next(s for s in fd.solutions if id(s) in first).panels)  # no scope: new
    assert fresh is not geom
    for a, b in zip(geom.project(near), fresh.project(near)):
        np.testing.assert_array_equal(a, b)
    sol = fd.solutions[0]
    other = replace(sol.panels, start=sol.panels.start + 1e-3)  # other panels, not the kept ones
    with contour_search.geometry_scope():
        assert contour_search.section_geometry(other) is not contour_search.section_geometry(sol.panels)
        assert contour_search.section_geometry(other) is contour_search.section_geometry(other)


def test_mass_transfer_outside_the_nodes_hull_is_the_least_squares_projection():
    """A point above a box of nodes (a deck mass above a wetted-hull target):
    no non-negative weights keep its first moment; the weights found over the
    hull's vertices put it at its projection on the box top, like the
    non-negative least squares over every node, and a point inside the box is
    reproduced exactly."""
    from scipy.optimize import nnls

    from swath_fe.loadcases.distribution import distribute_lp

    g = np.linspace(0.0, 1.0, 9)
    nodes = np.array([(x, y, z) for x in g for y in g for z in (0.0, 0.25, 0.5)])  # 243 nodes, box 1 x 1 x 0.5
    pts = np.array([[0.3, 0.6, 2.0], [0.55, 0.45, 0.2], [1.5, 0.5, 0.25]])
    W, err = distribute_lp(pts, nodes)
    W = W.toarray()
    np.testing.assert_allclose(W.sum(axis=1), 1.0, atol=1e-12)
    assert np.all(W >= 0)
    moved = W @ nodes
    np.testing.assert_allclose(moved[0], [0.3, 0.6, 0.5], atol=1e-9)  # projection on the top face
    np.testing.assert_allclose(moved[1], pts[1], atol=1e-9)           # inside: exact
    np.testing.assert_allclose(moved[2], [1.0, 0.5, 0.25], atol=1e-9)  # projection on the side face
    np.testing.assert_allclose(err, [1.5, 0.0, 0.5], atol=1e-9)
    # the least squares over every node reach the same first moment
    for i in (0, 2):
        d = nodes - pts[i]
        s = 1e3 * max(1.0, float(np.max(np.abs(d))))
        w, _ = nnls(np.vstack([s * np.ones(len(nodes)), d.T]), np.array([s, 0.0, 0.0, 0.0]))
        np.testing.assert_allclose((w / w.sum()) @ nodes, moved[i], atol=1e-6)
