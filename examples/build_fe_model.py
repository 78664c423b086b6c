"""Whole-ship structural FE shell model of a parametric SWATH (the bundled FE target mesh).

``python examples/build_fe_model.py`` reads ``examples/swath4.toml``'s ``[generator]``
table (the parameters :mod:`swath_fe.generator` built the hull from), builds a
connected shell model of the whole ship and writes ``examples/swath4_fe.inp``, which
``examples/swath4.toml`` uses as ``load_cases.target_mesh``.  Rerun it whenever the
generator or its parameters change (``tests/test_fe_model.py`` checks that the
committed file is what this script builds).  ``--config`` and ``--out`` pick other
ships and files.

The model (waterline axes of the analysis: x forward from mid-length, y to port, z up
from the calm waterline; both demihulls, mirror images in y):

* hull plating: each main hull is lofted through elliptic rings with the generator's
  semi-axes ``radii(x)`` about the hull centreline (y = +-separation/2, z = zc); every
  ring has the same node count, parametrized like the generator's (the arc under the
  strut from the inner to the outer strut junction, then the top arc between the
  junctions), so the strut walls land on ring nodes at every frame.  Inside the strut
  the top arc is an internal tank top; fore and aft of the strut it is wetted shell.
  The tapered ends stop at the frame where the hull's half beam falls to ``tip``
  (default 5 %) of its maximum and are closed by an end cap;
* struts: inboard and outboard walls at y = y_c -+ t(x)/2 (``strut_thickness``), from
  the hull junction up to the deck's bottom plate; their blunt ends are end plates;
* the cross-deck box over the strut length: bottom plate at ``deck_bottom``, top plate
  at ``deck_top`` across the whole span (|y| <= y_c + t/2 + overhang), side plates at
  the outer edge, end plates at both ends;
* transverse bulkheads every ``frame_spacing`` (about 6 m) along the strut length: in
  the deck box, between the strut walls, and across the main hull (a spider of quad
  rings around a hub at the hull centre, triangles at the hub).

Shell thicknesses are typical mild-steel plating of a 4000 t SWATH (their values do
not change the static reactions; they matter for stresses).  The wetted skin (hull
plating outside the strut, the arc under it, the strut walls and end plates, the end
caps) is the element set ``WETTED``: only those faces carry water pressure
(:func:`swath_fe.loadcases.build_load_cases` uses a set of that name when the mesh has
one), so internal structure below the waterline (tank top, bulkheads) stays dry.

Face normals of the wetted skin point out of the hull into the water (the container's
rule, checked here); internal plates get consistent normals (+x for bulkheads, +z for
decks, outward for the deck's sides).
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
for _p in (ROOT, ROOT / "plugins"):
    if str(_p) not in sys.path:
        sys.path.insert(0, str(_p))

from swath_fe.generator import SwathParams  # noqa: E402
from swath_fe.loadcases import TargetMesh  # noqa: E402

#: Shell thickness per part, m.
THICKNESS = {"hull": 0.014, "strut": 0.012, "deck_bottom": 0.010, "deck_top": 0.010, "deck_side": 0.010,
             "deck_end": 0.010, "strut_end": 0.012, "tank_top": 0.010, "end_cap": 0.014,
             "bulkhead": 0.008}
STEEL_DENSITY = 7850.0
#: Parts whose faces form the wetted skin (set WETTED).
WETTED_PARTS = ("hull", "strut", "strut_end", "end_cap")
FLOAT = "{:.10e}"


@dataclass
class Resolution:
    """Element sizes of the model (m) and node counts (see the module docstring)."""

    dx: float = 1.5            # frame spacing along the strut length
    dx_ends: float = 1.5       # spacing along the hull fore and aft of the strut
    n_arc: int = 20            # ring segments from inner to outer strut junction (under the hull)
    n_top: int = 2             # ring segments over the top arc, between the junctions
    n_wall: int = 8            # strut wall elements from the junction to the deck bottom
    dy_deck: float = 1.3       # deck plate element width inboard of the strut
    n_deck_z: int = 3          # elements over the deck box depth
    frame_spacing: float = 6.0  # transverse bulkheads
    spider: tuple = (0.62, 0.28)  # ring scale factors of the hull bulkhead spider
    tip: float = 0.05          # the tapered ends stop where the half beam is this fraction of the maximum
    blend: float = 3.0         # length over which the ring's top arc opens beyond the strut ends


class _Mesh:
    """Node merging (1e-7 m) and faces with their part names."""

    def __init__(self):
        self.index: dict[tuple[int, int, int], int] = {}
        self.pts: list[tuple[float, float, float]] = []
        self.faces: list[tuple[int, ...]] = []
        self.part: list[str] = []
        self.outward: list[np.ndarray] = []

    def node(self, p) -> int:
        key = tuple(int(round(float(c) * 1e7)) for c in p)
        if key not in self.index:
            self.index[key] = len(self.pts)
            self.pts.append(tuple(float(c) for c in p))
        return self.index[key]

    def face(self, nodes, part: str, outward) -> None:
        nodes = tuple(nodes)
        if len(set(nodes)) != len(nodes):
            raise ValueError(f"degenerate face in part {part}: nodes {nodes}")
        self.faces.append(nodes)
        self.part.append(part)
        self.outward.append(np.asarray(outward, dtype=float))

    def grid(self, P: np.ndarray, part: str, outward) -> None:
        """Quads between the nodes of a structured (n_u, n_v, 3) point grid."""
        ids = np.array([[self.node(p) for p in row] for row in P])
        for i in range(ids.shape[0] - 1):
            for j in range(ids.shape[1] - 1):
                c = P[i:i + 2, j:j + 2].reshape(-1, 3).mean(axis=0)
                self.face((ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]), part,
                          outward(c) if callable(outward) else outward)

    def build(self) -> tuple[np.ndarray, list, list]:
        pts = np.array(self.pts)
        faces = []
        for f, want in zip(self.faces, self.outward):
            x = pts[list(f)]
            n = np.cross(x[1] - x[0], x[2] - x[0]) if len(f) == 3 else np.cross(x[2] - x[0], x[3] - x[1])
            faces.append(f if float(n @ want) >= 0 else f[::-1])
        return pts, faces, self.part


def _frames(p: SwathParams, res: Resolution):
    """Frame positions: aft end, strut region, forward end; strut ends exactly on frames."""
    xs_ = np.linspace(-p.length / 2, p.length / 2, 200001)
    t = p.strut_thickness(xs_)
    on = np.flatnonzero(t > 0)
    xa, xf = float(xs_[on[0]]), float(xs_[on[-1]])
    # exact strut ends: the generator's strut spans |x| <= strut_length / 2 about its own centre
    xa = min(xa, -0.5 * p.strut_length) if abs(xa + 0.5 * p.strut_length) < 1e-3 else xa
    xf = max(xf, 0.5 * p.strut_length) if abs(xf - 0.5 * p.strut_length) < 1e-3 else xf
    n_strut = max(2, int(np.ceil((xf - xa) / res.dx)))
    strut = np.linspace(xa, xf, n_strut + 1)
    ay_max = float(p.radii(xs_)[0].max())
    n_ring = res.n_arc + res.n_top

    def march(x0: float, direction: float) -> np.ndarray:
        # Toward a tip the rings shrink: the step follows the ring's element size
        # (aspect <= ~4) and the hull stops where its half beam is `tip` of the maximum.
        out, xc = [], x0
        while True:
            ay = float(p.radii(np.array([xc]))[0][0])
            step = min(res.dx_ends, 4.0 * 2 * np.pi * ay / n_ring)
            xn = xc + direction * step
            ayn = float(p.radii(np.array([xn]))[0][0])
            if abs(xn) > p.length / 2 or ayn < res.tip * ay_max:
                # the last frame: where the half beam is exactly `tip` of the maximum
                lo, hi = sorted((xc, min(max(xn, -p.length / 2), p.length / 2)))
                from scipy.optimize import brentq
                f = lambda v: float(p.radii(np.array([v]))[0][0]) - res.tip * ay_max  # noqa: E731
                out.append(brentq(f, lo, hi) if f(lo) * f(hi) < 0 else (hi if direction > 0 else lo))
                return np.array(out)
            out.append(xn)
            xc = xn

    aft = march(xa, -1.0)[::-1]
    fwd = march(xf, +1.0)
    n_a, n_s = aft.size, n_strut
    x = np.concatenate([aft, strut, fwd])
    if np.any(np.diff(x) <= 0):
        raise ValueError("frames are not increasing; check the strut and hull extents")
    return x, xa, xf, n_a, n_s


def build_fe_model(p: SwathParams, res: Resolution | None = None) -> TargetMesh:
    """The whole-ship shell model of ``p`` (see the module docstring).

    Returns
    -------
    TargetMesh
        Quads (and the bulkhead hubs' triangles), per-face ``thickness`` (m), the steel
        ``density``, and cell sets: one per part (``hull``, ``strut``, ...), ``WETTED``
        (the wetted skin), ``port`` and ``starboard``.
    """
    res = res or Resolution()
    x, xa, xf, n_a, n_s = _frames(p, res)
    yc, zc = 0.5 * p.separation, p.zc
    zd0, zd1 = p.deck_bottom, p.deck_top
    t_x = p.strut_thickness(np.clip(x, xa, xf))
    ay_x, az_x = p.radii(x)
    alpha_x = np.arcsin(np.clip(t_x / (2 * ay_x), 0, 1))
    i_a, i_f = n_a, n_a + n_s  # frame indices of the strut ends
    in_strut = (np.arange(x.size) >= i_a) & (np.arange(x.size) <= i_f)
    # Fore and aft of the strut the ring's top arc is wetted shell: its angle opens from
    # the strut end's (thin blunt end) to the uniform spacing of the ring over `blend` m,
    # so the top-arc elements do not stay as narrow as the strut's end.
    alpha_u = np.pi * res.n_top / (res.n_arc + res.n_top)
    k_all = np.arange(x.size)
    d_end = np.where(k_all < i_a, xa - x, x - xf)
    w = np.clip(d_end / res.blend, 0.0, 1.0)
    a_end = np.where(k_all < i_a, alpha_x[i_a], alpha_x[i_f])
    alpha_x[~in_strut] = (a_end + (alpha_u - a_end) * w)[~in_strut]
    t_x[~in_strut] = 0.0

    def ring(k: int) -> np.ndarray:
        """(n_arc + n_top, 2) ellipse (y, z) of frame k, port hull: arc under the hull
        from the inner junction (index 0) to the outer junction (n_arc), then the top arc."""
        a = alpha_x[k]
        phi_arc = np.linspace(0.5 * np.pi + a, 2.5 * np.pi - a, res.n_arc + 1)
        phi_top = np.linspace(2.5 * np.pi - a, 2.5 * np.pi + a, res.n_top + 1)[1:-1]
        phi = np.concatenate([phi_arc, phi_top])
        return np.column_stack([yc + ay_x[k] * np.cos(phi), zc + az_x[k] * np.sin(phi)])

    rings = [ring(k) for k in range(x.size)]
    n_ring = res.n_arc + res.n_top
    top_idx = [res.n_arc] + list(range(res.n_arc + 1, n_ring)) + [0]  # outer junction -> top arc -> inner junction

    # deck columns (port, y >= 0): centreline .. inner wall, strut columns (top-arc y), outer wall .. edge
    def deck_columns(k: int) -> np.ndarray:
        yi = yc - t_x[k] / 2
        n_in = max(2, int(np.ceil(yc / res.dy_deck)))  # the same count at every frame
        inner = np.linspace(0.0, yi, n_in + 1)
        strut_cols = rings[k][top_idx[::-1], 0]  # inner junction -> outer junction, increasing y
        yd = yc + 0.5 * p.strut_beam + p.deck_overhang
        return np.concatenate([inner[:-1], strut_cols, [yd]]), yd

    zdeck = np.linspace(zd0, zd1, res.n_deck_z + 1)
    M = _Mesh()
    for side in (1.0, -1.0):
        S = lambda P: np.column_stack([P[..., 0], side * P[..., 1], P[..., 2]]) if P.ndim == 2 else \
            np.stack([P[..., 0], side * P[..., 1], P[..., 2]], axis=-1)  # noqa: E731
        hull_c = np.array([0.0, side * yc, zc])
        # -- hull plating between consecutive frames --------------------------------------
        for k in range(x.size - 1):
            r0, r1 = rings[k], rings[k + 1]
            for j in range(n_ring):
                jn = (j + 1) % n_ring
                quad = [(x[k], *r0[j]), (x[k + 1], *r1[j]), (x[k + 1], *r1[jn]), (x[k], *r0[jn])]
                q = S(np.array(quad))
                c = q.mean(axis=0)
                top = j >= res.n_arc
                part = "tank_top" if (top and in_strut[k] and in_strut[k + 1]) else "hull"
                out = np.array([0.0, c[1] - hull_c[1], c[2] - hull_c[2]])
                M.face([M.node(v) for v in q], part, out if part == "hull" else [0, 0, 1])
        # -- end caps at the first and last frame -------------------------------------------
        for k, sgn in ((0, -1.0), (x.size - 1, 1.0)):
            _spider(M, S, x[k], rings[k], (yc, zc), res.spider, "end_cap", [sgn, 0, 0])
        # -- strut walls, from the junction up to the deck bottom --------------------------
        s_lev = np.linspace(0.0, 1.0, res.n_wall + 1)
        for wall, jr, sgn in (("in", 0, -1.0), ("out", res.n_arc, 1.0)):
            P = np.array([[(x[k], rings[k][jr][0], rings[k][jr][1] + (zd0 - rings[k][jr][1]) * s)
                           for s in s_lev] for k in range(i_a, i_f + 1)])
            M.grid(S(P.reshape(-1, 3)).reshape(P.shape), "strut", [0, side * sgn, 0])

        # -- strut cross-section grid of frame k: columns over the top arc, up to the deck --
        def strut_section(k: int) -> np.ndarray:
            cols = rings[k][top_idx[::-1]]  # inner junction -> top arc -> outer junction
            return np.array([[(x[k], y, z + (zd0 - z) * s) for s in s_lev] for y, z in cols])

        for k, sgn in ((i_a, -1.0), (i_f, 1.0)):
            P = strut_section(k)
            M.grid(S(P.reshape(-1, 3)).reshape(P.shape), "strut_end", [sgn, 0, 0])
        # -- deck box ---------------------------------------------------------------------------
        for k in range(i_a, i_f):
            c0, yd = deck_columns(k)
            c1, _ = deck_columns(k + 1)
            for z, part, out in ((zd0, "deck_bottom", [0, 0, -1]), (zd1, "deck_top", [0, 0, 1])):
                P = np.array([[(x[k], y, z) for y in c0], [(x[k + 1], y, z) for y in c1]])
                M.grid(S(P.reshape(-1, 3)).reshape(P.shape), part, out)
            P = np.array([[(x[k], yd, z) for z in zdeck], [(x[k + 1], yd, z) for z in zdeck]])
            M.grid(S(P.reshape(-1, 3)).reshape(P.shape), "deck_side", [0, side, 0])
        for k, sgn in ((i_a, -1.0), (i_f, 1.0)):
            cols, _ = deck_columns(k)
            P = np.array([[(x[k], y, z) for z in zdeck] for y in cols])
            M.grid(S(P.reshape(-1, 3)).reshape(P.shape), "deck_end", [sgn, 0, 0])
        # -- transverse bulkheads -------------------------------------------------------------
        n_bh = max(1, int(round((xf - xa) / res.frame_spacing)))
        for k in np.unique(np.round(np.linspace(i_a, i_f, n_bh + 1)).astype(int))[1:-1]:
            cols, _ = deck_columns(k)
            P = np.array([[(x[k], y, z) for z in zdeck] for y in cols])
            M.grid(S(P.reshape(-1, 3)).reshape(P.shape), "bulkhead", [1, 0, 0])
            P = strut_section(k)
            M.grid(S(P.reshape(-1, 3)).reshape(P.shape), "bulkhead", [1, 0, 0])
            _spider(M, S, x[k], rings[k], (yc, zc), res.spider, "bulkhead", [1, 0, 0])

    pts, faces, part = M.build()
    tri = [i for i, f in enumerate(faces) if len(f) == 3]
    quad = [i for i, f in enumerate(faces) if len(f) == 4]
    order = quad + tri  # global face numbering: the quad block, then the triangles
    cells = [("quad", np.array([faces[i] for i in quad], dtype=np.int64))]
    if tri:
        cells.append(("tri", np.array([faces[i] for i in tri], dtype=np.int64)))
    part_o = np.array([part[i] for i in order])
    thick = np.array([THICKNESS[q] for q in part_o])
    sets = {name: np.flatnonzero(part_o == name) for name in sorted(set(part_o))}
    sets["WETTED"] = np.flatnonzero(np.isin(part_o, WETTED_PARTS))
    mesh = TargetMesh(points=pts, cells=cells, thickness=thick, density=STEEL_DENSITY)
    cen = mesh.face_centres
    sets["port"] = np.flatnonzero(cen[:, 1] > 0)
    sets["starboard"] = np.flatnonzero(cen[:, 1] < 0)
    return TargetMesh(points=pts, cells=cells, thickness=thick, density=STEEL_DENSITY, cell_sets=sets)


def _spider(M: _Mesh, S, x: float, ring: np.ndarray, centre, scales, part: str, outward) -> None:
    """Transverse plate over a hull ring at x: rings of quads scaled toward the hub,
    triangles at the hub."""
    c = np.asarray(centre, dtype=float)
    loops = [ring] + [c + s * (ring - c) for s in scales]
    n = len(ring)
    ids = [[M.node(S(np.array([[x, y, z]]))[0]) for y, z in lp] for lp in loops]
    hub = M.node(S(np.array([[x, *c]]))[0])
    for a, b in zip(ids[:-1], ids[1:]):
        for j in range(n):
            M.face((a[j], a[(j + 1) % n], b[(j + 1) % n], b[j]), part, outward)
    for j in range(n):
        M.face((ids[-1][j], ids[-1][(j + 1) % n], hub), part, outward)


def write_inp(mesh: TargetMesh, path: Path, *, header: str = "") -> None:
    """Write the mesh as a CalculiX/Abaqus shell deck without steps: nodes, S4/S3
    elements, one ELSET per cell set, *SHELL SECTION per part, steel.  This is what
    :func:`swath_fe.loadcases.read_target_mesh` reads back (thickness per set)."""
    from swath_fe.files import write_text_atomic

    L = ["*HEADING", header or "swath-fe whole-ship FE model", "** units: m; normals of set WETTED point into the water",
         "*NODE, NSET=NALL"]
    L += [f"{i + 1}, " + ", ".join(FLOAT.format(v) for v in p) for i, p in enumerate(mesh.points)]
    eid = 1
    for t, conn in mesh.cells:
        L.append(f"*ELEMENT, TYPE={'S4' if t == 'quad' else 'S3'}, ELSET=E_{t.upper()}")
        for row in conn:
            L.append(f"{eid}, " + ", ".join(str(int(n) + 1) for n in row))
            eid += 1
    parts = [k for k in mesh.cell_sets if k in THICKNESS]
    for name, idx in mesh.cell_sets.items():
        L.append(f"*ELSET, ELSET={name.upper()}")
        ids = [str(int(i) + 1) for i in np.sort(idx)]
        L += [", ".join(ids[k:k + 16]) for k in range(0, len(ids), 16)]
    L += ["*MATERIAL, NAME=STEEL", "*ELASTIC", "2.1e11, 0.3", "*DENSITY", f"{STEEL_DENSITY:g}"]
    for name in parts:
        L += [f"*SHELL SECTION, ELSET={name.upper()}, MATERIAL=STEEL", f"{THICKNESS[name]:g}"]
    write_text_atomic(path, "\n".join(L) + "\n")


def params_from_config(config: Path) -> SwathParams:
    """The config's [generator] table as SwathParams (unknown keys are an error)."""
    data = tomllib.loads(Path(config).read_text())
    gen = dict(data.get("generator", {}))
    known = {f.name for f in fields(SwathParams)}
    unknown = sorted(set(gen) - known)
    if unknown:
        raise ValueError(f"{config}: [generator] keys {unknown} are not SwathParams fields")
    return SwathParams(**gen)


def quality(mesh: TargetMesh) -> dict:
    """Size and shape figures: counts, quad share, aspect ratio, warp, components."""
    from swath_fe_plugins.fe_decks import connected_components

    pts = mesh.points
    q = [c for t, c in mesh.cells if t == "quad"]
    q = q[0] if q else np.zeros((0, 4), dtype=int)
    X = pts[q]
    edges = np.linalg.norm(np.roll(X, -1, axis=1) - X, axis=2)
    aspect = edges.max(axis=1) / edges.min(axis=1)
    n = np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1])
    n /= np.linalg.norm(n, axis=1)[:, None]
    warp = np.abs(np.einsum("ij,ij->i", X[:, 1] - X[:, 0], n)) / np.linalg.norm(X[:, 2] - X[:, 0], axis=1)
    return {"nodes": mesh.n_nodes, "elements": mesh.n_faces, "quads": int(len(q)),
            "quad_share": len(q) / mesh.n_faces, "components": len(connected_components(mesh)),
            "aspect_max": float(aspect.max()), "aspect_p95": float(np.percentile(aspect, 95)),
            "warp_max": float(warp.max()), "wetted_faces": int(mesh.cell_sets["WETTED"].size)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", type=Path, default=ROOT / "examples" / "swath4.toml")
    ap.add_argument("--out", type=Path, default=None, help="default: <config stem>_fe.inp next to the config")
    args = ap.parse_args(argv)
    p = params_from_config(args.config)
    mesh = build_fe_model(p)
    out = args.out or args.config.with_name(f"{args.config.stem}_fe.inp")
    write_inp(mesh, out, header=f"swath-fe whole-ship FE model of {args.config.name} (examples/build_fe_model.py)")
    qa = quality(mesh)
    print(f"{out}: {qa['nodes']} nodes, {qa['elements']} elements ({100 * qa['quad_share']:.1f} % quads), "
          f"{qa['components']} connected component(s), {qa['wetted_faces']} wetted faces; quad aspect max "
          f"{qa['aspect_max']:.2f} (95 % below {qa['aspect_p95']:.2f}), warp max {qa['warp_max']:.3f}; "
          f"{out.stat().st_size / 1e6:.2f} MB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
