"""Real FE end-to-end: a prismatic SWATH hull segment loaded by the 2D model, solved by CalculiX.

``python examples/fe_segment.py --out out/fe`` analyses ``examples/swath4.toml`` (the
2D model of its largest station), builds a shell model of a segment of that station,
applies one design-wave-like regular wave, writes the CalculiX deck with the calculix
exporter, runs ``ccx`` and compares its support reactions and its cross-deck midspan
section force with the section's own 2D cut loads (``Analysis.section_model``: its
own waterline and mass; the report's 2D model ``loads_2d`` takes the ship's).

The model (:func:`build_segment`)
--------------------------------
A prismatic length ``length`` (default 6 m) of both demihulls, x from -L/2 to L/2,
quadrilateral shells (ccx S4) plus triangles only at the hub of each bulkhead:

* wetted plating: ONE strip of quads per hydrodynamic panel of the representative
  SectionSolution (both demihulls), so each wetted face carries its panel's pressure
  and the pressure resultant equals the 2D model's panel integral exactly;
* strut walls continued above the waterline: the inboard wall up to the deck's bottom
  plate, the outboard wall up to the top plate;
* a cross-deck box: top and bottom plates at ``deck_top`` and ``deck_bottom`` (default
  the SWATH generator's box, h +- 0.3 h) over the full span, closed at the strut by a
  longitudinal web continuing the inboard strut wall.  The midspan cut y = 0 then runs
  along element edges through the two plates and the bulkheads' deck part, and its
  moment about (y, z) = (0, h) is the splitting moment M;
* transverse bulkheads at ``n_frames`` equally spaced frames including both ends,
  meshed as blocks: a structured grid in the deck box and the strut, a spider (rings of
  quads scaled toward the hub, triangles at the hub) in the main hull, with the hub at
  the mass model's main-hull centre.

Face normals follow the container's rule (right-hand node order, out of the hull into
the water); :func:`check_normals` verifies them on the wetted faces against the
panels' inward normals.

Masses.  The mass model of the section (:class:`swath_fe.mass.SectionMass`, per unit
length) times the segment length is lumped on bulkhead nodes, equally per frame: the
main-hull lump on the hub node, each strut's uniform line mass on the nodes of the
line y = strut_y between the hull-strut junction and z = h, and the deck's uniform line
mass on the nodes of the line z = h with 0 < |y| <= deck_half_span (none on y = 0, so no
load sits on the cut).  Line weights start from the tributary lengths and are corrected
(least change, closed form) so that each line's mass, first and second moments along
it are exact; the fixed coordinate is exact by position.  The segment's mass, first
and second moments in (y, z) therefore equal the mass model's times L to round-off, on
each side of the midspan cut -- which is what makes the 2D loads self-equilibrated on
the segment and the cut loads comparable.  The plating's own steel mass is NOT added:
the lumps are the whole section mass (the exporter writes the steel density for
completeness, but a static step with *DLOAD P and *CLOAD does not use it).

Loads (:func:`wave_case`).  For a regular wave of amplitude A at frequency index i and
phase theta (time convention Re[X exp(-i w t)], wave crest at y = 0 at t = 0; the case
is the instant w t = theta, so a quantity X contributes Re[X exp(-i theta)]):

* face pressure of a wetted face on panel k: incident + diffracted + sum_j
  radiation_j xi_j at panel k (``sol.pressure``, i w rho phi, positive into the hull)
  plus the hydrostatic change -rho g (xi3 + y xi4) at the face centre, xi the 2D RAOs;
* nodal inertia forces m (-a + g_b), a = -w^2 (xi2 - z xi4, xi3 + y xi4) and
  g_b = (-g xi4, 0) per unit mass, in (y, z).

The pressure comes from :func:`swath_fe.loadcases.pressure.pressure_transfer` (model
'2d', at the face centres with their normals) when that module exists and agrees with
the panel values above to ``AGREE_RTOL`` (1 %) of their maximum; otherwise from this
module's own 1:1 panel mapping (``pressure='auto'``; the summary says which).  The two
differ by about 0.6 % of the maximum pressure, on the inboard strut walls and the
inboard hull side (the shared mapping interpolates between collocation points, the own
one keeps each panel's constant value, which is what the 2D cut loads integrate); the
section loads of both agree with the 2D model to 0.2 %.

Section force from ccx.  The exporter's ``section_cuts`` option writes the element
edges on y = 0 of the elements at y > 0 as a ``*SURFACE`` and asks for
``*SECTION PRINT ... SOF, SOM`` (ccx integrates the stresses of the expanded shells
over those faces): the force that the starboard part exerts on the port part, the
``V_P`` of theory.md section 4, and its moment about the origin, converted to the cut
point (0, h).  It is compared with ``loads_2d.per_length`` (averaged Ogilvie form) of
the midpoint cut times L at the same phase, and with the free-body sum of the applied
loads on the port part (:func:`free_body_section`).
"""

from __future__ import annotations

import argparse
import json
import logging
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
for _p in (ROOT, ROOT / "plugins"):
    if str(_p) not in sys.path:
        sys.path.insert(0, str(_p))

from swath_fe.loadcases import LoadCase, LoadCaseSet, TargetMesh  # noqa: E402

LOG = logging.getLogger("fe_segment")

