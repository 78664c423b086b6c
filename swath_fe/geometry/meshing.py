"""Small tools to build closed triangle meshes from lofted cross-section rings.

Used by the example hull generator (``examples/generate_swath.py``) and by the
tests to make analytic hulls.  A hull is described by rings (closed polylines
in the (y, z) plane, counter-clockwise around material) at increasing x; rings
of equal vertex count are stitched with quads, planar faces are filled by ear
clipping, and coincident vertices are merged at the end.  A ring that collapses
to a point (a nose tip) or to a line (a knife-edge stern) needs no special
case: merging turns its band into a fan or a knife edge, and faces left with a
repeated vertex are dropped.

May import numpy only.
"""

from __future__ import annotations

import logging

import numpy as np

LOG = logging.getLogger(__name__)

__all__ = ["MeshBuilder", "triangulate_polygon"]


def _signed_area(p: np.ndarray) -> float:
    y, z = p[:, 0], p[:, 1]
    return 0.5 * float((y * np.roll(z, -1) - np.roll(y, -1) * z).sum())


def triangulate_polygon(points: np.ndarray) -> np.ndarray:
    """Triangulate a simple polygon by ear clipping.

    Parameters
    ----------
    points : (n, 2) float
        Polygon vertices, counter-clockwise, first point not repeated.
        Collinear vertices are allowed (they end up as triangle corners, so no
        T-junction is created along a straight edge).

    Returns
    -------
    (n - 2, 3) int
        Vertex indices of counter-clockwise triangles.

    Raises
    ------
    ValueError
        If the polygon is clockwise or no ear can be found (self-intersection).
    """
    p = np.asarray(points, dtype=float)
    n = p.shape[0]
    if n < 3:
        raise ValueError(f"polygon needs at least 3 vertices, got {n}")
    if _signed_area(p) <= 0:
        raise ValueError(f"polygon must be counter-clockwise with positive area, area = {_signed_area(p):.6g}")
    scale = float(np.ptp(p, axis=0).max())
    eps = 1e-12 * scale * scale
    idx = list(range(n))
    tris: list[tuple[int, int, int]] = []
    while len(idx) > 3:
        arr = p[idx]
        prv = np.roll(arr, 1, axis=0)
        nxt = np.roll(arr, -1, axis=0)
        cross = (arr[:, 0] - prv[:, 0]) * (nxt[:, 1] - arr[:, 1]) - (arr[:, 1] - prv[:, 1]) * (nxt[:, 0] - arr[:, 0])
        m = len(idx)
        clipped = False
        # Try the most convex candidates first: fewer slivers.
        for k in np.argsort(-cross).tolist():
            if cross[k] <= eps:
                break
            a, b, c = prv[k], arr[k], nxt[k]
            others = np.ones(m, dtype=bool)
            others[[(k - 1) % m, k, (k + 1) % m]] = False
            q = arr[others]
            if q.size:
                d1 = (b[0] - a[0]) * (q[:, 1] - a[1]) - (b[1] - a[1]) * (q[:, 0] - a[0])
                d2 = (c[0] - b[0]) * (q[:, 1] - b[1]) - (c[1] - b[1]) * (q[:, 0] - b[0])
                d3 = (a[0] - c[0]) * (q[:, 1] - c[1]) - (a[1] - c[1]) * (q[:, 0] - c[0])
                # closed triangle test: a vertex on the diagonal also blocks the ear
                inside = (d1 >= -eps) & (d2 >= -eps) & (d3 >= -eps)
                if inside.any():
                    continue
            tris.append((idx[(k - 1) % m], idx[k], idx[(k + 1) % m]))
            del idx[k]
            clipped = True
            break
        if not clipped:
            raise ValueError(f"ear clipping failed with {len(idx)} vertices left (self-intersecting polygon?)")
    tris.append((idx[0], idx[1], idx[2]))
    return np.asarray(tris, dtype=np.int64)


class MeshBuilder:
    """Accumulate triangles, then merge coincident vertices into one mesh.

    Parameters
    ----------
    merge_tol : float
        Vertices closer than about this (m) become one vertex.
    """

    def __init__(self, *, merge_tol: float = 1e-7) -> None:
        self.merge_tol = float(merge_tol)
        self._tris: list[np.ndarray] = []

    def add_triangles(self, tris: np.ndarray) -> None:
        """Add triangles, (k, 3, 3) float (vertex coordinates, outward winding)."""
        self._tris.append(np.asarray(tris, dtype=float).reshape(-1, 3, 3))

    def loft(self, x: np.ndarray, rings: list[np.ndarray]) -> None:
        """Stitch consecutive rings with quads.

        Parameters
        ----------
        x : (n,) float
            Ring positions, increasing, m.
        rings : list of n (m, 2) float arrays
            Ring vertices (y, z), counter-clockwise, same m for every ring.
        """
        for k in range(len(rings) - 1):
            r0 = _to3(x[k], rings[k])
            r1 = _to3(x[k + 1], rings[k + 1])
            if r0.shape != r1.shape:
                raise ValueError(f"rings {k} and {k + 1} differ in size: {r0.shape[0]} vs {r1.shape[0]}")
            a0, b0 = r0, np.roll(r0, -1, axis=0)
            a1, b1 = r1, np.roll(r1, -1, axis=0)
            # outward normal for CCW rings and increasing x: (P_j, P_j+1, Q_j)
            self.add_triangles(np.stack([a0, b0, a1], axis=1))
            self.add_triangles(np.stack([b0, b1, a1], axis=1))

    def cap(self, x: float, polygon: np.ndarray, *, outward: int) -> None:
        """Close a planar face ``x = const`` bounded by a CCW (y, z) polygon.

        Parameters
        ----------
        x : float
        polygon : (m, 2) float
            Counter-clockwise in (y, z).
        outward : {+1, -1}
            Direction of the outward normal along x.
        """
        poly = np.asarray(polygon, dtype=float)
        tri = triangulate_polygon(poly)
        if outward < 0:
            tri = tri[:, ::-1]
        self.add_triangles(_to3(x, poly)[tri])

    def build(self) -> tuple[np.ndarray, np.ndarray]:
        """Merge vertices and drop faces that collapsed.

        Returns
        -------
        vertices : (nv, 3) float
        faces : (nf, 3) int
        """
        t = np.concatenate(self._tris, axis=0)
        pts = t.reshape(-1, 3)
        key = np.round(pts / self.merge_tol).astype(np.int64)
        _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
        verts = pts[first]
        faces = inv.reshape(-1, 3)
        ok = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
        faces = faces[ok]
        # Faces that are geometrically flat (collinear corners) are slivers from
        # collapsed rings; they cancel in pairs across a knife edge.
        return verts, faces


def _to3(x: float, ring: np.ndarray) -> np.ndarray:
    r = np.asarray(ring, dtype=float)
    return np.column_stack([np.full(r.shape[0], float(x)), r[:, 0], r[:, 1]])
