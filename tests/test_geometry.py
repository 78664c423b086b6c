"""Tests of swath_fe.geometry: slicing, stations, hydrostatics, validation, examples.

Three layers: closed forms on analytic hulls built in ``helpers_geometry``
(tolerances follow the faceting error (2 pi / n)^2 / 6 ~ 1.3e-5 of the
720-gon), invariances (translation), and the report's Table 4 for the example
ships (3 %, the issue's acceptance figure).
"""

from __future__ import annotations

import importlib.util
import logging
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from swath_fe.geometry import TOL, Hull, contour_girth, slice_mesh, station_section, station_sections
from swath_fe.geometry.meshing import triangulate_polygon

sys.path.insert(0, str(Path(__file__).parent))
import helpers_geometry as hg  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"

FACET_RTOL = 5e-5  # relative faceting error allowance for the 720-gon
EXACT_RTOL = 1e-10  # polyhedral quantities that are exact on the mesh


def _load_generator():
    spec = importlib.util.spec_from_file_location("generate_swath", EXAMPLES / "generate_swath.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("generate_swath", mod)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def gen():
    return _load_generator()


@pytest.fixture(scope="module")
def twin():
    p = hg.PrismaticTwin()
    v, f = p.mesh()
    return p, Hull.from_mesh(v, f, source="prismatic-twin")


def _has_hydro() -> bool:
    return importlib.util.find_spec("swath_fe.hydro") is not None


needs_hydro = pytest.mark.skipif(not _has_hydro(), reason="swath_fe.hydro (the section solver) is not available")


# --------------------------------------------------------------------------
# Analytic shapes
# --------------------------------------------------------------------------
def test_prismatic_twin_section_properties(twin):
    p, hull = twin
    assert hull.twin and hull.watertight
    st = hull.section_at(1.7)
    assert st.kind == "surface-piercing"
    assert st.mirror
    assert st.area == pytest.approx(p.area, rel=FACET_RTOL)
    assert st.demihull_area == pytest.approx(p.demihull_area, rel=FACET_RTOL)
    assert st.centroid[0] == pytest.approx(0.0, abs=1e-9)
    assert st.centroid[1] == pytest.approx(p.z_centroid, abs=FACET_RTOL * p.radius)
    assert st.demihull_centroid[0] == pytest.approx(p.yc, abs=1e-9)
    # the waterline is cut through flat strut walls: exact
    assert st.waterline_breadth == pytest.approx(p.waterline_breadth, rel=EXACT_RTOL)
    assert st.waterline_inertia == pytest.approx(p.waterline_inertia, rel=EXACT_RTOL)


def test_prismatic_twin_contour_format(twin):
    p, hull = twin
    st = hull.section_at(0.0)
    assert len(st.contours) == 1
    c = st.contours[0]
    assert c.ndim == 2 and c.shape[1] == 2
    # open polyline: ends exactly on the waterline, interior strictly below
    assert c[0, 1] == 0.0 and c[-1, 1] == 0.0
    assert np.all(c[1:-1, 1] < 0)
    assert np.all(c[:, 0] > 0)  # port demihull only (mirror=True)
    # counter-clockwise around the body (implicitly closed along z = 0)
    y, z = c[:, 0], c[:, 1]
    assert 0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z) > 0
    # no duplicate or collinear vertices: the two strut walls are single edges
    d = np.linalg.norm(np.diff(c, axis=0), axis=1)
    assert d.min() > 1e-6
    assert c[1, 0] == pytest.approx(c[0, 0]) and c[-2, 0] == pytest.approx(c[-1, 0])
    assert {round(c[0, 0], 9), round(c[-1, 0], 9)} == {round(p.yc - p.width / 2, 9), round(p.yc + p.width / 2, 9)}


