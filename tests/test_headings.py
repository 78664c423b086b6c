"""The strip model at every wave heading (swath_fe.headings, issue 22).

Hull: the PrismaticTwin of tests/helpers_geometry.py (40 m, centred on x = 0,
symmetric about the centreplane and fore-aft), on an explicit grid of five
frequencies.  References are symmetries of the problem itself, and the beam
sea's own results:

* heading 90 through the oblique path (solve_oblique at 90 deg, the x phase,
  the re-extrapolation) equals the analysis' beam-sea result to round-off;
* head and following seas load the twin symmetrically about y = 0: sway,
  roll and yaw vanish, and so do the antisymmetric internal loads at the
  centreplane (V3 and the pitch connecting moment); the symmetric ones (V2, M
  and the yaw splitting moment) do not;
* the mirror x -> -x of a fore-aft symmetric ship maps heading beta to
  180 - beta with the phase reference (the origin) fixed: sway, heave, roll,
  V2, V3 and M are equal as complex amplitudes, pitch, yaw, Mpitch and Myaw
  change sign;
* the global loads split by source add up to the moment of the sections' V3
  and V2 about the reference point.
"""

import math

import numpy as np
import pytest

from swath_fe.analysis import analyse
from swath_fe.config import load_config
from swath_fe.conventions import GLOBAL_COMPONENTS, GLOBAL_SOURCES
from swath_fe.geometry import station_sections
from swath_fe.headings import heading_response, heading_strips, oblique_model, solve_oblique_sections

from helpers_cases import make_case

OMEGA = np.linspace(0.6, 1.6, 5)
MID = "crossdeck_midpoint"


@pytest.fixture(scope="module")
def twin_analysis(twin_stl, tmp_path_factory):
    cfg = load_config(make_case(tmp_path_factory.mktemp("headings"), twin_stl))
    st = cfg.settings(omega=OMEGA, adapt=False, headings=(0.0, 30.0, 90.0, 150.0, 180.0), workers=1)
    return analyse(cfg.hull(), st, cfg.mass())


def _rel(a, b):
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


def test_default_is_the_beam_sea_alone(twin_stl, tmp_path):
    cfg = load_config(make_case(tmp_path, twin_stl))
    a = analyse(cfg.hull(), cfg.settings(omega=OMEGA[:2], adapt=False, workers=1), cfg.mass())
    assert a.headings == (90.0,) and a.heading_responses is None
    r = a.heading(90.0)
    assert r.motions is a.motions and r.loads is a.loads
    with pytest.raises(ValueError, match=r"heading 45\.0 deg was not computed.*\[90\.0\]"):
        a.heading(45.0)


def test_heading_90_through_the_oblique_path_is_the_beam_sea(twin_analysis):
    a = twin_analysis
    secs = station_sections(a.stations, a.settings.n_panels)
    obl = solve_oblique_sections(secs, a.omega, 90.0, a.settings)
    r = heading_response(90.0, heading_strips(a.strips_undamped, secs, obl), a.mass, a.settings, a.hydrostatics,
                         stations=a.stations, rep=a.midship, model="exact")
    assert _rel(r.motions.rao, a.motions.rao) < 1e-12
    assert _rel(r.loads.integrated, a.loads.integrated) < 1e-12
    # beam seas on a fore-aft symmetric hull: the global moments are round-off, judged against |V| L
    scale = np.abs(a.loads.integrated).max() * a.loads.length
    assert np.abs(r.loads.global_loads - a.loads.global_loads).max() < 1e-12 * scale
    assert _rel(r.motions.rao_error, a.motions.rao_error) < 1e-9
    assert _rel(r.loads.integrated_error, a.loads.integrated_error) < 1e-9


def test_the_analysis_keeps_its_beam_sea_object_at_90(twin_analysis):
    a = twin_analysis
    r = a.heading(90.0)
    assert r.model == "beam" and r.motions is a.motions and r.loads is a.loads
    assert a.heading_responses.headings == (0.0, 30.0, 90.0, 150.0, 180.0)
    assert a.heading_responses.rao("heave").shape == (5, OMEGA.size)
    assert [oblique_model(b) for b in (0, 1.0, 2.0, 30, 90, 150, 180, 270)] == \
        ["strip", "strip", "exact", "exact", "beam", "exact", "strip", "beam"]


