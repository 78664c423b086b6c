"""Wetted panel mesh of a twin hull for a 3D panel method, built from any hull.

The mesh is lofted between transverse cuts of the hull (:meth:`Hull.stations`
at chosen x), so it works for any CAD hull the strip model accepts, whatever
its triangulation.  Only the port demihull (y > 0) is meshed; the starboard
one is its mirror image in y = 0 (the symmetry a 3D solver exploits).

Each cut of the port demihull is one wetted piece:

* open (surface-piercing): a polyline from the inboard waterline point to the
  outboard one.  When the hull also has submerged-only cuts (a SWATH: the
  strut is shorter than the lower hull) the open polyline is split at the two
  strut/hull junctions (the re-entrant corners) into the inboard strut face,
  the lower-hull arc and the outboard strut face;
* closed (submerged): a loop, started at its highest point.

Every piece is resampled uniformly in arc length with the same number of
points per part at every cut, and neighbouring cuts are joined by quads.
Where the topology changes (the strut ends), the strut section is closed by a
planar cap and only the lower-hull arcs are lofted across; the hull ends are
closed by planar fans.  Cut positions are found by bisection on the topology,
so every end face is captured within 1e-5 L.

Conventions (theory.md): x forward, y to port, z up, origin on the calm
waterline.  :class:`PanelMesh` stores normals pointing INTO the body (the
project's n); solvers that want normals into the fluid (Capytaine) negate them.

May import numpy and scipy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Default target face count (both demihulls). Measured on SWATH 4 (4 wavelengths,
# lambda/B_overall 3.0-6.0, benchmarks/bench_capytaine.py --convergence): 3,084
# panels against 4,864 change the restrained midpoint M and V2 (incident +
# diffracted) by 0.03-0.45 %, the total M and V2 by 0.05-1.6 % and the roll RAO
# by 0.5-0.8 %, converging at about second order in the panel size (2,030
# panels: about twice those differences).  The strip/3D differences it is
# there to show are 10-50 %.  It costs 3.9 CPU s per frequency against 9.0 s.
DEFAULT_PANELS = 3000
_EPS_REL = 1e-5  # cut offset from the ends and topology changes, in units of L
_JUNCTION_MIN_TURN = math.radians(20.0)


@dataclass(frozen=True)
class PanelMesh:
    """Port half (y >= 0) of a twin hull's wetted surface, and its lid.

    Attributes
    ----------
    vertices : (nv, 3) float, m
    faces : (nf, 4) int
        Quads, counter-clockwise seen from the fluid (right-hand normal into
        the fluid); triangles repeat their last vertex.
    lid_vertices : (nl_v, 3) float, m
        Interior waterplane (z = 0) of the port strut, for the removal of
        irregular frequencies.
    lid_faces : (nl, 4) int
    n_stations : int
        Transverse cuts lofted.
    """

    vertices: np.ndarray
    faces: np.ndarray
    lid_vertices: np.ndarray
    lid_faces: np.ndarray
    n_stations: int

    @property
    def n_faces(self) -> int:
        """Faces of the half mesh."""
        return int(self.faces.shape[0])

    def _geom(self, v, f):
        """Centres (n, 3), normals into the FLUID (n, 3) and areas (n,) of
        quads split into the two triangles (a, b, c) and (a, c, d)."""
        a, b, c, d = (v[f[:, k]] for k in range(4))
        n1 = 0.5 * np.cross(b - a, c - a)
        n2 = 0.5 * np.cross(c - a, d - a)
        a1 = np.linalg.norm(n1, axis=1)
        a2 = np.linalg.norm(n2, axis=1)
        area = a1 + a2
        nvec = n1 + n2
        nn = np.linalg.norm(nvec, axis=1)
        normal = nvec / np.where(nn > 0, nn, 1.0)[:, None]
        c1 = (a + b + c) / 3
        c2 = (a + c + d) / 3
        centre = (a1[:, None] * c1 + a2[:, None] * c2) / np.where(area > 0, area, 1.0)[:, None]
        return centre, normal, area

    @property
    def centres(self) -> np.ndarray:
        """(nf, 3) float, m: face centroids."""
        return self._geom(self.vertices, self.faces)[0]

    @property
    def normals(self) -> np.ndarray:
        """(nf, 3) float: unit normals INTO the body (the project's n)."""
        return -self._geom(self.vertices, self.faces)[1]

    @property
    def areas(self) -> np.ndarray:
        """(nf,) float, m^2."""
        return self._geom(self.vertices, self.faces)[2]

    def full(self):
        """Both demihulls: (centres (2 nf, 3), normals into the body (2 nf, 3),
        areas (2 nf,)); the first nf faces are the port half, the next nf its
        mirror images in the same order."""
        c, n, a = self.centres, self.normals, self.areas
        m = np.array([1.0, -1.0, 1.0])
        return np.vstack([c, c * m]), np.vstack([n, n * m]), np.concatenate([a, a])

    def hydrostatics(self) -> dict:
        """Exact hydrostatics of the polyhedral surface of BOTH demihulls.

        Divergence theorem with the outward normal N: V = int z N_z dS,
        int x dV = int x^2/2 N_x dS, int z dV = int z^2/2 N_z dS, and the
        waterplane area A_wp = -int N_z dS (the cap at z = 0 closes the
        surface and adds nothing to the volume integrals).  Each quad is two
        flat triangles, integrated by the edge-midpoint rule (exact for
        quadratics).

        Returns
        -------
        dict with volume (m^3), waterplane_area (m^2), lcb, vcb (m) and
        wetted_surface (m^2)
        """
        v, f = self.vertices, self.faces
        tot = {"V": 0.0, "Mx": 0.0, "Mz": 0.0, "Awp": 0.0, "S": 0.0}
        for tri in ((0, 1, 2), (0, 2, 3)):
            p = [v[f[:, k]] for k in tri]
            nA = 0.5 * np.cross(p[1] - p[0], p[2] - p[0])  # outward normal times area
            mids = [(p[0] + p[1]) / 2, (p[1] + p[2]) / 2, (p[2] + p[0]) / 2]

            def quad(fun):
                return sum(fun(m) for m in mids) / 3.0

            tot["V"] += float((quad(lambda m: m[:, 2]) * nA[:, 2]).sum())
            tot["Mx"] += float((quad(lambda m: 0.5 * m[:, 0] ** 2) * nA[:, 0]).sum())
            tot["Mz"] += float((quad(lambda m: 0.5 * m[:, 2] ** 2) * nA[:, 2]).sum())
            tot["Awp"] += float(-nA[:, 2].sum())
            tot["S"] += float(np.linalg.norm(nA, axis=1).sum())
        vol = tot["V"]
        return {
            "volume": 2 * vol,
            "waterplane_area": 2 * tot["Awp"],
            "lcb": tot["Mx"] / vol,
            "vcb": tot["Mz"] / vol,
            "wetted_surface": 2 * tot["S"],
        }


# ---------------------------------------------------------------- helpers
def _arclength(p):
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
    return s


def _resample(p, n):
    """n points uniformly in arc length along the polyline p (m, 2)."""
    s = _arclength(p)
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, p[:, 0]), np.interp(t, s, p[:, 1])])