def test_prismatic_twin_hydrostatics(twin):
    p, hull = twin
    hs = hull.hydrostatics(z_g=1.0)
    assert hs.volume == pytest.approx(p.volume, rel=FACET_RTOL)
    assert hs.displacement == pytest.approx(1025.0 * hs.volume)
    assert hs.lcb == pytest.approx(p.x0, abs=1e-9)
    assert hs.tcb == pytest.approx(0.0, abs=1e-9)
    assert hs.vcb == pytest.approx(p.z_centroid, abs=FACET_RTOL * p.radius)
    assert hs.waterplane_area == pytest.approx(p.waterplane_area, rel=EXACT_RTOL)
    assert hs.lcf == pytest.approx(p.x0, abs=1e-9)
    assert hs.i_t == pytest.approx(p.i_t, rel=EXACT_RTOL)
    assert hs.i_l == pytest.approx(p.i_l, rel=EXACT_RTOL)
    assert hs.bm_t == pytest.approx(p.i_t / p.volume, rel=FACET_RTOL)
    assert hs.gm_t == pytest.approx(hs.vcb + hs.bm_t - 1.0)
    assert hs.gm_l == pytest.approx(hs.vcb + hs.bm_l - 1.0)
    assert hs.wetted_surface == pytest.approx(p.wetted_surface, rel=FACET_RTOL)
    assert hs.side_area_demihull == pytest.approx(p.side_area_demihull, rel=EXACT_RTOL)
    assert hs.side_area == pytest.approx(2 * p.side_area_demihull, rel=EXACT_RTOL)


def test_box_barge_is_exact_monohull():
    L, B, T = 20.0, 5.0, 2.0
    v, f = hg.box_mesh(L, B, T, 1.0)
    hull = Hull.from_mesh(v, f, source="box")
    assert not hull.twin
    hs = hull.hydrostatics(kg=3.0)  # KG above the keel
    assert hs.volume == pytest.approx(L * B * T, rel=1e-12)
    assert hs.vcb == pytest.approx(-T / 2, rel=1e-12)
    assert hs.bm_t == pytest.approx(B**2 / (12 * T), rel=1e-12)
    assert hs.bm_l == pytest.approx(L**2 / (12 * T), rel=1e-12)
    assert hs.z_g == pytest.approx(3.0 - T)
    assert hs.gm_t == pytest.approx(-T / 2 + B**2 / (12 * T) - (3.0 - T), rel=1e-12)
    assert hs.wetted_surface == pytest.approx(L * B + 2 * L * T + 2 * B * T, rel=1e-12)
    assert hs.side_area_demihull == pytest.approx(L * T, rel=1e-12)
    st = hull.section_at(0.0)
    assert not st.mirror and st.kind == "surface-piercing"
    assert st.area == pytest.approx(B * T) and st.waterline_breadth == pytest.approx(B)
    assert st.waterline_inertia == pytest.approx(B**3 / 12)
    with pytest.raises(ValueError, match="z_g or kg, not both"):
        hull.hydrostatics(z_g=1.0, kg=1.0)


def test_several_pieces_per_side():
    v, f, exp = hg.two_piece_twin()
    hull = Hull.from_mesh(v, f, source="two-piece")
    assert hull.twin
    st = hull.section_at(2.0)
    assert st.kind == "surface-piercing"
    assert len(st.contours) == exp["n_pieces_per_side"]
    kinds = sorted(bool(c[0, 1] == 0.0 and c[-1, 1] == 0.0) for c in st.contours)
    assert kinds == [False, True]  # one closed submerged hull, one open strut
    assert st.area == pytest.approx(exp["area"], rel=1e-12)
    assert st.waterline_breadth == pytest.approx(exp["waterline_breadth"], rel=1e-12)
    assert hull.hydrostatics().volume == pytest.approx(exp["volume"], rel=1e-12)


def test_submerged_and_dry_kinds(twin):
    p, hull = twin
    with pytest.raises(ValueError, match=r"no section at x = 40 m: the wetted hull spans x = -20 \.\. 20 m"):
        hull.section_at(p.x0 + p.length)
    # A station set may reach past the ends: those stations are 'dry', with
    # a note, not an error.
    (dry,) = hull.stations(x=[p.x0 + p.length])
    assert dry.kind == "dry" and dry.section is None and dry.contours == () and "misses" in dry.note
    # a fully submerged body: cut the prismatic twin's struts below the waterline
    v, f = hg.PrismaticTwin(top=-0.5).mesh()
    sub = Hull.from_mesh(v, f, source="submerged twin").section_at(0.0)
    assert sub.kind == "submerged"
    c = sub.contours[0]
    assert np.all(c[:, 1] < 0) and not np.allclose(c[0], c[-1])
    assert sub.waterline_breadth == 0.0


