"""3D backend: the wetted panel mesh, the backend setting, and the checks of
Capytaine's conventions against the strip model's.

Reference values: closed forms of the prismatic twin (tests/helpers_geometry.py)
and the hull's own hydrostatics (divergence theorem on the clipped CAD mesh,
swath_fe.geometry).  The Froude-Krylov checks compare two discretisations of
one analytic integral, so their agreement measures geometry, axes, phase and
sign conventions together.
"""

from __future__ import annotations

import collections
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from helpers_geometry import PrismaticTwin
from swath_fe.geometry import Hull
from swath_fe.hydro3d.mesh import DEFAULT_PANELS, build_panel_mesh

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def swath4_hull():
    from swath_fe.config import load_example

    hull, _, _, _ = load_example(ROOT / "examples" / "swath4.toml")
    return hull


@pytest.fixture(scope="module")
def swath4_mesh(swath4_hull):
    return build_panel_mesh(swath4_hull, 4500)


@pytest.fixture(scope="module")
def prismatic():
    pt = PrismaticTwin(length=40.0, n_arc=72)
    v, f = pt.mesh()
    return pt, Hull.from_mesh(v, f, source="prismatic twin")


def _open_edges(pm):
    """Directed edges of the half mesh used once only (holes), and the count
    of directed edges used twice (inconsistent winding)."""
    cnt = collections.Counter()
    for f in pm.faces:
        for k in range(4):
            a, b = int(f[k]), int(f[(k + 1) % 4])
            if a != b:
                cnt[(a, b)] += 1
    twice = sum(1 for c in cnt.values() if c > 1)
    open_ = [(a, b) for (a, b) in cnt if (b, a) not in cnt]
    return open_, twice


@pytest.mark.parametrize("panels", [DEFAULT_PANELS, 4500])
def test_panel_mesh_hydrostatics_swath4(swath4_hull, panels):
    """Volume, waterplane area and centre of buoyancy within 0.5 % of the
    hull's hydrostatics (CB: of the length in x, of z_B in z), at the default
    panels and at 4,500."""
    mesh = build_panel_mesh(swath4_hull, panels)
    h = swath4_hull.hydrostatics()
    pm = mesh.hydrostatics()
    length = np.ptp(swath4_hull.wetted_extent)
    assert abs(pm["volume"] / h.volume - 1) < 5e-3
    assert abs(pm["waterplane_area"] / h.waterplane_area - 1) < 5e-3
    assert abs(pm["lcb"] - h.lcb) / length < 5e-3
    assert abs(pm["vcb"] / h.vcb - 1) < 5e-3
    # about the requested size (both demihulls)
    assert 0.85 * panels < 2 * mesh.n_faces < 1.15 * panels


@pytest.mark.slow
def test_default_panels_converged_on_swath4(swath4_hull):
    """The default panel count (swath_fe.hydro3d.mesh.DEFAULT_PANELS) is
    converged for the headline loads: the restrained (incident + diffracted)
    midpoint M and V2 at lambda / B_overall = 3.5 and 4 (the 3D peak, issue
    14) within 1 % of the 4,500-panel mesh (measured 0.03-0.45 %,
    benchmarks/bench_capytaine.py --convergence), and the total M within 2 %."""
    pytest.importorskip("capytaine")
    from swath_fe.config import load_config
    from swath_fe.conventions import frequency_of_wavelength
    from swath_fe.geometry import overall_beam
    from swath_fe.hydro3d.analysis3d import analyse_3d
    from swath_fe.hydro3d.capytaine_backend import CapytaineBackend

    cfg = load_config(ROOT / "examples" / "swath4.toml")
    hull, settings, mass = cfg.hull(), cfg.settings(workers=1), cfg.mass()
    w = frequency_of_wavelength(np.array([3.5, 4.0]) * overall_beam(hull=hull), settings.g)
    got = []
    for n in (DEFAULT_PANELS, 4500):
        be = CapytaineBackend(hull, panels=n, rho=settings.rho, g=settings.g)
        got.append(analyse_3d(hull, settings, mass, w, workers=1, backend=be))
    for comp in ("M", "V2"):
        r = [sum(a.loads.by_potential("crossdeck_midpoint", comp)[s] for s in ("incident", "diffracted")) for a in got]
        assert np.all(np.abs(np.abs(r[0]) / np.abs(r[1]) - 1) < 0.01), (comp, r)
    t = [np.abs(a.loads.total("crossdeck_midpoint", "M")) for a in got]
    assert np.all(np.abs(t[0] / t[1] - 1) < 0.02), t


