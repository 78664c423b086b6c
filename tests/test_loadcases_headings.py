"""Design waves and FE load cases at any heading (issue 22, point 6).

Hull: the prismatic twin of tests/test_loadcases.py (40 m, 4 stations 10 m
apart, 40 panels per demihull) at headings 30 and 90 deg, with the vertical
cross-flow drag off (``heave_pitch_drag_coefficient = 0``) so that every
station carries the same section solution: the sections' pressures are then
exactly ``p(y, z) exp(i K x cos beta)`` (the long cylinder in oblique waves,
docs/theory/oblique.md) and the radiation pressures times the local motions
``heave - x pitch``, ``sway + x yaw``, which makes the x integrals of the
mapped pressure closed-form references.

References:

* the section's own force per unit length (its excitation, radiation and
  restoring, tests/test_loadcases.py::_section_forces), integrated over the
  length with the wave's x phase (trapezoidal rule on 40 001 points: 1e-9) and
  the local motions' linear x variation: the force (y, z) and the moments
  about R = (x_R, 0, h) of the pressure the mapping must reproduce;
* the closed form of plain linear interpolation of complex values
  ``(1 - t) + t exp(i phi)``: amplitude ``|cos(phi / 2)|`` at mid-strip;
* the heading's own transfer functions (the design wave's peak).
"""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from helpers_geometry import PrismaticTwin
from swath_fe.analysis import AnalysisSettings, analyse
from swath_fe.geometry import Hull
from swath_fe.loadcases import build_load_cases, design_wave, phase_set, pressure_transfer
from swath_fe.loadcases.cases import design_heading, response_at, transfer_function
from swath_fe.loadcases.mapping import merge_load_case_sets
from swath_fe.loadcases.quadrature import face_quadrature
from swath_fe.loadcases.section_data import SectionPressure, frequency_data
from swath_fe.mass import MassConfig
from swath_fe.motions import section_matrices, transfer_matrix
from swath_fe.response_models import response_model
from swath_fe.roll_damping import RollDampingConfig

import swath_fe.loadcases.pressure as pressure_module

TWIN = PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=120)
BETA = 30.0
MID = "crossdeck_midpoint"


@pytest.fixture(scope="module")
def analysis():
    v, f = TWIN.mesh()
    hull = Hull.from_mesh(v, f, source="prismatic twin")
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=4, n_panels=40, n_frequencies=16,
                          lambda_over_bm=(0.4, 8.0), workers=1, adapt=False, headings=(BETA, 90.0),
                          roll_damping=RollDampingConfig(heave_pitch_drag_coefficient=0.0))  # 6 .. 120 m
    return analyse(hull, st, MassConfig(z_g=-1.0))


@pytest.fixture(scope="module")
def fine_mesh():
    from test_loadcases import structured_mesh

    return structured_mesh(nx=80)  # 0.5 m faces along x


# --------------------------------------------------------------------------------------
# Design waves at a heading, of any load
# --------------------------------------------------------------------------------------
def test_design_wave_at_a_heading_takes_that_headings_peak(analysis):
    a = analysis
    H = np.abs(a.heading(BETA).loads.global_total("Mpitch"))
    case = design_wave(a, cut=MID, component="Mpitch", heading=BETA)
    d = case.definition
    # the peak of that heading's |H|, at least the screened grid maximum, solved exactly there
    allowed, _ = response_model(a, heading=BETA).peak_search_mask(a.omega, 5.0)
    assert abs(d["transfer_function"]["abs"]) >= H[allowed].max() * (1 - 1e-12)
    X = response_at(a, [case.omega], cut=MID, component="Mpitch", heading=BETA)[0]
    assert abs(X - complex(d["transfer_function"]["re"], d["transfer_function"]["im"])) <= 1e-12 * abs(X)
    # the response at the recorded phase is the largest, A |X|
    assert (case.factor() * X).real == pytest.approx(case.amplitude * abs(X), rel=1e-12)
    assert d["heading_deg"] == BETA and d["heading_source"] == "given"
    assert "x = y = 0" in d["phase_reference"] and "toward" in d["heading_convention"]
    assert d["target"] == {"cut": MID, "component": "Mpitch", "unit": "N m"}


