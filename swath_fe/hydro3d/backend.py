"""The hydrodynamic backend interface, and the strip model as a backend.

A backend turns a hull and a set of frequencies into a :class:`HydroResult`:
per frequency, the rigid-body coefficients and exciting forces of modes
2..6 (sway, heave, roll, pitch, yaw) about the origin, and the pressure of
each potential on its panels, with the panels' centres, normals and areas.
Everything downstream of the hydrodynamics in :mod:`swath_fe.hydro3d.analysis3d`
(motions, free-body cut loads, their distribution along x) reads that and
nothing else, so a strip result and a 3D panel result give loads on the same
footing.

Conventions (theory.md): x(t) = Re[X e^{-i w t}]; waves of heading b (deg, the
direction they travel toward, from +x toward +y: Capytaine's wave_direction; 90 =
beam waves toward +y) with the crest at the origin at t = 0; normals INTO the body; F_i = int p n_i dS with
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

from ..validators import headings as validate_headings

MODES = ("sway", "heave", "roll", "pitch", "yaw")
POTENTIALS = ("incident", "diffracted") + MODES
#: The six rigid-body modes of a backend that radiates surge (``HydroResult.surge_pressure``), in the order
#: of the 6 x 6 systems of :mod:`swath_fe.hydro3d.analysis3d`: the five modes of :data:`MODES` first (so the
#: indices of sway .. yaw are those of every 5-mode array) and surge LAST.
MODES_6 = MODES + ("surge",)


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


def generalized_normals_6(points, normals_area) -> np.ndarray:
    """(n, 6) generalized normals in the order of :data:`MODES_6`: (n2, n3, n4,
    n5, n6, n1) times area of vectors ``normals_area`` (n, 3) at ``points`` (n, 3)."""
    return np.column_stack([generalized_normals(points, normals_area), np.asarray(normals_area)[:, 0]])


def mode_shapes_6(points) -> np.ndarray:
    """(n, 6, 3) displacement of points per unit mode of :data:`MODES_6`
    (sway, heave, roll, pitch, yaw, surge): :func:`mode_shapes` and the unit
    surge (1, 0, 0)."""
    e5 = mode_shapes(points)
    e = np.zeros((e5.shape[0], 6, 3))
    e[:, :5] = e5
    e[:, 5, 0] = 1.0
    return e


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

    A result holds one or several wave headings (``headings``, deg, the
    direction the waves travel toward from +x toward +y, Capytaine's
    ``wave_direction``; 90 = beam seas toward +y).  The radiation quantities
    do not depend on the heading.  The single-heading attributes
    ``excitation``, ``froude_krylov`` and ``pressure`` always keep the shapes
    below and hold the FIRST heading, ``headings[0]`` (so that a one-heading
    result, the default, is exactly what it was before headings existed); the
    ``heading_*`` arrays carry every heading and are None when there is only
    one (use :meth:`by_heading` for the heading axis in either case, and
    :meth:`at_heading` for the one-heading result of any heading).

    Attributes
    ----------
    backend : str
    omega : (n_omega,) float, rad/s (sorted)
    added_mass, damping : (n_omega, 5, 5) float (kg, kg m, kg m^2; per s)
    excitation : (n_omega, 5) complex, N and N m per m of wave amplitude
        Froude-Krylov plus diffraction, integrated from the panel pressures,
        at ``headings[0]``.
    froude_krylov : (n_omega, 5) complex, at ``headings[0]``
    pressure : (n_omega, 7, n_panels) complex, Pa per unit amplitude
        Of the potentials :data:`POTENTIALS` (incident and diffracted at
        ``headings[0]``).
    panels : Panels
    rho, g : float
    seconds : (n_omega,) float
        Wall time of each frequency's solution (one process), s.
    info : dict
    headings : (n_h,) float, deg
        Distinct, finite; default ``[90.0]``.
    heading_excitation, heading_froude_krylov : (n_omega, n_h, 5) complex or None
        As ``excitation`` and ``froude_krylov`` at every heading (None when n_h = 1).
    heading_pressure : (n_omega, n_h, 2, n_panels) complex or None, Pa per m of wave amplitude
        The incident and diffracted pressures at every heading (None when n_h = 1).
    surge_pressure : (n_omega, n_panels) complex or None, Pa per m of surge
        The radiation pressure of unit surge, from a backend that radiates it
        (Capytaine); None for a backend without surge (the strip model, whose
        panels have no x normals).  Heading-free, like the other radiation
        rows; the surge coefficients and exciting forces are integrated from
        it and the other pressures (:func:`swath_fe.hydro3d.analysis3d.system_6`).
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
    headings: np.ndarray = field(default_factory=lambda: np.array([90.0]))
    heading_excitation: np.ndarray | None = None
    heading_froude_krylov: np.ndarray | None = None
    heading_pressure: np.ndarray | None = None
    surge_pressure: np.ndarray | None = None

    def __post_init__(self):
        h = np.atleast_1d(np.asarray(self.headings, dtype=float))
        object.__setattr__(self, "headings", check_headings(h, "HydroResult headings"))
        if self.surge_pressure is not None:
            want = (np.shape(self.omega)[0], np.shape(self.pressure)[-1])
            if np.shape(self.surge_pressure) != want:
                raise ValueError(f"HydroResult: surge_pressure must be (n_omega, n_panels) = {want}, "
                                 f"got {np.shape(self.surge_pressure)}")
        n_w, n_h = np.shape(self.omega)[0], h.size
        arrays = (self.heading_excitation, self.heading_froude_krylov, self.heading_pressure)
        if n_h == 1:
            if any(a is not None for a in arrays):
                raise ValueError("HydroResult: the heading_* arrays are for several headings; one heading "
                                 "lives in excitation, froude_krylov and pressure")
            return
        want = ((n_w, n_h, len(MODES)), (n_w, n_h, len(MODES)), (n_w, n_h, 2, np.shape(self.pressure)[-1]))
        got = tuple(None if a is None else np.shape(a) for a in arrays)
        if got != want:
            raise ValueError(f"HydroResult with {n_h} headings and {n_w} frequencies: heading_excitation, "
                             f"heading_froude_krylov, heading_pressure must be {want}, got {got}")

    @property
    def n_headings(self) -> int:
        return int(self.headings.size)

    def by_heading(self, name: str) -> np.ndarray:
        """``"excitation"``, ``"froude_krylov"`` ((n_omega, n_h, 5) complex) or
        ``"pressure"`` ((n_omega, n_h, 2, n_panels): incident, diffracted) with
        the heading axis, whatever the number of headings."""
        one = {"excitation": lambda: self.excitation[:, None], "froude_krylov": lambda: self.froude_krylov[:, None],
               "pressure": lambda: self.pressure[:, None, :2]}
        if name not in one:
            raise ValueError(f"HydroResult.by_heading: unknown quantity {name!r}; expected one of {sorted(one)}")
        many = getattr(self, "heading_" + name)
        return one[name]() if many is None else many

    def heading_index(self, heading: float) -> int:
        """Index of ``heading`` (deg) in ``headings`` (within 1e-9 deg, and
        modulo 360); ValueError naming the headings otherwise."""
        d = (self.headings - float(heading) + 180.0) % 360.0 - 180.0
        k = int(np.argmin(np.abs(d)))
        if not abs(d[k]) <= 1e-9:
            raise ValueError(f"heading {heading!r} deg was not solved; the result has {self.headings.tolist()} deg")
        return k

    def at_heading(self, heading: float) -> "HydroResult":
        """The one-heading result of ``heading`` (deg, one of ``headings``):
        its ``excitation``, ``froude_krylov`` and the incident and diffracted
        rows of ``pressure`` are those of that heading, the radiation rows
        and coefficients unchanged."""
        k = self.heading_index(heading)
        if self.n_headings == 1:
            return self
        p = self.pressure.copy()
        p[:, :2] = self.heading_pressure[:, k]
        return replace(self, excitation=self.heading_excitation[:, k].copy(),
                       froude_krylov=self.heading_froude_krylov[:, k].copy(), pressure=p,
                       headings=self.headings[k:k + 1].copy(), heading_excitation=None,
                       heading_froude_krylov=None, heading_pressure=None)

    def select(self, idx) -> "HydroResult":
        """The result at the frequencies ``omega[idx]`` (every array along omega)."""
        idx = np.asarray(idx)

        def sub(a):
            return None if a is None else a[idx]

        return replace(self, omega=self.omega[idx], added_mass=self.added_mass[idx], damping=self.damping[idx],
                       excitation=self.excitation[idx], froude_krylov=self.froude_krylov[idx],
                       pressure=self.pressure[idx], seconds=self.seconds[idx],
                       heading_excitation=sub(self.heading_excitation),
                       heading_froude_krylov=sub(self.heading_froude_krylov),
                       heading_pressure=sub(self.heading_pressure), surge_pressure=sub(self.surge_pressure))

    def merged(self, other: "HydroResult") -> "HydroResult":
        """Union with the same panels solved at other frequencies (and the same headings)."""
        if self.headings.shape != other.headings.shape or np.any(self.headings != other.headings):
            raise ValueError(f"HydroResult.merged: headings {self.headings.tolist()} and "
                             f"{other.headings.tolist()} deg differ")
        if (self.surge_pressure is None) != (other.surge_pressure is None):
            raise ValueError("HydroResult.merged: one result radiates surge and the other does not")
        w = np.concatenate([self.omega, other.omega])
        order = np.argsort(w, kind="stable")
        w = w[order]
        keep = np.concatenate([[True], np.diff(w) > 0])
        idx = order[keep]

        def cat(a, b):
            return None if a is None else np.concatenate([a, b])[idx]

        return replace(self, omega=w[keep], added_mass=cat(self.added_mass, other.added_mass),
                       damping=cat(self.damping, other.damping), excitation=cat(self.excitation, other.excitation),
                       froude_krylov=cat(self.froude_krylov, other.froude_krylov),
                       pressure=cat(self.pressure, other.pressure), seconds=cat(self.seconds, other.seconds),
                       heading_excitation=cat(self.heading_excitation, other.heading_excitation),
                       heading_froude_krylov=cat(self.heading_froude_krylov, other.heading_froude_krylov),
                       heading_pressure=cat(self.heading_pressure, other.heading_pressure),
                       surge_pressure=cat(self.surge_pressure, other.surge_pressure))


def check_headings(headings, where: str = "headings") -> np.ndarray:
    """(n_h,) float deg: non-empty, finite, in [0, 360) and distinct
    (:func:`swath_fe.validators.headings`); ValueError naming ``where`` and the value otherwise."""
    return np.array(validate_headings(headings, name=where), dtype=float)


def heading_cos_sin(heading_deg) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of headings in degrees, exact (0, +-1) at multiples of 90
    deg, so that beam and head/following waves carry no round-off x or y
    dependence (np.cos(pi / 2) is 6e-17, not 0)."""
    b = np.asarray(heading_deg, dtype=float)
    c, s = np.cos(np.radians(b)), np.sin(np.radians(b))
    q = np.mod(b, 90.0) == 0.0
    if np.any(q):
        k = np.mod(np.round(b / 90.0).astype(int), 4)
        c = np.where(q, np.array([1.0, 0.0, -1.0, 0.0])[k], c)
        s = np.where(q, np.array([0.0, 1.0, 0.0, -1.0])[k], s)
    return c, s


