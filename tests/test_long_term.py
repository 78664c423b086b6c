"""Long-term statistics over a scatter diagram (swath_fe.statistics.long_term_statistics).

References of the figures checked here:

* one cell: the short-term Rayleigh law of the peaks, P(peak > x) =
  exp(-x^2 / (2 m0)) (Longuet-Higgins 1952), with m0 from
  :func:`swath_fe.statistics.response_moments` (the project's short-term
  quadrature, an independent code path from the long-term node set);
* Weibull closed form: with sigma = k Hs and one zero-crossing rate for every
  cell, Q(x) = int f_W(h) exp(-x^2 / (2 k^2 h^2)) dh, integrated here by
  scipy.integrate.quad over the continuous 2-parameter Weibull density;
* convergence: in the Hs bin width (toward that integral), in the Tz bin
  width and in the frequency grid (toward the finest value);
* a run: summary, results.h5, report; the equivalent design wave's amplitude
  is the long-term value over |H| at the peak (the analysis' exact answer
  there), and its load cases balance in CalculiX: the support reactions are
  minus the deck's own net load within 1e-6 of the pressure resultant (read
  independently by tests/deck_check.py);
* the class rule: DNV HSLC (Jan 2011) Pt.3 Ch.1 Sec.3 B203, S = Delta a_cg / q.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate, optimize

from helpers_cases import MINIMAL_TOML
from swath_fe.statistics import Bretschneider, WaveClimate, response_moments
from swath_fe.statistics.long_term_statistics import (
    SECONDS_PER_YEAR,
    long_term_from_moments,
    long_term_from_transfer,
    read_scatter_csv,
    spectral_moments,
)


def oscillator(omega, w0=0.9, zeta=0.08, gain=2.0e6):
    """A damped single-degree transfer function (N per m), peak near w0."""
    r = np.asarray(omega) / w0
    return gain / (1 - r**2 - 2j * zeta * r)


OMEGA = np.linspace(0.15, 3.0, 120)


def test_one_cell_reproduces_the_short_term_rayleigh_statistics():
    hs, tz = 4.0, 8.0
    clim = WaveClimate(hs=[hs], periods=[tz], counts=[[1.0]], headings=[90.0])
    H = oscillator(OMEGA)
    res = long_term_from_transfer(OMEGA, H[None, None, :], ["x"], ["N"], clim)
    m0_ref, m2_ref = response_moments(OMEGA, H, Bretschneider.from_tz(hs, tz), orders=(0, 2))
    m0 = float(res.m0[0, 0, 0, 0])
    print(f"one cell: m0 {m0:.9e} vs short-term {m0_ref:.9e} (rel {m0 / m0_ref - 1:.2e})")
    assert m0 == pytest.approx(m0_ref, rel=1e-6)
    # Rayleigh: the exceedance curve is exp(-x^2 / 2 m0) and the 1e-8 value sqrt(2 m0 ln 1e8)
    assert np.allclose(res.q[0], np.exp(-res.x[0] ** 2 / (2 * m0)), rtol=1e-10, atol=0)
    assert res.value[0] == pytest.approx(math.sqrt(2 * m0 * math.log(1e8)), rel=1e-10)
    assert res.mean_rate[0] == pytest.approx(math.sqrt(m2_ref / m0_ref) / (2 * math.pi), rel=1e-6)
    assert float(res.contribution.sum()) == pytest.approx(1.0)
    # an exposure of one year: N = T / Tz_response cycles, the value is the Rayleigh one at 1 / N
    res_y = long_term_from_transfer(OMEGA, H[None, None, :], ["x"], ["N"],
                                    WaveClimate(hs=[hs], periods=[tz], counts=[[1.0]], years=1.0))
    n = SECONDS_PER_YEAR * res_y.mean_rate[0]
    assert res_y.probability[0] == pytest.approx(1 / n)
    assert res_y.value[0] == pytest.approx(math.sqrt(2 * m0 * math.log(n)), rel=1e-9)


def _weibull_q(x, k, lam, shape):
    f = lambda h: (shape / lam) * (h / lam) ** (shape - 1) * math.exp(-((h / lam) ** shape)) \
        * math.exp(-x * x / (2 * k * k * h * h))  # noqa: E731
    return integrate.quad(f, 0, 60 * lam, limit=400, epsabs=0, epsrel=1e-12, points=[lam, 3 * lam])[0]


def _weibull_bins(width, lam, shape, hmax=45.0):
    edges = np.arange(0.0, hmax + width / 2, width)
    cdf = 1 - np.exp(-((edges / lam) ** shape))
    return 0.5 * (edges[1:] + edges[:-1]), np.diff(cdf)


@pytest.mark.parametrize("target", [1e-4, 1e-8])
def test_weibull_hs_closed_form_within_one_percent(target):
    # sigma = k Hs (k = 1/4: the wave elevation itself) and a common rate nu:
    # then Q(x) is the Weibull mixture of Rayleigh laws, integrated by quad
    k, lam, shape = 0.25, 2.5, 1.3
    exact = optimize.brentq(lambda x: math.log(_weibull_q(x, k, lam, shape)) - math.log(target), 1e-3, 60.0,
                            xtol=1e-12)
    errors = []
    for width in (1.0, 0.5, 0.25, 0.1, 0.05):
        hs, p = _weibull_bins(width, lam, shape)
        m0 = ((k * hs) ** 2)[None, :]
        d = long_term_from_moments(m0, m0 * 0.7 ** 2, p / p.sum(), probability=target)
        errors.append(abs(d["value"][0] / exact - 1))
    print(f"Weibull mixture at {target:g}: exact {exact:.6g}; bin widths 1, 0.5, 0.25, 0.1, 0.05 m -> "
          f"relative errors {', '.join(f'{e:.2e}' for e in errors)}")
    assert errors[-1] < 0.01 and errors[-2] < 0.01
    assert all(b < a for a, b in zip(errors, errors[1:]))  # converges with the bin width


def test_weibull_closed_form_through_the_spectral_path():
    # the same closed form with the moments from spectral_moments: |H| = 1
    # (the response is the wave elevation, m0 = Hs^2 / 16) on a wide grid, one Tz class
    k, lam, shape = 0.25, 2.5, 1.3
    hs, p = _weibull_bins(0.1, lam, shape, hmax=35.0)
    om = np.linspace(0.05, 40.0, 800)
    clim = WaveClimate(hs=hs, periods=[8.0], counts=p[:, None])
    res = long_term_from_transfer(om, np.ones((1, 1, om.size)), ["eta"], ["m"], clim)
    exact = optimize.brentq(lambda x: math.log(_weibull_q(x, k, lam, shape)) - math.log(1e-8), 1e-3, 60.0,
                            xtol=1e-12)
    print(f"spectral path: {res.value[0]:.6g} m vs closed form {exact:.6g} m "
          f"(rel {res.value[0] / exact - 1:.2e}); energy outside at most {np.nanmax(res.energy_outside):.2e}")
    assert res.value[0] == pytest.approx(exact, rel=0.01)


def test_convergence_in_the_frequency_grid_and_the_energy_outside_is_reported():
    rng = np.random.default_rng(3)
    hs = np.arange(0.5, 12.0, 1.0)
    tz = np.arange(4.5, 14.0, 1.0)
    counts = rng.uniform(1, 100, (hs.size, tz.size)) * np.exp(-hs[:, None] / 2.5)
    clim = WaveClimate(hs=hs, periods=tz, counts=counts)
    fine = np.linspace(0.1, 4.0, 1601)
    ref = long_term_from_transfer(fine, oscillator(fine)[None, None], ["x"], ["N"], clim).value[0]
    errs = []
    for n in (25, 50, 100, 200):
        om = np.linspace(0.1, 4.0, n)
        errs.append(abs(long_term_from_transfer(om, oscillator(om)[None, None], ["x"], ["N"], clim).value[0] / ref - 1))
    print(f"frequency grid 25, 50, 100, 200 points: relative differences to 1601 points "
          f"{', '.join(f'{e:.2e}' for e in errs)}")
    assert errs[-1] < 1e-4 and all(b < a for a, b in zip(errs, errs[1:]))
    # a grid that misses the short waves of the steep cells says so
    short = np.linspace(0.3, 1.2, 60)
    res = long_term_from_transfer(short, oscillator(short)[None, None], ["x"], ["N"], clim)
    assert any("outside the frequency grid" in n for n in res.notes)
    assert np.nanmax(res.energy_outside) > 0.05


def test_bins_and_headings_contributions():
    hs = np.array([1.5, 4.5, 7.5])
    clim = WaveClimate(hs=hs, periods=[6.5, 9.5], counts=[[50, 10], [20, 15], [2, 3]], headings=[60, 90, 120],
                       heading_weights=[0.25, 0.5, 0.25])
    om = np.linspace(0.1, 3.5, 200)
    T = np.stack([oscillator(om, gain=g)[None] for g in (1e6, 2e6, 1e6)])  # (3 headings, 1, n)
    res = long_term_from_transfer(om, T, ["x"], ["N"], clim, headings=[60, 90, 120])
    c = res.contribution[0]
    assert c.shape == (3, 2, 3) and c.sum() == pytest.approx(1.0)
    # the doubled beam-sea transfer function dominates at 1e-8, and the largest Hs class leads
    assert c[:, :, 1].sum() > 0.99 and c[2].sum() > c[0].sum()
    # a callable transfer gives the same
    res2 = long_term_from_transfer(om, lambda h: T[[60, 90, 120].index(int(h))], ["x"], ["N"], clim,
                                   headings=[60, 90, 120])
    assert res2.value[0] == pytest.approx(res.value[0], rel=1e-12)


@pytest.mark.parametrize("kw, match", [
    (dict(counts=[[1.0, -2.0]]), r"long_term.counts\[0\]\[1\] = -2.0: occurrences must be >= 0"),
    (dict(counts=[[0.0, 0.0]]), "empty"),
    (dict(counts=[[1.0, float("nan")]]), r"long_term.counts\[0\]\[1\] = nan: must be finite"),
    (dict(periods=[0.0, 5.0]), r"long_term.periods\[0\] = 0.0: must be > 0"),
    (dict(headings=[90, 180], heading_weights=[0.5, 0.6]), "sum to 1.1, not 1 .they are not normalised"),
    (dict(spectrum="pierson-moskowitz"), "long_term.spectrum = 'pierson-moskowitz'.*'bretschneider'"),
    (dict(spectrum="ochi"), "long_term.spectrum = 'ochi'"),
    (dict(probability=0.0), "long_term.probability = 0.0"),
    (dict(hs=[]), "long_term.hs = .*must not be empty"),
])
def test_bad_climates_name_the_key_and_the_value(kw, match):
    base = dict(hs=[1.0], periods=[4.0, 5.0], counts=[[1.0, 2.0]])
    if kw.get("hs") == []:
        base["counts"] = [[]]
    base.update(kw)
    with pytest.raises(ValueError, match=match):
        WaveClimate(**base)


def test_scatter_csv(tmp_path):
    f = tmp_path / "s.csv"
    f.write_text("# a comment\nhs/tz,5.5,6.5\n0.5,10,20\n1.5,5,0\n")
    hs, t, c, label = read_scatter_csv(f)
    assert hs.tolist() == [0.5, 1.5] and t.tolist() == [5.5, 6.5] and c.tolist() == [[10, 20], [5, 0]]
    assert label == "hs/tz"
    f.write_text("hs,5.5\n0.5,x\n")
    with pytest.raises(ValueError, match=r"line 2, column 2 = 'x': not a number"):
        read_scatter_csv(f)
    f.write_text("# only\n")
    with pytest.raises(ValueError, match="empty"):
        read_scatter_csv(f)


def test_jonswap_cells_keep_their_tz():
    clim = WaveClimate(hs=[3.0], periods=[7.0], counts=[[1]], spectrum="jonswap", gamma=3.3)
    (s,) = clim.spectra()
    assert s.tz == pytest.approx(7.0, rel=1e-9)
    om = np.linspace(0.05, 30, 3000)
    m = spectral_moments(om, np.ones(om.size), [s])
    assert 4 * math.sqrt(m[0, 0]) == pytest.approx(3.0, rel=2e-3)


# --------------------------------------------------------------------------------------
# The config: [long_term] and [rules] through load_config (what `swath-fe validate` reads)
# --------------------------------------------------------------------------------------
CFG = MINIMAL_TOML


def _load(tmp_path, extra, csv_text=None):
    from swath_fe.config import load_config

    (tmp_path / "hull.stl").write_bytes(b"solid x\nendsolid x\n")
    if csv_text is not None:
        (tmp_path / "scatter.csv").write_text(csv_text)
    p = tmp_path / "case.toml"
    p.write_text(CFG + extra)
    return load_config(p, check_plugins=False)


@pytest.mark.parametrize("extra, match", [
    ("[long_term]\nhs = [1.0, 2.0]\nperiods = [5.0]\ncounts = [[1.0], [-3.0]]\n",
     r"long_term.counts\[1\]\[0\] = -3.0: occurrences must be >= 0"),
    ("[long_term]\nhs = [1.0]\nperiods = [5.0]\ncounts = [[0.0]]\n", "every count is 0"),
    ("[long_term]\nhs = [1.0]\nperiods = [5.0]\ncounts = [[nan]]\n", r"long_term.counts\[0\]\[0\] = nan"),
    ("[long_term]\nhs = [1.0]\nperiods = [-5.0]\ncounts = [[1.0]]\n", r"long_term.periods\[0\] = -5.0: must be > 0"),
    ("[long_term]\nhs = [1.0]\nperiods = [5.0]\ncounts = [[1.0]]\nheadings = [0, 90]\nheading_weights = [0.3, 0.3]\n",
     r"long_term.heading_weights = \[0.3, 0.3\]: they sum to 0.6, not 1"),
    ("[long_term]\nhs = [1.0]\nperiods = [5.0]\ncounts = [[1.0]]\nspectrum = \"ochi-hubble\"\n",
     "long_term.spectrum = 'ochi-hubble'"),
    ("[long_term]\nscatter = \"scatter.csv\"\n", r"long_term.scatter = 'scatter.csv': line 3, column 3 = -1.0"),
    ("[long_term]\nscatter = \"missing.csv\"\n", "no such file"),
    ("[load_cases]\nlevel = \"long_term\"\n", "load_cases.level = 'long_term': needs a wave climate"),
    ("[load_cases]\nlevel = \"longterm\"\n", "load_cases.level = 'longterm'"),
    ("[rules]\nn_cg = 1.0\n", "rules.service_restriction: missing"),
    ("[rules]\nservice_restriction = \"R7\"\na_cg = 9.0\n", "rules.service_restriction = 'R7'"),
])
def test_validate_rejects_bad_long_term_input(tmp_path, extra, match):
    with pytest.raises(ValueError, match=match) as exc:
        _load(tmp_path, extra, csv_text="hs/tz,5.5,6.5\n0.5,1,2\n1.5,3,-1\n")
    assert "case.toml" in str(exc.value)  # the file is named


def test_config_builds_the_climate_and_the_rules(tmp_path):
    cfg = _load(tmp_path, "[long_term]\nscatter = \"scatter.csv\"\nheadings = [0, 90]\nheading_weights = [0.25, 0.75]\n"
                "years = 25\n[rules]\nn_cg = 0.5\nservice_restriction = \"R1\"\n",
                csv_text="# test table\nhs/tp,5.5,6.5\n0.5,1,2\n1.5,3,0\n")
    clim = cfg.long_term_climate()
    assert clim.period == "tp" and clim.years == 25.0 and clim.counts.sum() == 6
    assert clim.heading_weights.tolist() == [0.25, 0.75]
    assert cfg.rules()["a_cg"] == pytest.approx(0.5 * 9.81)
    assert _load(tmp_path, "").long_term_climate() is None and _load(tmp_path, "").rules() is None


# --------------------------------------------------------------------------------------
# A run: summary, results.h5, report, the equivalent design wave in ccx
# --------------------------------------------------------------------------------------
LT_RUN = """
[long_term]
hs = [1.5, 3.5, 5.5, 7.5]
periods = [5.5, 7.5, 9.5]
counts = [[300, 200, 50], [100, 250, 100], [10, 60, 60], [1, 8, 12]]
headings = [60, 90, 120]
heading_weights = [0.25, 0.5, 0.25]
[rules]
n_cg = 0.5
service_restriction = "R2"
[load_cases]
level = "long_term"
phase_step_deg = 90
"""


@pytest.fixture(scope="module")
def lt_run(tmp_path_factory):
    from helpers_cases import make_case, write_twin_stl
    from swath_fe.config import load_config
    from swath_fe.pipeline import run

    tmp = tmp_path_factory.mktemp("ltrun")
    stl = write_twin_stl(tmp / "hull.stl")
    case = make_case(tmp, stl, extra=LT_RUN + "[output]\nformats = ['calculix', 'hdf5']\n")
    # the climate's headings are computed ones (issue 23 with 22): 60, 90 and 120 deg
    case.write_text(case.read_text().replace("adapt = false\n", "adapt = false\nheadings = [60.0, 90.0, 120.0]\n", 1))
    cfg = load_config(case)
    return run(cfg, tmp / "out", overrides={"workers": 1})


def test_run_writes_the_long_term_block_curves_and_report(lt_run):
    import h5py

    doc = lt_run.summary
    lt = doc["long_term"]
    m = lt["responses"]["crossdeck_midpoint.M"]
    print(f"fast twin: M at 1e-8 = {m['value']:.4g} N m, return period {m['return_period_years']:.3g} years; "
          f"top cell {m['top_contributions'][0]}")
    assert m["probability"] == pytest.approx(1e-8) and m["value"] > 0
    # three computed headings: the climate's, with its weights; the global loads are responses too
    assert lt["headings_deg"] == [60.0, 90.0, 120.0] and lt["heading_weights"] == [0.25, 0.5, 0.25]
    assert lt["missing_loads"] == [] and not any("reduced to 90 deg" in n for n in lt["notes"])
    for g in ("Mpitch", "Myaw"):
        r = lt["responses"][f"crossdeck_midpoint.{g}"]
        assert r["unit"] == "N m" and r["value"] > 0
        assert {c["heading_deg"] for c in r["top_contributions"]} <= {60.0, 90.0, 120.0}
    print(f"fast twin: Mpitch at 1e-8 = {lt['responses']['crossdeck_midpoint.Mpitch']['value']:.4g} N m, "
          f"Myaw {lt['responses']['crossdeck_midpoint.Myaw']['value']:.4g} N m")
    # the equivalent design wave: amplitude = long-term value / |H| at the peak
    dw = lt["design_wave"]
    H = abs(complex(lt_run.analysis.at([dw["omega"]]).loads.total("crossdeck_midpoint", "M")[0]))
    assert dw["amplitude"] == pytest.approx(m["value"] / H, rel=1e-9)
    assert dw["steepness"] == pytest.approx(2 * dw["amplitude"] / dw["wavelength"])
    assert dw["probability_per_cycle"] == pytest.approx(1e-8)
    manifest = json.loads(Path(lt_run.load_cases.manifest).read_text())
    text = json.dumps(manifest)
    assert '"level_source": "long_term"' in text and '"steepness"' in text
    # class rules: the DNV S = Delta a_cg / q beside the direct V3
    (row,) = doc["class_rules"]["rows"]
    delta_t = lt_run.analysis.hydrostatics.displacement / 1000
    assert row["value"] == pytest.approx(1000 * delta_t * 0.5 * 9.81 / 5.0)
    assert row["direct_long_term"] == pytest.approx(lt["responses"]["crossdeck_midpoint.V3"]["value"])
    assert any("ABS HSC" in n for n in doc["class_rules"]["notes"])
    with h5py.File(lt_run.out_dir / "results.h5") as f:
        g = f["long_term/crossdeck_midpoint.M"]
        assert g["x"].attrs["units"] == "N m" and g.attrs["value"] == pytest.approx(m["value"])
        q = g["exceedance"][()]
        assert q[0] == pytest.approx(1.0) and np.all(np.diff(q) <= 0)
        assert f["long_term/counts"][()].sum() == pytest.approx(1151)
    report = (lt_run.out_dir / "report.html").read_text()
    assert "Long-term design loads" in report and "Class rules beside the direct values" in report


def test_long_term_design_cases_balance_in_ccx(lt_run, tmp_path):
    import shutil

    from conftest import ccx_or_skip
    from deck_check import ccx_step_reactions

    ccx = ccx_or_skip()
    shutil.copytree(lt_run.out_dir / "loadcases", tmp_path / "lc")
    deck = tmp_path / "lc" / "twin.inp"
    pairs = ccx_step_reactions(ccx, deck)
    assert len(pairs) >= 2
    # the hull-mesh target loads its support nodes: ccx's RF there contains that load,
    # which the deck's header records per case (reaction = RF - load)
    text = deck.read_text()
    at_supports = {}
    if "loads at the support nodes" in text:
        block = text.split("loads at the support nodes", 1)[1].split("*NSET", 1)[0]
        for line in block.splitlines()[1:]:
            name, vals = line.lstrip("* ").split(":", 1)
            at_supports[name.strip()] = np.array([float(v) for v in vals.split(",")])
    names = [ln.split("case ", 1)[1].strip() for ln in text.splitlines() if ln.startswith("** step ")]
    assert len(names) == len(pairs)
    worst = 0.0
    for (st, reaction), name in zip(pairs, names):
        P = float(np.linalg.norm(st.pressure_force))
        R = reaction - at_supports.get(name, 0.0)
        worst = max(worst, float(np.linalg.norm(R + st.force)) / P)
    print(f"{len(pairs)} long-term design-wave steps in ccx: max |R + F| / |P| = {worst:.2e}")
    assert worst < 1e-6


def test_one_cell_per_cell_linearisation_is_the_sea_state_model(lt_run):
    # roll_linearisation = 'per_cell': the cell's transfer functions are the
    # analysis' sea_state_model of its spectrum (stochastic roll damping), so one
    # cell reproduces the short-term moments of those transfer functions
    from swath_fe.statistics import long_term

    a = lt_run.analysis
    clim = WaveClimate(hs=[5.0], periods=[8.0], counts=[[1.0]], headings=[90.0])  # the beam sea alone
    res = long_term(a, clim, roll_linearisation="per_cell")
    (spec,) = clim.spectra()
    mot, loads, _ = a.sea_state_model(spec, "strip")
    for name, H in (("crossdeck_midpoint.V3", loads.total("crossdeck_midpoint", "V3")), ("motion.roll", mot["roll"])):
        (m0,) = response_moments(a.omega, H, spec, orders=(0,))
        assert res.value_of(name) == pytest.approx(math.sqrt(2 * m0 * math.log(1e8)), rel=1e-6), name
    regular = long_term(a, clim)
    print(f"one cell Hs 5 m Tz 8 s: roll at 1e-8 {res.value_of('motion.roll'):.4g} rad per cell, "
          f"{regular.value_of('motion.roll'):.4g} rad with the regular-wave linearisation")


def test_convergence_in_the_period_bin_width():
    # one Hs class, Tz lognormal (median 8 s, sigma 0.15): the 1e-8 value of a
    # resonant response converges as the Tz classes shrink
    from scipy import stats

    om = np.linspace(0.1, 4.0, 300)
    H = oscillator(om)[None, None]
    values = []
    widths = (2.0, 1.0, 0.5, 0.25, 0.125)
    for dt in widths:
        edges = np.arange(3.0, 16.0 + dt / 2, dt)
        p = np.diff(stats.norm.cdf(np.log(edges), np.log(8.0), 0.15))
        clim = WaveClimate(hs=[6.0], periods=0.5 * (edges[1:] + edges[:-1]), counts=p[None, :])
        values.append(long_term_from_transfer(om, H, ["x"], ["N"], clim).value[0])
    diffs = [abs(v / values[-1] - 1) for v in values[:-1]]
    print(f"Tz bin widths {widths[:-1]} s: relative differences to 0.125 s "
          f"{', '.join(f'{d:.2e}' for d in diffs)}")
    assert all(b < a for a, b in zip(diffs, diffs[1:])) and diffs[-1] < 1e-3


def test_a_design_wave_steeper_than_one_seventh_is_flagged(lt_run):
    import dataclasses

    from swath_fe.loadcases import SteepWaveWarning, long_term_design_wave
    from swath_fe.statistics import long_term

    a = lt_run.analysis
    res = long_term(a, WaveClimate(hs=[3.0], periods=[7.0], counts=[[1.0]]))
    ok = long_term_design_wave(a, res, cut="crossdeck_midpoint", component="M")
    assert not ok.definition["steeper_than_limit"]
    # 1/7 needs an amplitude of lambda / 14: scale the long-term value to twice that
    lam = ok.definition["wavelength"]
    big = dataclasses.replace(res, value=res.value * (2 * lam / 14) / ok.amplitude)
    with pytest.warns(SteepWaveWarning, match="steepness H/lambda = 0.286 > 1/7"):
        steep = long_term_design_wave(a, big, cut="crossdeck_midpoint", component="M")
    assert steep.definition["steeper_than_limit"] and steep.definition["steepness"] == pytest.approx(2 / 7)


def test_identical_headings_reduce_to_one():
    # seven headings with the same transfer function and any weights summing
    # to 1 are one heading: same value, and the contributions split by weight
    hs = np.arange(0.5, 10.0, 1.0)
    tz = np.arange(4.5, 13.0, 1.0)
    counts = np.outer(np.exp(-hs / 2.0), np.exp(-((tz - 8.0) / 2.0) ** 2))
    om = np.linspace(0.1, 3.5, 150)
    H = oscillator(om)
    heads = np.arange(0.0, 181.0, 30.0)
    w = np.array([1, 2, 3, 4, 3, 2, 1], dtype=float) / 16.0
    one = long_term_from_transfer(om, H[None, None], ["x"], ["N"], WaveClimate(hs=hs, periods=tz, counts=counts))
    seven = long_term_from_transfer(om, np.repeat(H[None, None], 7, axis=0), ["x"], ["N"],
                                    WaveClimate(hs=hs, periods=tz, counts=counts, headings=heads, heading_weights=w),
                                    headings=heads)
    assert seven.value[0] == pytest.approx(one.value[0], rel=1e-12)
    assert np.allclose(seven.contribution[0].sum(axis=(0, 1)), w, rtol=1e-10)
    assert np.allclose(seven.contribution[0].sum(axis=-1), one.contribution[0][..., 0], rtol=1e-9, atol=1e-15)


def test_design_waves_at_the_long_term_level(tmp_path):
    """[[load_cases.design_waves]] with level = "long_term": each entry's equivalent design wave
    (the long-term value / |H| at the heading and frequency where |H| peaks), Mpitch at its
    peak heading among them; the cases are balanced, the summary lists each wave with its
    long-term value and steepness, and A |H| = the long-term value (the definition's own
    check). Without [long_term] validate refuses the entry, naming it."""
    from helpers_cases import make_case, write_twin_stl
    from swath_fe.config import load_config
    from swath_fe.pipeline import run

    stl = write_twin_stl(tmp_path / "hull.stl")
    waves = ("[[load_cases.design_waves]]\nresponse = ['crossdeck_midpoint', 'Mpitch']\nlevel = 'long_term'\n"
             "[[load_cases.design_waves]]\nresponse = ['crossdeck_midpoint', 'M']\nheading = 90.0\n"
             "level = 'long_term'\n")
    extra = LT_RUN.replace('level = "long_term"\n', "") + waves + "[output]\nformats = ['hdf5']\n"
    case = make_case(tmp_path, stl, extra=extra)
    case.write_text(case.read_text().replace("adapt = false\n", "adapt = false\nheadings = [60.0, 90.0, 120.0]\n", 1))
    res = run(load_config(case), tmp_path / "out", overrides={"workers": 1})
    lt = res.summary["long_term"]
    got = {w["response"]: w for w in lt["design_waves"]}
    assert set(got) == {"crossdeck_midpoint.Mpitch", "crossdeck_midpoint.M"}
    assert got["crossdeck_midpoint.Mpitch"]["heading_deg"] in (60.0, 120.0)
    assert got["crossdeck_midpoint.M"]["heading_deg"] == 90.0
    for name, w in got.items():
        assert w["value"] == pytest.approx(lt["responses"][name]["value"], rel=1e-12)
        assert w["steepness"] == pytest.approx(2 * w["amplitude"] / w["wavelength"], rel=1e-12)
    defs = [d for d in res.load_cases.design_waves]
    assert len(defs) == 2
    for d in defs:
        assert d["level_source"] == "long_term"
        assert d["amplitude"] * d["transfer_function"]["abs"] == pytest.approx(d["long_term"]["value"], rel=1e-9)
    for r in res.load_cases.equilibrium_residuals:
        assert r["balanced"]
    (tmp_path / "bad").mkdir()
    bad = make_case(tmp_path / "bad", write_twin_stl(tmp_path / "bad" / "hull.stl"), extra=waves)
    with pytest.raises(ValueError, match=r"load_cases.design_waves\[0\].level = 'long_term': needs a wave climate"):
        load_config(bad)
