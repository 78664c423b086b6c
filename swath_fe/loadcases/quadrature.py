"""Quadrature of the target's faces: the standard rule, and the refined rule of large faces.

Each face's pressure is the mean of the pressure at the points ``(c + v_k)/2`` (c the
centroid, v_k the vertices; :func:`face_quadrature`).  A face whose x extent holds
several section positions is longer than the local station spacing: it is integrated on
sub-triangles (:func:`large_face_divisions`, :func:`refined_quadrature`) and given nodal
forces that restore the moment of its pressure distribution
(:func:`large_face_moment_forces`).

Imports: numpy and :mod:`.container`.
"""

from __future__ import annotations

import math

import numpy as np

from .container import TargetMesh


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
