"""Helpers shared by the FE-deck exporters (CalculiX, Nastran): supports, sections, material."""

from __future__ import annotations

import itertools
import logging
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from swath_fe.loadcases.container import LoadCaseSet, TargetMesh

LOG = logging.getLogger(__name__)

#: Default shell material: structural steel, SI units.
STEEL: Mapping[str, float] = {"E": 2.1e11, "nu": 0.3, "rho": 7850.0}
#: Thickness used when the mesh carries none (m).
DEFAULT_THICKNESS = 0.01
#: Relative tolerance for grouping equal thicknesses into one section.
THICKNESS_RTOL = 1e-9


@dataclass(frozen=True)
class Supports:
    """Statically determinate 3-2-1 supports.

    Attributes
    ----------
    nodes : (3,) int
        0-based node indices A, B, C.
    dofs : tuple of tuple of int
        Constrained translational DOFs (1 = x, 2 = y, 3 = z) at A (all three),
        B (two) and C (one).
    loaded : bool
        True when no unloaded nodes could be found, so a support carries load; the
        solver's reaction then misses the load applied at constrained DOFs.
    condition : float
        Smallest singular value of the dimensionless 6 x 6 rigid-body constraint
        matrix (0 = mechanism); larger is better conditioned.
    """

    nodes: tuple[int, int, int]
    dofs: tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...]]
    loaded: bool
    condition: float


def loaded_nodes(case_set: LoadCaseSet) -> np.ndarray:
    """(n_nodes,) bool: nodes touched by a nonzero pressure or force in any case."""
    mesh = case_set.mesh
    loaded = np.zeros(mesh.n_nodes, dtype=bool)
    for case in case_set.cases:
        for _, conn, sl in mesh.iter_blocks():
            hit = case.face_pressure[sl] != 0.0
            loaded[conn[hit].ravel()] = True
        loaded |= np.any(case.nodal_force != 0.0, axis=1)
    return loaded


def _constraint_matrix(points: np.ndarray, nodes: Sequence[int], dofs: Sequence[Sequence[int]], scale: float) -> np.ndarray:
    # Row of a constraint (node at r, direction e) acting on a rigid motion
    # u = t + theta x r:  e.t + (r x e).theta ; r is made dimensionless by `scale`.
    centre = points[list(nodes)].mean(axis=0)
    rows = []
    for node, node_dofs in zip(nodes, dofs):
        r = (points[node] - centre) / scale
        for d in node_dofs:
            e = np.zeros(3)
            e[d - 1] = 1.0
            rows.append(np.concatenate([e, np.cross(r, e)]))
    return np.array(rows)


def choose_supports(case_set: LoadCaseSet, *, nodes: Sequence[int] | None = None) -> Supports:
    """Pick 3-2-1 supports: three far-apart, non-collinear nodes, unloaded if possible.

    Parameters
    ----------
    case_set : LoadCaseSet
    nodes : (3,) int, optional
        0-based node indices to use instead of the automatic choice.

    Returns
    -------
    Supports
        The DOF assignment is the best-conditioned of the nine ways to give B two and
        C one global direction.

    Raises
    ------
    ValueError
        If the candidate nodes are collinear (no determinate support exists).
    """
    mesh = case_set.mesh
    pts = mesh.points
    loaded = loaded_nodes(case_set)
    if nodes is not None:
        abc = tuple(int(n) for n in nodes)
        if len(abc) != 3 or len(set(abc)) != 3:
            raise ValueError(f"support nodes must be three distinct node indices, got {nodes!r}")
        is_loaded = bool(loaded[list(abc)].any())
    else:
        cand = np.flatnonzero(~loaded)
        is_loaded = False
        if len(cand) < 3 or _collinear(pts[cand]):
            LOG.warning("no three non-collinear unloaded nodes: supports will carry load, and the "
                        "solver's reactions will miss the load applied at constrained DOFs")
            cand = np.arange(mesh.n_nodes)
            is_loaded = True
        c = pts[cand]
        a = cand[np.argmax(np.linalg.norm(c - c.mean(axis=0), axis=1))]
        b = cand[np.argmax(np.linalg.norm(c - pts[a], axis=1))]
        ab = pts[b] - pts[a]
        area = np.linalg.norm(np.cross(c - pts[a], ab), axis=1)
        cc = cand[np.argmax(area)]
        abc = (int(a), int(b), int(cc))
    scale = max(float(np.ptp(pts[list(abc)], axis=0).max()), np.finfo(float).tiny)
    best = None
    for pair, single in itertools.product(((1, 2), (1, 3), (2, 3)), (1, 2, 3)):
        dofs = ((1, 2, 3), pair, (single,))
        sv = np.linalg.svd(_constraint_matrix(pts, abc, dofs, scale), compute_uv=False).min()
        if best is None or sv > best[0] + 1e-12:
            best = (sv, dofs)
    assert best is not None
    if best[0] < 1e-6:
        raise ValueError(f"support nodes {abc} are (nearly) collinear: no statically determinate 3-2-1 support")
    return Supports(nodes=abc, dofs=best[1], loaded=is_loaded, condition=float(best[0]))


def _collinear(c: np.ndarray) -> bool:
    if len(c) < 3:
        return True
    centred = c - c.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    return bool(sv[1] <= 1e-9 * max(sv[0], np.finfo(float).tiny))


def thickness_groups(mesh: TargetMesh, *, thickness: float | None) -> list[tuple[float, np.ndarray]]:
    """Group faces by shell thickness: ``[(t in m, (k,) global face indices), ...]``.

    ``thickness`` (m) overrides the mesh's own; without either, DEFAULT_THICKNESS is
    used with a warning, since the loads do not depend on it but the stresses do.
    """
    if thickness is not None:
        if not thickness > 0:
            raise ValueError(f"thickness must be positive, got {thickness!r} m")
        return [(float(thickness), np.arange(mesh.n_faces))]
    if mesh.thickness is None:
        LOG.warning("mesh has no shell thickness; using %g m for every element", DEFAULT_THICKNESS)
        return [(DEFAULT_THICKNESS, np.arange(mesh.n_faces))]
    t = mesh.thickness
    order = np.argsort(t, kind="stable")
    groups: list[tuple[float, list[int]]] = []
    for i in order:
        if groups and abs(t[i] - groups[-1][0]) <= THICKNESS_RTOL * groups[-1][0]:
            groups[-1][1].append(int(i))
        else:
            groups.append((float(t[i]), [int(i)]))
    return [(ti, np.sort(np.array(idx))) for ti, idx in groups]


def material(case_set: LoadCaseSet, overrides: Mapping[str, Any] | None) -> dict[str, float]:
    """Material constants: steel defaults, the mesh's density, then user overrides."""
    mat = dict(STEEL)
    if case_set.mesh.density is not None:
        mat["rho"] = float(case_set.mesh.density)
    for k, v in dict(overrides or {}).items():
        if k not in STEEL:
            raise TypeError(f"unknown material constant {k!r}; known: {sorted(STEEL)}")
        mat[k] = float(v)
    return mat