@pytest.mark.parametrize("beta", [0.0, 180.0])
def test_head_and_following_seas_load_the_twin_symmetrically(twin_analysis, beta):
    r = twin_analysis.heading(beta)
    assert r.model == "strip"
    rao = np.abs(r.motions.rao)
    heave = rao[:, 1].max()
    for mode in ("sway", "roll", "yaw"):
        assert rao[:, r.motions.modes.index(mode)].max() < 1e-12 * heave, mode
    L = r.loads
    v2 = np.abs(L.total(MID, "V2")).max()
    assert np.abs(L.total(MID, "V3")).max() < 1e-12 * v2
    assert np.abs(L.global_total("Mpitch")).max() < 1e-12 * v2 * L.length
    # the symmetric internal loads stay: the hulls pushed apart by heave radiation and diffraction
    assert v2 > 0 and np.abs(L.total(MID, "M")).max() > 0 and np.abs(L.global_total("Myaw")).max() > 0


def test_fore_aft_mirror_maps_beta_to_180_minus_beta(twin_analysis):
    a = twin_analysis
    assert abs(a.loads.global_reference[0]) < 1e-9  # the hull is centred on x = 0
    for b in (0.0, 30.0):
        r1, r2 = a.heading(b), a.heading(180.0 - b)
        m1, m2 = r1.motions, r2.motions
        for mode, sign in (("sway", 1), ("heave", 1), ("roll", 1), ("pitch", -1), ("yaw", -1)):
            ref = np.abs(m1[mode]).max() + 1e-30 * np.abs(m1.rao).max()
            assert np.abs(m2[mode] - sign * m1[mode]).max() < 1e-9 * max(ref, np.abs(m1.rao).max()), (b, mode)
        for cut in a.loads.cuts:
            for comp in ("V2", "V3", "M"):
                t1, t2 = r1.loads.total(cut.name, comp), r2.loads.total(cut.name, comp)
                assert np.abs(t2 - t1).max() <= 1e-9 * np.abs(t1).max() + 1e-9, (b, cut.name, comp)
        for comp in ("Mpitch", "Myaw"):
            t1, t2 = r1.loads.global_total(comp), r2.loads.global_total(comp)
            assert np.abs(t2 + t1).max() <= 1e-9 * np.abs(t1).max() + 1e-6, (b, comp)


def test_oblique_loads_differ_from_beam_sea(twin_analysis):
    """At 30 deg the twin pitches and yaws (a beam sea on a fore-aft
    symmetric hull gives neither), and the global moments are those of a
    phase-varying load along x."""
    a = twin_analysis
    r = a.heading(30.0)
    assert np.abs(a.motions["pitch"]).max() < 1e-9 * np.abs(a.motions["heave"]).max()
    assert np.abs(r.motions["pitch"]).max() > 1e-3 * np.abs(r.motions["heave"]).max()
    assert np.abs(r.loads.global_total("Mpitch")).max() > 1e3 * np.abs(a.loads.global_total("Mpitch")).max()


def test_global_loads_by_source_add_up_to_the_moments_of_the_sections(twin_analysis):
    a = twin_analysis
    r = a.heading(30.0)
    L = r.loads
    i = L.index(MID)
    x_r = L.global_reference[0]
    dx = np.asarray(r.strips.dx)
    per = L.per_length[i].sum(axis=2)  # (n_st, n_omega, 3)
    arm = (L.x - x_r) * dx
    m_pitch = -np.einsum("s,sw->w", arm, per[:, :, 1])
    m_yaw = np.einsum("s,sw->w", arm, per[:, :, 0])
    assert _rel(L.global_total("Mpitch"), m_pitch) < 1e-12
    assert _rel(L.global_total("Myaw"), m_yaw) < 1e-12
    assert np.all(L.global_total("V1") == 0)  # strip theory has no x-forces
    assert tuple(L.global_by_source("Mpitch")) == GLOBAL_SOURCES