def integrate(panels: Panels, pressure) -> np.ndarray:
    """Generalized forces (..., 5) of pressures (..., n_panels): int p n_i dS."""
    gn = generalized_normals(panels.centres, panels.normals * panels.areas[:, None])
    return np.asarray(pressure) @ gn


def incident_pressure(points, omega, rho, g, heading=90.0) -> np.ndarray:
    """Incident-wave pressure of unit amplitude, deep water.

    p_I = i w rho phi_I = rho g e^{K z + i K (x cos b + y sin b)} with
    phi_I = -i (g / w) e^{K z + i K (x cos b + y sin b)}, K = w^2 / g, time
    factor e^{-i w t} (theory.md): the elevation is
    cos(K (x cos b + y sin b) - w t), a crest at the origin at t = 0, waves
    travelling toward the heading b (deg, from +x toward +y).  This is
    Capytaine's ``capytaine.bem.airy_waves.airy_waves_pressure`` with
    ``wave_direction`` = b in radians (checked in tests/test_hydro3d_headings.py).

    Parameters
    ----------
    points : (n, 3) float, m
    omega : (n_omega,) float, rad/s
    rho, g : float
    heading : float or (n_h,) float, deg
        90 (the default) is the beam sea toward +y of the strip model.

    Returns
    -------
    (n_omega, n) complex for a scalar heading, (n_omega, n_h, n) for a
    sequence; Pa per m of wave amplitude.
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))[:, None, None]
    K = w**2 / g
    pts = np.asarray(points, dtype=float)
    x, y, z = pts[:, 0][None, None], pts[:, 1][None, None], pts[:, 2][None, None]
    c, s = heading_cos_sin(np.atleast_1d(heading))
    c, s = c[None, :, None], s[None, :, None]
    p = rho * g * np.exp(K * z + 1j * K * (x * c + y * s))
    return p[:, 0] if np.ndim(heading) == 0 else p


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
    cen, nrm, area, port = [], [], [], []
    hp, hw, hport = [], [], []
    from ..motions import hydrostatic_elements

    ext, hext = [], []
    counts = [pan.n if hasattr(pan, "n") else len(pan.lengths) for pan in (sol.panels for sol in sols)]
    # filled in place, station by station: a list of per-station copies and
    # their concatenation would hold the (n_omega, 7, n_panels) pressures twice
    pressure = np.empty((strips.omega.size, 7, int(np.sum(counts))), dtype=complex)
    end = np.cumsum(counts)
    for x, dx, sol, npn, stop in zip(strips.x, strips.dx, sols, counts, end):
        pan = sol.panels
        at = slice(stop - npn, stop)
        cen.append(np.column_stack([np.full(npn, x), pan.midpoints]))
        nrm.append(np.column_stack([np.zeros(npn), pan.normals]))
        area.append(pan.lengths * dx)
        port.append(np.asarray(pan.positive_side, dtype=bool))
        p = sol.pressure  # (nw, 5, n): incident, diffracted, sway, heave, roll
        pressure[:, :5, at] = p
        pressure[:, 5, at] = -x * p[:, 3]
        pressure[:, 6, at] = x * p[:, 2]
        pos, w = hydrostatic_elements(sol.segments)
        hp.append(np.column_stack([np.full(len(pos), x), pos]))
        hw.append(np.column_stack([np.zeros(len(pos)), w * dx]))
        hport.append(pos[:, 0] > 0)
        ext.append(np.tile([x - dx / 2, x + dx / 2], (npn, 1)))
        hext.append(np.tile([x - dx / 2, x + dx / 2], (len(pos), 1)))
    panels = Panels(np.vstack(cen), np.vstack(nrm), np.concatenate(area), np.concatenate(port),
                    np.vstack(hp), np.vstack(hw), np.concatenate(hport), np.vstack(ext), np.vstack(hext))
    return from_pressures("strip", strips.omega, pressure, panels, rho, g, np.zeros(strips.omega.size),
                           {"stations": int(len(sols))})


def from_pressures(name, omega, pressure, panels, rho, g, seconds, info, *, headings=None,
                   heading_pressure=None, surge_pressure=None) -> HydroResult:
    """Coefficients and forces integrated from the panel pressures.

    ``pressure`` (n_omega, 7, n_panels) holds the first heading; with several
    ``headings`` (n_h,) deg, ``heading_pressure`` (n_omega, n_h, 2, n_panels)
    holds the incident and diffracted pressures of every heading (its first
    heading equal to ``pressure[:, :2]``).  ``surge_pressure`` (n_omega,
    n_panels): the radiation pressure of unit surge, kept as given (the 5 x 5
    coefficients leave it out; :func:`swath_fe.hydro3d.analysis3d.system_6`
    adds its row and column).
    """
    F = integrate(panels, pressure)  # (nw, 7, 5): force i of potential k
    w = np.asarray(omega, dtype=float)
    rad = np.transpose(F[:, 2:, :], (0, 2, 1))  # (nw, i, j): force i per unit mode j
    A = rad.real / (w**2)[:, None, None]
    B = rad.imag / w[:, None, None]
    extra = {}
    if headings is not None:
        extra["headings"] = np.atleast_1d(np.asarray(headings, dtype=float))
        if extra["headings"].size > 1:
            if heading_pressure is None:
                raise ValueError(f"from_pressures: {extra['headings'].size} headings need heading_pressure")
            Fh = integrate(panels, heading_pressure)  # (nw, n_h, 2, 5)
            extra.update(heading_pressure=heading_pressure, heading_froude_krylov=Fh[:, :, 0],
                         heading_excitation=Fh[:, :, 0] + Fh[:, :, 1])
    return HydroResult(backend=name, omega=w, added_mass=A, damping=B, excitation=F[:, 0] + F[:, 1],
                       froude_krylov=F[:, 0], pressure=pressure, panels=panels, rho=float(rho), g=float(g),
                       seconds=np.asarray(seconds, dtype=float), info=dict(info), surge_pressure=surge_pressure,
                       **extra)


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