def test_peak_heading_of_each_load(analysis):
    a = analysis
    # a fore-aft symmetric twin in beam seas has no pitch connecting moment (test_headings.py):
    # its peak over the headings is at 30 deg; the splitting moment's at 90 (the beam sea's)
    for comp, expect in (("Mpitch", BETA), ("M", 90.0)):
        b, pk = design_heading(a, cut=MID, component=comp)
        grid = [np.abs(transfer_function(a.heading(h).loads, MID, comp))[
            response_model(a, heading=h).peak_search_mask(a.omega, 5.0)[0]].max() for h in a.headings]
        assert b == expect == a.headings[int(np.argmax(grid))]
        assert pk.headings == a.headings and np.allclose(pk.heading_peaks, grid, rtol=0, atol=0)
    case = design_wave(a, cut=MID, component="Mpitch", heading="peak")
    assert case.definition["heading_deg"] == BETA and case.definition["heading_source"] == "peak"
    assert case.definition["peak_search"]["headings"]["headings_deg"] == list(a.headings)


def test_beam_sea_definition_is_unchanged_without_a_heading(analysis):
    d = design_wave(analysis).definition
    assert d["heading_deg"] == 90.0 and d["heading"] == "beam seas, waves travelling toward +y"
    assert "heading_convention" not in d and "phase_reference" not in d and "heading_source" not in d
    d90 = design_wave(analysis, heading=90.0).definition
    assert d90["omega"] == d["omega"] and d90["phase_deg"] == d["phase_deg"]
    assert d90["heading_convention"] and "x = y = 0" in d90["phase_definition"]


@pytest.mark.parametrize("kw, match", [
    ({"component": "Mroll"}, r"unknown load 'Mroll'"),
    ({"component": "Mpitch", "cut": "strut_waterline"}, r"centreplane cut 'crossdeck_midpoint', not of "
                                                         r"'strut_waterline'"),
    ({"heading": 45.0}, r"heading 45 deg was not computed: the 'strip' model has transfer functions at "
                        r"\[30\.0, 90\.0\]"),
    ({"heading": 400.0}, r"\[0, 360\).*400"),
    ({"heading": "worst"}, r"'peak'.*'worst'"),
])
def test_bad_design_wave_requests(analysis, kw, match):
    with pytest.raises(ValueError, match=match):
        design_wave(analysis, **kw)


# --------------------------------------------------------------------------------------
# Pressure mapping at an oblique heading
# --------------------------------------------------------------------------------------
def test_diffraction_pressure_carries_the_exact_x_phase_between_stations(analysis):
    """Between two stations the mapped diffraction pressure is the section's own times
    exp(i K x cos beta): its ratio to the station's is that phase to round-off, where a
    linear interpolation of the stations' complex values would have the amplitude
    |cos(phi / 2)| at mid-strip (phi = K dx cos beta)."""
    a = analysis
    xs = np.asarray(a.strips.x)
    x_mid = 0.5 * (xs[1] + xs[2])
    yz = [(6.0, -5.4), (6.4, -1.0), (-5.6, -0.5), (7.4, -4.0)]  # keel, strut walls, outer bilge
    pts = np.array([[x, y, z] for x in (xs[1], x_mid) for (y, z) in yz])
    w = a.omega[[3, 9, 13]]  # 66, 20, 9 m waves
    _, parts = pressure_transfer(a, pts, omega=w, components=True, heading=BETA)
    pD = parts["diffraction"]
    K = w**2 / a.settings.g
    c = np.cos(np.radians(BETA))
    ratio = pD[:, len(yz):] / pD[:, :len(yz)]
    exact = np.exp(1j * K * c * (x_mid - xs[1]))[:, None]
    assert np.abs(ratio - exact).max() < 1e-12
    # what a linear interpolation of the complex station values would give at mid-strip
    # (phi = 0.83, 2.74, 6.08 rad: amplitudes 0.92, 0.20, 0.99), which the 1e-12 above excludes
    phi = K * c * (xs[2] - xs[1])
    assert np.abs(np.cos(phi / 2)).min() < 0.25
    # the incident part is the oblique wave itself at the point
    I = parts["incident"]
    ref = a.settings.rho * a.settings.g * np.exp(K[:, None] * pts[None, :, 2] + 1j * K[:, None] * (
        pts[None, :, 0] * c + pts[None, :, 1] * np.sin(np.radians(BETA))))
    assert np.abs(I - ref).max() < 1e-12 * np.abs(ref).max()


