"""Parametric SWATH and catamaran hull generator (the example ships' geometry).

The shapes, the Table-4 fit and every assumption are documented in
``examples/generate_swath.py`` (which writes the example STL files and
configs) and ``examples/README_examples.md``.  Design spirals
(:mod:`swath_fe.sweep`) vary the parameters of :class:`SwathParams`.

Meshes are in waterline axes (origin at mid-length on the centreplane, calm
waterline z = 0); :func:`to_cad` moves them to CAD placement.

May import numpy, trimesh and :mod:`swath_fe.geometry.meshing` only.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import brentq, fsolve
from scipy.special import gamma

from .geometry.meshing import MeshBuilder

FT = 0.3048
LONG_TON = 1016.047
RHO = 1025.0
G = 9.81

#: Table 4 of DTNSRDC 77-0061 as printed (ft, ft^2, long tons, s).
TABLE4 = {
    "swath_cva": dict(
        name="SWATH CVA", model="5266", scale_ratio=50, length_overall=850, length_waterline=751,
        draft=69.5, demihull_beam_waterline=30.42, demihull_beam_max=70.0, hull_separation=279.0,
        displacement=101000, waterplane_area=23660, demihull_projected_side_area=53250,
        demihull_max_sectional_area=3020, neutral_axis_height=68.2, vcg_above_waterline=8.5,
        gm_transverse=92.0, heave_period=19.8,
    ),
    "swath1": dict(
        name="SWATH 1", model="Modcat 1", scale_ratio=40.96, length_overall=520, length_waterline=440,
        draft=40.0, demihull_beam_waterline=17.06, demihull_beam_max=30.72, hull_separation=87.5,
        displacement=22600, waterplane_area=13700, demihull_projected_side_area=19050,
        demihull_max_sectional_area=877, neutral_axis_height=33.0, vcg_above_waterline=0.0,
        gm_transverse=87.55, heave_period=10.0,
    ),
    "swath4": dict(
        name="SWATH 4", model="5287", scale_ratio=20.4, length_overall=287.6, length_waterline=226.7,
        draft=28.0, demihull_beam_waterline=8.0, demihull_beam_max=18.0, hull_separation=75.0,
        displacement=3960, waterplane_area=2700, demihull_projected_side_area=6760,
        demihull_max_sectional_area=332, neutral_axis_height=21.0, vcg_above_waterline=3.2,
        gm_transverse=8.0, heave_period=10.25,
    ),
}

#: Fixed tail beam exponent k per ship, and starting guesses for
#: (L_n / L, L_t / L, e_z).  The nose length L_n, tail length L_t and tail
#: end depth fraction e_z are solved so that the displacement, the demihull
#: projected side area and the trim (LCB on the LCF) match (see
#: :func:`fit_swath`).
SHAPE = {
    "swath_cva": dict(k=3.0, guess=(0.29, 0.16, 0.3)),
    "swath1": dict(k=3.0, guess=(0.14, 0.08, 0.36)),
    "swath4": dict(k=1.0, guess=(0.35, 0.24, 0.13)),
}

STRUT_END = 0.05  # blunt strut end thickness / b0
DECK_DEPTH = 0.6  # deck box depth / neutral-axis height
ACCEPT = 0.03  # Table-4 match tolerance (relative)
MIN_RING = 2e-3  # smallest ring semi-axis kept next to a tip / (B_m / 2)


def table4_si(key: str) -> dict:
    """Table 4 values of one ship in SI units (m, m^2, kg, s)."""
    t = TABLE4[key]
    out = {"name": t["name"], "model": t["model"], "scale_ratio": float(t["scale_ratio"])}
    for k in ("length_overall", "length_waterline", "draft", "demihull_beam_waterline", "demihull_beam_max",
              "hull_separation", "neutral_axis_height", "vcg_above_waterline", "gm_transverse"):
        out[k] = t[k] * FT
    for k in ("waterplane_area", "demihull_projected_side_area", "demihull_max_sectional_area"):
        out[k] = t[k] * FT**2
    out["displacement"] = t["displacement"] * LONG_TON
    out["heave_period"] = float(t["heave_period"])
    return out


@dataclass(frozen=True)
class SwathParams:
    """Shape parameters of a parametric SWATH, SI units (see the module docstring)."""

    length: float
    hull_beam: float
    hull_depth: float
    draft: float
    separation: float
    nose_length: float
    tail_length: float
    tail_beam_exp: float
    tail_end_depth: float
    strut_length: float
    strut_beam: float
    strut_q: float
    strut_end: float
    deck_bottom: float
    deck_top: float
    deck_overhang: float
    # resolution
    n_arc: int = 72
    n_top: int = 7
    n_strut_stations: int = 100
    n_aft_stations: int = 32
    n_fwd_stations: int = 26

    # -- shape functions, x measured from mid-length (m)
    def radii(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Ellipse semi-axes (a_y, a_z) of the main hull at x, m."""
        x = np.asarray(x, dtype=float)
        L = self.length
        ry = np.ones_like(x)
        rz = np.ones_like(x)
        sn = (x - (L / 2 - self.nose_length)) / self.nose_length
        m = sn > 0
        ry[m] = np.sqrt(np.clip(1 - sn[m] ** 2, 0, 1))
        ry[sn >= 1 - 1e-9] = 0.0  # exact tip: the ring collapses to one point
        rz[m] = ry[m]
        st = ((-L / 2 + self.tail_length) - x) / self.tail_length
        m = st > 0
        stm = np.clip(st[m], 0, 1)
        rz[m] = 1 - (1 - self.tail_end_depth) * stm**2
        ry[m] = np.clip(1 - stm**2, 0, 1) ** self.tail_beam_exp
        ry[st >= 1 - 1e-9] = 0.0  # exact tail end: a point or a knife edge
        rz[st >= 1 - 1e-9] = self.tail_end_depth
        return 0.5 * self.hull_beam * ry, 0.5 * self.hull_depth * rz

    def strut_thickness(self, x: np.ndarray) -> np.ndarray:
        """Strut thickness t(x), m (0 outside the strut)."""
        s = np.asarray(x, dtype=float) / (0.5 * self.strut_length)
        inside = np.abs(s) <= 1 + 1e-12
        body = self.strut_end + (1 - self.strut_end) * np.clip(1 - s**2, 0, 1) ** self.strut_q
        return np.where(inside, self.strut_beam * body, 0.0)

    @property
    def zc(self) -> float:
        return -self.draft + 0.5 * self.hull_depth