#: Shell thicknesses, m (typical mild-steel plating of a 4000 t SWATH; they do not
#: change the section forces, which are statically determined at a full cut).
THICKNESS = {"wetted": 0.014, "strut": 0.012, "deck_top": 0.010, "deck_bottom": 0.010,
             "deck_web": 0.010, "bulkhead": 0.008}
STEEL_DENSITY = 7850.0
#: Name of the midspan cut in the deck and the .dat file.
CUT_NAME = "MIDSPAN"
#: Pointwise agreement (fraction of the max |p|) for ``pressure='auto'`` to use the shared mapping.
AGREE_RTOL = 0.01
_KEY = 9  # decimals when merging 2D nodes


# ----------------------------------------------------------------------------------
# 2D section: nodes, shell lines and bulkhead faces in the (y, z) plane
# ----------------------------------------------------------------------------------
class _Nodes2D:
    def __init__(self):
        self.xy: list[tuple[float, float]] = []
        self.index: dict[tuple[float, float], int] = {}

    def add(self, y: float, z: float) -> int:
        key = (round(float(y), _KEY) + 0.0, round(float(z), _KEY) + 0.0)
        if key not in self.index:
            self.index[key] = len(self.xy)
            self.xy.append((float(y), float(z)))
        return self.index[key]


@dataclass
class Section2D:
    """The segment's cross-section: 2D nodes, shell lines (extruded along x) and
    bulkhead faces (placed at the frames).

    Attributes
    ----------
    nodes : (n, 2) float, m (y, z)
    lines : (n_lines, 2) int
        Node pairs a -> b; the extruded quad's normal is the RIGHT normal of a -> b.
    line_tag : list of str ('wetted', 'strut', 'deck_top', 'deck_bottom', 'deck_web')
    line_panel : (n_lines,) int, index of the hydrodynamic panel (-1 if dry)
    faces : list of tuples of node indices (quads and hub triangles), counter-clockwise
    hub : (2,) int, the hub node of the port and the starboard main hull
    geometry : dict of the section's key dimensions, m
    """

    nodes: np.ndarray
    lines: np.ndarray
    line_tag: list
    line_panel: np.ndarray
    faces: list
    hub: tuple
    geometry: dict = field(default_factory=dict)


def _grid(a: float, b: float, step: float) -> np.ndarray:
    n = max(1, int(np.ceil(abs(b - a) / step - 1e-9)))
    return np.linspace(a, b, n + 1)