def _mapped_resultants(fd, mesh, R):
    """Force (y, z) and moments about R (pitch about +y, yaw about +z) of the pressure of
    ``fd`` on ``mesh``: (n_omega, 4) complex."""
    qp, qf, qw = face_quadrature(mesh)
    pq = pressure_module.pressure_at_points(fd, qp, mesh.face_normals[qf])
    pq = np.where(qp[:, 2][None, :] <= 0.0, pq, 0.0)
    pf = np.stack([np.bincount(qf, weights=qw * p.real, minlength=mesh.n_faces)
                   + 1j * np.bincount(qf, weights=qw * p.imag, minlength=mesh.n_faces) for p in pq])
    fo = -pf[:, :, None] * mesh.face_vector_areas[None]
    m = np.cross(mesh.face_centres - R, fo)
    return np.stack([fo[..., 1].sum(1), fo[..., 2].sum(1), m[..., 1].sum(1), m[..., 2].sum(1)], axis=1)


def _continuous_resultants(a, beta, R):
    """The same from the section solution, integrated over the length exactly (see the module
    docstring): (n_omega, 4) complex."""
    r = a.heading(beta)
    w, g, L = a.omega, a.settings.g, TWIN.length
    K, c = w**2 / g, np.cos(np.radians(beta))
    sol, sm = r.strips.solutions[0], a.mass.sections[0]
    e_sec = sol.excitation * np.exp(-1j * K * c * a.strips.x[0])[:, None]  # at x = 0, per metre
    _, _, Hs = section_matrices(sm, sol, sol.rho, sol.g)
    gn = sol.panels.generalized_normals() * sol.panels.lengths[:, None]
    Frad = np.einsum("wkp,pi->wik", sol.pressure[:, 2:5, :], gn)
    xi = r.motions.rao
    e0 = np.einsum("lj,wj->wl", transfer_matrix(0.0), xi)
    e1 = np.einsum("lj,wj->wl", transfer_matrix(1.0), xi) - e0  # the local motions are e0 + x e1
    F0 = np.einsum("wik,wk->wi", Frad, e0) + e0 @ Hs.T
    F1 = np.einsum("wik,wk->wi", Frad, e1) + e1 @ Hs.T
    xq = np.linspace(-L / 2, L / 2, 40001)
    ph = np.exp(1j * K[:, None] * c * xq[None, :])
    I0, I1 = np.trapezoid(ph, xq, axis=1), np.trapezoid(ph * (xq - R[0]), xq, axis=1)
    # per metre f(x) = e_sec exp(i K x cos b) + F0 + x F1; the hull spans -L/2 .. L/2
    force = lambda k: e_sec[:, k] * I0 + F0[:, k] * L  # noqa: E731
    arm = lambda k: e_sec[:, k] * I1 - R[0] * L * F0[:, k] + F1[:, k] * L**3 / 12  # noqa: E731
    return np.stack([force(0), force(1), -arm(1), arm(0)], axis=1)


