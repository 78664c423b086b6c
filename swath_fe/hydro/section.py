"""Section geometry: validated body contours and their panelling.

A :class:`Section` is one ship cross-section in the (y, z) plane: one or more
bodies, each given by the ordered vertices of its wetted contour, optionally
mirrored in y = 0 (a twin hull).  The vertices define the geometry; the panels
on which the source strengths live are laid out here, graded toward the
waterline and toward corners, where the flow is singular.

May import numpy only.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

LOG = logging.getLogger(__name__)

# Tolerances, relative to the section's overall size (one named place).
TOL_WATERLINE = 1e-9  # an end vertex within this of z = 0 lies on the waterline
TOL_DUPLICATE = 1e-12  # consecutive vertices closer than this are merged
CORNER_ANGLE_DEG = 25.0  # turning angle above which a vertex is a corner
DEFAULT_PANELS_PER_BODY = 100
DEFAULT_GRADING = 0.5
# The default panelling puts a multiple of this many panels on every edge, so
# that the two coarser levels of the three-level error estimate (half and a
# quarter of the panels, swath_fe.hydro.richardson) are exactly nested in it.
LEVEL_MULTIPLE = 4


@dataclass(frozen=True)
class Body:
    """One body of a section, with its contour oriented counter-clockwise.

    Attributes
    ----------
    vertices : (n, 2) float, m
        Contour vertices (y, z), ordered so that the body lies to the LEFT
        (counter-clockwise).  For a surface-piercing body the first and last
        vertices are on z = 0 (an open polyline); for a submerged one the
        polygon is closed implicitly (last vertex joins the first).
    surface_piercing : bool
    corners : (m,) int
        Indices of vertices that are panel break points (ends and corners).
    """

    vertices: np.ndarray
    surface_piercing: bool
    corners: np.ndarray

    @property
    def waterline_ends(self) -> tuple[float, float]:
        """(y_min, y_max) of the body's waterline crossing, m (surface-piercing only)."""
        y0, y1 = self.vertices[0, 0], self.vertices[-1, 0]
        return (min(y0, y1), max(y0, y1))


@dataclass(frozen=True)
class PanelSet:
    """Straight constant-strength panels.

    Attributes
    ----------
    start, end : (n, 2) float, m
        Panel end points (y, z).
    body : (n,) int
        Index of the body each panel belongs to (-1 for free-surface lids).
    """

    start: np.ndarray
    end: np.ndarray
    body: np.ndarray
    colloc: np.ndarray | None = None
    curvature: np.ndarray | None = None

    def __post_init__(self):
        # Collocation points on the true contour and the panels' curvature:
        # a flat panel unless the contour says otherwise.
        if self.colloc is None:
            object.__setattr__(self, "colloc", 0.5 * (self.start + self.end))
        if self.curvature is None:
            object.__setattr__(self, "curvature", np.zeros(self.start.shape[0]))

    @property
    def n(self) -> int:
        return self.start.shape[0]

    @property
    def midpoints(self) -> np.ndarray:
        """(n, 2) float, m: the collocation points, on the given contour at the
        middle (in arc length) of each panel; the chord midpoint for flat ones."""
        return self.colloc

    @property
    def lengths(self) -> np.ndarray:
        """(n,) float, m."""
        return np.hypot(*(self.end - self.start).T)

    @property
    def tangents(self) -> np.ndarray:
        """(n, 2) float, unit vectors from start to end."""
        d = self.end - self.start
        return d / np.hypot(*d.T)[:, None]

    @property
    def normals(self) -> np.ndarray:
        """(n, 2) float: left-hand unit normals, into the body for CCW contours."""
        t = self.tangents
        return np.column_stack([-t[:, 1], t[:, 0]])

    def mirrored(self) -> "PanelSet":
        """The mirror image in y = 0, with start and end swapped so the normals
        still point into the (mirrored) body."""
        flip = np.array([-1.0, 1.0])
        return PanelSet(
            start=self.end * flip,
            end=self.start * flip,
            body=self.body.copy(),
            colloc=self.colloc * flip,
            curvature=self.curvature.copy(),
        )

    @staticmethod
    def concat(sets) -> "PanelSet":
        sets = [s for s in sets if s.n]
        if not sets:
            empty = np.zeros((0, 2))
            return PanelSet(empty, empty.copy(), np.zeros(0, dtype=int))
        return PanelSet(
            np.concatenate([s.start for s in sets]),
            np.concatenate([s.end for s in sets]),
            np.concatenate([s.body for s in sets]),
            np.concatenate([s.colloc for s in sets]),
            np.concatenate([s.curvature for s in sets]),
        )


