"""Strip-theory stations: the Station record, how it is built from a cut, and
the one route from a station to a hydrodynamic section.

Holds

* :class:`Station` and the station kinds :data:`KIND_PIERCING`,
  :data:`KIND_SUBMERGED`, :data:`KIND_DRY`;
* :func:`assemble_station`: one station's record from the wetted pieces of its
  cut (sectional area, centroids, waterline breadth and inertia, the bodies
  given to the solver, degenerate pieces dropped);
* :func:`station_section`: the ONLY place a :class:`swath_fe.hydro.Section` is
  made from a station (``Station.section``, the analysis and the load-case
  mapping all go through it), with the panel count given explicitly;
* the analysis' panel rule, :func:`station_sections`: nested panellings
  with :func:`girth_panel_count` panels (``n_panels`` on the largest girth,
  proportionally fewer, at least :data:`MIN_STATION_PANELS`, on the smaller
  sections) and one panel layout per :func:`topology`.

May import: numpy, :mod:`swath_fe.geometry.slicing` and, lazily inside
:func:`station_section` only, :class:`swath_fe.hydro.Section` (the solver is a
later stage; importing the geometry must not import it).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from functools import cached_property
from typing import Sequence

import numpy as np

from .slicing import polygon_moments

LOG = logging.getLogger(__name__)

__all__ = [
    "KIND_PIERCING",
    "KIND_SUBMERGED",
    "KIND_DRY",
    "MIN_STATION_PANELS",
    "Station",
    "assemble_station",
    "contour_girth",
    "girth_panel_count",
    "STATION_LEVEL_MULTIPLE",
    "STATION_MIN_EDGE_MULTIPLES",
    "station_section",
    "station_sections",
    "topology",
]

KIND_PIERCING = "surface-piercing"
KIND_SUBMERGED = "submerged"
KIND_DRY = "dry"

#: Fewest panels the girth rule gives a section (the small sections at the ends).
MIN_STATION_PANELS = 24


# --------------------------------------------------------------------------
# The station record
# --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Station:
    """One strip of the strip model: a transverse cut of the hull at ``x``.

    Geometric properties are those of the whole wetted section (both demihulls
    of a twin hull, as measured on the mesh); ``contours`` are the bodies passed
    to the 2D solver (for a twin hull only the port demihull, mirrored by the
    solver).

    Attributes
    ----------
    x : float
        Station position, m.
    dx : float
        Strip width, m (0 for a single cut from :meth:`Hull.section_at`).
    kind : {'surface-piercing', 'submerged', 'dry'}
        'surface-piercing' when at least one body crosses the waterline,
        'submerged' when every body is entirely below it, 'dry' when the plane
        misses the wetted hull or every piece was degenerate (see ``note``).
    contours : tuple of (n_i, 2) float arrays
        Wetted contours (y, z), m, of the bodies given to the solver:
        closed polygons (first point not repeated) or open polylines ending on
        ``z = 0``, counter-clockwise around the body.  Port demihull only when
        ``mirror`` is True.  Empty for 'dry'.
    all_contours : tuple of (n_i, 2) float arrays
        Every wetted piece of the cut, both sides, including dropped ones.
    mirror : bool
        True for a twin hull (the solver adds the mirror image in y = 0).
    area : float
        Wetted sectional area of the whole section, m^2.
    centroid : (2,) float
        Centroid (y, z) of the wetted section, m.
    demihull_area : float
        Wetted area of the port demihull for a twin hull (the whole section
        otherwise), m^2.
    demihull_centroid : (2,) float
        Its centroid (y, z), m.
    waterline_breadth : float
        Total length of the waterline chords (both demihulls), m.
    waterline_inertia : float
        Integral of y^2 over the waterline chords (both demihulls), about
        y = 0, m^3 (per unit length).
    note : str or None
        Why pieces were dropped or why the station is dry.
    n_panels, panel_size : int or None, float or None
        Solver panelling controls forwarded to :class:`swath_fe.hydro.Section`.
    """

    x: float
    dx: float
    kind: str
    contours: tuple[np.ndarray, ...]
    all_contours: tuple[np.ndarray, ...]
    mirror: bool
    area: float
    centroid: tuple[float, float]
    demihull_area: float
    demihull_centroid: tuple[float, float]
    waterline_breadth: float
    waterline_inertia: float
    note: str | None = None
    n_panels: int | None = None
    panel_size: float | None = None

    @cached_property
    def section(self):
        """The 2D section for the solver, or None for a dry station.

        Built on first access by :func:`station_section` with this station's
        own panelling controls (``n_panels``, ``panel_size``).

        Returns
        -------
        swath_fe.hydro.Section or None
        """
        return station_section(self, n_panels=self.n_panels, panel_size=self.panel_size)


def assemble_station(
    x: float,
    dx: float,
    pieces: Sequence[tuple[np.ndarray, bool]],
    *,
    twin: bool,
    eps: float,
    min_area: float,
    source: str,
    n_panels: int | None = None,
    panel_size: float | None = None,
) -> tuple[Station, bool]:
    """One station's record from the wetted pieces of its cut.

    Parameters
    ----------
    x, dx : float
        Station position and strip width, m.
    pieces : sequence of ((m, 2) float, is_open)
        Cleaned wetted pieces (y, z) of the cut, m, both sides: closed polygons
        or open polylines ending on ``z = 0`` (``is_open`` True).
    twin : bool
        A twin hull: only the port pieces (y > ``eps``) become solver bodies,
        with ``mirror=True``; a piece crossing y = 0 is an error.
    eps : float
        Point tolerance, m.
    min_area : float
        Pieces of smaller area, m^2, are degenerate (nose and tail tips) and
        are dropped from the solver bodies (they stay in the sectional area).
    source : str
        The hull's name, for messages.
    n_panels, panel_size : optional
        Panelling controls stored on the station (see :func:`station_section`).

    Returns
    -------
    station : Station
    dropped : bool
        True when degenerate pieces were dropped (``station.note`` says so).

    Raises
    ------
    ValueError
        A twin hull's wetted piece crosses y = 0.
    """
    area = sy = sz = 0.0
    d_area = d_sy = d_sz = 0.0
    wl_b = wl_i = 0.0
    kept = []
    dropped = 0
    for p, is_open in pieces:
        a, py, pz = polygon_moments(p)
        area, sy, sz = area + a, sy + py, sz + pz
        sign = 1.0 if a >= 0 else -1.0
        if is_open:
            y1, y2 = p[0, 0], p[-1, 0]
            wl_b += sign * abs(y2 - y1)
            wl_i += sign * abs(y2**3 - y1**3) / 3.0
        port = p[:, 0].min() > eps
        stbd = p[:, 0].max() < -eps
        if twin and not (port or stbd):
            raise ValueError(
                f"hull {source!r}: twin hull section at x = {x:.6g} m has a wetted piece "
                f"crossing y = 0 (y from {p[:, 0].min():.4g} to {p[:, 0].max():.4g} m)"
            )
        on_side = port if twin else True
        if on_side:
            d_area, d_sy, d_sz = d_area + a, d_sy + py, d_sz + pz
        if a < 0:
            LOG.warning(
                "hull %r, x = %.6g m: wetted hole of area %.3g m^2 counted in the "
                "area but not passed to the solver",
                source, x, -a,
            )
            continue
        if abs(a) < min_area:
            dropped += 1
            continue
        if on_side:
            kept.append((p, is_open))
    note = None
    if dropped:
        note = f"{dropped} degenerate piece(s) below {min_area:.3g} m^2 dropped"
        LOG.debug("hull %r, x = %.6g m: %s", source, x, note)
    if not kept:
        kind = KIND_DRY
        if note is None:
            note = "the plane misses the wetted hull"
    elif any(is_open for _, is_open in kept):
        kind = KIND_PIERCING
    else:
        kind = KIND_SUBMERGED
    cen = (sy / area, sz / area) if area > 0 else (math.nan, math.nan)
    dcen = (d_sy / d_area, d_sz / d_area) if d_area > 0 else (math.nan, math.nan)
    station = Station(
        x=x,
        dx=dx,
        kind=kind,
        contours=tuple(p for p, _ in kept),
        all_contours=tuple(p for p, _ in pieces),
        mirror=twin,
        area=area,
        centroid=cen,
        demihull_area=d_area,
        demihull_centroid=dcen,
        waterline_breadth=wl_b,
        waterline_inertia=wl_i,
        note=note,
        n_panels=n_panels,
        panel_size=panel_size,
    )
    return station, bool(dropped)


# --------------------------------------------------------------------------
# Station -> hydrodynamic section (the one route)
# --------------------------------------------------------------------------
def station_section(station: Station, *, n_panels: int | None = None, panel_size: float | None = None,
                    level_multiple: int | None = None, edge_share: str | None = None,
                    min_edge_multiples: int = 2, edge_counts=None):
    """The 2D section of a station for the solver, or None for a dry station.

    Every :class:`swath_fe.hydro.Section` made from a station is made here:
    ``Section(contours, mirror=station.mirror, ...)`` (a single body is
    passed as one contour, several as a list).  The panel rule is the
    caller's and is passed explicitly: ``Station.section`` passes the
    station's own controls, the analysis and the load-case mapping the
    strip rule of :func:`station_sections`.

    Parameters
    ----------
    station : Station
    n_panels : int, keyword-only, optional
        Panels per body (None: the solver's default, or from ``panel_size``).
    panel_size : float, optional
        Target panel length, m.
    level_multiple, edge_share, min_edge_multiples, edge_counts : optional
        Passed to :class:`swath_fe.hydro.Section` (the nested panelling).

    Returns
    -------
    swath_fe.hydro.Section or None
    """
    if station.kind == KIND_DRY:
        return None
    from swath_fe.hydro import Section  # lazy: the solver is a later stage

    pts = [np.array(c, dtype=float) for c in station.contours]
    return Section(pts if len(pts) > 1 else pts[0], mirror=station.mirror, n_panels=n_panels,
                   panel_size=panel_size, level_multiple=level_multiple, edge_share=edge_share,
                   min_edge_multiples=min_edge_multiples, edge_counts=edge_counts)


def contour_girth(contours: Sequence[np.ndarray]) -> float:
    """Total length of the polylines ``contours`` (each (n_i, 2) float, m), m."""
    return float(sum(np.sum(np.hypot(*np.diff(np.asarray(c, dtype=float), axis=0).T)) for c in contours))


def girth_panel_count(girth: float, max_girth: float, n_panels: int) -> int:
    """The analysis' panel rule: ``n_panels`` on the largest girth and
    proportionally fewer (at least :data:`MIN_STATION_PANELS`, at most
    ``n_panels``) on a section of smaller girth, which keeps the panel size
    about uniform along the hull.

    Parameters
    ----------
    girth : float
        Girth of the section's solver bodies, m (:func:`contour_girth`).
    max_girth : float
        The largest girth of the analysis' stations, m.
    n_panels : int
        Panels of the largest section.

    Returns
    -------
    int
    """
    return int(max(MIN_STATION_PANELS, min(n_panels, round(n_panels * girth / max_girth))))


#: Panels on every edge of a strip station are a multiple of this, so that the
#: half and the quarter panel levels (the Richardson extrapolation and its
#: three-level error estimate) are exactly nested in the station's panelling.
STATION_LEVEL_MULTIPLE = 4
#: Fewest multiples of :data:`STATION_LEVEL_MULTIPLE` on an edge of a strip
#: station: 12 panels, so the half level keeps 6 and the quarter level 3 on
#: the shortest edge (the strut faces), enough for the levels to follow the
#: asymptotic error law there.
STATION_MIN_EDGE_MULTIPLES = 3


def topology(section) -> tuple:
    """The edge structure of a section: per body, (surface-piercing, number of
    edges between corners).  Sections of one topology share one panel layout
    under the strip rule (:func:`station_sections`)."""
    return tuple((bool(b.surface_piercing), len(c)) for b, c in zip(section.bodies, section.edge_counts))


def station_sections(stations: Sequence[Station], n_panels: int, *, reference: Sequence[Station] | None = None) -> list:
    """Sections of wet stations with the strip panel rule.

    The rule, in three steps:

    1. each station's panel count from :func:`girth_panel_count` (``n_panels``
       on the largest girth of ``reference``, proportionally fewer on smaller
       girths), shared among its edges in proportion to their lengths, each
       edge a multiple of :data:`STATION_LEVEL_MULTIPLE` (at least
       :data:`STATION_MIN_EDGE_MULTIPLES` of them), so
       the two coarser levels of the Richardson extrapolation and of its
       error estimate are exactly nested in it
       (:meth:`swath_fe.hydro.Section.coarsened`);
    2. the stations are grouped by :func:`topology` (bodies, surface
       piercing or not, edges between corners);
    3. every station of a group gets the edge counts of the group's largest
       girth in ``reference``.

    Why one layout per topology: pitch and yaw in beam seas are fore-aft
    cancellations of the station forces times their lever arms (on SWATH 4
    the sum of |x f2| dx is 250 times the yaw exciting moment), so they see
    the station-to-station scatter of the discretisation error, not its
    size.  Counts re-rounded at every station make that error jump from
    station to station, and the yaw RAO was 7.8 % (pitch 1.0 %) off its
    4x-panel value at 60 panels; with one layout per topology the error
    varies smoothly with the geometry and cancels as the responses do
    (README, "Accuracy").  Length shares (not the square-root shares of the
    benchmark twin's default, which favour the short strut faces) keep the
    hull arcs resolved: with square-root shares the pitch RAO was 2.5 % off.

    Parameters
    ----------
    stations : sequence of Station
        Wet stations (none 'dry').
    n_panels : int
        Panels per body of the section of largest girth.
    reference : sequence of Station, optional
        The stations that set the largest girth and each topology's layout
        (default: ``stations``).  The load-case mapping's extra cuts pass
        the analysis' stations, so a cut gets the layout its station
        neighbours have; a cut of a topology that no reference station has
        gets its own counts from step 1.

    Returns
    -------
    list of swath_fe.hydro.Section, one per station
    """
    stations = list(stations)
    ref = list(stations if reference is None else reference)
    if not stations:
        return []
    ref_girths = [contour_girth(st.contours) for st in ref]
    gmax = max(ref_girths) if ref_girths else 1.0

    def own(st, girth):
        return station_section(st, n_panels=girth_panel_count(girth, gmax, n_panels),
                               level_multiple=STATION_LEVEL_MULTIPLE, edge_share="length",
                               min_edge_multiples=STATION_MIN_EDGE_MULTIPLES)

    layout: dict = {}
    for st, gi in sorted(zip(ref, ref_girths), key=lambda t: -t[1]):
        sec = own(st, gi)
        layout.setdefault(topology(sec), sec.edge_counts)  # the largest girth of each topology comes first
    out = []
    for st in stations:
        sec = own(st, contour_girth(st.contours))
        counts = layout.get(topology(sec))
        if counts is not None and counts != sec.edge_counts:
            sec = station_section(st, edge_counts=counts, level_multiple=STATION_LEVEL_MULTIPLE)
        out.append(sec)
    return out
