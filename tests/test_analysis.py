"""The strip pipeline on a hull mesh: adaptive frequency grid, statistics,
results file, and the consistency of the 2D and strip models.

The hull is the prismatic twin of tests/helpers_geometry.py (per side a
circular cylinder plus a rectangular strut), so its strip model must equal
the report's 2D model times the length, and it has the twin section's
near-trapped gap resonances.
"""

import numpy as np
import pytest

import figures_measured as fm
from helpers_geometry import PrismaticTwin
from swath_fe.analysis import AnalysisSettings, analyse
from swath_fe.geometry import Hull
from swath_fe.mass import MassConfig
from swath_fe.results_file import read_results_hdf5, write_results_hdf5
from swath_fe.statistics import PiersonMoskowitz, SeaState, fit_pole_terms, load_statistics, response_statistics

TWIN = PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=120)
H_DECK = 3.0


@pytest.fixture(scope="module")
def hull():
    v, f = TWIN.mesh()
    return Hull.from_mesh(v, f, source="prismatic twin")


def settings(**kw):
    base = dict(neutral_axis_height=H_DECK, n_stations=4, n_panels=40, n_frequencies=40,
                lambda_over_bm=(0.4, 8.0), workers=1)  # lambda = 6 .. 120 m (B_m = 15 m overall)
    base.update(kw)
    return AnalysisSettings(**base)


MASS = MassConfig(z_g=-1.0)


@pytest.fixture(scope="module")
def adaptive(hull):
    return analyse(hull, settings(), MASS)


def test_prismatic_hull_strip_equals_2d_times_length(adaptive):
    a = adaptive
    r = fm.prismatic_mesh_hull(a)  # the validation page's figures (tests/figures_measured.py)
    assert r["n_unique"] == 1
    # Round-off: measured 2.9e-14 (RAOs) and 1.4e-14 (loads).
    assert r["raos"] < 1e-12 and r["loads"] < 1e-12, r
    assert a.loads_2d.length == pytest.approx(TWIN.length, rel=1e-3)  # equivalent length = V / A


def test_integrated_cut_loads_balance(adaptive):
    assert fm.prismatic_mesh_hull(adaptive)["p_against_q"] < 1e-11  # measured 3.5e-13


def test_adaptive_grid_resolves_the_gap_resonance_and_the_diffraction_peak(hull, adaptive):
    a = adaptive
    # The representative section's near-trapped resonances were found and
    # points placed across them.
    sharp = [r for r in a.resonances if r.q_factor > 100 and a.omega.min() < r.omega < a.omega.max()]
    assert sharp, "expected a near-trapped gap resonance in the band"
    for r in sharp:
        assert np.sum(np.abs(a.omega - r.omega) <= 2.5 * r.half_width) >= 4
    # The broad diffraction peak of the midpoint moment: its location on the
    # adaptive grid agrees with a dense fixed grid within 1 %, and its height
    # within 1 %, away from the resonances.
    dense = analyse(hull, settings(adapt=False, n_frequencies=400), MASS)

    def diffraction_peak(an):
        M = np.abs(an.loads.total("crossdeck_midpoint", "M"))
        keep = np.ones(an.omega.size, dtype=bool)
        for r in an.resonances or a.resonances:
            keep &= np.abs(an.omega - r.omega) > 0.03 * r.omega
        i = np.argmax(np.where(keep, M, 0.0))
        # parabolic vertex through the three samples around the maximum
        if 0 < i < an.omega.size - 1:
            x, y = an.omega[i - 1:i + 2], M[i - 1:i + 2]
            c = np.polyfit(x, y, 2)
            w = -c[1] / (2 * c[0])
            return w, np.polyval(c, w)
        return an.omega[i], M[i]

    w_a, m_a = diffraction_peak(a)
    w_d, m_d = diffraction_peak(dense)
    assert abs(w_a - w_d) < 0.01 * w_d
    assert abs(m_a - m_d) < 0.01 * m_d


