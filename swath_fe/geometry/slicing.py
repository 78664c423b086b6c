"""Mesh slicing and the 2D polygon tools of the station cuts.

Holds the low-level geometry that works on plain arrays, with no hull record:

* :func:`slice_mesh`: cut a triangle mesh by many parallel planes at once
  (vectorised; loops keep their orientation, counter-clockwise around
  material);
* :func:`clip_below_waterline`: the triangles of a mesh below ``z = 0``, cut
  exactly at the waterline;
* :func:`clean_polyline`, :func:`polygon_moments`, :func:`wet_pieces`: the
  polygon helpers that turn one slice loop into wetted contours (``z <= 0``)
  and their area and first moments.

Slicing is done here rather than with ``trimesh.Trimesh.section``: it is much
faster for many stations (all planes in one pass), it needs neither
``shapely`` nor ``networkx``, and it keeps the orientation of every loop,
which the wetted-contour extraction relies on.

May import: numpy and :mod:`swath_fe.geometry.tolerances`.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .tolerances import TOL

__all__ = ["slice_mesh", "clip_below_waterline", "clean_polyline", "polygon_moments", "wet_pieces"]


# --------------------------------------------------------------------------
# Low-level slicing
# --------------------------------------------------------------------------
def _axes_2d(axis: int) -> tuple[int, int]:
    """In-plane axes for a cut normal to ``axis``, as a right-handed pair.

    (axis, a, b) is a cyclic permutation of (0, 1, 2), so "counter-clockwise in
    (a, b)" means "positive about +axis" for every axis.
    """
    return ((1, 2), (2, 0), (0, 1))[axis]


def slice_mesh(
    vertices: np.ndarray,
    faces: np.ndarray,
    positions: Sequence[float] | np.ndarray,
    *,
    axis: int = 0,
) -> list[list[tuple[np.ndarray, bool]]]:
    """Cut a triangle mesh by many parallel planes at once.

    The planes are ``coord[axis] = p`` for ``p`` in ``positions``.  A vertex is
    on the positive side when ``coord - p >= 0`` (a symbolic perturbation that
    makes vertices lying exactly on a plane harmless: every cut face has exactly
    two cut edges, faces lying in the plane are not cut).  Segments are chained
    through the mesh edges they cross, not through coordinates, so the loops are
    exact in topology.

    Parameters
    ----------
    vertices : (nv, 3) float
        Vertex coordinates, m.
    faces : (nf, 3) int
        Triangles, counter-clockwise seen from outside (outward normals).
    positions : (n,) float
        Plane positions along ``axis``, m.
    axis : int, keyword-only
        0 for transverse cuts ``x = p`` (loops in (y, z)), 2 for waterplane cuts
        (loops in (x, y)), 1 for (z, x).

    Returns
    -------
    loops : list of n lists of (points, closed)
        For each plane, its loops: ``points`` is an (m, 2) float array in the
        in-plane axes (see :func:`_axes_2d`), counter-clockwise around material;
        ``closed`` is False for a chain that ends at a boundary of an open mesh
        (its first and last points then lie on that boundary).  A plane that
        misses the mesh gets an empty list.
    """
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces, dtype=np.int64)
    pos = np.asarray(positions, dtype=float).ravel()
    out: list[list[tuple[np.ndarray, bool]]] = [[] for _ in range(pos.size)]
    if pos.size == 0 or f.size == 0:
        return out
    order = np.argsort(pos, kind="stable")
    ps = pos[order]
    a_ax, b_ax = _axes_2d(axis)
    c = v[:, axis]
    fc = c[f]
    # A face is cut by plane p when fmin < p <= fmax (see the side rule above).
    i0 = np.searchsorted(ps, fc.min(axis=1), side="right")
    i1 = np.searchsorted(ps, fc.max(axis=1), side="right")
    cnt = np.maximum(i1 - i0, 0)
    total = int(cnt.sum())
    if total == 0:
        return out
    fi = np.repeat(np.arange(f.shape[0]), cnt)
    first = np.cumsum(cnt) - cnt
    si = np.repeat(i0, cnt) + (np.arange(total) - np.repeat(first, cnt))

    fv = f[fi]  # (k, 3)
    d = c[fv] - ps[si][:, None]  # (k, 3)
    above = d >= 0.0
    n_above = above.sum(axis=1)
    lone_is_above = n_above == 1
    lone = np.where(lone_is_above, np.argmax(above, axis=1), np.argmin(above, axis=1))
    rows = np.arange(total)
    vl = fv[rows, lone]
    va = fv[rows, (lone + 1) % 3]
    vb = fv[rows, (lone + 2) % 3]

    nv = np.int64(v.shape[0])

    def edge(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # Canonical (low index first) so that both faces of an edge compute
        # bit-identical intersection points.
        lo = np.minimum(p, q)
        hi = np.maximum(p, q)
        plane = ps[si]
        dlo = c[lo] - plane
        dhi = c[hi] - plane
        t = dlo / (dlo - dhi)
        pa = v[lo, a_ax] + t * (v[hi, a_ax] - v[lo, a_ax])
        pb = v[lo, b_ax] + t * (v[hi, b_ax] - v[lo, b_ax])
        return lo * nv + hi, np.column_stack([pa, pb])

    k_la, p_la = edge(vl, va)
    k_bl, p_bl = edge(vb, vl)
    # Lone vertex below the plane: the segment runs from edge (B, L) to edge
    # (L, A); above: the reverse.  This makes loops counter-clockwise in the
    # in-plane axes around material for outward-wound faces.
    start_k = np.where(lone_is_above, k_la, k_bl)
    end_k = np.where(lone_is_above, k_bl, k_la)
    start_p = np.where(lone_is_above[:, None], p_la, p_bl)
    end_p = np.where(lone_is_above[:, None], p_bl, p_la)

    span = nv * nv
    gs = si.astype(np.int64) * span + start_k
    ge = si.astype(np.int64) * span + end_k
    srt = np.argsort(gs, kind="stable")
    gs_sorted = gs[srt]
    j = np.searchsorted(gs_sorted, ge)
    j = np.minimum(j, total - 1)
    has_next = gs_sorted[j] == ge
    nxt = np.where(has_next, srt[j], -1)
    ge_sorted = np.sort(ge)
    jp = np.minimum(np.searchsorted(ge_sorted, gs), total - 1)
    has_pred = ge_sorted[jp] == gs

    nxt_l = nxt.tolist()
    visited = np.zeros(total, dtype=bool)
    # Chains that start at an open boundary first, then the closed cycles.
    starts = np.concatenate([np.flatnonzero(~has_pred), np.flatnonzero(has_pred)])
    for s0 in starts.tolist():
        if visited[s0]:
            continue
        chain = []
        k = s0
        while k != -1 and not visited[k]:
            visited[k] = True
            chain.append(k)
            k = nxt_l[k]
        closed = k == s0
        idx = np.asarray(chain)
        pts = start_p[idx]
        if not closed:
            pts = np.vstack([pts, end_p[idx[-1]]])
        out[int(order[si[s0]])].append((pts, closed))
    return out


# --------------------------------------------------------------------------
# 2D polygon helpers
# --------------------------------------------------------------------------
def clean_polyline(p: np.ndarray, *, closed: bool, eps: float) -> np.ndarray:
    """Remove repeated and collinear vertices (ends of open polylines are kept).

    Parameters
    ----------
    p : (n, 2) float
    closed : bool
    eps : float
        Absolute distance below which two points are equal, m.

    Returns
    -------
    (m, 2) float
    """
    if p.shape[0] < 2:
        return p
    for _ in range(2):
        # repeated points
        if closed:
            dd = np.linalg.norm(p - np.roll(p, 1, axis=0), axis=1)
            keep = dd > eps
            if not keep.any():
                return p[:1]
        else:
            dd = np.linalg.norm(np.diff(p, axis=0), axis=1)
            keep = np.concatenate([[True], dd > eps])
            if not keep[-1] and p.shape[0] > 1:
                # keep the exact end point (it lies on the waterline)
                keep[-1] = True
                last_kept = np.flatnonzero(keep[:-1])[-1]
                if last_kept != 0:
                    keep[last_kept] = False
        p = p[keep]
        n = p.shape[0]
        if n < 3:
            return p
        # collinear points that continue straight on
        if closed:
            a = p - np.roll(p, 1, axis=0)
            b = np.roll(p, -1, axis=0) - p
        else:
            a = p[1:-1] - p[:-2]
            b = p[2:] - p[1:-1]
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        dot = (a * b).sum(axis=1)
        norm = np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1)
        straight = (np.abs(cross) <= TOL.collinear * norm) & (dot > 0)
        if closed:
            keep = ~straight
        else:
            keep = np.concatenate([[True], ~straight, [True]])
        if keep.all():
            break
        p = p[keep]
    return p


def polygon_moments(p: np.ndarray) -> tuple[float, float, float]:
    """Signed area and first moments of a polygon (implicitly closed).

    Parameters
    ----------
    p : (n, 2) float
        Vertices (y, z), m.

    Returns
    -------
    area : float, m^2 (positive for counter-clockwise)
    s_y : float, m^3 (integral of y dA)
    s_z : float, m^3 (integral of z dA)
    """
    y, z = p[:, 0], p[:, 1]
    y1, z1 = np.roll(y, -1), np.roll(z, -1)
    cr = y * z1 - y1 * z
    area = 0.5 * cr.sum()
    s_y = ((y + y1) * cr).sum() / 6.0
    s_z = ((z + z1) * cr).sum() / 6.0
    return float(area), float(s_y), float(s_z)


def wet_pieces(
    pts: np.ndarray, closed: bool, *, eps: float
) -> tuple[list[tuple[np.ndarray, bool]], bool]:
    """Cut one slice loop by ``z <= 0``.

    Parameters
    ----------
    pts : (n, 2) float
        Loop (y, z), m, oriented.
    closed : bool
        False for a chain of an open mesh.
    eps : float
        Snap distance to the waterline, m.

    Returns
    -------
    pieces : list of ((m, 2) float, is_open)
        Wetted pieces.  Open pieces start and end exactly on ``z = 0``.
    ok : bool
        False when an open chain ends below the waterline (the mesh's section
        does not close there).
    """
    p = pts.copy()
    z = p[:, 1]
    z[np.abs(z) <= eps] = 0.0
    wet = z < 0.0
    if not wet.any():
        return [], True
    if closed and wet.all():
        return [(p, False)], True
    if not closed and (wet[0] or wet[-1]):
        return [], False
    if closed:
        # start the walk at a dry point so that no wet run wraps around
        shift = int(np.flatnonzero(~wet)[0])
        p = np.roll(p, -shift, axis=0)
        wet = np.roll(wet, -shift)
    n = p.shape[0]
    w = np.concatenate([[0], wet.astype(np.int8), [0]])
    dw = np.diff(w)
    run_s = np.flatnonzero(dw == 1)
    run_e = np.flatnonzero(dw == -1) - 1
    pieces = []
    for i, j in zip(run_s.tolist(), run_e.tolist()):
        before = p[(i - 1) % n]
        after = p[(j + 1) % n]
        body = p[i : j + 1]
        pieces.append(
            (np.vstack([_cross_z0(body[0], before), body, _cross_z0(body[-1], after)]), True)
        )
    return pieces, True


def _cross_z0(wet_pt: np.ndarray, dry_pt: np.ndarray) -> np.ndarray:
    """Point where the segment from a wet point (z < 0) to a dry one crosses z = 0."""
    zw, zd = wet_pt[1], dry_pt[1]
    t = zw / (zw - zd)
    return np.array([wet_pt[0] + t * (dry_pt[0] - wet_pt[0]), 0.0])




# --------------------------------------------------------------------------
# Clipping at the calm waterline
# --------------------------------------------------------------------------
def clip_below_waterline(vertices: np.ndarray, faces: np.ndarray, eps: float) -> np.ndarray:
    """The part of a triangle mesh below the calm waterline ``z = 0``.

    Vertices within ``eps`` of the waterline are snapped onto it first; faces
    cut by ``z = 0`` are split exactly there (a face with one vertex below
    gives one triangle, with two below gives two), keeping the winding.

    Parameters
    ----------
    vertices : (nv, 3) float
        Vertex coordinates, m.
    faces : (nf, 3) int
        Triangles.
    eps : float
        Snap distance to the waterline, m.

    Returns
    -------
    (k, 3, 3) float
        The wetted triangles' corner coordinates, m (``z <= 0``).
    """
    v, f = vertices, faces
    z = v[:, 2].copy()
    z[np.abs(z) <= eps] = 0.0
    vv = v.copy()
    vv[:, 2] = z
    fz = z[f]
    below = fz < 0.0
    nb = below.sum(axis=1)
    tris = [vv[f[nb == 3]]]
    for count in (1, 2):
        sel = f[nb == count]
        if sel.size == 0:
            continue
        b = below[nb == count]
        lone = np.argmax(b, axis=1) if count == 1 else np.argmin(b, axis=1)
        r = np.arange(sel.shape[0])
        pl = vv[sel[r, lone]]
        pa = vv[sel[r, (lone + 1) % 3]]
        pb = vv[sel[r, (lone + 2) % 3]]
        p_la = _cut_z0(pl, pa)
        p_lb = _cut_z0(pl, pb)
        if count == 1:
            tris.append(np.stack([pl, p_la, p_lb], axis=1))
        else:
            tris.append(np.stack([p_la, pa, pb], axis=1))
            tris.append(np.stack([p_la, pb, p_lb], axis=1))
    return np.concatenate(tris, axis=0)


def _cut_z0(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Points where segments p -> q (rows, (k, 3)) cross z = 0; z set exactly to 0."""
    t = p[:, 2] / (p[:, 2] - q[:, 2])
    r = p + t[:, None] * (q - p)
    r[:, 2] = 0.0
    return r
