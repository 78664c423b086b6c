"""Geometric tolerances.

Holds :class:`Tolerances` and its one instance :data:`TOL`: every tolerance of
the geometry package, in one place.  (The length units a hull file may be
given in are :data:`swath_fe.conventions.LENGTH_UNITS`.)

May import: the standard library only (it is the ground floor of
:mod:`swath_fe.geometry`).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TOL", "Tolerances"]


@dataclass(frozen=True)
class Tolerances:
    """Every geometric tolerance of the geometry package, in one place.

    Relative tolerances are multiplied by the size of the model (the largest
    extent of its bounding box, m) unless stated otherwise.

    Attributes
    ----------
    point_rel : float
        Two points closer than this are the same point; a coordinate this close
        to ``z = 0`` is snapped onto the waterline; a vertex this close to
        ``y = 0`` counts as lying on the centreplane.
    collinear : float
        A vertex whose two adjacent edges have ``|sin(angle)|`` below this, and
        which continues straight on, is removed from a contour (dimensionless).
    degenerate_area_rel : float
        A wetted piece whose area is below this fraction of the largest demihull
        sectional area of the hull is degenerate (nose and tail tips): it is
        dropped from the hydrodynamic section with a logged note.
    symmetry_rel : float
        Default twin-hull symmetry tolerance, as a fraction of the hull's
        overall length (m per m).
    n_check_stations : int
        Stations used at load time for the symmetry check and for the reference
        sectional area.
    """

    point_rel: float = 1e-9
    collinear: float = 1e-9
    degenerate_area_rel: float = 1e-3
    symmetry_rel: float = 2e-4
    n_check_stations: int = 41


TOL = Tolerances()
