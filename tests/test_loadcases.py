"""Load cases on an FE target: wave cases, design waves, pressure mapping, inertia,
equilibrium, balancing and the FE mesh readers.

The hull is the small prismatic twin of tests/test_analysis.py (4 stations, 40
panels per demihull), so the strip model equals the 2D model times the length and
the mapped pressure can be checked against the section solver's forces.  The target
is a structured quad mesh of the same cylinder + strut outline (finer strut walls
than the hull mesh, 10 divisions along x), with normals out of the hull.
"""

import dataclasses
import math

import meshio
import numpy as np
import pytest

import figures_measured as fm
from helpers_geometry import PrismaticTwin, _mirror_ring
from swath_fe.analysis import AnalysisSettings, analyse
from swath_fe.geometry import Hull
from swath_fe.hydro.resonance import Resonance
from swath_fe.loadcases import (
    TargetMesh,
    build_load_cases,
    design_wave,
    inertia_loads,
    phase_set,
    pressure_transfer,
    read_target_mesh,
    regular_cases,
    response_at,
)
from swath_fe.loadcases.balance import pressure_resultant_residual
from swath_fe.mass import MassConfig
from swath_fe.motions import section_matrices
from swath_fe.statistics import SeaState

TWIN = PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=120)


@pytest.fixture(scope="module")
def analysis():
    v, f = TWIN.mesh()
    hull = Hull.from_mesh(v, f, source="prismatic twin")
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=4, n_panels=40, n_frequencies=16,
                          lambda_over_bm=(0.4, 8.0), workers=1, adapt=False)  # 6 .. 120 m
    return analyse(hull, st, MassConfig(z_g=-1.0))


def twin_ring():
    """Port outline (y, z), CCW: the helper's arc, strut walls subdivided every ~0.17 m."""
    arc = TWIN.port_ring()[:TWIN.n_arc + 1]
    yo, yi = TWIN.yc + TWIN.width / 2, TWIN.yc - TWIN.width / 2
    zs = np.concatenate([np.linspace(arc[-1, 1], 0.0, 16)[1:], np.linspace(0.0, TWIN.top, 5)[1:]])
    return np.vstack([arc, np.column_stack([np.full(zs.size, yo), zs]),
                      np.column_stack([np.full(zs.size, yi), zs[::-1]])[:-1]])


def structured_mesh(nx=10, **kw) -> TargetMesh:
    """Both demihulls as quads over x in [-20, 20], normals out of the hull (no end caps)."""
    xs = np.linspace(-TWIN.length / 2, TWIN.length / 2, nx + 1)
    pts, quads, off = [], [], 0
    for ring in (twin_ring(), _mirror_ring(twin_ring())):
        n = len(ring)
        pts.append(np.array([[x, y, z] for x in xs for (y, z) in ring]))
        for i in range(nx):
            for j in range(n):
                j1 = (j + 1) % n
                quads.append([off + i * n + j, off + i * n + j1, off + (i + 1) * n + j1, off + (i + 1) * n + j])
        off += len(pts[-1])
    return TargetMesh(points=np.vstack(pts), cells=[("quad", np.array(quads))], **kw)


@pytest.fixture(scope="module")
def mesh():
    return structured_mesh()


def _integrate(mesh, P):
    """Force (y, z) and roll moment of face pressures P (n_w, n_faces) on the structure."""
    va, cen = mesh.face_vector_areas, mesh.face_centres
    f = -P[:, :, None] * va[None]
    return np.stack([f[..., 1].sum(1), f[..., 2].sum(1),
                     (cen[None, :, 1] * f[..., 2] - cen[None, :, 2] * f[..., 1]).sum(1)], axis=1)


