"""Discretisation error of the section solver at its default panelling, and the
honesty of its own error estimate (issue 9).

Reference: ``tests/reference/twin_converged.json``, the benchmark twin
section (see test_hydro.py) solved with 400 and 800 panels per body and
Richardson-extrapolated (script ``tests/reference/twin_converged.py``; its
own estimated error is below 0.07 % of each quantity's largest value).

Judged frequencies: every reference wavelength farther than 3 % from a gap
resonance of the reference.  Errors are taken with a floor of 10 % of the
quantity's largest value over the judged frequencies:
``err = |x - ref| / max(|ref|, 0.1 max |ref|)``, per matrix entry.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from swath_fe.hydro import Section, solve
from swath_fe.hydro.shapes import circle_strut

import figures_measured as fm

REF_FILE = Path(__file__).parent / "reference" / "twin_converged.json"
QUANTITIES = ("added_mass", "damping", "excitation", "demihull_loads")


_decode = fm._decode
_flat, _live_scale, _floor_error = fm._flat, fm._live_scale, fm.floor_error


@pytest.fixture(scope="module")
def ref():
    return fm.twin_reference()


@pytest.fixture(scope="module")
def default(ref):
    """The default solution (Richardson from 50 and 100 panels per body, the
    three-level error estimate with 25)."""
    return fm.twin_default(ref)


@pytest.fixture(scope="module")
def accuracy(ref, default):
    """The figures of the validation page (tests/figures_measured.py: twin_accuracy)."""
    return fm.twin_accuracy(ref, default)


@pytest.mark.parametrize("key", QUANTITIES)
def test_error_estimate_is_honest_on_the_twin_section(accuracy, key):
    # |actual error| <= 2 x estimate + 0.5 % of the quantity's largest value,
    # at every judged frequency and for every entry.
    assert accuracy[f"honesty_{key}"] <= 1.0, (key, accuracy[f"honesty_{key}"])
    # ... and the estimate is not vacuous: it stays within 20 x the actual
    # error plus the same floor (it estimates the fine level's error).
    assert accuracy[f"vacuity_{key}"] <= 1.0, key


@pytest.mark.parametrize("key", QUANTITIES)
def test_default_is_more_accurate_than_its_fine_level(accuracy, key):
    # The extrapolation removes the h^2 term: the default is several times
    # closer to the converged solution than its own 100-panel level, whose
    # worst error (floor 10 %) is 1.5-2.9 % (4-13 % with the previous, un-nested default).
    r = accuracy
    assert r[f"worst_{key}"] < 0.4 * r[f"fine_worst_{key}"], (key, r)
    assert r[f"median_{key}"] < 0.25 * r[f"fine_median_{key}"], (key, r)


def test_default_within_two_percent_of_converged(accuracy):
    worst = {k: accuracy[f"worst_{k}"] for k in QUANTITIES}
    assert max(worst.values()) < 0.02, worst


def test_extrapolated_resonance_locations(ref):
    # The default finder extrapolates each resonance from 50 and 100 panels
    # per body: within 0.05 % of the converged frequency (measured 0.002 %;
    # the single 100-panel level is 0.026-0.038 % off, 0.08-0.10 % with the
    # previous un-nested default; wavelengths err twice as much).
    # (The finder scans each reference resonance's +-1 % window here; the
    # whole band is scanned in test_resonance.py; tests/figures_measured.py.)
    r = fm.twin_resonance_locations(ref)
    assert r["min_found"] == r["max_found"] == 1, r
    assert r["extrapolated_worst"] < 5e-4, r
    # The estimate covers the actual error of the location.
    assert r["error_over_estimate"] <= 2, r
    assert r["one_level_worse_everywhere"] == 1.0, r


# -- the three-level estimate -------------------------------------------------------

from swath_fe.hydro.richardson import EXTRAPOLANT_ORDER, combine, three_level_error  # noqa: E402


def _levels(q_star, a, b, p_next):
    """q(h) = q* + a h^2 + b h^p at h = 1, 2, 4 (fine, mid, coarsest)."""
    return [q_star + a * h**2 + b * h**p_next for h in (1.0, 2.0, 4.0)]


def test_three_level_estimate_is_exact_for_the_next_order_term():
    # With q(h) = q* + a h^2 + b h^3 the extrapolant x(h) = q(h) + (q(h) -
    # q(2h)) / 3 = q* - (4/3) b h^3 exactly, so |x_f - x_c| / (2^3 - 1) is
    # its exact error: the estimate is exact when the next term has the
    # order it assumes.
    assert EXTRAPOLANT_ORDER == 3.0
    rng = np.random.default_rng(9)
    q_star = rng.normal(size=(7, 3)) + 1j * rng.normal(size=(7, 3))
    a = rng.normal(size=(7, 3)) + 1j * rng.normal(size=(7, 3))
    f, m, c = _levels(q_star, a, 0.05 * a, 3.0)
    one = np.ones(7)
    x_f = combine(f, m, one)[0]
    e, p = three_level_error(f, m, c, one, one)
    np.testing.assert_allclose(e, np.abs(x_f - q_star), rtol=1e-12)
    assert 1.9 < p < 2.3  # the raw levels converge at order 2


def test_three_level_estimate_falls_back_to_two_levels_where_not_asymptotic():
    rng = np.random.default_rng(12)
    q_star = rng.normal(size=(5, 2))
    a = rng.normal(size=(5, 2))
    f, m, c = _levels(q_star, a, 0.05 * a, 3.0)
    one, w = np.ones(5), np.array([1.0, 0.5, 0.0, 1.0, 1.0])
    # Near a pole (blend weight 0 for either pair) the estimate is the
    # two-level one, there the whole level difference.
    e, _ = three_level_error(f, m, c, w, one)
    e2 = combine(f, m, w)[1]
    assert np.array_equal(e[2], e2[2]) and np.array_equal(e2[2], np.abs(f - m)[2])
    e_c, _ = three_level_error(f, m, c, one, w)
    assert np.array_equal(e_c[2], combine(f, m, one)[1][2])
    # Raw levels converging at first order (outside the order guard): the
    # extrapolation's premise fails and the two-level estimate is returned.
    f1, m1, c1 = (q_star + a * h for h in (1.0, 2.0, 4.0))
    e1, p1 = three_level_error(f1, m1, c1, one, one)
    assert p1 == pytest.approx(1.0) and np.array_equal(e1, combine(f1, m1, one)[1])


def test_default_panelling_nests_its_three_levels():
    sec = Section(circle_strut(), mirror=True)
    assert sec.nests(2) and sec.nests(4) and not sec.nests(8)
    for k in (2, 4):
        lv = sec.coarsened(k)
        # Exactly every k-th node of the fine panelling, body by body.
        np.testing.assert_array_equal(lv.panels.start, sec.panels.start[::k])
        assert [sum(c) for c in lv.edge_counts] == [sum(c) // k for c in sec.edge_counts]
    s = solve(sec, omega_of_lam([2.0, 5.0]))
    rich = s.options["richardson"]
    assert (rich["fine_body_panels"], rich["coarse_body_panels"], rich["coarsest_body_panels"]) == (100, 50, 25)
    assert s.estimate_level is not None and s.estimate_level.options["n_body_panels"] == 25
    # The strip stations' rule (an explicit n_panels) does not nest: two
    # levels and the two-level estimate, as before.
    strip = Section(circle_strut(), mirror=True, n_panels=60)
    assert not strip.nests(2)
    s2 = solve(strip, omega_of_lam([2.0, 5.0]))
    assert s2.estimate_level is None and "coarsest_body_panels" not in s2.options["richardson"]
    assert solve(sec, omega_of_lam([2.0]), error_levels=2).estimate_level is None


def omega_of_lam(lam, b=10.0, g=9.81):
    return np.sqrt(2 * np.pi * g / (np.asarray(lam, dtype=float) * b))


def test_three_level_solutions_merge_and_take_consistently():
    sec = Section(circle_strut(), mirror=True)
    w = omega_of_lam([8.0, 5.0, 3.0, 2.0, 1.3])  # ascending
    full = solve(sec, w)
    a, b = solve(sec, w[[0, 2, 4]]), solve(sec, w[[1, 3]])
    m = a.merged(b)
    np.testing.assert_array_equal(m.omega, full.omega)
    for k, v in full.error.items():
        np.testing.assert_allclose(m.error[k], v, rtol=1e-10, atol=1e-12 * np.abs(v).max(), err_msg=k)
    pos = full.panels.positive_side
    np.testing.assert_allclose(m.force_error(1, pos), full.force_error(1, pos), rtol=1e-10)
    t = full.take([3, 1])
    np.testing.assert_array_equal(t.estimate_level.omega, full.omega[[3, 1]])
    np.testing.assert_array_equal(t.estimate_weight, full.estimate_weight[[3, 1]])
    with pytest.raises(ValueError, match="three-level solution with a two-level one"):
        a.merged(solve(sec, w[[1, 3]], error_levels=2))


def test_the_third_level_makes_the_estimate_sharp(accuracy):
    # Why three levels: the default extrapolant is so much better than its
    # fine level that the two-level estimate (which measures the fine level's
    # error) exceeds 20 x the actual error + 0.5 % of the maximum (measured
    # 0.9-1.4 x that bound for A, B and F), while the three-level estimate stays
    # below 0.11 x it for every quantity (test_error_estimate_is_honest...).
    worst2 = {k: accuracy[f"two_level_{k}"] for k in ("added_mass", "damping", "excitation")}
    for key in worst2:
        assert accuracy[f"vacuity_{key}"] < 0.2, key
    assert max(worst2.values()) > 1.0, worst2


# -- strip runs: the estimate carried through motions and loads ------------------

from dataclasses import replace  # noqa: E402

from helpers_geometry import PrismaticTwin  # noqa: E402
from swath_fe.analysis import AnalysisSettings, analyse  # noqa: E402
from swath_fe.accuracy import judged_frequencies  # noqa: E402
from swath_fe.geometry import Hull  # noqa: E402
from swath_fe.conventions import COMPONENTS, STANDARD_CUTS  # noqa: E402
from swath_fe.mass import MassConfig  # noqa: E402

PRISM = PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=120)


_responses = fm.responses


@pytest.fixture(scope="module")
def prism_runs():
    """The prismatic twin strip run at the default panelling (Richardson
    from 30 and 60 panels) and the same run with 4x panels (120/240) on the
    same frequencies (tests/figures_measured.py)."""
    return fm.prism_runs()


def test_strip_estimate_is_honest_and_the_default_accurate(prism_runs):
    # Every response (M, V2, V3 at the three cuts, the sway, heave and roll
    # motions) at every judged frequency (above 1.7 overall beams, 3 % from
    # the gap resonances): |x - x_4x| <= 2 e + 0.5 % of max |x_4x|.
    # Accuracy: within 2 % of the 4x run (floor 10 % of the maximum) at the
    # judged frequencies farther than 3 % from a motion resonance (measured
    # worst 0.6 %).  Inside the band of the heave resonance the default is
    # less accurate (the estimate covers it): not asserted, see the validation page.
    r = fm.prism_accuracy(*prism_runs)
    assert r["n_far"] > 10
    assert r["honesty"] <= 1.0, r["honesty_by_response"]
    assert r["worst_far"] < 0.02, r["worst_far_by_response"]


def test_estimates_are_stored_and_reported(prism_runs, tmp_path):
    from swath_fe.results_file import read_results_hdf5, write_results_hdf5

    a, _ = prism_runs
    for name, (x, e) in _responses(a).items():
        assert e.shape == x.shape and e.dtype == float and np.all(e >= 0), name
    path = write_results_hdf5(a, tmp_path / "r.h5")
    import h5py

    with h5py.File(path) as f:
        np.testing.assert_array_equal(f["loads/strip/integrated_error"][()], a.loads.integrated_error)
        np.testing.assert_array_equal(f["motions/strip/rao_error"][()], a.motions.rao_error)
    assert read_results_hdf5(path)  # still readable
    single = analyse(a.hull, replace(a.settings, richardson=False, omega=a.omega[:5]), MassConfig(z_g=-1.0))
    with pytest.raises(ValueError, match="no discretisation-error estimate"):
        single.loads.error("crossdeck_midpoint", "M")
    with pytest.raises(ValueError, match="no discretisation-error estimate"):
        single.motions.error("heave")


def test_grid_refinement_keeps_the_resonance_peaks(prism_runs):
    # Peak heights of every response at every reported resonance (gap
    # resonances and motion resonances, with their Q) change by less than 1 %
    # when 25 more points are placed across each of them (+-3 half-widths).
    # Peaks as the SWATH 4 test below reads them, within one half-width of
    # the resonance: the maxima of the refined curve there (above 10 % of the
    # response's largest value, and its largest value within one
    # half-width), each against the default grid's largest sample within one
    # half-width of it.  The largest sample anywhere in the window is not a
    # peak height where a response rises through it: with the viscous heave
    # damping (issue 25) the heave pole is several times wider, and its
    # +-3 half-width window reaches the midpoint V2's rise to its
    # diffraction peak (1.65e6 against 2.05e6 N/m at the window's edge) and
    # the sway's own maximum.  (This hull's roll period lies beyond its grid;
    # the SWATH 4 test below has the roll resonance.)
    a, _ = prism_runs
    r = fm.prism_grid_refinement(a)
    assert set(r["motion_resonances"]) >= {("heave", "strip"), ("heave", "2d")}
    assert r["min_q"] > 1
    assert r["unsampled"] == 0  # no peak the default grid has no sample on
    assert r["checked"] >= 5  # 6 peaks within one half-width of the (now damped) resonances
    assert r["worst"] <= 0.01, r


# -- SWATH 4 (slow): the default run against 4x panels ----------------------------

ROOT = Path(__file__).resolve().parents[1]
SWATH4_REF = Path(__file__).parent / "reference" / "swath4_4x.json"


def _swath4():
    from swath_fe.config import load_example

    return load_example(ROOT / "examples" / "swath4.toml")


@pytest.fixture(scope="module")
def swath4_against_4x():
    """The SWATH 4 default run on the reference's frequencies, and the 4x-panel
    reference (tests/reference/swath4_4x.py: the same run with 4x panels on
    the judged frequencies of the default grid, above 1.7 overall beams and
    3 % from the gap resonances)."""
    return fm.swath4_against_4x()


@pytest.mark.slow
def test_swath4_estimate_is_honest_and_the_default_accurate(swath4_against_4x):
    # Honesty: |x - x_4x| <= 2 e + 0.5 % of max |x_4x| at every judged
    # frequency, for every response.  Accuracy: within 2 % (floor 10 % of
    # the maximum) at every judged frequency, the motion resonances
    # included (viscous roll damping gives the roll resonance Q = 28), for
    # every cut load and all five motions, yaw included: the strip panel
    # rule (swath_fe.geometry.station_sections) gives every station of one
    # topology one panel layout, so the fore-aft cancellations (pitch, yaw)
    # cancel the discretisation error too.  Measured with the viscous heave
    # and pitch damping (issue 25, reference regenerated, 88 frequencies):
    # worst 0.79 % (yaw), then V3 at the strut waterline 0.60 % and heave
    # 0.47 %; honesty 0.46 x the bound at worst (yaw), with the estimate of
    # issue 25 (0.2 x the fine level's + 1e-4 of the maximum; it was 0.07 x
    # with the fine level's own).  The previous rule (counts re-rounded at every
    # station, levels not nested) had yaw 7.8 % off at 66 m.
    r = fm.swath4_accuracy(*swath4_against_4x)
    worst_err, worst_honesty = r["worst_by_response"], r["honesty_by_response"]
    print("SWATH 4 default against 4x panels: worst error "
          + ", ".join(f"{k} {v:.2%}" for k, v in sorted(worst_err.items(), key=lambda t: -t[1])[:4])
          + f"; honesty {max(worst_honesty.values()):.2f} ({max(worst_honesty, key=worst_honesty.get)})")
    assert r["honesty"] <= 1.0, worst_honesty
    assert r["worst"] < 0.02, worst_err


@pytest.mark.slow
def test_swath4_grid_refinement_keeps_every_resonance_peak():
    # The default adaptive grid resolves every reported resonance of SWATH 4,
    # including the roll resonance (reported with its Q): the height of every
    # peak of every response within +-3 half-widths of a gap or motion
    # resonance changes by less than 1 % when 25 more points are placed
    # across each resonance.  A peak is a local maximum of the refined
    # curve, above 10 % of the response's largest value; the default grid's
    # height of it is its largest sample within one half-width.  (The
    # largest sample anywhere in the window is not a peak height: where a
    # response rises through the window, as the midpoint V2 does through
    # the strip heave resonance on its way to the diffraction peak at 3.9
    # overall beams, it is the value at the window's edge, which moves with
    # the last sample inside.  Measured that way the V2 "peak" grew 8.5 %;
    # its one true maximum there, 3.725e6 N/m at 0.6155 rad/s, is on the
    # default grid within 0.001 %.)
    r = fm.swath4_grid_refinement()
    assert {("roll", "strip"), ("heave", "strip")} <= set(r["motion_resonances"]), r
    # Reported with its Q (about 2500 in potential flow; lower with viscous roll damping).
    assert 1.0 < r["roll_q"] < np.inf
    print(f"SWATH 4 resonance peaks: {r['checked']} checked, worst change {r['worst']:.3%} ({r['worst_response']})")
    assert r["unsampled"] == 0  # no peak the default grid has no sample on
    assert r["checked"] >= 10
    assert r["worst"] < 0.01, r