def test_mapped_resultants_at_30_degrees_match_the_sections_integrated_along_x(analysis, fine_mesh, monkeypatch):
    """The mapped pressure's force and its pitch and yaw moments about R against the sections'
    own forces integrated along x.

    Tolerance 2.5 % of each component's largest value over the grid, the beam-sea
    test's (tests/test_loadcases.py, section panels against the faceted target).
    Measured at 30 deg: force y 1.58 %, z 0.21 %, pitch 0.31 %, yaw 1.97 % (the y
    force and the yaw moment at the 7.3 m wave, like the beam sea's 1.67 %; every
    other wavelength below 0.32 %), the same to 0.02 % on 40, 80 and 160 faces
    along x (converged in x: the remainder is the section contour's).  Plain
    linear interpolation of the stations' complex pressures, 10 m apart: 99 %,
    5.4 %, 34 %, 36 %."""
    a = analysis
    R = np.array(a.heading(BETA).loads.global_reference)
    ref = _continuous_resultants(a, BETA, R)
    fd = frequency_data(a, heading=BETA)
    got = _mapped_resultants(fd, fine_mesh, R)
    err = np.abs(got - ref).max(axis=0) / np.abs(ref).max(axis=0)
    assert np.all(err < 0.025), err
    # the same mapping with the stations' complex pressures interpolated linearly in x fails
    plain = dataclasses.replace(fd, solutions=tuple(SectionPressure(np.asarray(s.pressure), s.panels)
                                                    for s in a.heading(BETA).strips.solutions))
    monkeypatch.setattr(pressure_module, "wave_x_phase",
                        lambda om, g, h, x: np.ones((np.size(om), np.size(x)), dtype=complex))
    bad = _mapped_resultants(plain, fine_mesh, R)
    err_plain = np.abs(bad - ref).max(axis=0) / np.abs(ref).max(axis=0)
    assert err_plain.max() > 0.2, err_plain


def test_port_half_of_the_mapped_loads_carries_the_strip_cut_loads_at_30_degrees(fine_mesh):
    """The free body of the port demihull: the mapped pressure on its faces and the inertia
    and dynamic gravity forces of its mass points (inertia.py, at the points: no nodal
    distribution) are balanced by the load the starboard part exerts on it at the
    centreplane cut, -(external + inertia), against the strip model's V2, M and yaw
    splitting moment there (cut_loads.py, about R).

    16 stations (2.5 m apart), 30 deg.  Tolerance from the convergence in stations
    (measured, worst over the 6 .. 120 m grid, of each load's largest value): V2 4.5 %
    with 4 stations, 0.22 % with 16; M 4.4 %, 0.20 %; Myaw 6.8 %, 2.2 % (at the 120 m
    wave; <= 1.2 % at the others): the strip sums are midpoint rules of what the mapped
    pressure integrates exactly.  Tolerances: 1 % for V2 and M, 3 % for Myaw.

    Not compared: V3 and the pitch connecting moment.  The port half's V3 is the small
    difference of its pressure and its inertia (each up to 53 times V3's largest value at
    120 m, so the 0.2 % of the mapping is 11 % of V3 there), and its pitch moment holds the
    moment of the longitudinal inertia and gravity of the port masses under pitch and yaw,
    (z - h) m (omega^2 (z xi5 - y xi6) + g xi5), up to 43 % of the largest Mpitch, which
    strip theory leaves out (no x forces: cut_loads.strip_global_loads)."""
    from swath_fe.loadcases.inertia import inertia_forces

    v, f = TWIN.mesh()
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=16, n_panels=40, n_frequencies=16,
                          lambda_over_bm=(0.4, 8.0), workers=1, adapt=False, headings=(BETA, 90.0),
                          roll_damping=RollDampingConfig(heave_pitch_drag_coefficient=0.0))
    a = analyse(Hull.from_mesh(v, f, source="prismatic twin"), st, MassConfig(z_g=-1.0))
    r = a.heading(BETA)
    R = np.array(r.loads.global_reference)
    fd = frequency_data(a, heading=BETA)
    qp, qf, qw = face_quadrature(fine_mesh)
    pq = pressure_module.pressure_at_points(fd, qp, fine_mesh.face_normals[qf])
    pq = np.where(qp[:, 2][None, :] <= 0.0, pq, 0.0)
    pf = np.stack([np.bincount(qf, weights=qw * p.real, minlength=fine_mesh.n_faces)
                   + 1j * np.bincount(qf, weights=qw * p.imag, minlength=fine_mesh.n_faces) for p in pq])
    port = fine_mesh.face_centres[:, 1] > 0
    fp = (-pf[:, :, None] * fine_mesh.face_vector_areas[None])[:, port]
    mp, mm = response_model(a, heading=BETA).mass_points()
    assert not np.any(mp[:, 1] == 0)  # every mass point is on one side
    on = mp[:, 1] > 0
    fi = inertia_forces(fd, mp[on], mm[on])
    F = -(fp.sum(1) + fi.sum(1))
    M = -(np.cross(fine_mesh.face_centres[port] - R, fp).sum(1) + np.cross(mp[on] - R, fi).sum(1))

    def err(got, ref):
        return float(np.abs(got - ref).max() / np.abs(ref).max())

    assert err(F[:, 1], r.loads.total(MID, "V2")) < 0.01
    assert err(M[:, 0], r.loads.total(MID, "M")) < 0.01
    assert err(M[:, 2], r.loads.global_total("Myaw")) < 0.03