def _turning(p):
    """Signed turning angle (rad) at the interior vertices of a polyline;
    positive turns left (convex for a counter-clockwise contour)."""
    d = np.diff(p, axis=0)
    a, b = d[:-1], d[1:]
    return np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], (a * b).sum(axis=1))


def _junctions(p):
    """Indices (i, j) of the inboard and outboard strut/hull junctions of an
    open surface-piercing contour p (counter-clockwise, inboard end first),
    or None when it has no re-entrant corner of at least 20 degrees in each
    half.  A junction is where the cumulative re-entrant (right) turning from
    the waterline end reaches half its total over that half of the contour,
    which places it at a sharp corner and in the middle of a fillet."""
    s = _arclength(p)
    tv = _turning(p)  # at vertices 1 .. m-2
    neg = np.minimum(tv, 0.0)
    half = s[1:-1] < 0.5 * s[-1]
    out = []
    for side in (half, ~half):
        idx = np.nonzero(side)[0]
        if side is half:
            seq = idx
        else:
            seq = idx[::-1]
        c = np.cumsum(-neg[seq])
        if c.size == 0 or c[-1] < _JUNCTION_MIN_TURN:
            return None
        k = seq[int(np.searchsorted(c, 0.5 * c[-1]))]
        out.append(k + 1)  # vertex index in p
    i, j = out
    if not (0 < i < j < len(p) - 1):
        return None
    return i, j


