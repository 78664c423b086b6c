"""Canonical analytic hull meshes for the geometry tests, with their closed-form properties.

Every mesh is built from exact vertex positions on the analytic surface (the
circle is an inscribed polygon of ``n_arc`` sides), so computed properties
differ from the closed forms only by the faceting error, of relative order
(2 pi / n_arc)^2 / 6.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from swath_fe.geometry.meshing import MeshBuilder


def _mirror_ring(ring: np.ndarray) -> np.ndarray:
    m = ring[::-1].copy()
    m[:, 0] *= -1
    return m


@dataclass(frozen=True)
class PrismaticTwin:
    """Prismatic twin hull: per side a circular cylinder plus a rectangular strut.

    Demihull centred at y = +-yc; cylinder of radius R centred at z = zc (fully
    submerged: zc + R < 0); strut of width w (< 2R) from the cylinder centre up
    to z = top > 0; length L centred on x = x0.  All in m.
    """

    length: float = 40.0
    yc: float = 8.0
    zc: float = -5.0
    radius: float = 2.0
    width: float = 1.2
    top: float = 3.0
    x0: float = 0.0
    n_arc: int = 720

    # ---- closed forms, per demihull unless said otherwise
    @property
    def _s(self) -> float:
        """Integral of sqrt(R^2 - u^2) over |u| < w/2 (the circle cap under the strut)."""
        a, R = self.width / 2, self.radius
        return a * math.sqrt(R * R - a * a) + R * R * math.asin(a / R)

    @property
    def demihull_area(self) -> float:
        return math.pi * self.radius**2 + self.width * (-self.zc) - self._s

    @property
    def demihull_sz(self) -> float:
        """First moment int z dA of one demihull's wetted section, m^3."""
        R, w, zc = self.radius, self.width, self.zc
        circle = math.pi * R * R * zc
        strut = -0.5 * (zc * zc * w + 2 * zc * self._s + R * R * w - w**3 / 12)
        return circle + strut

    @property
    def area(self) -> float:
        return 2 * self.demihull_area

    @property
    def z_centroid(self) -> float:
        return self.demihull_sz / self.demihull_area

    @property
    def waterline_breadth(self) -> float:
        return 2 * self.width

    @property
    def waterline_inertia(self) -> float:
        a, b = self.yc - self.width / 2, self.yc + self.width / 2
        return 2 * (b**3 - a**3) / 3

    @property
    def volume(self) -> float:
        return self.area * self.length

    @property
    def waterplane_area(self) -> float:
        return self.waterline_breadth * self.length

    @property
    def i_t(self) -> float:
        return self.waterline_inertia * self.length

    @property
    def i_l(self) -> float:
        return self.waterline_breadth * self.length**3 / 12

    @property
    def wetted_surface(self) -> float:
        R, w, zc = self.radius, self.width, self.zc
        a = math.asin(w / (2 * R))
        arc = 2 * R * (math.pi - a)
        walls = 2 * (-zc - math.sqrt(R * R - w * w / 4))
        return 2 * (self.length * (arc + walls) + 2 * self.demihull_area)

    @property
    def side_area_demihull(self) -> float:
        return self.length * (self.radius - self.zc)

    # ---- mesh
    def port_ring(self) -> np.ndarray:
        """(n, 2) CCW outline (y, z) of the port demihull."""
        R, w, yc, zc = self.radius, self.width, self.yc, self.zc
        a = math.asin(w / (2 * R))
        # uniform angles with a vertex at the keel and at both beam extremes
        phi = np.linspace(np.pi / 2 + a, 2.5 * np.pi - a, self.n_arc + 1)
        arc = np.column_stack([yc + R * np.cos(phi), zc + R * np.sin(phi)])
        zj = arc[0, 1]
        mid = [0.0] if self.top > 0 else []  # a vertex on the waterline when the strut pierces it
        walls_out = [[yc + w / 2, z] for z in [0.5 * (zj + min(self.top, 0.0)), *mid, self.top]]
        walls_in = [[yc - w / 2, z] for z in [self.top, *mid[::-1], 0.5 * (zj + min(self.top, 0.0))]]
        return np.vstack([arc, walls_out, walls_in])

    def mesh(self) -> tuple[np.ndarray, np.ndarray]:
        """Closed twin mesh: (vertices (nv, 3) float m, faces (nf, 3) int)."""
        x = np.array([self.x0 - self.length / 2, self.x0 + self.length / 2])
        mb = MeshBuilder(merge_tol=1e-9 * self.length)
        for ring in (self.port_ring(), _mirror_ring(self.port_ring())):
            mb.loft(x, [ring, ring])
            mb.cap(x[0], ring, outward=-1)
            mb.cap(x[1], ring, outward=+1)
        return mb.build()


def box_mesh(length: float, beam: float, draft: float, freeboard: float, *, y0: float = 0.0,
             z_extra: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Closed box barge centred on x = 0, y = y0, from z = -draft to z = freeboard."""
    x = np.array([-length / 2, length / 2])
    ring = np.array([[y0 - beam / 2, -draft], [y0 + beam / 2, -draft], [y0 + beam / 2, 0.0],
                     [y0 + beam / 2, freeboard], [y0 - beam / 2, freeboard], [y0 - beam / 2, 0.0]])
    mb = MeshBuilder(merge_tol=1e-9)
    mb.loft(x, [ring, ring])
    mb.cap(x[0], ring, outward=-1)
    mb.cap(x[1], ring, outward=+1)
    return mb.build()


def two_piece_twin(length: float = 30.0) -> tuple[np.ndarray, np.ndarray, dict]:
    """Per side: a surface-piercing box strut and, below it and apart from it, a box hull.

    Returns vertices, faces and the closed-form per-station values.
    """
    x = np.array([-length / 2, length / 2])
    strut = np.array([[5.5, -2.0], [6.5, -2.0], [6.5, 2.0], [5.5, 2.0]])  # 1 m x 2 m below water
    hull = np.array([[4.0, -6.0], [8.0, -6.0], [8.0, -3.0], [4.0, -3.0]])  # 4 m x 3 m, submerged
    mb = MeshBuilder(merge_tol=1e-9)
    for ring in (strut, hull, _mirror_ring(strut), _mirror_ring(hull)):
        mb.loft(x, [ring, ring])
        mb.cap(x[0], ring, outward=-1)
        mb.cap(x[1], ring, outward=+1)
    v, f = mb.build()
    expected = dict(area=2 * (1.0 * 2.0 + 4.0 * 3.0), waterline_breadth=2.0,
                    n_pieces_per_side=2, volume=2 * (2.0 + 12.0) * length)
    return v, f, expected
