"""A 3D backend's panel pressures at points of an FE target mesh.

The total linear pressure per unit wave amplitude at a wetted point (x, y, z)
(theory.md section 2, the same sum as the strip mapping in
:mod:`swath_fe.loadcases.pressure`, with the 3D potentials)::

    p = rho g exp(K z + i K y)                      incident, ANALYTIC at the point
      + p_D(panel)                                  diffraction
      + sum_j xi_j p_j(panel)                       radiation, j = sway .. yaw
      - rho g (xi3 + y xi4 - x xi5)                 hydrostatic change, at the point

where ``panel`` is the 3D panel that carries the point: the nearest panel
centre among those whose outward normal faces the same way as the point's
(cosine >= 0; a point on one face of a thin strut takes that face's panel,
not the opposite face's), or simply the nearest centre without a normal.
The potentials' pressures are piecewise constant on the panels (Capytaine's
collocation method is), so nearest-panel is the consistent interpolation of
them; the incident and hydrostatic parts are exact at the point.  Points above
the calm waterline (z > 0) get zero, as in the strip mapping.

``xi`` are the 3D motions (modes 2..6, m and rad per m of wave amplitude) of
:func:`swath_fe.hydro3d.analysis3d.solve_motions`.  Positive ``p`` pushes INTO
the hull (the load-case container's sign).

May import numpy, scipy.spatial and the hydro3d module backend.
"""

from __future__ import annotations

import numpy as np

from .backend import MODES, HydroResult

#: One line for a load-case set's metadata: how :func:`pressure_at` maps the 3D pressures.
MAPPING_RULE_3D = (
    "3D panel solution: incident pressure analytic at the point; diffraction and radiation pressures of the "
    "nearest 3D panel whose outward normal faces the point's way (piecewise constant, as the collocation "
    "solution is); radiation weighted by the 3D motions (sway, heave, roll, pitch, yaw); hydrostatic "
    "-rho g (xi3 + y xi4 - x xi5) at the point; zero above z = 0"
)

#: The parts of :func:`pressure_at` with ``components=True``.
PRESSURE_PARTS_3D = ("incident", "diffraction") + MODES + ("hydrostatic",)
_K_NEAREST = 12  # candidates for the normal test; a strut face has its own panels among them
_FAR_PANELS = 3.0  # a point farther than this many panel sizes from its panel counts as far


def panel_of_points(hydro: HydroResult, points, normals=None):
    """Index of the panel that carries each point and the distance to its centre.

    Parameters
    ----------
    hydro : HydroResult
    points : (n, 3) float, m
    normals : (n, 3) float, optional
        OUTWARD normals at the points (the FE convention); panels facing the
        other way are skipped when a same-facing one is among the nearest.

    Returns
    -------
    index : (n,) int
    distance : (n,) float, m
    """
    from scipy.spatial import cKDTree

    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    pan = hydro.panels
    tree = cKDTree(pan.centres)
    k = min(_K_NEAREST, pan.n)
    d, i = tree.query(pts, k=k)
    d, i = d.reshape(len(pts), k), i.reshape(len(pts), k)
    if normals is not None:
        nq = np.asarray(normals, dtype=float).reshape(-1, 3)
        out_panel = -pan.normals[i]  # the panels' normals point into the body
        facing = np.einsum("nkc,nc->nk", out_panel, nq) >= 0.0
        # the nearest same-facing candidate; the nearest one when none faces the same way
        score = np.where(facing, d, d + np.inf)
        none = ~facing.any(axis=1)
        score[none] = d[none]
        j = np.argmin(score, axis=1)
    else:
        j = np.zeros(len(pts), dtype=int)
    rows = np.arange(len(pts))
    return i[rows, j], d[rows, j]


def pressure_at(hydro: HydroResult, rao, points, normals=None, *, components: bool = False, return_far: bool = False):
    """Total pressure (n_omega, n) complex at ``points`` (see the module docstring).

    Parameters
    ----------
    hydro : HydroResult
        The 3D backend's solution at the frequencies wanted.
    rao : (n_omega, 5) complex
        Motions xi2..xi6 at those frequencies (m, rad per m of wave amplitude).
    points : (n, 3) float, m
    normals : (n, 3) float, optional
        Outward normals at the points.
    components : bool
        Also return ``{part: (n_omega, n)}`` for :data:`PRESSURE_PARTS_3D` and 'total'.
    return_far : bool
        Also return the (n,) bool mask of wet points farther than three panel
        sizes from the centre of their panel (the FE mesh does not follow the
        3D hull there).

    Returns
    -------
    (n_omega, n) complex, Pa per m of wave amplitude; or (total, parts); and
    the far mask with ``return_far``.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    xi = np.asarray(rao, dtype=complex)
    w = np.asarray(hydro.omega, dtype=float)
    if xi.shape != (w.size, 5):
        raise ValueError(f"rao has shape {xi.shape}, expected ({w.size}, 5) for the backend's frequencies")
    nw, n = w.size, len(pts)
    rho, g = hydro.rho, hydro.g
    total = np.zeros((nw, n), dtype=complex)
    parts = {k: np.zeros((nw, n), dtype=complex) for k in PRESSURE_PARTS_3D} if components else None
    far = np.zeros(n, dtype=bool)
    wet = np.flatnonzero(pts[:, 2] <= 0.0)
    if wet.size:
        q = pts[wet]
        idx, dist = panel_of_points(hydro, q, None if normals is None else np.asarray(normals, float).reshape(-1, 3)[wet])
        size = np.sqrt(hydro.panels.areas[idx])
        far[wet] = dist > _FAR_PANELS * size
        x, y, z = q.T
        K = (w**2 / g)[:, None]
        p_inc = rho * g * np.exp(K * z[None] + 1j * K * y[None])
        P = hydro.pressure[:, :, idx]  # (nw, 7, m): incident, diffracted, sway .. yaw at the panels
        p_rad = xi[:, :, None] * P[:, 2:, :]  # (nw, 5, m)
        p_hs = -rho * g * (xi[:, 1][:, None] + xi[:, 2][:, None] * y[None] - xi[:, 3][:, None] * x[None])
        total[:, wet] = p_inc + P[:, 1] + p_rad.sum(axis=1) + p_hs
        if components:
            parts["incident"][:, wet] = p_inc
            parts["diffraction"][:, wet] = P[:, 1]
            for k, m in enumerate(MODES):
                parts[m][:, wet] = p_rad[:, k]
            parts["hydrostatic"][:, wet] = p_hs
    out = total
    if components:
        parts["total"] = total
        out = (total, parts)
    return (out, far) if return_far else out


def panel_total_pressure(hydro: HydroResult, rao) -> np.ndarray:
    """(n_omega, n_panels) complex: the same total pressure on the backend's
    own panels (incident and hydrostatic at the collocation points), for the
    panel integral that a mapping is checked against."""
    pan = hydro.panels
    x, y, z = pan.centres.T
    xi = np.asarray(rao, dtype=complex)
    K = (np.asarray(hydro.omega) ** 2 / hydro.g)[:, None]
    p_inc = hydro.rho * hydro.g * np.exp(K * z[None] + 1j * K * y[None])
    p_rad = np.einsum("wj,wjn->wn", xi, hydro.pressure[:, 2:, :])
    p_hs = -hydro.rho * hydro.g * (xi[:, 1][:, None] + xi[:, 2][:, None] * y[None] - xi[:, 3][:, None] * x[None])
    return p_inc + hydro.pressure[:, 1] + p_rad + p_hs