def _open_inboard_first(p):
    """An open contour ordered from its inboard (smaller y) waterline end."""
    return p[::-1] if p[0, 0] > p[-1, 0] else p


def _loop_from_top(p):
    """Closed contour p (m, 2) as a loop starting and ending at its highest
    point (the first of equal ones), counter-clockwise."""
    k = int(np.argmax(p[:, 1]))
    q = np.vstack([p[k:], p[:k], p[k:k + 1]])
    return q


def _signed_area(p):
    """Area of the polygon p (m, 2) closed by the chord last -> first
    (positive counter-clockwise)."""
    q = np.roll(p, -1, axis=0)
    return 0.5 * float((p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]).sum())


def _preserve_area(parts, order, target):
    """Move the interior points of the resampled parts along their outward
    vertex normals, in proportion to the local turning angle (so straight
    faces stay put and curved ones move out to make up for the chords), until
    the section's area equals ``target`` (the area of the exact cut).  Part
    end points (waterline points, junctions, the loop's top point) stay.
    Without this, chords of about a tenth of the radius lose 1-2 % of the
    displacement."""
    for _ in range(3):
        ring = np.vstack([parts[n][(0 if i == 0 else 1):] for i, n in enumerate(order)])
        if np.allclose(ring[0], ring[-1]):
            ring = ring[:-1]
        deficit = target - _signed_area(ring)
        if abs(deficit) <= 1e-10 * abs(target):
            return parts
        moves, rate = {}, 0.0
        for n in order:
            q = parts[n]
            if len(q) < 3:
                continue
            d = np.diff(q, axis=0)
            ln = np.hypot(*d.T)
            nout = np.column_stack([d[:, 1], -d[:, 0]]) / np.where(ln > 0, ln, 1.0)[:, None]
            nv = nout[:-1] + nout[1:]
            nv /= np.maximum(np.hypot(*nv.T), 1e-300)[:, None]
            th = _turning(q)
            moves[n] = (th, nv)
            rate += float((th * 0.5 * (ln[:-1] + ln[1:])).sum())
        if abs(rate) < 1e-300:
            return parts
        c = deficit / rate
        for n, (th, nv) in moves.items():
            q = parts[n].copy()
            q[1:-1] += (c * th)[:, None] * nv
            parts[n] = q
    return parts


@dataclass
class _Cut:
    x: float
    kind: str  # 'open', 'strut', 'closed'
    parts: dict  # name -> (n, 2) resampled polyline


def _topology(st):
    if st.kind == "dry" or not st.contours:
        return None
    if len(st.contours) != 1:
        raise ValueError(
            f"3D panel mesh: the cut at x = {st.x:.6g} m has {len(st.contours)} wetted pieces per demihull; "
            "the mesh builder needs one (a demihull with one strut)"
        )
    return "open" if st.kind == "surface-piercing" else "closed"


def _cut_at(hull, xs):
    return hull.stations(x=np.atleast_1d(xs))


