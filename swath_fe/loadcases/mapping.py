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

LOG = logging.getLogger(__name__)

#: A target point farther than this fraction of the section size from the nearest
#: station contour gets a warning (the mesh does not follow the hull).
DISTANCE_WARN_FRACTION = 0.05
#: Orientation check: faces whose transverse normal is clearly opposite
#: (cosine < -0.5) to the section contour's outward normal count as inward.
#: All inward (outward share below OUTWARD_FLIP_MAX) -> the whole mesh is flipped;
#: an inward share above INWARD_ERROR_MIN otherwise -> error (mixed orientation).
OUTWARD_FLIP_MAX = 0.05
INWARD_ERROR_MIN = 0.01
_CHUNK = 2_000_000  # complex numbers per work array

MAPPING_RULE = (
    "incident pressure analytic at the point; diffraction and radiation pressures linear in x between the two "
    "bracketing stations (nearest station's section beyond the first/last station) and linear in arc length "
    "along the station's panel polyline of the point's own side between collocation points; radiation weighted "
    "by the local motions; hydrostatic -rho g (xi3 + y xi4 - x xi5) at the point; zero above z = 0"
)


# --------------------------------------------------------------------------------------
# Frequency data: section pressures and motions at the requested frequencies
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SectionPressure:
    """The parts of a SectionSolution the mapping needs, at the requested frequencies."""

    pressure: np.ndarray  # (n_omega, 5, n_panels)
    panels: Any


@dataclass(frozen=True)
class FrequencyData:
    """Section pressures and motions of an analysis at given frequencies.

    Attributes
    ----------
    omega : (n,) float, rad/s
    model : 'strip', '2d' or '3d'
    x : (n_st,) float, station positions, m (empty for '3d')
    solutions : tuple of SectionPressure (identical sections share one object; empty for '3d')
    rao : (n, 5) complex: (xi2, xi3, xi4, xi5, xi6); pitch and yaw are 0 in 2D
    loads : CutLoads or None
    resolved : bool (the stations, or the 3D frequencies, were re-solved)
    rho, g : float
    hydro3d : HydroResult or None
        '3d': the 3D panel solution at ``omega`` whose pressures the motions
        and cut loads come from (with the viscous roll pressure when the roll
        is damped).
    """

    omega: np.ndarray
    model: str
    x: np.ndarray
    solutions: tuple
    rao: np.ndarray
    loads: Any
    resolved: bool
    rho: float
    g: float
    hydro3d: Any = None


def _shared_sols(solutions) -> tuple:
    """The mapping's view of section solutions; identical sections stay one object."""
    cache: dict[int, SectionPressure] = {}
    for s in solutions:
        if id(s) not in cache:
            cache[id(s)] = SectionPressure(np.asarray(s.pressure), s.panels)
    return tuple(cache[id(s)] for s in solutions)


def frequency_data(analysis, omega=None, *, model: str = "strip", with_loads: bool = False,
                   analysis_3d=None) -> FrequencyData:
    """Section pressures, motions (and cut loads) of ``analysis`` at ``omega``.

    ``omega`` None means the analysis grid.  The answer is the analysis' own
    (:meth:`swath_fe.analysis.Analysis.at`, cached): on the grid the stored
    solutions, anywhere else the stations solved exactly (see the module docstring).
    With ``model='3d'``: the 3D analysis' answer
    (:meth:`swath_fe.hydro3d.analysis3d.Analysis3D.at`; ``omega`` None means
    its grid), its panel solution in ``hydro3d``.
    """
    check_load_case_model(model, analysis_3d)
    if model == "3d":
        w = np.asarray(analysis_3d.omega, dtype=float).copy() if omega is None else omega
        r = analysis_3d.at(w)
        return FrequencyData(r.omega, model, np.zeros(0), (), np.asarray(r.motions.rao, dtype=complex),
                             r.loads if with_loads else None, not r.on_grid, float(r.hydro.rho), float(r.hydro.g),
                             hydro3d=r.pressure_hydro)
    check_model(model)
    st = analysis.settings
    w = np.asarray(analysis.omega, dtype=float).copy() if omega is None else omega
    r = analysis.at(w, model=model)
    return FrequencyData(r.omega, model, np.asarray(analysis.strips.x, dtype=float), _shared_sols(r.strips.solutions),
                         _rao5(r.motions.rao, model), r.loads if with_loads else None, not r.on_grid,
                         float(st.rho), float(st.g))


def _rao5(rao: np.ndarray, model: str) -> np.ndarray:
    rao = np.asarray(rao, dtype=complex)
    if model == "strip":
        return rao
    out = np.zeros((rao.shape[0], 5), dtype=complex)
    out[:, :3] = rao
    return out


