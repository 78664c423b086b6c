"""3D panel-method backend on Capytaine (optional extra: ``pip install '.[3d]'``).

The wetted surface is the project's own panel mesh
(:func:`swath_fe.hydro3d.mesh.build_panel_mesh`, any CAD twin hull), passed to
Capytaine as the port half of a ``ReflectionSymmetricMesh`` about y = 0 (the
influence matrices become two half-size blocks), with a waterplane lid inside
each strut for the removal of irregular frequencies, and solved with
Capytaine's direct (potential) boundary integral equation: its default
indirect (source) method came out 1-6 % low on SWATH 4 and converged slowly.

Capytaine's conventions, checked against the project's (theory.md):

* time factor e^{-i w t}: the same;
* incident potential phi_I = -i (g / w) e^{k z} e^{i k (x cos b + y sin b)}:
  with b = pi / 2 it is the project's beam wave toward +y with the crest at
  y = 0 (``capytaine.bem.airy_waves``);
* pressure p = i w rho phi: the same;
* normals point OUT of the body, and its forces are -int p (dof . n) dS:
  with the project's inward normals that is int p n_i dS, the same;
* radiation condition d phi / dn = -i w (dof . n) per unit motion amplitude,
  and A = Re F / w^2, B = Im F / w: the same definitions as the project's;
* rigid-body dofs about the origin: rotations right-handed about x, y, z,
  i.e. modes 4, 5, 6 of theory.md.

The Froude-Krylov forces of this backend and the strip backend agree within
0.1 % (``tests/test_hydro3d.py``), which checks axes, phases and signs.

May import numpy, capytaine (lazily, the optional extra ``[3d]``) and the hydro3d
modules backend, mesh and parallel.
"""

from __future__ import annotations

import logging
import math
import os
import time

import numpy as np

from .backend import MODES, Panels, from_pressures
from .mesh import DEFAULT_PANELS, PanelMesh, build_panel_mesh

LOG = logging.getLogger(__name__)

DOF_NAMES = {"sway": "Sway", "heave": "Heave", "roll": "Roll", "pitch": "Pitch", "yaw": "Yaw"}


def _cpu() -> float:
    """CPU seconds of this process (user + system): less sensitive than the
    wall time to other jobs on a shared machine."""
    t = os.times()
    return t.user + t.system


def require_capytaine():
    """Import Capytaine, or raise ImportError with the install hint."""
    try:
        import capytaine  # noqa: F401
    except ImportError as exc:  # pragma: no cover - exercised by monkeypatching in tests
        raise ImportError(
            "[hydro] backend = \"capytaine\" needs the optional dependency capytaine: "
            "install it with pip install 'swath-fe[3d]' (or pip install -e '.[3d]' in the source tree)"
        ) from exc
    # Capytaine logs mesh-quality notes (non-coplanar quads of a curved
    # hull, lid normals flipped) at WARNING; they are expected here.
    logging.getLogger("capytaine").setLevel(logging.ERROR)
    import capytaine

    return capytaine


def _faces_list(faces):
    return [list(f[:3]) if f[2] == f[3] else list(f) for f in np.asarray(faces)]


def make_body(pm: PanelMesh, *, lid: bool = True):
    """Capytaine FloatingBody of a :class:`PanelMesh` (both demihulls by
    reflection), rigid-body dofs about the origin, optional lid."""
    cpt = require_capytaine()
    half = cpt.Mesh(pm.vertices, _faces_list(pm.faces), name="port demihull", auto_check=False)
    mesh = cpt.ReflectionSymmetricMesh(half, plane="xOz", name="wetted hull")
    lid_mesh = None
    if lid and len(pm.lid_faces):
        lh = cpt.Mesh(pm.lid_vertices, _faces_list(pm.lid_faces), name="port lid", auto_check=False)
        lid_mesh = cpt.ReflectionSymmetricMesh(lh, plane="xOz", name="lid")
    dofs = cpt.rigid_body_dofs(only=tuple(DOF_NAMES.values()), rotation_center=(0.0, 0.0, 0.0))
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid_mesh, dofs=dofs, name="hull")


def panels_of(body, pm: PanelMesh) -> Panels:
    """The body's panels (Capytaine's own centres, areas and normals, turned
    into the body) and the exact hydrostatic quadrature of the same faces."""
    m = body.mesh
    if m.nb_faces != 2 * pm.n_faces:
        raise RuntimeError(f"capytaine changed the panel mesh: {m.nb_faces} faces for {2 * pm.n_faces}")
    c = np.asarray(m.faces_centers)
    n = -np.asarray(m.faces_normals)
    a = np.asarray(m.faces_areas)
    port = c[:, 1] > 0
    # Hydrostatic quadrature: the two triangles of each quad, three edge
    # midpoints each (exact for quadratics on flat triangles).
    v, f = pm.vertices, pm.faces
    pts, wts = [], []
    for tri in ((0, 1, 2), (0, 2, 3)):
        p = [v[f[:, k]] for k in tri]
        nA = -0.5 * np.cross(p[1] - p[0], p[2] - p[0])  # into the body
        for mid in ((p[0] + p[1]) / 2, (p[1] + p[2]) / 2, (p[2] + p[0]) / 2):
            pts.append(mid)
            wts.append(nA / 3.0)
    hp = np.vstack(pts)
    hw = np.vstack(wts)
    mirror = np.array([1.0, -1.0, 1.0])
    xs = v[f][:, :, 0]
    ext = np.column_stack([xs.min(axis=1), xs.max(axis=1)])
    hext = np.tile(ext, (6, 1))  # the six points of each face, in the order built above
    return Panels(c, n, a, port, np.vstack([hp, hp * mirror]), np.vstack([hw, hw * mirror]),
                  np.concatenate([np.ones(len(hp), bool), np.zeros(len(hp), bool)]),
                  np.vstack([ext, ext]), np.vstack([hext, hext]))