def build_section(sol, sm, *, deck_bottom: float, deck_top: float, deck_step: float = 0.75,
                  wall_step: float = 0.9, rings: tuple = (1.0, 0.7, 0.4)) -> Section2D:
    """Cross-section of the segment from the representative SectionSolution's panels.

    Parameters
    ----------
    sol : SectionSolution (mirrored twin-hull section)
    sm : SectionMass of the same section
    deck_bottom, deck_top : float, m
        Deck box plates; the mass model's deck line z = h must lie between them.
    deck_step, wall_step : float, m
        Element size across the deck and up the dry strut walls.
    rings : tuple of float
        Scale factors of the spider rings of the main-hull bulkhead (1 = the shell).
    """
    pan = sol.panels
    port = np.flatnonzero(pan.positive_side)
    s, e = pan.start[port], pan.end[port]
    if not (abs(s[0, 1]) < 1e-9 and abs(e[-1, 1]) < 1e-9):
        raise ValueError("the port demihull's panels must run from waterline to waterline")
    if np.abs(s[1:] - e[:-1]).max() > 1e-9:
        raise ValueError("the port demihull's panels are not a continuous chain")
    y_in, y_out = float(s[0, 0]), float(e[-1, 0])
    if y_in > y_out:
        raise ValueError("expected the panels to start at the inboard waterline end")
    h = float(sm.h)
    if not deck_bottom < h < deck_top:
        raise ValueError(f"deck box {deck_bottom}..{deck_top} m must contain the neutral axis h = {h} m")
    y_s = float(sm.strut_y)
    if not y_in < y_s < y_out:
        raise ValueError(f"strut centreline {y_s} m is not between the strut walls {y_in}, {y_out} m")
    if abs(sm.hull_centre[0] - y_s) > 1e-6:
        raise ValueError("the main-hull lump must lie on the strut centreline (hub node on the strut line)")
    # Wall panels: the leading and trailing vertical runs at y_in / y_out.
    vert_in = np.abs(s[:, 0] - y_in) < 1e-9
    vert_in &= np.abs(e[:, 0] - y_in) < 1e-9
    n_in = int(np.argmin(vert_in)) if not vert_in.all() else len(vert_in)
    vert_out = (np.abs(s[:, 0] - y_out) < 1e-9) & (np.abs(e[:, 0] - y_out) < 1e-9)
    n_out = int(np.argmin(vert_out[::-1]))
    if n_in == 0 or n_out == 0:
        raise ValueError("the section has no vertical strut walls at the waterline")
    z_in = np.concatenate([[s[0, 1]], e[:n_in, 1]])  # 0 down to the junction
    z_out = np.concatenate([s[len(s) - n_out:, 1], [e[-1, 1]]])[::-1]  # 0 down to the junction
    if len(z_in) != len(z_out) or np.abs(z_in - z_out).max() > 1e-9:
        raise ValueError("the strut walls' panels differ inboard and outboard; the structured strut block needs them equal")
    z_j = float(z_in[-1])
    hull_s, hull_e = s[n_in:len(s) - n_out], e[n_in:len(s) - n_out]

    N = _Nodes2D()
    lines: list[tuple[int, int]] = []
    tags: list[str] = []
    panel: list[int] = []

    def line(pa, pb, tag, k=-1):
        lines.append((N.add(*pa), N.add(*pb)))
        tags.append(tag)
        panel.append(k)

    # Grids: strut columns (walls, quarter points, centreline), deck rows.
    ys = np.array([y_in, 0.5 * (y_in + y_s), y_s, 0.5 * (y_s + y_out), y_out])
    yd = np.concatenate([_grid(0.0, y_in, deck_step), ys[1:]])
    zd = _grid(deck_bottom, deck_top, deck_step * 1.3)
    if not np.any(np.abs(zd - h) < 1e-9):
        zd = np.unique(np.concatenate([zd, [h]]))
    z_dry = _grid(0.0, deck_bottom, wall_step)
    zs = np.concatenate([z_in[::-1], z_dry[1:]])  # junction up to the deck bottom

    # -- shell lines of the port side (outward normal on the right) ---------------
    for k, (a, b) in enumerate(zip(s, e)):
        line(a, b, "wetted", int(port[k]))
    for za, zb in zip(z_dry[:-1], z_dry[1:]):
        line((y_out, za), (y_out, zb), "strut")
    for za, zb in zip(zd[:-1], zd[1:]):
        line((y_out, za), (y_out, zb), "strut")
    for ya, yb in zip(yd[::-1][:-1], yd[::-1][1:]):
        line((ya, deck_top), (yb, deck_top), "deck_top")
    ybot = yd[yd <= y_in + 1e-9]
    for ya, yb in zip(ybot[:-1], ybot[1:]):
        line((ya, deck_bottom), (yb, deck_bottom), "deck_bottom")
    for za, zb in zip(z_dry[::-1][:-1], z_dry[::-1][1:]):
        line((y_in, za), (y_in, zb), "strut")
    for za, zb in zip(zd[:-1], zd[1:]):
        line((y_in, za), (y_in, zb), "deck_web")

    # -- bulkhead faces of the port side (counter-clockwise in y, z) -----------------
    faces: list[tuple[int, ...]] = []

    def grid_faces(yv, zv):
        for i in range(len(yv) - 1):
            for j in range(len(zv) - 1):
                faces.append((N.add(yv[i], zv[j]), N.add(yv[i + 1], zv[j]),
                              N.add(yv[i + 1], zv[j + 1]), N.add(yv[i], zv[j + 1])))

    grid_faces(yd, zd)
    grid_faces(ys, zs)
    # main hull: boundary loop CCW = hull panels, then the junction line back inboard
    loop = [tuple(p) for p in hull_s] + [tuple(hull_e[-1])]
    loop += [(y, z_j) for y in ys[::-1][1:-1]]
    c = np.array(sm.hull_centre, dtype=float)
    ring_ids = []
    for r in rings:
        ring_ids.append([N.add(*(c + r * (np.array(p) - c))) for p in loop])
    hub = N.add(*c)
    nl = len(loop)
    for ra, rb in zip(ring_ids[:-1], ring_ids[1:]):
        for i in range(nl):
            faces.append((ra[i], ra[(i + 1) % nl], rb[(i + 1) % nl], rb[i]))
    inner = ring_ids[-1]
    for i in range(nl):
        faces.append((inner[i], inner[(i + 1) % nl], hub))

    # -- mirror to starboard ------------------------------------------------------
    xy = np.array(N.xy)
    mirror = [N.add(-y, z) for y, z in xy]
    n_port_lines = len(lines)
    for (a, b), tag, k in zip(lines[:n_port_lines], tags[:n_port_lines], panel[:n_port_lines]):
        lines.append((mirror[b], mirror[a]))
        tags.append(tag)
        if k >= 0:
            # the mirrored panel: same z, y -> -y, start and end swapped
            pa, pb = np.array(N.xy[mirror[b]]), np.array(N.xy[mirror[a]])
            d = np.abs(pan.start - pa).sum(axis=1) + np.abs(pan.end - pb).sum(axis=1)
            kk = int(np.argmin(d))
            if d[kk] > 1e-8:
                raise ValueError("no mirrored panel found for a starboard wetted face")
            panel.append(kk)
        else:
            panel.append(-1)
    for f in list(faces):
        faces.append(tuple(mirror[n] for n in f[::-1]))
    hub_s = mirror[hub]

    geometry = dict(y_in=y_in, y_out=y_out, y_s=y_s, z_junction=z_j, deck_bottom=float(deck_bottom),
                    deck_top=float(deck_top), h=h, hull_centre=[float(c[0]), float(c[1])])
    return Section2D(nodes=np.array(N.xy), lines=np.array(lines), line_tag=tags, line_panel=np.array(panel),
                     faces=faces, hub=(hub, hub_s), geometry=geometry)