def test_panel_mesh_is_closed_below_the_waterline(swath4_mesh):
    """Consistently wound, no hole: the only open edges lie on z = 0, and
    the outward normals give a positive volume."""
    open_, twice = _open_edges(swath4_mesh)
    assert twice == 0
    z = swath4_mesh.vertices[:, 2]
    assert open_ and all(abs(z[a]) < 1e-9 and abs(z[b]) < 1e-9 for a, b in open_)
    assert swath4_mesh.hydrostatics()["volume"] > 0
    assert np.all(swath4_mesh.vertices[:, 1] > 0)  # port half only


def test_panel_mesh_prismatic_closed_forms(prismatic):
    """Prismatic twin: volume and waterplane area against the closed forms,
    z_B against the section centroid."""
    pt, hull = prismatic
    pm = build_panel_mesh(hull, 2000).hydrostatics()
    assert abs(pm["volume"] / pt.volume - 1) < 5e-3
    assert abs(pm["waterplane_area"] / pt.waterplane_area - 1) < 5e-3
    assert abs(pm["vcb"] / pt.z_centroid - 1) < 5e-3
    assert abs(pm["lcb"]) < 1e-9 * pt.length


def test_panel_mesh_converges(prismatic):
    """The panel volume converges with refinement: successive differences
    shrink (measured |V_1600 - V_800| = 1.0e-5 V, |V_3200 - V_1600| = 3.7e-7 V),
    to the input's polygonal volume, which lies 7.4e-4 below the closed form
    (the 72-segment arcs: a polygon's area deficit, (2 pi / n)^2 / 6 of a circle)."""
    pt, hull = prismatic
    vols = [build_panel_mesh(hull, n).hydrostatics()["volume"] / pt.volume for n in (800, 1600, 3200)]
    d1, d2 = abs(vols[1] - vols[0]), abs(vols[2] - vols[1])
    assert d1 > 0 and d2 < 0.25 * d1
    assert abs(vols[2] - 1) < 1e-3


def test_panel_mesh_bad_input(prismatic):
    _, hull = prismatic
    with pytest.raises(ValueError, match="panels = 10"):
        build_panel_mesh(hull, 10)


def test_backend_setting_in_config(tmp_path):
    """[hydro] backend reaches AnalysisSettings; a bad value names the key."""
    from swath_fe.analysis import AnalysisSettings
    from swath_fe.config import load_config

    src = (ROOT / "examples" / "swath4.toml").read_text()
    stl = (ROOT / "examples" / "swath4.stl").resolve()
    src = src.replace('file = "swath4.stl"', f'file = "{stl}"')
    # other files the example refers to, relative to its directory
    import re

    src = re.sub(r'(target_mesh\s*=\s*")([^"/]+)(")',
                 lambda m: m.group(1) + str((ROOT / "examples" / m.group(2)).resolve()) + m.group(3), src)
    # the example's own [hydro] table (its 3D check) out: this test writes its own
    src = re.sub(r"\n\[hydro\]\n(?:[^\[].*\n|\n)*?(?=\n\[)", "\n", src)
    assert "[hydro]" not in src
    p = tmp_path / "c.toml"
    p.write_text(src + '\n[hydro]\nbackend = "capytaine"\npanels = 3000\ncompare = true\n')
    s = load_config(p, check_plugins=False).settings()
    assert (s.backend, s.panels_3d, s.compare) == ("capytaine", 3000, True)
    assert AnalysisSettings(neutral_axis_height=1.0).backend == "strip"
    p.write_text(src + '\n[hydro]\nbackend = "wamit"\n')
    with pytest.raises(ValueError, match=r"hydro\.backend.*wamit"):
        load_config(p, check_plugins=False)
    with pytest.raises(ValueError, match="backend = 'wamit'"):
        AnalysisSettings(neutral_axis_height=1.0, backend="wamit")