class CapytaineBackend:
    """3D backend (see the module docstring).

    Parameters
    ----------
    hull : swath_fe.geometry.Hull
    panels : int
        Target face count of the wetted mesh (both demihulls).
    rho, g : float
    lid : bool
        Waterplane lid for the irregular frequencies.
    method : {'direct', 'indirect'}
    precision : {'float64', 'float32'}
        Floating-point precision of Capytaine's Green function and linear
        solver.  Measured on SWATH 4 at 4,864 panels: float32 is no faster
        here (8.5 against 9.0 CPU s per frequency; the Green-function
        evaluation, not the arithmetic, dominates) and changes the loads by
        under 1e-4, so the default stays float64.
    """

    name = "capytaine"

    def __init__(self, hull, *, panels: int = DEFAULT_PANELS, rho: float = 1025.0, g: float = 9.81,
                 lid: bool = True, method: str = "direct", mesh: PanelMesh | None = None,
                 precision: str = "float64"):
        require_capytaine()
        if method not in ("direct", "indirect"):
            raise ValueError(f"[hydro] method = {method!r}: expected 'direct' or 'indirect'")
        self.mesh = mesh if mesh is not None else build_panel_mesh(hull, panels)
        if precision not in ("float64", "float32"):
            raise ValueError(f"capytaine backend: precision = {precision!r}: expected 'float64' or 'float32'")
        self.rho, self.g, self.lid, self.method = float(rho), float(g), bool(lid), method
        self.precision = precision
        self._body = None
        self._solver = None

    def _setup(self):
        if self._body is None:
            cpt = require_capytaine()
            self._body = make_body(self.mesh, lid=self.lid)
            gf = cpt.Delhommeau(floating_point_precision=self.precision)
            self._solver = cpt.BEMSolver(green_function=gf, method=self.method)
            self.panels = panels_of(self._body, self.mesh)
        return self._body, self._solver

    def solve_one(self, omega: float):
        """Pressures (7, n_panels) of the potentials at one frequency, the
        wall time and the CPU time of this process, s.

        The seven problems share one frequency, so Capytaine's engine builds
        the influence matrices and LU-factorises them once, for the first
        problem, and reuses them from its cache for the other six (about 8 %
        of the time is then the six back-substitutions).
        """
        cpt = require_capytaine()
        body, solver = self._setup()
        t0 = time.perf_counter()
        c0 = _cpu()
        w = float(omega)
        kw = dict(body=body, omega=w, rho=self.rho, g=self.g, water_depth=np.inf)
        out = np.zeros((2 + len(MODES), body.mesh.nb_faces), dtype=complex)
        pbs = [cpt.DiffractionProblem(wave_direction=math.pi / 2, **kw)]
        pbs += [cpt.RadiationProblem(radiating_dof=DOF_NAMES[m], **kw) for m in MODES]
        for k, pb in enumerate(pbs):
            res = solver.solve(pb, keep_details=True, _check_wavelength=False)
            out[1 + k] = np.asarray(res.pressure)[body.hull_mask]
        out[0] = cpt.bem.airy_waves.airy_waves_pressure(body.mesh.faces_centers, pbs[0])
        return out, time.perf_counter() - t0, _cpu() - c0

    def solve(self, omega, *, workers: int | None = None, callback=None, scheduler=None):
        """:class:`HydroResult` at the frequencies ``omega`` (rad/s).

        Frequencies are independent tasks: ``workers`` > 1 runs them on a
        local process pool, ``scheduler`` (a dask.distributed Client) on a
        Dask cluster.  ``callback(done, total)`` reports progress.
        """
        w = np.sort(np.atleast_1d(np.asarray(omega, dtype=float)))
        if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"capytaine backend: frequencies must be positive and finite, got {omega!r}")
        self._setup()
        from .parallel import map_frequencies

        results = map_frequencies(self, w, workers=workers, callback=callback, scheduler=scheduler)
        pressure = np.stack([r[0] for r in results])
        secs = np.array([r[1] for r in results])
        info = {"cpu_seconds": [float(r[2]) for r in results],"panels": int(self.panels.n), "lid_panels": int(2 * len(self.mesh.lid_faces)),
                "method": self.method, "stations": int(self.mesh.n_stations)}
        return from_pressures(self.name, w, pressure, self.panels, self.rho, self.g, secs, info)

    def __getstate__(self):
        # The Capytaine body and solver are rebuilt in each worker.
        d = dict(self.__dict__)
        d["_body"] = None
        d["_solver"] = None
        d.pop("panels", None)
        return d


def make_backend(hull, **options):
    """The ``"capytaine"`` backend of :func:`swath_fe.hydro3d.backend.get_backend`:
    ``CapytaineBackend(hull, **options)``."""
    return CapytaineBackend(hull, **options)