def _section_forces(analysis, model):
    """Solver's force on the section per unit length x L: excitation + radiation + hydrostatic."""
    sol, sm = analysis.strips.solutions[0], analysis.mass.sections[0]
    eta = analysis.motions_2d.rao if model == "2d" else analysis.motions.local_2d(0.0)
    _, _, H = section_matrices(sm, sol, sol.rho, sol.g)
    gn = sol.panels.generalized_normals() * sol.panels.lengths[:, None]
    Frad = np.einsum("wkp,pi->wik", sol.pressure[:, 2:5, :], gn)
    return (sol.excitation + np.einsum("wik,wk->wi", Frad, eta) + eta @ H.T) * TWIN.length


# --------------------------------------------------------------------------------------
# Pressure mapping
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", ["2d", "strip"])
def test_mapped_pressure_integrates_to_the_section_forces(analysis, mesh, model):
    # Tolerance 2.5 % of each component's largest value over the grid.  Its origin:
    # the solver integrates piecewise-constant panel pressures (40 panels per
    # demihull) while the target integrates the linear interpolant between
    # collocation points with one point per face (faceting of 0.04 m arcs and 0.17 m
    # strut walls).  Measured with the strip panel rule (12, 24, 12 panels on strut
    # wall, arc, strut wall): sway force 1.67 % at the one wavelength 7.3 m and at
    # most 0.26 % at the other 15, heave 0.20 %, roll 0.85 % (the previous rule,
    # 7, 25, 7: 0.8, -, 0.9 %).
    err = fm.mapped_pressure(analysis, mesh, model)  # the validation page's figure (tests/figures_measured.py)
    assert np.all(err < 0.025), err


def test_incident_part_is_analytic_and_dry_points_are_zero(analysis):
    pts = np.array([[0.0, 6.4, -1.0], [3.0, -5.6, -0.3], [-25.0, 6.0, -5.5], [1.0, 6.4, 0.5], [0.0, -6.4, 2.0]])
    w = analysis.omega[[2, 9]]
    total, parts = pressure_transfer(analysis, pts, omega=w, components=True)
    K = w**2 / 9.81
    exact = 1025.0 * 9.81 * np.exp(K[:, None] * pts[None, :, 2] + 1j * K[:, None] * pts[None, :, 1])
    wet = pts[:, 2] <= 0
    assert np.allclose(parts["incident"][:, wet], exact[:, wet], rtol=1e-13, atol=0)
    assert np.all(total[:, ~wet] == 0) and np.all(parts["incident"][:, ~wet] == 0)
    assert np.allclose(sum(parts[k] for k in ("incident", "diffraction", "sway", "heave", "roll", "hydrostatic")),
                       total)
    # hydrostatic part -rho g (xi3 + y xi4 - x xi5) at the point itself
    xi = analysis.motions.rao[[2, 9]]
    hs = -1025 * 9.81 * (xi[:, 1:2] + xi[:, 2:3] * pts[None, :, 1] - xi[:, 3:4] * pts[None, :, 0])
    assert np.allclose(parts["hydrostatic"][:, wet], hs[:, wet])


def test_off_grid_frequencies_are_resolved_exactly(analysis):
    pts = np.array([[0.0, 6.4, -1.0], [5.0, -7.5, -4.0], [-8.0, 6.0, -5.5]])
    w0 = analysis.omega[5]
    on = pressure_transfer(analysis, pts, omega=[w0])
    off = pressure_transfer(analysis, pts, omega=[w0 * (1 + 1e-9)])  # forces the re-solve path
    assert np.allclose(off, on, rtol=1e-6)
    F_on = inertia_loads(analysis, pts, np.ones(3), omega=[w0])
    F_off = inertia_loads(analysis, pts, np.ones(3), omega=[w0 * (1 + 1e-9)])
    assert np.allclose(F_off, F_on, rtol=1e-6)