def test_missing_capytaine_gives_a_clear_error(monkeypatch, prismatic):
    """Without the extra: an ImportError that says what to install."""
    from swath_fe.hydro3d import capytaine_backend

    monkeypatch.setitem(sys.modules, "capytaine", None)
    _, hull = prismatic
    with pytest.raises(ImportError, match=r"pip install 'swath-fe\[3d\]'"):
        capytaine_backend.CapytaineBackend(hull, panels=500)


def test_backends_are_found_by_name():
    """The built-in Capytaine backend comes from the explicit table of
    hydro3d.backend (imported on first use), not from a module that registers
    itself when imported; an unknown name is an error naming the known ones."""
    from swath_fe.hydro3d import backend, capytaine_backend

    assert backend.BUILTIN_BACKENDS["capytaine"] == (capytaine_backend.__name__, "make_backend")
    assert backend.get_backend("capytaine") is capytaine_backend.make_backend
    with pytest.raises(ValueError, match=r"backend = 'wamit': unknown backend; the backends are \['capytaine', 'strip'\]"):
        backend.get_backend("wamit")


# ---------------------------------------------------------------- Capytaine
cpt = pytest.importorskip("capytaine", reason="the 3D tests need the [3d] extra (capytaine)")


def _fk_capytaine(body, omega, dofs=("Sway", "Heave", "Roll")):
    """Froude-Krylov forces by Capytaine's own routine (its normals, its
    incident wave with wave_direction = pi/2, its force sign)."""
    from capytaine.bem.airy_waves import froude_krylov_force

    out = []
    for w in omega:
        pb = cpt.DiffractionProblem(body=body, wave_direction=math.pi / 2, omega=float(w), rho=1025.0, g=9.81)
        f = froude_krylov_force(pb)
        out.append([f[d] for d in dofs])
    return np.array(out)


def test_froude_krylov_capytaine_against_strip_prismatic(prismatic):
    """Long prismatic twin: Capytaine's FK sway, heave and roll forces equal
    the 2D section's FK times the length within 0.1 % (of each component's
    maximum over lambda / B_overall = 2 .. 20).  Flat end caps carry no
    sway, heave or roll FK, so the two integrate the same pressure over the
    same surface; this pins down axes, the incident wave's direction and
    phase, the normals' direction and the force sign of Capytaine against
    the project's.  Measured: 0.04 % at 8,000 panels against 400 2D panels
    (0.11 % at 3,000), converging at second order."""
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro3d.capytaine_backend import make_body

    pt, hull = prismatic
    b_overall = 2 * pt.yc + 2 * pt.radius
    w = np.sqrt(2 * np.pi * 9.81 / (np.geomspace(2, 20, 8) * b_overall))
    st = hull.section_at(0.0)
    sol = solve(Section(np.asarray(st.contours[0]), mirror=True, n_panels=400), w)
    f2 = sol.froude_krylov * pt.length
    body = make_body(build_panel_mesh(hull, 8000))
    f3 = _fk_capytaine(body, w)
    err = np.abs(f3 - f2).max(axis=0) / np.abs(f2).max(axis=0)
    assert np.all(err < 1e-3), err


