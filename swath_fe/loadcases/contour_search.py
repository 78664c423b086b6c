"""Point search: target points to the station (and extra section) contours that carry them.

The strip model knows its pressures at the panel collocation points of each station.
A target point (x, y, z) finds its pressure there by these rules (used by
:mod:`.pressure`, :mod:`.mapping_sections` and :mod:`.orientation`):

* **along x** (:func:`station_weights`): linear between the two stations that bracket
  the point; a point before the first or after the last station uses that station's
  section unchanged (no extrapolation): the strip model has no information beyond its
  end stations, and the nearest section is its best estimate there (end caps and the
  tapered ends of a hull that lie outside the station range get that section's
  pressure at the nearest contour point);
* **along the contour** (:func:`section_geometries`): the point's (y, z) is projected
  onto the station's panel polyline of its own side (panels of the demihull at y > 0
  for points with y > 0, the others for y <= 0; all panels when that side has none),
  and the pressure is interpolated linearly in arc length between the collocation
  points of the two panels around the projection (constant beyond the first/last
  collocation point of an open contour, periodic on a closed one).  With point normals
  given, panels whose outward normal faces away from the point's normal are penalized,
  which picks the right face of a thin strut for points off the moulded surface;
* **far points** (:func:`slot_weights`, :func:`far_points`): a contour farther than
  DISTANCE_WARN_FRACTION of its section's size from the point is not used when the
  other bracketing one is near; points far from both are far points.

Imports: numpy and :mod:`.section_data`.
"""

from __future__ import annotations

import contextlib
import functools

import numpy as np

from .section_data import FrequencyData


#: A target point farther than this fraction of the section size from the nearest
#: station contour gets a warning (the mesh does not follow the hull).
DISTANCE_WARN_FRACTION = 0.05