def test_design_frequency_is_solved_once(analysis, mesh, monkeypatch):
    """The design wave's refined frequency lies off the grid; the design wave
    and the load cases at that frequency share one solve (Analysis.at caches
    on the frequency's exact bits and the model)."""
    import swath_fe.analysis as an

    fresh = dataclasses.replace(analysis)  # same analysis, empty answer cache
    solved = []
    real = an.solve_stations

    def counting(sections, x, dx, omega, **kw):
        solved.append((len(sections), np.array(omega, dtype=float)))
        return real(sections, x, dx, omega, **kw)

    monkeypatch.setattr(an, "solve_stations", counting)
    dw = design_wave(fresh, cut="crossdeck_midpoint", component="M", level=5.0e6)
    assert dw.definition["peak_search"]["parabolic_refinement"]
    assert not np.any(np.abs(fresh.omega - dw.omega) <= 1e-12 * dw.omega)  # off the grid
    cs = build_load_cases(fresh, mesh, [dw] + phase_set(omega=dw.omega, amplitude=dw.amplitude, step_deg=90.0,
                                                        g=9.81, name="p"), model="strip")
    assert all(c.definition["frequency_source"] == "re-solved" for c in cs.cases)
    # one solve of the stations at the design frequency (plus, if the mapping
    # needed them, one of its extra sections)
    stations = [w for n, w in solved if n == len(fresh.stations)]
    assert len(stations) == 1 and stations[0].tolist() == [dw.omega]
    assert len(solved) == 1 + bool(cs.metadata["mapping_sections"]["x"])
    assert fresh.at([dw.omega]) is fresh.at(np.array([dw.omega]))
    assert fresh.at([dw.omega], model="2d") is not fresh.at([dw.omega])


def test_inertia_loads_rigid_body(analysis):
    pts = np.array([[2.0, 1.0, -3.0]])
    F = inertia_loads(analysis, pts, [10.0], model="strip")
    xi = analysis.motions.rao
    w2 = analysis.omega**2
    x, y, z = pts[0]
    s = np.stack([z * xi[:, 3] - y * xi[:, 4], xi[:, 0] - z * xi[:, 2] + x * xi[:, 4],
                  xi[:, 1] + y * xi[:, 2] - x * xi[:, 3]], axis=1)
    gb = np.stack([9.81 * xi[:, 3], -9.81 * xi[:, 2], 0 * xi[:, 0]], axis=1)
    assert np.allclose(F[:, 0], 10.0 * (w2[:, None] * s + gb))


# --------------------------------------------------------------------------------------
# Wave cases and design waves
# --------------------------------------------------------------------------------------
def test_phase_set_and_regular_cases():
    cs = phase_set(wavelength=60.0)
    assert [c.phase_deg for c in cs] == [30.0 * k for k in range(12)]
    assert len({c.name for c in cs}) == 12 and all(c.definition["series"] == "phase" for c in cs)
    w = math.sqrt(2 * math.pi * 9.81 / 60.0)
    assert all(c.omega == pytest.approx(w) and c.definition["wavelength"] == pytest.approx(60.0) for c in cs)
    two = regular_cases(omega=[0.8, 1.2], amplitude=2.0, phases_deg=(0, 90))
    assert len(two) == 4 and {c.definition["type"] for c in two} == {"regular_wave"}
    assert all(c.definition["amplitude"] == 2.0 and "phase" in c.definition for c in two)
    with pytest.raises(ValueError, match="exactly one"):
        regular_cases(omega=1.0, wavelength=10.0)


