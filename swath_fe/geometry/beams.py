"""The hull's beams: B_m, the maximum overall beam, and the largest demihull beam.

B_m is the maximum OVERALL beam (theory.md section 6: hull separation, centreline to
centreline, plus one demihull's maximum beam; a monohull's beam): the report's
abscissa lambda / B_m and the scale of the strip model's frequency grid.  The
demihull beam is the breadth of one demihull's section.

Both are measured on the wetted stations (:class:`~swath_fe.geometry.Station`: the
strip model's sections, a twin's station holding its port demihull, mirrored in
y = 0).  :func:`overall_beam` also measures a :class:`~swath_fe.geometry.Hull`'s
wetted mesh, for the 3D backend: the stations sample x at strip centres, so their
beam can fall short of the mesh's (examples/catamaran.toml: 31.9948 m on the
stations, 32.0 m on the mesh; SWATH 4, SWATH 1 and the CVA hull: equal to the last
bit).

Imports numpy only.
"""

from __future__ import annotations

import numpy as np


def overall_beam(stations=None, *, hull=None) -> float:
    """B_m, the maximum overall beam, m: of the wetted ``stations``, or of ``hull``'s wetted mesh.

    Parameters
    ----------
    stations : sequence of Station
        Each with ``contours`` ((k, 2) y, z polylines, m) and ``mirror`` (a twin
        hull's port demihull, mirrored in y = 0): per station the breadth of all
        its contours together, ``2 max y`` if mirrored, else ``max y - min y``;
        the largest over the stations.
    hull : Hull, keyword only
        Instead of ``stations``: ``max y - min y`` of the wetted triangles.

    Returns
    -------
    float, m
    """
    if (stations is None) == (hull is None):
        raise TypeError("overall_beam takes the stations or hull=, exactly one of them")
    if hull is not None:
        t = hull.wetted_triangles
        return float(np.ptp(t[:, :, 1]))
    best = 0.0
    for st in stations:
        pts = np.vstack([np.asarray(c, dtype=float) for c in st.contours])
        best = max(best, 2 * float(pts[:, 0].max()) if st.mirror else float(np.ptp(pts[:, 0])))
    return best


def demihull_max_beam(stations) -> float:
    """The largest breadth of one demihull section over the stations, m
    (``max y - min y`` of each contour)."""
    best = 0.0
    for st in stations:
        for c in st.contours:
            c = np.asarray(c)
            best = max(best, float(np.ptp(c[:, 0])))
    return best