def test_slice_mesh_loops_are_closed_and_ccw(twin):
    _, hull = twin
    loops = slice_mesh(hull.vertices, hull.faces, [-3.0, 0.0, 100.0], axis=0)
    assert len(loops[0]) == 2 and len(loops[1]) == 2 and loops[2] == []
    for pts, closed in loops[0]:
        y, z = pts[:, 0], pts[:, 1]
        assert closed and 0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z) > 0


def test_triangulate_polygon_nonconvex():
    # an L-shape with a collinear vertex on one edge: no T-junction, full area
    p = np.array([[0, 0], [2, 0], [4, 0], [4, 1], [1, 1], [1, 3], [0, 3]], dtype=float)
    tri = triangulate_polygon(p)
    assert tri.shape == (5, 3)
    a = p[tri]
    area = 0.5 * ((a[:, 1, 0] - a[:, 0, 0]) * (a[:, 2, 1] - a[:, 0, 1]) - (a[:, 1, 1] - a[:, 0, 1]) * (a[:, 2, 0] - a[:, 0, 0]))
    assert np.all(area > 0) and area.sum() == pytest.approx(6.0)


# --------------------------------------------------------------------------
# Invariance
# --------------------------------------------------------------------------
def test_translation_in_x_changes_only_x(twin):
    p, hull = twin
    shift = 13.7
    v, f = p.mesh()
    moved = Hull.from_mesh(v, f, translate=(shift, 0.0, 0.0), source="moved")
    a = hull.stations(12)
    b = moved.stations(12)
    for sa, sb in zip(a, b):
        assert sb.x == pytest.approx(sa.x + shift, abs=1e-9)
        assert sb.dx == pytest.approx(sa.dx, rel=1e-12)
        assert sb.kind == sa.kind
        for name in ("area", "demihull_area", "waterline_breadth", "waterline_inertia"):
            assert getattr(sb, name) == pytest.approx(getattr(sa, name), rel=1e-9)
        np.testing.assert_allclose(sb.centroid, sa.centroid, atol=1e-9)
        for ca, cb in zip(sa.contours, sb.contours):
            np.testing.assert_allclose(cb, ca, atol=1e-9)
    ha, hb = hull.hydrostatics(z_g=0.5), moved.hydrostatics(z_g=0.5)
    for name in ("volume", "vcb", "waterplane_area", "i_t", "i_l", "bm_t", "bm_l", "gm_t", "gm_l",
                 "wetted_surface", "side_area"):
        assert getattr(hb, name) == pytest.approx(getattr(ha, name), rel=1e-9, abs=1e-9)
    assert hb.lcb == pytest.approx(ha.lcb + shift, abs=1e-9)
    assert hb.lcf == pytest.approx(ha.lcf + shift, abs=1e-9)


def test_placement_units_scale_and_draft(twin, tmp_path):
    p, hull = twin
    v, f = p.mesh()
    # CAD placement in mm with the keel at z = 0: draft brings the waterline to z = 0
    keel = p.zc - p.radius
    cad = v.copy()
    cad[:, 2] -= keel
    path = tmp_path / "twin_mm.stl"
    trimesh.Trimesh(cad * 1000.0, f, process=False).export(path)
    placed = Hull.from_file(path, units="mm", draft=-keel)
    hs0, hs1 = hull.hydrostatics(), placed.hydrostatics()
    assert hs1.volume == pytest.approx(hs0.volume, rel=1e-5)  # STL is float32
    assert hs1.vcb == pytest.approx(hs0.vcb, abs=1e-4)
    assert placed.twin


@pytest.mark.parametrize("ext", ["obj", "ply", "off"])
def test_other_formats(twin, tmp_path, ext):
    p, hull = twin
    v, f = p.mesh()
    path = tmp_path / f"twin.{ext}"
    trimesh.Trimesh(v, f, process=False).export(path)
    other = Hull.from_file(path)
    assert other.hydrostatics().volume == pytest.approx(hull.hydrostatics().volume, rel=1e-6)