def test_froude_krylov_swath4_both_backends_near_exact(swath4_hull, swath4_mesh):
    """SWATH 4 (tapered, strut ends): the 3D mesh (4,500 panels) and the
    strip backend (40 stations, 60 panels) integrate the incident pressure
    within 0.7 % and 2 % (of each component's maximum, lambda / B_overall
    2 .. 20) of the exact integral over the clipped CAD surface (three
    edge-midpoint points per triangle); this bounds their FK difference by
    their measured discretisation errors (trimmed SWATH 4: 3D 0.05 / 0.09 /
    0.32 %, strip 0.02 / 0.25 / 1.4 % in sway / heave / roll)."""
    from swath_fe.geometry import station_sections
    from swath_fe.geometry import KIND_DRY
    from swath_fe.hydro.strips import solve_stations
    from swath_fe.hydro3d.backend import generalized_normals, incident_pressure, integrate, strip_result
    from swath_fe.hydro3d.capytaine_backend import make_body, panels_of

    hull = swath4_hull
    w = np.sqrt(2 * np.pi * 9.81 / (np.geomspace(2, 20, 10) * 28.3464))
    t = hull.wetted_triangles
    nA = -0.5 * np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    exact = 0
    for mid in ((t[:, 0] + t[:, 1]) / 2, (t[:, 1] + t[:, 2]) / 2, (t[:, 2] + t[:, 0]) / 2):
        exact = exact + incident_pressure(mid, w, 1025.0, 9.81) @ generalized_normals(mid, nA / 3)
    scale = np.abs(exact[:, :3]).max(axis=0)
    st = [s for s in hull.stations(n=40) if s.kind != KIND_DRY]
    strips = solve_stations(station_sections(st, 60), np.array([s.x for s in st]), np.array([s.dx for s in st]), w,
                            workers=1)
    f_strip = strip_result(strips).froude_krylov[:, :3]
    body = make_body(swath4_mesh)
    f_3d = _fk_capytaine(body, w)
    pan = panels_of(body, swath4_mesh)
    # the backend's own integration equals Capytaine's routine
    f_own = integrate(pan, incident_pressure(pan.centres, w, 1025.0, 9.81))[:, :3]
    assert np.abs(f_own - f_3d).max() < 1e-9 * scale.max()
    errs = {name: np.abs(f - exact[:, :3]).max(axis=0) / scale for name, f in (("strip", f_strip), ("3d", f_3d))}
    assert np.all(errs["3d"] < 7e-3), errs
    assert np.all(errs["strip"] < 2e-2), errs


# ---------------------------------------------------------------- 3D path
TWIN = PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=48)
H_DECK = 3.0


def _strip(hull, omega, n_stations=8):
    from swath_fe.analysis import AnalysisSettings, analyse
    from swath_fe.mass import MassConfig

    s = AnalysisSettings(neutral_axis_height=H_DECK, n_stations=n_stations, n_panels=48, omega=np.asarray(omega),
                         adapt=False, workers=1)
    return analyse(hull, s, MassConfig(z_g=-1.0))


@pytest.fixture(scope="module")
def twin_hull():
    v, f = TWIN.mesh()
    return Hull.from_mesh(v, f, source="prismatic twin")


def test_panel_path_on_strip_panels_reproduces_the_strip_pipeline():
    """The backend interface carries everything the loads need: motions and
    cut loads computed by swath_fe.hydro3d from the strip backend's panel
    pressures equal those of swath_fe.motions / swath_fe.cut_loads on a tapered
    hull (SWATH 4), to round-off, for every cut, source and station."""
    from swath_fe.analysis import analyse
    from swath_fe.config import load_example
    from swath_fe.hydro3d.analysis3d import cut_loads_3d, solve_motions
    from swath_fe.hydro3d.backend import strip_result

    hull, s, m, _ = load_example(ROOT / "examples" / "swath4.toml", omega=np.linspace(0.4, 1.4, 4), adapt=False,
                                 workers=1, n_stations=12)
    a = analyse(hull, s, m)
    sr = strip_result(a.strips)
    # station by station: each section's five pressures, then the pitch and
    # yaw ones, -x p_heave and +x p_sway (the strip motions heave - x xi5, sway + x xi6)
    at = 0
    for x, sol in zip(a.strips.x, a.strips.solutions):
        p, n = sol.pressure, sol.pressure.shape[2]
        assert np.array_equal(sr.pressure[:, :5, at:at + n], p)
        assert np.array_equal(sr.pressure[:, 5, at:at + n], -x * p[:, 3])
        assert np.array_equal(sr.pressure[:, 6, at:at + n], x * p[:, 2])
        at += n
    assert at == sr.pressure.shape[2]
    mot = solve_motions(sr, a.mass, extra_pitch_restoring=s.rho * s.g * a.hydrostatics.volume * a.hydrostatics.vcb)
    assert np.abs(mot.rao - a.motions.rao).max() < 1e-10 * np.abs(a.motions.rao).max()
    L = cut_loads_3d(sr, a.mass, mot, a.settings.cuts)
    scale = np.abs(a.loads.per_length).max(axis=(1, 2, 3), keepdims=True)
    assert np.abs(L.per_length - a.loads.per_length).max() < 1e-10 * scale.max()
    assert np.abs(L.integrated - a.loads.integrated).max() < 1e-10 * np.abs(a.loads.integrated).max()