def _topology_segments(hull, n_scan=241):
    """[(x_a, x_b, topology)] of the wetted length, boundaries to 1e-6 L."""
    x0, x1 = hull.wetted_extent
    L = x1 - x0
    xs = x0 + L * (np.arange(n_scan) + 0.5) / n_scan
    tops = [_topology(s) for s in _cut_at(hull, xs)]
    bounds = [x0]
    kinds = [tops[0]]
    for i in range(1, n_scan):
        if tops[i] != tops[i - 1]:
            a, b = xs[i - 1], xs[i]
            ta = tops[i - 1]
            while b - a > 1e-6 * L:
                m = 0.5 * (a + b)
                if _topology(_cut_at(hull, [m])[0]) == ta:
                    a = m
                else:
                    b = m
            bounds.append(0.5 * (a + b))
            kinds.append(tops[i])
    bounds.append(x1)
    # The extreme cuts of a pointed end are dry or degenerate: find the wet
    # extent by bisection between the end and the first/last wet scan point.
    wet = [i for i, t in enumerate(tops) if t is not None]
    if wet:
        for end, inside in ((0, xs[wet[0]]), (len(bounds) - 1, xs[wet[-1]])):
            a, b = bounds[end], inside  # a: maybe dry, b: wet
            if _topology(_cut_at(hull, [a + (1e-6 * L if end == 0 else -1e-6 * L)])[0]) is not None:
                continue
            while abs(b - a) > 1e-6 * L:
                m = 0.5 * (a + b)
                if _topology(_cut_at(hull, [m])[0]) is None:
                    a = m
                else:
                    b = m
            bounds[end] = b
    return [(bounds[i], bounds[i + 1], kinds[i]) for i in range(len(kinds)) if kinds[i] is not None]


def _graded(a, b, h, eps):
    """Cut positions in [a + eps, b - eps]: spacing about h in the middle,
    refined toward both ends (where ends and strut ends change the shape
    fastest) with the map t - 0.35 sin(2 pi t) / (2 pi)."""
    n = max(2, int(math.ceil((b - a) / h)) + 1)
    t = np.linspace(0.0, 1.0, n)
    t = t - 0.35 * np.sin(2 * np.pi * t) / (2 * np.pi)
    return a + eps + (b - a - 2 * eps) * t


def build_panel_mesh(hull, panels: int = DEFAULT_PANELS) -> PanelMesh:
    """Wetted panel mesh of a twin hull with about ``panels`` faces in all.

    Parameters
    ----------
    hull : swath_fe.geometry.Hull
        A twin hull (``hull.twin``), one wetted piece per demihull per cut.
    panels : int
        Target face count of both demihulls (the port half gets half);
        the lid is extra.

    Returns
    -------
    PanelMesh

    Raises
    ------
    ValueError
        Not a twin hull, no wetted part, a cut with several pieces per
        demihull, or a strut whose junctions cannot be found.
    """
    src = getattr(hull, "source", "hull")
    if not getattr(hull, "twin", False):
        raise ValueError(f"hull {src!r}: the 3D panel mesh needs a twin hull (symmetric demihulls about y = 0)")
    panels = int(panels)
    if panels < 200:
        raise ValueError(f"[hydro] panels = {panels}: need at least 200 faces for a 3D panel mesh")
    x0, x1 = hull.wetted_extent
    L = x1 - x0
    eps = _EPS_REL * L
    segs = _topology_segments(hull)
    if not segs:
        raise ValueError(f"hull {src!r}: no wetted cut for the 3D panel mesh")
    # Split the surface-piercing cuts at the strut/hull junctions when every
    # one of them has both (a SWATH strut on a lower hull, or a prismatic
    # twin); a convex demihull (catamaran) has none and is one arc.
    xp = [np.linspace(a, b, 7)[1:-1] for a, b, k in segs if k == "open"]
    probe = [s for s in _cut_at(hull, np.concatenate(xp)) if _topology(s) == "open"] if xp else []
    has = [_junctions(_open_inboard_first(np.asarray(s.contours[0], dtype=float))) is not None for s in probe]
    swath = bool(has) and all(has)
    if has and any(has) and not swath:
        raise ValueError(f"hull {src!r}: strut/hull junctions found at some surface-piercing cuts and not at others; "
                         "the 3D mesh builder needs one section topology along the strut")
    # -- panel size from the wetted surface of one demihull, then corrected
    # once from the face count it gave ------------------------------------
    s_half = 0.5 * hull.hydrostatics().wetted_surface
    h = math.sqrt(s_half / (0.5 * panels))
    mesh = _build(hull, segs, h, eps, swath, src)
    h *= math.sqrt(2 * mesh.n_faces / panels)
    return _build(hull, segs, h, eps, swath, src)