# --------------------------------------------------------------------------
# Validation: every bad input gets a message naming the file, problem, value
# --------------------------------------------------------------------------
def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match=r"nope\.stl.*no such file"):
        Hull.from_file(tmp_path / "nope.stl")


def test_empty_file(tmp_path):
    path = tmp_path / "empty.stl"
    path.write_bytes(b"")
    with pytest.raises(ValueError, match=r"empty\.stl.*empty \(0 bytes\)"):
        Hull.from_file(path)


def test_unreadable_file(tmp_path):
    path = tmp_path / "junk.stl"
    path.write_text("this is not a mesh\n")
    with pytest.raises(ValueError, match=r"junk\.stl.*(no triangles could be read|cannot read)"):
        Hull.from_file(path)


def test_non_finite_vertices(twin):
    p, _ = twin
    v, f = p.mesh()
    v[17, 1] = np.nan
    with pytest.raises(ValueError, match=r"'nanhull'.*non-finite vertices, first is vertex 17"):
        Hull.from_mesh(v, f, source="nanhull")


def test_nothing_below_waterline(twin):
    p, _ = twin
    v, f = p.mesh()
    with pytest.raises(ValueError, match=r"nothing below the waterline \(lowest z = 93 m.*draft=-100"):
        Hull.from_mesh(v, f, draft=-100.0, source="floating")


def test_unknown_units(twin):
    p, _ = twin
    v, f = p.mesh()
    with pytest.raises(ValueError, match=r"unknown units 'furlong'"):
        Hull.from_mesh(v, f, units="furlong")


def test_twin_not_symmetric_reports_asymmetry(twin):
    p, _ = twin
    v, f = p.mesh()
    v = v.copy()
    v[v[:, 1] > 0, 1] += 0.05  # port demihull moved outboard by 5 cm
    with pytest.raises(ValueError, match=r"not symmetric about y = 0: measured asymmetry 0\.05 m"):
        Hull.from_mesh(v, f, source="lopsided")
    # within a looser tolerance it loads, and the asymmetry is reported
    h = Hull.from_mesh(v, f, symmetry_tol=0.1, source="lopsided")
    assert h.asymmetry == pytest.approx(0.05, rel=1e-6)


def test_open_below_waterline_is_rejected(twin):
    p, _ = twin
    v, f = p.mesh()
    c = v[f].mean(axis=1)
    hole = (c[:, 2] < p.zc - 0.999 * p.radius) & (c[:, 1] > 0)  # the port keel strip
    with pytest.raises(ValueError, match=r"open mesh whose sections do not close below the waterline: \d+ boundary edges"):
        Hull.from_mesh(v, f[~hole], source="holed")


def test_open_above_waterline_still_works(twin, caplog):
    p, hull = twin
    v, f = p.mesh()
    c = v[f].mean(axis=1)
    roof = c[:, 2] > p.top - 1e-9  # remove the strut tops (above water)
    with caplog.at_level(logging.WARNING, logger="swath_fe.geometry"):
        opened = Hull.from_mesh(v, f[~roof], source="roofless")
    assert not opened.watertight
    assert "not watertight" in caplog.text
    assert opened.hydrostatics().volume == pytest.approx(hull.hydrostatics().volume, rel=1e-12)
    a, b = opened.section_at(0.0), hull.section_at(0.0)
    assert a.area == pytest.approx(b.area, rel=1e-12) and a.kind == "surface-piercing"


def test_inconsistent_winding_is_rejected(twin):
    p, _ = twin
    v, f = p.mesh()
    f = f.copy()
    f[5] = f[5, ::-1]
    with pytest.raises(ValueError, match="winding is inconsistent"):
        Hull.from_mesh(v, f, source="flipped face")