def test_load_cases_at_a_heading_and_merged(analysis, fine_mesh):
    a = analysis
    dw = design_wave(a, cut=MID, component="Mpitch", heading="peak", name="Mpitch_b030")
    cases = [dw] + phase_set(omega=dw.omega, amplitude=dw.amplitude, step_deg=90, name="Mpitch_b030_phase",
                             heading=dw.definition["heading_deg"])
    cs = build_load_cases(a, fine_mesh, cases)
    assert cs.metadata["heading_deg"] == BETA and "exp(i K x cos beta)" in cs.metadata["pressure_mapping"]
    for c in cs:
        assert c.definition["heading_deg"] == BETA
        eq = c.equilibrium
        assert np.linalg.norm(eq.residual_force) <= 1e-9 * np.linalg.norm(eq.pressure_force)
    # the motions of the cases are the heading's
    rao = a.at([dw.omega], heading=BETA).motions.rao[0]
    got = cs.cases[0].definition["motions"]["pitch"]
    assert complex(got["re"], got["im"]) == pytest.approx(rao[3], rel=1e-12)
    beam = build_load_cases(a, fine_mesh, [design_wave(a, name="M_b090")])
    merged = merge_load_case_sets([beam, cs])
    assert merged.metadata["headings_deg"] == [90.0, BETA]
    assert [c.name for c in merged] == ["M_b090"] + [c.name for c in cs]
    assert merged.face_pressure_complex.shape[0] == 2
    with pytest.raises(ValueError, match="several headings"):
        build_load_cases(a, fine_mesh, [cases[0], design_wave(a, name="other")])


# --------------------------------------------------------------------------------------
# [[load_cases.design_waves]]: the config and the load-case stage
# --------------------------------------------------------------------------------------
DESIGN_WAVES = """
[load_cases]
phase_step_deg = 90
[[load_cases.design_waves]]
response = ["crossdeck_midpoint", "M"]
heading = 90
[[load_cases.design_waves]]
response = ["crossdeck_midpoint", "Mpitch"]
[[load_cases.design_waves]]
response = ["crossdeck_strut_junction", "V3"]
heading = 45
level = 2.0e5
name = "V3_junction"
"""


def _config(tmp_path, twin_stl, extra=DESIGN_WAVES, headings="[45.0, 90.0]"):
    from helpers_cases import make_case

    path = make_case(tmp_path, twin_stl, extra=extra)
    path.write_text(path.read_text().replace("adapt = false", f"adapt = false\nheadings = {headings}"))
    return path


