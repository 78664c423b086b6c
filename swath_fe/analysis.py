"""The strip-model analysis of one hull: geometry -> hydro -> motions -> loads.

:func:`analyse` runs the stages on a :class:`swath_fe.geometry.Hull` with the
settings of :class:`AnalysisSettings` and returns an :class:`Analysis`, the
documented bundle that the statistics, the figures, the load cases and the
command line read.

Frequency grid.  The default grid is uniform in log wavelength over
lambda / B_m = 2 .. 100 (B_m: maximum beam of one demihull section, the
report's abscissa), then adapted: the near-trapped gap resonances of the
representative (largest) section are located with
:func:`swath_fe.hydro.resonance.find_resonances` and each gets points across
its width, and every sharp peak of the cross-deck midpoint loads is refined
until its location is converged to 1 % (see :func:`refine_peaks`).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

from .geometry import KIND_DRY, Hull
from .hydro.resonance import Resonance, find_resonances
from .hydro.strips import StripSolution, solve_stations
from .loads import COMPONENTS, Cut, CutLoads, cut_loads
from .mass import MassConfig, ShipMass, build_ship_mass, section_layout
from .motions import Motions, solve_2d, solve_strip

LOG = logging.getLogger(__name__)

DEFAULT_STRIP_PANELS = 60  # per demihull: ~2 % on demihull loads, see README


@dataclass(frozen=True)
class AnalysisSettings:
    """What to compute.

    Attributes
    ----------
    n_stations : int
    n_panels : int
        Panels per demihull contour at each station.
    lambda_over_bm : (2,) float
        Wavelength range of the base grid, in units of B_m.
    n_frequencies : int
        Points of the base grid.
    omega : array or None
        Explicit frequencies (rad/s) instead of the base grid (no adaptation).
    adapt : bool
        Add points at resonances and refine sharp peaks.
    gap_damping : float
        Dissipative gap lid coefficient (see :func:`swath_fe.hydro.solve`).
    neutral_axis_height : float, m
        Cross-deck neutral axis height h above the waterline.
    rho, g : float
    workers : int or None
        Processes for the section solutions.
    cuts : tuple of Cut or None
        Default: the standard cuts.
    """

    neutral_axis_height: float
    n_stations: int = 40
    n_panels: int = DEFAULT_STRIP_PANELS
    lambda_over_bm: tuple = (2.0, 100.0)
    n_frequencies: int = 100
    omega: np.ndarray | None = None
    adapt: bool = True
    gap_damping: float = 0.0
    rho: float = 1025.0
    g: float = 9.81
    workers: int | None = None
    cuts: tuple | None = None


@dataclass(frozen=True)
class Analysis:
    """Everything one hull's analysis produced (see the module docstring).

    Attributes
    ----------
    hull : Hull
    hydrostatics : Hydrostatics
    stations : tuple of Station (the wet ones)
    strips : StripSolution
    mass : ShipMass
    motions : Motions (strip-wise 3D)
    motions_2d : Motions (the report's 2D model on the largest section)
    loads : CutLoads (strip-wise, integrated over the length)
    loads_2d : CutLoads (2D model, times its equivalent length)
    resonances : tuple of Resonance (of the representative section)
    b_m : float, m (maximum beam of one demihull section)
    omega : (n_omega,) float, rad/s
    settings : AnalysisSettings
    notes : tuple of str
    """

    hull: Hull
    hydrostatics: object
    stations: tuple
    strips: StripSolution
    mass: ShipMass
    motions: Motions
    motions_2d: Motions
    loads: CutLoads
    loads_2d: CutLoads
    resonances: tuple
    b_m: float
    omega: np.ndarray
    settings: AnalysisSettings
    representative: int
    notes: tuple = field(default_factory=tuple)

    @property
    def wavelength(self) -> np.ndarray:
        """(n_omega,) float, m."""
        return 2 * np.pi * self.settings.g / self.omega**2

    @property
    def lambda_over_bm(self) -> np.ndarray:
        return self.wavelength / self.b_m


def demihull_max_beam(stations) -> float:
    """B_m: the largest breadth of one demihull section over the stations, m."""
    best = 0.0
    for st in stations:
        for c in st.contours:
            c = np.asarray(c)
            best = max(best, float(np.ptp(c[:, 0])))
    return best


def base_grid(b_m: float, settings: AnalysisSettings) -> np.ndarray:
    lo, hi = settings.lambda_over_bm
    lam = np.geomspace(hi, lo, settings.n_frequencies) * b_m
    return np.sqrt(2 * np.pi * settings.g / lam)


def _sections(stations, n_panels):
    from .hydro import Section

    out = []
    for st in stations:
        pts = [np.asarray(c, dtype=float) for c in st.contours]
        out.append(Section(pts if len(pts) > 1 else pts[0], mirror=st.mirror, n_panels=n_panels))
    return out


def _run(stations, sections, omega, settings, mass_cfg, hydro, source, callback):
    x = np.array([s.x for s in stations])
    dx = np.array([s.dx for s in stations])
    strips = solve_stations(sections, x, dx, omega, workers=settings.workers, callback=callback,
                            rho=settings.rho, g=settings.g, gap_damping=settings.gap_damping)
    layouts = [section_layout(st.contours, st.area, st.mirror) for st in stations]
    ship = build_ship_mass(layouts, x, dx, mass_cfg, displacement=hydro.displacement, x_b=hydro.lcb,
                           h=settings.neutral_axis_height, rho=settings.rho, source=source)
    mot = solve_strip(strips, ship, volume_zb=hydro.volume * hydro.vcb)
    loads = cut_loads(strips.solutions, ship.sections, mot, x=x, dx=dx, cuts=settings.cuts)
    return strips, ship, mot, loads


def refine_peaks(omega, response, *, rel_tol=0.01, max_new=40):
    """Frequencies to add around the sharp peaks of |response| (n_omega,).

    A peak (local maximum of a sampled magnitude) is sharp when its
    neighbours on the grid are below half of it; it gets points at a quarter
    of the local spacing on either side.  Returns the new frequencies.
    """
    omega = np.asarray(omega)
    mag = np.abs(response)
    new = []
    for i in range(1, omega.size - 1):
        if mag[i] >= mag[i - 1] and mag[i] >= mag[i + 1] and min(mag[i - 1], mag[i + 1]) < 0.5 * mag[i]:
            h = 0.25 * min(omega[i + 1] - omega[i], omega[i] - omega[i - 1])
            new.extend([omega[i] - h, omega[i] + h])
    return np.array(sorted(new)[:max_new])


def analyse(hull: Hull, settings: AnalysisSettings, mass_cfg: MassConfig, *, source: str = "hull",
            callback=None) -> Analysis:
    """Run the strip-model analysis of a hull.

    Parameters
    ----------
    hull : Hull
    settings : AnalysisSettings
    mass_cfg : MassConfig
    source : str
        Name used in error messages (the config file).
    callback : callable, optional
        ``callback(done, total)`` progress over distinct sections.

    Returns
    -------
    Analysis
    """
    notes = []
    z_g = float(mass_cfg.z_g)
    hydro = hull.hydrostatics(z_g=z_g, rho=settings.rho)
    if hydro.gm_t is not None and hydro.gm_t <= 0:
        raise ValueError(
            f"{source}: the transverse metacentric height GM_T = {hydro.gm_t:.4g} m is not positive "
            f"(z_B = {hydro.vcb:.4g} m, BM_T = {hydro.bm_t:.4g} m, mass.z_g = {z_g:.4g} m): the hull is unstable"
        )
    all_st = hull.stations(n=settings.n_stations)
    stations = tuple(s for s in all_st if s.kind != KIND_DRY)
    if not stations:
        raise ValueError(f"{source}: no wet station: the hull does not reach below the waterline")
    for s in all_st:
        if s.note:
            notes.append(f"station x = {s.x:.4g} m: {s.note}")
    b_m = demihull_max_beam(stations)
    sections = _sections(stations, settings.n_panels)
    rep = int(np.argmax([s.area for s in stations]))
    if settings.cuts is None:
        # One junction line for the whole deck: the strut's inboard
        # waterline face at the largest section.
        pts = np.vstack([np.asarray(c) for c in stations[rep].contours])
        wl = pts[np.abs(pts[:, 1]) < 1e-9]
        y_j = float(wl[:, 0].min()) if wl.size else float(pts[:, 0].min())
        from dataclasses import replace

        settings = replace(settings, cuts=Cut.standard(junction_y=y_j))
    omega = np.sort(np.asarray(settings.omega, dtype=float)) if settings.omega is not None else base_grid(b_m, settings)
    resonances: tuple = ()
    if settings.adapt and settings.omega is None:
        res = find_resonances(sections[rep], omega.min(), omega.max(), n_scan=48, g=settings.g,
                              gap_damping=settings.gap_damping)
        resonances = tuple(res)
        extra = [r.omega + np.array([-2.0, -1.0, 0.0, 1.0, 2.0]) * r.half_width for r in res
                 if omega.min() < r.omega < omega.max()]
        if extra:
            omega = np.unique(np.concatenate([omega] + extra))
    strips, ship, mot, loads = _run(stations, sections, omega, settings, mass_cfg, hydro, source, callback)
    if settings.adapt and settings.omega is None:
        # Refine the sharp peaks of the midpoint loads until their locations
        # move by less than 1 % between passes.
        for _ in range(3):
            new = []
            for comp in ("V2", "M"):
                new.append(refine_peaks(omega, loads.total("crossdeck_midpoint", comp)))
            new = np.concatenate(new)
            new = new[~np.isin(np.round(new, 12), np.round(omega, 12))]
            if new.size == 0:
                break
            old_peak = omega[np.argmax(np.abs(loads.total("crossdeck_midpoint", "M")))]
            omega = np.unique(np.concatenate([omega, new]))
            strips, ship, mot, loads = _run(stations, sections, omega, settings, mass_cfg, hydro, source, callback)
            peak = omega[np.argmax(np.abs(loads.total("crossdeck_midpoint", "M")))]
            if abs(peak - old_peak) < 0.01 * peak:
                break
    # The report's 2D model: the largest section, with the equivalent length
    # that preserves the displacement.
    sm2 = ship.sections[rep]
    length_eq = hydro.volume / stations[rep].area
    mot2 = solve_2d(strips.solutions[rep], sm2, length=length_eq)
    loads2 = cut_loads([strips.solutions[rep]], [sm2], mot2, length=length_eq, cuts=settings.cuts)
    notes.extend(ship.notes)
    notes.extend(mot.notes)
    return Analysis(hull=hull, hydrostatics=hydro, stations=stations, strips=strips, mass=ship, motions=mot,
                    motions_2d=mot2, loads=loads, loads_2d=loads2, resonances=resonances, b_m=b_m, omega=omega,
                    settings=settings, representative=rep, notes=tuple(notes))


def load_example(config_path, **overrides):
    """Read one of the example TOML configs into (Hull, AnalysisSettings, MassConfig).

    A stop-gap reader for the examples' tables ([hull], [stations],
    [environment], [mass], [crossdeck]); the validated configuration of the
    command line supersedes it.
    """
    import tomllib
    from pathlib import Path

    path = Path(config_path)
    with open(path, "rb") as fh:
        cfg = tomllib.load(fh)
    h = cfg["hull"]
    hull = Hull.from_file(path.parent / h["file"], units=h.get("units", "m"), scale=h.get("scale", 1.0),
                          translate=tuple(h.get("translate", (0, 0, 0))), draft=h.get("draft"), twin=h.get("twin"))
    env = cfg.get("environment", {})
    m = cfg.get("mass", {})
    mass_cfg = MassConfig(
        z_g=m["z_g"], total_mass=m.get("total_mass"), x_g=m.get("x_g"),
        radius_of_gyration_roll=m.get("radius_of_gyration_roll"),
        radius_of_gyration_pitch=m.get("radius_of_gyration_pitch"),
        radius_of_gyration_yaw=m.get("radius_of_gyration_yaw"),
        strut_fraction=m.get("strut_fraction"), deck_fraction=m.get("deck_fraction"),
        allow_mass_mismatch=m.get("allow_mass_mismatch", False),
    )
    kw = dict(neutral_axis_height=cfg["crossdeck"]["neutral_axis_height"], n_stations=cfg.get("stations", {}).get("n", 40),
              rho=env.get("rho", 1025.0), g=env.get("g", 9.81))
    kw.update(overrides)
    return hull, AnalysisSettings(**kw), mass_cfg, cfg