def test_inside_out_mesh_is_flipped(twin, caplog):
    p, hull = twin
    v, f = p.mesh()
    with caplog.at_level(logging.WARNING, logger="swath_fe.geometry"):
        inv = Hull.from_mesh(v, f[:, ::-1], source="inverted")
    assert "inside out" in caplog.text
    assert inv.hydrostatics().volume == pytest.approx(hull.hydrostatics().volume, rel=1e-12)


def test_bad_station_arguments(twin):
    _, hull = twin
    with pytest.raises(ValueError, match="number of stations must be >= 1, got 0"):
        hull.stations(0)
    with pytest.raises(ValueError, match="finite"):
        hull.section_at(float("nan"))


# --------------------------------------------------------------------------
# Stations and strips
# --------------------------------------------------------------------------
def test_default_midpoint_strips_cover_wetted_length(twin):
    p, hull = twin
    st = hull.stations()
    assert len(st) == 40
    dx = np.array([s.dx for s in st])
    np.testing.assert_allclose(dx, p.length / 40)
    assert st[0].x == pytest.approx(p.x0 - p.length / 2 + p.length / 80)
    explicit = hull.stations(x=[s.x for s in st])
    np.testing.assert_allclose([s.dx for s in explicit], dx, rtol=1e-12)


def test_degenerate_tips_are_dropped(gen, caplog):
    hull, _ = gen.load_config_hull(EXAMPLES / "catamaran.toml")
    x0, x1 = hull.wetted_extent
    half = 0.5 * (x1 - x0)
    assert x0 == pytest.approx(-half)
    with caplog.at_level(logging.DEBUG, logger="swath_fe.geometry"):
        tip = hull.section_at(half - 1e-3)
    assert tip.kind == "dry" and tip.section is None and tip.contours == ()
    assert "degenerate" in tip.note and "degenerate" in caplog.text
    assert 0 < tip.area < TOL.degenerate_area_rel * hull.section_at(0.0).area
    assert len(tip.all_contours) == 2  # the measured pieces are kept for inspection


@pytest.mark.parametrize("ship", ["swath_cva", "swath1", "swath4", "catamaran"])
def test_strip_volume_matches_mesh(gen, ship):
    hull, cfg = gen.load_config_hull(EXAMPLES / f"{ship}.toml")
    n = cfg["stations"]["n"]
    assert n == 40
    st = hull.stations(n)
    strip = sum(s.area * s.dx for s in st)
    assert strip == pytest.approx(hull.hydrostatics().volume, rel=0.005)


