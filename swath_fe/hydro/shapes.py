"""Canonical section contours: reference cases for tests, benchmarks and examples.

Each function returns the ordered (y, z) vertices of one body's wetted
contour, ready for :class:`swath_fe.hydro.Section`.

May import numpy only.
"""

from __future__ import annotations

import numpy as np


def half_circle(radius: float = 1.0, *, n: int = 721) -> np.ndarray:
    """Half-immersed circle (axis on the waterline), straddling y = 0.

    Returns
    -------
    (n, 2) float, m: from (-radius, 0) under the keel to (radius, 0).
    """
    th = np.linspace(0.0, np.pi, n)
    return np.column_stack([-radius * np.cos(th), -radius * np.sin(th)])


def circle(radius: float = 1.0, depth: float = 2.0, *, y0: float = 0.0, n: int = 720) -> np.ndarray:
    """Fully submerged circle with its centre at (y0, -depth) (closed polygon).

    Returns
    -------
    (n, 2) float, m
    """
    if depth <= radius:
        raise ValueError(f"circle: depth {depth!r} m must exceed the radius {radius!r} m to be submerged")
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([y0 + radius * np.cos(th), -depth + radius * np.sin(th)])


def rectangle(beam: float, draft: float, *, y0: float = 0.0) -> np.ndarray:
    """Surface-piercing rectangle of the given beam and draft centred at y0.

    Returns
    -------
    (4, 2) float, m
    """
    h = 0.5 * beam
    return np.array([[y0 - h, 0.0], [y0 - h, -draft], [y0 + h, -draft], [y0 + h, 0.0]])


def circle_strut(
    radius: float = 1.0,
    depth: float = 2.0,
    y0: float = 4.0,
    strut_thickness: float = 0.6,
    *,
    n_arc: int = 361,
) -> np.ndarray:
    """One SWATH demihull section: a circular main hull with a vertical strut.

    The main hull is a circle of ``radius`` with its axis at (y0, -depth); a
    strut of ``strut_thickness`` rises from the hull top to the waterline.
    With the defaults this is the benchmark twin section of the project
    (mirror it with ``Section(..., mirror=True)``): hulls of radius 1 m,
    axis 2 m deep, centres at y = +/-4 m, 0.6 m struts.

    Returns
    -------
    (n, 2) float, m: down the inner strut face, around the hull, up the outer face.
    """
    t = 0.5 * strut_thickness
    if not (0 < t < radius):
        raise ValueError(f"circle_strut: strut thickness {strut_thickness!r} m must be in (0, 2 radius)")
    if depth <= radius:
        raise ValueError(f"circle_strut: depth {depth!r} m must exceed the radius {radius!r} m")
    # Junction angle of the strut faces with the circle, from the top.
    a = np.arcsin(t / radius)
    th = np.linspace(np.pi / 2 + a, np.pi / 2 - a + 2 * np.pi, n_arc)  # inner junction, under, outer
    arc = np.column_stack([y0 + radius * np.cos(th), -depth + radius * np.sin(th)])
    top = np.array([[y0 - t, 0.0]])
    end = np.array([[y0 + t, 0.0]])
    return np.vstack([top, arc, end])