@pytest.mark.filterwarnings("ignore:.*of the wave energy")
def test_design_wave_phase_amplitude_and_level(analysis):
    level = 5.0e6
    dw = design_wave(analysis, cut="crossdeck_midpoint", component="M", level=level)
    d = dw.definition
    assert d["type"] == "design_wave" and d["target"] == {"cut": "crossdeck_midpoint", "component": "M", "unit": "N m"}
    # The frequency is at (or refined around) the grid maximum of |H|.
    H = np.abs(analysis.loads.total("crossdeck_midpoint", "M"))
    i = int(np.argmax(H))
    assert analysis.omega[max(i - 1, 0)] <= dw.omega <= analysis.omega[min(i + 1, H.size - 1)]
    # Independent evaluation of the response at the design frequency: a new
    # analysis of the same hull and mass solved at exactly that frequency
    # (design_wave refines the peak with response_at; this does not use it).
    v, f = TWIN.mesh()
    again = analyse(Hull.from_mesh(v, f, source="prismatic twin"),
                    dataclasses.replace(analysis.settings, omega=np.array([dw.omega]), adapt=False),
                    MassConfig(z_g=-1.0))
    X = again.loads.total("crossdeck_midpoint", "M")[0]
    assert response_at(analysis, [dw.omega], cut="crossdeck_midpoint", component="M")[0] == pytest.approx(X, rel=1e-12)
    assert abs(X) >= H[i] * (1 - 1e-9)  # the refined peak is not below the grid maximum
    theta = np.radians(np.arange(0.0, 360.0, 0.25))
    r = (dw.amplitude * X * np.exp(-1j * theta)).real
    r_design = (dw.amplitude * X * np.exp(-1j * dw.theta)).real
    assert r_design >= r.max() - 1e-9 * abs(r).max()
    assert r_design == pytest.approx(level, rel=1e-9)
    # Level from the most probable maximum in a sea state.
    ss = SeaState("pierson-moskowitz", 1.0, duration=3 * 3600.0)
    dm = design_wave(analysis, component="M", sea_state=ss)
    assert dm.definition["level_source"] == "most_probable_maximum"
    assert dm.amplitude * abs(X) == pytest.approx(dm.definition["statistics"]["mpm"], rel=1e-9)
    assert dm.definition["sea_state"]["hs"] == 1.0 and dm.definition["duration"] == 10800.0
    # A (fake) near-trapped resonance at the peak is skipped unless asked for.
    w_p = float(analysis.omega[i])
    res = Resonance(omega=w_p, q_factor=w_p / 0.02, pole=complex(w_p, -0.01), symmetry="even",
                    wavelength=2 * math.pi * 9.81 / w_p**2)
    a_res = dataclasses.replace(analysis, resonances=(res,))
    skip = design_wave(a_res, component="M", level=level)
    assert abs(skip.omega - w_p) > 0.04
    assert skip.definition["peak_search"]["excluded_resonances"]
    keep = design_wave(a_res, component="M", level=level, include_resonances=True)
    assert keep.omega == pytest.approx(dw.omega)


# --------------------------------------------------------------------------------------
# Load cases and equilibrium
# --------------------------------------------------------------------------------------
def _series_residual(case_set):
    """Max over each phase series of |residual| / max |pressure resultant|."""
    out = []
    for cases in case_set.phase_series().values():
        pf = max(np.linalg.norm(c.equilibrium.pressure_force) for c in cases)
        pm = max(np.linalg.norm(c.equilibrium.pressure_moment) for c in cases)
        rf = max(np.linalg.norm(c.equilibrium.residual_force) for c in cases)
        rm = max(np.linalg.norm(c.equilibrium.residual_moment) for c in cases)
        out.append((rf / pf, rm / pm))
    return np.array(out)