def _as_contour(points, index: int) -> np.ndarray:
    where = f"contour {index}"
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where}: cannot be read as an (n, 2) float array of (y, z): {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{where}: expected an (n, 2) array of (y, z) vertices, got shape {arr.shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.argwhere(bad)[0, 0])
        raise ValueError(f"{where}: vertex {i} is not finite: (y, z) = ({float(arr[i, 0])!r}, {float(arr[i, 1])!r})")
    if arr.shape[0] < 3:
        raise ValueError(f"{where}: needs at least 3 vertices, got {arr.shape[0]}")
    return arr


def _segments_intersect(p1, p2, q1, q2, tol):
    """Proper intersection test of segment arrays (broadcast), excluding touching ends."""

    def cross(a, b):
        return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]

    r = p2 - p1
    s = q2 - q1
    denom = cross(r, s)
    qp = q1 - p1
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(qp, s) / denom
        u = cross(qp, r) / denom
    ok = np.abs(denom) > tol**2
    return ok & (t > tol) & (t < 1 - tol) & (u > tol) & (u < 1 - tol)


def _check_simple(polys, closed_flags, scale):
    """Raise if any contour segment properly crosses another (self or other body)."""
    segs, owner = [], []
    for k, (v, closed) in enumerate(zip(polys, closed_flags)):
        a = v
        b = np.roll(v, -1, axis=0) if closed else v[1:]
        a = a if closed else v[:-1]
        segs.append(np.stack([a, b], axis=1))
        owner.append(np.full(len(a), k))
    seg = np.concatenate(segs)
    own = np.concatenate(owner)
    p1, p2 = seg[:, None, 0], seg[:, None, 1]
    q1, q2 = seg[None, :, 0], seg[None, :, 1]
    hit = _segments_intersect(p1, p2, q1, q2, 1e-9)
    hit = np.triu(hit, 1)
    if hit.any():
        i, j = np.argwhere(hit)[0]
        pt = seg[i, 0]
        what = "self-intersecting contour" if own[i] == own[j] else "contours intersect each other"
        raise ValueError(
            f"{what}: segment {i} of contour {own[i]} from ({seg[i,0,0]:.6g}, {seg[i,0,1]:.6g}) "
            f"crosses segment {j} of contour {own[j]} near ({pt[0]:.6g}, {pt[1]:.6g})"
        )