# ----------------------------------------------------------------------------------
# Masses on nodes
# ----------------------------------------------------------------------------------
def _fit_line(coord: np.ndarray, a: float, b: float, mass: float) -> np.ndarray:
    """Non-negative nodal weights on points ``coord`` of a line that reproduce a
    uniform mass ``mass`` on [a, b]: total, first and second moments exact.

    Starts from the tributary lengths (clipped to [a, b], widened to the nodes' span
    when [a, b] exceeds it) and applies the least relative change that satisfies the
    three moment equations.
    """
    t = np.asarray(coord, dtype=float)
    order = np.argsort(t)
    ts = t[order]
    lo, hi = max(a, ts[0]), min(b, ts[-1])
    mid = np.concatenate([[ts[0]], 0.5 * (ts[1:] + ts[:-1]), [ts[-1]]])
    w0 = np.clip(mid[1:], lo, hi) - np.clip(mid[:-1], lo, hi)
    w0 = np.maximum(w0, 1e-3 * (hi - lo) / len(ts)) * mass / (hi - lo)
    V = np.vstack([np.ones_like(ts), ts, ts**2])
    target = mass / (b - a) * np.array([b - a, (b**2 - a**2) / 2, (b**3 - a**3) / 3])
    D = w0**2
    lam = np.linalg.solve((V * D) @ V.T, target - V @ w0)
    w = w0 + D * (V.T @ lam)
    if w.min() < -1e-12 * mass:
        raise ValueError(f"cannot lump a uniform line mass on [{a}, {b}] onto nodes {ts} with non-negative weights")
    out = np.empty_like(w)
    out[order] = np.maximum(w, 0.0)
    return out


def section_node_masses(section: Section2D, sm) -> np.ndarray:
    """(n_nodes_2d,) kg per m of length: the SectionMass lumped on the section's nodes.

    Main-hull lumps on the hubs, strut line masses on the nodes of y = +-strut_y with
    z from the junction to h, deck line mass on the nodes of z = h with
    0 < |y| <= deck_half_span.  Every part keeps its mass, first and second moments.
    """
    y, z = section.nodes.T
    m = np.zeros(len(y))
    tol = 1e-7
    for side, hub in zip((1.0, -1.0), section.hub):
        m[hub] += sm.hull
        if sm.strut > 0 and sm.strut_top > sm.strut_bottom:
            on = (np.abs(y - side * sm.strut_y) < tol) & (z >= section.geometry["z_junction"] - tol) & (z <= sm.h + tol)
            idx = np.flatnonzero(on)
            m[idx] += _fit_line(z[idx], sm.strut_bottom, sm.strut_top, sm.strut * (sm.strut_top - sm.strut_bottom))
        if sm.deck > 0 and sm.deck_half_span > 0:
            on = (np.abs(z - sm.h) < tol) & (side * y > tol) & (side * y <= sm.deck_half_span + tol)
            idx = np.flatnonzero(on)
            m[idx] += _fit_line(side * y[idx], 0.0, sm.deck_half_span, sm.deck * sm.deck_half_span)
    return m


def mass_moments(y, z, m) -> np.ndarray:
    """(6,) float: sum m, m y, m z, m y^2, m z^2, m y z."""
    return np.array([np.sum(m), np.sum(m * y), np.sum(m * z), np.sum(m * y * y), np.sum(m * z * z), np.sum(m * y * z)])


# ----------------------------------------------------------------------------------
# 3D segment mesh
# ----------------------------------------------------------------------------------
@dataclass
class Segment:
    """The FE model of the segment and what the loads need to know about it.

    Attributes
    ----------
    mesh : TargetMesh (with nodal_mass: the mass model times the length)
    section : Section2D
    length : float, m
    x : (n_x,) float, m, stations of the node rings
    frames : (n_frames,) int, indices into x of the bulkheads
    face_panel : (n_faces,) int, hydrodynamic panel of each wetted face (-1 dry)
    node_mass_2d : (n_nodes_2d,) kg/m, the lumped section mass
    """

    mesh: TargetMesh
    section: Section2D
    length: float
    x: np.ndarray
    frames: np.ndarray
    face_panel: np.ndarray
    node_mass_2d: np.ndarray

    @property
    def wetted(self) -> np.ndarray:
        return self.face_panel >= 0


