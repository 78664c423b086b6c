"""Pressure mapping on a CAD-like mesh (issue 24): a hand-made twin hull, fore-aft
symmetric, tapered over 2 m at each end, its parallel body meshed with 36 m sliver
triangles, in millimetres with the origin at the stern; the same triangles are the FE
target.  The reference is the same surface meshed finely and uniformly (rings every
0.5 m: every face of both meshes lies on the same ruled surface, since the tapers scale
the section linearly and the parallel body is a prism).

Checked:

* far points at BOTH ends: the 10 stations (x = 2 .. 38 m) miss the tapers, the target
  has far points at the stern and at the bow, and the mapping cuts sections in both
  taper intervals, after which no point is far;
* large faces: the slivers (and the 2 m taper faces, which span several extra
  sections) get the refined rule and nodal moment forces, and the pre-balance residual
  (force and moment) equals the fine mesh's within 1 % of the pressure resultant and
  of the pressure moment (measured: 0.07 % and 0.5 % at phase 0, 0.05 % at phase 90).
  Without the refinement the sliver mesh's moment residual is off by ~50 %: the test
  can fail;
* the warning on the large residual names its causes (far points, large faces, surge)
  with their shares and says what to do.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest

from swath_fe.analysis import AnalysisSettings, analyse
from swath_fe.geometry import Hull
from swath_fe.loadcases import TargetMesh, build_load_cases, quadrature, regular_cases
from swath_fe.loadcases.contour_search import far_points
from swath_fe.loadcases.quadrature import face_quadrature, large_face_moment_forces, refined_quadrature
from swath_fe.loadcases.section_data import frequency_data
from swath_fe.mass import MassConfig

L, TAPER = 40.0, 2.0  # m: length, taper length at each end
YC, B, T, FB = 6.0, 1.5, 2.0, 1.5  # m: demihull centre, half beam, draft, freeboard
TIP = 0.25  # section scale at the tips
N_RING = 24  # points around a section
MM = 1000.0


def _ring() -> np.ndarray:
    """Port section outline (y, z), counter-clockwise seen from +x, m: a superellipse."""
    t = np.linspace(0.0, 2 * np.pi, N_RING, endpoint=False)
    c, s = np.cos(t), np.sin(t)
    y = B * np.sign(c) * np.sqrt(np.abs(c))
    z = np.where(s < 0, T, FB) * np.sign(s) * np.sqrt(np.abs(s))
    return np.column_stack([YC + y, z])


def _scale(x):
    return np.interp(x, [0.0, TAPER, L - TAPER, L], [TIP, 1.0, 1.0, TIP])


def twin_hull(xs) -> tuple[np.ndarray, np.ndarray]:
    """Both demihulls: rings at ``xs`` (the section scaled about (YC, 0)), each quad
    between rings as two triangles, the ends closed by fans; outward normals, in m."""
    r = _ring()
    pts, tri = [], []
    for x in xs:
        s = _scale(x)
        pts += [[x, YC + s * (y - YC), s * z] for y, z in r]
    n, m = N_RING, len(xs)
    for i in range(m - 1):
        for j in range(n):
            a, b = i * n + j, i * n + (j + 1) % n
            c, d = (i + 1) * n + (j + 1) % n, (i + 1) * n + j
            tri += [[a, b, c], [a, c, d]]
    c0, c1 = len(pts), len(pts) + 1
    pts += [[xs[0], YC, 0.0], [xs[-1], YC, 0.0]]
    for j in range(n):
        tri += [[c0, (j + 1) % n, j], [c1, (m - 1) * n + j, (m - 1) * n + (j + 1) % n]]
    port, f = np.array(pts), np.array(tri)
    stbd = port * [1.0, -1.0, 1.0]
    return np.vstack([port, stbd]), np.vstack([f, f[:, ::-1] + len(port)])


SLIVER_XS = np.array([0.0, TAPER, L - TAPER, L])
FINE_XS = np.linspace(0.0, L, 81)


@pytest.fixture(scope="module")
def analysis():
    v, f = twin_hull(SLIVER_XS)
    hull = Hull.from_mesh(v * MM, f, units="mm", source="hand-made twin (mm, origin at the stern)")
    st = AnalysisSettings(neutral_axis_height=1.0, n_stations=10, n_panels=40, n_frequencies=6,
                          lambda_over_bm=(0.5, 6.0), workers=1, adapt=False)
    return analyse(hull, st, MassConfig(z_g=0.0))


def target(xs) -> TargetMesh:
    """The FE target: the same triangles, millimetres converted to m as target_units does."""
    v, f = twin_hull(xs)
    return TargetMesh(points=(v * MM) * 1e-3, cells=[("tri", f)])


@pytest.fixture(scope="module")
def cases(analysis):
    return regular_cases(omega=[analysis.omega[2]], phases_deg=(0.0, 90.0))


@pytest.fixture(scope="module")
def mapped(analysis, cases):
    out = {}
    for name, xs in (("sliver", SLIVER_XS), ("fine", FINE_XS)):
        rec = _Records()
        logging.getLogger("swath_fe.loadcases").addHandler(rec)
        try:
            out[name] = (build_load_cases(analysis, target(xs), cases), rec.messages)
        finally:
            logging.getLogger("swath_fe.loadcases").removeHandler(rec)
    return out


class _Records(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.messages = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def test_far_points_at_both_ends_get_sections_and_none_remain(analysis, mapped):
    xs = np.array([s.x for s in analysis.stations])
    assert xs.min() == pytest.approx(2.0) and xs.max() == pytest.approx(38.0)  # stations miss the tapers
    for name, (cs, _) in mapped.items():
        info = cs.metadata["mapping_sections"]
        extra = np.array(info["x"])
        assert info["far_before"] > 0 and info["far_after"] == 0, (name, info)
        # sections in both taper intervals, mirror images of each other (fore-aft symmetric hull)
        aft, fwd = np.sort(extra[extra < xs.min()]), np.sort(extra[extra > xs.max()])
        assert aft.size >= 4 and fwd.size == aft.size, (name, extra)
        assert np.allclose(aft, L - fwd[::-1], atol=1e-3)
    # the far points were at both ends before the sections (the analysis' own stations)
    mesh = target(SLIVER_XS)
    qp, qf, _ = face_quadrature(mesh)
    fd = frequency_data(analysis, analysis.omega[:1])
    far = far_points(fd, qp, mesh.face_normals[qf])
    assert (qp[far, 0] < 2.0).sum() > 0 and (qp[far, 0] > 38.0).sum() == (qp[far, 0] < 2.0).sum()


def _pre(cs):
    return [c.definition["balance"]["pre_balance"] for c in cs.cases]


def test_slivers_give_the_fine_meshs_pre_balance_residual(mapped):
    sliver, fine = mapped["sliver"][0], mapped["fine"][0]
    lf = sliver.metadata["large_faces"]
    assert lf["n_faces"] >= 96  # 2 demihulls x 24 x 2 slivers of 36 m, and the 2 m taper faces
    for a, b in zip(_pre(sliver), _pre(fine)):
        pf = np.linalg.norm(b["pressure_force"])
        pm = np.linalg.norm(b["pressure_moment"])
        df = np.linalg.norm(np.subtract(a["residual_force"], b["residual_force"])) / pf
        dm = np.linalg.norm(np.subtract(a["residual_moment"], b["residual_moment"])) / pm
        assert df < 0.01 and dm < 0.01, (df, dm)
        assert np.linalg.norm(np.subtract(a["pressure_force"], b["pressure_force"])) < 0.01 * pf
        print(f"pre-balance residual sliver - fine: force {df:.2e} of |P|, moment {dm:.2e} of |M_p|")
    # every case stays balanced after the inertia relief
    for c in sliver.cases:
        assert c.equilibrium.relative_residual < 1e-12


def test_without_the_refinement_the_slivers_moment_is_wrong(analysis, cases, mapped, monkeypatch):
    """The control: one pressure per sliver at its three (c + v)/2 points, no nodal moment
    forces; the moment residual then differs from the fine mesh's by far more than 1 %."""
    # the rule lives with the quadrature (large_face_divisions reads it there)
    monkeypatch.setattr(quadrature, "LARGE_FACE_SECTIONS", 10**9)
    coarse = build_load_cases(analysis, target(SLIVER_XS), cases)
    assert "large_faces" not in coarse.metadata
    worst = 0.0
    for a, b in zip(_pre(coarse), _pre(mapped["fine"][0])):
        dm = np.linalg.norm(np.subtract(a["residual_moment"], b["residual_moment"])) / np.linalg.norm(b["pressure_moment"])
        worst = max(worst, dm)
    assert worst > 0.1, worst