def _build(hull, segs, h, eps, swath, src) -> PanelMesh:
    L = hull.wetted_extent[1] - hull.wetted_extent[0]
    # -- first pass: cuts at the target spacing; part lengths -----------------
    xs_all, seg_of = [], []
    for si, (a, b, k) in enumerate(segs):
        xs = _graded(a, b, h, eps)
        xs_all.append(xs)
        seg_of += [si] * len(xs)
    xs = np.concatenate(xs_all)
    sts = _cut_at(hull, xs)
    raw, areas = [], []
    for x, st, si in zip(xs, sts, seg_of):
        topo = _topology(st)
        if topo is None:
            raise ValueError(f"hull {src!r}: the cut at x = {x:.6g} m inside the wetted length is dry")
        p = np.asarray(st.contours[0], dtype=float)
        if topo == "open":
            p = _open_inboard_first(p)
            if swath:
                jn = _junctions(p)
                if jn is None:
                    raise ValueError(
                        f"hull {src!r}: cannot find the strut/hull junctions of the cut at x = {x:.6g} m "
                        "(no re-entrant corner of 20 deg or more on each side)"
                    )
                i, j = jn
                raw.append((x, "strut", {"inner": p[:i + 1], "arc": p[i:j + 1], "outer": p[j:]}))
            else:
                raw.append((x, "open", {"arc": p}))
        else:
            raw.append((x, "closed", {"arc": _loop_from_top(p)}))
        areas.append(_signed_area(p))
    lens = {}
    for _, _, parts in raw:
        for name, q in parts.items():
            lens[name] = max(lens.get(name, 0.0), float(_arclength(q)[-1]))
    npts = {name: max(3, int(math.ceil(lv / h)) + 1) for name, lv in lens.items()}
    if "inner" in npts:
        npts["inner"] = npts["outer"] = max(npts["inner"], npts["outer"])
    order = {"strut": ("inner", "arc", "outer"), "open": ("arc",), "closed": ("arc",)}
    cuts = [_Cut(x, k, _preserve_area({name: _resample(q, npts[name]) for name, q in parts.items()}, order[k], a))
            for (x, k, parts), a in zip(raw, areas)]
    # -- assemble ---------------------------------------------------------------
    verts: list = []
    faces: list = []

    def add(points3):
        i0 = sum(len(v) for v in verts)
        verts.append(points3)
        return i0 + np.arange(len(points3))

    def p3(x, q):
        return np.column_stack([np.full(len(q), x), q[:, 0], q[:, 1]])

    def loft(ia, ib):
        """Quads between index rows ia (at the smaller x) and ib."""
        for k in range(len(ia) - 1):
            faces.append([ia[k], ia[k + 1], ib[k + 1], ib[k]])

    def cap(ring, centre_idx, outward_minus_x):
        """Fan of triangles from a centre point to a closed ring of indices."""
        for k in range(len(ring) - 1):
            a, b = ring[k], ring[k + 1]
            faces.append([a, centre_idx, b, b] if outward_minus_x else [a, b, centre_idx, centre_idx])

    rows = []
    for c in cuts:
        rows.append({name: add(p3(c.x, q)) for name, q in c.parts.items()})

    def section_ring(ci, with_wl=True):
        """Indices of the closed boundary of cut ci's section (counter-
        clockwise in (y, z)), and its centroid point."""
        c, r = cuts[ci], rows[ci]
        if c.kind == "closed":
            ring = list(r["arc"])
        elif c.kind == "open":
            ring = list(r["arc"]) + [r["arc"][0]]
        else:
            ring = list(r["inner"]) + list(r["arc"][1:]) + list(r["outer"][1:]) + [r["inner"][0]]
        pts = np.vstack(verts)[ring[:-1]]
        cen = _polygon_centroid(pts[:, 1:])
        return ring, add(np.array([[c.x, cen[0], cen[1]]]))[0]

    def strut_ring(ci):
        """Boundary of the strut part of a 'strut' cut: inner face, the chord
        junction-junction, outer face, waterline chord."""
        r = rows[ci]
        ring = list(r["inner"]) + list(r["outer"]) + [r["inner"][0]]
        pts = np.vstack(verts)[ring[:-1]]
        cen = _polygon_centroid(pts[:, 1:])
        return ring, add(np.array([[cuts[ci].x, cen[0], cen[1]]]))[0]

    for ci in range(len(cuts)):
        a = cuts[ci]
        if ci == 0:
            ring, cidx = section_ring(0)
            cap(ring, cidx, outward_minus_x=True)
        if ci == len(cuts) - 1:
            ring, cidx = section_ring(ci)
            cap(ring, cidx, outward_minus_x=False)
            break
        b = cuts[ci + 1]
        ra, rb = rows[ci], rows[ci + 1]
        loft(ra["arc"], rb["arc"])
        if a.kind == b.kind == "strut":
            loft(ra["inner"], rb["inner"])
            loft(ra["outer"], rb["outer"])
        elif a.kind != b.kind:
            # strut end: close the strut section, and the sliver between
            # the junction chord and the other cut's arc ends.
            if a.kind == "strut":
                ring, cidx = strut_ring(ci)
                cap(ring, cidx, outward_minus_x=False)
                ja, jb = ra["arc"][0], ra["arc"][-1]
                t = rb["arc"][0]
                faces.append([jb, ja, t, t])
            elif b.kind == "strut":
                ring, cidx = strut_ring(ci + 1)
                cap(ring, cidx, outward_minus_x=True)
                ja, jb = rb["arc"][0], rb["arc"][-1]
                t = ra["arc"][0]
                faces.append([ja, jb, t, t])
            else:
                raise ValueError(
                    f"hull {src!r}: unsupported change of the section topology between x = {a.x:.6g} "
                    f"and {b.x:.6g} m ({a.kind} -> {b.kind})"
                )
    V = np.vstack(verts)
    F = np.asarray(faces, dtype=int)
    # merge coincident vertices (loop seams, collapsed ends)
    key = np.round(V / (1e-9 * L), 0)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    V = V[first]
    F = inv.ravel()[F]
    # drop faces of zero area (collapsed ends)
    tmp = PanelMesh(V, F, np.zeros((0, 3)), np.zeros((0, 4), dtype=int), len(cuts))
    keep = tmp.areas > 1e-12 * L * L
    lid_v, lid_f = _lid(cuts, h)
    return PanelMesh(V, F[keep], lid_v, lid_f, len(cuts))