def test_symmetric_motions_give_symmetric_loads_at_the_centreplane(twin_analysis):
    """On a centreplane-symmetric twin, a motion symmetric about y = 0 (heave,
    pitch) loads the centreplane cut only in its symmetric components (V2, M
    and their moment Myaw), and an antisymmetric one (sway, roll, yaw) only in
    the antisymmetric ones (V3 and its moment Mpitch): the pitch connecting
    moment comes from the demihulls' opposite vertical loads, not from the
    ship's pitch."""
    L = twin_analysis.heading(30.0).loads
    scale = np.abs(L.global_loads).max()
    mp, my = L.global_by_source("Mpitch"), L.global_by_source("Myaw")
    assert np.all(mp["surge"] == 0) and np.all(my["surge"] == 0)
    for sym in ("heave", "pitch"):
        assert np.abs(mp[sym]).max() < 1e-12 * scale, sym
    for anti in ("sway", "roll", "yaw"):
        assert np.abs(my[anti]).max() < 1e-12 * scale, anti
    # (uniform heave of a fore-aft symmetric hull has no moment about mid-length either)
    assert np.abs(my["pitch"]).max() > 1e-4 * scale and np.abs(mp["yaw"]).max() > 1e-4 * scale
    assert np.abs(mp["incident"]).max() > 1e-4 * scale and np.abs(my["incident"]).max() > 1e-4 * scale


def test_heading_responses_carry_error_estimates(twin_analysis):
    hr = twin_analysis.heading_responses
    for comp in GLOBAL_COMPONENTS[1:]:
        e = hr.load_error(MID, comp)
        assert e.shape == (5, OMEGA.size) and np.all(np.isfinite(e)) and np.all(e >= 0)
    assert hr.rao_error("pitch").shape == (5, OMEGA.size)


@pytest.mark.parametrize("value, message", [
    ("[400.0]", r"frequencies.headings\b.*400"),
    ("[0.0, 45.0, 0.0]", r"frequencies.headings.*0\.0"),
    ("[nan]", r"frequencies.headings\[0\] = nan"),
    ("[-10.0]", r"frequencies.headings.*-10"),
    ("[]", r"frequencies.headings"),
    ("[30.0]\noblique_model = 'slender'", r"frequencies.oblique_model = 'slender': must be one of 'exact', 'strip'"),
])
def test_bad_headings_are_refused_naming_the_key_and_value(twin_stl, tmp_path, value, message):
    path = make_case(tmp_path, twin_stl)
    text = path.read_text().replace("[frequencies]\n", f"[frequencies]\nheadings = {value}\n")
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        load_config(path)


def test_sin_guard_angle_is_small():
    from swath_fe.hydro.oblique import MIN_SIN_HEADING

    assert math.degrees(math.asin(MIN_SIN_HEADING)) < 1.2


def test_at_a_heading_on_and_off_the_grid(twin_analysis):
    """Analysis.at at 30 deg: on the grid it is the heading's own response; off the grid the stations
    and the heading's problems are solved at the frequency, and a grid frequency re-solved that way
    (nudged by 1e-9 relative, so that it is off the grid) gives the same loads to 1e-6."""
    from swath_fe.response_models import response_model

    a = twin_analysis
    w0 = a.omega[2]
    on = a.at([w0], heading=30.0)
    assert on.on_grid
    assert _rel(on.loads.global_total("Mpitch"), a.heading(30.0).loads.global_total("Mpitch")[2:3]) == 0
    off = a.at([w0 * (1 + 1e-9)], heading=30.0)
    assert not off.on_grid
    for comp in ("Mpitch", "Myaw"):
        assert _rel(off.loads.global_total(comp), on.loads.global_total(comp)) < 1e-6
    assert _rel(off.loads.total(MID, "V2"), on.loads.total(MID, "V2")) < 1e-6
    m = response_model(a, "strip", heading=30.0)
    assert m.loads is a.heading(30.0).loads and m.provenance()["heading_deg"] == 30.0
    with pytest.raises(ValueError, match="beam-sea model"):
        response_model(a, "2d", heading=30.0)
    with pytest.raises(ValueError, match=r"heading 45\.0 deg was not computed"):
        response_model(a, "strip", heading=45.0)


def test_at_several_headings_together_equals_each_heading_alone(twin_analysis):
    """Analysis.at_headings (the radiation problems once, the headings' section problems together)
    gives, off the grid, what Analysis.at gives at each heading on its own: bitwise, since the same
    solver runs on the same canonical problems (150 deg is 30 deg's, 180 deg is 0 deg's); the answers
    go into at's cache, and a heading the analysis lacks is refused by name."""
    from dataclasses import replace

    a = replace(twin_analysis)  # the same results, an empty at cache
    alone = replace(twin_analysis)
    w = np.array([0.71, 1.23])  # off the grid
    hs = (0.0, 30.0, 90.0, 150.0, 180.0)
    together = a.at_headings(w, hs)
    assert list(together) == list(hs)
    for b in hs:
        one = alone.at(w, heading=b)
        got = together[b]
        assert not got.on_grid and a.at(w, heading=b) is got
        for comp in ("Mpitch", "Myaw"):
            np.testing.assert_array_equal(got.loads.global_total(comp), one.loads.global_total(comp))
        for comp in ("M", "V2", "V3"):
            np.testing.assert_array_equal(got.loads.total(MID, comp), one.loads.total(MID, comp))
        for m in ("sway", "heave", "roll", "pitch", "yaw"):
            np.testing.assert_array_equal(got.motions[m], one.motions[m])
    # the oblique headings carry loads that beam seas do not: the comparison is not of zeros
    assert np.abs(together[30.0].loads.global_total("Mpitch")).max() > 0
    on = a.at_headings(a.omega[:2], (30.0,))
    assert on[30.0].on_grid
    with pytest.raises(ValueError, match=r"heading 45\.0 deg was not computed"):
        a.at_headings(w, (30.0, 45.0))


