"""Orientation and wetted skin of the target mesh.

The wetted faces' normals are checked against the station contours' outward normals
(:func:`check_orientation`): all inward -> the mesh is flipped (or an error), mixed ->
an error (:func:`orient_target`).  :func:`wetted_skin` picks the faces that can carry
water pressure (a cell set, a mask, face indices, or every face).

Imports: numpy, :mod:`.container`, :mod:`.section_data`, :mod:`.contour_search` and
:mod:`.quadrature`.
"""

from __future__ import annotations

import dataclasses
import logging
from typing import Any

import numpy as np

from .container import TargetMesh
from .contour_search import section_geometries, station_weights
from .quadrature import face_quadrature
from .section_data import FrequencyData, SectionPressure

LOG = logging.getLogger(__name__)


#: Orientation check: faces whose transverse normal is clearly opposite
#: (cosine < -0.5) to the section contour's outward normal count as inward.
#: All inward (outward share below OUTWARD_FLIP_MAX) -> the whole mesh is flipped;
#: an inward share above INWARD_ERROR_MIN otherwise -> error (mixed orientation).
OUTWARD_FLIP_MAX = 0.05
INWARD_ERROR_MIN = 0.01


def _flip(mesh: TargetMesh) -> TargetMesh:
    cells = []
    for t, conn in mesh.cells:
        cells.append((t, conn[:, [0, 2, 1]] if t == "tri" else conn[:, [0, 3, 2, 1]]))
    return dataclasses.replace(mesh, cells=tuple(cells))


def check_orientation(analysis, mesh: TargetMesh, *, wetted: np.ndarray | None = None) -> dict:
    """Compare the wetted faces' normals with the station contours' outward normals.

    Only faces with a clear transverse normal (|(n_y, n_z)| > 0.5) are checked (end
    caps and longitudinal faces cannot be checked against 2D sections).  Returns a
    dict with the checked, outward and inward face areas and up to 10 inward faces.
    """
    cen = mesh.face_centres
    nrm = mesh.face_normals
    A = mesh.face_areas
    if wetted is None:
        wetted = cen[:, 2] < 0
    sel = np.flatnonzero(wetted & (np.hypot(nrm[:, 1], nrm[:, 2]) > 0.5))
    fd = _geometry_only(analysis)
    geoms = section_geometries(fd)
    sa, _, _, _ = station_weights(fd.x, cen[sel, 0])
    cosv = np.zeros(sel.size)
    for k_st in np.unique(sa):
        m = sa == k_st
        g = geoms[id(fd.solutions[k_st])]
        *_, out = g.project(cen[sel[m]][:, 1:3])
        nyz = nrm[sel[m]][:, 1:3]
        cosv[m] = np.sum(nyz * out, axis=1) / np.linalg.norm(nyz, axis=1)
    inward = sel[cosv < -0.5]
    outward = sel[cosv > 0.5]
    total = float(A[sel].sum())
    return {"checked_faces": int(sel.size), "checked_area": total,
            "outward_area": float(A[outward].sum()), "inward_area": float(A[inward].sum()),
            "inward_faces": inward[:10].tolist(), "n_inward": int(inward.size)}


def _geometry_only(analysis) -> FrequencyData:
    sols = []
    cache = {}
    for s in analysis.strips.solutions:
        if id(s) not in cache:
            cache[id(s)] = SectionPressure(np.zeros((0, 5, s.panels.n), dtype=complex), s.panels)
        sols.append(cache[id(s)])
    st = analysis.settings
    return FrequencyData(np.zeros(0), "strip", np.asarray(analysis.strips.x, dtype=float), tuple(sols),
                         np.zeros((0, 5), dtype=complex), None, False, float(st.rho), float(st.g))