# --------------------------------------------------------------------------------------
# Contour geometry of one section: chains of panels, arc lengths, projection
# --------------------------------------------------------------------------------------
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
            self._cand = np.full((int(n[0] * n[1]), self.MAX_CANDIDATES), -1, dtype=np.int64)
            self._count = np.full(int(n[0] * n[1]), -1, dtype=np.int64)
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


def section_geometries(fd: FrequencyData) -> dict[int, _SectionGeometry]:
    """The contour geometry of each distinct section solution of ``fd``, by ``id``
    of the solution (identical sections share one geometry); its ``project((n, 2)
    yz, (n, 2) normals or None)`` gives the interpolation of points on the contour."""
    out = {}
    for s in fd.solutions:
        if id(s) not in out:
            out[id(s)] = _SectionGeometry(s.panels)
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


def as_points(points, what="points") -> np.ndarray:
    """``points`` as an (n, 3) float array; ValueError naming ``what`` if its shape is
    not (n, 3) or a coordinate is not finite."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"{what} must have shape (n, 3), got {p.shape}")
    if not np.all(np.isfinite(p)):
        bad = int(np.flatnonzero(~np.isfinite(p).all(axis=1))[0])
        raise ValueError(f"{what} has non-finite coordinates at row {bad}: {p[bad].tolist()}")
    return p


# --------------------------------------------------------------------------------------
# Pressure transfer functions
# --------------------------------------------------------------------------------------
PRESSURE_PARTS = ("incident", "diffraction", "sway", "heave", "roll", "hydrostatic")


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


#: Extra sections the mapping cuts where target points lie far from the station
#: contours: at most this many, at least this far apart (m).
MAPPING_SECTIONS_MAX = 40
MAPPING_SECTION_SPACING = 0.25


#: Sections cut in each interval between neighbouring stations (or a station and the
#: end of the wetted hull) that holds far points: at most this many, evenly spaced.
MAPPING_SECTIONS_PER_INTERVAL = 8


def _fill_far_intervals(xs: np.ndarray, xf: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Positions of the extra sections: every interval of the section positions ``xs``
    (closed by the wetted ends ``lo``, ``hi``) that holds a far point ``xf`` is filled
    evenly, at most MAPPING_SECTION_SPACING apart and MAPPING_SECTIONS_PER_INTERVAL per
    interval, ends included.  Every such interval is filled, at both ends of the hull
    and in between, and the sections depend on where the hull is far from its stations,
    not on where the target mesh happens to put its points inside the interval.

    Returns
    -------
    (k,) float, m, sorted, unique
    """
    bounds = np.unique(np.concatenate([[lo], np.clip(np.asarray(xs, dtype=float), lo, hi), [hi]]))
    if bounds.size < 2:
        return np.unique(xf)
    k = np.clip(np.searchsorted(bounds, xf, side="right"), 1, bounds.size - 1)
    picks = []
    for i in np.unique(k):
        a, b = bounds[i - 1], bounds[i]
        n = int(min(MAPPING_SECTIONS_PER_INTERVAL, max(1, math.ceil((b - a) / MAPPING_SECTION_SPACING - 1e-9))))
        picks.append(np.linspace(a, b, n + 1))
    return np.unique(np.concatenate(picks))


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