def build_segment(analysis, *, length: float = 6.0, n_frames: int = 4, dx: float = 0.5,
                  deck_bottom: float | None = None, deck_top: float | None = None,
                  thickness: dict | None = None, **section_kw) -> Segment:
    """The shell model of a prismatic segment of the representative station.

    Parameters
    ----------
    analysis : swath_fe.analysis.Analysis
    length : float, m
    n_frames : int >= 2
        Bulkheads, equally spaced, the first and last at the segment's ends.
    dx : float, m
        Target element length along x (rounded so frames fall on node rings).
    deck_bottom, deck_top : float, m
        Deck box plates (default h -+ 0.3 h, the SWATH generator's box).
    thickness : dict, optional
        Overrides of :data:`THICKNESS` by tag.
    """
    rep = analysis.representative
    sol = analysis.strips.solutions[rep]
    sm = analysis.mass.sections[rep]
    h = float(sm.h)
    deck_bottom = h - 0.3 * h if deck_bottom is None else float(deck_bottom)
    deck_top = h + 0.3 * h if deck_top is None else float(deck_top)
    sec = build_section(sol, sm, deck_bottom=deck_bottom, deck_top=deck_top, **section_kw)
    if n_frames < 2:
        raise ValueError("n_frames must be >= 2 (bulkheads at both ends)")
    per = max(1, int(round(length / (n_frames - 1) / dx)))
    nx = per * (n_frames - 1)
    x = np.linspace(-0.5 * length, 0.5 * length, nx + 1)
    frames = np.arange(0, nx + 1, per)
    th = dict(THICKNESS, **(thickness or {}))

    n2 = len(sec.nodes)
    used_bulk = np.zeros(n2, dtype=bool)
    for f in sec.faces:
        used_bulk[list(f)] = True
    on_line = np.zeros(n2, dtype=bool)
    on_line[sec.lines.ravel()] = True
    # 3D node (ix, j) exists if j is on a shell line, or j is a bulkhead node and ix a frame
    is_frame = np.zeros(nx + 1, dtype=bool)
    is_frame[frames] = True
    exists = on_line[None, :] | (is_frame[:, None] & used_bulk[None, :])
    nid = -np.ones((nx + 1, n2), dtype=np.int64)
    nid[exists] = np.arange(int(exists.sum()))
    ii, jj = np.nonzero(exists)
    points = np.column_stack([x[ii], sec.nodes[jj, 0], sec.nodes[jj, 1]])

    quads, qtags, qpanel = [], [], []
    for (a, b), tag, k in zip(sec.lines, sec.line_tag, sec.line_panel):
        for i in range(nx):
            quads.append((nid[i, a], nid[i, b], nid[i + 1, b], nid[i + 1, a]))
            qtags.append(tag)
            qpanel.append(k)
    tris = []
    for i in frames:
        for f in sec.faces:
            if len(f) == 4:
                quads.append(tuple(nid[i, n] for n in f))
                qtags.append("bulkhead")
                qpanel.append(-1)
            else:
                tris.append(tuple(nid[i, n] for n in f))
    quads = np.array(quads)
    tris = np.array(tris).reshape(-1, 3)
    tags = qtags + ["bulkhead"] * len(tris)
    face_panel = np.array(qpanel + [-1] * len(tris))
    cell_sets = {t: np.flatnonzero(np.array(tags) == t) for t in dict.fromkeys(tags)}

    m2 = section_node_masses(sec, sm)
    nodal_mass = np.zeros(len(points))
    for i in frames:
        nodal_mass[nid[i, m2 > 0]] += m2[m2 > 0] * length / len(frames)
    mesh = TargetMesh(points=points, cells=[("quad", quads), ("tri", tris)], cell_sets=cell_sets,
                      thickness=np.array([th[t] for t in tags]), density=STEEL_DENSITY, nodal_mass=nodal_mass)
    seg = Segment(mesh=mesh, section=sec, length=float(length), x=x, frames=frames, face_panel=face_panel,
                  node_mass_2d=m2)
    check_normals(seg, sol)
    return seg


def check_normals(seg: Segment, sol) -> float:
    """Smallest dot product of a wetted face's normal with its panel's OUTWARD normal.

    Raises ValueError if any wetted face's normal is not within 1e-6 of the panel's
    outward normal (minus the panel's inward normal), or has an x component.
    """
    w = seg.wetted
    n = seg.mesh.face_normals[w]
    out = -sol.panels.normals[seg.face_panel[w]]
    dots = n[:, 1] * out[:, 0] + n[:, 2] * out[:, 1]
    if dots.min() < 1 - 1e-6 or np.abs(n[:, 0]).max() > 1e-6:
        raise ValueError(f"wetted face normals do not point into the water (min dot {dots.min():.6g})")
    return float(dots.min())


# ----------------------------------------------------------------------------------
# The design wave and its load case
# ----------------------------------------------------------------------------------
def representative_section(analysis):
    """The hydro Section of the representative station (for the resonance finder)."""
    from swath_fe.geometry import station_section

    return station_section(analysis.stations[analysis.representative], n_panels=analysis.settings.n_panels)


def design_wave(analysis, *, resonances=None, margin: float = 0.05, cut: str = "crossdeck_midpoint") -> dict:
    """The frequency of max |M| at ``cut`` (2D model) away from the gap resonances.

    Parameters
    ----------
    resonances : sequence of Resonance, optional
        Default ``analysis.resonances`` if any, else found on the representative
        section with :func:`swath_fe.hydro.resonance.find_resonances`.
    margin : float
        Grid frequencies within ``margin`` (relative) or 5 half-widths of a resonance,
        and the two ends of the grid, are excluded.

    Returns
    -------
    dict with ``index``, ``omega`` (rad/s), ``theta`` (rad, arg M: M is at its maximum at
    w t = theta), ``M`` (complex, N m per m of amplitude), ``resonances`` (rad/s).
    """
    if resonances is None:
        resonances = analysis.resonances
        if not resonances:
            from swath_fe.hydro.resonance import find_resonances

            resonances = find_resonances(representative_section(analysis), float(analysis.omega.min()),
                                         float(analysis.omega.max()), g=analysis.settings.g,
                                         gap_damping=analysis.settings.gap_damping)
    w = analysis.omega
    M = analysis.section_model()[1].total(cut, "M")
    ok = np.ones(w.size, dtype=bool)
    ok[[0, -1]] = False
    for r in resonances:
        ok &= np.abs(w - r.omega) > max(margin * r.omega, 5 * r.half_width)
    if not ok.any():
        raise ValueError("every frequency of the grid is near a gap resonance")
    i = int(np.flatnonzero(ok)[np.argmax(np.abs(M[ok]))])
    return {"index": i, "omega": float(w[i]), "theta": float(np.angle(M[i])), "M": complex(M[i]),
            "resonances": [float(r.omega) for r in resonances]}