def test_adapted_grid_headings_on_the_base_grid(twin_stl, tmp_path):
    """With the adaptive grid the headings are solved on its base grid (a subset of the adapted one),
    and the beam sea's entry is the analysis at those points."""
    from swath_fe.frequency_grid import base_grid

    cfg = load_config(make_case(tmp_path, twin_stl))
    a = analyse(cfg.hull(), cfg.settings(adapt=True, headings=(60.0, 90.0), workers=1), cfg.mass())
    hr = a.heading_responses
    assert a.omega.size > hr.omega.size == a.settings.n_frequencies
    assert np.array_equal(np.sort(hr.omega), np.sort(base_grid(a.b_m, a.settings)))
    pick = np.flatnonzero(np.isin(a.omega, hr.omega))
    assert np.array_equal(hr.heading(90.0).motions.rao, a.motions.rao[pick])
    assert hr.heading(60.0).loads.integrated.shape[1] == hr.omega.size


def test_gap_bands_move_with_the_heading(twin_analysis):
    """At an oblique heading the gap resonance moves to K / |sin b| (the sloshing mode keeps its transverse
    wavenumber): the mask of heading b at omega is the beam sea's at omega sqrt(|sin b|), widened; head and
    following seas keep the beam sea's."""
    from swath_fe.analysis import OBLIQUE_BAND_MARGIN

    a = twin_analysis
    w = np.linspace(0.3, 3.0, 400)
    beam = a.gap_spike_mask(w)
    assert np.array_equal(a.gap_spike_mask(w, heading=0.0), beam)
    s = math.sin(math.radians(30.0))
    m30 = a.gap_spike_mask(w, heading=30.0)
    assert np.array_equal(m30 | a.gap_spike_mask(w * math.sqrt(s), heading=90.0), m30)
    assert np.array_equal(a.gap_spike_mask(w, heading=150.0), m30)
    if beam.any():  # the twin's resonances lie on this range
        lo = w[beam].min()
        assert m30[np.argmin(np.abs(w - lo / math.sqrt(s)))]
        assert not m30[np.argmin(np.abs(w - lo))] or lo / math.sqrt(s) * (1 - OBLIQUE_BAND_MARGIN) <= lo


def test_oblique_model_strip_solves_every_oblique_heading_by_the_strip_approximation(twin_stl, tmp_path):
    """``oblique_model = "strip"``: every oblique heading by the Salvesen-Tuck-Faltinsen
    approximation, all of them from one grouped solve per section; each heading
    equals the single-heading strip solve (the reference: solve_oblique_sections
    with the same settings, heading by heading) and the beam sea is untouched."""
    from dataclasses import replace

    cfg = load_config(make_case(tmp_path, twin_stl))
    st = cfg.settings(omega=OMEGA[:3], adapt=False, headings=(30.0, 90.0, 150.0), workers=1, oblique_model="strip")
    a = analyse(cfg.hull(), st, cfg.mass())
    assert [a.heading(b).model for b in a.headings] == ["strip", "beam", "strip"]
    assert any("oblique_model = 'strip'" in n for n in a.notes)
    secs = station_sections(a.stations, st.n_panels)
    for b in (30.0, 150.0):
        obl = solve_oblique_sections(secs, a.omega, b, st)
        assert {o.options["model"] for o in obl.values()} == {"strip"}
        r = heading_response(b, heading_strips(a.strips_undamped, secs, obl), a.mass, st, a.hydrostatics,
                             stations=a.stations, rep=a.midship, model="strip")
        assert _rel(a.heading(b).loads.integrated, r.loads.integrated) < 1e-13
        assert _rel(a.heading(b).motions.rao, r.motions.rao) < 1e-13
    # the strip approximation differs from the exact long-cylinder problem at 30 deg (the kx^2 term)
    ex = analyse(cfg.hull(), replace(st, oblique_model="exact"), cfg.mass())
    assert _rel(a.heading(30.0).loads.total(MID, "V2"), ex.heading(30.0).loads.total(MID, "V2")) > 1e-3
    assert np.array_equal(a.loads.integrated, ex.loads.integrated)  # beam seas: the same objects' values
    assert [oblique_model(b, "strip") for b in (0.0, 30.0, 90.0, 270.0)] == ["strip", "strip", "beam", "beam"]