def orient_target(analysis, mesh: TargetMesh, fix_normals: bool, skin: np.ndarray | None = None):
    """Check the target's wetted faces (of the ``skin`` mask, if given) against the
    station contours (:func:`check_orientation`) and act on the result.

    Returns ``(mesh, flipped, info)``: the mesh with every face reversed if all its
    checked faces point inward and ``fix_normals`` (otherwise ValueError), whether it
    was, and the check's dict.  A mixed orientation (inward area above
    INWARD_ERROR_MIN and outward above OUTWARD_FLIP_MAX) raises ValueError.
    """
    wet_any = _wetted_faces(mesh)
    if skin is not None:
        wet_any &= skin
    info = check_orientation(analysis, mesh, wetted=wet_any)
    tot = info["checked_area"]
    if tot == 0:
        LOG.warning("no wetted face with a transverse normal: the orientation of the target cannot be checked")
        return mesh, False, info
    fin, fout = info["inward_area"] / tot, info["outward_area"] / tot
    if fin <= INWARD_ERROR_MIN:
        if info["n_inward"]:
            LOG.warning("%d wetted faces (%.2g%% of the area) have normals opposite to the hull contour's, "
                        "first: %s", info["n_inward"], 100 * fin, info["inward_faces"])
        return mesh, False, info
    if fout <= OUTWARD_FLIP_MAX:
        if not fix_normals:
            raise ValueError(
                f"the target mesh's face normals point INTO the hull ({100 * fin:.1f}% of the checked wetted area); "
                "reverse the node order of every face, or pass fix_normals=True")
        LOG.warning("the target mesh's face normals point into the hull: every face's node order is reversed")
        return _flip(mesh), True, check_orientation(analysis, _flip(mesh), wetted=wet_any)
    ids = np.asarray(mesh.element_ids)[info["inward_faces"]].tolist()
    raise ValueError(
        f"the target mesh's face normals are inconsistently oriented: {info['n_inward']} wetted faces "
        f"({100 * fin:.1f}% of the checked area) point into the hull and {100 * fout:.1f}% out of it "
        f"(first inward elements: {ids}); orient the shells consistently with the normals out of the hull "
        "into the water")


def wetted_skin(mesh: TargetMesh, wetted: Any = None) -> tuple[np.ndarray, str]:
    """Faces that can carry water pressure, and a one-line rule for the metadata.

    Parameters
    ----------
    mesh : TargetMesh
    wetted : None, str, (n_faces,) bool or (k,) int
        None: the cell set named ``wetted`` (case-insensitive) if the mesh has one,
        else every face; str: that cell set; otherwise a mask or face indices.

    Returns
    -------
    (n_faces,) bool, str

    Raises
    ------
    ValueError
        A named set that the mesh does not have (the message lists its sets), or a
        mask of the wrong length.
    """
    sets = {k.lower(): k for k in mesh.cell_sets}
    if wetted is None:
        if "wetted" not in sets:
            return np.ones(mesh.n_faces, dtype=bool), "every face below the waterline"
        wetted = sets["wetted"]
    if isinstance(wetted, str):
        if wetted not in mesh.cell_sets and wetted.lower() not in sets:
            raise ValueError(f"wetted = {wetted!r}: the target mesh has no such cell set "
                             f"(sets: {sorted(mesh.cell_sets) or 'none'})")
        name = wetted if wetted in mesh.cell_sets else sets[wetted.lower()]
        mask = np.zeros(mesh.n_faces, dtype=bool)
        mask[np.asarray(mesh.cell_sets[name])] = True
        return mask, f"the faces of cell set {name!r} ({int(mask.sum())} faces) below the waterline"
    arr = np.asarray(wetted)
    if arr.dtype == bool:
        if arr.shape != (mesh.n_faces,):
            raise ValueError(f"wetted mask has shape {arr.shape} but the mesh has {mesh.n_faces} faces")
        return arr.copy(), f"{int(arr.sum())} faces given by a mask, below the waterline"
    mask = np.zeros(mesh.n_faces, dtype=bool)
    mask[arr.astype(np.int64)] = True
    return mask, f"{int(mask.sum())} faces given by index, below the waterline"


def _wetted_faces(mesh: TargetMesh) -> np.ndarray:
    """Faces with a part below the calm waterline (some quadrature point at z < 0)."""
    qp, qf, _ = face_quadrature(mesh)
    wet = np.zeros(mesh.n_faces, dtype=bool)
    np.logical_or.at(wet, qf, qp[:, 2] < 0.0)
    return wet