def test_swath_station_kinds(gen):
    hull, _ = gen.load_config_hull(EXAMPLES / "swath4.toml")
    st = hull.stations(40)
    kinds = [s.kind for s in st]
    assert kinds[len(kinds) // 2] == "surface-piercing"
    assert "submerged" in kinds  # main hulls beyond the strut ends
    mid = st[len(st) // 2]
    assert mid.mirror and len(mid.contours) == 1 and np.all(mid.contours[0][:, 0] > 0)


@needs_hydro
@pytest.mark.parametrize("ship", ["swath4", "catamaran"])
def test_sections_build_for_every_station(gen, ship):
    from swath_fe.hydro import Section

    hull, _ = gen.load_config_hull(EXAMPLES / f"{ship}.toml")
    for s in hull.stations(40, n_panels=40):
        if s.kind == "dry":
            assert s.section is None
        else:
            assert isinstance(s.section, Section)
            assert s.section.mirror


@needs_hydro
def test_one_route_from_station_to_section_with_explicit_panel_rules(gen):
    """Station.section and the analysis' strip rule both go through station_section.

    Station.section keeps the station's own panel count.  station_sections
    (the rule the analysis and the load-case mapping use) gives every
    station a nested panelling (every edge a multiple of
    STATION_LEVEL_MULTIPLE, at least STATION_MIN_EDGE_MULTIPLES of them, so
    the half and quarter levels nest) and every station of one topology the edge counts of that
    topology's largest girth: girth_panel_count panels (n_panels on the
    largest girth) shared by edge length."""
    from swath_fe.geometry import STATION_LEVEL_MULTIPLE, STATION_MIN_EDGE_MULTIPLES, girth_panel_count, topology

    hull, _ = gen.load_config_hull(EXAMPLES / "swath4.toml")
    wet = [s for s in hull.stations(40, n_panels=40) if s.kind != "dry"]
    own = [s.section for s in wet]
    assert all(sec.n_panels == 40 and sec.mirror for sec in own)
    routed = station_section(wet[0], n_panels=40)
    assert np.array_equal(routed.panels.midpoints, own[0].panels.midpoints)
    secs = station_sections(wet, 60)
    girth = np.array([contour_girth(s.contours) for s in wet])
    assert all(sec.nests(2) and sec.nests(4) for sec in secs)
    assert all(c % STATION_LEVEL_MULTIPLE == 0 and c >= STATION_MIN_EDGE_MULTIPLES * STATION_LEVEL_MULTIPLE
               for sec in secs for cs in sec.edge_counts for c in cs)
    groups = {}
    for i, sec in enumerate(secs):
        groups.setdefault(topology(sec), []).append(i)
    # SWATH 4: the submerged ends (one closed smooth body) and the
    # strut-and-hull stations (outer strut face, hull arc, inner face)
    assert set(groups) == {((False, 1),), ((True, 3),)}
    for key, idx in groups.items():
        assert len({secs[i].edge_counts for i in idx}) == 1, key  # one layout per topology
        big = max(idx, key=lambda i: girth[i])
        alone = station_section(wet[big], n_panels=girth_panel_count(girth[big], girth.max(), 60),
                                level_multiple=STATION_LEVEL_MULTIPLE, edge_share="length",
                                min_edge_multiples=STATION_MIN_EDGE_MULTIPLES)
        assert secs[big].edge_counts == alone.edge_counts
    piercing = secs[groups[((True, 3),)][0]]
    assert abs(piercing.panels.n - 60) <= 2 * STATION_LEVEL_MULTIPLE
    # length shares: the hull arc gets the most panels
    assert piercing.edge_counts[0][1] > piercing.edge_counts[0][0] == piercing.edge_counts[0][2]
    # An extra cut (the load-case mapping's) gets the layout of its topology
    # from the reference stations, whatever its own girth.
    x_mid = 0.5 * (wet[10].x + wet[11].x)
    cut = station_sections([hull.section_at(x_mid)], 60, reference=wet)[0]
    assert cut.edge_counts == piercing.edge_counts
    with pytest.raises(ValueError, match="edge_share"):
        station_section(wet[10], n_panels=60, level_multiple=4, edge_share="area")
    with pytest.raises(ValueError, match="min_edge_multiples"):
        station_section(wet[10], n_panels=60, level_multiple=4, min_edge_multiples=0)


@needs_hydro
def test_section_of_prismatic_twin(twin):
    _, hull = twin
    sec = hull.section_at(0.0, panel_size=0.25).section
    assert sec.mirror and sec.surface_piercing


# --------------------------------------------------------------------------
# Examples: Table 4 and regeneration
# --------------------------------------------------------------------------
@pytest.mark.parametrize("ship", ["swath_cva", "swath1", "swath4"])
def test_examples_match_table4(gen, ship):
    rows = gen.compare(EXAMPLES / f"{ship}.toml")
    assert len(rows) == 10
    # Measured: at most 0.094 % (the displacement of SWATH CVA; the
    # printed dimensions match exactly); 0.3 % is about 3x that.
    bad = [(label, ref, got) for label, _, ref, got, err in rows if abs(err) > 0.003]
    assert not bad, f"{ship}: outside 0.3 % of Table 4: {bad}"


@pytest.mark.parametrize("ship", ["swath_cva", "swath1", "swath4", "catamaran"])
def test_example_files(gen, ship):
    import tomllib

    cfg = tomllib.loads((EXAMPLES / f"{ship}.toml").read_text())
    for table in ("hull", "stations", "environment", "mass", "crossdeck", "reference"):
        assert table in cfg
    stl = EXAMPLES / cfg["hull"]["file"]
    assert stl.stat().st_size < 3e6
    # Binary STL: 80-byte header, uint32 face count, 50 bytes per face; the
    # count must be the mesh's own (a truncated or ASCII file fails here).
    data = stl.read_bytes()
    n_faces = int.from_bytes(data[80:84], "little")
    assert not data[:5].lower().startswith(b"solid") and len(data) == 84 + 50 * n_faces
    hull, _ = gen.load_config_hull(EXAMPLES / f"{ship}.toml")
    assert hull.watertight and hull.twin and hull.asymmetry <= hull.symmetry_tol


def test_wigley_catamaran_closed_form(gen):
    hull, cfg = gen.load_config_hull(EXAMPLES / "catamaran.toml")
    c = gen.CatamaranParams()
    hs = hull.hydrostatics()
    # y = (B/2)(1 - xi^2)(1 - zeta^2): block coefficient 4/9, waterplane coefficient 2/3
    assert hs.volume == pytest.approx(2 * 4 / 9 * c.length * c.beam * c.draft, rel=2e-3)
    assert hs.waterplane_area == pytest.approx(2 * 2 / 3 * c.length * c.beam, rel=2e-3)
    assert hs.vcb == pytest.approx(-3 * c.draft / 8, rel=2e-3)  # int z(1 - z^2/T^2) / int (1 - z^2/T^2)
    assert cfg["reference"]["displacement"] == pytest.approx(hs.displacement, rel=2e-3)
    assert all(s.kind == "surface-piercing" for s in hull.stations(40))


def test_reference_values_are_table4_in_si(gen):
    import json
    import tomllib

    cfg = tomllib.loads((EXAMPLES / "swath4.toml").read_text())
    ref = cfg["reference"]
    assert ref["length_overall"] == pytest.approx(287.6 * 0.3048)
    assert ref["displacement"] == pytest.approx(3960 * 1016.047)
    assert ref["waterplane_area"] == pytest.approx(2700 * 0.3048**2)
    # The transcription the generator copies: tests/reference/table4.json is
    # a byte copy of the project's shared/data/table4.json (see
    # tests/reference/README.md), so this runs the same way in CI.
    ships = json.loads((Path(__file__).parent / "reference" / "table4.json").read_text())["ships"]
    checked = 0
    for key, name in (("swath_cva", "SWATH CVA"), ("swath1", "SWATH 1"), ("swath4", "SWATH 4")):
        for k, val in ships[name].items():
            alias = {"hull_separation_cl_to_cl": "hull_separation",
                     "neutral_axis_height_above_waterline": "neutral_axis_height"}.get(k, k)
            if alias in gen.TABLE4[key]:
                assert gen.TABLE4[key][alias] == val, (key, k)
                checked += 1
    assert checked == 48  # all 16 printed quantities of each ship, not a vacuous loop


def _binary_stl(path):
    """(header + count bytes, (n, 12) float32 normals and vertices, (n,) uint16 attributes) of a binary STL."""
    raw = path.read_bytes()
    n = int(np.frombuffer(raw, dtype="<u4", count=1, offset=80)[0])
    rec = np.frombuffer(raw, dtype=np.dtype([("v", "<f4", 12), ("a", "<u2")]), count=n, offset=84)
    return raw[:84], rec["v"], rec["a"]


def test_examples_regenerate_identically(gen, tmp_path):
    # The same triangles, each coordinate within a few float32 ulps: the
    # vertices come from numpy's sin/cos, whose last bit may differ between
    # machines (SIMD code paths), so the bytes need not match, but the
    # geometry and the triangle order must.  Measured on the machine that
    # wrote the files: byte-identical.
    gen.generate(tmp_path)
    for name in ("swath_cva", "swath1", "swath4", "catamaran"):
        head_new, v_new, a_new = _binary_stl(tmp_path / f"{name}.stl")
        head_ref, v_ref, a_ref = _binary_stl(EXAMPLES / f"{name}.stl")
        assert head_new == head_ref and np.array_equal(a_new, a_ref), name
        scale = float(np.abs(v_ref).max())
        assert np.allclose(v_new, v_ref, rtol=4 * 2.0**-23, atol=4 * 2.0**-23 * scale), (
            name, float(np.abs(v_new - v_ref).max()))
        assert (tmp_path / f"{name}.toml").read_text() == (EXAMPLES / f"{name}.toml").read_text()