def test_load_cases_hydro_masses_2d_residual_and_balance(analysis, mesh):
    wcs = phase_set(omega=[analysis.omega[4], analysis.omega[10]], step_deg=30.0)
    cs = build_load_cases(analysis, mesh, wcs, model="2d", masses="hydro", balance=False)
    assert len(cs) == 24 and cs.face_pressure_complex.shape == (2, mesh.n_faces)
    assert cs.metadata["masses"]["nodal_total_kg"] == pytest.approx(analysis.mass.total_mass, rel=1e-12)
    # Unbalanced: the residual is the mapping's discretization error against the
    # solver's panel (midpoint-rule) forces that the equations of motion use.
    # Measured with 40 panels per demihull, one level: force 0.5-0.6 % of the largest
    # pressure resultant of the phase series, roll moment 0.6 % (omega[4]) and 5.5 %
    # (omega[10], where the net roll moment is a small difference of the two
    # demihulls'); with 80 panels the latter falls to 2.2 % (it converges with the
    # section panelling).  With the default Richardson extrapolation (20/40 panels;
    # the pressures carry the extrapolated resultants): force 0.3-0.5 %, roll moment
    # 0.1 % and 8.7 %.
    res = _series_residual(cs)
    assert np.all(res[:, 0] < 0.02) and np.all(res[:, 1] < 0.10), res
    # Dry faces carry nothing; every case records its definition.
    dry = (mesh.points[np.asarray(mesh.cells[0][1])][:, :, 2] >= 0).all(axis=1)
    assert dry.any() and all(np.all(c.face_pressure[dry] == 0) for c in cs)
    c0 = cs.cases[0]
    assert c0.definition["type"] == "regular_wave" and c0.definition["model"] == "2d"
    assert c0.definition["phase_deg"] == 0.0
    # Balanced against the target's own (distributed) mass: residual at rounding level.
    bal = build_load_cases(analysis, mesh, wcs, model="2d", masses="hydro", balance=True)
    for c in bal:
        rf, rm = pressure_resultant_residual(c)
        assert rf < 1e-12 and rm < 1e-12  # measured 3.2e-14
    # The pressures do not depend on the balance.
    assert np.array_equal(bal.cases[5].face_pressure, cs.cases[5].face_pressure)
    # Balancing is the default, and each balanced case records the residual it removed:
    # exactly the unbalanced case's own residual (pressure + motion inertia).
    default = build_load_cases(analysis, mesh, wcs[:3], model="2d", masses="hydro")
    for c_def, c_bal, c_un in zip(default.cases, bal.cases, cs.cases):
        assert c_def.definition["balance"]["applied"]
        assert np.array_equal(c_def.nodal_force, c_bal.nodal_force)
        pre = c_bal.definition["balance"]["pre_balance"]
        eq = c_un.equilibrium
        assert np.allclose(pre["residual_force"], eq.residual_force, rtol=1e-12, atol=1e-9 * eq.load_scale)
        assert np.allclose(pre["residual_moment"], eq.residual_moment, rtol=1e-12, atol=1e-9 * eq.load_scale * 10)
        assert pre["force_relative"] == pytest.approx(pressure_resultant_residual(c_un)[0], rel=1e-9)
        assert pre["moment_relative"] == pytest.approx(pressure_resultant_residual(c_un)[1], rel=1e-9)
        assert c_un.definition["balance"]["pre_balance"]["force_relative"] == pytest.approx(pre["force_relative"])


def test_load_cases_mesh_masses_balance_and_nodal(analysis):
    cs, nodal, rf, rm = fm.balanced_mesh_mass_cases(analysis)  # the validation page's figure
    assert rf < 1e-12 and rm < 1e-12  # measured 5.5e-14
    m = cs.mesh
    for c in cs:
        assert c.definition["balance"]["applied"] and c.definition["frequency_source"] == "re-solved"
        p_n = nodal[c.name]
        assert p_n.shape == (m.n_nodes,)
        assert np.abs(p_n).max() <= np.abs(c.face_pressure).max() * (1 + 1e-12)
    wcs = regular_cases(omega=1.3, phases_deg=(0.0, 90.0), amplitude=1.5)
    # Without balance the steel shell alone does not balance the water pressure.
    unbal = build_load_cases(analysis, m, wcs, masses="mesh", balance=False)
    assert pressure_resultant_residual(unbal.cases[0])[0] > 0.5


def test_inward_normals_are_flipped_and_mixed_ones_rejected(analysis, mesh):
    wc = regular_cases(omega=analysis.omega[6])
    ref = build_load_cases(analysis, mesh, wc, model="2d")
    flipped = TargetMesh(points=mesh.points, cells=[("quad", np.asarray(mesh.cells[0][1])[:, ::-1])])
    cs = build_load_cases(analysis, flipped, wc, model="2d")
    assert cs.metadata["normals_flipped"] is True
    assert np.allclose(cs.cases[0].face_pressure, ref.cases[0].face_pressure)
    with pytest.raises(ValueError, match="normals point INTO the hull"):
        build_load_cases(analysis, flipped, wc, model="2d", fix_normals=False)
    q = np.asarray(mesh.cells[0][1]).copy()
    q[::3] = q[::3, ::-1]
    with pytest.raises(ValueError, match="inconsistently oriented"):
        build_load_cases(analysis, TargetMesh(points=mesh.points, cells=[("quad", q)]), wc)


