"""FE load cases from 3D pressures: the mapping of a 3D backend's panel
pressures onto FE target faces (swath_fe.hydro3d.fe_pressure).

Checks by physics and by construction:

* a point at a panel's collocation point takes exactly that panel's total
  pressure (incident, diffracted, motions x radiation, hydrostatic);
* a point inside a thin strut, with its outward normal, takes the panel of
  its own face, not the nearer panel of the opposite face;
* the mapped pressure's resultant on the hull's own CAD mesh (the default FE
  target of a run, about 50,000 wetted triangles) equals the 3D panel
  integral of the same pressure: port demihull sideload, vertical force and
  roll moment, whole-ship sway and heave force and roll moment: forces within
  1.5 % of the larger of that body's and the demihull's resultant force,
  roll moments within 2.5 % of the demihull's.
  Measured on SWATH 4 (largest over the two waves): forces 1.0 %, roll moment
  2.05 % at the default 3,084 panels; 0.7 % and 1.2 % at 4,864; 2.6 % and
  4.2 % at 1,500.  The difference is the panels' geometry against the CAD
  surface (each FE face takes its nearest panel's piecewise-constant
  pressure), and it shrinks at about second order in the panel size;
* nothing above the calm waterline.

The 3D solution is SWATH 4 (examples/swath4.toml) at the default panels and
two wavelengths (lambda / B_overall = 3.5, the 3D peak of M, and 6).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("capytaine")

ROOT = Path(__file__).resolve().parents[1]
LAMBDA_OVER_B = (3.5, 6.0)


@pytest.fixture(scope="module")
def swath4_3d():
    from swath_fe.config import load_config
    from swath_fe.conventions import frequency_of_wavelength
    from swath_fe.geometry import overall_beam
    from swath_fe.hydro3d.analysis3d import analyse_3d
    from swath_fe.hydro3d.capytaine_backend import CapytaineBackend

    cfg = load_config(ROOT / "examples" / "swath4.toml")
    hull, st = cfg.hull(), cfg.settings(workers=1)
    w = frequency_of_wavelength(np.array(LAMBDA_OVER_B) * overall_beam(hull=hull), st.g)
    be = CapytaineBackend(hull, rho=st.rho, g=st.g)  # the default panels
    return hull, analyse_3d(hull, st, cfg.mass(), w, workers=1, backend=be)


def _resultant(p, centres, normal_area_in, mask):
    """(n_omega, 3): F_y, F_z and M_x about the origin of pressures p (n_omega, n)."""
    F = p[:, mask] @ normal_area_in[mask]
    M = p[:, mask] @ np.cross(centres[mask], normal_area_in[mask])
    return np.column_stack([F[:, 1], F[:, 2], M[:, 0]])


def test_points_at_the_collocation_points_take_the_panel_pressure(swath4_3d):
    from swath_fe.hydro3d.fe_pressure import panel_total_pressure, pressure_at

    _, a3 = swath4_3d
    pan = a3.hydro.panels
    exact = panel_total_pressure(a3.hydro, a3.motions.rao)
    got, parts = pressure_at(a3.hydro, a3.motions.rao, pan.centres, -pan.normals, components=True)
    assert np.abs(got - exact).max() <= 1e-12 * np.abs(exact).max()
    total = sum(v for k, v in parts.items() if k != "total")
    assert np.abs(total - got).max() <= 1e-12 * np.abs(got).max()
    # the radiation parts are the motions times the unit-mode pressures
    assert np.abs(parts["heave"] - a3.motions.rao[:, 1:2] * a3.hydro.pressure[:, 3]).max() \
        <= 1e-12 * np.abs(parts["heave"]).max()


def test_points_inside_a_thin_strut_take_their_own_face(swath4_3d):
    """Points moved from the outer strut face's panels 60 % of the strut's
    thickness toward the inner face take an outer-face panel when their
    outward normal is given (their own one away from the strut ends, where
    an end panel of the same face can be nearer); without the normal most of
    them take a nearer inner-face panel."""
    from swath_fe.hydro3d.fe_pressure import panel_of_points

    hull, a3 = swath4_3d
    pan = a3.hydro.panels
    c, n_out = pan.centres, -pan.normals
    # port strut, outer face: normal about +y, between the waterline and 1 m down
    outer = np.flatnonzero(pan.port & (n_out[:, 1] > 0.95) & (c[:, 2] > -1.0))
    inner = pan.port & (n_out[:, 1] < -0.95) & (c[:, 2] > -1.0)
    assert outer.size > 10 and inner.sum() > 10
    thickness = np.median(c[outer, 1]) - np.median(c[inner, 1])
    assert 0.5 < thickness < 5.0
    q = c[outer] - [0.0, 0.6 * thickness, 0.0]
    idx, _ = panel_of_points(a3.hydro, q, n_out[outer])
    assert np.all(np.einsum("nc,nc->n", n_out[idx], n_out[outer]) >= 0.0)  # never the opposite face
    assert np.mean(idx == outer) > 0.9
    blind, _ = panel_of_points(a3.hydro, q)
    assert np.mean(n_out[blind, 1] < -0.9) > 0.5


def test_mapped_3d_pressure_resultant_on_the_hull_mesh_matches_the_panel_integral(swath4_3d):
    from swath_fe.hydro3d.fe_pressure import panel_total_pressure, pressure_at
    from swath_fe.loadcases import TargetMesh

    hull, a3 = swath4_3d
    pan = a3.hydro.panels
    ref_p = panel_total_pressure(a3.hydro, a3.motions.rao)
    v, f = hull.vertices, hull.faces
    wet = v[f][:, :, 2].min(axis=1) < 0.0
    used, inv = np.unique(f[wet], return_inverse=True)
    target = TargetMesh(points=v[used], cells=[("tri", inv.reshape(-1, 3))])
    c, n, A = target.face_centres, target.face_normals, target.face_areas
    p, far = pressure_at(a3.hydro, a3.motions.rao, c, n, return_far=True)
    assert far.mean() < 0.05
    fe_nA = -n * A[:, None]  # the container's pressure pushes into the hull
    for label, fe_mask, pan_mask in (("port", c[:, 1] > 0, pan.port),
                                     ("ship", np.ones(len(A), bool), np.ones(pan.n, bool))):
        got = _resultant(p, c, fe_nA, fe_mask)
        ref = _resultant(ref_p, pan.centres, pan.normals * pan.areas[:, None], pan_mask)
        port = _resultant(ref_p, pan.centres, pan.normals * pan.areas[:, None], pan.port)
        # the larger of this body's and the demihull's resultant force (the ship's nearly cancel in long waves)
        f_scale = np.maximum(np.hypot(np.abs(ref[:, 0]), np.abs(ref[:, 1])), np.hypot(np.abs(port[:, 0]),
                                                                                     np.abs(port[:, 1])))
        err_f = np.abs(got[:, :2] - ref[:, :2]).max(axis=1) / f_scale
        err_m = np.abs(got[:, 2] - ref[:, 2]) / np.abs(port[:, 2])  # the ship's M_x nearly cancels
        assert np.all(err_f < 0.015) and np.all(err_m < 0.025), (label, err_f, err_m)


def test_no_pressure_above_the_waterline(swath4_3d):
    from swath_fe.hydro3d.fe_pressure import pressure_at

    _, a3 = swath4_3d
    pts = np.array([[0.0, 8.0, 0.5], [10.0, -8.0, 2.0], [0.0, 8.0, -0.5]])
    p = pressure_at(a3.hydro, a3.motions.rao, pts)
    assert np.all(p[:, :2] == 0) and np.all(np.abs(p[:, 2]) > 0)


def test_3d_analysis_answers_at_any_frequency(swath4_3d):
    """Analysis3D.at: on its own frequencies it reproduces the analysis'
    motions and cut loads (recomputed from the stored pressures); between
    them it solves the frequency, and a second request reuses that solution."""
    _, a3 = swath4_3d
    r = a3.at(a3.omega[::-1])
    assert r.on_grid
    assert np.abs(r.motions.rao - a3.motions.rao[::-1]).max() <= 1e-12 * np.abs(a3.motions.rao).max()
    assert np.abs(r.loads.integrated - a3.loads.integrated[:, ::-1]).max() <= 1e-12 * np.abs(a3.loads.integrated).max()
    w = float(np.mean(a3.omega))
    r1 = a3.at(w)
    assert not r1.on_grid and r1.hydro.pressure.shape == (1, 7, a3.hydro.panels.n)
    m = np.abs(r1.loads.total("crossdeck_midpoint", "M"))[0]
    ends = np.abs(a3.loads.total("crossdeck_midpoint", "M"))
    assert 0.3 * ends.min() < m < 3 * ends.max()
    r2 = a3.at([w, a3.omega[0]])
    assert r2.on_grid and np.array_equal(r2.hydro.pressure[0], r1.hydro.pressure[0])
