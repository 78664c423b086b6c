"""Hull geometry: from a CAD triangle mesh to strip-theory stations and hydrostatics.

This is the first stage of the pipeline.  A :class:`Hull` wraps a triangle mesh
placed in the project axes (``theory.md`` section 1: x forward, y to port, z up,
origin on the centreplane at the calm waterline, SI units) and offers

* :meth:`Hull.stations` / :meth:`Hull.section_at`: transverse cuts ``x = const``
  turned into :class:`Station` records -- the wetted contour of each body (the
  input of :class:`swath_fe.hydro.Section`) and the sectional properties the
  strip model needs;
* :meth:`Hull.hydrostatics`: 3D hydrostatics of the mesh clipped at ``z = 0``;
* :meth:`Hull.particulars`: principal dimensions (lengths, beams, draft, hull
  separation, maximum sectional area), the quantities of Table 4 of the report.

Modules (each imports only those listed before it, numpy, trimesh and swath_fe.conventions)::

    ``tolerances``    :data:`TOL` (every tolerance)
    ``slicing``       :func:`slice_mesh` (all planes in one vectorised pass), the
                      waterline clip and the 2D polygon helpers of the cuts
    ``stations``      :class:`Station`, the station assembly from a cut, and
                      :func:`station_section`, the one route from a station to a
                      :class:`swath_fe.hydro.Section`, with the girth panel rule
    ``hydrostatics``  :class:`Hydrostatics`, :class:`Particulars` and the
                      integrals over the wetted mesh
    ``hull``          :class:`Hull`: loading, checks, stations, hydrostatics
    ``placement``     :func:`check_placement` (unit, monohull, draft plausibility)
    ``beams``         :func:`overall_beam` (B_m) and :func:`demihull_max_beam`
    ``meshing``       mesh builders for parametric hulls (not re-exported)

This ``__init__`` only re-exports the public names.

Public API
----------
``Hull.from_file(path, *, units, scale, translate, draft, twin, symmetry_tol)``,
``Hull.from_mesh(vertices, faces, ...)``, ``hull.stations(n, *, x, n_panels,
panel_size) -> tuple[Station]``, ``hull.section_at(x)``,
``hull.hydrostatics(*, z_g, kg, rho) -> Hydrostatics``,
``hull.particulars(*, n) -> Particulars``, ``slice_mesh(...)`` (low level),
``TOL`` (every tolerance), ``station_section(station, *,
n_panels, panel_size, ...)``, ``station_sections(stations, n_panels, *,
reference)`` (the strip panel rule), ``topology(section)``,
``check_placement(hull, ...)``.  Mesh-building helpers for parametric hulls are in
:mod:`swath_fe.geometry.meshing`.

Orientation conventions used throughout
---------------------------------------
* Mesh faces are wound counter-clockwise seen from outside (outward normals).
  A mesh that is inside-out as a whole is flipped with a logged warning; a mesh
  with inconsistent winding is rejected.
* A slice loop in the (y, z) plane runs counter-clockwise around material
  (positive shoelace area) -- holes run clockwise.
* A wetted contour is the part of a loop with ``z <= 0``: either a closed
  polygon entirely below the waterline (first point not repeated) or an open
  polyline whose two ends lie exactly on ``z = 0``; it keeps the loop's
  orientation, so a surface-piercing strut contour runs down one face, around
  the hull and up the other face.
"""

from __future__ import annotations

from .beams import demihull_max_beam, overall_beam
from .hull import Hull
from .hydrostatics import Hydrostatics, Particulars
from .placement import PLAUSIBLE_LENGTH, check_placement
from .slicing import slice_mesh
from .stations import (
    KIND_DRY,
    KIND_PIERCING,
    KIND_SUBMERGED,
    MIN_STATION_PANELS,
    STATION_LEVEL_MULTIPLE,
    STATION_MIN_EDGE_MULTIPLES,
    Station,
    contour_girth,
    girth_panel_count,
    station_section,
    station_sections,
    topology,
)
from .tolerances import TOL, Tolerances

__all__ = [
    "TOL",
    "Tolerances",
    "Hull",
    "Station",
    "Hydrostatics",
    "Particulars",
    "slice_mesh",
    "check_placement",
    "PLAUSIBLE_LENGTH",
    "KIND_PIERCING",
    "KIND_SUBMERGED",
    "KIND_DRY",
    "MIN_STATION_PANELS",
    "STATION_LEVEL_MULTIPLE",
    "STATION_MIN_EDGE_MULTIPLES",
    "contour_girth",
    "girth_panel_count",
    "station_section",
    "station_sections",
    "topology",
    "overall_beam",
    "demihull_max_beam",
]