class _SideGeometry:
    """Panels of one side of one section as chains along the contour."""

    def __init__(self, panels, idx: np.ndarray, tol: float):
        self.idx = idx  # global panel indices, chain order
        a = panels.start[idx]
        b = panels.end[idx]
        self.a, self.b = a, b
        self.d = b - a
        self.L = np.hypot(self.d[:, 0], self.d[:, 1])
        self.L2 = np.where(self.L > 0, self.L**2, 1.0)
        self.out = -np.asarray(panels.normals)[idx]  # outward (panels' normals point into the body)
        body = np.asarray(panels.body)[idx]
        n = idx.size
        # split into chains of adjacent panels of one body
        breaks = [0]
        for k in range(n - 1):
            ends_k = np.array([a[k], b[k]])
            ends_n = np.array([a[k + 1], b[k + 1]])
            dmin = np.min(np.linalg.norm(ends_k[:, None, :] - ends_n[None, :, :], axis=2))
            if body[k] != body[k + 1] or dmin > tol:
                breaks.append(k + 1)
        breaks.append(n)
        self.chain = np.empty(n, dtype=int)
        self.orient = np.ones(n)  # +1: traversal runs start -> end
        self.S = np.zeros(n)  # arc length at each panel's entry point
        self.chains = []
        colloc = np.asarray(panels.midpoints)[idx]
        for c, (i0, i1) in enumerate(zip(breaks[:-1], breaks[1:])):
            ks = np.arange(i0, i1)
            self.chain[ks] = c
            for j, k in enumerate(ks):
                if len(ks) == 1:
                    break
                if j < len(ks) - 1:
                    nxt = np.array([a[k + 1], b[k + 1]])
                    de = np.min(np.linalg.norm(nxt - b[k], axis=1))
                    da = np.min(np.linalg.norm(nxt - a[k], axis=1))
                    self.orient[k] = 1.0 if de <= da else -1.0
                else:
                    prv = np.array([a[k - 1], b[k - 1]])
                    da = np.min(np.linalg.norm(prv - a[k], axis=1))
                    de = np.min(np.linalg.norm(prv - b[k], axis=1))
                    self.orient[k] = 1.0 if da <= de else -1.0
            self.S[ks] = np.concatenate([[0.0], np.cumsum(self.L[ks])[:-1]])
            total = float(self.L[ks].sum())
            entry0 = a[ks[0]] if self.orient[ks[0]] > 0 else b[ks[0]]
            exitn = b[ks[-1]] if self.orient[ks[-1]] > 0 else a[ks[-1]]
            closed = len(ks) >= 3 and float(np.linalg.norm(entry0 - exitn)) <= tol
            tc = np.clip(np.einsum("kd,kd->k", colloc[ks] - a[ks], self.d[ks]) / self.L2[ks], 0.0, 1.0)
            sc = self.S[ks] + np.where(self.orient[ks] > 0, tc, 1.0 - tc) * self.L[ks]
            self.chains.append((ks, sc, closed, total))

    #: Grid cells across the larger side of the section's box (the candidate grid).
    GRID_CELLS = 160
    #: Cells with more candidate panels than this are searched over every panel.
    MAX_CANDIDATES = 6

    def _grid(self, cells: np.ndarray | None = None):
        """Candidate panels of grid cells over the section, computed for the
        cells asked for on first use (the cells the target's points fall in).

        For a cell with centre o and half-diagonal rho, a panel j can be the
        nearest for some point of the cell only if d_j(o) <= D(o) + 2 rho
        (D the least distance from o to a panel): any point q of the cell has
        dist(q, j) >= d_j(o) - rho and a best distance <= D(o) + rho.

        Returns
        -------
        cand : (n_cells, MAX_CANDIDATES) int, ascending, -1 padded
        count : (n_cells,) int; 0: more candidates than MAX_CANDIDATES (search
            every panel); -1: not computed
        """
        if getattr(self, "_cand", None) is None:
            pts = np.vstack([self.a, self.b])
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            size = float(max(np.max(hi - lo), 1e-9))
            lo, hi = lo - 0.25 * size, hi + 0.25 * size
            c = float(np.max(hi - lo)) / self.GRID_CELLS
            n = np.maximum(1, np.ceil((hi - lo) / c).astype(int))
            self._glo, self._gc, self._gn, self._gsize = lo, c, n, size
            # int32: half the memory of a grid (up to 160^2 cells) that a load-case
            # build keeps for every section (geometry_scope); panel indices fit
            self._cand = np.full((int(n[0] * n[1]), self.MAX_CANDIDATES), -1, dtype=np.int32)
            self._count = np.full(int(n[0] * n[1]), -1, dtype=np.int32)
        if cells is not None:
            new = np.unique(cells[self._count[cells] < 0])
            if new.size:
                c, n = self._gc, self._gn
                o = self._glo + c * (np.column_stack([new // n[1], new % n[1]]) + 0.5)  # (m, 2) centres
                t = np.clip(np.einsum("mkd,kd->mk", o[:, None, :] - self.a[None], self.d) / self.L2, 0.0, 1.0)
                d = np.sqrt(np.sum((self.a[None] + t[..., None] * self.d[None] - o[:, None, :]) ** 2, axis=2))
                ok = d <= d.min(axis=1, keepdims=True) + np.sqrt(2.0) * c + 1e-9 * self._gsize
                count = ok.sum(axis=1)
                C = self.MAX_CANDIDATES
                # ascending candidate indices: ties go to the lowest index, as over every panel
                order = np.argsort(~ok, axis=1, kind="stable")[:, :C]
                self._cand[new] = np.where(np.arange(C)[None, :] < count[:, None], order, -1)
                self._count[new] = np.where(count <= C, count, 0)
        return self._cand, self._count

    @staticmethod
    def _score(qy, qz, ay, az, dy, dz, L2, oy, oz, uy, uz, use, penalty):
        """Foot parameter t and squared distance of each point (qy, qz: (m,))
        to each of its candidate panels (start ay, az, direction dy, dz, outward
        normal oy, oz: (m, k) or (k,)), and the score that prefers panels facing
        like the point's unit normal (uy, uz; None: no preference).  Written per
        component: reductions over a last axis of length 2 cost more than the
        arithmetic."""
        ry = qy[:, None] - ay
        rz = qz[:, None] - az
        t = np.clip((ry * dy + rz * dz) / L2, 0.0, 1.0)
        ey = ry - t * dy
        ez = rz - t * dz
        dist2 = ey * ey + ez * ez
        if uy is None:
            return t, dist2, dist2, None
        bad = ((uy[:, None] * oy + uz[:, None] * oz) < 0) & use[:, None]
        return t, dist2, dist2 + penalty * bad, bad

    def _nearest(self, q, nq, penalty):
        """Per point: the panel of least score (distance, plus ``penalty`` if it
        faces against the point's normal), its foot parameter t and distance^2.

        The same panel as a search over every panel (ties go to the lowest
        index), found among the few candidates of the point's grid cell
        (:meth:`_grid`); points outside the grid, in a cell with many
        candidates, or whose nearest candidate faces the wrong way (a facing
        panel elsewhere could win) are searched over every panel.
        """
        m, K = q.shape[0], self.a.shape[0]
        qy, qz = q[:, 0], q[:, 1]
        uy = uz = use = None
        if nq is not None:
            nn = np.hypot(nq[:, 0], nq[:, 1])
            use = nn > 0.3
            inv = np.where(use, 1.0 / np.where(nn > 0, nn, 1.0), 0.0)
            uy, uz = nq[:, 0] * inv, nq[:, 1] * inv
        ay, az, dy, dz = self.a[:, 0], self.a[:, 1], self.d[:, 0], self.d[:, 1]
        oy, oz = self.out[:, 0], self.out[:, 1]
        k = np.zeros(m, dtype=int)
        tk = np.zeros(m)
        d2k = np.zeros(m)
        brute = np.ones(m, dtype=bool)
        if K > 2 and m > 0:
            self._grid()
            iy = np.floor((qy - self._glo[0]) / self._gc).astype(np.int64)
            iz = np.floor((qz - self._glo[1]) / self._gc).astype(np.int64)
            inside = (iy >= 0) & (iy < self._gn[0]) & (iz >= 0) & (iz < self._gn[1])
            cell = np.where(inside, iy * self._gn[1] + iz, 0)
            cand, count = self._grid(cell[inside])
            cnt = np.where(inside, count[cell], 0)
            order = np.argsort(cnt, kind="stable")
            edges = np.searchsorted(cnt[order], np.arange(1, self.MAX_CANDIDATES + 2))
            for C in range(1, self.MAX_CANDIDATES + 1):
                g = order[edges[C - 1]:edges[C]]
                if g.size == 0:
                    continue
                cg = cand[cell[g], :C]
                t, dist2, score, bad = self._score(
                    qy[g], qz[g], ay[cg], az[cg], dy[cg], dz[cg], self.L2[cg], oy[cg], oz[cg],
                    None if uy is None else uy[g], None if uz is None else uz[g],
                    None if use is None else use[g], penalty)
                j = np.argmin(score, axis=1)
                r = np.arange(g.size)
                # The cell's candidates hold the point's nearest panel by
                # distance.  If that one faces the right way, its score is the
                # least over every panel; if it faces the wrong way, a facing
                # panel outside the candidates can score less than the best
                # candidate: those points go to the search over every panel.
                # (Judging on the best-scoring candidate instead missed such a
                # panel: 1 point in 20,000 of test_reliability's search.)
                good = np.ones(g.size, dtype=bool) if bad is None else ~bad[r, np.argmin(dist2, axis=1)]
                gg = g[good]
                k[gg], tk[gg], d2k[gg] = cg[r, j][good], t[r, j][good], dist2[r, j][good]
                brute[gg] = False
        todo = np.flatnonzero(brute)
        for c0 in range(0, todo.size, 4096):  # every panel: a few points at a time (memory)
            tt = todo[c0:c0 + 4096]
            t, dist2, score, _ = self._score(
                qy[tt], qz[tt], ay, az, dy, dz, self.L2, oy, oz,
                None if uy is None else uy[tt], None if uz is None else uz[tt],
                None if use is None else use[tt], penalty)
            j = np.argmin(score, axis=1)
            r2 = np.arange(tt.size)
            k[tt], tk[tt], d2k[tt] = j, t[r2, j], dist2[r2, j]
        return k, tk, d2k

    def project(self, q: np.ndarray, nq: np.ndarray | None, penalty: float):
        """Interpolation of each point (y, z) in ``q``: global panel indices (i0, i1),
        weights (w0, w1), distance to the contour and the outward normal there."""
        m = q.shape[0]
        k, tk, d2k = self._nearest(q, nq, penalty)
        dist = np.sqrt(d2k)
        s = self.S[k] + np.where(self.orient[k] > 0, tk, 1.0 - tk) * self.L[k]
        i0 = np.zeros(m, dtype=int)
        i1 = np.zeros(m, dtype=int)
        w1 = np.zeros(m)
        ch = self.chain[k]
        for c, (ks, sc, closed, total) in enumerate(self.chains):
            sel = np.flatnonzero(ch == c)
            if sel.size == 0:
                continue
            ss = s[sel]
            if closed:
                sx = np.concatenate([[sc[-1] - total], sc, [sc[0] + total]])
                kx = np.concatenate([[ks[-1]], ks, [ks[0]]])
            else:
                sx, kx = sc, ks
            j = np.clip(np.searchsorted(sx, ss, side="right") - 1, 0, sx.size - 1)
            j1 = np.minimum(j + 1, sx.size - 1)
            span = sx[j1] - sx[j]
            with np.errstate(divide="ignore", invalid="ignore"):
                f = np.where(span > 0, (ss - sx[j]) / np.where(span > 0, span, 1.0), 0.0)
            f = np.clip(f, 0.0, 1.0)
            i0[sel] = self.idx[kx[j]]
            i1[sel] = self.idx[kx[j1]]
            w1[sel] = f
        return i0, i1, 1.0 - w1, w1, dist, self.out[k]


class _SectionGeometry:
    def __init__(self, panels):
        pts = np.vstack([panels.start, panels.end])
        self.size = float(np.hypot(*np.ptp(pts, axis=0)))
        tol = 1e-6 * max(self.size, 1e-9)
        pos = np.asarray(panels.positive_side, dtype=bool)
        everything = np.arange(panels.n)
        self.sides = {}
        for key, mask in (("pos", pos), ("neg", ~pos)):
            idx = np.flatnonzero(mask)
            self.sides[key] = _SideGeometry(panels, idx if idx.size else everything, tol)

    def project(self, yz, nyz=None):
        n = yz.shape[0]
        i0 = np.zeros(n, dtype=int)
        i1 = np.zeros(n, dtype=int)
        w0 = np.zeros(n)
        w1 = np.zeros(n)
        dist = np.zeros(n)
        out = np.zeros((n, 2))
        side_pos = yz[:, 0] > 0
        for key, sel in (("pos", np.flatnonzero(side_pos)), ("neg", np.flatnonzero(~side_pos))):
            if sel.size == 0:
                continue
            r = self.sides[key].project(yz[sel], None if nyz is None else nyz[sel], penalty=self.size**2)
            i0[sel], i1[sel], w0[sel], w1[sel], dist[sel], out[sel] = r
        return i0, i1, w0, w1, dist, out


#: Contour geometries of section panels, kept between the calls inside one
#: :func:`geometry_scope` (one load-case build asks for the same sections'
#: geometries several times: the far-point check, the extra mapping sections,
#: the pressures, the orientation; each geometry fills its candidate grid as
#: points come, the same candidates whichever call asks first).  Keyed on
#: ``id`` of the panels, with the panels held in the entry so that the id
#: cannot be reused while it is kept.  None outside a scope: a geometry's grid
#: is up to 1.4 MB, and a run's 60 of them are not worth holding afterwards.
_GEOMETRIES: dict | None = None


@contextlib.contextmanager
def geometry_scope():
    """Keep the contour geometries built inside (:func:`section_geometries`)
    until the outermost scope ends."""
    global _GEOMETRIES
    if _GEOMETRIES is not None:  # nested: the outer scope keeps them
        yield
        return
    _GEOMETRIES = {}
    try:
        yield
    finally:
        _GEOMETRIES = None


def in_geometry_scope(fn):
    """``fn`` run inside :func:`geometry_scope` (a decorator)."""

    @functools.wraps(fn)
    def scoped(*args, **kwargs):
        with geometry_scope():
            return fn(*args, **kwargs)

    return scoped


def section_geometry(panels) -> _SectionGeometry:
    """The contour geometry of one section's panels: the one kept inside a
    :func:`geometry_scope`, else built new."""
    if _GEOMETRIES is None:
        return _SectionGeometry(panels)
    hit = _GEOMETRIES.get(id(panels))
    if hit is not None and hit[0] is panels:
        return hit[1]
    geom = _SectionGeometry(panels)
    _GEOMETRIES[id(panels)] = (panels, geom)
    return geom


def section_geometries(fd: FrequencyData) -> dict[int, _SectionGeometry]:
    """The contour geometry of each distinct section solution of ``fd``, by ``id``
    of the solution (identical sections share one geometry); its ``project((n, 2)
    yz, (n, 2) normals or None)`` gives the interpolation of points on the contour."""
    out = {}
    for s in fd.solutions:
        if id(s) not in out:
            out[id(s)] = section_geometry(s.panels)
    return out


def station_weights(xs: np.ndarray, x: np.ndarray):
    """Two (station index, weight) pairs per point; the nearest station beyond the ends."""
    order = np.argsort(xs)
    xs_s = xs[order]
    n = xs_s.size
    if n == 1:
        z = np.zeros(x.size, dtype=int)
        return order[z], order[z], np.ones(x.size), np.zeros(x.size)
    i = np.clip(np.searchsorted(xs_s, x, side="right") - 1, 0, n - 2)
    t = np.clip((x - xs_s[i]) / (xs_s[i + 1] - xs_s[i]), 0.0, 1.0)
    return order[i], order[i + 1], 1.0 - t, t


def slot_projections(fd: FrequencyData, geoms, x, y, z, nyz):
    """Project points onto their two bracketing stations' contours.

    Returns two slots (the station below and above in x), each with the station
    weights ``w`` (n,), the relative and absolute distances to that station's
    contour (n,), and per distinct section solution the interpolation
    ``{solution id: (points, i0, i1, w0, w1)}``.
    """
    sa, sb, wa, wb = station_weights(fd.x, x)
    uid = np.array([id(s) for s in fd.solutions])
    slots = []
    for s_idx, ww in ((sa, wa), (sb, wb)):
        rel = np.zeros(x.size)
        dist = np.zeros(x.size)
        proj = {}
        for u_id, geom in geoms.items():
            use = np.flatnonzero(uid[s_idx] == u_id)
            if use.size == 0:
                continue
            i0, i1, w0, w1, d, _ = geom.project(np.column_stack([y[use], z[use]]), None if nyz is None else nyz[use])
            dist[use] = d
            rel[use] = d / max(geom.size, 1e-12)
            proj[u_id] = (use, i0, i1, w0, w1)
        slots.append({"w": ww, "rel": rel, "dist": dist, "proj": proj})
    return slots


def slot_weights(slots):
    """Station weights actually used, with the relative and absolute distance of the
    contours used.  Linear in x between the bracketing stations; but where one of the
    two contours lies farther than DISTANCE_WARN_FRACTION of its section from the point
    and the other does not (the section changes its shape between them: a strut end,
    a tapering nose), only the near one is used, as beyond the end stations."""
    (a, b) = slots
    wa, wb = a["w"].copy(), b["w"].copy()
    far_a = (a["rel"] > DISTANCE_WARN_FRACTION) & (wa > 0)
    far_b = (b["rel"] > DISTANCE_WARN_FRACTION) & (wb > 0)
    only_b = far_a & ~far_b & (wb > 0)
    only_a = far_b & ~far_a & (wa > 0)
    wa[only_b], wb[only_b] = 0.0, 1.0
    wa[only_a], wb[only_a] = 1.0, 0.0
    rel = np.maximum(np.where(wa > 0, a["rel"], 0.0), np.where(wb > 0, b["rel"], 0.0))
    dist = np.maximum(np.where(wa > 0, a["dist"], 0.0), np.where(wb > 0, b["dist"], 0.0))
    return (wa, wb), rel, dist


def far_points(fd: FrequencyData, points: np.ndarray, normals: np.ndarray | None) -> np.ndarray:
    """(n,) bool: wet points farther than DISTANCE_WARN_FRACTION of the section size from
    the contours the mapping would use for them (see :func:`slot_weights`)."""
    out = np.zeros(points.shape[0], dtype=bool)
    wet = np.flatnonzero(points[:, 2] <= 0.0)
    if wet.size == 0:
        return out
    geoms = section_geometries(fd)
    x, y, z = points[wet].T
    nyz = None if normals is None else normals[wet][:, 1:3]
    _, rel, _ = slot_weights(slot_projections(fd, geoms, x, y, z, nyz))
    out[wet] = rel > DISTANCE_WARN_FRACTION
    return out
