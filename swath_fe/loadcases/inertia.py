"""Inertia loads of the rigid-body motions, and the mass models they act on.

Inertia (theory.md section 4): a point of mass m carries the d'Alembert force plus the
dynamic part of gravity in body axes,

    f = m (-a + g_b),   a = -omega^2 s,   s = t + theta x r,   g_b = (g xi5, -g xi4, 0),

with ``t = (0, xi2, xi3)`` and ``theta = (xi4, xi5, xi6)`` (2D: ``xi5 = xi6 = 0``; 3D:
the 3D backend's motions, modes 2..6).  The static weight ``m (0, 0, -g)`` and the
static buoyancy ``-rho g z`` are excluded by default (they balance each other for a
floating hull and an FE user usually has them in a separate still-water case);
:func:`swath_fe.loadcases.mapping.build_load_cases` adds both with
``include_static=True``.

The masses are the analysis' mass model as point masses
(:meth:`swath_fe.response_models.ResponseModel.mass_points`) or
the target's own (:func:`mesh_nodal_masses`).

Imports: numpy, :mod:`.section_data` and :mod:`.container`.
"""

from __future__ import annotations

import numpy as np

from .container import TargetMesh
from .section_data import FrequencyData, as_points, frequency_data


def rigid_displacement(fd: FrequencyData, points: np.ndarray):
    """(n_omega, n, 3) complex displacement s and (n_omega, 3) dynamic gravity g_b."""
    xi = fd.rao
    x, y, z = points.T
    xi2, xi3, xi4, xi5, xi6 = (xi[:, k][:, None] for k in range(5))
    s = np.stack([xi5 * z - xi6 * y, xi2 + xi6 * x - xi4 * z, xi3 + xi4 * y - xi5 * x], axis=-1)
    gb = np.stack([fd.g * xi[:, 3], -fd.g * xi[:, 2], np.zeros(xi.shape[0], dtype=complex)], axis=-1)
    return s, gb


def inertia_forces(fd: FrequencyData, points: np.ndarray, masses: np.ndarray) -> np.ndarray:
    """(n_omega, n, 3) complex, N per m of wave amplitude: ``m (-a + g_b)`` of point
    masses ``masses`` (n,) kg at ``points`` (n, 3) m (see :func:`inertia_loads`)."""
    s, gb = rigid_displacement(fd, points)
    w2 = (fd.omega**2)[:, None, None]
    return masses[None, :, None] * (w2 * s + gb[:, None, :])


def inertia_loads(analysis, node_points, node_masses, *, omega=None, model: str = "strip",
                  analysis_3d=None) -> np.ndarray:
    """Nodal inertia and dynamic-gravity forces per unit wave amplitude.

    ``f = m (-a + g_b)`` with the rigid-body acceleration ``a = -omega^2 s`` at each
    node (``s = (z xi5 - y xi6, xi2 - z xi4 + x xi6, xi3 + y xi4 - x xi5)``; 2D model:
    sway, heave, roll only) and ``g_b = (g xi5, -g xi4, 0)``.  Static weight and
    buoyancy are not included (see :func:`~swath_fe.loadcases.mapping.build_load_cases`, ``include_static``).

    Parameters
    ----------
    analysis : Analysis
    node_points : (n, 3) float, m
    node_masses : (n,) float, kg
    omega : (n_omega,) float, rad/s, optional (default: the analysis grid)
    model : {'strip', '2d', '3d'}
    analysis_3d : Analysis3D, optional
        The 3D backend's analysis, for ``model='3d'`` (its motions, modes 2..6).

    Returns
    -------
    (n_omega, n, 3) complex, N per m of wave amplitude
    """
    pts = as_points(node_points, "node_points")
    m = np.asarray(node_masses, dtype=float).reshape(-1)
    if m.size != pts.shape[0]:
        raise ValueError(f"node_masses has length {m.size} but node_points has {pts.shape[0]} rows")
    if not np.all(np.isfinite(m)) or np.any(m < 0):
        raise ValueError("node_masses must be finite and >= 0 kg")
    return inertia_forces(frequency_data(analysis, omega, model=model, analysis_3d=analysis_3d), pts, m)


def mesh_nodal_masses(mesh: TargetMesh) -> tuple[np.ndarray, str]:
    """The target's own nodal masses: its lumped ``nodal_mass`` (structure plus
    outfit) if given, else ``density x thickness x area`` of each face shared
    equally among its nodes."""
    if mesh.nodal_mass is not None:
        return np.asarray(mesh.nodal_mass, dtype=float), "nodal_mass"
    if mesh.density is None or mesh.thickness is None:
        raise ValueError("masses='mesh' needs the target's nodal_mass, or its density and shell thickness")
    m = np.zeros(mesh.n_nodes)
    fm = mesh.density * np.asarray(mesh.thickness) * mesh.face_areas
    for _, conn, sl in mesh.iter_blocks():
        np.add.at(m, conn.ravel(), np.repeat(fm[sl] / conn.shape[1], conn.shape[1]))
    return m, "density_thickness_area"