def test_export_of_mapped_cases(analysis, mesh, tmp_path):
    from swath_fe.exporters import export

    cs = build_load_cases(analysis, mesh, phase_set(omega=analysis.omega[6], step_deg=120), model="2d")
    export(cs, tmp_path, formats=["hdf5"])
    assert (tmp_path / "manifest.json").exists()


# --------------------------------------------------------------------------------------
# Readers
# --------------------------------------------------------------------------------------
PTS = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0.5]], dtype=float)


def _check_small(tm, ids=True):
    assert tm.n_nodes == 5 and tm.n_faces == 2
    assert [t for t, _ in tm.cells] == ["tri", "quad"]
    assert np.allclose(np.sort(tm.points, axis=0), np.sort(PTS, axis=0))
    assert tm.face_areas.sum() == pytest.approx(1.0 + 0.5 * math.sqrt(1.25))
    if ids:
        assert sorted(tm.element_ids.tolist()) == [7, 8]


def test_read_inp(tmp_path):
    p = tmp_path / "m.inp"
    p.write_text("** test\n*HEADING\nsmall\n*NODE, NSET=ALL\n1, 0., 0., 0.\n2, 1., 0., 0.\n3, 1., 1., 0.\n"
                 "4, 0., 1., 0.\n5, 2., 0., 0.5\n*ELEMENT, TYPE=S4R, ELSET=DECK\n8, 1, 2, 3,\n 4\n"
                 "*ELEMENT, TYPE=S3, ELSET=WING\n7, 2, 5, 3\n*ELSET, ELSET=BOTH\nDECK, 7\n"
                 "*SHELL SECTION, ELSET=BOTH, MATERIAL=STEEL\n0.01\n*MATERIAL, NAME=STEEL\n*DENSITY\n7850.\n")
    tm = read_target_mesh(p)
    _check_small(tm)
    assert set(tm.cell_sets) == {"DECK", "WING", "BOTH"} and len(tm.cell_sets["BOTH"]) == 2
    assert np.allclose(tm.thickness, 0.01) and tm.density == 7850.0
    bad = tmp_path / "bad.inp"
    bad.write_text("*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=C3D8\n1, 1, 1, 1, 1, 1, 1, 1, 1\n")
    with pytest.raises(ValueError, match=r"bad\.inp:3: unsupported element type TYPE=C3D8"):
        read_target_mesh(bad)
    bad.write_text("*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n*ELEMENT, TYPE=S3\n1, 1, 2, 9\n")
    with pytest.raises(ValueError, match=r"bad\.inp:5: element 1 refers to node 9"):
        read_target_mesh(bad)
    bad.write_text("*NODE\n1, 0, nan, 0\n")
    with pytest.raises(ValueError, match=r"bad\.inp:2: y coordinate of node 1 is not finite"):
        read_target_mesh(bad)