@pytest.fixture(scope="module")
def twin3d(twin_hull):
    """Capytaine on a small prismatic twin (about 1,000 panels), two waves."""
    from swath_fe.analysis import AnalysisSettings
    from swath_fe.hydro3d.analysis3d import analyse_3d
    from swath_fe.mass import MassConfig

    b = 2 * TWIN.yc + 2 * TWIN.radius
    w = np.sqrt(2 * np.pi * 9.81 / (np.array([3.0, 6.0]) * b))
    s = AnalysisSettings(neutral_axis_height=H_DECK, n_stations=8, panels_3d=1000)
    return analyse_3d(twin_hull, s, MassConfig(z_g=-1.0), w)


def test_3d_free_body_cuts_balance(twin3d):
    """P and Q free bodies give the same load when the 3D motions solve the
    3D equations (same panels, hydrostatic quadrature and mass elements)."""
    L = twin3d.loads
    assert np.abs(L.from_p - L.from_q).max() < 1e-8 * np.abs(L.from_p).max()


def test_3d_midpoint_symmetry_rules(twin3d):
    """At the midpoint V2 and M see only the even (heave, pitch) motions and
    V3 only the odd ones (sway, roll, yaw), on the y-symmetric 3D mesh."""
    L = twin3d.loads
    tot = {c: np.abs(L.total("crossdeck_midpoint", c)).max() for c in ("V2", "V3", "M")}
    for comp, odd in (("V2", True), ("M", True), ("V3", False)):
        parts = L.by_potential("crossdeck_midpoint", comp)
        names = ("sway", "roll", "yaw") if odd else ("heave", "pitch")
        for n in names:
            assert np.abs(parts[n]).max() < 1e-9 * tot[comp], (comp, n)
    # and the five-source split adds up to the total
    for comp in ("V2", "V3", "M"):
        s5 = sum(L.by_source("crossdeck_midpoint", comp).values())
        assert np.allclose(s5, L.total("crossdeck_midpoint", comp), rtol=1e-12, atol=0)


def test_3d_distribution_along_x_integrates_to_the_total(twin3d):
    L = twin3d.loads
    dx = twin3d.mass.dx
    assert np.allclose(np.tensordot(dx, L.per_length, axes=(0, 1)), L.integrated, rtol=1e-12, atol=1e-9)


def test_haskind_in_3d(twin3d):
    """Exciting forces from the diffraction pressures equal the Haskind
    relation F_i = F_FK,i + rho int phi_i dphi_I/dn dS from the radiation
    potentials alone (normals into the body), within 1 % of each force's
    maximum for sway and roll, and for heave (whose exciting force nearly
    cancels on a SWATH section) within 2 % of its hydrostatic scale
    rho g A_wp, at 1,000 panels (measured 0.26 %, 1.4 %, 0.56 %)."""
    r = twin3d.hydro
    pan = r.panels
    w = r.omega
    K = w**2 / r.g
    phi_i = -1j * r.g / w[:, None] * np.exp(K[:, None] * pan.centres[:, 2] + 1j * K[:, None] * pan.centres[:, 1])
    dphi = phi_i * (1j * K[:, None] * pan.normals[:, 1] + K[:, None] * pan.normals[:, 2])
    phik = r.pressure[:, 2:] / (1j * w[:, None, None] * r.rho)
    fh = r.froude_krylov + r.rho * np.einsum("wkn,wn,n->wk", phik, dphi, pan.areas)
    scale = np.abs(r.excitation)[:, :3].max(axis=0)
    scale[1] = r.rho * r.g * twin3d.mesh.hydrostatics()["waterplane_area"]
    err = np.abs(fh - r.excitation)[:, :3].max(axis=0) / scale
    assert err[0] < 0.01 and err[2] < 0.01 and err[1] < 0.02, err