def _half_seg(w: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Integral of sqrt(1 - u^2/a^2) du over [-w, w]."""
    r = np.clip(w / np.maximum(a, 1e-300), 0, 1)
    return a * (r * np.sqrt(1 - r * r) + np.arcsin(r))


def exact_properties(p: SwathParams, n: int = 20001) -> dict:
    """Demihull volume, side area, max section area, waterplane, LCB and LCF of the exact shape.

    The LCB and LCF are in m from mid-length (x forward); the strut is
    symmetric about mid-length, so the LCF is 0 up to quadrature error.
    """
    x = np.linspace(-p.length / 2, p.length / 2, n)
    ay, az = p.radii(x)
    t = p.strut_thickness(x)
    zc = p.zc
    strut = t > 0
    area = np.pi * ay * az + np.where(strut, t * (-zc) - az * _half_seg(t / 2, ay), 0.0)
    height = np.where(strut, az - zc, 2 * az)
    vol = float(np.trapezoid(area, x))
    awp = float(np.trapezoid(t, x))
    return dict(
        volume=vol,
        side=float(np.trapezoid(height, x)),
        amax=float(area.max()),
        awp=awp,
        lcb=float(np.trapezoid(area * x, x)) / vol,
        lcf=float(np.trapezoid(t * x, x)) / awp,
        fit_ok=bool(np.all(t[strut] / 2 < 0.95 * ay[strut])),
    )


def fit_swath(key: str) -> SwathParams:
    """Solve the free shape parameters of a Table-4 SWATH (see the module docstring)."""
    ref = table4_si(key)
    shape = SHAPE[key]
    L, Ls, T = ref["length_overall"], ref["length_waterline"], ref["draft"]
    b0, Bm = ref["demihull_beam_waterline"], ref["demihull_beam_max"]
    vol = ref["displacement"] / RHO / 2
    awp = ref["waterplane_area"] / 2
    side = ref["demihull_projected_side_area"]
    amax = ref["demihull_max_sectional_area"]
    e = STRUT_END

    def cq(q: float) -> float:  # integral of (1 - s^2)^q over [0, 1]
        return math.sqrt(math.pi) * gamma(q + 1) / (2 * gamma(q + 1.5))

    q = brentq(lambda q: Ls * b0 * (e + (1 - e) * cq(q)) - awp, 1e-4, 50.0)
    depth = brentq(
        lambda D: np.pi * Bm * D / 4 + b0 * (T - D / 2) - D / 2 * float(_half_seg(np.array(b0 / 2), np.array(Bm / 2))) - amax,
        1e-3 * T, T,
    )
    h = ref["neutral_axis_height"]

    def make(ln: float, lt: float, ez: float) -> SwathParams:
        return SwathParams(
            length=L, hull_beam=Bm, hull_depth=depth, draft=T, separation=ref["hull_separation"],
            nose_length=ln, tail_length=lt, tail_beam_exp=shape["k"], tail_end_depth=ez,
            strut_length=Ls, strut_beam=b0, strut_q=q, strut_end=e,
            deck_bottom=h * (1 - DECK_DEPTH / 2), deck_top=h * (1 + DECK_DEPTH / 2), deck_overhang=b0 / 4,
        )

    def res(u: np.ndarray) -> list[float]:
        pr = exact_properties(make(*u))
        # trim: the centre of buoyancy over the centre of flotation (a ship
        # with LCG = LCB then floats level, and heave-pitch coupling by the
        # hydrostatics vanishes)
        return [pr["volume"] / vol - 1, pr["side"] / side - 1, (pr["lcb"] - pr["lcf"]) / L]

    g = np.array(shape["guess"]) * np.array([L, L, 1.0])
    sol, _, ier, msg = fsolve(res, g, full_output=True, xtol=1e-12)
    if ier != 1 or max(abs(r) for r in res(sol)) > 1e-6:
        raise RuntimeError(f"{key}: shape fit did not converge ({msg}); residuals {res(sol)}")
    if not (0 < sol[0] < L and 0 < sol[1] < L and sol[0] + sol[1] < L and 0 <= sol[2] < 1):
        raise RuntimeError(f"{key}: shape fit gave an impossible hull (L_n, L_t, e_z) = {tuple(sol)}; change SHAPE")
    p = make(float(sol[0]), float(sol[1]), float(sol[2]))
    if not exact_properties(p)["fit_ok"]:
        raise RuntimeError(f"{key}: strut wider than the hull somewhere; change SHAPE")
    return p


# --------------------------------------------------------------------------
# SWATH mesh
# --------------------------------------------------------------------------
def _arc_phis(alpha: float, n_arc: int) -> np.ndarray:
    """Ellipse parametric angles of the outline arc from the inner to the outer junction.

    Pieces [pi/2 + alpha, pi], [pi, 3pi/2], [3pi/2, 2pi], [2pi, 5pi/2 - alpha] so
    that the extreme points (max beam, keel) are vertices and the list is
    mirror-symmetric about the hull centreline.
    """
    c2 = n_arc // 4
    c1 = max((n_arc - 2 * c2) // 2, 2)
    a = np.linspace(np.pi / 2 + alpha, np.pi, c1 + 1)
    b = np.linspace(np.pi, 1.5 * np.pi, c2 + 1)[1:]
    c = 3 * np.pi - b[::-1][1:]
    c = np.concatenate([c, [2 * np.pi]])
    d = 3 * np.pi - a[::-1][1:]
    return np.concatenate([a, b, c, d])


def _top_phis(alpha: float, n_top: int) -> np.ndarray:
    """Angles strictly between the outer and inner junction over the top (increasing)."""
    return np.linspace(2.5 * np.pi - alpha, 2.5 * np.pi + alpha, n_top + 2)[1:-1]


def _ellipse(yc: float, zc: float, ay: float, az: float, phi: np.ndarray) -> np.ndarray:
    return np.column_stack([yc + ay * np.cos(phi), zc + az * np.sin(phi)])


def _mirror_close(half: np.ndarray) -> np.ndarray:
    """Full CCW ring from its port half running from the bottom to the top centre point."""
    mir = half[::-1].copy()
    mir[:, 0] *= -1
    return np.vstack([half, mir[1:-1]])


def _mirror_ring(ring: np.ndarray) -> np.ndarray:
    """Starboard copy of a port ring, kept counter-clockwise."""
    m = ring[::-1].copy()
    m[:, 0] *= -1
    return m


def build_swath(p: SwathParams) -> tuple[np.ndarray, np.ndarray]:
    """Closed surface of a parametric SWATH, x from mid-length, z from the waterline.

    Returns
    -------
    vertices : (nv, 3) float, m
    faces : (nf, 3) int, outward winding
    """
    L = p.length
    yc = 0.5 * p.separation
    zc = p.zc
    xa, xf = -0.5 * p.strut_length, 0.5 * p.strut_length
    zd0, zd1 = p.deck_bottom, p.deck_top
    yd = yc + 0.5 * p.strut_beam + p.deck_overhang

    # Region B: strut + deck, stations clustered at the blunt strut ends.
    u = np.linspace(0.0, 1.0, p.n_strut_stations + 1)
    xb = -np.cos(np.pi * u) * 0.5 * p.strut_length
    xb[0], xb[-1] = xa, xf
    ayb, azb = p.radii(xb)
    tb = p.strut_thickness(xb)
    alpha = np.arcsin(tb / (2 * ayb))

    def port_half(k: int, *, transition: bool) -> np.ndarray:
        t, ay, az, al = tb[k], ayb[k], azb[k], alpha[k]
        yi, yo = yc - t / 2, yc + t / 2
        arc = _ellipse(yc, zc, ay, az, _arc_phis(al, p.n_arc))
        zj_i, zj_o = arc[0, 1], arc[-1, 1]
        if transition:
            # the planar end face: the leg ends on the top arc of the ellipse
            mid = _ellipse(yc, zc, ay, az, _top_phis(al, p.n_top))[::-1]
            arc = np.vstack([arc[:1], mid, arc[-1:]])
        pts = [
            [0.0, zd0], [yi / 2, zd0],
            [yi, zd0], [yi, zd0 / 2], [yi, 0.0], [yi, zj_i / 2],
            *arc.tolist(),
            [yo, zj_o / 2], [yo, 0.0], [yo, zd0 / 2], [yo, zd0],
            [yd, zd0], [yd, 0.5 * (zd0 + zd1)], [yd, zd1], [yd / 2, zd1], [0.0, zd1],
        ]
        return np.asarray(pts, dtype=float)

    mb = MeshBuilder(merge_tol=1e-9 * L)
    rings_b = [_mirror_close(port_half(k, transition=False)) for k in range(xb.size)]
    mb.loft(xb, rings_b)
    mb.cap(xa, _mirror_close(port_half(0, transition=True)), outward=-1)
    mb.cap(xf, _mirror_close(port_half(xb.size - 1, transition=True)), outward=+1)

    # Regions A: hull only, aft (tail) and forward (nose, clustered at the tip
    # where the ellipsoid's radius varies like a square root).
    ua = np.linspace(0.0, 1.0, p.n_aft_stations + 1)
    # uniform towards the tail: its radii vanish like powers of the distance to
    # the tip, and clustering would make nearly coincident rings there
    xaft = -L / 2 + (xa + L / 2) * ua
    xaft[0], xaft[-1] = -L / 2, xa
    uf = np.linspace(0.0, 1.0, p.n_fwd_stations + 1)
    xfwd = xf + (L / 2 - xf) * np.sin(0.5 * np.pi * uf)
    xfwd[0], xfwd[-1] = xf, L / 2
    for xs, al in ((xaft, alpha[0]), (xfwd, alpha[-1])):
        phis = np.concatenate([_arc_phis(al, p.n_arc), _top_phis(al, p.n_top)])
        ay, az = p.radii(xs)
        if xs is xaft:
            ay[-1], az[-1] = ayb[0], azb[0]
        else:
            ay[0], az[0] = ayb[-1], azb[-1]
        is_aft = xs is xaft
        # Rings that are nearly a point or a line (but not exactly) next to a
        # tip would leave vertices closer than the STL's float32 resolution;
        # skip them and close the hull directly onto the exact tip ring.
        tip = np.zeros(xs.size, dtype=bool)
        tip[0 if is_aft else -1] = True
        keep = tip | (np.minimum(ay, az) > MIN_RING * 0.5 * p.hull_beam)
        xs, ay, az = xs[keep], ay[keep], az[keep]
        port = [_ellipse(yc, zc, ay[i], az[i], phis) for i in range(xs.size)]
        mb.loft(xs, port)
        mb.loft(xs, [_mirror_ring(r) for r in port])
    v, f = mb.build()
    return v, f


# --------------------------------------------------------------------------
# Catamaran mesh
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class CatamaranParams:
    """Wigley catamaran (see the module docstring), SI units."""

    length: float = 60.0
    beam: float = 8.0
    draft: float = 3.0
    separation: float = 24.0
    freeboard: float = 4.0
    n_side: int = 24
    n_stations: int = 120


def build_catamaran(p: CatamaranParams) -> tuple[np.ndarray, np.ndarray]:
    """Two closed Wigley demihulls, x from mid-length, z from the waterline."""
    u = np.linspace(0.0, 1.0, p.n_stations + 1)
    xs = -np.cos(np.pi * u) * 0.5 * p.length
    yc = 0.5 * p.separation
    zs = -p.draft * np.cos(0.5 * np.pi * np.linspace(0, 1, p.n_side + 1))[1:]  # (-T, 0]
    zs[-1] = 0.0
    mb = MeshBuilder(merge_tol=1e-9 * p.length)
    port = []
    for x in xs:
        b = 0.5 * p.beam * max(1 - (2 * x / p.length) ** 2, 0.0)
        hw = b * (1 - (zs / p.draft) ** 2)
        out_side = np.column_stack([yc + hw, zs])
        top_o = [[yc + b, 0.5 * p.freeboard], [yc + b, p.freeboard]]
        top_i = [[yc - b, p.freeboard], [yc - b, 0.5 * p.freeboard]]
        in_side = np.column_stack([yc - hw, zs])[::-1]
        ring = np.vstack([[[yc, -p.draft]], out_side, top_o, [[yc, p.freeboard]], top_i, in_side])
        port.append(ring)
    mb.loft(xs, port)
    mb.loft(xs, [_mirror_ring(r) for r in port])
    return mb.build()


# --------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------
def to_cad(v: np.ndarray, length: float, draft: float) -> np.ndarray:
    """Move a mesh from waterline axes to CAD placement (x from the aft end, keel at z = 0)."""
    out = v.copy()
    out[:, 0] += length / 2
    out[:, 2] += draft
    return out


