"""Hull pressures and inertia loads on an FE target mesh, and load cases from them.

Pressure (theory.md section 2), per unit wave amplitude at a hull point (x, y, z)::

    p = rho g exp(K z + i K y)                          incident, ANALYTIC at the point
      + p_D(x; y, z)                                    diffraction, interpolated
      + sum_k eta_k(x) p_k(x; y, z)                     radiation (sway, heave, roll)
      - rho g (xi3 + y xi4 - x xi5)                     hydrostatic change, at the point

with ``eta(x) = T(x) xi`` the local section motions of the strip model
(sway ``xi2 + x xi6``, heave ``xi3 - x xi5``, roll ``xi4``), or ``eta = xi`` and
``xi5 = xi6 = 0`` for the report's 2D model.  Positive ``p`` pushes INTO the hull,
which is the container's sign for ``face_pressure``.

Interpolation rules of the section pressures ``p_D`` and ``p_k`` (i w rho phi of the
section solver, known at the panel collocation points of each station):

* **along x**: linear between the two stations that bracket the point; a point
  before the first or after the last station uses that station's section unchanged
  (no extrapolation): the strip model has no information beyond its end stations,
  and the nearest section is its best estimate there (end caps and the tapered ends
  of a hull that lie outside the station range get that section's pressure at the
  nearest contour point);
* **along the contour**: the point's (y, z) is projected onto the station's panel
  polyline of its own side (panels of the demihull at y > 0 for points with y > 0,
  the others for y <= 0; all panels when that side has none), and the pressure is
  interpolated linearly in arc length between the collocation points of the two
  panels around the projection (constant beyond the first/last collocation point of
  an open contour, periodic on a closed one).  With point normals given, panels whose
  outward normal faces away from the point's normal are penalized, which picks the
  right face of a thin strut for points off the moulded surface.

Points above the calm waterline (z > 0) get zero: linear theory has no dynamic
pressure above the mean wetted surface.

Frequencies: the section pressures and motions are the analysis' own answer at the
requested frequencies (:meth:`swath_fe.analysis.Analysis.at`, cached): the stored
solutions on the grid, at any other frequency the stations solved exactly with the
analysis' panels, settings and mass model (no interpolation in frequency).  The extra
mapping sections (:func:`with_mapping_sections`) are cut and solved by the analysis too
(:meth:`~swath_fe.analysis.Analysis.cut_sections`): this module never calls the solver.

Inertia (theory.md section 4): a point of mass m carries the d'Alembert force plus the
dynamic part of gravity in body axes,

    f = m (-a + g_b),   a = -omega^2 s,   s = t + theta x r,   g_b = (g xi5, -g xi4, 0),

with ``t = (0, xi2, xi3)`` and ``theta = (xi4, xi5, xi6)`` (2D: ``xi5 = xi6 = 0``).  The
static weight ``m (0, 0, -g)`` and the static buoyancy ``-rho g z`` are excluded by
default (they balance each other for a floating hull and an FE user usually has them
in a separate still-water case); :func:`build_load_cases` adds both with
``include_static=True``.

The 3D model (``model='3d'``, with a 3D backend's
:class:`~swath_fe.hydro3d.analysis3d.Analysis3D` as ``analysis_3d``): the
pressure is the 3D panel solution's at each point
(:func:`swath_fe.hydro3d.fe_pressure.pressure_at`: the nearest panel facing the
point's way for the diffraction and radiation pressures, the incident and
hydrostatic parts exact at the point, zero above z = 0), with the 3D motions
(modes 2..6, their roll viscously damped like the strip model's) for the
radiation, hydrostatic and inertia terms; the inertia formula, the mass model
(the strip analysis' mass elements, which the 3D motions are solved with), the
balancing and the exporters are the same.  No mapping sections are cut: the
3D panels cover the whole wetted hull.

Imports: numpy/scipy, :mod:`swath_fe.analysis` (public names only: the
analysis answers at any frequency), :mod:`swath_fe.hydro3d.fe_pressure` (the
3D panel pressures at points), and its siblings :mod:`.cases` and
:mod:`.container` (one way: neither imports this module).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from swath_fe.analysis import check_model
from swath_fe.hydro3d.fe_pressure import MAPPING_RULE_3D, panel_of_points, pressure_at

from .cases import WaveCase, as_case_list, check_load_case_model, roll_damping_note
from .container import LoadCase, LoadCaseSet, TargetMesh
from .section_data import FrequencyData, SectionPressure, as_points, frequency_data
from .contour_search import (
    DISTANCE_WARN_FRACTION,
    far_points,
    section_geometries,
    slot_projections,
    slot_weights,
    station_weights,
)
from .pressure import MAPPING_RULE, pressure_at_points, pressure_transfer
from .mapping_sections import with_mapping_sections

LOG = logging.getLogger(__name__)
#: Orientation check: faces whose transverse normal is clearly opposite
#: (cosine < -0.5) to the section contour's outward normal count as inward.
#: All inward (outward share below OUTWARD_FLIP_MAX) -> the whole mesh is flipped;
#: an inward share above INWARD_ERROR_MIN otherwise -> error (mixed orientation).
OUTWARD_FLIP_MAX = 0.05
INWARD_ERROR_MIN = 0.01


# --------------------------------------------------------------------------------------
# Inertia loads
# --------------------------------------------------------------------------------------
def rigid_displacement(fd: FrequencyData, points: np.ndarray):
    """(n_omega, n, 3) complex displacement s and (n_omega, 3) dynamic gravity g_b."""
    xi = fd.rao
    x, y, z = points.T
    xi2, xi3, xi4, xi5, xi6 = (xi[:, k][:, None] for k in range(5))
    s = np.stack([xi5 * z - xi6 * y, xi2 + xi6 * x - xi4 * z, xi3 + xi4 * y - xi5 * x], axis=-1)
    gb = np.stack([fd.g * xi[:, 3], -fd.g * xi[:, 2], np.zeros(xi.shape[0], dtype=complex)], axis=-1)
    return s, gb


def inertia_forces(fd: FrequencyData, points: np.ndarray, masses: np.ndarray) -> np.ndarray:
    """(n_omega, n, 3) complex, N per m of wave amplitude: ``m (-a + g_b)`` of point
    masses ``masses`` (n,) kg at ``points`` (n, 3) m (see :func:`inertia_loads`)."""
    s, gb = rigid_displacement(fd, points)
    w2 = (fd.omega**2)[:, None, None]
    return masses[None, :, None] * (w2 * s + gb[:, None, :])


def inertia_loads(analysis, node_points, node_masses, *, omega=None, model: str = "strip",
                  analysis_3d=None) -> np.ndarray:
    """Nodal inertia and dynamic-gravity forces per unit wave amplitude.

    ``f = m (-a + g_b)`` with the rigid-body acceleration ``a = -omega^2 s`` at each
    node (``s = (z xi5 - y xi6, xi2 - z xi4 + x xi6, xi3 + y xi4 - x xi5)``; 2D model:
    sway, heave, roll only) and ``g_b = (g xi5, -g xi4, 0)``.  Static weight and
    buoyancy are not included (see :func:`build_load_cases`, ``include_static``).

    Parameters
    ----------
    analysis : Analysis
    node_points : (n, 3) float, m
    node_masses : (n,) float, kg
    omega : (n_omega,) float, rad/s, optional (default: the analysis grid)
    model : {'strip', '2d', '3d'}
    analysis_3d : Analysis3D, optional
        The 3D backend's analysis, for ``model='3d'`` (its motions, modes 2..6).

    Returns
    -------
    (n_omega, n, 3) complex, N per m of wave amplitude
    """
    pts = as_points(node_points, "node_points")
    m = np.asarray(node_masses, dtype=float).reshape(-1)
    if m.size != pts.shape[0]:
        raise ValueError(f"node_masses has length {m.size} but node_points has {pts.shape[0]} rows")
    if not np.all(np.isfinite(m)) or np.any(m < 0):
        raise ValueError("node_masses must be finite and >= 0 kg")
    return inertia_forces(frequency_data(analysis, omega, model=model, analysis_3d=analysis_3d), pts, m)


# --------------------------------------------------------------------------------------
# Mass models on the target
# --------------------------------------------------------------------------------------
def hydro_mass_points(analysis) -> tuple[np.ndarray, np.ndarray]:
    """The analysis' mass model as point masses: (n, 3) positions and (n,) kg.

    Each station's :meth:`SectionMass.elements` (kg/m) times its strip width, at the
    station's x.  Their sum is ``analysis.mass.total_mass``.
    """
    pts, ms = [], []
    for sm, x, dx in zip(analysis.mass.sections, analysis.mass.x, analysis.mass.dx):
        y, z, m = sm.elements()
        pts.append(np.column_stack([np.full_like(y, x), y, z]))
        ms.append(m * dx)
    return np.vstack(pts), np.concatenate(ms)


class _NodeHull:
    """The convex hull of the target's nodes, for the points the nodes cannot
    enclose (qhull, computed on first use)."""

    def __init__(self, nodes: np.ndarray):
        self.nodes = nodes
        self._done = False
        self.eq = None
        self.vertices = None

    def outside(self, p: np.ndarray, tol: float) -> bool | None:
        """Whether p lies outside the hull (None: the nodes span no volume)."""
        if not self._done:
            from scipy.spatial import ConvexHull, QhullError

            self._done = True
            try:
                h = ConvexHull(self.nodes)
                self.eq, self.vertices = h.equations, np.asarray(h.vertices)
            except (QhullError, ValueError):  # a flat or degenerate node cloud
                pass
        if self.eq is None:
            return None
        return bool(np.max(self.eq[:, :3] @ p + self.eq[:, 3]) > tol)


def distribute_lp(points: np.ndarray, nodes: np.ndarray, *, k0: int = 16, k_max: int = 2048):
    """Weights that move point loads to mesh nodes preserving sum and first moment.

    For each point p the weights w_j >= 0 on nearby nodes satisfy ``sum w_j = 1`` and
    ``sum w_j (r_j - r_p) = 0`` while minimizing the spread ``sum w_j |r_j - r_p|^2``
    (a small linear programme; candidates are the k nearest nodes, doubled until the
    point lies in their convex hull).  A force F at p moved as ``w_j F`` then keeps
    both its resultant and its moment about any point exactly; a mass m moved as
    ``w_j m`` keeps total mass and first moments (CG) exactly, and raises the second
    moments by the spread.  Points outside the convex hull of all nodes (a deck mass
    above a wetted-hull target) get the non-negative least-squares weights instead,
    which put the point at its projection on that hull, and their first-moment
    error is reported.

    Cost: a point outside the nodes' convex hull is recognised by the hull's
    facet equations (qhull, once) and its least-squares weights are solved over
    the hull's vertices only, the same weights as over every node; doubling k
    up to all nodes, with a linear programme at each step, took minutes on a
    1 M-face target.  Inside the hull, k stops at ``k_max``; beyond it the
    hull's vertices join the candidates, which then enclose the point.

    Returns
    -------
    W : scipy.sparse.csr_matrix (n_points, n_nodes)
    moment_error : (n_points,) float, m: |sum w_j r_j - r_p|
    """
    from scipy.optimize import linprog, nnls
    from scipy.sparse import csr_matrix
    from scipy.spatial import cKDTree

    tree = cKDTree(nodes)
    n = nodes.shape[0]
    hull = _NodeHull(nodes)
    tol = 1e-9 * max(1.0, float(np.ptp(nodes, axis=0).max()))
    b = np.array([1.0, 0.0, 0.0, 0.0])

    def lp(p, nb):
        d = nodes[nb] - p
        res = linprog(np.sum(d * d, axis=1), A_eq=np.vstack([np.ones(nb.size), d.T]), b_eq=b, bounds=(0, None),
                      method="highs")
        return res.x if res.status == 0 else None

    rows, cols, vals = [], [], []
    err = np.zeros(points.shape[0])
    for i, p in enumerate(points):
        k = min(k0, n)
        nb = np.atleast_1d(tree.query(p, k=k)[1])
        w = lp(p, nb)
        out = None if w is not None else hull.outside(p, tol)
        if out:
            nb = hull.vertices
        elif w is None:
            while w is None and k < min(k_max, n):
                k = min(2 * k, n)
                nb = np.atleast_1d(tree.query(p, k=k)[1])
                w = lp(p, nb)
            if w is None and out is False:
                # Inside the hull, but the nearest nodes do not enclose the point
                # (a concave region): with the hull's vertices they do.
                nb = np.union1d(nb, hull.vertices)
                w = lp(p, nb)
        if w is None:
            d = nodes[nb] - p
            scale = 1e3 * max(1.0, float(np.max(np.abs(d))))
            w, _ = nnls(np.vstack([scale * np.ones(nb.size), d.T]), np.array([scale, 0.0, 0.0, 0.0]))
            w = w / w.sum() if w.sum() > 0 else np.full(nb.size, 1.0 / nb.size)
        keep = w > 1e-14
        w = w[keep] / w[keep].sum()
        nb = nb[keep]
        err[i] = float(np.linalg.norm(w @ (nodes[nb] - p)))
        rows.append(np.full(nb.size, i))
        cols.append(nb)
        vals.append(w)
    W = csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(points.shape[0], n))
    return W, err


def distribute_points(points: np.ndarray, nodes: np.ndarray, *, k0: int = 24):
    """Weights that move point loads to mesh nodes preserving sum and first moment.

    For each point p the weights on its ``k0`` nearest nodes are the
    minimum-norm solution of ``sum w_j = 1`` and ``sum w_j (r_j - r_p) = 0``
    (closed form, all points at once).  A force F at p moved as ``w_j F`` keeps
    its resultant and its moment about any point exactly; a mass moved as
    ``w_j m`` keeps total mass and CG.  Inside the nodes' cloud the weights are
    positive like an interpolation; for a point outside it (a deck mass above a
    hull-only target) some are negative, which still keeps force and moment
    exact.  Where the nearest nodes do not span 3D (all on one plate), the
    constraints cannot all hold in closed form and those points fall back to
    the non-negative linear programme of :func:`distribute_lp`.

    Returns
    -------
    W : scipy.sparse.csr_matrix (n_points, n_nodes)
    moment_error : (n_points,) float, m: |sum w_j r_j - r_p|
    """
    from scipy.sparse import csr_matrix
    from scipy.spatial import cKDTree

    points = np.asarray(points, dtype=float)
    nodes = np.asarray(nodes, dtype=float)
    n = nodes.shape[0]
    k = int(min(k0, n))
    _, nb = cKDTree(nodes).query(points, k=k)
    nb = nb.reshape(points.shape[0], k)
    d = nodes[nb] - points[:, None, :]  # (m, k, 3)
    D = np.concatenate([np.ones(d.shape[:2] + (1,)), d], axis=2)  # (m, k, 4)
    b = np.array([1.0, 0.0, 0.0, 0.0])
    # w = D pinv(D^T D) b, per point.
    G = np.einsum("mki,mkj->mij", D, D)
    y = np.einsum("mij,j->mi", np.linalg.pinv(G, rcond=1e-12), b)
    w = np.einsum("mki,mi->mk", D, y)
    err = np.linalg.norm(np.einsum("mk,mkc->mc", w, d), axis=1)
    scale = max(1.0, float(np.ptp(nodes, axis=0).max()))
    bad = (np.abs(w.sum(axis=1) - 1.0) > 1e-9) | (err > 1e-9 * scale)
    rows = np.repeat(np.arange(points.shape[0]), k)
    W = csr_matrix((w.ravel(), (rows, nb.ravel())), shape=(points.shape[0], n)).tolil()
    if bad.any() and k < n:
        # Wider neighbourhoods first (cheap), the linear programme last.
        Wk, ek = distribute_points(points[bad], nodes, k0=min(4 * k, n)) if k0 < 96 else (None, None)
        if Wk is not None:
            Wk = Wk.tolil()
            idx = np.nonzero(bad)[0]
            for r, i in enumerate(idx):
                W.rows[i], W.data[i] = Wk.rows[r], Wk.data[r]
            err[idx] = ek
            bad[idx] = False
    if bad.any():
        Wb, eb = distribute_lp(points[bad], nodes)
        Wb = Wb.tolil()
        for r, i in enumerate(np.nonzero(bad)[0]):
            W.rows[i], W.data[i] = Wb.rows[r], Wb.data[r]
        err[bad] = eb
    return W.tocsr(), err


def mesh_nodal_masses(mesh: TargetMesh) -> tuple[np.ndarray, str]:
    """The target's own nodal masses: its lumped ``nodal_mass`` (structure plus
    outfit) if given, else ``density x thickness x area`` of each face shared
    equally among its nodes."""
    if mesh.nodal_mass is not None:
        return np.asarray(mesh.nodal_mass, dtype=float), "nodal_mass"
    if mesh.density is None or mesh.thickness is None:
        raise ValueError("masses='mesh' needs the target's nodal_mass, or its density and shell thickness")
    m = np.zeros(mesh.n_nodes)
    fm = mesh.density * np.asarray(mesh.thickness) * mesh.face_areas
    for _, conn, sl in mesh.iter_blocks():
        np.add.at(m, conn.ravel(), np.repeat(fm[sl] / conn.shape[1], conn.shape[1]))
    return m, "density_thickness_area"


def nodal_pressures(mesh: TargetMesh, face_pressure) -> np.ndarray:
    """Area-weighted average of face values at the nodes: (n_nodes, ...) like the input."""
    p = np.asarray(face_pressure)
    if p.shape[0] != mesh.n_faces:
        raise ValueError(f"face_pressure has {p.shape[0]} rows but the mesh has {mesh.n_faces} faces")
    A = mesh.face_areas
    num = np.zeros((mesh.n_nodes,) + p.shape[1:], dtype=p.dtype)
    den = np.zeros(mesh.n_nodes)
    for _, conn, sl in mesh.iter_blocks():
        for c in range(conn.shape[1]):
            np.add.at(num, conn[:, c], (A[sl] * p[sl].T).T if p.ndim > 1 else A[sl] * p[sl])
            np.add.at(den, conn[:, c], A[sl])
    den = np.where(den > 0, den, 1.0)
    return (num.T / den).T


# --------------------------------------------------------------------------------------
# Target-mesh geometry: quadrature, wetted faces, orientation
# --------------------------------------------------------------------------------------
def face_quadrature(mesh: TargetMesh):
    """Points (c + v_k)/2 per face (3 for triangles, 4 for quads), equal weights.

    Returns points (n_q, 3), owning face (n_q,), weights (n_q,) summing to 1 per face.
    """
    cen = mesh.face_centres
    pts, face, wts = [], [], []
    for _, conn, sl in mesh.iter_blocks():
        faces = np.arange(sl.start, sl.stop)
        nv = conn.shape[1]
        for c in range(nv):
            pts.append(0.5 * (cen[sl] + mesh.points[conn[:, c]]))
            face.append(faces)
            wts.append(np.full(faces.size, 1.0 / nv))
    return np.vstack(pts), np.concatenate(face), np.concatenate(wts)


#: A face is integrated with a refined rule when its x extent holds at least this many
#: section positions (stations or extra mapping sections): the face is longer than the
#: local station spacing, and the few points of :func:`face_quadrature` would miss the
#: pressure's variation along it (CAD meshes: sliver triangles along a parallel body,
#: one face across a tapered end).
LARGE_FACE_SECTIONS = 2
#: Divisions per edge of a large face: 2 per section interval it spans, at most this.
LARGE_FACE_MAX_DIVISIONS = 48
#: At most about this many refined quadrature points in all (divisions are reduced).
LARGE_FACE_MAX_POINTS = 2_000_000


def large_face_divisions(mesh: TargetMesh, xs: np.ndarray, faces: np.ndarray | None = None) -> np.ndarray:
    """Divisions per edge for the refined quadrature of each face (0: not large).

    Parameters
    ----------
    mesh : TargetMesh
    xs : (k,) float, m
        Section positions of the mapping (stations and extra sections).
    faces : (n_faces,) bool, optional
        Faces that may be refined (default all).

    Returns
    -------
    (n_faces,) int
        ``min(LARGE_FACE_MAX_DIVISIONS, 2 (s + 1))`` for a face with a part below
        z = 0 whose open x range holds ``s >= LARGE_FACE_SECTIONS`` section
        positions, else 0 (reduced in proportion, to at least 2, when the points
        would exceed LARGE_FACE_MAX_POINTS).
    """
    xs = np.sort(np.asarray(xs, dtype=float))
    out = np.zeros(mesh.n_faces, dtype=np.int64)
    n_tri = np.ones(mesh.n_faces, dtype=np.int64)  # triangles per face in the refined rule
    for cell_type, conn, sl in mesh.iter_blocks():
        x = mesh.points[conn][:, :, 0]
        lo, hi = x.min(axis=1), x.max(axis=1)
        s = np.searchsorted(xs, hi, side="left") - np.searchsorted(xs, lo, side="right")
        wet = mesh.points[conn][:, :, 2].min(axis=1) < 0.0  # a dry face carries no pressure
        out[sl] = np.where((s >= LARGE_FACE_SECTIONS) & wet, np.minimum(LARGE_FACE_MAX_DIVISIONS, 2 * (s + 1)), 0)
        n_tri[sl] = 1 if cell_type == "tri" else 2
    if faces is not None:
        out[~np.asarray(faces, dtype=bool)] = 0
    # bound the work on a mesh of very many large faces: fewer divisions everywhere
    total = int((n_tri * out**2).sum())
    if total > LARGE_FACE_MAX_POINTS:
        f = math.sqrt(LARGE_FACE_MAX_POINTS / total)
        out = np.where(out > 0, np.maximum(2, np.floor(out * f)).astype(np.int64), 0)
    return out


def _subtriangle_barycentres(n: int) -> np.ndarray:
    """(n^2, 2) barycentric (a, b) of the centroids of the n^2 equal sub-triangles of a
    triangle divided n times per edge (point = (1 - a - b) v0 + a v1 + b v2)."""
    pts = []
    for i in range(n):
        for j in range(n - i):
            pts.append(((i + 1 / 3) / n, (j + 1 / 3) / n))
            if i + j <= n - 2:
                pts.append(((i + 2 / 3) / n, (j + 2 / 3) / n))
    return np.array(pts)


def refined_quadrature(mesh: TargetMesh, divisions: np.ndarray):
    """Centroid rule on n x n sub-triangles of the faces with ``divisions > 0`` (a quad
    as its triangles (0, 1, 2) and (0, 2, 3), weighted by their areas).

    Returns
    -------
    points : (n_q, 3) float, m
    face : (n_q,) int
    weights : (n_q,) float, summing to 1 per face
    nodes : (n_q, 3) int
        The 0-based nodes of the sub-triangle's parent triangle, and
    shape : (n_q, 3) float
        the point's linear shape-function values on them (for nodal moments).
    """
    P, F, W, N, S = [], [], [], [], []
    pts = mesh.points
    for cell_type, conn, sl in mesh.iter_blocks():
        d = divisions[sl]
        tris = [(0, 1, 2)] if cell_type == "tri" else [(0, 1, 2), (0, 2, 3)]
        for n in np.unique(d[d > 0]):
            sel = np.flatnonzero(d == n)
            ab = _subtriangle_barycentres(int(n))
            sh = np.column_stack([1.0 - ab[:, 0] - ab[:, 1], ab[:, 0], ab[:, 1]])  # (m, 3)
            x = pts[conn[sel]]
            areas = [0.5 * np.linalg.norm(np.cross(x[:, t[1]] - x[:, t[0]], x[:, t[2]] - x[:, t[0]]), axis=1)
                     for t in tris]
            total = np.where(sum(areas) > 0, sum(areas), 1.0)
            for t, a in zip(tris, areas):
                nd = conn[sel][:, list(t)]  # (k, 3)
                P.append(np.einsum("mj,kjc->kmc", sh, pts[nd]).reshape(-1, 3))
                F.append(np.repeat(sl.start + sel, sh.shape[0]))
                W.append(np.repeat(a / total / sh.shape[0], sh.shape[0]))
                N.append(np.repeat(nd, sh.shape[0], axis=0))
                S.append(np.tile(sh, (sel.size, 1)))
    if not P:
        return (np.zeros((0, 3)), np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros((0, 3), dtype=np.int64),
                np.zeros((0, 3)))
    return np.vstack(P), np.concatenate(F), np.concatenate(W), np.vstack(N), np.vstack(S)


def large_face_moment_forces(mesh: TargetMesh, pq: np.ndarray, pf: np.ndarray, qf: np.ndarray, qw: np.ndarray,
                              nodes: np.ndarray, shape: np.ndarray) -> np.ndarray:
    """Nodal forces that give a large face the moment of its pressure distribution.

    The face carries its mean pressure ``pf`` (its exact resultant force, acting at the
    centroid); the rest of the distribution, ``pq - pf`` at the refined points, has zero
    resultant but a moment.  Node i of the parent triangle of each point gets
    ``-w (pq - pf) N_i A n``: the forces sum to zero per face, and their moment is that of
    the distribution, ``-sum w (pq - pf) x_q x A n`` (x_q = sum N_i x_i on the triangle).

    Parameters
    ----------
    mesh : TargetMesh
    pq : (n_w, n_r) complex, Pa: pressure at the refined points (zero above z = 0)
    pf : (n_w, n_faces) complex, Pa: face mean pressures
    qf, qw : (n_r,) owning face and weight (summing to 1 per face) of the refined points
    nodes, shape : (n_r, 3) the parent triangle's nodes and the points' shape functions

    Returns
    -------
    (n_w, n_nodes, 3) complex, N
    """
    va = mesh.face_vector_areas[qf]  # (n_r, 3)
    out = np.zeros((pq.shape[0], mesh.n_nodes, 3), dtype=complex)
    for iw in range(pq.shape[0]):
        dp = qw * (pq[iw] - pf[iw, qf])  # (n_r,)
        for k in range(3):
            c = dp * shape[:, k]
            for j in range(3):
                w = -c * va[:, j]
                out[iw, :, j] += np.bincount(nodes[:, k], weights=w.real, minlength=mesh.n_nodes) + \
                    1j * np.bincount(nodes[:, k], weights=w.imag, minlength=mesh.n_nodes)
    return out


def _flip(mesh: TargetMesh) -> TargetMesh:
    cells = []
    for t, conn in mesh.cells:
        cells.append((t, conn[:, [0, 2, 1]] if t == "tri" else conn[:, [0, 3, 2, 1]]))
    return dataclasses.replace(mesh, cells=tuple(cells))


def check_orientation(analysis, mesh: TargetMesh, *, wetted: np.ndarray | None = None) -> dict:
    """Compare the wetted faces' normals with the station contours' outward normals.

    Only faces with a clear transverse normal (|(n_y, n_z)| > 0.5) are checked (end
    caps and longitudinal faces cannot be checked against 2D sections).  Returns a
    dict with the checked, outward and inward face areas and up to 10 inward faces.
    """
    cen = mesh.face_centres
    nrm = mesh.face_normals
    A = mesh.face_areas
    if wetted is None:
        wetted = cen[:, 2] < 0
    sel = np.flatnonzero(wetted & (np.hypot(nrm[:, 1], nrm[:, 2]) > 0.5))
    fd = _geometry_only(analysis)
    geoms = section_geometries(fd)
    sa, _, _, _ = station_weights(fd.x, cen[sel, 0])
    cosv = np.zeros(sel.size)
    for k_st in np.unique(sa):
        m = sa == k_st
        g = geoms[id(fd.solutions[k_st])]
        *_, out = g.project(cen[sel[m]][:, 1:3])
        nyz = nrm[sel[m]][:, 1:3]
        cosv[m] = np.sum(nyz * out, axis=1) / np.linalg.norm(nyz, axis=1)
    inward = sel[cosv < -0.5]
    outward = sel[cosv > 0.5]
    total = float(A[sel].sum())
    return {"checked_faces": int(sel.size), "checked_area": total,
            "outward_area": float(A[outward].sum()), "inward_area": float(A[inward].sum()),
            "inward_faces": inward[:10].tolist(), "n_inward": int(inward.size)}


def _geometry_only(analysis) -> FrequencyData:
    sols = []
    cache = {}
    for s in analysis.strips.solutions:
        if id(s) not in cache:
            cache[id(s)] = SectionPressure(np.zeros((0, 5, s.panels.n), dtype=complex), s.panels)
        sols.append(cache[id(s)])
    st = analysis.settings
    return FrequencyData(np.zeros(0), "strip", np.asarray(analysis.strips.x, dtype=float), tuple(sols),
                         np.zeros((0, 5), dtype=complex), None, False, float(st.rho), float(st.g))


def orient_target(analysis, mesh: TargetMesh, fix_normals: bool, skin: np.ndarray | None = None):
    """Check the target's wetted faces (of the ``skin`` mask, if given) against the
    station contours (:func:`check_orientation`) and act on the result.

    Returns ``(mesh, flipped, info)``: the mesh with every face reversed if all its
    checked faces point inward and ``fix_normals`` (otherwise ValueError), whether it
    was, and the check's dict.  A mixed orientation (inward area above
    INWARD_ERROR_MIN and outward above OUTWARD_FLIP_MAX) raises ValueError.
    """
    wet_any = _wetted_faces(mesh)
    if skin is not None:
        wet_any &= skin
    info = check_orientation(analysis, mesh, wetted=wet_any)
    tot = info["checked_area"]
    if tot == 0:
        LOG.warning("no wetted face with a transverse normal: the orientation of the target cannot be checked")
        return mesh, False, info
    fin, fout = info["inward_area"] / tot, info["outward_area"] / tot
    if fin <= INWARD_ERROR_MIN:
        if info["n_inward"]:
            LOG.warning("%d wetted faces (%.2g%% of the area) have normals opposite to the hull contour's, "
                        "first: %s", info["n_inward"], 100 * fin, info["inward_faces"])
        return mesh, False, info
    if fout <= OUTWARD_FLIP_MAX:
        if not fix_normals:
            raise ValueError(
                f"the target mesh's face normals point INTO the hull ({100 * fin:.1f}% of the checked wetted area); "
                "reverse the node order of every face, or pass fix_normals=True")
        LOG.warning("the target mesh's face normals point into the hull: every face's node order is reversed")
        return _flip(mesh), True, check_orientation(analysis, _flip(mesh), wetted=wet_any)
    ids = np.asarray(mesh.element_ids)[info["inward_faces"]].tolist()
    raise ValueError(
        f"the target mesh's face normals are inconsistently oriented: {info['n_inward']} wetted faces "
        f"({100 * fin:.1f}% of the checked area) point into the hull and {100 * fout:.1f}% out of it "
        f"(first inward elements: {ids}); orient the shells consistently with the normals out of the hull "
        "into the water")


def wetted_skin(mesh: TargetMesh, wetted: Any = None) -> tuple[np.ndarray, str]:
    """Faces that can carry water pressure, and a one-line rule for the metadata.

    Parameters
    ----------
    mesh : TargetMesh
    wetted : None, str, (n_faces,) bool or (k,) int
        None: the cell set named ``wetted`` (case-insensitive) if the mesh has one,
        else every face; str: that cell set; otherwise a mask or face indices.

    Returns
    -------
    (n_faces,) bool, str

    Raises
    ------
    ValueError
        A named set that the mesh does not have (the message lists its sets), or a
        mask of the wrong length.
    """
    sets = {k.lower(): k for k in mesh.cell_sets}
    if wetted is None:
        if "wetted" not in sets:
            return np.ones(mesh.n_faces, dtype=bool), "every face below the waterline"
        wetted = sets["wetted"]
    if isinstance(wetted, str):
        if wetted not in mesh.cell_sets and wetted.lower() not in sets:
            raise ValueError(f"wetted = {wetted!r}: the target mesh has no such cell set "
                             f"(sets: {sorted(mesh.cell_sets) or 'none'})")
        name = wetted if wetted in mesh.cell_sets else sets[wetted.lower()]
        mask = np.zeros(mesh.n_faces, dtype=bool)
        mask[np.asarray(mesh.cell_sets[name])] = True
        return mask, f"the faces of cell set {name!r} ({int(mask.sum())} faces) below the waterline"
    arr = np.asarray(wetted)
    if arr.dtype == bool:
        if arr.shape != (mesh.n_faces,):
            raise ValueError(f"wetted mask has shape {arr.shape} but the mesh has {mesh.n_faces} faces")
        return arr.copy(), f"{int(arr.sum())} faces given by a mask, below the waterline"
    mask = np.zeros(mesh.n_faces, dtype=bool)
    mask[arr.astype(np.int64)] = True
    return mask, f"{int(mask.sum())} faces given by index, below the waterline"


def _wetted_faces(mesh: TargetMesh) -> np.ndarray:
    """Faces with a part below the calm waterline (some quadrature point at z < 0)."""
    qp, qf, _ = face_quadrature(mesh)
    wet = np.zeros(mesh.n_faces, dtype=bool)
    np.logical_or.at(wet, qf, qp[:, 2] < 0.0)
    return wet


# --------------------------------------------------------------------------------------
# Load cases
# --------------------------------------------------------------------------------------
def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def pre_balance(Fp, Mp, Fn, Mn) -> dict:
    """Residual of pressure plus motion inertia, absolute and relative to the pressure resultant."""
    rf, rm = Fp + Fn, Mp + Mn
    pf, pm = float(np.linalg.norm(Fp)), float(np.linalg.norm(Mp))
    return {"residual_force": rf.tolist(), "residual_moment": rm.tolist(),
            "pressure_force": Fp.tolist(), "pressure_moment": Mp.tolist(),
            "force_relative": float(np.linalg.norm(rf)) / pf if pf > 0 else 0.0,
            "moment_relative": float(np.linalg.norm(rm)) / pm if pm > 0 else 0.0,
            "surge_relative": abs(float(rf[0])) / pf if pf > 0 else 0.0,
            "yardstick": "|pressure resultant| (force), |pressure moment about the reference point| (moment)"}


#: A pre-balance residual above this fraction of the pressure resultant (force) or of
#: the pressure moment gets a warning that names its causes.
PRE_BALANCE_WARN = 0.05


def residual_causes(pre: dict, fp: np.ndarray, arm: np.ndarray, far_faces: np.ndarray, large: np.ndarray,
                     large_moment: np.ndarray | None) -> dict:
    """What the pre-balance residual of one case is made of, relative to the pressure
    resultant (force) and the pressure moment (moment), as in :func:`pre_balance`.

    * ``surge``: the x force of the residual; strip theory has no surge, so nothing in
      the motions balances it (it is expected where the hull tapers);
    * ``far_points``: the pressure load on faces whose points lay farther than
      DISTANCE_WARN_FRACTION from the analysis' station contours.  Their pressure comes
      from extra mapping sections (or, if still far, the nearest contour), but the
      strip model's motions were solved with the stations only and do not carry that
      load: its size bounds how much of the residual comes from there;
    * ``large_faces``: the pressure load on faces longer than the local section
      spacing (refined integration) and the moment of their nodal moment forces.

    Parameters
    ----------
    pre : dict from :func:`pre_balance`
    fp : (n_faces, 3) float, N: face pressure forces
    arm : (n_faces, 3) float, m: face centres minus the reference point
    far_faces, large : (n_faces,) bool
    large_moment : (3,) float, N m, optional: moment of the large faces' nodal forces
    """
    pf = float(np.linalg.norm(pre["pressure_force"]))
    pm = float(np.linalg.norm(pre["pressure_moment"]))

    def part(mask, extra_moment=None):
        f = fp[mask].sum(axis=0)
        m = np.cross(arm[mask], fp[mask]).sum(axis=0)
        if extra_moment is not None:
            m = m + extra_moment
        return {"n_faces": int(mask.sum()),
                "force_relative": float(np.linalg.norm(f)) / pf if pf > 0 else 0.0,
                "moment_relative": float(np.linalg.norm(m)) / pm if pm > 0 else 0.0}

    return {"surge": {"force_relative": pre["surge_relative"]},
            "far_points": part(far_faces),
            "large_faces": part(large, large_moment)}


def _warn_far_points(points: np.ndarray, far: np.ndarray, info: dict) -> None:
    """One warning for the target points still far from every contour, by end of the hull."""
    if not far.any():
        return
    x = points[far, 0]
    mid = 0.5 * (points[:, 0].min() + points[:, 0].max())
    where = "; ".join(f"{int(sel.sum())} at x = {x[sel].min():.4g} .. {x[sel].max():.4g} m"
                      for sel in (x < mid, x >= mid) if sel.any())
    LOG.warning("%d target points lie farther than %.0f%% of the section size from every section contour even "
                "after %d extra mapping sections (%s): they get the nearest contour's pressure. If the FE mesh is "
                "the hull itself, check that its units and position match the hull's (hull.units, "
                "load_cases.target_units, hull.translate); otherwise the mesh leaves the hull there (appendages, "
                "a different hull form)", int(far.sum()), 100 * DISTANCE_WARN_FRACTION, len(info.get("x", [])),
                where)


def warn_pre_balance(cases, sections: dict, large_info: dict | None, model: str) -> None:
    """One warning for the case with the largest pre-balance residual above PRE_BALANCE_WARN,
    naming its causes and what the user can do.  A residual that is surge and the usual
    strip-theory remainder (far points and large faces absent, the force residual out of
    x below PRE_BALANCE_WARN) is only logged at INFO level: nothing in the mesh can fix it."""
    worst = None
    for c in cases:
        pre = c.definition["balance"]["pre_balance"]
        r = max(pre["force_relative"], pre["moment_relative"])
        if r > PRE_BALANCE_WARN and (worst is None or r > worst[0]):
            worst = (r, c.name, pre)
    if worst is None:
        return
    _, name, pre = worst
    causes = pre.get("causes", {})
    pf = float(np.linalg.norm(pre["pressure_force"]))
    rf = np.asarray(pre["residual_force"])
    out_of_x = float(np.hypot(rf[1], rf[2])) / pf if pf > 0 else 0.0
    actionable = bool(causes.get("far_points", {}).get("n_faces") or causes.get("large_faces", {}).get("n_faces"))
    log = LOG.warning if (actionable or out_of_x > PRE_BALANCE_WARN) else LOG.info
    parts = [f"surge {100 * pre['surge_relative']:.1f}% of the force (strip theory has no surge: the balance "
             "turns it into a surge acceleration; model='3d' solves surge)"]
    fp = causes.get("far_points")
    if fp and fp["n_faces"] and model == "3d":
        parts.append(f"far points: {fp['n_faces']} faces off the 3D panels carry {100 * fp['force_relative']:.1f}% "
                     f"of the force and {100 * fp['moment_relative']:.1f}% of the moment (refine the 3D panel mesh "
                     "there, or check the FE mesh's units and position)")
    elif fp and fp["n_faces"]:
        parts.append(f"far points: {fp['n_faces']} faces off the station contours carry "
                     f"{100 * fp['force_relative']:.1f}% of the force and {100 * fp['moment_relative']:.1f}% of the "
                     f"moment ({len(sections.get('x', []))} extra mapping sections give their pressure, but the "
                     "motions were solved at the stations only: raise [stations] n so that stations reach the "
                     "hull's ends)")
    lf = causes.get("large_faces")
    if lf and lf["n_faces"]:
        parts.append(f"large faces: {lf['n_faces']} faces longer than the station spacing carry "
                     f"{100 * lf['force_relative']:.1f}% of the force and {100 * lf['moment_relative']:.1f}% of the "
                     f"moment (integrated with {large_info['divisions_max']}^2 points each at most and given nodal "
                     "moment forces; split them in the FE mesh for usable stresses)")
    log("case %s: the pressure and the motion inertia differ by %.1f%% of the pressure resultant in force "
                "and %.1f%% of the pressure moment before the balance (the worst of %d cases); causes: %s",
                name, 100 * pre["force_relative"], 100 * pre["moment_relative"], len(cases), "; ".join(parts))


def balance_acceleration(points, m, ref, F_other, M_other):
    """The rigid-body acceleration of the nodal masses that cancels a load.

    Parameters
    ----------
    points : (n, 3) float, m
        Node positions.
    m : (n,) float, kg
        Nodal masses.
    ref : (3,) float, m
        Reference point of the moments.
    F_other, M_other : (3,) float or complex, N and N m about ``ref``
        The load to cancel (pressure plus the other inertia).

    Returns
    -------
    a0 : (3,) m/s^2
        Translational acceleration at ``ref``.
    alpha : (3,) rad/s^2
        Angular acceleration; the masses' inertia forces ``-m (a0 + alpha x d)``
        then have resultant ``-F_other`` and moment ``-M_other``.
    """
    d = points - ref
    Mt = float(m.sum())
    S1 = m @ d
    J = np.sum(m * np.sum(d * d, axis=1)) * np.eye(3) - (d * m[:, None]).T @ d
    Amat = np.block([[Mt * np.eye(3), -_skew(S1)], [_skew(S1), J]])
    rhs = np.concatenate([F_other, M_other])
    cond = np.linalg.cond(Amat) if Mt > 0 else np.inf
    if not np.isfinite(cond) or cond > 1e12:
        raise ValueError(f"balance=True: the target's nodal masses ({Mt:.4g} kg) cannot balance a general load "
                         f"(rigid-body mass matrix condition {cond:.3g}); give the mesh a mass distribution "
                         "that is not all on one line")
    sol = np.linalg.solve(Amat, rhs)
    return sol[:3], sol[3:]


def build_load_cases(analysis, target: TargetMesh, cases, *, model: str = "strip", masses: Any = "hydro",
                     balance: bool = True, nodal: bool = False, reference_point: Sequence[float] = (0.0, 0.0, 0.0),
                     include_static: bool = False, fix_normals: bool = True, metadata: dict | None = None,
                     wetted: Any = None, analysis_3d=None):
    """Load cases on an FE target mesh from an analysis and wave cases.

    Parameters
    ----------
    analysis : Analysis
    target : TargetMesh
        Hull (or structure) surface, normals out of the hull into the water.  The
        wetted faces are those with a part below z = 0; each face's pressure is the
        mean of the pressure at the points ``(c + v_k)/2`` (c the centroid, v_k the
        vertices), each zero above the waterline, so a face that straddles the
        waterline gets its wetted share and a dry face gets exactly zero.  The
        normals of the wetted faces are checked against the section contours: all
        inward -> every face is reversed (``fix_normals``, recorded in the metadata
        as ``normals_flipped``; otherwise an error), mixed -> ValueError.
    cases : WaveCase or sequence of WaveCase
    model : {'strip', '2d', '3d'}
        '3d': the pressures and motions of ``analysis_3d`` (see the module
        docstring); the strip ``analysis`` still gives the orientation check
        of the target against its station contours.
    masses : {'hydro', 'mesh'} or (n_nodes,) array
        ``'hydro'``: the analysis' mass model (section mass elements times strip
        widths) as point masses; their inertia and dynamic gravity forces, computed
        at the mass points, are moved to nearby nodes with weights that keep sum and
        first moment (:func:`distribute_points`), so force and moment are exact.
        The same weights give the nodal masses used by ``balance`` and
        ``include_static``.  ``'mesh'``: the target's own masses
        (:func:`mesh_nodal_masses`); an array: nodal masses in kg.  With nodal
        masses the forces are ``m_j (-a(r_j) + g_b)``.
    balance : bool
        Inertia relief, the default: replace the motion accelerations by the
        rigid-body acceleration (6 dof about ``reference_point``) of the nodal masses
        that cancels the pressure resultant (and the gravity loads) exactly; the
        motion accelerations are kept in each case's definition.  Either way each
        case's definition records the PRE-balance residual (``balance.pre_balance``:
        pressure plus motion inertia, force and moment, and both relative to the
        pressure resultant), the quality figure of the hydrodynamics-to-mesh chain.
        Strip theory has no surge (and the 2D model no pitch or yaw), so the x force
        that the mapped pressure has on the hull's tapered ends, strut ends and
        nose is balanced by nothing in the motions: it appears in the pre-balance
        residual, and the balance turns it into a rigid-body surge acceleration of
        the nodal masses (inertia relief, as the free ship would respond).
    nodal : bool
        Also return nodal pressures (area-weighted averages, :func:`nodal_pressures`).
    reference_point : (3,) float, m
        Moment reference of the residuals, of ``translational_acceleration`` and of
        the balance.
    include_static : bool
        Add the static buoyancy pressure ``-rho g z`` on wetted faces and the static
        weight ``m_j (0, 0, -g)`` of the nodal masses (default off, see the module
        docstring).
    fix_normals : bool
    metadata : dict, optional
        Merged into the set's metadata.
    wetted : None, str or array, optional
        The faces that can carry water pressure (the wetted skin of a structural
        model, whose internal plates below the waterline must stay dry): a cell-set
        name, a boolean mask or face indices.  None (default): the mesh's cell set
        named ``wetted`` (any case) if it has one, else every face.  Only skin faces
        with a part below z = 0 are loaded (see :func:`wetted_skin`).
    analysis_3d : Analysis3D, optional
        The 3D backend's analysis, for ``model='3d'``.

    Returns
    -------
    LoadCaseSet
        One LoadCase per wave case (its equilibrium computed by the container); the
        set holds the complex face-pressure transfer functions at the cases' unique
        frequencies.  With ``nodal=True``: ``(LoadCaseSet, {case name: (n_nodes,)
        nodal pressure})``.
    """
    check_load_case_model(model, analysis_3d)
    wave_cases = as_case_list(cases)
    if not isinstance(target, TargetMesh):
        raise TypeError(f"target must be a TargetMesh, got {type(target).__name__}")
    ref = np.asarray(reference_point, dtype=float).reshape(3)
    skin, skin_rule = wetted_skin(target, wetted)
    mesh, flipped, orient_info = orient_target(analysis, target, fix_normals, skin=skin)
    omegas = np.unique(np.array([c.omega for c in wave_cases]))
    fd = frequency_data(analysis, omegas, model=model, analysis_3d=analysis_3d)
    rho, g = fd.rho, fd.g

    # -- pressures: on the skin's quadrature points below the waterline -------------------
    qp, qf, qw = face_quadrature(mesh)
    large_info = None
    on_skin = skin[qf]
    qp, qf, qw = qp[on_skin], qf[on_skin], qw[on_skin]
    normals = mesh.face_normals
    # One projection of every point serves both the far-point test and the pressure;
    # only where extra mapping sections are needed (or far points remain) is it redone.
    pq, far = pressure_at_points(fd, qp, normals[qf], return_far=True)  # (n_w, n_q)
    # faces with points far from the analysis' own station contours: their loads are not
    # in the strip model's motions (a cause of pre-balance residual, see residual_causes)
    far_faces = np.zeros(mesh.n_faces, dtype=bool)
    far_faces[qf[far]] = True
    large_div = np.zeros(mesh.n_faces, dtype=np.int64)
    if model == "3d":
        # the 3D panels cover the whole wetted hull: no sections to add
        extra_sections = {"x": [], "far_before": int(far.sum()), "far_after": int(far.sum())}
        if far.any():
            LOG.warning("%d of %d target points lie farther than three panel sizes from their 3D panel",
                        int(far.sum()), far.size)
    else:
        fd_mapped, extra_sections = with_mapping_sections(analysis, fd, qp, normals[qf], far=far)
        # Faces longer than the local section spacing get a refined rule (their pressure
        # varies along them); new points far from the contours get sections of their own.
        large_div = large_face_divisions(mesh, fd_mapped.x, faces=skin)
        if large_div.any():
            keep = large_div[qf] == 0
            rp, rfc, rw, r_nodes, r_shape = refined_quadrature(mesh, large_div)
            n_coarse = int(keep.sum())
            qp, qf, qw = np.vstack([qp[keep], rp]), np.concatenate([qf[keep], rfc]), np.concatenate([qw[keep], rw])
            far_r = far_points(fd_mapped, qp, normals[qf])
            if far_r.any():
                fd_mapped, more = with_mapping_sections(analysis, fd_mapped, qp, normals[qf], far=far_r)
                extra_sections["x"] = sorted(extra_sections["x"] + more["x"])
                extra_sections["far_after"] = more["far_after"]
            else:
                extra_sections["far_after"] = 0
            large_info = {"n_faces": int((large_div > 0).sum()), "n_points": int(rp.shape[0]),
                          "divisions_max": int(large_div.max()),
                          "rule": f"faces whose x extent holds >= {LARGE_FACE_SECTIONS} section positions: centroid "
                                  "rule on n x n sub-triangles, n = 2 per section interval spanned "
                                  f"(at most {LARGE_FACE_MAX_DIVISIONS})"}
        if fd_mapped is not fd or far.any() or large_div.any():
            pq, far_left = pressure_at_points(fd_mapped, qp, normals[qf], return_far=True)
            _warn_far_points(qp, far_left, extra_sections)
        fd = fd_mapped
    pq = np.where(qp[:, 2][None, :] <= 0.0, pq, 0.0)
    pf = np.zeros((omegas.size, mesh.n_faces), dtype=complex)
    for iw in range(omegas.size):
        pf[iw] = np.bincount(qf, weights=qw * pq[iw].real, minlength=mesh.n_faces) + \
            1j * np.bincount(qf, weights=qw * pq[iw].imag, minlength=mesh.n_faces)
    wetted = np.zeros(mesh.n_faces, dtype=bool)
    np.logical_or.at(wetted, qf, qp[:, 2] < 0.0)
    p_static = np.bincount(qf, weights=qw * np.where(qp[:, 2] < 0, -rho * g * qp[:, 2], 0.0),
                           minlength=mesh.n_faces)
    # A large face carries its mean pressure (exact resultant force) plus nodal forces of
    # zero sum that restore the moment of the pressure's variation over it.
    F_large = None if large_info is None else large_face_moment_forces(
        mesh, pq[:, n_coarse:], pf, qf[n_coarse:], qw[n_coarse:], r_nodes, r_shape)

    # -- masses and inertia --------------------------------------------------------------
    mass_info: dict[str, Any] = {}
    if isinstance(masses, str) and masses == "hydro":
        mp, mm = hydro_mass_points(analysis if model != "3d" else analysis_3d)
        W, err = distribute_points(mp, mesh.points)
        node_m = W.T @ mm
        fi_pts = inertia_forces(fd, mp, mm)  # (n_w, n_p, 3)
        Fin = np.stack([np.column_stack([W.T @ fi_pts[iw, :, c] for c in range(3)]) for iw in range(omegas.size)])
        mass_info = {"option": "hydro", "total_mass_kg": float(mm.sum()), "n_mass_points": int(mm.size),
                     "first_moment_error_max_m": float(err.max()),
                     "rule": "analysis mass elements (SectionMass x dx) as point masses; their inertia forces moved "
                             "to nearby nodes with non-negative weights preserving sum and first moment"}
    else:
        if isinstance(masses, str):
            if masses != "mesh":
                raise ValueError(f"masses must be 'hydro', 'mesh' or an (n_nodes,) array, got {masses!r}")
            node_m, how = mesh_nodal_masses(mesh)
            mass_info = {"option": "mesh", "source": how}
        else:
            node_m = np.asarray(masses, dtype=float).reshape(-1)
            if node_m.size != mesh.n_nodes or not np.all(np.isfinite(node_m)) or np.any(node_m < 0):
                raise ValueError(f"masses array must hold {mesh.n_nodes} finite non-negative nodal masses (kg), "
                                 f"got {node_m.size} values")
            mass_info = {"option": "array"}
        mass_info["total_mass_kg"] = float(node_m.sum())
        Fin = inertia_forces(fd, mesh.points, node_m)
    mass_info["nodal_total_kg"] = float(node_m.sum())
    mass_info["analysis_total_mass_kg"] = float(analysis.mass.total_mass)
    s_ref, gb = rigid_displacement(fd, ref[None, :])  # (n_w, 1, 3), (n_w, 3)
    w2 = fd.omega**2
    acc_t = -w2[:, None] * s_ref[:, 0, :]
    acc_r = -w2[:, None] * fd.rao[:, [2, 3, 4]]

    # -- cases ---------------------------------------------------------------------------
    va = mesh.face_vector_areas
    cen = mesh.face_centres
    out_cases = []
    nodal_p = {}
    modes = ("sway", "heave", "roll", "pitch", "yaw")
    for wc in wave_cases:
        iw = int(np.argmin(np.abs(omegas - wc.omega)))
        f = wc.factor()
        p = (f * pf[iw]).real
        if include_static:
            p = p + p_static
        gvec = np.array([(f * g * fd.rao[iw, 3]).real, (-f * g * fd.rao[iw, 2]).real, -g])
        a_mot = (f * acc_t[iw]).real
        al_mot = (f * acc_r[iw]).real
        definition = dict(wc.definition)
        # The motion (unbalanced) inertia loads: their residual is the quality figure.
        F_mot = (f * Fin[iw]).real
        if include_static:
            F_mot = F_mot + node_m[:, None] * np.array([0.0, 0.0, -g])[None, :]
        fp_all = -(p[:, None] * va)
        Fp_sum, Mp_sum = fp_all.sum(axis=0), np.cross(cen - ref, fp_all).sum(axis=0)
        F_lg = None
        if F_large is not None:
            F_lg = (f * F_large[iw]).real
            Mp_sum = Mp_sum + np.cross(mesh.points - ref, F_lg).sum(axis=0)
        pre = pre_balance(Fp_sum, Mp_sum, F_mot.sum(axis=0), np.cross(mesh.points - ref, F_mot).sum(axis=0))
        if far_faces.any() or large_div.any():
            pre["causes"] = residual_causes(pre, fp_all, cen - ref, far_faces, large_div > 0,
                                             None if F_lg is None else np.cross(mesh.points - ref, F_lg).sum(axis=0))
        if balance:
            fp = -(p[:, None] * va)
            F_p, M_p = fp.sum(axis=0), np.cross(cen - ref, fp).sum(axis=0)
            if F_lg is not None:
                M_p = M_p + np.cross(mesh.points - ref, F_lg).sum(axis=0)
            gdyn = gvec.copy()
            if not include_static:
                gdyn[2] = 0.0
            fg = node_m[:, None] * gdyn[None, :]
            F_o = F_p + fg.sum(axis=0)
            M_o = M_p + np.cross(mesh.points - ref, fg).sum(axis=0)
            a0, al = balance_acceleration(mesh.points, node_m, ref, F_o, M_o)
            d = mesh.points - ref
            F = fg - node_m[:, None] * (a0[None, :] + np.cross(al[None, :], d))
            definition["balance"] = {"applied": True, "method": "inertia relief (rigid-body acceleration of the "
                                                                "nodal masses that cancels the resultant)",
                                     "pre_balance": pre,
                                     "motion_translational_acceleration": a_mot.tolist(),
                                     "motion_angular_acceleration": al_mot.tolist(),
                                     "balanced_translational_acceleration": a0.tolist(),
                                     "balanced_angular_acceleration": al.tolist()}
            acc_out, alpha_out = a0, al
        else:
            F = F_mot
            acc_out, alpha_out = a_mot, al_mot
            definition["balance"] = {"applied": False, "pre_balance": pre}
        if F_lg is not None:
            F = F + F_lg
        definition.update({
            "model": model,
            "masses": mass_info["option"],
            "include_static": bool(include_static),
            "reference_point": ref.tolist(),
            "motions": {k: {"re": float(fd.rao[iw, j].real), "im": float(fd.rao[iw, j].imag)}
                        for j, k in enumerate(modes) if model != "2d" or j < 3},
            "frequency_source": "re-solved" if fd.resolved else "analysis grid",
        })
        out_cases.append(LoadCase(name=wc.name, definition=definition, face_pressure=p, nodal_force=F,
                                  translational_acceleration=acc_out, angular_acceleration=alpha_out,
                                  reference_point=ref, gravity=gvec))
        if nodal:
            nodal_p[wc.name] = nodal_pressures(mesh, p)

    meta = {
        "inputs": {
            "hull": str(getattr(analysis.hull, "source", "hull")),
            "n_stations": len(analysis.stations),
            "n_panels": int(analysis.settings.n_panels),
            "rho": rho, "g": g, "gap_damping": float(analysis.settings.gap_damping),
            "neutral_axis_height": float(analysis.settings.neutral_axis_height),
        },
        "model": model,
        "pressure_mapping": MAPPING_RULE,
        "inertia": "nodal forces m (-a + g_b), a = -omega^2 s rigid body, g_b = (g xi5, -g xi4, 0)",
        "static_loads_included": bool(include_static),
        "masses": mass_info,
        "balance": bool(balance),
        "wetted_faces": int(wetted.sum()),
        "wetted_skin": skin_rule,
        "mapping_sections": extra_sections,
        "normals_flipped": bool(flipped),
        "orientation_check": {k: v for k, v in orient_info.items() if k != "inward_faces"},
    }
    if large_info is not None:
        meta["large_faces"] = large_info
    if model == "3d":
        h3 = fd.hydro3d
        meta["backend"] = str(h3.backend)
        meta["pressure_mapping"] = MAPPING_RULE_3D
        meta["inputs"]["n_panels_3d"] = int(h3.panels.n)
        meta["inputs"]["mass_model"] = "the strip analysis' mass elements (the 3D motions are solved with them)"
        meta["roll_damping"] = roll_damping_note(analysis_3d)
        meta["far_points"] = {"n": int(far.sum()), "n_points": int(far.size),
                              "rule": "wet points farther than three panel sizes from the centre of their panel"}
    if metadata:
        meta.update(metadata)
    case_set = LoadCaseSet(mesh=mesh, cases=tuple(out_cases), metadata=meta, reference_point=ref,
                           omega=omegas, face_pressure_complex=pf)
    warn_pre_balance(out_cases, extra_sections, large_info, model)
    for c in case_set.cases:
        eq = c.equilibrium
        pr = float(np.linalg.norm(eq.pressure_force))
        LOG.info("case %s: residual force %.3g N (%.3g of the pressure resultant %.3g N), moment %.3g N m",
                 c.name, float(np.linalg.norm(eq.residual_force)),
                 float(np.linalg.norm(eq.residual_force)) / pr if pr > 0 else 0.0, pr,
                 float(np.linalg.norm(eq.residual_moment)))
    return (case_set, nodal_p) if nodal else case_set


def pressure_resultant_residual(case) -> tuple[float, float]:
    """(|residual force| / |pressure force|, |residual moment| / |pressure moment|) of
    a case in a LoadCaseSet: the yardstick the balance test uses."""
    eq = case.equilibrium
    pf = float(np.linalg.norm(eq.pressure_force))
    pm = float(np.linalg.norm(eq.pressure_moment))
    rf = float(np.linalg.norm(eq.residual_force))
    rm = float(np.linalg.norm(eq.residual_moment))
    return (rf / pf if pf > 0 else math.inf if rf > 0 else 0.0,
            rm / pm if pm > 0 else math.inf if rm > 0 else 0.0)


__all__ = ["pressure_transfer", "inertia_loads", "build_load_cases", "frequency_data", "FrequencyData",
           "hydro_mass_points", "distribute_points", "mesh_nodal_masses", "nodal_pressures", "check_orientation",
           "pressure_resultant_residual", "wetted_skin", "MAPPING_RULE", "WaveCase", "balance_acceleration",
           "distribute_lp"]