def test_oblique_model_is_checked():
    from swath_fe.analysis import AnalysisSettings

    with pytest.raises(ValueError, match=r"oblique_model = 'slender': expected one of 'exact', 'strip'"):
        AnalysisSettings(neutral_axis_height=5.0, oblique_model="slender")
    with pytest.raises(ValueError, match=r"oblique_model = 'ursell'"):
        oblique_model(30.0, "ursell")


def test_the_report_header_names_the_headings_of_an_oblique_run():
    """The report's conventions line: beam waves for a beam-sea run; the computed headings,
    their convention and the crest at the origin for an oblique run."""
    from types import SimpleNamespace

    from swath_fe.report import waves_sentence

    assert waves_sentence(SimpleNamespace(headings=(90.0,))).startswith("beam waves travelling toward +y")
    s = waves_sentence(SimpleNamespace(headings=(0.0, 45.0, 90.0)))
    assert "headings 0, 45, 90 deg" in s and "crest at the origin" in s and "beam waves" not in s


def test_the_strip_headings_are_solved_with_the_beam_sea(twin_stl, tmp_path, monkeypatch):
    """Under oblique_model = "strip" the analysis solves no oblique section problem of its
    own: every heading comes from the beam-sea solve's matrices (solve_strip_headings), so
    the heading stage calls solve_oblique_group never; under "exact" it calls it for the
    exact headings only (30/150 share one |cos beta|: one call per distinct section)."""
    import swath_fe.headings as H

    calls = []
    real = H.solve_oblique_group
    monkeypatch.setattr(H, "solve_oblique_group", lambda sec, w, bs, **kw: calls.append((tuple(bs), kw["model"]))
                        or real(sec, w, bs, **kw))
    cfg = load_config(make_case(tmp_path, twin_stl))
    for model, expect in (("strip", set()), ("exact", {((30.0,), "auto")})):
        calls.clear()
        st = cfg.settings(omega=OMEGA[:2], adapt=False, headings=(0.0, 30.0, 90.0, 150.0, 180.0), workers=1,
                          oblique_model=model)
        a = analyse(cfg.hull(), st, cfg.mass())
        assert set(calls) == expect, model
        assert a.heading(0.0).model == "strip" and a.heading(30.0).model == ("strip" if model == "strip" else "exact")


def test_screen_gap_spikes_interpolates_across_an_oblique_headings_spikes():
    """Analysis.screen_gap_spikes: at an oblique heading the points gap_spike_mask marks are
    replaced by the linear interpolation of their unmarked neighbours (exact for a transfer
    function linear in omega, whatever the spike's value); beam seas are returned untouched."""
    from types import SimpleNamespace

    from swath_fe.analysis import Analysis

    w = np.linspace(0.5, 1.5, 11)
    mask = np.zeros(w.size, dtype=bool)
    mask[[4, 5]] = True
    fake = SimpleNamespace(headings_omega=w, gap_spike_mask=lambda om, heading: mask.copy())
    smooth = (2.0 + 1j) * w - 0.5j
    H = np.stack([smooth, 3 * smooth])
    H[:, 4] += 40.0  # a sampled spike
    H[:, 5] -= 25j
    out = Analysis.screen_gap_spikes(fake, H, 30.0)
    assert np.allclose(out, np.stack([smooth, 3 * smooth]), rtol=0, atol=1e-12)
    assert np.allclose(H[:, 4] - 40.0, np.stack([smooth, 3 * smooth])[:, 4], rtol=0, atol=1e-12)  # input kept
    assert Analysis.screen_gap_spikes(fake, H, 90.0) is H
    with pytest.raises(ValueError, match="values have 3 frequencies, the grid 11"):
        Analysis.screen_gap_spikes(fake, H[:, :3], 30.0)