def test_design_waves_make_a_phase_set_each_at_their_heading(twin_stl, tmp_path):
    """`swath-fe run` of the fast twin with headings 45 and 90 and three design waves."""
    import contextlib
    import io
    import json

    import jsonschema

    from swath_fe import cli
    from swath_fe.config import load_config
    from swath_fe.files import schema_path

    path = _config(tmp_path, twin_stl)
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()) as err:
        assert cli.main(["run", str(path), "--out", str(tmp_path / "o"), "--workers", "1", "--quiet"]) == 0, \
            err.getvalue()
    man = json.loads((tmp_path / "o" / "loadcases" / "manifest.json").read_text())
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    jsonschema.validate(summary, json.loads(schema_path("summary.schema.json").read_text()))
    by_name = {c["name"]: c["definition"] for c in man["cases"]}
    # a fore-aft symmetric twin: no pitch connecting moment in beam seas, so its peak heading is 45
    assert by_name["design_M_b090"]["heading_deg"] == 90.0
    assert by_name["design_Mpitch_b045"]["heading_deg"] == 45.0
    assert by_name["design_Mpitch_b045"]["heading_source"] == "peak"
    assert by_name["design_V3_junction"]["level"] == 2.0e5
    assert by_name["design_V3_junction"]["amplitude"] * by_name["design_V3_junction"]["transfer_function"]["abs"] \
        == pytest.approx(2.0e5, rel=1e-12)
    for prefix, b in (("M_b090", 90.0), ("Mpitch_b045", 45.0), ("V3_junction", 45.0)):
        names = [f"{prefix}_p{p:03d}" for p in (0, 90, 180, 270)]
        assert all(by_name[n]["heading_deg"] == b and by_name[n]["design_wave"] == f"design_{prefix}" for n in names)
        assert all("x = y = 0" in by_name[n]["phase_definition"] for n in names)
    assert len(man["cases"]) == 15 and man["metadata"]["headings_deg"] == [90.0, 45.0]
    assert "x = y = 0" in man["metadata"]["phase_reference"]
    # the design wave's own response at its phase is its level: the Mpitch case, solved again here
    cfg = load_config(path)
    a = analyse(cfg.hull(), cfg.settings(workers=1), cfg.mass())
    d = by_name["design_Mpitch_b045"]
    X = response_at(a, [d["omega"]], cut=MID, component="Mpitch", heading=45.0)[0]
    assert d["amplitude"] * (X * np.exp(-1j * np.radians(d["phase_deg"]))).real == pytest.approx(d["level"], rel=1e-9)
    for r in summary["equilibrium_residuals"]:
        assert r["balanced"] and r["relative_residual"] < 1e-12, r
    waves = summary["load_cases"]["design_waves"]
    assert [(w["load"], w["heading_deg"], w["heading_source"]) for w in waves] == [
        ("M", 90.0, "given"), ("Mpitch", 45.0, "peak"), ("V3", 45.0, "given")]
    assert waves[1]["level"] == d["level"] and waves[1]["case"] == "design_Mpitch_b045"


@pytest.mark.parametrize("entry, match", [
    ('response = ["crossdeck_midpoint", "Mroll"]', r"design_waves\[0\]\.response\[1\] = 'Mroll': not a load"),
    ('response = ["strut_waterline", "Myaw"]', r"design_waves\[0\]\.response = .*Myaw is a global load of the "
                                               r"centreplane cut 'crossdeck_midpoint'"),
    ('response = ["crossdeck_midpoint", "M"]\nheading = 30',
     r"design_waves\[0\]\.heading = 30: not one of the computed headings \(frequencies\.headings = \[45\.0, 90\.0\]\)"),
    ('response = ["crossdeck_midpoint", "M"]\nheading = "worst"', r"design_waves\[0\]\.heading = 'worst'"),
    ('response = ["crossdeck_midpoint", "M"]\n[[load_cases.design_waves]]\nresponse = ["crossdeck_midpoint", "M"]',
     r"design_waves\[1\] = .*the same design wave as load_cases\.design_waves\[0\]"),
    ('response = ["crossdeck_midpoint", "M"]\nname = "a"\n[[load_cases.design_waves]]\n'
     'response = ["crossdeck_midpoint", "V2"]\nname = "a"', r"design_waves\[1\]\.name = 'a': already the name"),
])
def test_bad_design_waves_are_refused_by_validate(twin_stl, tmp_path, entry, match):
    from swath_fe.config import load_config

    path = _config(tmp_path, twin_stl, extra=f"[load_cases]\n[[load_cases.design_waves]]\n{entry}\n")
    with pytest.raises(ValueError, match=match) as e:
        load_config(path)
    assert str(path) in str(e.value)


def test_a_single_wave_level_beside_design_waves_is_refused(twin_stl, tmp_path):
    from swath_fe.config import load_config

    path = _config(tmp_path, twin_stl, extra='[load_cases]\nlevel = 1.0e6\n[[load_cases.design_waves]]\n'
                                             'response = ["crossdeck_midpoint", "M"]\n')
    with pytest.raises(ValueError, match=r"load_cases\.level = 1000000\.0: the level of the single design wave"):
        load_config(path)