def own_pressure_transfer(analysis, seg: Segment) -> np.ndarray:
    """(n_omega, n_wetted) complex, Pa per m: total pressure on each wetted face.

    Panel values of incident + diffracted + radiated (times the 2D RAOs) pressure of
    the face's own panel, plus -rho g (xi3 + y xi4) at the face centre.
    """
    sol = analysis.strips.solutions[analysis.representative]
    xi = analysis.section_model()[0].rao  # (n_omega, 3) sway, heave, roll of the section's own 2D model
    k = seg.face_panel[seg.wetted]
    p = sol.pressure[:, :, k]  # (n_omega, 5, n_w)
    dyn = p[:, 0] + p[:, 1] + np.einsum("wj,wjp->wp", xi, p[:, 2:5])
    y = seg.mesh.face_centres[seg.wetted, 1]
    hs = -sol.rho * sol.g * (xi[:, 1:2] + y[None, :] * xi[:, 2:3])
    return dyn + hs


def pressure_transfer(analysis, seg: Segment, *, source: str = "auto") -> tuple[np.ndarray, str]:
    """Wetted-face pressure transfer functions and which mapping gave them.

    ``source``: 'own' (this module's 1:1 panel mapping), 'shared'
    (:func:`swath_fe.loadcases.pressure.pressure_transfer`, model '2d', at the face
    centres) or 'auto' (shared when it exists and agrees with own to ``AGREE_RTOL``
    of the maximum, else own).
    """
    own = own_pressure_transfer(analysis, seg)
    if source == "own":
        return own, "own 1:1 panel mapping (examples/fe_segment.py)"
    try:
        from swath_fe.loadcases.pressure import pressure_transfer as shared_pt
    except ImportError as exc:
        if source == "shared":
            raise
        return own, f"own 1:1 panel mapping (shared mapping unavailable: {exc})"
    try:
        w = seg.wetted
        shared = np.asarray(shared_pt(analysis, seg.mesh.face_centres[w], seg.mesh.face_normals[w], model="2d"))
        diff = float(np.abs(shared - own).max() / np.abs(own).max())
    except Exception as exc:  # the shared module is being written concurrently
        if source == "shared":
            raise
        return own, f"own 1:1 panel mapping (shared mapping failed: {type(exc).__name__}: {exc})"
    if source == "shared" or diff <= AGREE_RTOL:
        return shared, f"shared swath_fe.loadcases.pressure.pressure_transfer (max rel. diff to own {diff:.2e})"
    # Say what the number is and what to do: "differs by 1.04e+00 of the max"
    # alone read like an error of the model (issue 26).
    return own, (f"own 1:1 panel mapping (examples/fe_segment.py): the shared mapping "
                 f"(swath_fe.loadcases.pressure.pressure_transfer, model '2d') differs from it by up to "
                 f"{100 * diff:.3g} % of the largest wetted-face pressure, more than the {100 * AGREE_RTOL:g} % "
                 "for which pressure='auto' takes the shared one; the two interpolate the section pressures "
                 "differently near the strut-hull corners; pass pressure='shared' to use it anyway")


def inertia_transfer(analysis, seg: Segment) -> np.ndarray:
    """(n_omega, n_nodes, 3) complex, N per m: nodal forces m (-a + g_b)."""
    xi = analysis.section_model()[0].rao
    w2 = analysis.omega**2
    g = analysis.settings.g
    y, z = seg.mesh.points[:, 1], seg.mesh.points[:, 2]
    m = seg.mesh.nodal_mass
    F = np.zeros((len(w2), len(y), 3), dtype=complex)
    ay = -w2[:, None] * (xi[:, 0:1] - z[None] * xi[:, 2:3])
    az = -w2[:, None] * (xi[:, 1:2] + y[None] * xi[:, 2:3])
    F[:, :, 1] = m[None] * (-ay - g * xi[:, 2:3])
    F[:, :, 2] = m[None] * (-az)
    return F


def wave_case(analysis, seg: Segment, wave: dict, *, amplitude: float = 1.0, pressure: str = "auto",
              name: str = "design_wave") -> tuple[LoadCaseSet, str]:
    """The regular-wave load case at the instant w t = theta, and the mapping used."""
    i, theta = wave["index"], wave["theta"]
    P, used = pressure_transfer(analysis, seg, source=pressure)
    rot = amplitude * np.exp(-1j * theta)
    fp = np.zeros(seg.mesh.n_faces)
    fp[seg.wetted] = (P[i] * rot).real
    F = (inertia_transfer(analysis, seg)[i] * rot).real
    case = LoadCase(name=name, face_pressure=fp, nodal_force=F, definition={
        "type": "regular_wave", "model": "2d", "omega_rad_s": wave["omega"], "amplitude_m": amplitude,
        "phase_deg": float(np.degrees(theta)), "heading": "beam", "series": "design_wave",
        "segment_length_m": seg.length, "pressure_mapping": used})
    cs = LoadCaseSet(mesh=seg.mesh, cases=[case], reference_point=[0.0, 0.0, float(seg.section.geometry["h"])],
                     metadata={"inputs": {"example": "examples/fe_segment.py"}})
    return cs, used