def _build_body(arr: np.ndarray, index: int, scale: float, corner_angle: float) -> Body:
    where = f"contour {index}"
    tol_wl = TOL_WATERLINE * scale
    z = arr[:, 1]
    above = z > tol_wl
    if above.any():
        i = int(np.argmax(z))
        raise ValueError(
            f"{where}: vertex {i} lies above the waterline z = 0: (y, z) = ({arr[i,0]:.6g}, {arr[i,1]:.6g}); "
            "give only the wetted contour (z <= 0)"
        )
    # Merge coincident consecutive vertices (CAD slices often repeat points).
    keep = np.ones(len(arr), dtype=bool)
    keep[1:] = np.hypot(*np.diff(arr, axis=0).T) > TOL_DUPLICATE * scale
    arr = arr[keep]
    ends_on_wl = abs(arr[0, 1]) <= tol_wl and abs(arr[-1, 1]) <= tol_wl
    if ends_on_wl and np.hypot(*(arr[-1] - arr[0])) > TOL_DUPLICATE * scale:
        piercing = True
        arr = arr.copy()
        arr[0, 1] = arr[-1, 1] = 0.0
        interior_on_wl = np.abs(arr[1:-1, 1]) <= tol_wl
        if interior_on_wl.any():
            i = int(np.argmax(interior_on_wl)) + 1
            raise ValueError(
                f"{where}: interior vertex {i} touches the waterline at y = {arr[i,0]:.6g}; "
                "split the contour into one body per waterline crossing pair"
            )
    else:
        if np.hypot(*(arr[-1] - arr[0])) <= TOL_DUPLICATE * scale:
            arr = arr[:-1]
        on_wl = np.abs(arr[:, 1]) <= tol_wl
        if on_wl.any() or abs(arr[0, 1]) <= tol_wl or abs(arr[-1, 1]) <= tol_wl:
            i = 0 if abs(arr[0, 1]) <= tol_wl else len(arr) - 1
            other = len(arr) - 1 - i if i in (0, len(arr) - 1) else 0
            raise ValueError(
                f"{where}: an open contour must have both ends on z = 0, but its ends are at "
                f"z = {arr[0,1]:.6g} and z = {arr[-1,1]:.6g} (vertex {other} is off the waterline); "
                "a closed (submerged) contour must lie entirely below z = 0"
            )
        piercing = False
        if len(arr) < 3:
            raise ValueError(f"{where}: needs at least 3 distinct vertices, got {len(arr)}")

    # Orientation: counter-clockwise (body on the left).  For an open contour
    # the polygon is closed along the waterline.
    y, zz = arr[:, 0], arr[:, 1]
    area2 = np.sum(y * np.roll(zz, -1) - np.roll(y, -1) * zz)
    if abs(area2) <= (TOL_DUPLICATE * scale) ** 2:
        raise ValueError(f"{where}: encloses no area (degenerate contour with {len(arr)} vertices)")
    if area2 < 0:
        arr = arr[::-1].copy()

    # Corners: turning angle above the threshold; ends of an open contour always.
    n = len(arr)
    if piercing:
        d_in = arr[1:-1] - arr[:-2]
        d_out = arr[2:] - arr[1:-1]
        idx = np.arange(1, n - 1)
    else:
        d_in = arr - np.roll(arr, 1, axis=0)
        d_out = np.roll(arr, -1, axis=0) - arr
        idx = np.arange(n)
    ang = np.abs(np.arctan2(d_in[:, 0] * d_out[:, 1] - d_in[:, 1] * d_out[:, 0], np.sum(d_in * d_out, axis=1)))
    corners = idx[ang > math.radians(corner_angle)]
    if piercing:
        corners = np.concatenate([[0], corners, [n - 1]])
    return Body(vertices=arr, surface_piercing=piercing, corners=corners.astype(int))


def _graded_params(n: int, grade_start: bool, grade_end: bool, grading: float) -> np.ndarray:
    """n + 1 parameters in [0, 1], clustered toward the graded ends.

    A power law f = (2t)^p / 2 near each graded end, p = 1 + grading, so the
    end panel shrinks like 1/n^p as the panelling is refined.  The source
    density is singular at corners (for the fluid outside at convex corners,
    for the fictitious interior flow at re-entrant ones such as the
    strut/hull junction), and only such algebraic grading restores the
    convergence rate of constant-strength panels there.
    """
    t = np.linspace(0.0, 1.0, n + 1)
    p = 1.0 + grading
    if grade_start and grade_end:
        return np.where(t <= 0.5, 0.5 * (2 * t) ** p, 1.0 - 0.5 * (2 * (1 - t)) ** p)
    if grade_start:
        return t**p
    if grade_end:
        return 1.0 - (1.0 - t) ** p
    return t


def _body_edges(body: Body) -> tuple[np.ndarray, list, list, np.ndarray, float]:
    """Arc-length geometry of a body's contour: (s_vert, pts, edges, lengths,
    total), with ``edges`` the (start, end) arc lengths between consecutive
    break points (ends and corners)."""
    v = body.vertices
    closed = not body.surface_piercing
    pts = np.vstack([v, v[:1]]) if closed else v
    seglen = np.hypot(*np.diff(pts, axis=0).T)
    s_vert = np.concatenate([[0.0], np.cumsum(seglen)])
    total = s_vert[-1]
    corners = list(body.corners)
    if closed:
        if not corners:
            corners = [0]
        breaks = corners + [corners[0] + len(v)]
    else:
        breaks = corners
    # Arc-length positions of the break points (closed: unrolled past the end).
    def s_of(i):
        return s_vert[i] if i <= len(v) else total + s_vert[i - len(v)]

    edges = [(s_of(breaks[k]), s_of(breaks[k + 1])) for k in range(len(breaks) - 1)]
    lengths = np.array([b - a for a, b in edges])
    return s_vert, pts, edges, lengths, total