def test_the_residual_warning_names_its_causes_and_what_to_do(mapped):
    cs, messages = mapped["sliver"]
    warn = [m for m in messages if "before the balance" in m]
    assert len(warn) == 1, messages  # one warning per case set, for the worst case
    w = warn[0]
    for words in ("surge", "far points", "large faces", "[stations] n", "split them in the FE mesh"):
        assert words in w, w
    causes = [p.get("causes") for p in _pre(cs)]
    assert all(c and c["far_points"]["n_faces"] > 0 and c["large_faces"]["n_faces"] > 0 for c in causes)
    # the shares are of the pressure resultant: between 0 and (about) 1
    assert all(0 < c["far_points"]["force_relative"] < 1.5 for c in causes)


@pytest.mark.parametrize("n", [4, 16])
def test_refined_rule_and_moment_forces_on_one_long_triangle(n):
    """A 36 m triangle under a linearly varying pressure p = c0 + c . x: the refined rule's
    mean pressure gives the exact force (the centroid rule is exact for linear p), and the
    face's mean pressure plus its nodal moment forces give the exact moment,
    -A (p(c) c + 1/12 sum_i d_i (c . d_i)) x n with d_i = v_i - centroid (the triangle's
    second moment); the forces of the moment part sum to zero."""
    v = np.array([[2.0, 1.0, -1.0], [38.0, 1.2, -0.8], [38.0, 1.0, -1.5]])
    mesh = TargetMesh(points=v, cells=[("tri", np.array([[0, 1, 2]]))])
    qp, qf, qw, nodes, shape = refined_quadrature(mesh, np.array([n]))
    c0, cvec = 1.0e4, np.array([300.0, -50.0, 80.0])
    pq = (c0 + qp @ cvec)[None, :].astype(complex)
    pf = np.bincount(qf, weights=qw * pq[0].real, minlength=1)[None, :].astype(complex)
    va = mesh.face_vector_areas[0]
    A, nrm, cen = np.linalg.norm(va), va / np.linalg.norm(va), v.mean(axis=0)
    assert pf[0, 0].real == pytest.approx(c0 + cen @ cvec, rel=1e-13)
    F = large_face_moment_forces(mesh, pq, pf, qf, qw, nodes, shape)[0].real
    assert np.abs(F.sum(axis=0)).max() < 1e-9 * c0 * A
    d = v - cen
    first = A * ((c0 + cen @ cvec) * cen + sum(di * (cvec @ di) for di in d) / 12.0)  # integral of x p dA
    exact = -np.cross(first, nrm)
    got = np.cross(cen, -pf[0, 0].real * va) + np.cross(v, F).sum(axis=0)
    # the centroid rule on n^2 sub-triangles misses their own second moments: 1/n^2 of the
    # variation part exactly (measured 6.25 % at n = 4)
    assert np.linalg.norm(got - exact) < 1.01 / n**2 * np.linalg.norm(exact - np.cross(cen, -pf[0, 0].real * va))


def test_spectral_cases_keep_the_large_face_moment_forces(analysis):
    """The spectral cases of the sliver mesh, made again from their compact complex data,
    equal the cases build_load_cases makes at the same unit waves (0 and 90 deg), moment
    forces of the large faces included: without ``extra_nodal_force`` their nodal forces
    would miss those forces and the cases would not balance."""
    from swath_fe.loadcases import spectral_load_cases

    tgt = target(SLIVER_XS)
    w = float(analysis.omega[2])
    sp = spectral_load_cases(analysis, tgt, omegas=[w])
    assert sp.spectral.extra_nodal_force is not None  # the slivers carry moment forces
    ref = build_load_cases(analysis, tgt, regular_cases(omega=[w], phases_deg=(0.0, 90.0)), balance=True,
                           include_static=False)
    for got, want in zip(sp.cases, ref.cases):
        scale = np.abs(want.nodal_force).max()
        np.testing.assert_allclose(got.nodal_force, want.nodal_force, rtol=0, atol=1e-12 * scale)
        np.testing.assert_array_equal(got.face_pressure, want.face_pressure)
        P = np.linalg.norm(got.equilibrium.pressure_force)
        assert np.linalg.norm(got.equilibrium.residual_force) < 1e-12 * P