# ----------------------------------------------------------------------------------
# Reference values
# ----------------------------------------------------------------------------------
def expected_section(analysis, wave: dict, length: float, *, amplitude: float = 1.0,
                     cut: str = "crossdeck_midpoint") -> dict:
    """The 2D model's cut loads per unit length times ``length`` at the case's phase.

    Returns ``{'V2': N, 'V3': N, 'M': N m, 'complex': {...}}`` (force of Q on P).
    """
    L2 = analysis.section_model()[1]  # the section's own 2D model, per unit length
    per = L2.per_length[L2.index(cut), 0, wave["index"]].sum(axis=0) * length * amplitude  # (3,) complex
    rot = np.exp(-1j * wave["theta"])
    out = {c: float((per[k] * rot).real) for k, c in enumerate(("V2", "V3", "M"))}
    out["complex"] = {c: [float(per[k].real), float(per[k].imag)] for k, c in enumerate(("V2", "V3", "M"))}
    return out


def free_body_section(cs: LoadCaseSet, *, h: float, case: int = 0) -> dict:
    """Section load at y = 0 from the applied loads on the port part (y > 0): V_P = -sum.

    Returns ``{'V2', 'V3', 'M'}`` with M about (y, z) = (0, h) and the x-components
    ``{'Fx', 'My', 'Mz'}`` about (0, 0, h).
    """
    mesh, c = cs.mesh, cs.cases[case]
    va, cen = mesh.face_vector_areas, mesh.face_centres
    fP = cen[:, 1] > 0
    nP = mesh.points[:, 1] > 1e-9
    if np.any((np.abs(mesh.points[:, 1]) <= 1e-9) & (np.abs(c.nodal_force).sum(axis=1) > 0)):
        raise ValueError("a nodal load sits on the cut y = 0")
    f = np.vstack([-c.face_pressure[fP, None] * va[fP], c.nodal_force[nP]])
    r = np.vstack([cen[fP], mesh.points[nP]]) - np.array([0.0, 0.0, h])
    F = f.sum(axis=0)
    M = np.cross(r, f).sum(axis=0)
    return {"V2": float(-F[1]), "V3": float(-F[2]), "M": float(-M[0]), "Fx": float(-F[0]), "My": float(-M[1]),
            "Mz": float(-M[2])}


def pressure_resultant(cs: LoadCaseSet, case: int = 0) -> float:
    """|sum p n A| over the faces, N (the scale of the reaction check)."""
    c = cs.cases[case]
    return float(np.linalg.norm((c.face_pressure[:, None] * cs.mesh.face_vector_areas).sum(axis=0)))


# ----------------------------------------------------------------------------------
# CalculiX
# ----------------------------------------------------------------------------------
def find_ccx() -> str | None:
    return shutil.which("ccx")


def run_ccx(cs: LoadCaseSet, out_dir: Path, *, h: float, basename: str = "segment", ccx: str | None = None,
            timeout: float = 300.0) -> dict:
    """Export with the calculix exporter (S4, midspan section cut), run ccx, read back.

    Returns ``{'reactions': (3,) N, 'section': {'V2', 'V3', 'M', 'Fx', 'My', 'Mz'},
    'raw_section': the .dat record, 'deck': path}``; M about (0, h).
    """
    import swath_fe.exporters as ex
    from swath_fe_plugins.calculix import read_ccx_reactions, read_ccx_sections

    ccx = ccx or find_ccx()
    if ccx is None:
        raise FileNotFoundError("CalculiX 'ccx' is not on PATH (apt-get install -y calculix-ccx)")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cuts = {CUT_NAME: {"point": [0.0, 0.0, h], "normal": [0.0, 1.0, 0.0]}}
    ex.export(cs, out_dir, formats=["calculix"], basename=basename,
              options={"calculix": {"quad_element": "S4", "section_cuts": cuts, "node_file": False}})
    proc = subprocess.run([ccx, "-i", basename], cwd=out_dir, capture_output=True, text=True, timeout=timeout)
    (out_dir / f"{basename}.ccx.log").write_text(proc.stdout + proc.stderr)
    if proc.returncode != 0 or "Job finished" not in proc.stdout or "*ERROR" in proc.stdout:
        raise RuntimeError(f"ccx failed (rc {proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-2000:]}")
    dat = out_dir / f"{basename}.dat"
    R = read_ccx_reactions(dat)[1]
    rec = read_ccx_sections(dat)[1][CUT_NAME]
    F, MO = rec["force"], rec["moment_origin"]
    c = np.array([0.0, 0.0, h])
    Mc = MO - np.cross(c, F)
    return {"reactions": R, "section": {"V2": float(F[1]), "V3": float(F[2]), "M": float(Mc[0]), "Fx": float(F[0]),
                                        "My": float(Mc[1]), "Mz": float(Mc[2])},
            "raw_section": {k: v.tolist() for k, v in rec.items()}, "deck": str(out_dir / f"{basename}.inp")}


# ----------------------------------------------------------------------------------
# Driver
# ----------------------------------------------------------------------------------
def run_analysis(config: str | Path = ROOT / "examples" / "swath4.toml", *, n_frequencies: int = 60):
    from swath_fe.analysis import analyse
    from swath_fe.config import load_example

    hull, settings, mass_cfg, _ = load_example(config, adapt=False, n_frequencies=n_frequencies)
    return analyse(hull, settings, mass_cfg, source=str(config))