def _polygon_centroid(p):
    """Area centroid (y, z) of a closed polygon p (m, 2) (first point not
    repeated); the vertex mean when the area vanishes."""
    q = np.roll(p, -1, axis=0)
    cr = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
    a = 0.5 * cr.sum()
    if abs(a) < 1e-12 * max(np.ptp(p), 1e-30) ** 2:
        return p.mean(axis=0)
    cy = ((p[:, 0] + q[:, 0]) * cr).sum() / (6 * a)
    cz = ((p[:, 1] + q[:, 1]) * cr).sum() / (6 * a)
    return np.array([cy, cz])


def _lid(cuts, h):
    """Quads on z = 0 between the waterline chords of consecutive surface-
    piercing cuts (the interior free surface of the port strut), normals -z."""
    verts, faces = [], []
    n = None
    wl = []
    for c in cuts:
        if c.kind == "strut":
            yi, yo = c.parts["inner"][0, 0], c.parts["outer"][-1, 0]
        elif c.kind == "open":
            yi, yo = c.parts["arc"][0, 0], c.parts["arc"][-1, 0]
        else:
            wl.append(None)
            continue
        wl.append((c.x, yi, yo))
    widths = [w[2] - w[1] for w in wl if w is not None]
    if not widths:
        return np.zeros((0, 3)), np.zeros((0, 4), dtype=int)
    n = max(2, int(math.ceil(max(widths) / h)) + 1)
    rows = []
    for w in wl:
        if w is None:
            rows.append(None)
            continue
        x, yi, yo = w
        y = np.linspace(yi, yo, n)
        i0 = sum(len(v) for v in verts)
        verts.append(np.column_stack([np.full(n, x), y, np.zeros(n)]))
        rows.append(i0 + np.arange(n))
    for a, b in zip(rows[:-1], rows[1:]):
        if a is None or b is None:
            continue
        for k in range(n - 1):
            # seen from below (-z), counter-clockwise: normal -z
            faces.append([a[k], b[k], b[k + 1], a[k + 1]])
    return np.vstack(verts), np.asarray(faces, dtype=int).reshape(-1, 4)
