"""Every bundled example config runs end to end, and its peaks are broad maxima (issue 25).

Each run config in examples/*.toml goes through :func:`swath_fe.pipeline.run`
(analysis, statistics, design wave and load cases, report, results file) on a
reduced grid: 16 stations, 24 panels per demihull, 30 base frequencies, the
adaptive grid on (the gap resonances, their bands along the hull and the
refinement are the point), and a config's 3D modelling-error check on 600
panels at 4 frequencies.  Then, for every reported load peak:

* it does not lie in a gap-resonance band or a resonance's neighbourhood
  (:meth:`swath_fe.analysis.Analysis.gap_spike_mask`);
* it is a broad maximum: every grid value within +-1 % in omega of it is at
  least half of it.  A gap spike (Q >= 1e3, half-power width <= 0.1 % of
  omega) falls to below 5 % there; the broad peaks (the diffraction peak,
  the roll resonance at Q ~ 30-40) stay above 0.85.

A peak within 3 % of the grid's highest frequency (lambda / B_m ~ 0.4) is
not judged broad or narrow: on the reduced grid the catamaran's V3 rises to
0.41 there, the flank of something beyond the grid (not found by the
resonance search, which covers the grid only); the midpoint M is never one.

SWATH CVA's M peak lies at 3-4 overall beams (its own plot shows the broad
peak at about 3.2; before the bands, a spike of another station's gap
resonance at lambda / B_m = 0.80 was the peak and made the run fail with a
math domain error).  examples/swath4_sweep.toml is a sweep spec, not a run
config: its baseline variant is SWATH 4 itself, covered by swath4.toml here
and by tests/test_example_sweep.py.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from swath_fe.config import load_config
from swath_fe.pipeline import run

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RUN_CONFIGS = sorted(p for p in EXAMPLES.glob("*.toml") if "[hull]" in p.read_text())
#: the reduced grid, written into a copy of each config (the run's own keys)
REDUCED_STATIONS = "[stations]\nn = 16\nn_panels = 24\nrichardson = false\n"
REDUCED_FREQUENCIES = "\n[frequencies]\nn = 30\n"
#: the 3D modelling-error check of the configs that ask for one, on a coarse panel mesh and four
#: frequencies (its accuracy is tests/test_modelling_error.py's and the README's; here it must run)
REDUCED_3D = "[hydro]\npanels = 600\n"
REDUCED_3D_FREQUENCIES = "n_frequencies = 4\n"
#: section-solve processes: one.  On these reduced grids a pool's start-up (spawned processes that
#: import the package) costs more than it saves: the module took 62 s wall and 63 s CPU in one
#: process against 80 s and 106 s with two workers, alone on the 2-core machine
WORKERS = 1


def _reduced_config(src: Path, tmp: Path) -> Path:
    """A copy of ``src`` beside links to every bundled file, on the reduced grid."""
    for f in EXAMPLES.iterdir():
        if f.is_file() and not (tmp / f.name).exists():
            (tmp / f.name).symlink_to(f)
    text = src.read_text()
    assert "[stations]\nn = 40\n" in text, src
    dst = tmp / ("reduced_" + src.name)
    text = text.replace("[stations]\nn = 40\n", REDUCED_STATIONS)
    if "\n[frequencies]\n" in text:  # a config with its own [frequencies] (headings): the reduced n in it
        text = text.replace("\n[frequencies]\n", REDUCED_FREQUENCIES + "\n", 1)
    else:
        text += REDUCED_FREQUENCIES
    if "\n[hydro]\n" in text:
        assert "\npanels =" not in text, src
        text = text.replace("[hydro]\n", REDUCED_3D, 1)
        text = re.sub(r"(?m)^n_frequencies = \d+\n", REDUCED_3D_FREQUENCIES, text)
    dst.write_text(text)
    return dst


def test_the_oblique_example_is_swath4_plus_headings_and_design_waves():
    """examples/swath4_oblique.toml is examples/swath4.toml (written by the generator) with the
    headings and the design waves of the cross structure added, and nothing else changed."""
    import tomllib

    base = tomllib.loads((EXAMPLES / "swath4.toml").read_text())
    obl = tomllib.loads((EXAMPLES / "swath4_oblique.toml").read_text())
    assert obl["frequencies"] == {"headings": [0.0, 45.0, 90.0, 135.0, 180.0]}
    waves = obl["load_cases"].pop("design_waves")
    assert [w["response"] for w in waves] == [["crossdeck_midpoint", c] for c in ("M", "Mpitch", "Myaw")]
    del obl["frequencies"]
    assert obl == base


def test_every_toml_is_covered():
    names = {p.name for p in EXAMPLES.glob("*.toml")}
    assert {p.name for p in RUN_CONFIGS} == names - {"swath4_sweep.toml"}
    assert len(RUN_CONFIGS) >= 4


@pytest.fixture(scope="module", params=[p.name for p in RUN_CONFIGS])
def example_run(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(Path(request.param).stem)
    cfg = load_config(_reduced_config(EXAMPLES / request.param, out))
    return request.param, run(cfg, out / "run", overrides={"workers": WORKERS})


def test_example_runs_and_its_peaks_are_broad_maxima(example_run):
    name, res = example_run
    a, doc = res.analysis, res.summary
    assert (res.out_dir / "summary.json").exists() and (res.out_dir / "report.html").exists()
    w = a.omega
    spikes = a.gap_spike_mask()
    edge_peaks = []
    for loc, comps in doc["loads"].items():
        for comp, d in comps.items():
            k = int(np.argmin(np.abs(w - d["omega_peak"])))
            assert w[k] == pytest.approx(d["omega_peak"], rel=1e-12)
            assert not spikes[k], (name, loc, comp, d["lambda_over_bm_peak"])
            mag = np.abs(a.loads.total(loc, comp))
            if w[k] > 0.97 * w.max():
                # at the grid's short-wave end (lambda / B_m ~ 0.4): the flank
                # of something beyond the grid (the catamaran's V3, 0.41 on
                # the reduced grid), not judged here; see the module docstring
                edge_peaks.append((name, loc, comp))
                continue
            near = np.abs(w / w[k] - 1.0) <= 0.01
            assert np.all(mag[near] >= 0.5 * mag[k]), (name, loc, comp, d["lambda_over_bm_peak"])
    # the design wave's frequency is off the gap spikes too
    from swath_fe.loadcases import design_wave

    dw = design_wave(a, level=1.0)  # the peak search and the exact re-solve there (Analysis.at)
    assert not a.gap_spike_mask(np.array([dw.omega]))[0], (name, dw.omega)
    assert abs(dw.omega / doc["loads"]["crossdeck_midpoint"]["M"]["omega_peak"] - 1.0) < 0.05, name
    # every motion pole once
    keys = [(r.model, round(r.pole.real, 8)) for r in a.motion_resonances]
    assert len(keys) == len(set(keys)), (name, a.motion_resonances)
    # the midpoint M (the design response) is never an edge peak
    assert (name, "crossdeck_midpoint", "M") not in edge_peaks
    if name == "swath_cva.toml":
        lam = doc["loads"]["crossdeck_midpoint"]["M"]["lambda_over_bm_peak"]
        assert 3.0 <= lam <= 4.0, lam
    if name == "catamaran.toml":
        # coupled and uncoupled heave agree once the crossing through M + A = 0 is skipped
        nat, cnat = a.motions.natural_periods, a.motions.coupled_natural_periods
        assert nat["heave"] == pytest.approx(cnat["heave"], rel=0.02)