def test_statistics_inside_the_grid_and_the_gap_resonance_share(hull):
    # A sea state whose energy lies inside the frequency grid (the library
    # warns above 0.5 % outside; here that warning is an error): PM with its
    # peak at 1.2 rad/s on an explicit grid 0.35..5 rad/s (PM's energy above
    # w is 1 - exp(-1.25 (w_p / w)^4): 0.4 % above 5 rad/s, < 1e-6 below 0.35).
    import warnings

    from scipy import integrate, interpolate

    from swath_fe.hydro.resonance import find_resonances
    from swath_fe.statistics import SpectralGridWarning

    sec = hull.section_at(0.0, n_panels=40).section
    res = find_resonances(sec, 1.2, 2.2)
    assert res, "the twin's near-trapped gap mode (w ~ 1.64 rad/s) was not found"
    r = min(res, key=lambda x: x.q_factor)
    omega = np.unique(np.concatenate([np.geomspace(0.35, 5.0, 90),
                                      r.omega + np.arange(-4.0, 4.5, 0.5) * r.half_width]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # panels are coarse for the shortest waves; loads are not checked there
        a = analyse(hull, settings(omega=omega, adapt=False), MASS)
    hs = 0.16 * 9.81 / 1.2**2  # PM peak w_p = 0.40 sqrt(g / Hs)
    spec = PiersonMoskowitz(hs)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SpectralGridWarning)
        st = load_statistics(a, [SeaState("pierson-moskowitz", hs)])
        (label,) = st
        # the statistics use this sea state's transfer functions: the
        # quadratic roll damping linearised on its roll-velocity std
        ss_loads = a.sea_state_model(spec)[1]
        for comp in ("V2", "V3", "M"):
            H = ss_loads.total("crossdeck_midpoint", comp)
            s = st[label]["crossdeck_midpoint"][comp]
            # m0 against an independent quadrature (scipy quad of a cubic
            # spline through |H|^2 S, off the resonance samples, which carry
            # a negligible share: below).
            keep = np.abs(omega - r.omega) > 5 * r.half_width
            f = interpolate.CubicSpline(omega[keep], np.abs(H[keep]) ** 2 * spec(omega[keep]))
            ref = integrate.quad(f, omega[0], omega[-1], limit=400)[0]
            # Measured: 1.5e-4 (V2), 3.3e-3 (V3), 7e-5 (M); V3 is the least
            # resolved by this grid (the two rules differ on its narrow features).
            assert s.m0 == pytest.approx(ref, rel={"V2": 5e-4, "V3": 1e-2, "M": 3e-4}[comp])
            # This gap mode (Q ~ 1.2e4) barely couples into the integrated cut
            # loads: its pole (fitted to the samples across it) holds < 1e-9
            # of m0, so the statistics do not depend on resolving it.  (The
            # pole terms themselves are checked against brute force on
            # synthetic transfer functions in test_spectra.py.)
            poles = fit_pole_terms(omega, H, [r])
            assert len(poles) == 1
            share = np.pi * abs(poles[0].residue) ** 2 * float(spec(np.array([r.omega]))[0]) / r.half_width
            assert share < 1e-9 * s.m0
            with_pole = response_statistics(omega, H, spec, resonances=poles).m0
            # measured 1.1e-7 (V2 and M) with the strip panel rule of
            # swath_fe.geometry.station_sections; 1e-6 is ~10x that
            assert with_pole == pytest.approx(s.m0, rel=1e-6)


def test_results_file_round_trip(adaptive, tmp_path):
    a = adaptive
    st = load_statistics(a, [SeaState("pierson-moskowitz", 3.0)])
    p = write_results_hdf5(a, tmp_path / "results.h5", statistics=st, source="test")
    data = read_results_hdf5(p)
    assert np.array_equal(data["motions/strip/rao"], a.motions.rao)
    assert data["motions/strip/rao"].dtype == np.complex128
    assert np.array_equal(data["loads/strip/integrated"], a.loads.integrated)
    assert data["@attrs"]["convention"] == "x(t) = Re[X exp(-i omega t)]"
    assert "wave crest at y = 0" in data["@attrs"]["phase_reference"]
    assert data["statistics/pierson-moskowitz Hs=3 m/significant_amplitude"].shape == (3, 3)
    assert list(tmp_path.iterdir()) == [p]  # atomic: no temporary left behind
    # The layout is the one schemas/results.schema.json describes.
    import json

    import jsonschema
    from swath_fe.files import schema_path
    from swath_fe_plugins.hdf5_loadcases import describe_hdf5

    schema = json.loads(schema_path("results.schema.json").read_text())
    jsonschema.validate(describe_hdf5(p), schema)
    with pytest.raises(jsonschema.ValidationError):
        doc = describe_hdf5(p)
        del doc["groups"]["loads"]
        jsonschema.validate(doc, schema)


def test_unstable_hull_is_rejected(hull):
    with pytest.raises(ValueError, match=r"GM_T = -?[0-9.]+ m is not positive .*mass\.z_g = 9"):
        analyse(hull, settings(adapt=False), MassConfig(z_g=9.0))