def test_3d_coefficients_symmetric(twin3d):
    """A_ij = A_ji and B_ij = B_ji (reciprocity) to the discretisation."""
    r = twin3d.hydro
    for M in (r.added_mass, r.damping):
        asym = np.abs(M - np.transpose(M, (0, 2, 1))).max()
        assert asym < 2e-3 * np.abs(M).max()


def test_cli_run_compare_writes_both_backends(tmp_path, capsys):
    """`swath-fe run --compare` on a small twin: summary.json carries the
    hydro3d block (schema-valid) with both backends and the peak table, and
    the report shows the strip-against-3D sections."""
    import json

    import jsonschema

    from swath_fe import cli
    from swath_fe.pipeline import SUMMARY_SCHEMA_PATH

    sys.path.insert(0, str(ROOT / "tests"))
    from helpers_cases import write_twin_stl
    from test_cli import make_case

    stl = write_twin_stl(tmp_path / "hull.stl")
    cfg = make_case(tmp_path, stl, extra="\n[hydro]\npanels = 600\nn_frequencies = 4\n")
    out = tmp_path / "out"
    code = cli.main(["run", str(cfg), "--out", str(out), "--workers", "1", "--compare", "-q"])
    _, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads((out / "summary.json").read_text())
    jsonschema.Draft202012Validator(json.loads(Path(SUMMARY_SCHEMA_PATH).read_text())).validate(doc)
    h3 = doc["hydro3d"]
    assert h3["backends"] == ["strip", "capytaine"] and len(h3["omega"]) == 4
    m = h3["loads"]["crossdeck_midpoint"]["M"]
    assert len(m["strip"]["abs"]) == len(m["capytaine"]["abs"]) == 4
    rows = {(r["location"], r["component"]): r for r in h3["peaks"]}
    r = rows[("crossdeck_midpoint", "M")]
    assert r["peak_3d"] > 0 and r["strip_peak"] > 0 and r["ratio"] == pytest.approx(r["strip_peak"] / r["peak_3d"])
    html = (out / "report.html").read_text()
    assert "Strip theory against 3D" in html
    # both backends' hydrodynamic databases, in Capytaine's layout, on their own frequencies
    import xarray as xr
    from capytaine.io.xarray import merge_complex_values

    d3 = merge_complex_values(xr.open_dataset(out / "hydrodynamics_3d.nc", engine="h5netcdf"))
    assert d3.attrs["backend"] == "capytaine" and d3.attrs["model"] == "3d"
    np.testing.assert_allclose(d3.omega.values, h3["omega"], rtol=1e-12)
    # heave-heave radiation damping is positive (energy radiated away)
    assert np.all(d3.radiation_damping.sel(radiating_dof="Heave", influenced_dof="Heave").values > 0)
    d2 = merge_complex_values(xr.open_dataset(out / "hydrodynamics.nc", engine="h5netcdf"))
    assert d2.attrs["backend"] == "strip" and list(d2.radiating_dof.values) == list(d3.radiating_dof.values)


