"""The Hull record: a triangle mesh placed in the project axes, validated, and
cut into stations.

Holds :class:`Hull` -- its builders :meth:`Hull.from_file` (any mesh file
trimesh reads) and :meth:`Hull.from_mesh` (unit conversion, placement, mesh
checks, inside-out flip, twin-hull detection and symmetry check), the cached
waterline clip, :meth:`Hull.stations` / :meth:`Hull.section_at` (the station
placement; each station's record is made by
:func:`swath_fe.geometry.stations.assemble_station`), :meth:`Hull.hydrostatics`
and :meth:`Hull.particulars`.

May import: numpy, trimesh (lazily, in the builders), :mod:`swath_fe.conventions`
(length units) and the geometry modules below it:
:mod:`~swath_fe.geometry.tolerances`, :mod:`~swath_fe.geometry.slicing`,
:mod:`~swath_fe.geometry.stations`, :mod:`~swath_fe.geometry.hydrostatics`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from swath_fe.conventions import LENGTH_UNITS

from .hydrostatics import Hydrostatics, Particulars, wetted_hydrostatics
from .slicing import clean_polyline, clip_below_waterline, polygon_moments, slice_mesh, wet_pieces
from .stations import Station, assemble_station
from .tolerances import TOL

LOG = logging.getLogger(__name__)

__all__ = ["Hull"]


@dataclass(frozen=True)
class _Wet:
    """The mesh clipped at z = 0: triangles (k, 3, 3) and the wetted extents."""

    tris: np.ndarray
    x_range: tuple[float, float]


# --------------------------------------------------------------------------
# Hull
# --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Hull:
    """A hull mesh placed in the project axes, with the calm waterline at z = 0.

    Build it with :meth:`from_file` or :meth:`from_mesh`; those validate the mesh.

    Attributes
    ----------
    vertices : (nv, 3) float
        Vertex coordinates in m, after scaling, translation and draft shift.
    faces : (nf, 3) int
        Triangles, wound counter-clockwise seen from outside.
    source : str
        Where the mesh came from (file name), used in messages.
    twin : bool
        True for a twin hull (two disjoint wetted demihulls at y < 0 and y > 0,
        symmetric about y = 0); stations then carry the port demihull with
        ``mirror=True``.
    watertight : bool
        Whether the whole mesh is closed and manifold.  An open mesh is accepted
        when it is closed below the waterline.
    symmetry_tol : float
        Tolerance of the twin-hull symmetry check, m.
    asymmetry : float
        Measured asymmetry about y = 0 (largest difference, in m, between the
        port demihull's sectional extents and centroids and those of the
        mirrored starboard one); 0 for a monohull.
    """

    vertices: np.ndarray
    faces: np.ndarray
    source: str = "<mesh>"
    twin: bool = False
    watertight: bool = True
    symmetry_tol: float = 0.0
    asymmetry: float = 0.0
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __repr__(self) -> str:
        return (
            f"Hull(source={self.source!r}, faces={self.faces.shape[0]}, twin={self.twin}, "
            f"watertight={self.watertight}, asymmetry={self.asymmetry:.3g} m)"
        )

    @property
    def wetted_extent(self) -> tuple[float, float]:
        """(x_min, x_max) of the wetted hull, m: the span of the default strips."""
        return self._wet().x_range

    # ------------------------------------------------------------ builders
    @classmethod
    def from_file(
        cls,
        path: str | Path,
        *,
        units: str = "m",
        scale: float = 1.0,
        translate: Sequence[float] = (0.0, 0.0, 0.0),
        draft: float | None = None,
        twin: bool | None = None,
        symmetry_tol: float | None = None,
    ) -> "Hull":
        """Load a hull from any mesh file trimesh reads (STL, OBJ, PLY, OFF, GLB, ...).

        Parameters
        ----------
        path : path-like
            Mesh file.  Scenes are flattened into one mesh.
        units : str, keyword-only
            Length unit of the file, one of :data:`LENGTH_UNITS` (default 'm').
        scale : float
            Extra scale factor applied after the unit conversion.
        translate : (3,) float
            Translation in m, applied after scaling.
        draft : float, optional
            Height of the waterline above the mesh's z = 0 (m, after scaling and
            translation): the mesh is moved down by ``draft`` so that the
            waterline becomes z = 0.  None: the mesh is already at its waterline.
        twin : bool, optional
            Force twin-hull (True) or monohull (False) treatment.  None detects
            it: twin when no wetted face touches or crosses y = 0 and there are
            wetted faces on both sides.
        symmetry_tol : float, optional
            Twin-hull symmetry tolerance in m; default
            ``TOL.symmetry_rel * length_overall``.

        Returns
        -------
        Hull

        Raises
        ------
        ValueError
            The file is missing, empty or unreadable, or the mesh fails a check
            of :meth:`from_mesh`.
        """
        import trimesh

        path = Path(path)
        name = str(path)
        if not path.is_file():
            raise ValueError(f"hull file {name!r}: no such file")
        if path.stat().st_size == 0:
            raise ValueError(f"hull file {name!r}: the file is empty (0 bytes)")
        try:
            loaded = trimesh.load(path, force="mesh", process=False)
        except Exception as exc:  # trimesh raises many types for bad files
            raise ValueError(
                f"hull file {name!r}: cannot read it as a mesh: {_sniff_mesh_file(path)} ({type(exc).__name__}: {exc})"
            ) from exc
        vertices = np.asarray(getattr(loaded, "vertices", np.empty((0, 3))), dtype=float)
        faces = np.asarray(getattr(loaded, "faces", np.empty((0, 3))), dtype=np.int64)
        if faces.ndim != 2 or faces.shape[0] == 0:
            raise ValueError(f"hull file {name!r}: no triangles could be read from it: {_sniff_mesh_file(path)}")
        return cls.from_mesh(
            vertices,
            faces,
            units=units,
            scale=scale,
            translate=translate,
            draft=draft,
            twin=twin,
            symmetry_tol=symmetry_tol,
            source=name,
        )

    @classmethod
    def from_mesh(
        cls,
        vertices: np.ndarray,
        faces: np.ndarray,
        *,
        units: str = "m",
        scale: float = 1.0,
        translate: Sequence[float] = (0.0, 0.0, 0.0),
        draft: float | None = None,
        twin: bool | None = None,
        symmetry_tol: float | None = None,
        source: str = "<mesh>",
    ) -> "Hull":
        """Build a hull from vertex and face arrays (see :meth:`from_file`).

        Parameters
        ----------
        vertices : (nv, 3) float
            Vertex coordinates in the file's units.
        faces : (nf, 3) int
            Triangles.  Duplicate vertices are merged and faces with repeated
            vertices dropped; the winding must be consistent.
        units, scale, translate, draft, twin, symmetry_tol
            As in :meth:`from_file`.
        source : str
            Name used in messages.

        Raises
        ------
        ValueError
            With the source, the problem and the offending value: no faces,
            non-finite vertices, unknown unit, inconsistent winding, nothing
            below the waterline, a boundary (hole) below the waterline, or a twin
            hull that is not symmetric about y = 0.
        """
        import trimesh

        v = np.asarray(vertices, dtype=float)
        f = np.asarray(faces)
        if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3 or f.shape[0] == 0:
            raise ValueError(
                f"hull {source!r}: the mesh is empty or not triangular "
                f"(vertices {v.shape}, faces {f.shape})"
            )
        bad = ~np.isfinite(v).all(axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(
                f"hull {source!r}: {int(bad.sum())} non-finite vertices, "
                f"first is vertex {i} = {v[i].tolist()}"
            )
        if units not in LENGTH_UNITS:
            raise ValueError(f"hull {source!r}: unknown units {units!r}; use one of {sorted(LENGTH_UNITS)}")
        if not (np.isfinite(scale) and scale > 0):
            raise ValueError(f"hull {source!r}: scale must be a positive number, got {scale!r}")
        tr = np.asarray(translate, dtype=float).ravel()
        if tr.shape != (3,) or not np.isfinite(tr).all():
            raise ValueError(f"hull {source!r}: translate must be 3 finite numbers, got {translate!r}")
        v = v * (LENGTH_UNITS[units] * scale) + tr
        if draft is not None:
            if not np.isfinite(draft):
                raise ValueError(f"hull {source!r}: draft must be finite, got {draft!r}")
            v[:, 2] -= float(draft)

        mesh = trimesh.Trimesh(v, f, process=True, validate=False)
        # Faces with a repeated vertex index (left by vertex merging) carry no
        # area and would produce zero-length cut segments.
        ff = np.asarray(mesh.faces)
        rep = (ff[:, 0] == ff[:, 1]) | (ff[:, 1] == ff[:, 2]) | (ff[:, 0] == ff[:, 2])
        if rep.any():
            mesh.update_faces(~rep)
            mesh.remove_unreferenced_vertices()
        v = np.asarray(mesh.vertices, dtype=float)
        f = np.asarray(mesh.faces, dtype=np.int64)
        size = float(np.ptp(v, axis=0).max())
        eps = TOL.point_rel * max(size, 1.0)

        if not np.any(v[f][:, :, 2].min(axis=1) < -eps):
            raise ValueError(
                f"hull {source!r}: nothing below the waterline (lowest z = {v[:, 2].min():.6g} m "
                f"after placement; check draft={draft!r} and translate={tr.tolist()})"
            )
        watertight = bool(mesh.is_watertight)
        if not mesh.is_winding_consistent:
            raise ValueError(
                f"hull {source!r}: the face winding is inconsistent (adjacent faces disagree "
                "on orientation); fix the normals in the CAD export"
            )
        # Boundary edges (used by one face) below the waterline make the wetted
        # sections open: reject them here with their location.
        edges = np.sort(np.asarray(mesh.edges_sorted), axis=1)
        uniq, counts = np.unique(edges, axis=0, return_counts=True)
        boundary = uniq[counts == 1]
        if boundary.size:
            zb = v[boundary][:, :, 2].min(axis=1)
            low = zb < -eps
            if low.any():
                k = int(np.argmin(zb))
                pt = v[boundary[k]].mean(axis=0)
                raise ValueError(
                    f"hull {source!r}: open mesh whose sections do not close below the waterline: "
                    f"{int(low.sum())} boundary edges below z = 0, lowest at "
                    f"(x, y, z) = ({pt[0]:.4g}, {pt[1]:.4g}, {pt[2]:.4g}) m"
                )
        if not watertight:
            LOG.warning(
                "hull %r is not watertight (%d boundary edges, all above the waterline; "
                "%d edges shared by more than two faces); its wetted part is closed and is used",
                source,
                int(boundary.shape[0]),
                int((counts > 2).sum()),
            )
        else:
            LOG.info("hull %r: watertight mesh, %d faces", source, f.shape[0])

        hull = cls(v, f, source=source, twin=False, watertight=watertight)
        if hull._signed_wet_volume() < 0:
            LOG.warning("hull %r: the mesh is inside out (negative volume); faces flipped", source)
            hull = cls(v, f[:, ::-1].copy(), source=source, twin=False, watertight=watertight)

        detected = hull._detect_twin(eps)
        use_twin = detected if twin is None else bool(twin)
        if twin is not None and twin and not detected:
            LOG.warning("hull %r: twin=True forced, but the wetted hull crosses or touches y = 0", source)
        length = float(np.ptp(v[:, 0]))
        tol = TOL.symmetry_rel * length if symmetry_tol is None else float(symmetry_tol)
        asym = 0.0
        if use_twin:
            asym = hull._measure_asymmetry()
            if not asym <= tol:
                raise ValueError(
                    f"hull {source!r}: twin hull not symmetric about y = 0: measured asymmetry "
                    f"{asym:.4g} m exceeds the tolerance {tol:.4g} m"
                )
        LOG.info("hull %r: twin=%s (detected %s), asymmetry %.3g m", source, use_twin, detected, asym)
        return cls(
            hull.vertices,
            hull.faces,
            source=source,
            twin=use_twin,
            watertight=watertight,
            symmetry_tol=tol,
            asymmetry=asym,
        )

    # ------------------------------------------------------------ helpers
    @property
    def point_tolerance(self) -> float:
        """Absolute point tolerance, m (``TOL.point_rel`` times the model size): two
        points closer than this are one point, a z this close to 0 is on the waterline."""
        if "eps" not in self._cache:
            size = float(np.ptp(self.vertices, axis=0).max())
            self._cache["eps"] = TOL.point_rel * max(size, 1.0)
        return self._cache["eps"]

    def _wet(self) -> _Wet:
        """The mesh clipped at z = 0 (cached)."""
        if "wet" in self._cache:
            return self._cache["wet"]
        t = clip_below_waterline(self.vertices, self.faces, self.point_tolerance)
        xr = (float(t[:, :, 0].min()), float(t[:, :, 0].max())) if t.size else (0.0, 0.0)
        wet = _Wet(tris=t, x_range=xr)
        self._cache["wet"] = wet
        return wet

    @property
    def wetted_triangles(self) -> np.ndarray:
        """(k, 3, 3) float, m: the hull mesh clipped at the calm waterline z = 0, as
        triangles (vertex, xyz); cached.  The 3D backend meshes and checks against it."""
        return self._wet().tris

    def _signed_wet_volume(self) -> float:
        t = self._wet().tris
        n = 0.5 * np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        return float((n[:, 2] * t[:, :, 2].mean(axis=1)).sum())

    def _detect_twin(self, eps: float) -> bool:
        t = self._wet().tris
        ymin = t[:, :, 1].min(axis=1)
        ymax = t[:, :, 1].max(axis=1)
        port = ymin > eps
        stbd = ymax < -eps
        return bool(np.all(port | stbd) and port.any() and stbd.any())

    def _ref_area(self) -> float:
        """Largest demihull (or whole) wetted sectional area over the check stations, m^2."""
        if "ref_area" not in self._cache:
            n = TOL.n_check_stations
            xs = self._midpoints(n)
            best = 0.0
            for loops in slice_mesh(self.vertices, self.faces, xs, axis=0):
                for p, _ in self._pieces_flat(loops):
                    best = max(best, abs(polygon_moments(p)[0]))
            self._cache["ref_area"] = best
        return self._cache["ref_area"]

    def _pieces_flat(self, loops, *, x: float | None = None) -> list[tuple[np.ndarray, bool]]:
        eps = self.point_tolerance
        out = []
        for pts, closed in loops:
            pts = clean_polyline(pts, closed=closed, eps=eps)
            if pts.shape[0] < 3:
                continue
            pieces, ok = wet_pieces(pts, closed, eps=eps)
            if not ok:
                where = f" at x = {x:.6g} m" if x is not None else ""
                raise ValueError(
                    f"hull {self.source!r}: open mesh whose section{where} does not close below "
                    f"the waterline (chain ends at (y, z) = {pts[0].round(6).tolist()} and "
                    f"{pts[-1].round(6).tolist()} m)"
                )
            for p, is_open in pieces:
                p = clean_polyline(p, closed=not is_open, eps=eps)
                if p.shape[0] >= 3:
                    out.append((p, is_open))
        return out

    def _measure_asymmetry(self) -> float:
        n = TOL.n_check_stations
        xs = self._midpoints(n)
        worst = 0.0
        for loops in slice_mesh(self.vertices, self.faces, xs, axis=0):
            sides = {1: [], -1: []}
            for p, _ in self._pieces_flat(loops):
                sides[1 if p[:, 0].mean() > 0 else -1].append(p)
            desc = {}
            for s, ps in sides.items():
                if not ps:
                    desc[s] = None
                    continue
                allp = np.vstack(ps)
                a = sy = sz = 0.0
                for p in ps:
                    da, dy, dz = polygon_moments(p)
                    a, sy, sz = a + da, sy + dy, sz + dz
                y = s * allp[:, 0]
                cy = s * sy / a if a else 0.0
                cz = sz / a if a else 0.0
                desc[s] = np.array([y.min(), y.max(), allp[:, 1].min(), allp[:, 1].max(), cy, cz])
            if desc[1] is None and desc[-1] is None:
                continue
            if desc[1] is None or desc[-1] is None:
                d = desc[1] if desc[1] is not None else desc[-1]
                worst = max(worst, float(d[1] - d[0]), float(d[3] - d[2]))
                continue
            worst = max(worst, float(np.abs(desc[1] - desc[-1]).max()))
        return worst

    def _midpoints(self, n: int) -> np.ndarray:
        x0, x1 = self._wet().x_range
        h = (x1 - x0) / n
        return x0 + h * (np.arange(n) + 0.5)

    def _midpoint_dx(self, n: int) -> np.ndarray:
        x0, x1 = self._wet().x_range
        return np.full(n, (x1 - x0) / n)

    # ------------------------------------------------------------ stations
    def stations(
        self,
        n: int | None = None,
        *,
        x: Sequence[float] | np.ndarray | None = None,
        n_panels: int | None = None,
        panel_size: float | None = None,
    ) -> tuple[Station, ...]:
        """Cut the hull into strip-theory stations.

        Default placement (``x`` not given): ``n`` equal strips over the wetted
        length ``[x_min, x_max]`` with a station at the centre of each (the
        midpoint rule).  It makes the strip sum of sectional areas, sum(A dx),
        converge to the mesh volume quickly (error O(dx^2); sectional areas of
        rounded noses and tapered tails vanish at the ends, so the end strips
        need no special treatment) and never puts a station on an end face.

        Parameters
        ----------
        n : int, optional
            Number of stations (default 40).  Ignored when ``x`` is given.
        x : (n,) float, keyword-only, optional
            Explicit station positions, m (sorted on output).  Strip ``i`` then
            spans the midpoints to its neighbours; the outer strips extend to the
            ends of the wetted length (widths clipped at zero).
        n_panels, panel_size : optional
            Panelling controls passed to :class:`swath_fe.hydro.Section`.

        Returns
        -------
        tuple of Station
            Sorted by x (aft to forward).
        """
        if x is None:
            n = 40 if n is None else int(n)
            if n < 1:
                raise ValueError(f"hull {self.source!r}: number of stations must be >= 1, got {n}")
            xs = self._midpoints(n)
            dx = self._midpoint_dx(n)
        else:
            xs = np.sort(np.asarray(x, dtype=float).ravel())
            if xs.size == 0 or not np.isfinite(xs).all():
                raise ValueError(f"hull {self.source!r}: station positions must be finite and non-empty, got {x!r}")
            x0, x1 = self._wet().x_range
            edges = np.concatenate([[min(x0, xs[0])], 0.5 * (xs[1:] + xs[:-1]), [max(x1, xs[-1])]])
            lo = np.clip(edges[:-1], x0, x1)
            hi = np.clip(edges[1:], x0, x1)
            dx = np.maximum(hi - lo, 0.0)
        return tuple(self._make_stations(xs, dx, n_panels, panel_size))

    def section_at(
        self, x: float, *, n_panels: int | None = None, panel_size: float | None = None
    ) -> Station:
        """One transverse cut at ``x`` (m), as a :class:`Station` with ``dx = 0``.

        Raises
        ------
        ValueError
            ``x`` is not finite, or lies outside the wetted hull's extent in x
            (a section that does not exist).  Inside the extent a plane that
            misses every wetted piece gives a 'dry' station.
        """
        if not np.isfinite(x):
            raise ValueError(f"hull {self.source!r}: station position must be finite, got {x!r}")
        x0, x1 = self.wetted_extent
        if not (x0 <= float(x) <= x1):
            raise ValueError(
                f"hull {self.source!r}: no section at x = {float(x):.6g} m: the wetted hull spans "
                f"x = {x0:.6g} .. {x1:.6g} m"
            )
        return self._make_stations(np.array([float(x)]), np.array([0.0]), n_panels, panel_size)[0]

    def _make_stations(self, xs, dx, n_panels, panel_size) -> list[Station]:
        loops_all = slice_mesh(self.vertices, self.faces, xs, axis=0)
        min_area = TOL.degenerate_area_rel * self._ref_area()
        eps = self.point_tolerance
        out = []
        n_dropped = 0
        for xi, dxi, loops in zip(xs.tolist(), np.asarray(dx).tolist(), loops_all):
            station, dropped = assemble_station(xi, dxi, self._pieces_flat(loops, x=xi), twin=self.twin, eps=eps,
                                                min_area=min_area, source=self.source, n_panels=n_panels,
                                                panel_size=panel_size)
            n_dropped += dropped
            out.append(station)
        if n_dropped:
            LOG.info(
                "hull %r: degenerate pieces (area < %.3g m^2, nose/tail tips) dropped at %d of %d "
                "stations; see Station.note",
                self.source, min_area, n_dropped, len(out),
            )
        return out

    # ------------------------------------------------------------ 3D
    def hydrostatics(
        self, *, z_g: float | None = None, kg: float | None = None, rho: float = 1025.0
    ) -> Hydrostatics:
        """Hydrostatics of the wetted hull (the mesh clipped at ``z = 0``).

        ``z_g`` (centre of gravity above the waterline, m) or ``kg`` (above the
        keel, m), one or neither, and ``rho`` (kg/m^3) are as in
        :func:`swath_fe.geometry.hydrostatics.wetted_hydrostatics`.

        Returns
        -------
        Hydrostatics
        """
        return wetted_hydrostatics(self._wet().tris, twin=self.twin, z_g=z_g, kg=kg, rho=rho, source=self.source)

    def particulars(self, *, n: int = 400) -> Particulars:
        """Principal dimensions; the maximum sectional area is sampled at ``n`` stations.

        Parameters
        ----------
        n : int, keyword-only
            Number of sample stations (midpoint placement) for the maximum
            sectional area.

        Returns
        -------
        Particulars
        """
        wet = self._wet()
        t = wet.tris.reshape(-1, 3)
        side = t[:, 1] > 0 if self.twin else np.ones(t.shape[0], dtype=bool)
        demi = t[side]
        wl = t[t[:, 2] == 0.0]
        wl_demi = demi[demi[:, 2] == 0.0]
        sts = self._make_stations(self._midpoints(n), self._midpoint_dx(n), None, None)
        areas = np.array([s.demihull_area for s in sts])
        k = int(np.argmax(areas))
        ymin, ymax = float(demi[:, 1].min()), float(demi[:, 1].max())
        return Particulars(
            length_overall=float(np.ptp(self.vertices[:, 0])),
            length_waterline=float(np.ptp(wl[:, 0])) if wl.size else 0.0,
            length_submerged=wet.x_range[1] - wet.x_range[0],
            draft=float(-t[:, 2].min()),
            beam_waterline_demihull=float(np.ptp(wl_demi[:, 1])) if wl_demi.size else 0.0,
            beam_max_demihull=ymax - ymin,
            hull_separation=(ymax + ymin) if self.twin else 0.0,
            max_section_area_demihull=float(areas[k]),
            x_max_section=float(sts[k].x),
        )


def _sniff_mesh_file(path: Path) -> str:
    """What a mesh file that did not load looks like, in words (for the error):
    an ASCII STL that did not parse, a binary STL whose size disagrees with its
    triangle count, or content that is neither."""
    size = path.stat().st_size
    with open(path, "rb") as fh:
        head = fh.read(4096)
    ext = path.suffix.lower()
    if ext == ".stl":
        if head.lstrip().lower().startswith(b"solid") and b"facet" in head.lower():
            return f"an ASCII STL ('solid ... facet' found) that does not parse ({size} bytes)"
        if size >= 84:
            n = int.from_bytes(head[80:84], "little")
            if size == 84 + 50 * n:
                return f"a binary STL of {n} triangles whose data does not form a mesh"
            return (f"not an STL: no 'solid ... facet' text, and as binary STL its header's {n} triangles need "
                    f"{84 + 50 * n} bytes but the file has {size} (corrupt or not a mesh file)")
        return f"not an STL: {size} bytes, no 'solid ... facet' text and shorter than a binary STL header (84 bytes)"
    printable = sum(32 <= c < 127 or c in (9, 10, 13) for c in head) / max(len(head), 1)
    kind = "text" if printable > 0.95 else "binary data"
    return f"{size} bytes of {kind} that trimesh cannot read as a {ext or 'mesh'} file"


