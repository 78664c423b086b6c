"""The swath-fe command line (swath_fe.cli), on a small synthetic twin hull."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest

from helpers_cases import make_case as shared_make_case, run_cli
from swath_fe import __version__, cli

ROOT = Path(__file__).resolve().parent.parent
# run configs (sweep files, whose only table is [sweep], are checked in test_example_sweep.py)
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.toml") if "[hull]" in p.read_text())
SUMMARY_SCHEMA = json.loads((ROOT / "schemas" / "summary.schema.json").read_text())

# The shared fast case (helpers_cases: 8 identical stations, 30 panels, 10
# frequencies, no adaptation; about a second) plus a second sea state and a reference.
CLI_EXTRA = """
[[sea_states]]
spectrum = "jonswap"
hs = 4.0
tp = 9.0
duration_hours = 1.0

[reference]
name = "prismatic twin"
"""


def make_case(tmp_path: Path, twin_stl: Path, *, z_g: float = 0.0, extra: str = "") -> Path:
    return shared_make_case(tmp_path, twin_stl, z_g=z_g, extra=CLI_EXTRA + extra)


# ---------------------------------------------------------------- run
def test_run_writes_a_schema_valid_summary(tmp_path, twin_stl, capsys):
    cfg = make_case(tmp_path, twin_stl)
    out_dir = tmp_path / "out"
    code, out, err = run_cli(capsys, "run", cfg, "--out", out_dir, "--workers", 1)
    assert code == 0, err
    doc = json.loads((out_dir / "summary.json").read_text())
    jsonschema.Draft202012Validator(SUMMARY_SCHEMA).validate(doc)
    # atomic: no temporary left behind, and no exports the run did not make
    assert sorted(p.name for p in out_dir.iterdir()) == ["hydrodynamics.nc", "loadcases", "report.html", "results.h5", "summary.json"]
    lc = sorted(p.name for p in (out_dir / "loadcases").iterdir())
    assert "manifest.json" in lc and len(lc) >= 2  # the exports and their manifest, nothing else
    doc_lc = json.loads((out_dir / "summary.json").read_text())
    assert doc_lc["load_cases"]["computed"] is True
    res = doc_lc["equilibrium_residuals"]
    assert res and all(r["relative_residual"] < 0.05 for r in res)
    html = (out_dir / "report.html").read_text()
    assert html.count("data:image/png;base64,") >= 4 and "src='http" not in html  # self-contained

    assert doc["software"] == {"name": "swath-fe", "version": __version__}
    assert doc["inputs"]["config"] == "../twin.toml"  # relative to the summary (issue 26: no absolute paths)
    assert len(doc["inputs"]["config_sha256"]) == 64
    assert doc["inputs"]["overrides"] == {"workers": 1}
    assert doc["inputs"]["reference"] == {"name": "prismatic twin"}
    names = [s["name"] for s in doc["sea_states"]]
    assert names == ["PM Hs=3 m", "JONSWAP Hs=4 m Tp=9 s gamma=3.3"]
    for loc in ("crossdeck_midpoint", "crossdeck_strut_junction", "strut_waterline"):
        for comp in ("V2", "V3", "M"):
            d = doc["loads"][loc][comp]
            assert d["peak"] > 0
            assert d["omega_peak"] > 0 and d["lambda_over_bm_peak"] > 0
            assert [s["sea_state"] for s in d["statistics"]] == names
            for s in d["statistics"]:
                # 2 sqrt(m0) in Hs = 3-4 m waves stays below 2 * Hs/2 * peak |H|
                assert 0 < s["significant_amplitude"] < 2 * 4.0 * d["peak"]
                assert s["mpm"] > s["significant_amplitude"] / 2
    assert doc["natural_periods"]["heave"] > 0 and doc["natural_periods"]["roll"] > 0
    assert doc["frequencies"] == {**doc["frequencies"], "n": 10, "adapted": False}
    assert doc["resonances"] == []  # no adaptation, no resonance search
    assert len(doc["equilibrium_residuals"]) == 13  # the design case and its 12 phases
    assert doc["load_cases"] == {"computed": True, "formats": ["hdf5"], "manifest": "loadcases/manifest.json"}
    # The manifest's content: every file of loadcases/ listed with its size
    # and sha256, every case with its definition and equilibrium residuals,
    # the same residuals as the summary's.
    import hashlib

    import numpy as np

    man = json.loads((out_dir / "loadcases" / "manifest.json").read_text())
    jsonschema.validate(man, json.loads((ROOT / "schemas" / "manifest.schema.json").read_text()))
    files = [f for e in man["exports"] for f in e["files"]]
    assert {f["path"] for f in files} | {"manifest.json"} == set(lc)
    for f in files:
        data = (out_dir / "loadcases" / f["path"]).read_bytes()
        assert f["bytes"] == len(data) and f["sha256"] == hashlib.sha256(data).hexdigest(), f["path"]
    assert man["failures"] == []
    assert [c["name"] for c in man["cases"]] == [r["case"] for r in res]
    for c, r in zip(man["cases"], res):
        eq = c["equilibrium"]
        assert c["definition"]["type"] in {"design_wave", "regular_wave"}
        assert eq == {k: v for k, v in r.items() if k not in ("case", "balanced", "pre_balance")}
        # the pre-balance quality figure: in the summary and in the case's definition
        assert r["pre_balance"] == c["definition"]["balance"]["pre_balance"]
        assert r["balanced"] is c["definition"]["balance"]["applied"] is True
        assert np.allclose(eq["residual_force"], np.add(eq["pressure_force"], eq["nodal_force"]), rtol=1e-12,
                           atol=1e-12 * eq["load_scale"])
        assert eq["relative_residual"] == pytest.approx(np.linalg.norm(eq["residual_force"]) / eq["load_scale"])

    # The summary table on stdout, the progress bar on stderr.
    assert "crossdeck_midpoint" in out and "sig.amp PM Hs=3 m" in out and "natural periods (uncoupled): heave" in out and "natural periods (coupled roots): heave" in out
    assert "load cases" in out
    assert str(out_dir / "summary.json") in out
    assert "stations x frequencies" in err


def test_run_peak_matches_the_library(tmp_path, twin_stl, capsys):
    import numpy as np

    from swath_fe.analysis import analyse
    from swath_fe.config import load_config

    cfg_path = make_case(tmp_path, twin_stl)
    code, _, err = run_cli(capsys, "run", cfg_path, "--out", tmp_path / "o", "--workers", 1, "--quiet", "--no-adapt")
    assert code == 0, err
    # --quiet: no progress bar; only one-line warnings, if any
    assert all(line.startswith("warning: ") for line in err.splitlines()), err
    doc = json.loads((tmp_path / "o" / "summary.json").read_text())
    cfg = load_config(cfg_path)
    a = analyse(cfg.hull(), cfg.settings(workers=1), cfg.mass())
    from swath_fe.curphey_lee_scales import diffraction_peak

    H = a.loads.total("crossdeck_midpoint", "M")
    # the summary's peak skips gap-resonance spikes (known resonances and
    # isolated samples over 1.5 x the running median), as the figures do
    k = diffraction_peak(a.omega, H, a.resonances, 5.0, 0.03)
    d = doc["loads"]["crossdeck_midpoint"]["M"]
    assert d["peak"] == pytest.approx(abs(H[k]), rel=1e-12)
    assert d["omega_peak"] == pytest.approx(a.omega[k], rel=1e-12)
    assert d["lambda_over_bm_peak"] == pytest.approx(a.lambda_over_bm[k], rel=1e-12)
    assert doc["natural_periods"]["heave"] == pytest.approx(a.motions.natural_periods["heave"])


def test_run_adapted_reports_resonances(tmp_path, twin_stl, capsys):
    cfg = make_case(tmp_path, twin_stl, extra="")
    cfg.write_text(cfg.read_text().replace("adapt = false", "adapt = true"))
    code, out, err = run_cli(capsys, "run", cfg, "--out", tmp_path / "o", "--workers", 1, "--quiet")
    assert code == 0, err
    doc = json.loads((tmp_path / "o" / "summary.json").read_text())
    jsonschema.Draft202012Validator(SUMMARY_SCHEMA).validate(doc)
    assert doc["frequencies"]["adapted"] and doc["frequencies"]["n"] > 10
    assert doc["resonances"], "the prismatic twin has gap resonances in 2 < lambda/B_m < 100"
    for r in doc["resonances"]:
        assert r["wavelength"] == pytest.approx(2 * 3.141592653589793 * 9.81 / r["omega"] ** 2)
        assert r["symmetry"] in ("even", "odd")
    assert "gap resonances: omega" in out
    assert doc["failures"] == []


def test_run_unstable_hull_is_a_runtime_error(tmp_path, twin_stl, capsys):
    cfg = make_case(tmp_path, twin_stl, z_g=8.0)  # CG far above the metacentre
    code, out, err = run_cli(capsys, "run", cfg, "--out", tmp_path / "o", "--workers", 1, "--quiet")
    # an input error since issue 26: found before the analysis, as validate finds it
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("swath-fe: error: ")
    assert "GM_T" in err and "mass.z_g = 8" in err
    assert not (tmp_path / "o" / "summary.json").exists()


def test_verbose_reraises(tmp_path, twin_stl):
    cfg = make_case(tmp_path, twin_stl, z_g=8.0)
    with pytest.raises((ValueError, cli.UsageError), match="GM_T"):
        cli.main(["run", str(cfg), "--out", str(tmp_path / "o"), "--workers", "1", "--quiet", "--verbose"])


def test_bad_workers_is_usage_error(tmp_path, twin_stl, capsys):
    cfg = make_case(tmp_path, twin_stl)
    code, _, err = run_cli(capsys, "run", cfg, "--workers", 0)
    assert code == 2 and "--workers must be >= 1" in err


# ---------------------------------------------------------------- validate
@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_validate_examples(path, capsys):
    code, out, err = run_cli(capsys, "validate", path)
    assert code == 0, err
    assert out == f"{path.resolve()}: OK\n"


def test_validate_error_is_one_line(tmp_path, twin_stl, capsys):
    cfg = make_case(tmp_path, twin_stl, extra="[environment]\nrho = -5.0\n")
    code, out, err = run_cli(capsys, "validate", cfg)
    assert code == 2 and out == ""
    assert err == f"swath-fe: error: {cfg.resolve()}: environment.rho = -5.0: must be > 0\n"


def test_validate_missing_hull(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text('[hull]\nfile = "gone.stl"\n[mass]\nz_g = 0.0\n[crossdeck]\nneutral_axis_height = 1.0\n')
    code, _, err = run_cli(capsys, "validate", cfg)
    assert code == 2 and "hull.file = 'gone.stl': no such file" in err and str(tmp_path / "gone.stl") in err


def test_subprocess_exit_status_and_one_line_error(tmp_path, twin_stl):
    cfg = make_case(tmp_path, twin_stl, extra="[output]\nformat = 'hdf5'\n")
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    proc = subprocess.run([sys.executable, "-m", "swath_fe.cli", "validate", str(cfg)], capture_output=True,
                          text=True, env=env, timeout=60)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("swath-fe: error: ")
    assert "unknown key output.format = 'hdf5' (did you mean output.formats?)" in lines[0]
    proc = subprocess.run([sys.executable, "-m", "swath_fe.cli", "--verbose", "validate", str(cfg)],
                          capture_output=True, text=True, env=env, timeout=60)
    assert proc.returncode != 0 and "Traceback" in proc.stderr


# ---------------------------------------------------------------- usage
@pytest.mark.parametrize("argv, text", [([], "required: COMMAND"), (["frob"], "invalid choice: 'frob'"),
                                        (["run"], "run: the following arguments are required: CONFIG"),
                                        (["sections", "x.stl", "--n", "many"], "invalid int value")])
def test_usage_errors(capsys, argv, text):
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and out == ""
    assert err.startswith("swath-fe: error: ") and err.count("\n") == 1 and text in err


def test_help_lists_the_subcommands(capsys):
    code, out, _ = run_cli(capsys, "--help")
    assert code == 0
    for name in ("run", "validate", "sections", "plugins"):
        assert name in out
    assert "sweep" in out


# ---------------------------------------------------------------- plugins, sections
def test_plugins_lists_the_first_party_exporters(capsys):
    code, out, _ = run_cli(capsys, "plugins")
    assert code == 0
    names = {line.split()[0] for line in out.splitlines()}
    assert {"hdf5", "meshio", "calculix", "nastran"} <= names
    assert ".inp" in out and ".bdf" in out


def test_sections_writes_a_png(tmp_path, twin_stl, capsys):
    png = tmp_path / "fig" / "sections.png"
    code, out, err = run_cli(capsys, "sections", twin_stl, "--n", 6, "--out", png, "--translate", 1.0, 0, 0)
    assert code == 0, err
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    rows = [line for line in out.splitlines() if "surface-piercing" in line]
    assert len(rows) == 6
    assert list(png.parent.iterdir()) == [png]


def test_sections_missing_file(tmp_path, capsys):
    code, _, err = run_cli(capsys, "sections", tmp_path / "none.stl")
    assert code == 2 and "none.stl" in err and "no such file" in err