def test_a_peak_heading_that_repeats_a_given_one_is_refused(twin_stl, tmp_path):
    from swath_fe.config import load_config
    from swath_fe.loadcases.design_sets import design_wave_groups

    cfg = load_config(_config(tmp_path, twin_stl, extra=""))
    a = analyse(cfg.hull(), cfg.settings(workers=1, omega=np.linspace(0.8, 1.6, 4)), cfg.mass())
    with pytest.raises(ValueError, match=r"design_waves\[1\] \(response \['crossdeck_midpoint', 'Mpitch'\], "
                                         r"heading 'peak' -> 45 deg\) makes the cases 'Mpitch_b045' of "
                                         r"load_cases\.design_waves\[0\]"):
        design_wave_groups(a, [{"response": [MID, "Mpitch"], "heading": 45.0},
                               {"response": [MID, "Mpitch"], "heading": "peak"}],
                           source="load_cases.design_waves")


# --------------------------------------------------------------------------------------
# The bundled whole-ship FE model: the pitch connecting moment's design waves in ccx
# --------------------------------------------------------------------------------------
@pytest.mark.slow
def test_bundled_pitch_connecting_moment_cases_run_in_ccx_with_vanishing_reactions(tmp_path):
    """examples/swath4.toml on its FE model (examples/swath4_fe.inp) with headings 45 and 90 deg
    and two design waves: the pitch connecting moment at its peak heading (45 deg, quartering
    seas: a fore-aft symmetric hull has none in beam seas) and the splitting moment at 90 deg,
    each with phases 0 and 180.  Reduced grid: 12 stations, 30 panels, 5 frequencies over
    0.8 .. 1.2 rad/s (measured: |Mpitch| peaks at 45 deg, 1.00 rad/s, 9.09e6 N m/m, against
    9.08e6 with 20 stations and 8 frequencies over 0.35 .. 1.6 rad/s).  Per ccx step
    |R + F| / |P|, R the support reactions, F the net load the deck's own cards state
    (tests/deck_check.py), P the pressure resultant, must be below 1e-6.  About 2 min
    (35 s analysis, ccx ~6 s per step)."""
    import json
    import shutil

    from conftest import ccx_or_skip
    from deck_check import ccx_step_reactions
    from swath_fe.config import load_config
    from swath_fe.pipeline import load_case_stage

    ccx = ccx_or_skip()
    root = Path(__file__).resolve().parents[1] / "examples"
    for f in ("swath4.stl", "swath4_fe.inp"):
        (tmp_path / f).symlink_to(root / f)
    text = (root / "swath4.toml").read_text()
    text = text.replace('target_mesh = "swath4_fe.inp"\n', 'target_mesh = "swath4_fe.inp"\nphase_step_deg = 180\n')
    text = text.replace("[hydro]\n", "[frequencies]\nheadings = [45.0, 90.0]\n\n[hydro]\n")
    text = text.replace("compare = true", "compare = false")
    text = text.replace('formats = ["hdf5", "meshio", "calculix", "nastran"]', 'formats = ["calculix"]')
    text = text[:text.index("[output.nastran]")]
    text += ('\n[[load_cases.design_waves]]\nresponse = ["crossdeck_midpoint", "Mpitch"]\n'
             '\n[[load_cases.design_waves]]\nresponse = ["crossdeck_midpoint", "M"]\nheading = 90\n')
    (tmp_path / "swath4.toml").write_text(text)
    cfg = load_config(tmp_path / "swath4.toml")
    st = cfg.settings(n_stations=12, n_panels=30, omega=np.linspace(0.8, 1.2, 5), adapt=False, workers=1)
    assert st.headings == (45.0, 90.0)
    a = analyse(cfg.hull(), st, cfg.mass(), source=str(cfg.path))
    stage = load_case_stage(a, cfg, tmp_path / "out", cfg.sea_states())
    man = json.loads(Path(stage.manifest).read_text())
    names = [c["name"] for c in man["cases"]]
    heads = {c["name"]: c["definition"]["heading_deg"] for c in man["cases"]}
    assert names == ["design_Mpitch_b045", "Mpitch_b045_p000", "Mpitch_b045_p180",
                     "design_M_b090", "M_b090_p000", "M_b090_p180"]
    assert [heads[n] for n in names] == [45.0] * 3 + [90.0] * 3
    deck = tmp_path / "out" / "loadcases" / "swath4.inp"
    # the deck names each step's heading
    assert "** step 1: case design_Mpitch_b045, heading 45 deg" in deck.read_text()
    pairs = ccx_step_reactions(ccx, deck)
    assert len(pairs) == len(names)
    worst = 0.0
    for name, (s, R) in zip(names, pairs):
        P = float(np.linalg.norm(s.pressure_force))
        err = float(np.linalg.norm(R + s.force)) / P
        print(f"ccx step {name:24s} heading {heads[name]:4.0f} |P| {P:.4g} N  |R + F|/|P| {err:.2e}")
        worst = max(worst, err)
    assert worst < 1e-6
    for r in stage.equilibrium_residuals:  # the mapping's quality figure, before the balance
        pre = r["pre_balance"]
        print(f"pre-balance {r['case']:24s} force {pre['force_relative']:.3f} (surge {pre['surge_relative']:.3f}) "
              f"moment {pre['moment_relative']:.3f}")
        assert r["balanced"] and r["relative_residual"] < 1e-12
    print("notes:", stage.notes)
    shutil.rmtree(tmp_path / "out", ignore_errors=True)