def test_read_bdf_small_large_free(tmp_path):
    f8 = lambda *v: "".join(f"{str(x):<8s}" for x in v) + "\n"  # noqa: E731
    small = ("SOL 101\nCEND\nBEGIN BULK\n$ small field\n" + f8("GRID", 1, 0, "0.", "0.", "0.")
             + f8("GRID", 2, "", "1.", "0.", "0.") + f8("GRID", 3, "", "1.", "1.", "0.")
             + f8("GRID", 4, "", "0.", "1.", "0.") + f8("GRID", 5, "", "2.", "0.", "5.-1")
             + f8("CQUAD4", 8, 1, 1, 2, 3, 4) + f8("CTRIA3", 7, 2, 2, 5, 3)
             + f8("PSHELL", 1, 100, ".012") + f8("PSHELL", 2, 100, ".012")
             + f8("MAT1", 100, "2.1+11", "", "0.3", "7850.") + "ENDDATA\n")
    p = tmp_path / "s.bdf"
    p.write_text(small)
    tm = read_target_mesh(p)
    _check_small(tm)
    assert np.allclose(tm.thickness, 0.012) and tm.density == 7850.0 and set(tm.cell_sets) == {"pid_1", "pid_2"}
    large = ("BEGIN BULK\n"
             + "".join(f"GRID*   {i + 1:>16d}{'':16s}{x:>16.8f}{y:>16.8f}\n*       {z:>16.8f}\n"
                       for i, (x, y, z) in enumerate(PTS))
             + "CQUAD4,8,1,1,2,3,4\nCTRIA3,7,1,2,5,3\nENDDATA\n")
    p2 = tmp_path / "l.bdf"
    p2.write_text(large)
    _check_small(read_target_mesh(p2))
    free = "".join(f"GRID,{i + 1},,{x},{y},{z}\n" for i, (x, y, z) in enumerate(PTS)) + \
        "CQUAD4,8,1,1,2,3,4\nCTRIA3,7,1,2,5,3\nCONM2,99,5,,250.0\n"
    p3 = tmp_path / "f.bdf"
    p3.write_text(free)
    tm3 = read_target_mesh(p3)
    _check_small(tm3)
    assert tm3.nodal_mass.sum() == 250.0
    bad = tmp_path / "bad.bdf"
    bad.write_text(free + "CHEXA,20,1,1,2,3,4,5,1\n")
    with pytest.raises(ValueError, match=r"bad\.bdf:9: unsupported element card CHEXA"):
        read_target_mesh(bad)
    bad.write_text("GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCTRIA3,1,1,1,2,3\n")
    with pytest.raises(ValueError, match=r"bad\.bdf:3 \(CTRIA3 1\): element 1 refers to node 3"):
        read_target_mesh(bad)
    bad.write_text("GRID,1,,0.,inf,0.\n")
    with pytest.raises(ValueError, match=r"bad\.bdf:1 \(GRID 1\): y coordinate of node 1 is not finite"):
        read_target_mesh(bad)
    bad.write_text("GRID,1,,0.,abc,0.\n")
    with pytest.raises(ValueError, match=r"bad\.bdf:1: X2 of GRID 1 'abc' is not a number"):
        read_target_mesh(bad)


@pytest.mark.parametrize("ext,fmt", [(".msh", "gmsh22"), (".vtu", "vtu")])
def test_read_meshio_formats(tmp_path, ext, fmt):
    m = meshio.Mesh(PTS, [("triangle", np.array([[1, 4, 2]])), ("quad", np.array([[0, 1, 2, 3]]))],
                    cell_data={"thickness": [np.array([0.02]), np.array([0.02])]} if fmt == "vtu" else {})
    p = tmp_path / f"m{ext}"
    meshio.write(p, m, file_format=fmt)
    tm = read_target_mesh(p)
    _check_small(tm, ids=False)
    if fmt == "vtu":
        assert np.allclose(tm.thickness, 0.02)
    bad = meshio.Mesh(PTS, [("tetra", np.array([[0, 1, 2, 4]]))])
    pb = tmp_path / f"bad{ext}"
    meshio.write(pb, bad, file_format=fmt)
    with pytest.raises(ValueError, match=rf"bad\{ext}: unsupported cell types \['tetra'\]"):
        read_target_mesh(pb)
    pts = PTS.copy()
    pts[2, 0] = np.nan
    meshio.write(pb, meshio.Mesh(pts, [("quad", np.array([[0, 1, 2, 3]]))]), file_format=fmt)
    with pytest.raises(ValueError, match=rf"bad\{ext}: point 2 has non-finite coordinates"):
        read_target_mesh(pb)