def with_mapping_sections(analysis, fd: FrequencyData, points: np.ndarray, normals: np.ndarray | None,
                          far: np.ndarray | None = None):
    """Add 2D sections at the target's own x where its points lie far from the stations.

    Strip theory's pressure at x is the 2D solution of the section at x.  The
    analysis' stations sample x at strip centres, so a target that follows the
    hull's tapered nose and tail beyond the end stations, or a strut end between a
    strut station and a hull-only one, has points far from every station contour.
    There the hull is cut again: every interval between neighbouring stations (or a
    station and an end of the wetted hull) that holds far points is filled with
    evenly spaced sections (:func:`_fill_far_intervals`; at most MAPPING_SECTIONS_MAX
    in all), at both ends and wherever else points are far, each cut solved at ``fd.omega`` with the analysis' panel rule, rho, g and
    gap damping, and the sections are used for the pressure only (the motions stay
    the strip model's).

    ``far`` : (n,) bool, optional: the far points when the caller has them already
    (from ``pressure_at_points(..., return_far=True)``), which saves projecting every point again.

    Returns
    -------
    FrequencyData
        ``fd`` itself when no point is far; else a copy with the extra sections
        merged into ``x`` and ``solutions``.
    dict
        ``{'x': [...] extra section positions, 'far_before': n, 'far_after': n}``.
    """
    if far is None:
        far = far_points(fd, points, normals)
    info = {"x": [], "far_before": int(far.sum()), "far_after": int(far.sum())}
    if not far.any():
        return fd, info
    hull = analysis.hull
    x0, x1 = hull.wetted_extent
    eps = 1e-6 * max(x1 - x0, 1.0)
    xf = np.sort(np.clip(points[far, 0], x0 + eps, x1 - eps))
    picks = _fill_far_intervals(fd.x, xf, x0 + eps, x1 - eps)
    if picks.size > MAPPING_SECTIONS_MAX:
        picks = picks[np.unique(np.round(np.linspace(0, picks.size - 1, MAPPING_SECTIONS_MAX)).astype(int))]
    picks = picks[np.min(np.abs(picks[:, None] - fd.x[None, :]), axis=1) > 1e-6]
    xs, strips = analysis.cut_sections(picks, fd.omega)
    if strips is None:
        return fd, info
    LOG.info("pressure mapping: %d target points lie far from the station contours; solving %d extra sections "
             "at x = %s m", int(far.sum()), xs.size, np.round(xs, 3).tolist())
    extra = tuple(SectionPressure(np.asarray(s.pressure), s.panels) for s in strips.solutions)
    x_all = np.concatenate([fd.x, xs])
    sols = fd.solutions + extra
    order = np.argsort(x_all, kind="stable")
    fd2 = dataclasses.replace(fd, x=x_all[order], solutions=tuple(sols[i] for i in order))
    info["x"] = [float(v) for v in xs]
    info["far_after"] = int(far_points(fd2, points, normals).sum())
    return fd2, info


def _pressure_3d(fd: FrequencyData, points: np.ndarray, normals: np.ndarray | None, *, components: bool,
                 max_distance: float | None, return_far: bool):
    """The 3D model's :func:`pressure_at_points`: the panel solution ``fd.hydro3d`` at the
    points (:func:`swath_fe.hydro3d.fe_pressure.pressure_at`).  Far points are
    wet points farther than three panel sizes from the centre of their panel;
    ``max_distance`` is checked on that centre distance (an upper bound of the
    distance to the panel)."""
    out, far = pressure_at(fd.hydro3d, fd.rao, points, normals, components=components, return_far=True)
    if max_distance is not None:
        wet = np.flatnonzero(points[:, 2] <= 0.0)
        if wet.size:
            _, d = panel_of_points(fd.hydro3d, points[wet], None if normals is None else normals[wet])
            j = int(np.argmax(d))
            if d[j] > max_distance:
                raise ValueError(f"target point {int(wet[j])} at {points[wet[j]].tolist()} lies {d[j]:.4g} m from "
                                 f"the centre of its 3D panel (max_distance = {max_distance} m)")
    if far.any() and not return_far:
        LOG.warning("%d target points lie farther than three panel sizes from their 3D panel: the mesh does not "
                    "follow the 3D panel mesh there", int(far.sum()))
    return (out, far) if return_far else out