# --------------------------------------------------------------------------------------
# Spectral cases at an oblique heading
# --------------------------------------------------------------------------------------
def test_spectral_cases_at_30_degrees_rebuild_the_design_phase_set(analysis, fine_mesh):
    """The rebuild rule of tests/test_spectral.py at an oblique heading: the design wave of
    the midpoint M at 30 deg and its phase set (build_load_cases at 30 deg) equal
    Re[(C_re + i C_im) A exp(-i theta)] of the spectral cases of heading 30 at the design
    frequency, to round-off (1e-12); the cut load rebuilt at the design phase is the design
    level; the beam-sea heading of the same set is the beam sea's own."""
    from swath_fe.loadcases import spectral_load_cases

    a = analysis
    dw = design_wave(a, cut=MID, component="M", level=2.0e7, heading=BETA)
    cases = [dw] + phase_set(omega=dw.omega, amplitude=dw.amplitude, step_deg=60, name="M_b030", heading=BETA)
    cs = build_load_cases(a, fine_mesh, cases)
    sp_set = spectral_load_cases(a, fine_mesh, omegas=[0.9 * dw.omega, dw.omega], headings_deg=[BETA, 90.0])
    sp = sp_set.spectral
    ih, iw = list(sp.headings_deg).index(BETA), int(np.flatnonzero(sp.omega == dw.omega)[0])
    P, F = sp_set.complex_loads(ih, iw)
    worst = 0.0
    for case in cs:
        f = case.definition["wave_amplitude"] * np.exp(-1j * np.radians(case.definition["phase_deg"]))
        for rebuilt, direct in ((np.real(P * f), case.face_pressure), (np.real(F * f), case.nodal_force)):
            worst = max(worst, float(np.abs(rebuilt - direct).max() / np.abs(direct).max()))
    assert worst < 1e-12, worst
    ic = sp.cut_names.index(MID)
    assert np.real(sp.cut_loads[ic, ih, iw, 2] * dw.factor()) == pytest.approx(2.0e7, rel=1e-9)
    d = sp_set[sp.names[sp.index(ih, iw, "re")]].definition
    assert d["heading_deg"] == BETA and "x = y = 0" in d["phase_reference"]
    # the heading axis carries each heading's own motions: pitch at 30 deg, none in beam seas
    assert abs(sp.motions[ih, iw, 3]) > 0 and abs(sp.motions[1 - ih, iw, 3]) < 1e-12 * abs(sp.motions[ih, iw, 3])
    assert "x = y = 0" in sp_set.hdf5_attrs()["phase_reference"]
    with pytest.raises(ValueError, match=r"\[45\.0\] is not available"):
        spectral_load_cases(a, fine_mesh, omegas=[dw.omega], headings_deg=[45.0])