@pytest.mark.slow
def test_long_prismatic_twin_mid_length_loads_approach_2d():
    """A 480 m (24 overall beams) prismatic twin in 3D: the restrained
    (incident + diffracted) midpoint M and V2 per metre at mid-length agree
    with the 2D section values (the strip model of a prismatic hull is the
    2D section times the length) within 3 % at lambda / B_overall = 4.25
    and 8 (measured, 6,000 panels: M 1.94 % and 0.58 %, V2 2.72 % and
    2.35 %): the 2D problem is the limit of the 3D one far from the ends.
    Half that length is not enough on the sharp 2D diffraction peak: a
    240 m body is 12.6 % (M) and 13.2 % (V2) off at 4.25 with 3,000 panels
    and 11.5 % and 11.8 % with 6,000 (so it is not the panelling), while at
    8 it is within 1 % and 3 % -- the end effects reach farther along the
    hull near the peak.  (The motions are whole-body and keep 3D end
    effects, so the totals are not compared.)"""
    from swath_fe.analysis import AnalysisSettings, analyse
    from swath_fe.hydro3d.analysis3d import analyse_3d
    from swath_fe.mass import MassConfig

    pt = PrismaticTwin(length=480.0, n_arc=72)
    v, f = pt.mesh()
    hull = Hull.from_mesh(v, f, source="long prismatic twin")
    b = 2 * pt.yc + 2 * pt.radius
    w = np.sqrt(2 * np.pi * 9.81 / (np.array([8.0, 4.25]) * b))  # increasing, as the analysis sorts them
    s = AnalysisSettings(neutral_axis_height=4.0, n_stations=25, n_panels=60, omega=w, adapt=False, workers=1,
                         panels_3d=6000)
    mass = MassConfig(z_g=-1.0)
    a = analyse(hull, s, mass)
    a3 = analyse_3d(hull, s, mass, w, cuts=a.settings.cuts, ship=a.mass)
    assert np.allclose(a.omega, w) and np.allclose(a3.omega, w)
    mid = int(np.argmin(np.abs(a.mass.x)))
    i = a.loads.index("crossdeck_midpoint")
    for comp in ("M", "V2"):
        k = ("V2", "V3", "M").index(comp)
        h2 = a.loads.per_length[i, mid, :, :2, k].sum(axis=-1)
        h3 = a3.loads.per_length[i, mid, :, :2, k].sum(axis=-1)
        rel = np.abs(h3 - h2) / np.abs(h2)
        assert np.all(rel < 0.03), (comp, rel)


def test_3d_frequencies_on_a_pool_and_on_dask_match_in_process(twin_hull):
    """Frequencies are independent tasks: a 2-process local pool and a Dask
    LocalCluster give the in-process pressures (to round-off: the workers
    run single-threaded BLAS), with progress per frequency."""
    from swath_fe.hydro3d.capytaine_backend import CapytaineBackend

    be = CapytaineBackend(twin_hull, panels=400)
    w = [0.6, 0.9, 1.2]
    ref = be.solve(w)
    seen = []
    pool = be.solve(w, workers=2, callback=lambda d, n: seen.append((d, n)))
    assert seen[-1] == (3, 3)
    scale = np.abs(ref.pressure).max()
    assert np.abs(pool.pressure - ref.pressure).max() < 1e-9 * scale
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        dk = be.solve(w, scheduler=client)
    assert np.abs(dk.pressure - ref.pressure).max() < 1e-9 * scale


def test_pickled_backend_carries_its_built_body(twin_hull, monkeypatch):
    """A pool worker gets the body built in the parent (with Capytaine's cached
    face centres, normals and areas) instead of rebuilding it; its pressures are
    bitwise those of the parent's own solve, and the unpickled backend never
    calls make_body."""
    import pickle

    from swath_fe.hydro3d import capytaine_backend as cb

    be = cb.CapytaineBackend(twin_hull, panels=400)
    be._setup()
    clone = pickle.loads(pickle.dumps(be))
    assert clone._solver is None and clone._body is not None

    def no_rebuild(*a, **k):
        raise AssertionError("the worker rebuilt the body")

    monkeypatch.setattr(cb, "make_body", no_rebuild)
    p_parent = be.solve_one(0.9)[0]
    p_worker = clone.solve_one(0.9)[0]
    assert np.array_equal(p_parent, p_worker)
    # a backend pickled before its set-up still builds the body where it runs
    fresh = pickle.loads(pickle.dumps(cb.CapytaineBackend(twin_hull, panels=400)))
    assert fresh._body is None and "panels" not in fresh.__dict__