def pressure_at_points(fd: FrequencyData, points: np.ndarray, normals: np.ndarray | None, *, components: bool = False,
              max_distance: float | None = None, return_far: bool = False):
    """The pressure of :func:`pressure_transfer` from frequency data ``fd`` at checked
    (n, 3) points (m) with optional (n, 3) normals: (n_omega, n) complex, Pa per m of
    wave amplitude, or ``(total, parts)`` with ``components``.

    ``return_far``: also return the (n,) bool mask of the far points (see
    :func:`far_points`), and do not warn about them: the caller adds mapping sections
    there first.
    """
    if fd.hydro3d is not None:
        return _pressure_3d(fd, points, normals, components=components, max_distance=max_distance,
                            return_far=return_far)
    nw = fd.omega.size
    npt = points.shape[0]
    K = fd.omega**2 / fd.g
    rho, g = fd.rho, fd.g
    xi = fd.rao
    parts = {k: np.zeros((nw, npt), dtype=complex) for k in PRESSURE_PARTS} if components else None
    total = np.zeros((nw, npt), dtype=complex)
    far_mask = np.zeros(npt, dtype=bool)
    wet = np.flatnonzero(points[:, 2] <= 0.0)
    if wet.size == 0:
        out = (total, parts) if components else total
        return (out, far_mask) if return_far else out
    geoms = section_geometries(fd)
    sol_of = {id(s): s for s in fd.solutions}
    chunk = max(256, int(_CHUNK // max(1, 8 * nw)))
    worst = (0.0, 0.0, -1)  # (relative distance, distance, point)
    far = 0
    for c0 in range(0, wet.size, chunk):
        sel = wet[c0:c0 + chunk]
        m = sel.size
        x, y, z = points[sel].T
        yz = np.column_stack([y, z])
        nyz = None if normals is None else normals[sel][:, 1:3]
        slots = slot_projections(fd, geoms, x, y, z, nyz)
        w_use, rel_used, dist_used = slot_weights(slots)
        bad = rel_used > DISTANCE_WARN_FRACTION
        far += int(bad.sum())
        far_mask[sel] = bad
        if rel_used.size and rel_used.max() > worst[0]:
            j = int(np.argmax(rel_used))
            worst = (float(rel_used[j]), float(dist_used[j]), int(sel[j]))
        acc = np.zeros((nw, 4, sel.size), dtype=complex)
        for k, slot in enumerate(slots):
            for u_id, (use, i0, i1, w0, w1) in slot["proj"].items():
                ww = w_use[k][use]
                if not np.any(ww > 0):
                    continue
                P = sol_of[u_id].pressure[:, 1:5, :]
                acc[:, :, use] += ww * (P[:, :, i0] * w0 + P[:, :, i1] * w1)
        xi2, xi3, xi4, xi5, xi6 = (xi[:, k][:, None] for k in range(5))
        pI = rho * g * np.exp(K[:, None] * z[None, :] + 1j * K[:, None] * y[None, :])
        eta2 = xi2 + xi6 * x[None, :]
        eta3 = xi3 - xi5 * x[None, :]
        eta4 = xi4
        p_s = acc[:, 1] * eta2
        p_h = acc[:, 2] * eta3
        p_r = acc[:, 3] * eta4
        p_hs = -rho * g * (xi3 + xi4 * y[None, :] - xi5 * x[None, :])
        total[:, sel] = pI + acc[:, 0] + p_s + p_h + p_r + p_hs
        if components:
            for k, v in zip(PRESSURE_PARTS, (pI, acc[:, 0], p_s, p_h, p_r, p_hs)):
                parts[k][:, sel] = v
    if far and not return_far:
        LOG.warning("%d target points lie farther than %.0f%% of the section size from the station contours "
                    "(worst: point %d, %.3g m): they get the nearest contour's pressure (stations that miss a "
                    "tapered end, or a mesh off the hull: check its units and position; build_load_cases cuts "
                    "extra sections there)", far,
                    100 * DISTANCE_WARN_FRACTION, worst[2], worst[1])
    if max_distance is not None and worst[1] > max_distance:
        raise ValueError(f"target point {worst[2]} at {points[worst[2]].tolist()} lies {worst[1]:.4g} m from the "
                         f"nearest station contour (max_distance = {max_distance} m)")
    if components:
        parts["total"] = total
        out = (total, parts)
    else:
        out = total
    return (out, far_mask) if return_far else out


def pressure_transfer(analysis, points, normals=None, *, omega=None, model: str = "strip",
                      components: bool = False, max_distance: float | None = None, analysis_3d=None):
    """Total linear hull pressure per unit wave amplitude at points on the hull.

    Parameters
    ----------
    analysis : Analysis
    points : (n, 3) float, m
        Points on the wetted hull surface (body axes).
    normals : (n, 3) float, optional
        Outward normals at the points (used to pick the contour face, see the module
        docstring).
    omega : (n_omega,) float, rad/s, optional
        Default: the analysis grid; other frequencies are re-solved exactly.
    model : {'strip', '2d', '3d'}
    components : bool
        Also return the parts: ``{'incident', 'diffraction', 'sway', 'heave', 'roll',
        'hydrostatic', 'total'}`` (and 'pitch', 'yaw' for '3d'), each (n_omega, n) complex.
    max_distance : float, m, optional
        Raise if a wet point lies farther than this from the station contours
        ('3d': from the centre of its panel).
    analysis_3d : Analysis3D, optional
        The 3D backend's analysis, for ``model='3d'``.

    Returns
    -------
    (n_omega, n) complex, Pa per m of wave amplitude
        Positive pushes into the hull; zero at points with z > 0.  With
        ``components=True`` a tuple ``(total, parts)``.
    """
    fd = frequency_data(analysis, omega, model=model, analysis_3d=analysis_3d)
    pts = as_points(points)
    nrm = None if normals is None else as_points(normals, "normals")
    if nrm is not None and nrm.shape != pts.shape:
        raise ValueError(f"normals has shape {nrm.shape} but points has shape {pts.shape}")
    return pressure_at_points(fd, pts, nrm, components=components, max_distance=max_distance)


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