def _edge_counts(body: Body, n_target: int, multiple: int = 1, share: str | None = None,
                 min_multiples: int = 2) -> np.ndarray:
    """(n_edges,) int: panels per edge, about ``n_target`` in all.

    ``multiple`` 1 (an explicit ``n_panels`` or ``panel_size``, the strip
    stations): shared in proportion to the edge lengths, at least three per
    edge.

    ``multiple`` > 1 (the nested default panelling): shared in proportion to
    the square roots of the edge lengths, each count a multiple of
    ``multiple`` and at least two multiples (so the coarsest nested level
    keeps two panels per edge).  Why the square root: the discretisation
    error concentrates at the edge ends (waterline, corners), where the
    grading resolves the singular flow in proportion to the number of panels
    on the edge, not to their size.  On the benchmark twin section
    (:func:`swath_fe.hydro.shapes.circle_strut`) the extrapolated error next
    to the gap resonances is set by the short strut faces alone: with 16
    panels on each face it is 1.9 % whether the hull arc has 80 or 96, and
    0.9, 0.4, 0.25 % with 20, 24, 28 strut panels (tests/test_accuracy.py).
    Length shares give a face 13 % of the panels, square-root shares 23 %.

    ``share`` overrides the law of a nested panelling: ``'length'`` shares
    in proportion to the edge lengths (the strip stations' rule, see
    :func:`swath_fe.geometry.station_sections`), ``'sqrt'`` (the default
    for ``multiple`` > 1) as above; ``min_multiples`` (default 2) is the
    fewest multiples on an edge.
    """
    lengths = _body_edges(body)[3]
    if multiple == 1:
        raw = lengths / lengths.sum() * n_target
        return np.maximum(3, np.round(raw).astype(int))
    weight = lengths if share == "length" else np.sqrt(lengths)
    raw = weight / weight.sum() * n_target
    return multiple * np.maximum(int(min_multiples), np.round(raw / multiple).astype(int))


def _panel_body(body: Body, counts, grading: float, body_index: int) -> PanelSet:
    s_vert, pts, edges, lengths, total = _body_edges(body)
    closed = not body.surface_piercing
    graded = len(body.corners) > 0
    s_nodes = []
    for (a, b), m in zip(edges, counts):
        t = _graded_params(int(m), graded, graded, grading)
        s_nodes.append(a + (b - a) * t[:-1])
    s_nodes.append([edges[-1][1]])
    s_all = np.concatenate(s_nodes)
    s_mod = np.mod(s_all, total) if closed else s_all
    if closed:
        s_mod[-1] = s_mod[0]  # close exactly
    y = np.interp(s_mod, s_vert, pts[:, 0])
    z = np.interp(s_mod, s_vert, pts[:, 1])
    nodes = np.column_stack([y, z])
    if body.surface_piercing:
        nodes[0, 1] = nodes[-1, 1] = 0.0
    # Collocation points on the given contour, at the middle (in arc length) of
    # each panel, and the curvature of the arc through the panel's ends and that
    # point (kappa = 8 sagitta / chord^2, > 0 where the contour bulges into the
    # fluid).  The Rankine kernel is integrated over these arcs near the field
    # point: flat panels alone make the source strengths only first-order
    # accurate, because they miss the -kappa L / 2 self-influence of a curved
    # boundary element.
    s_mid = 0.5 * (s_all[:-1] + s_all[1:])
    s_mid = np.mod(s_mid, total) if closed else s_mid
    colloc = np.column_stack([np.interp(s_mid, s_vert, pts[:, 0]), np.interp(s_mid, s_vert, pts[:, 1])])
    ps = PanelSet(start=nodes[:-1], end=nodes[1:], body=np.full(len(nodes) - 1, body_index))
    chord_mid = 0.5 * (ps.start + ps.end)
    sag = -np.sum((colloc - chord_mid) * ps.normals, axis=1)
    kappa = 8.0 * sag / ps.lengths**2
    # Put the collocation point exactly on the perpendicular bisector of the
    # chord (the arc's apex), so the arc geometry and the point agree.
    colloc = chord_mid - sag[:, None] * ps.normals
    return PanelSet(start=ps.start, end=ps.end, body=ps.body, colloc=colloc, curvature=kappa)


