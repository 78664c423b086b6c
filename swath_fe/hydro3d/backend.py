"""The hydrodynamic backend interface, and the strip model as a backend.

A backend turns a hull and a set of frequencies into a :class:`HydroResult`:
per frequency, the rigid-body coefficients and exciting forces of modes
2..6 (sway, heave, roll, pitch, yaw) about the origin, and the pressure of
each potential on its panels, with the panels' centres, normals and areas.
Everything downstream of the hydrodynamics in :mod:`swath_fe.hydro3d.analysis3d`
(motions, free-body cut loads, their distribution along x) reads that and
nothing else, so a strip result and a 3D panel result give loads on the same
footing.

Conventions (theory.md): x(t) = Re[X e^{-i w t}]; beam waves toward +y with the
crest at y = 0 at t = 0; normals INTO the body; F_i = int p n_i dS with
generalized normals n4 = y n3 - z n2, n5 = z n1 - x n3, n6 = x n2 - y n1;
F_rad,i = (w^2 A_ij + i w B_ij) xi_j.  Pressures are per unit wave amplitude
(incident, diffracted) or per unit motion amplitude (m, rad) of each mode.

Backends are registered by name in :data:`BACKENDS` (``register_backend``);
the built-in ones are ``"strip"`` (this module) and ``"capytaine"``
(:mod:`swath_fe.hydro3d.capytaine_backend`, optional extra ``[3d]``, found by
:func:`get_backend` in :data:`BUILTIN_BACKENDS` and imported on first use).

May import numpy, :mod:`swath_fe.motions` and the hydro3d package only.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field, replace

import numpy as np

MODES = ("sway", "heave", "roll", "pitch", "yaw")
POTENTIALS = ("incident", "diffracted") + MODES


@dataclass(frozen=True)
class Panels:
    """Panels carrying the pressures of a :class:`HydroResult`.

    Attributes
    ----------
    centres : (n, 3) float, m
        Collocation points (where the pressures are given).
    normals : (n, 3) float
        Unit normals INTO the body.
    areas : (n,) float, m^2
    port : (n,) bool
        Panel on the port demihull (y > 0).
    hs_points : (m, 3) float, m
        Quadrature points for the hydrostatic pressure on the same surface
        (exact for pressures linear in position times linear moment arms).
    hs_weights : (m, 3) float, m^2
        Normal into the body times the area each point stands for.
    hs_port : (m,) bool
    x_extent : (n, 2) float, m, optional
        Each panel's x range, for the distribution of the loads along x
        (a panel straddling a strip boundary is shared by overlap).
    hs_x_extent : (m, 2) float, m, optional
        The x range of each hydrostatic point's panel.
    """

    centres: np.ndarray
    normals: np.ndarray
    areas: np.ndarray
    port: np.ndarray
    hs_points: np.ndarray
    hs_weights: np.ndarray
    hs_port: np.ndarray
    x_extent: np.ndarray | None = None
    hs_x_extent: np.ndarray | None = None

    @property
    def n(self) -> int:
        return int(self.areas.size)


def generalized_normals(points, normals_area) -> np.ndarray:
    """(n, 5) generalized normals (n2, n3, n4, n5, n6) times area of vectors
    ``normals_area`` (n, 3) at ``points`` (n, 3)."""
    x, y, z = points.T
    n1, n2, n3 = normals_area.T
    return np.column_stack([n2, n3, y * n3 - z * n2, z * n1 - x * n3, x * n2 - y * n1])


def mode_shapes(points) -> np.ndarray:
    """(n, 5, 3) displacement of points per unit sway, heave, roll, pitch, yaw
    (theory.md section 1)."""
    x, y, z = np.asarray(points, dtype=float).T
    e = np.zeros((x.size, 5, 3))
    e[:, 0, 1] = 1.0
    e[:, 1, 2] = 1.0
    e[:, 2, 1], e[:, 2, 2] = -z, y
    e[:, 3, 0], e[:, 3, 2] = z, -x
    e[:, 4, 0], e[:, 4, 1] = -y, x
    return e


@dataclass(frozen=True)
class HydroResult:
    """What a backend returns (see the module docstring).

    Attributes
    ----------
    backend : str
    omega : (n_omega,) float, rad/s (sorted)
    added_mass, damping : (n_omega, 5, 5) float (kg, kg m, kg m^2; per s)
    excitation : (n_omega, 5) complex, N and N m per m of wave amplitude
        Froude-Krylov plus diffraction, integrated from the panel pressures.
    froude_krylov : (n_omega, 5) complex
    pressure : (n_omega, 7, n_panels) complex, Pa per unit amplitude
        Of the potentials :data:`POTENTIALS`.
    panels : Panels
    rho, g : float
    seconds : (n_omega,) float
        Wall time of each frequency's solution (one process), s.
    info : dict
    """

    backend: str
    omega: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    excitation: np.ndarray
    froude_krylov: np.ndarray
    pressure: np.ndarray
    panels: Panels
    rho: float
    g: float
    seconds: np.ndarray
    info: dict = field(default_factory=dict)

    def merged(self, other: "HydroResult") -> "HydroResult":
        """Union with the same panels solved at other frequencies."""
        w = np.concatenate([self.omega, other.omega])
        order = np.argsort(w, kind="stable")
        w = w[order]
        keep = np.concatenate([[True], np.diff(w) > 0])
        idx = order[keep]

        def cat(a, b):
            return np.concatenate([a, b])[idx]

        return replace(self, omega=w[keep], added_mass=cat(self.added_mass, other.added_mass),
                       damping=cat(self.damping, other.damping), excitation=cat(self.excitation, other.excitation),
                       froude_krylov=cat(self.froude_krylov, other.froude_krylov),
                       pressure=cat(self.pressure, other.pressure), seconds=cat(self.seconds, other.seconds))


def integrate(panels: Panels, pressure) -> np.ndarray:
    """Generalized forces (..., 5) of pressures (..., n_panels): int p n_i dS."""
    gn = generalized_normals(panels.centres, panels.normals * panels.areas[:, None])
    return np.asarray(pressure) @ gn


def incident_pressure(points, omega, rho, g) -> np.ndarray:
    """(n_omega, n) complex: i w rho phi_I with phi_I = -i (g / w) e^{K z + i K y}
    (beam waves toward +y, unit amplitude, crest at y = 0), deep water."""
    w = np.atleast_1d(np.asarray(omega, dtype=float))[:, None]
    K = w**2 / g
    y, z = points[:, 1][None], points[:, 2][None]
    return rho * g * np.exp(K * z + 1j * K * y)


# ------------------------------------------------------------ strip backend
def strip_result(strips, *, rho: float | None = None, g: float | None = None) -> HydroResult:
    """The strip model's :class:`swath_fe.hydro.strips.StripSolution` as a
    :class:`HydroResult`.

    Each 2D panel of each station becomes a 3D panel of width dx at the
    station (normal without x component); the pitch and yaw pressures are the
    local heave and sway ones times -x and +x (the strip motions heave - x xi5
    and sway + x xi6).  Coefficients and exciting forces are integrated from
    these pressures, i.e. the strip sums of :func:`swath_fe.motions.strip_matrices`.
    """
    sols = strips.solutions
    rho = sols[0].rho if rho is None else rho
    g = sols[0].g if g is None else g
    cen, nrm, area, port, press = [], [], [], [], []
    hp, hw, hport = [], [], []
    from ..motions import hydrostatic_elements

    ext, hext = [], []
    for x, dx, sol in zip(strips.x, strips.dx, sols):
        pan = sol.panels
        npn = pan.n if hasattr(pan, "n") else len(pan.lengths)
        cen.append(np.column_stack([np.full(npn, x), pan.midpoints]))
        nrm.append(np.column_stack([np.zeros(npn), pan.normals]))
        area.append(pan.lengths * dx)
        port.append(np.asarray(pan.positive_side, dtype=bool))
        p = sol.pressure  # (nw, 5, n): incident, diffracted, sway, heave, roll
        p7 = np.concatenate([p, (-x * p[:, 3])[:, None], (x * p[:, 2])[:, None]], axis=1)
        press.append(p7)
        pos, w = hydrostatic_elements(sol.segments)
        hp.append(np.column_stack([np.full(len(pos), x), pos]))
        hw.append(np.column_stack([np.zeros(len(pos)), w * dx]))
        hport.append(pos[:, 0] > 0)
        ext.append(np.tile([x - dx / 2, x + dx / 2], (npn, 1)))
        hext.append(np.tile([x - dx / 2, x + dx / 2], (len(pos), 1)))
    panels = Panels(np.vstack(cen), np.vstack(nrm), np.concatenate(area), np.concatenate(port),
                    np.vstack(hp), np.vstack(hw), np.concatenate(hport), np.vstack(ext), np.vstack(hext))
    pressure = np.concatenate(press, axis=2)
    return from_pressures("strip", strips.omega, pressure, panels, rho, g, np.zeros(strips.omega.size),
                           {"stations": int(len(sols))})


def from_pressures(name, omega, pressure, panels, rho, g, seconds, info) -> HydroResult:
    """Coefficients and forces integrated from the panel pressures."""
    F = integrate(panels, pressure)  # (nw, 7, 5): force i of potential k
    w = np.asarray(omega, dtype=float)
    rad = np.transpose(F[:, 2:, :], (0, 2, 1))  # (nw, i, j): force i per unit mode j
    A = rad.real / (w**2)[:, None, None]
    B = rad.imag / w[:, None, None]
    return HydroResult(backend=name, omega=w, added_mass=A, damping=B, excitation=F[:, 0] + F[:, 1],
                       froude_krylov=F[:, 0], pressure=pressure, panels=panels, rho=float(rho), g=float(g),
                       seconds=np.asarray(seconds, dtype=float), info=dict(info))


# ------------------------------------------------------------ registry
BACKENDS: dict = {}

#: The built-in backends outside this module, imported on first use (Capytaine is an
#: optional extra): name -> (module, name of its factory).  A table rather than a
#: module that registers itself on import: this module imports none of them.
BUILTIN_BACKENDS = {"capytaine": ("swath_fe.hydro3d.capytaine_backend", "make_backend")}


def register_backend(name: str, factory) -> None:
    """Register ``factory(hull, **options) -> object with .solve(omega, ...)``
    under ``name`` (the value of ``[hydro] backend``)."""
    BACKENDS[str(name)] = factory


def get_backend(name: str):
    """The factory registered under ``name``; ValueError naming the known
    ones otherwise."""
    if name not in BACKENDS and name in BUILTIN_BACKENDS:
        module, factory = BUILTIN_BACKENDS[name]
        BACKENDS[name] = getattr(importlib.import_module(module), factory)
    if name not in BACKENDS:
        raise ValueError(f"[hydro] backend = {name!r}: unknown backend; the backends are {sorted(set(BACKENDS) | {'strip', 'capytaine'})}")
    return BACKENDS[name]