def mass_check(analysis, seg: Segment) -> dict:
    """Segment mass and its (y, z) moments against SectionMass.elements() times L."""
    sm = analysis.mass.sections[analysis.representative]
    y, z, m = sm.elements()
    ref = mass_moments(y, z, m) * seg.length
    p = seg.mesh.points
    fe = mass_moments(p[:, 1], p[:, 2], seg.mesh.nodal_mass)
    portP = p[:, 1] > 0
    refP = mass_moments(y[y > 0], z[y > 0], m[y > 0]) * seg.length
    feP = mass_moments(p[portP, 1], p[portP, 2], seg.mesh.nodal_mass[portP])
    # Relative errors, each moment against its own size or, for the moments
    # that vanish by symmetry (m y, m y z), 1e-9 of its natural scale
    # m L^k (L the section's largest |y| or |z|): those are round-off in
    # both sums, and a floor of 1e-9 m alone compared round-off against
    # round-off.
    L = float(max(np.abs(y).max(), np.abs(z).max()))
    order = np.array([0, 1, 1, 2, 2, 2])

    def rel(a, b):
        return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-9 * b[0] * L**order)))

    return {"fe_total_kg": float(fe[0]), "section_total_kg": float(sm.total * seg.length),
            "moments_fe": fe.tolist(), "moments_ref": ref.tolist(),
            "max_rel_moment_error": rel(fe, ref), "max_rel_moment_error_port": rel(feP, refP)}


def end_to_end(analysis, out_dir: Path, *, length: float = 6.0, pressure: str = "auto", resonances=None,
               ccx: str | None = None, **segment_kw) -> dict:
    """Build, load, solve and compare; returns the summary dict (also written as JSON)."""
    seg = build_segment(analysis, length=length, **segment_kw)
    wave = design_wave(analysis, resonances=resonances)
    cs, used = wave_case(analysis, seg, wave, pressure=pressure)
    h = float(seg.section.geometry["h"])
    exp = expected_section(analysis, wave, seg.length)
    fb = free_body_section(cs, h=h)
    res = run_ccx(cs, out_dir, h=h, ccx=ccx)
    eq = cs.cases[0].equilibrium
    summary = {
        "omega_rad_s": wave["omega"], "theta_deg": float(np.degrees(wave["theta"])),
        "wavelength_m": float(2 * np.pi * analysis.settings.g / wave["omega"] ** 2),
        "resonances_rad_s": wave["resonances"], "pressure_mapping": used,
        "mesh": {"nodes": seg.mesh.n_nodes, "faces": seg.mesh.n_faces, "wetted_faces": int(seg.wetted.sum()),
                 "length_m": seg.length, "frames_x_m": seg.x[seg.frames].tolist(), **seg.section.geometry},
        "mass": mass_check(analysis, seg),
        "pressure_resultant_N": pressure_resultant(cs),
        "applied_residual_force_N": eq.residual_force.tolist(),
        "applied_residual_moment_Nm": eq.residual_moment.tolist(),
        "ccx_reactions_N": res["reactions"].tolist(),
        "reaction_ratio": float(np.linalg.norm(res["reactions"]) / pressure_resultant(cs)),
        "section_2d_model": {k: exp[k] for k in ("V2", "V3", "M")},
        "section_2d_model_complex": exp["complex"],
        "section_free_body": fb, "section_ccx": res["section"], "ccx_raw_section": res["raw_section"],
        "deck": res["deck"],
    }
    summary["rel_error_ccx_vs_2d"] = {k: float(abs(res["section"][k] - exp[k]) / abs(exp[k])) for k in ("V2", "V3", "M")}
    Path(out_dir, "fe_segment_summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/fe", help="output directory (deck, ccx results, summary JSON)")
    ap.add_argument("--config", default=str(ROOT / "examples" / "swath4.toml"))
    ap.add_argument("--length", type=float, default=6.0, help="segment length, m")
    ap.add_argument("--frequencies", type=int, default=60)
    ap.add_argument("--pressure", choices=("auto", "own", "shared"), default="auto")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    a = run_analysis(args.config, n_frequencies=args.frequencies)
    s = end_to_end(a, Path(args.out), length=args.length, pressure=args.pressure)
    print(f"design wave: omega = {s['omega_rad_s']:.4f} rad/s (lambda = {s['wavelength_m']:.1f} m), "
          f"theta = {s['theta_deg']:.1f} deg; pressure: {s['pressure_mapping']}")
    print(f"mesh: {s['mesh']['nodes']} nodes, {s['mesh']['faces']} faces; mass {s['mass']['fe_total_kg']:.6g} kg "
          f"(section x L: {s['mass']['section_total_kg']:.6g} kg, moments within {s['mass']['max_rel_moment_error']:.1e})")
    print(f"reactions {np.round(s['ccx_reactions_N'], 3).tolist()} N = {s['reaction_ratio']:.2e} of the pressure "
          f"resultant {s['pressure_resultant_N']:.4g} N")
    for k in ("V2", "V3", "M"):
        print(f"{k}: ccx {s['section_ccx'][k]: .5e}  2D model {s['section_2d_model'][k]: .5e}  free body "
              f"{s['section_free_body'][k]: .5e}  (ccx vs 2D {100 * s['rel_error_ccx_vs_2d'][k]:.2f} %)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
