"""Real FE end-to-end (issue 5, part 7): a SWATH 4 hull segment solved by CalculiX.

``examples/fe_segment.py`` builds a shell model of a 6 m prismatic segment of the
largest station, loads it with the 2D model's design wave (pressures on the wetted
faces, inertia and roll-gravity nodal forces from the 2D RAOs), and runs ``ccx`` with
a ``*SECTION PRINT`` cut at the cross-deck midspan.  The tests check

(a) the 3-2-1 support reactions are below 1 % of the pressure resultant (the loads
    are self-equilibrated on the segment);
(b) ccx's midspan section force and moment equal the 2D model's V2, V3 and M
    (``loads_2d.per_length`` times the segment length, same phase) within 5 %;
(c) the FE model's mass (and its first and second moments) equals the hydrodynamic
    section mass times the length.

ccx is installed by ``.ci/run`` in CI.  Without it the solver tests skip locally but
fail in CI (``CI=true``), as in ``tests/test_calculix.py``.  The Analysis (adapt=False,
60 frequencies) and the ccx run are done once per module (about 25 s in all).
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

import fe_segment as fs  # noqa: E402
from swath_fe_plugins.calculix import read_ccx_sections, section_cut_surfaces  # noqa: E402

#: Section loads against the 2D model: measured 0.001 % (V2), 0.031 % (V3),
#: 0.021 % (M) on 2026-12-24 (docs/validation: figures.json segment_section_*,
#: benchmarks/validation_figures.py --checks; 0.65, 0.95, 0.30 % before); the
#: brief accepts 5 %.
SECTION_RTOL = 0.02
#: Reactions relative to the pressure resultant: measured 0.075 % on 2026-12-24
#: (0.30 % before; figures.json segment_reactions); the brief accepts 1 %.
REACTION_RTOL = 0.008


from conftest import ccx_or_skip as _ccx_or_skip


@pytest.fixture(scope="module")
def analysis():
    return fs.run_analysis(ROOT / "examples" / "swath4.toml", n_frequencies=60)


@pytest.fixture(scope="module")
def segment(analysis):
    return fs.build_segment(analysis, length=6.0)


@pytest.fixture(scope="module")
def result(analysis, tmp_path_factory):
    exe = _ccx_or_skip()
    return fs.end_to_end(analysis, tmp_path_factory.mktemp("fe_segment"), length=6.0, ccx=exe)


# -- (c) mass, and the model itself (no solver needed) --------------------------------
def test_mass_equals_section_mass_times_length(analysis, segment):
    sm = analysis.mass.sections[analysis.representative]
    m = segment.mesh.nodal_mass
    assert m.sum() == pytest.approx(sm.total * segment.length, rel=1e-12)
    chk = fs.mass_check(analysis, segment)
    # mass, first and second moments in (y, z): whole section and the port part alone
    assert chk["max_rel_moment_error"] < 1e-6, chk
    assert chk["max_rel_moment_error_port"] < 1e-9, chk
    # masses sit on bulkhead nodes off the cut plane, equally per frame
    p = segment.mesh.points
    assert np.all(np.abs(p[m > 0, 1]) > 1e-6)
    xs = np.unique(np.round(p[m > 0, 0], 9))
    assert np.allclose(xs, segment.x[segment.frames])


def test_wetted_faces_point_into_the_water_and_match_the_panels(analysis, segment):
    sol = analysis.strips.solutions[analysis.representative]
    assert fs.check_normals(segment, sol) > 1 - 1e-9
    # every panel of both demihulls carries one strip of faces along the length
    w = segment.wetted
    counts = np.bincount(segment.face_panel[w], minlength=sol.panels.n)
    assert np.all(counts == len(segment.x) - 1)
    # the faces' vector areas equal the panels' (n L) times dx: same pressure resultant
    va = segment.mesh.face_vector_areas[w]
    k = segment.face_panel[w]
    dx = np.diff(segment.x)[0]
    nL = -sol.panels.normals[k] * sol.panels.lengths[k, None] * dx
    assert np.allclose(va[:, 1:], nL, atol=1e-12) and np.abs(va[:, 0]).max() < 1e-12
    # quads (S4) everywhere except the triangles at the bulkheads' main-hull hubs
    n_quad = sum(len(c) for t, c in segment.mesh.cells if t == "quad")
    tri = np.arange(n_quad, segment.mesh.n_faces)
    assert tri.size > 0 and np.isin(tri, segment.mesh.cell_sets["bulkhead"]).all()


def test_free_body_of_the_applied_loads_matches_the_2d_cut_loads(analysis, segment):
    # Independent of ccx: the applied loads on the port part reproduce the 2D model's
    # averaged cut loads (the mapping and the mass lumping are consistent).
    wave = fs.design_wave(analysis, resonances=[])
    cs, _ = fs.wave_case(analysis, segment, wave, pressure="own")
    exp = fs.expected_section(analysis, wave, segment.length)
    fb = fs.free_body_section(cs, h=segment.section.geometry["h"])
    for k in ("V2", "M"):
        assert fb[k] == pytest.approx(exp[k], rel=1e-3), k
    scale = abs(exp["V2"])
    assert abs(fb["V3"] - exp["V3"]) < 1e-3 * scale
    assert np.linalg.norm(cs.cases[0].residual_force) < 1e-3 * fs.pressure_resultant(cs)


def test_design_wave_is_the_midpoint_moment_peak_away_from_resonances(analysis):
    wave = fs.design_wave(analysis, resonances=[])
    M = analysis.section_model()[1].total("crossdeck_midpoint", "M")
    assert abs(M[wave["index"]]) == pytest.approx(np.abs(M[1:-1]).max())
    # at w t = theta the moment is at its maximum
    assert (M[wave["index"]] * np.exp(-1j * wave["theta"])).real == pytest.approx(abs(M[wave["index"]]))


# -- (a), (b) with CalculiX ---------------------------------------------------------
def test_support_reactions_vanish(result):
    ratio = np.linalg.norm(result["ccx_reactions_N"]) / result["pressure_resultant_N"]
    assert ratio < REACTION_RTOL, result["ccx_reactions_N"]
    # a real resultant, not a trivially zero case
    assert result["pressure_resultant_N"] > 1e4


def test_midspan_section_force_and_moment_match_the_2d_model(result):
    ccx, ref = result["section_ccx"], result["section_2d_model"]
    for k in ("V2", "M"):
        assert ccx[k] == pytest.approx(ref[k], rel=SECTION_RTOL), (k, ccx[k], ref[k])
    # V3 (the odd part) is small at this phase; compare it when it is not negligible
    v3 = np.hypot(*result["section_2d_model_complex"]["V3"])
    v2 = np.hypot(*result["section_2d_model_complex"]["V2"])
    if v3 > 1e-3 * v2:
        assert ccx["V3"] == pytest.approx(ref["V3"], rel=SECTION_RTOL)
    else:
        assert abs(ccx["V3"] - ref["V3"]) < 1e-3 * v2
    # the out-of-plane components of the cut are small
    assert abs(ccx["Fx"]) < 1e-3 * abs(ref["V2"])
    # the design wave avoided the gap resonances
    assert all(abs(result["omega_rad_s"] - w) > 0.05 * w for w in result["resonances_rad_s"])


def test_section_print_parser_and_cut_surface(tmp_path, segment):
    dat = tmp_path / "x.dat"
    dat.write_text(
        "\n statistics for surface set MIDSPAN and time  0.1000000E+01\n\n"
        "   total surface force (fx,fy,fz) and moment about the origin(mx,my,mz)\n\n"
        "   -1.0E+00  2.0E+06 -3.0E+04  4.0E+07  5.0E+00 -6.0E+00\n\n"
        "   center of gravity and mean normal\n\n"
        "    0.0E+00  0.0E+00  6.4E+00  0.0E+00 -1.0E+00  0.0E+00\n\n"
        "   moment about the center of gravity(mx,my,mz)\n\n"
        "    1.0E+00  2.0E+00  3.0E+00\n"
    )
    r = read_ccx_sections(dat)
    assert set(r) == {1} and set(r[1]) == {"MIDSPAN"}
    rec = r[1]["MIDSPAN"]
    assert np.array_equal(rec["force"], [-1.0, 2.0e6, -3.0e4])
    assert np.array_equal(rec["moment_origin"], [4.0e7, 5.0, -6.0])
    assert np.array_equal(rec["normal"], [0.0, -1.0, 0.0])
    assert np.array_equal(rec["moment_centre"], [1.0, 2.0, 3.0])
    # the midspan cut: edges on y = 0 of port-side elements only (deck plates, bulkheads)
    h = segment.section.geometry["h"]
    faces = section_cut_surfaces(segment.mesh, {"midspan": {"point": [0, 0, h], "normal": [0, 1, 0]}})["MIDSPAN"]
    f = np.array([i for i, _ in faces])
    assert np.all(segment.mesh.face_centres[f, 1] > 0)
    tags = {t for t, idx in segment.mesh.cell_sets.items() if np.isin(f, idx).any()}
    assert tags == {"deck_top", "deck_bottom", "bulkhead"}
    with pytest.raises(ValueError, match="straddle"):
        section_cut_surfaces(segment.mesh, {"bad": {"point": [0, 0.1, h], "normal": [0, 1, 0]}})
