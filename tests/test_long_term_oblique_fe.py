"""The equivalent design wave of a long-term value at an oblique heading, in CalculiX (issue 23).

The pitch connecting moment Mpitch of SWATH 4 peaks in quartering seas (a
near fore-aft symmetric hull has almost none in beam seas), so its
long-term equivalent design wave is an oblique wave: the regular wave at the
heading and frequency where |H| of Mpitch peaks, amplitude = the 1e-8
value / |H| there (:func:`swath_fe.loadcases.long_term_design_wave` with
``heading='peak'``).  Its load cases are mapped onto the bundled whole-ship
FE model at that heading, balanced, written as a CalculiX deck and solved.

``[load_cases] level = "long_term"`` of the pipeline makes the design wave of
beam seas only (``long_term_design_wave`` without a heading), and
``[[load_cases.design_waves]]`` entries take a number as their level, not
"long_term"; so this test builds the cases through the library, with the
config's climate, target mesh and exporter options.

The same run at the analysis' default settings (40 stations, the adaptive grid,
seven headings 0-180 deg) is the one reported in docs/guide/long_term.md.
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
MID = "crossdeck_midpoint"


def long_term_config(tmp: Path, headings, *, phase_step_deg: float = 180.0) -> Path:
    """examples/swath4.toml on its FE model with ``headings``, the SYNTHETIC illustrative scatter as
    its ``[long_term]`` climate (every computed heading, uniform weights), no 3D check and the CalculiX
    deck only; written to ``tmp`` beside links to the bundled files."""
    for f in ("swath4.stl", "swath4_fe.inp", "illustrative_scatter.csv"):
        if not (tmp / f).exists():
            (tmp / f).symlink_to(EXAMPLES / f)
    text = (EXAMPLES / "swath4.toml").read_text()
    text = text.replace('target_mesh = "swath4_fe.inp"\n',
                        f'target_mesh = "swath4_fe.inp"\nphase_step_deg = {phase_step_deg:g}\nlevel = "long_term"\n')
    text = text.replace("[hydro]\n", "[frequencies]\nheadings = [" + ", ".join(f"{h:.1f}" for h in headings)
                        + "]\n\n[hydro]\n")
    text = text.replace("compare = true", "compare = false")
    text = text.replace('formats = ["hdf5", "meshio", "calculix", "nastran"]', 'formats = ["calculix"]')
    text = text[:text.index("[output.nastran]")]
    text += '\n[long_term]\nscatter = "illustrative_scatter.csv"\n'
    path = tmp / "swath4_long_term.toml"
    path.write_text(text)
    return path


def oblique_long_term_cases(a, cfg, lt, out: Path, *, component: str = "Mpitch", step_deg: float = 180.0):
    """The equivalent design wave of ``component`` at the midpoint at its peak heading, its phase set,
    mapped at that heading onto the config's target mesh and written as a CalculiX deck in ``out``.

    Returns (design WaveCase, steep-wave warnings, case names, deck path, the case set)."""
    from swath_fe.config import export_basename, exporter_options
    from swath_fe.exporters import export
    from swath_fe.loadcases import SteepWaveWarning, build_load_cases, long_term_design_wave, phase_set
    from swath_fe.loadcases.design_sets import default_prefix
    from swath_fe.pipeline import read_load_case_target

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SteepWaveWarning)
        dw = long_term_design_wave(a, lt, cut=MID, component=component, heading="peak")
    steep = [str(w.message) for w in caught if issubclass(w.category, SteepWaveWarning)]
    b = float(dw.definition["heading_deg"])
    prefix = default_prefix(MID, component, b)
    dw = type(dw)(f"design_{prefix}", dw.omega, dw.amplitude, dw.phase_deg, dw.definition)
    cases = [dw] + phase_set(omega=dw.omega, amplitude=dw.amplitude, step_deg=step_deg, g=a.settings.g,
                             name=prefix, heading=b)
    lc = cfg.data["load_cases"]
    case_set = build_load_cases(a, read_load_case_target(cfg), cases, heading=b, masses=lc.get("masses", "hydro"),
                                balance=bool(lc.get("balance", True)))
    report = export(case_set, out, formats=["calculix"], basename=export_basename(cfg), options=exporter_options(cfg))
    return dw, steep, [c.name for c in cases], out / f"{export_basename(cfg)}.inp", case_set, report


def ccx_residuals(ccx: str, deck: Path, names) -> list[tuple[str, float, float]]:
    """Per ccx step: (case, |P| N, |R + F| / |P|), R the support reactions, F the net load the deck's
    own cards state (tests/deck_check.py), P the pressure resultant."""
    from deck_check import ccx_step_reactions

    pairs = ccx_step_reactions(ccx, deck)
    assert len(pairs) == len(names)
    out = []
    for name, (s, R) in zip(names, pairs):
        P = float(np.linalg.norm(s.pressure_force))
        out.append((name, P, float(np.linalg.norm(R + s.force)) / P))
    return out


@pytest.mark.slow
def test_long_term_pitch_connecting_moment_wave_at_its_peak_heading_balances_in_ccx(tmp_path):
    """Reduced grid: 12 stations, 30 panels, headings 45, 90 and 135 deg, 5 frequencies over
    0.6 .. 1.4 rad/s (|Mpitch| peaks at 45 deg, 1.00 rad/s on this grid, as in
    tests/test_loadcases_headings.py), the illustrative scatter's 181 cells over the three headings.
    Checks: the design wave is at 45 or 135 deg, not beam seas; its amplitude is the 1e-8 value
    divided by |H| of Mpitch solved exactly at its frequency and heading (to 1e-9); its steepness is
    2 A / lambda with the deep-water wavelength (to 1e-12) and the 1/7 flag agrees with it; the
    manifest records level_source 'long_term' and the heading; per ccx step |R + F| / |P| < 1e-6.
    Measured: 45 deg, 1.00 rad/s, A 3.93 m, steepness 0.127; ccx 7.1e-9, 1.4e-8, 1.4e-8.  About 40 s."""
    from conftest import ccx_or_skip
    from swath_fe.analysis import analyse
    from swath_fe.config import load_config
    from swath_fe.loadcases.cases import STEEPNESS_LIMIT, response_at
    from swath_fe.pipeline import long_term_stage

    ccx = ccx_or_skip()
    cfg = load_config(long_term_config(tmp_path, (45.0, 90.0, 135.0)))
    st = cfg.settings(n_stations=12, n_panels=30, omega=np.linspace(0.6, 1.4, 5), adapt=False, workers=1)
    a = analyse(cfg.hull(), st, cfg.mass(), source=str(cfg.path))
    lt = long_term_stage(a, cfg)
    value = lt.value_of(f"{MID}.Mpitch")
    dw, steep, names, deck, case_set, report = oblique_long_term_cases(a, cfg, lt, tmp_path / "lc")
    d = dw.definition
    b = d["heading_deg"]
    H = abs(complex(response_at(a, [dw.omega], cut=MID, component="Mpitch", heading=b)[0]))
    lam = 2 * math.pi * a.settings.g / dw.omega ** 2
    print(f"reduced grid: Mpitch at 1e-8 = {value:.4g} N m (heading shares "
          f"{lt.to_dict()['responses'][f'{MID}.Mpitch']['heading_shares']}); equivalent wave at {b:g} deg, "
          f"omega {dw.omega:.4g} rad/s, wavelength {lam:.4g} m, |H| {H:.4g} N m/m, amplitude {dw.amplitude:.4g} m, "
          f"steepness {d['steepness']:.4f} (limit {STEEPNESS_LIMIT:.4f}), warned: {bool(steep)}")
    assert b in (45.0, 135.0)
    assert d["level_source"] == "long_term" and d["long_term"]["value"] == pytest.approx(value, rel=1e-12)
    assert dw.amplitude == pytest.approx(value / H, rel=1e-9)
    assert d["steepness"] == pytest.approx(2 * dw.amplitude / lam, rel=1e-12)
    assert d["steeper_than_limit"] == (d["steepness"] > STEEPNESS_LIMIT) == bool(steep)
    man = json.loads(Path(report.manifest).read_text())
    got = {c["name"]: c["definition"] for c in man["cases"]}
    assert list(got) == names
    assert got[dw.name]["level_source"] == "long_term" and all(v["heading_deg"] == b for v in got.values())
    assert f"** step 1: case {dw.name}, heading {b:g} deg" in deck.read_text()
    worst = 0.0
    for name, P, err in ccx_residuals(ccx, deck, names):
        print(f"ccx step {name:22s} heading {b:4.0f} |P| {P:.4g} N  |R + F|/|P| {err:.2e}")
        worst = max(worst, err)
    for c in case_set.cases:  # the balance itself, before ccx
        assert c.definition["balance"]["applied"] and c.equilibrium.to_dict()["relative_residual"] < 1e-12
    assert worst < 1e-6