def _lid_panels(y0: float, y1: float, n: int, kind_index: int, cluster_start=True, cluster_end=True) -> PanelSet:
    """Panels on z = 0 from y0 to y1 (lids carry body index ``kind_index``)."""
    t = _graded_params(n, cluster_start, cluster_end, 0.5)
    y = y0 + (y1 - y0) * t
    nodes = np.column_stack([y, np.zeros_like(y)])
    return PanelSet(start=nodes[:-1], end=nodes[1:], body=np.full(n, kind_index))


class Section:
    """A ship cross-section of one or more bodies, optionally mirrored in y = 0.

    Parameters
    ----------
    points : (n, 2) array_like or sequence of them, m
        Each body's wetted contour as ordered (y, z) vertices: an open polyline
        whose two ends lie on z = 0 (surface-piercing) or a closed polygon
        entirely below z = 0 (fully submerged; do not repeat the first vertex).
        Either orientation is accepted.
    mirror : bool, default False
        The section is these bodies plus their mirror image in y = 0 (a twin
        hull).  The bodies must then lie entirely in y > 0.
    n_panels : int, optional
        Target number of panels per body, shared among the edges between
        corners as ``level_multiple`` says.  Default: the nested default
        panelling, :data:`DEFAULT_PANELS_PER_BODY` per body.
    panel_size : float, optional, m
        Target mean panel size instead of a count (overrides ``n_panels``).
    level_multiple : int, optional
        > 1: put a multiple of this many panels (at least two multiples) on
        every edge, shared by the square roots of the edge lengths, so that
        :meth:`coarsened` by any divisor of it is exactly nested in this
        panelling (:meth:`nests`; the three-level error estimate of
        :func:`swath_fe.hydro.solve` needs 4).  1: shared by edge length, at
        least three per edge, not nested (the rule of the strip stations).
        Default: :data:`LEVEL_MULTIPLE` (4) for the default panelling, 1
        with ``n_panels`` or ``panel_size``.
    edge_share : {'sqrt', 'length'}, optional
        How a nested panelling (``level_multiple`` > 1) shares the panels
        among the edges: by the square roots of the edge lengths (the
        default) or by the lengths.  Ignored with ``level_multiple`` 1.
    min_edge_multiples : int, default 2
        Fewest multiples of ``level_multiple`` on an edge of a nested
        panelling (2: the quarter level keeps two panels per edge).
    edge_counts : sequence of sequences of int, optional
        Panels on each edge (between consecutive corners, in contour order)
        of each body, overriding ``n_panels`` and ``panel_size``.
    grading : float in [0, 2], default 0.5
        Panel refinement toward the waterline and the corners: panel sizes
        follow a power law of exponent 1 + grading away from each corner
        (0: uniform panels).
    corner_angle : float, default 25 degrees
        A vertex whose contour turns by more than this is a corner.
    lid_panels : int, optional
        Panels on each interior waterplane lid used to remove irregular
        frequencies (default: in proportion to the waterline breadth, at least 6).

    Raises
    ------
    ValueError
        On any invalid geometry, naming the contour, the problem and the value.
    """

    def __init__(
        self,
        points,
        *,
        mirror: bool = False,
        n_panels: int | None = None,
        panel_size: float | None = None,
        grading: float = DEFAULT_GRADING,
        corner_angle: float = CORNER_ANGLE_DEG,
        lid_panels: int | None = None,
        level_multiple: int | None = None,
        edge_share: str | None = None,
        min_edge_multiples: int = 2,
        edge_counts=None,
    ):
        contours = self._split_contours(points)
        arrays = [_as_contour(c, k) for k, c in enumerate(contours)]
        allpts = np.concatenate(arrays)
        scale = float(np.max(np.ptp(allpts, axis=0)))
        scale = max(scale, float(np.max(np.abs(allpts))), 1e-300)
        self.scale = scale
        if not (0.0 <= grading <= 2.0):
            raise ValueError(f"grading must be in [0, 2], got {grading!r}")
        if n_panels is not None and (int(n_panels) != n_panels or n_panels < 6):
            raise ValueError(f"n_panels must be an integer >= 6, got {n_panels!r}")
        if panel_size is not None and not (np.isfinite(panel_size) and panel_size > 0):
            raise ValueError(f"panel_size must be a positive length in m, got {panel_size!r}")
        self.bodies = tuple(_build_body(a, k, scale, corner_angle) for k, a in enumerate(arrays))
        self.mirror = bool(mirror)
        if self.mirror:
            for k, b in enumerate(self.bodies):
                ymin = float(b.vertices[:, 0].min())
                if ymin <= TOL_WATERLINE * scale:
                    raise ValueError(
                        f"contour {k}: with mirror=True every body must lie entirely in y > 0, "
                        f"but its minimum y is {ymin:.6g} m (it touches or crosses the mirror plane y = 0)"
                    )
        _check_simple([b.vertices for b in self.bodies], [not b.surface_piercing for b in self.bodies], scale)
        self._check_overlap_waterlines()
        self.grading = grading
        self.corner_angle = corner_angle
        self.n_panels = n_panels
        self.panel_size = panel_size
        self.lid_panels = lid_panels
        if level_multiple is None:
            default = n_panels is None and panel_size is None and edge_counts is None
            level_multiple = LEVEL_MULTIPLE if default else 1
        if int(level_multiple) != level_multiple or level_multiple < 1:
            raise ValueError(f"level_multiple must be an integer >= 1, got {level_multiple!r}")
        self.level_multiple = int(level_multiple)
        if edge_share not in (None, "sqrt", "length"):
            raise ValueError(f"edge_share must be 'sqrt' or 'length', got {edge_share!r}")
        self.edge_share = edge_share
        if int(min_edge_multiples) != min_edge_multiples or min_edge_multiples < 1:
            raise ValueError(f"min_edge_multiples must be an integer >= 1, got {min_edge_multiples!r}")
        self.edge_counts = self._check_edge_counts(edge_counts) if edge_counts is not None else tuple(
            tuple(int(c) for c in _edge_counts(b, self._n_for(b), self.level_multiple, edge_share,
                                                   int(min_edge_multiples))) for b in self.bodies)
        if edge_counts is not None and any(c % self.level_multiple for cs in self.edge_counts for c in cs):
            raise ValueError(f"edge_counts {self.edge_counts} are not all multiples of level_multiple "
                             f"{self.level_multiple}")
        self.panels = self._make_panels()
        self.interior_lids = self._make_interior_lids()

    def nests(self, factor: int) -> bool:
        """True when :meth:`coarsened` by ``factor`` is exactly nested in this
        panelling (every edge count divisible by it, :attr:`level_multiple`)."""
        return self.level_multiple % int(factor) == 0

    def coarsened(self, factor: int = 2) -> "Section":
        """The same section with ``factor`` times fewer panels per body (at
        least 6), the same grading law and corners: the coarse level of a
        Richardson extrapolation (:func:`swath_fe.hydro.richardson.extrapolate`).

        When :meth:`nests` (the default panelling, for factors 2 and 4) every
        edge gets exactly ``1 / factor`` of this section's panels, and with
        the same grading law the coarse panel nodes are exactly every
        ``factor``-th node of this one: the levels sample one mesh-density
        function, so their differences follow the solver's asymptotic error
        law term by term (:mod:`swath_fe.hydro.richardson`).  Otherwise the
        coarse level re-shares ``n_panels / factor`` among the edges, which
        matches this panelling only up to the rounding of the per-edge counts.
        """
        factor = int(factor)
        if factor < 1:
            raise ValueError(f"factor must be an integer >= 1, got {factor!r}")
        kw = dict(mirror=self.mirror, grading=self.grading, corner_angle=self.corner_angle, lid_panels=self.lid_panels)
        if self.nests(factor):
            counts = [[c // factor for c in cs] for cs in self.edge_counts]
            return Section([b.vertices for b in self.bodies], level_multiple=self.level_multiple // factor,
                           edge_counts=counts, **kw)
        kw["level_multiple"] = 1
        if self.panel_size is not None:
            kw["panel_size"] = self.panel_size * factor
        else:
            kw["n_panels"] = max(6, int(round((self.n_panels or DEFAULT_PANELS_PER_BODY) / factor)))
        return Section([b.vertices for b in self.bodies], **kw)

    @staticmethod
    def _split_contours(points):
        if isinstance(points, np.ndarray):
            return [points] if points.ndim == 2 else list(points)
        seq = list(points)
        if not seq:
            raise ValueError("points: no contour given")
        first = np.asarray(seq[0], dtype=object)
        # A single contour given as a list of (y, z) pairs.
        if first.ndim == 1 and len(first) == 2 and np.isscalar(first[0]):
            return [seq]
        return seq

    def _check_overlap_waterlines(self):
        spans = [b.waterline_ends for b in self.bodies if b.surface_piercing]
        if self.mirror:
            spans += [(-b, -a) for a, b in spans]
        spans.sort()
        for (a0, b0), (a1, b1) in zip(spans, spans[1:]):
            if a1 < b0:
                raise ValueError(f"bodies overlap on the waterline: y in [{a0:.6g}, {b0:.6g}] and [{a1:.6g}, {b1:.6g}]")

    # -- panelling -----------------------------------------------------------
    def _n_for(self, body: Body) -> int:
        if self.panel_size is not None:
            v = body.vertices
            pts = v if body.surface_piercing else np.vstack([v, v[:1]])
            perim = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
            return max(8, int(math.ceil(perim / self.panel_size)))
        return int(self.n_panels or DEFAULT_PANELS_PER_BODY)

    def _make_panels(self) -> PanelSet:
        sets = [_panel_body(b, c, self.grading, k) for k, (b, c) in enumerate(zip(self.bodies, self.edge_counts))]
        return PanelSet.concat(sets)

    def _check_edge_counts(self, edge_counts) -> tuple:
        try:
            counts = [[c for c in cs] for cs in edge_counts]
        except TypeError:
            raise ValueError(f"edge_counts must be one sequence of int per body, got {edge_counts!r}") from None
        if len(counts) != len(self.bodies):
            raise ValueError(f"edge_counts: {len(counts)} sequences given for {len(self.bodies)} bodies")
        for k, (b, cs) in enumerate(zip(self.bodies, counts)):
            n_edges = len(_body_edges(b)[2])
            if len(cs) != n_edges:
                raise ValueError(f"edge_counts: contour {k} has {n_edges} edges between corners, got {len(cs)} counts")
            bad = [c for c in cs if not (isinstance(c, (int, np.integer)) and c >= 1)]
            if bad:
                raise ValueError(f"edge_counts: contour {k}: every count must be an integer >= 1, got {bad[0]!r}")
        return tuple(tuple(int(c) for c in cs) for cs in counts)

    def _mean_panel_size(self) -> float:
        return float(np.mean(self.panels.lengths))

    def _make_interior_lids(self) -> PanelSet:
        lids = []
        h = self._mean_panel_size()
        for k, b in enumerate(self.bodies):
            if not b.surface_piercing:
                continue
            y0, y1 = b.waterline_ends
            # Few lid panels suffice: the lid unknowns vanish for the exact
            # solution and only have to exclude the interior eigenfunctions;
            # more of them add discretization noise (checked against the
            # half-immersed circle's multipole solution).
            n = self.lid_panels or max(6, int(round((y1 - y0) / (6 * h))))
            lids.append(_lid_panels(y0, y1, n, -1, cluster_start=False, cluster_end=False))
        return PanelSet.concat(lids)

    def gap_lids(self, n_per_metre: float | None = None) -> PanelSet:
        """Panels on the free surface between adjacent surface-piercing bodies.

        For a mirrored section only the half at y >= 0 of a gap that spans the
        mirror plane is returned (its image supplies the rest).

        Parameters
        ----------
        n_per_metre : float, optional
            Panel density, 1/m (default: the body panels' mean size).
        """
        spans = [b.waterline_ends for b in self.bodies if b.surface_piercing]
        if self.mirror:
            spans += [(-b, -a) for a, b in spans]
        spans.sort()
        h = 1.0 / n_per_metre if n_per_metre else self._mean_panel_size()
        sets = []
        for (a0, b0), (a1, b1) in zip(spans, spans[1:]):
            g0, g1 = b0, a1
            if self.mirror:
                if g1 <= 0.0:
                    continue
                if g0 < 0.0:
                    g0 = 0.0
                    n = max(6, int(math.ceil((g1 - g0) / h)))
                    sets.append(_lid_panels(g0, g1, n, -2, cluster_start=False))
                    continue
            n = max(6, int(math.ceil((g1 - g0) / h)))
            sets.append(_lid_panels(g0, g1, n, -2))
        return PanelSet.concat(sets)

    def contour_segments(self) -> tuple[np.ndarray, np.ndarray]:
        """Segments of the given contours, the whole section (with the mirror
        images), oriented so their left normals point into the bodies.

        The hydrostatic terms are integrated on these exact vertices rather
        than on the panels, so the restoring forces and the section's
        displaced area agree to rounding.

        Returns
        -------
        start, end : (m, 2) float, m
        """
        a, b = [], []
        for body in self.bodies:
            v = body.vertices
            if body.surface_piercing:
                a.append(v[:-1])
                b.append(v[1:])
            else:
                a.append(v)
                b.append(np.roll(v, -1, axis=0))
        a = np.concatenate(a)
        b = np.concatenate(b)
        if self.mirror:
            flip = np.array([-1.0, 1.0])
            a, b = np.concatenate([a, b * flip]), np.concatenate([b, a * flip])
        return a, b

    # -- properties ----------------------------------------------------------
    @property
    def surface_piercing(self) -> bool:
        return any(b.surface_piercing for b in self.bodies)

    def full_panels(self) -> PanelSet:
        """Panels of the whole section: as given, then (if mirrored) the images."""
        if not self.mirror:
            return self.panels
        return PanelSet.concat([self.panels, self.panels.mirrored()])

    @property
    def waterline_breadth(self) -> float:
        """Total waterline breadth of the section (both demihulls when mirrored), m."""
        w = sum(b.waterline_ends[1] - b.waterline_ends[0] for b in self.bodies if b.surface_piercing)
        return 2 * w if self.mirror else w

    @property
    def area(self) -> float:
        """Total submerged area, m^2 (both demihulls when mirrored)."""
        a = 0.0
        for b in self.bodies:
            y, z = b.vertices.T
            a += 0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z)
        return 2 * a if self.mirror else a

    @property
    def centroid(self) -> np.ndarray:
        """(2,) float, m: centroid (y, z) of the submerged area (whole section)."""
        a = 0.0
        my = mz = 0.0
        for b in self.bodies:
            y, z = b.vertices.T
            y1, z1 = np.roll(y, -1), np.roll(z, -1)
            cr = y * z1 - y1 * z
            a += 0.5 * cr.sum()
            my += np.sum((y + y1) * cr) / 6.0
            mz += np.sum((z + z1) * cr) / 6.0
        cy = 0.0 if self.mirror else my / a
        return np.array([cy, mz / a])

    @property
    def waterline_inertia(self) -> float:
        """Second moment of the waterline about y = 0, int y^2 dy, m^3 (whole section)."""
        i = 0.0
        for b in self.bodies:
            if b.surface_piercing:
                y0, y1 = b.waterline_ends
                i += (y1**3 - y0**3) / 3.0
        return 2 * i if self.mirror else i

    def __repr__(self):
        kinds = ["piercing" if b.surface_piercing else "submerged" for b in self.bodies]
        return f"Section({len(self.bodies)} bodies {kinds}, mirror={self.mirror}, panels={self.panels.n})"
