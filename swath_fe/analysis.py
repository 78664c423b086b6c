"""The strip-model analysis of one hull: geometry -> hydro -> motions -> loads.

:func:`analyse` runs the stages on a :class:`swath_fe.geometry.Hull` with the
settings of :class:`AnalysisSettings` and returns an :class:`Analysis`, the
documented bundle that the statistics, the figures, the load cases and the
command line read.

Frequency grid.  The default grid is uniform in log wavelength over
lambda / B_m = 0.4 .. 40, where B_m is the report's abscissa scale: the
maximum OVERALL beam of the twin section, hull separation (centreline to
centreline) plus one demihull's maximum beam (theory.md section 6).  The
range spans the roll resonances of the example SWATHs (lambda / B_m = 10-21
undamped) with margin and keeps, at its short end, the wavelengths the
default panelling resolves (0.4 B_m is 11-43 m for the Table-4 ships, 14-20
panels per wavelength on the largest section).  Then the grid is adapted: the near-trapped gap resonances of the
midship section (see below) are located with
:func:`swath_fe.hydro.resonance.find_resonances` and each gets points across
its width; so do the poles of both models' equations of motion (heave, roll,
pitch; :func:`motion_resonances`); then every reported response (the loads at
every cut and component and every motion, of both models) is refined where
it changes by more than 20 % between neighbouring points or peaks sharply
(see :func:`refine_peaks`), and each response's largest maximum and its
maxima beside the motion resonances get points until their sampled heights
are within 0.2 % of the tops that the samples around them predict
(:func:`peak_vertices`), solving only the added frequencies.  The report's
2D model (:func:`model_2d`, :mod:`swath_fe.model2d`) is the midship section
(the station nearest the LCF among those within 2 % of the largest area)
with the ship's mass and restoring per unit length over the length
L_2d = V / A_mid.

Discretisation error.  The section solutions are Richardson extrapolations
of two panel levels (``n_panels`` and half of it, see
:mod:`swath_fe.hydro.richardson`); :func:`discretisation_errors` carries the
levels through the motions and the cut loads, which gives
``Analysis.motions.error(mode)`` and ``Analysis.loads.error(cut, component)``.

Any frequency.  :meth:`Analysis.at` answers at frequencies off the grid with
the same solve (:func:`_solve`, the one path from omega to the section
solver) and the same downstream steps, cached on the frequencies' exact bits
and the model; the design waves, the load cases and the pressure mapping
(:mod:`swath_fe.loadcases`) read it, and :meth:`Analysis.cut_sections` solves
the mapping's extra sections.

Imports: numpy, :mod:`swath_fe.procpool`, :mod:`swath_fe.caching` and the stage modules below it (geometry, hydro, cut_loads,
mass, motions, model2d, roll_damping, curphey_lee_scales); never loadcases,
config, pipeline or cli.
"""

from __future__ import annotations

import contextlib
import logging
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .geometry import KIND_DRY, Hull, demihull_max_beam, overall_beam, station_sections
from .hydro.resonance import Resonance, find_resonances
from .gap_bands import band_mask, find_gap_bands
from .hydro.strips import StripSolution, default_workers, section_key, solve_stations
from .caching import BoundedCache
from .procpool import process_pool
from .conventions import COMPONENTS, frequency_of_wavelength, wavelength
from .cut_loads import Cut, CutLoads, cut_loads
from .mass import MassConfig, ShipMass, build_ship_mass, section_layout
from .motions import Motions, solve_2d, solve_strip
from .model2d import midship_index, model_inputs
from .roll_damping import RollDampingConfig, damp_2d, damp_strip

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
        Wavelength range of the base grid, in units of B_m (the maximum
        overall beam).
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
    backend : {'strip', 'capytaine'}
        Hydrodynamic backend (config ``[hydro] backend``); the 3D path is
        :func:`swath_fe.hydro3d.analysis3d.analyse_3d`.
    panels_3d : int
        Target face count of the 3D wetted panel mesh (``[hydro] panels``).
    compare : bool
        Run both backends (``[hydro] compare``).
    richardson : bool
        Solve every section on two panel levels (``n_panels`` and half of it)
        and extrapolate (:mod:`swath_fe.hydro.richardson`); this also gives
        the discretisation-error estimates of the motions and loads.
    tolerance : float
        Accuracy target of the transfer functions, relative to
        max(|H|, 0.1 max |H|): responses whose estimated error exceeds it at
        a judged wavelength (see :func:`estimated_accuracy`) get a warning
        note.
    roll_damping : RollDampingConfig
        Viscous roll damping (:mod:`swath_fe.roll_damping`); the transfer
        functions are linearised at its reference wave amplitude.
    """

    neutral_axis_height: float
    n_stations: int = 40
    n_panels: int = DEFAULT_STRIP_PANELS
    lambda_over_bm: tuple = (0.4, 40.0)
    n_frequencies: int = 100
    omega: np.ndarray | None = None
    adapt: bool = True
    gap_damping: float = 0.0
    rho: float = 1025.0
    g: float = 9.81
    workers: int | None = None
    cuts: tuple | None = None
    backend: str = "strip"
    panels_3d: int = 3000
    compare: bool = False
    richardson: bool = True
    tolerance: float = 0.02
    roll_damping: RollDampingConfig = field(default_factory=RollDampingConfig)

    def __post_init__(self):
        if self.backend not in ("strip", "capytaine"):
            raise ValueError(f"[hydro] backend = {self.backend!r}: expected 'strip' or 'capytaine'")


#: Models :meth:`Analysis.at` answers for: the strip-wise 3D model and the report's 2D model.
MODELS = ("strip", "2d")
#: Requested frequencies within this relative distance of grid points are taken from the grid.
ON_GRID_RTOL = 1e-12
#: Answers :meth:`Analysis.at` (and sea-state models) kept (the least recently used is dropped first).
AT_CACHE_SIZE = 16


@dataclass(frozen=True)
class FrequencyResponse:
    """The analysis at given frequencies (what :meth:`Analysis.at` returns).

    Every array is per unit wave amplitude, in beam seas, with the time
    convention of theory.md section 1 (``Re[X exp(-i omega t)]``).

    Attributes
    ----------
    omega : (n,) float, rad/s
        The requested frequencies, in the order asked for.
    model : {'strip', '2d'}
        Which equations of motion the motions and loads come from.
    strips : StripSolution
        The wet stations' section solutions at ``omega``, with the strip
        model's viscous roll damping (under both models: the 2D model's
        pressure mapping takes the stations' sections too); e.g.
        ``strips.solutions[i].pressure`` is (n, 5, n_panels) complex, Pa per m.
    motions : Motions
        ``rao`` (n, n_modes) complex, m/m and rad/m; modes (sway, heave,
        roll, pitch, yaw) for 'strip', (sway, heave, roll) for '2d'.
    loads : CutLoads
        ``integrated`` (n_cut, n, 5, 3) complex, N and N m per m of wave
        amplitude; ``loads.total(cut, component)`` is (n,) complex.
    on_grid : bool
        True: every frequency lies on the analysis grid (to
        :data:`ON_GRID_RTOL`) and the stored solutions were taken; False:
        the stations were solved at ``omega`` exactly, with the analysis'
        panels, settings and mass model (no interpolation in frequency).
    """

    omega: np.ndarray
    model: str
    strips: StripSolution
    motions: Motions
    loads: CutLoads
    on_grid: bool


def check_model(model: str) -> str:
    """``model`` if it is one of :data:`MODELS`, else ValueError."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    return model


def _grid_points(grid: np.ndarray, w: np.ndarray):
    """(indices of the nearest grid points, whether all of w are on the grid)."""
    idx = np.searchsorted(grid, w).clip(0, grid.size - 1)
    idx_lo = (idx - 1).clip(0, grid.size - 1)
    pick = np.where(np.abs(grid[idx_lo] - w) < np.abs(grid[idx] - w), idx_lo, idx)
    return pick, bool(np.all(np.abs(grid[pick] - w) <= ON_GRID_RTOL * w))


def _take_motions(mot: Motions, pick, w) -> Motions:
    from dataclasses import replace

    return replace(mot, omega=w.copy(), rao=np.asarray(mot.rao)[pick], added_mass=mot.added_mass[pick],
                   damping=mot.damping[pick], excitation=mot.excitation[pick],
                   rao_error=None if mot.rao_error is None else mot.rao_error[pick])


def _take_loads(L: CutLoads, pick, w) -> CutLoads:
    from dataclasses import replace

    return replace(L, omega=w.copy(), per_length=L.per_length[:, :, pick], integrated=L.integrated[:, pick],
                   from_p=L.from_p[:, pick], from_q=L.from_q[:, pick],
                   integrated_error=None if L.integrated_error is None else L.integrated_error[:, pick])


@dataclass(frozen=True)
class Analysis:
    """Everything one hull's analysis produced (see the module docstring).

    Attributes
    ----------
    hull : Hull
    hydrostatics : Hydrostatics
    stations : tuple of Station (the wet ones)
    strips : StripSolution
        With the viscous roll damping applied (the sections' roll pressure
        and damping carry it; see :mod:`swath_fe.roll_damping`).
    strips_undamped : StripSolution (potential flow only)
    roll_linearisation, roll_linearisation_2d : Linearisation or None
        The regular-wave equivalent linearisation of the strip and 2D
        models (None when the damping is off).
    mass : ShipMass
    motions : Motions (strip-wise 3D)
    motions_2d : Motions (the report's 2D model on the midship section, see :func:`model_2d`)
    loads : CutLoads (strip-wise, integrated over the length)
    loads_2d : CutLoads (2D model, times its equivalent length)
    resonances : tuple of Resonance (gap resonances of the representative = largest section)
    gap_bands : tuple of GapBand
        Each of ``resonances`` followed along the hull (:mod:`swath_fe.gap_bands`):
        the band where the strip sum holds some station's pole; see
        :meth:`gap_spike_mask`.
    motion_resonances : tuple of MotionResonance (poles of both models' equations of motion)
    b_m : float, m
        The report's B_m: maximum overall beam of the section (hull
        separation + one demihull's maximum beam), the lambda / B_m scale.
    b_demihull : float, m (maximum beam of one demihull section)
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
    b_demihull: float = float("nan")
    motion_resonances: tuple = ()
    strips_undamped: object = None
    roll_linearisation: object = None
    roll_linearisation_2d: object = None
    midship: int = -1
    # the representative's gap resonances followed along the hull (tuple of
    # swath_fe.gap_bands.GapBand): where the strip sum holds a station's pole
    gap_bands: tuple = ()
    # answers of at(), keyed on (model, the frequencies' bytes); not an init
    # field, so dataclasses.replace() starts an empty one
    _at_cache: BoundedCache = field(default_factory=lambda: BoundedCache(AT_CACHE_SIZE), init=False, repr=False,
                                    compare=False)
    # answers of sea_state_model(), keyed on (model, the spectrum's values on
    # the grid): the summary, the design wave and the report's figure ask for
    # the same sea states
    _sea_state_cache: BoundedCache = field(default_factory=lambda: BoundedCache(AT_CACHE_SIZE), init=False,
                                           repr=False, compare=False)
    # the undamped strip terms every sea state's linearisation starts from
    # (roll_damping.strip_terms of strips_undamped), built on the first one
    _sea_state_terms: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def at(self, omega, model: str = "strip") -> FrequencyResponse:
        """The section solutions, motions and cut loads at any frequencies.

        On the grid the stored solutions are taken; at any other frequency
        the wet stations are solved exactly (the analysis' sections, panels,
        rho, g, gap damping and Richardson levels, through the same solver
        path as :func:`analyse`), then the same downstream steps: the viscous
        roll damping linearised at its reference amplitude, the strip model's
        (or the report's 2D model's) motions and the cut loads.  Answers are
        cached on the exact bits of ``omega`` and the model, so a frequency
        asked for twice (a design wave and its load cases) is solved once.

        Parameters
        ----------
        omega : float or (n,) float, rad/s
            Finite, > 0.
        model : {'strip', '2d'}

        Returns
        -------
        FrequencyResponse
            Shared by equal requests: do not modify its arrays.
        """
        check_model(model)
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"omega must be a non-empty 1-D array of finite frequencies > 0 rad/s, got {omega!r}")
        key = (model, w.tobytes())
        hit = self._at_cache.get(key)
        if hit is not None:
            return hit
        pick, on_grid = _grid_points(np.asarray(self.omega, dtype=float), w)
        if on_grid:
            mot = self.motions if model == "strip" else self.motions_2d
            loads = self.loads if model == "strip" else self.loads_2d
            out = FrequencyResponse(w.copy(), model, self.strips.take(pick), _take_motions(mot, pick, w),
                                    _take_loads(loads, pick, w), True)
        else:
            st, hydro, ship = self.settings, self.hydrostatics, self.mass
            LOG.info("re-solving %d stations at %d frequencies off the analysis grid", len(self.stations), w.size)
            undamped = _solve(self.stations, _sections(self.stations, st.n_panels), w, st, None)
            # the same models as the analysis: viscous roll damping linearised
            # at the reference amplitude (per frequency, so on- and off-grid
            # agree), and the 2D model's midship section with the ship's mass
            # and restoring
            if model == "strip":
                damped, mot, loads = _strip_response(undamped, ship, st, hydro)
            else:
                mid = self.midship if self.midship is not None and self.midship >= 0 else self.representative
                mot, loads, _, _ = model_2d(self.stations, undamped, ship, hydro, mid, st)
                damped, _, _ = damp_strip(undamped, ship, st.roll_damping, volume_zb=hydro.volume * hydro.vcb)
            out = FrequencyResponse(w.copy(), model, damped, mot, loads, False)
        return self._at_cache.put(key, out)

    def cut_sections(self, xs, omega):
        """Sections of the hull cut at positions ``xs`` other than the
        stations, solved at ``omega``: the pressure mapping's extra sections
        where a target mesh lies far from every station contour.

        The panels follow the stations' rule
        (:func:`swath_fe.geometry.station_sections` with the stations as the
        reference: a cut gets the panel layout of its topology); the solve
        is the analysis' own (rho, g, gap damping, Richardson levels), in
        this process.  Dry cuts are skipped.

        Parameters
        ----------
        xs : (k,) float, m, inside ``hull.wetted_extent``
        omega : (n,) float, rad/s

        Returns
        -------
        (x, strips): x (m,) float, m, the wet cuts' positions; strips the
        StripSolution of those cuts (widths 0), or None when every cut is dry.
        """
        cuts, kept = [], []
        for xv in np.asarray(xs, dtype=float).reshape(-1):
            station = self.hull.section_at(float(xv))
            if station.kind == KIND_DRY or not station.contours:
                continue
            cuts.append(station)
            kept.append(float(xv))
        x = np.array(kept)
        if not cuts:
            return x, None
        # the stations' rule, with the stations' largest girth and layouts
        sections = station_sections(cuts, self.settings.n_panels, reference=self.stations)
        return x, _solve(cuts, sections, np.asarray(omega, dtype=float), self.settings, None, workers=1)

    def section_model(self, index: int | None = None):
        """One station's own 2D equations (its own waterline and mass, the
        strip model's roll damping of :attr:`strips`), per unit length.

        This is what a prismatic FE segment of that section balances against
        (examples/fe_segment.py); the report's 2D model (:attr:`motions_2d`)
        instead takes the ship's mass and restoring per unit length.

        Returns
        -------
        (Motions, CutLoads), both per metre of length
        """
        i = self.representative if index is None else int(index)
        sol, sm = self.strips.solutions[i], self.mass.sections[i]
        mot = solve_2d(sol, sm, length=1.0)
        return mot, cut_loads([sol], [sm], mot, length=1.0, cuts=self.settings.cuts)

    def sea_state_model(self, spectrum, model: str = "strip"):
        """Motions and loads linearised for one irregular sea state.

        The quadratic roll damping is replaced by its stochastic equivalent
        for this spectrum (``spectrum(omega)`` in m^2 s), solved on the
        roll-velocity standard deviation (:func:`swath_fe.roll_damping.linearise_irregular`).

        Returns
        -------
        (Motions, CutLoads, Linearisation or None); the analysis' own
        transfer functions when the damping is off.  Cached on the model and
        the exact bits of ``spectrum(omega)`` (everything else is the
        analysis' own), so equal sea states are linearised once; the answer
        is shared by equal requests: do not modify its arrays.
        """
        cfg = self.settings.roll_damping
        if model not in ("strip", "2d"):
            raise ValueError(f"model must be 'strip' or '2d', got {model!r}")
        if not cfg.enabled or not cfg.depends_on_sea_state:
            # linear damping only: nothing depends on the sea state
            return (self.motions, self.loads, self.roll_linearisation) if model == "strip" else \
                (self.motions_2d, self.loads_2d, self.roll_linearisation_2d)
        S = np.asarray(spectrum(self.omega), dtype=float)
        key = (model, S.shape, S.tobytes())
        hit = self._sea_state_cache.get(key)
        if hit is None:
            hit = self._sea_state_cache.put(key, self._sea_state_model(S, model))
        return hit

    def _sea_state_model(self, S, model):
        """:meth:`sea_state_model` for the spectrum values ``S`` (n_omega,) on the grid."""
        cfg = self.settings.roll_damping
        base = self.strips_undamped if self.strips_undamped is not None else self.strips
        if model == "strip":
            hydro = self.hydrostatics
            vzb = hydro.volume * hydro.vcb
            if "strip" not in self._sea_state_terms:
                from .roll_damping import strip_terms

                self._sea_state_terms["strip"] = strip_terms(base, self.mass, volume_zb=vzb)
            damped, mot, lin = damp_strip(base, self.mass, cfg, volume_zb=vzb, spectrum_values=S,
                                          terms=self._sea_state_terms["strip"])
            x = np.asarray(base.x)
            dx = np.asarray(base.dx)
            loads = cut_loads(damped.solutions, self.mass.sections, mot, x=x, dx=dx, cuts=self.settings.cuts)
            return mot, loads, lin
        mid = self.midship if self.midship >= 0 else self.representative
        mot2, loads2, lin, _ = model_2d(self.stations, base, self.mass, self.hydrostatics, mid,
                                        self.settings, spectrum_values=S)
        return mot2, loads2, lin

    def gap_spike_mask(self, omega=None, model: str = "strip") -> np.ndarray:
        """(n,) bool: True where a frequency lies on a gap resonance, not on the broad response.

        For the strip model: inside a band of :attr:`gap_bands` (some
        station's near-trapped pole, :mod:`swath_fe.gap_bands`) or within ten
        half-widths of a resonance of the representative section; for the 2D
        model (one section) only the latter.  ``omega`` (rad/s) defaults to
        the grid.  A peak search over the frequencies left is a search over
        the broad response (the peak summary, the design wave, the sweep).
        """
        check_model(model)
        w = np.asarray(self.omega if omega is None else omega, dtype=float)
        mask = np.zeros(w.shape, dtype=bool)
        for r in self.resonances:
            mask |= np.abs(w - r.omega) <= 10 * abs(r.half_width)
        if model == "strip":
            mask |= band_mask(w, self.gap_bands)
        return mask

    def poles(self, model: str = "strip", mode: str | None = None) -> list:
        """The :attr:`motion_resonances` of one model (and one mode), in their order."""
        check_model(model)
        return [r for r in self.motion_resonances if r.model == model and (mode is None or r.mode == mode)]

    @property
    def wavelength(self) -> np.ndarray:
        """(n_omega,) float, m."""
        return wavelength(self.omega, self.settings.g)

    @property
    def lambda_over_bm(self) -> np.ndarray:
        """(n_omega,) float: wavelength / B_m, B_m the maximum overall beam."""
        return self.wavelength / self.b_m


def base_grid(b_m: float, settings: AnalysisSettings) -> np.ndarray:
    lo, hi = settings.lambda_over_bm
    lam = np.geomspace(hi, lo, settings.n_frequencies) * b_m
    return frequency_of_wavelength(lam, settings.g)


def _sections(stations, n_panels):
    """Sections of the stations with the strip panel rule
    (:func:`swath_fe.geometry.station_sections`: nested, one layout per topology)."""
    return station_sections(stations, n_panels)


def _solve(stations, sections, omega, settings, callback, *, workers=None, pool=None):
    """The one path from frequencies to the section solver (and its Green
    function): every solve of the analysis, of :meth:`Analysis.at` and of
    :meth:`Analysis.cut_sections` comes here.  ``workers`` overrides
    ``settings.workers``; ``pool`` is a running process pool to use."""
    x = np.array([s.x for s in stations])
    dx = np.array([s.dx for s in stations])
    return solve_stations(sections, x, dx, omega, workers=settings.workers if workers is None else workers,
                          callback=callback, pool=pool, rho=settings.rho, g=settings.g,
                          gap_damping=settings.gap_damping, richardson=settings.richardson)


def _strip_response(strips, ship, settings, hydro):
    """The strip model downstream of the section solutions: the viscous roll
    damping (linearised at its reference amplitude), the motions and the cut
    loads.  Returns (damped StripSolution, Motions, CutLoads)."""
    damped, mot, _ = damp_strip(strips, ship, settings.roll_damping, volume_zb=hydro.volume * hydro.vcb)
    loads = cut_loads(damped.solutions, ship.sections, mot, x=np.asarray(strips.x), dx=np.asarray(strips.dx),
                      cuts=settings.cuts)
    return damped, mot, loads


def _ship_mass(stations, settings, mass_cfg, hydro, source):
    """The mass model of the stations (independent of the frequencies)."""
    x = np.array([s.x for s in stations])
    dx = np.array([s.dx for s in stations])
    layouts = [section_layout(st.contours, st.area, st.mirror) for st in stations]
    return build_ship_mass(layouts, x, dx, mass_cfg, displacement=hydro.displacement, x_b=hydro.lcb,
                           h=settings.neutral_axis_height, rho=settings.rho, source=source)


def _downstream(stations, strips, settings, mass_cfg, hydro, source, ship=None):
    """(ship mass, motions, cut loads) of the section solutions; ``ship`` is
    built when not given (the adaptive grid builds it once)."""
    if ship is None:
        ship = _ship_mass(stations, settings, mass_cfg, hydro, source)
    _, mot, loads = _strip_response(strips, ship, settings, hydro)
    return ship, mot, loads


def model_2d(stations, strips, ship, hydro, rep, settings, *, spectrum_values=None):
    """The report's 2D model (:mod:`swath_fe.model2d`): the midship section
    ``rep`` with the ship's mass Delta / L_2d and restoring rho g A_wp / L_2d
    per unit length, L_2d = V / A_mid, and the viscous roll damping.

    Returns
    -------
    (Motions, CutLoads, Linearisation or None, kappa): kappa is the
    waterline-breadth scale A_wp / (L_2d W_mid)
    """
    sol2, sm2, length_eq, kappa = model_inputs(stations[rep], strips.solutions[rep], ship.sections[rep],
                                               volume=hydro.volume, displacement=ship.total_mass,
                                               waterplane_area=hydro.waterplane_area)
    ds, mot2, lin2 = damp_2d(sol2, sm2, settings.roll_damping, length=length_eq, spectrum_values=spectrum_values)
    loads2 = cut_loads([ds], [sm2], mot2, length=length_eq, cuts=settings.cuts)
    return mot2, loads2, lin2, kappa


def _model_2d(stations, strips, ship, hydro, rep, settings):
    mot2, loads2, _, _ = model_2d(stations, strips, ship, hydro, rep, settings)
    return mot2, loads2


def discretisation_errors(strips, ship, motions, loads, motions_2d, loads_2d, *, rep: int, length_2d: float,
                          cuts, volume_zb=None, stations=None, hydro=None, settings=None):
    """Attach the estimated discretisation errors to the motions and loads.

    The section solutions are Richardson extrapolations of two panel levels
    (:mod:`swath_fe.hydro.richardson`).  The motions and cut loads are
    recomputed from each level's own section solutions (coarse R_c, fine
    R_f).  The error of the fine level is estimated as

        e_f = max(|R_f - R_c| f(w), |R_x - R_f|),

    with f(w) = w / 3 + 1 - w from the Richardson blend weight w (1/3 where
    the levels are asymptotic, 1 next to a resonance pole): the section
    estimate carried linearly through the strip sums, the equations of
    motion and the cuts, or the change the extrapolation made where the
    pipeline is not linear in the coefficients (near motion resonances).
    The extrapolated result R_x is far better than its fine level (against
    4x panels its error was a median 1/15 of e_f on SWATH 4), so its estimate is

        e = s(w) e_f + ERROR_FLOOR max |R_x|,

    s(w) = EXTRAPOLANT_ERROR_SCALE w + 1 - w (:func:`extrapolant_scale`),
    the maximum over the grid's wavelengths above JUDGED_OVERALL_BEAMS
    overall beams (all of them when ``stations`` is not given or none is).  The floor covers the frequencies where the
    two levels' curves cross (their difference passes near zero while the
    actual error does not), which the envelope over grid neighbours
    (:func:`neighbour_envelope`) covered before; unlike that envelope it does
    not depend on the grid's spacing.  Measured
    (issue 25, tests/test_error_estimate.py): for the cut loads, sway, heave
    and roll the actual error is below e at 99.5 % of the judged points on
    SWATH 4 and 99.9 % on the short-strut SWATH, with e a median 3.7 and 2.8
    times the actual error (it was 15-40 times with e_f).

    The strip pitch and yaw (:data:`MOMENT_MODES`) are fore-aft moments in
    beam seas, whose level difference does not bound their error (with e
    above, yaw was honest at 8.6 % of the short-strut hull's points): theirs
    is the larger of e and :func:`moment_mode_errors`, honest at
    100 / 98.9 % (pitch / yaw) of the judged points of SWATH 4 and of the
    short-strut hull, a median 3.95 / 3.12 and 3.66 / 3.18 times the actual
    error.

    Returns
    -------
    (motions, loads, motions_2d, loads_2d) with ``rao_error`` and
    ``integrated_error`` set; unchanged when the solutions are single-level.
    """
    from dataclasses import replace

    from .hydro.richardson import error_factor

    if not strips.extrapolated:
        return motions, loads, motions_2d, loads_2d
    uniq = {id(s): s for s in strips.solutions}.values()
    fac = np.max([error_factor(s.richardson_weight) for s in uniq], axis=0)
    fac2 = error_factor(strips.solutions[rep].richardson_weight)
    lev = []
    for i in (0, 1):
        st = strips.level(i)
        if settings is not None:
            # each level through the same models as the result (viscous roll
            # damping, the report's 2D model of model_2d)
            sd, m, _ = damp_strip(st, ship, settings.roll_damping, volume_zb=volume_zb)
            ld = cut_loads(sd.solutions, ship.sections, m, x=strips.x, dx=strips.dx, cuts=cuts)
            m2, ld2, _, _ = model_2d(stations, st, ship, hydro, rep, settings)
        else:
            m = solve_strip(st, ship, volume_zb=volume_zb)
            ld = cut_loads(st.solutions, ship.sections, m, x=strips.x, dx=strips.dx, cuts=cuts)
            m2 = solve_2d(st.solutions[rep], ship.sections[rep], length=length_2d)
            ld2 = cut_loads([st.solutions[rep]], [ship.sections[rep]], m2, length=length_2d, cuts=cuts)
        lev.append((m, ld, m2, ld2))
    (mc, lc, m2c, l2c), (mf, lf, m2f, l2f) = lev

    # the floor's scale: each response's largest value over the judged
    # wavelengths (above JUDGED_OVERALL_BEAMS overall beams), not over the
    # short waves, where an ideal-flow gap-resonance spike can be 300 times
    # the response (SWATH 4's yaw)
    om = np.asarray(strips.omega, dtype=float)
    long_ = wavelength(om, strips.solutions[0].g) > JUDGED_OVERALL_BEAMS * overall_beam(stations) \
        if stations is not None else np.ones(om.size, dtype=bool)
    if not long_.any():
        long_ = np.ones(om.size, dtype=bool)

    def rao_err(x, f, c, fa, sc):
        fine = np.maximum(np.abs(f.rao - c.rao) * fa[:, None], np.abs(x.rao - f.rao))
        return fine * sc[:, None] + ERROR_FLOOR * np.abs(x.rao[long_]).max(axis=0)[None, :]

    def load_err(x, f, c, fa, sc):
        tot = [L.integrated.sum(axis=2) for L in (x, f, c)]  # (n_cut, n_omega, 3)
        fine = np.maximum(np.abs(tot[1] - tot[2]) * fa[None, :, None], np.abs(tot[0] - tot[1]))
        return fine * sc[None, :, None] + ERROR_FLOOR * np.abs(tot[0][:, long_]).max(axis=1)[:, None, :]

    sc = extrapolant_scale(np.min([s.richardson_weight for s in uniq], axis=0))
    sc2 = extrapolant_scale(strips.solutions[rep].richardson_weight)
    mot_err = rao_err(motions, mf, mc, fac, sc)
    if stations is not None and motions.model == "strip":
        # pitch and yaw in beam seas: fore-aft cancellations, whose level
        # difference does not bound their error (moment_mode_errors); never
        # below the two-level estimate (a hull of one section topology has
        # one run, where the run sum is the cancelling signed sum itself)
        mom = moment_mode_errors(strips, motions, stations)
        for j, mode in enumerate(motions.modes):
            if mode in MOMENT_MODES:
                mot_err[:, j] = np.maximum(mot_err[:, j], mom[:, j])
    return (replace(motions, rao_error=mot_err),
            replace(loads, integrated_error=load_err(loads, lf, lc, fac, sc)),
            replace(motions_2d, rao_error=rao_err(motions_2d, m2f, m2c, fac2, sc2)),
            replace(loads_2d, integrated_error=load_err(loads_2d, l2f, l2c, fac2, sc2)))


#: The extrapolated result's error per unit error of its fine level, where the
#: two panel levels are asymptotic (issue 25): measured against 4x panels on
#: SWATH 4 and on the short-strut SWATH (tests/test_error_estimate.py, slow).
EXTRAPOLANT_ERROR_SCALE = 0.2
#: A floor of every estimate, relative to the response's largest value on the
#: grid: the part of the error that the level difference does not show (the
#: Froude-Krylov and hydrostatic quadratures, which converge faster than the
#: panel h^2 law; the 4x-panel reference's own error).
ERROR_FLOOR = 1e-4


#: The strip motions that are fore-aft moments of the section forces in beam
#: seas (their net is a small difference of large contributions, issue 25):
#: their estimate is :func:`moment_mode_errors`.
MOMENT_MODES = ("pitch", "yaw")
#: The extrapolated result's error of a fore-aft moment per unit of the
#: per-run estimate of :func:`moment_mode_errors` (issue 25): measured against
#: 4x panels on SWATH 4 and on the short-strut SWATH
#: (tests/test_error_estimate.py, slow; docs/guide/error_estimate.md).
MOMENT_RUN_FACTOR = 0.345


def topology_runs(stations) -> np.ndarray:
    """(n_st,) int: the index of each station's run, a maximal sequence of
    neighbouring stations of one section topology (waterline-piercing, with
    a strut, or fully submerged), numbered from 0 along x."""
    pierce = np.array([float(st.waterline_breadth) > 0.0 for st in stations])
    return np.concatenate([[0], np.cumsum(pierce[1:] != pierce[:-1])]).astype(int) if pierce.size else \
        np.zeros(0, dtype=int)


def moment_mode_errors(strips, motions, stations) -> np.ndarray:
    """(n_omega, n_modes) float: the discretisation-error estimate of the
    strip motions for the fore-aft moments (used for :data:`MOMENT_MODES`).

    The motions solve Z R = F (5 x 5, modes 2-6), with Z and F strip sums
    over the stations.  A change of the section coefficients changes them by

        dR = Z^-1 sum_s dx_s T_s^T [dF_s + (w^2 dA_s + i w dB_s) T_s R]

    (linear, exact to first order; T_s = :func:`~swath_fe.motions.transfer_matrix`
    at x_s).  Per station the term in brackets is evaluated with the
    station's level difference (fine - coarse) times its two-level factor
    f(w) s(w) (:func:`~swath_fe.hydro.richardson.error_factor`,
    :func:`extrapolant_scale`): its extrapolated coefficients' error scale.
    For pitch and yaw the signed sum over all stations cancels fore against
    aft, as the moments themselves do, and the extrapolant's residual does
    not cancel the same way.  Within a run of one section topology
    (:func:`topology_runs`) the residual follows the level difference; between
    runs (strut against no strut) it does not.  So the contributions are
    summed signed within each run and by magnitude over the runs:

        e = MOMENT_RUN_FACTOR sum_runs |Z^-1 sum_{s in run} (...)|.

    (:func:`discretisation_errors` takes the larger of this and the
    two-level estimate.)  Z is the motions' own (with the viscous damping).  Returns zeros for
    single-level solutions.
    """
    from .hydro.richardson import error_factor
    from .motions import impedance, transfer_matrix

    w = np.asarray(motions.omega, dtype=float)
    out = np.zeros((w.size, len(motions.modes)))
    if not strips.extrapolated:
        return out
    Z = impedance(w, motions.mass_matrix, motions.added_mass, motions.damping, motions.restoring)
    R = motions.rao
    runs = topology_runs(stations)
    acc = np.zeros((runs.max() + 1 if runs.size else 0, w.size, len(motions.modes)), dtype=complex)
    w2 = (w**2)[:, None, None]
    for x, dx, sol, run in zip(strips.x, strips.dx, strips.solutions, runs):
        coarse, fine = sol.levels
        scale = (error_factor(sol.richardson_weight) * extrapolant_scale(sol.richardson_weight))[:, None]
        T = transfer_matrix(float(x))
        d_z = -w2 * (fine.added_mass - coarse.added_mass) - 1j * w[:, None, None] * (fine.damping - coarse.damping)
        r3 = (fine.excitation - coarse.excitation) - np.einsum("wab,wb->wa", d_z, R @ T.T)  # (n_omega, 3)
        acc[run] += float(dx) * (scale * r3) @ T
    dR = np.linalg.solve(Z[None], acc[..., None])[..., 0]  # (n_runs, n_omega, 5)
    return MOMENT_RUN_FACTOR * np.abs(dR).sum(axis=0)


def extrapolant_scale(weight) -> np.ndarray:
    """(n_omega,) float: the factor on the fine level's error estimate that
    gives the extrapolated result's, EXTRAPOLANT_ERROR_SCALE w + 1 - w from the
    Richardson blend weight w (1 where the result is the fine level itself)."""
    w = np.asarray(weight, dtype=float)
    return EXTRAPOLANT_ERROR_SCALE * w + (1.0 - w)


def neighbour_envelope(err: np.ndarray, axis: int) -> np.ndarray:
    """The largest of each frequency's error estimate and its two grid neighbours'.

    The level difference of a response can pass close to zero at an isolated
    frequency while its actual error does not (the two levels' curves cross):
    on SWATH 4 the yaw RAO's estimate at 80 m was a third of its error
    against the 4x-panel run.  The envelope over neighbouring frequencies
    covers such crossings; where the estimate is smooth it changes nothing.

    Parameters
    ----------
    err : array, float
        Error estimates with frequency along ``axis`` (frequencies increasing).
    axis : int

    Returns
    -------
    array, same shape
    """
    e = np.moveaxis(np.asarray(err, dtype=float), axis, 0)
    if e.shape[0] < 2:
        return np.asarray(err, dtype=float)
    out = e.copy()
    out[1:] = np.maximum(out[1:], e[:-1])
    out[:-1] = np.maximum(out[:-1], e[1:])
    return np.moveaxis(out, 0, axis)


@dataclass(frozen=True)
class MotionResonance:
    """A resonance of the equations of motion (heave, roll, pitch).

    Attributes
    ----------
    mode : str
        The restored mode it is named after (see ``Motions.natural_periods``).
    model : str
        'strip' or '2d'.
    omega : float, rad/s
        Re(w_p), where the response peaks.
    q_factor : float
        Re(w_p) / (-2 Im(w_p)); inf for an undamped pole.
    pole : complex, rad/s
        The complex pole w_p = w_r - i w_r / (2 Q) of the equations of motion,
        with A(w) and B(w) interpolated on the frequency grid.
    """

    mode: str
    model: str
    omega: float
    q_factor: float
    pole: complex

    @property
    def half_width(self) -> float:
        """-Im(w_p), rad/s."""
        return -self.pole.imag

    @property
    def period(self) -> float:
        """2 pi / omega, s."""
        return 2 * np.pi / self.omega


def _interp_matrix(omega, arr, w):
    """Linear interpolation in omega of (n_omega, n, n) coefficients at w."""
    i = int(np.clip(np.searchsorted(omega, w) - 1, 0, omega.size - 2))
    t = (w - omega[i]) / (omega[i + 1] - omega[i])
    return (1 - t) * arr[i] + t * arr[i + 1]


def _energy_share(shape, C, modes, restored, name) -> float:
    """Share of mode ``name`` in the potential energy |X_i|^2 C_ii of a
    mode shape (n,) complex over the restored modes (indices ``restored``)."""
    if name not in modes:
        return 0.0
    e = np.abs(shape) ** 2 * np.abs(np.diag(C))
    tot = float(e[restored].sum())
    return float(e[modes.index(name)]) / tot if tot > 0 else 0.0


def motion_resonances(motions: Motions, *, q_min: float = 2.0) -> list:
    """Poles of the equations of motion near the undamped natural frequencies.

    For each natural period inside the grid, the quadratic eigenvalue
    problem [lambda^2 (M + A) + lambda B + C] X = 0, lambda = -i w, is solved
    with A and B interpolated at the current Re(w) (they vary on the scale
    of w, the poles are sharp), and iterated to a fixed point.  The
    eigenvalue followed is the one nearest the natural frequency.

    Two natural periods can lead to the same pole (strongly coupled modes:
    on a catamaran the roll and pitch starts both end on one pole).  Each
    pole is listed once, named after the restored mode that holds most of
    its potential energy, |X_i|^2 C_ii over heave, roll and pitch (the rule
    of :func:`swath_fe.motions.coupled_periods`).

    Returns
    -------
    list of MotionResonance (Q >= q_min), sorted by frequency
    """
    w_grid = motions.omega
    M, C = motions.mass_matrix, motions.restoring
    n = M.shape[0]
    modes = tuple(motions.modes)
    restored = [i for i, m in enumerate(modes) if m in ("heave", "roll", "pitch")]
    out = []
    for name, T in motions.natural_periods.items():
        if not np.isfinite(T):
            continue
        wn = 2 * np.pi / T
        if not (w_grid[0] < wn < w_grid[-1]):
            continue
        target = complex(wn)
        pole = shape = None
        for _ in range(8):
            Mt = M + _interp_matrix(w_grid, motions.added_mass, target.real)
            B = _interp_matrix(w_grid, motions.damping, target.real)
            try:
                Minv = np.linalg.inv(Mt)
            except np.linalg.LinAlgError:
                break  # a singular total mass (an added-mass spike): no pole from here
            L = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ C, -Minv @ B]])
            vals, vecs = np.linalg.eig(L)
            om = 1j * vals
            pos = np.flatnonzero(om.real > 0)
            if pos.size == 0:
                break
            # follow the pole of this mode: among the poles whose potential
            # energy is mostly in it, the nearest (a nearest-only rule jumps
            # to a neighbouring mode's pole when two lie close, e.g. the
            # catamaran's heave and pitch at 1.57 and 1.52 rad/s)
            own = [k for k in pos if _energy_share(vecs[:n, k], C, modes, restored, name) > 0.5]
            cand = np.array(own if own else pos)
            j = int(cand[np.argmin(np.abs(om[cand] - target))])
            new = complex(om[j])
            done = abs(new - target) < 1e-10 * abs(new)
            target = pole = new
            shape = vecs[:n, j]
            if done:
                break
        if pole is None or not (w_grid[0] < pole.real < w_grid[-1]):
            continue
        q = math.inf if pole.imag >= 0 else pole.real / (-2 * pole.imag)
        if q < q_min:
            continue
        if restored:
            energy = np.abs(shape[restored]) ** 2 * np.abs(np.diag(C)[restored])
            dominant = modes[restored[int(np.argmax(energy))]] if energy.max() > 0 else name
        else:
            dominant = name
        if any(abs(pole - r.pole) <= 1e-6 * abs(pole) for r in out):
            continue  # the same pole from another mode's start
        out.append(MotionResonance(mode=dominant, model=motions.model, omega=float(pole.real), q_factor=float(q),
                                   pole=pole))
    out.sort(key=lambda r: r.omega)
    return out


def peak_vertices(omega, mag, *, floor: float = 0.1, gain: float = 2e-3, exclude=(), near=None) -> list:
    """Frequencies that would raise the sampled local maxima of |H| by more than ``gain``.

    Around each sampled local maximum k of ``mag`` that reaches ``floor`` of its
    largest value, 1/|H|^2 is fitted by the parabola through the samples k-1,
    k, k+1 (exact for a Lorentzian peak, |H|^2 = a / ((w - w0)^2 + G^2), and a
    good local model of any smooth maximum).  Its vertex predicts the peak's
    frequency and height; where the predicted height exceeds the sampled one by
    more than ``gain`` (relative), the vertex is returned: one more sample there
    moves the sampled maximum onto the peak.  A peak whose samples already sit
    within ``gain`` of its top gives nothing, so repeated calls stop.

    Parameters
    ----------
    omega : (n,) float, rad/s, increasing and distinct
    mag : (n,) float, |H| on ``omega``
    floor : float
        Only maxima of at least ``floor`` times max |H|.
    gain : float
        Relative height gain below which a peak counts as resolved.
    exclude : iterable of (omega_0, half_width)
        Frequency bands (within ten half-widths) left alone: the gap
        resonances, which have their own points.
    near : iterable of (omega_0, half_width), optional
        Only the largest maximum and the maxima within four half-widths of
        one of these (the motion resonances) are refined; None: every maximum.

    Returns
    -------
    list of float, rad/s
    """
    omega = np.asarray(omega, dtype=float)
    mag = np.asarray(mag, dtype=float)
    out = []
    if omega.size < 3:
        return out
    top = float(mag.max())
    k_top = int(np.argmax(mag))
    for k in range(1, omega.size - 1):
        m = mag[k]
        if not (m >= mag[k - 1] and m >= mag[k + 1]) or m < floor * top or m <= 0:
            continue
        if any(abs(omega[k] - w0) < 10 * hw for w0, hw in exclude):
            continue
        if near is not None and k != k_top and not any(abs(omega[k] - w0) < 4 * hw for w0, hw in near):
            continue
        x = omega[k - 1:k + 2] - omega[k]
        c = np.polyfit(x, 1.0 / np.maximum(mag[k - 1:k + 2], 1e-300) ** 2, 2)
        if c[0] <= 0:
            continue
        v = -c[1] / (2 * c[0])
        low = c[2] - c[1] ** 2 / (4 * c[0])  # the parabola's minimum: 1 / peak^2
        if not (x[0] < v < x[2]) or low <= 0:
            continue
        if 1.0 / math.sqrt(low) > (1.0 + gain) * m:
            out.append(float(omega[k] + v))
    return out


def _scored_candidates(omega, response, *, jump: float = 0.2):
    """(score, omega) pairs of :func:`refine_peaks`, scores in units of the
    response's largest magnitude (so candidates of different responses compare)."""
    omega = np.asarray(omega)
    mag = np.abs(np.asarray(response))
    top = max(float(mag.max()), 1e-300)
    scored = []
    for i in range(omega.size - 1):
        big = max(mag[i], mag[i + 1], 1e-300)
        ch = abs(mag[i + 1] - mag[i]) / big
        if ch > jump:
            scored.append((ch * big, 0.5 * (omega[i] + omega[i + 1])))
    for i in range(1, omega.size - 1):
        if mag[i] >= mag[i - 1] and mag[i] >= mag[i + 1] and min(mag[i - 1], mag[i + 1]) < 0.5 * mag[i]:
            h = 0.25 * min(omega[i + 1] - omega[i], omega[i] - omega[i - 1])
            scored += [(mag[i], omega[i] - h), (mag[i], omega[i] + h)]
    return [(sc / top, w) for sc, w in scored]


MOTION_RESONANCE_POINTS = np.array([-2.0, -1.0, 0.0, 1.0, 2.0])  # in half-widths
REFINE_PASSES = 3
MAX_NEW_PER_PASS = 12
PEAK_PASSES = 4  # vertex passes of step 3; each one at most halves a peak's height error (usually far more)
PEAK_GAIN = 2e-3  # a sampled maximum within 0.2 % of its predicted top is resolved


def _responses(mot, loads, mot2, loads2, cuts):
    """Every reported transfer function: loads at every cut and component
    and every motion, of both models."""
    out = [L.total(c.name, comp) for L in (loads, loads2) for c in cuts for comp in COMPONENTS]
    out += [m.rao[:, j] for m in (mot, mot2) for j in range(len(m.modes))]
    return out


JUDGED_OVERALL_BEAMS = 1.7  # judged wavelengths: above this many overall beams (issue 9)
JUDGED_RESONANCE_BAND = 0.03  # ... and farther than this (relative, in wavelength) from a gap resonance


def judged_frequencies(omega, stations, resonances, g: float = 9.81) -> np.ndarray:
    """(n_omega,) bool: wavelengths above 1.7 overall beams and farther than
    3 % from every reported gap resonance (the accuracy criterion's band)."""
    lam = wavelength(np.asarray(omega), g)
    ok = lam > JUDGED_OVERALL_BEAMS * overall_beam(stations)
    for r in resonances:
        lam_r = wavelength(r.location, g)
        ok &= np.abs(lam / lam_r - 1.0) > JUDGED_RESONANCE_BAND
    return ok


def estimated_accuracy(omega, stations, resonances, motions, loads, g: float = 9.81) -> dict:
    """Estimated relative discretisation error of every reported response.

    The error estimate (``error()``) relative to max(|H|, 0.1 max |H|), the
    maximum taken over the judged frequencies (:func:`judged_frequencies`).

    Returns
    -------
    dict: 'cut/component' and 'motion/mode' to {'worst', 'median',
    'wavelength_worst' (m)}
    """
    ok = judged_frequencies(omega, stations, resonances, g)
    lam = wavelength(np.asarray(omega), g)
    items = [(f"{c.name}/{k}", loads.total(c.name, k), loads.error(c.name, k)) for c in loads.cuts for k in COMPONENTS]
    items += [(f"motion/{m}", motions[m], motions.error(m)) for m in motions.modes]
    out = {}
    if not ok.any():
        return out
    for name, h, e in items:
        a = np.abs(h[ok])
        rel = e[ok] / np.maximum(a, 0.1 * max(a.max(), 1e-300))
        i = int(np.argmax(rel))
        out[name] = {"worst": float(rel[i]), "median": float(np.median(rel)), "wavelength_worst": float(lam[ok][i])}
    return out


def refine_peaks(omega, response, *, jump: float = 0.2, max_new: int = 40):
    """Frequencies to add where a sampled magnitude |response| (n_omega,) is
    not resolved: midpoints of intervals over which it changes by more than
    ``jump`` of the larger end, and quarter-spacing points around every local
    maximum whose neighbours fall below half of it.  Returns the new
    frequencies (at most ``max_new``, the largest changes first)."""
    scored = sorted(_scored_candidates(omega, response, jump=jump), key=lambda t: -t[0])
    return np.array(sorted({w for _, w in scored[:max_new]}))


def narrow_peaks(omega, response, resonances=(), *, ratio: float = 0.5) -> list:
    """Sharp local maxima of |response| the grid does not resolve.

    A peak whose neighbours are both below ``ratio`` of it is fitted with a
    Lorentzian |H|^2 = a / ((w - w0)^2 + G^2) through its three samples; the
    quality factor is w0 / (2 G).  Peaks within ten half-widths of a known
    resonance are skipped (they are resolved and reported there).

    Returns
    -------
    list of dict with omega, q_factor, peak
    """
    omega = np.asarray(omega)
    mag2 = np.abs(np.asarray(response)) ** 2
    out = []
    for i in range(1, omega.size - 1):
        if not (mag2[i] >= mag2[i - 1] and mag2[i] >= mag2[i + 1]):
            continue
        if max(mag2[i - 1], mag2[i + 1]) >= ratio**2 * mag2[i]:
            continue
        if any(abs(omega[i] - r.omega) < 10 * r.half_width for r in resonances):
            continue
        # 1/|H|^2 is a parabola in w for a Lorentzian.
        c = np.polyfit(omega[i - 1:i + 2], 1.0 / mag2[i - 1:i + 2], 2)
        if c[0] <= 0:
            continue
        w0 = -c[1] / (2 * c[0])
        g2 = (np.polyval(c, w0)) / c[0]
        if g2 <= 0:
            continue
        out.append({"omega": float(w0), "q_factor": float(w0 / (2 * math.sqrt(g2))), "peak": float(np.sqrt(mag2[i]))})
    return out


@dataclass(frozen=True)
class PreAnalysis:
    """What :func:`check_before_analysis` built: hydrostatics, the stations
    (all, and the wet ones), the mass model of the wet stations and the base
    frequency grid (rad/s, ascending)."""

    hydrostatics: Any
    all_stations: tuple
    stations: tuple
    ship: Any
    omega: np.ndarray
    b_m: float


def check_before_analysis(hull: Hull, settings: AnalysisSettings, mass_cfg: MassConfig, *, source: str = "hull",
                          sea_states=()) -> PreAnalysis:
    """Every check of the analysis that needs no section solution: a positive
    GM_T, a wet station, the mass model (mass against displacement, the roll
    radius of gyration's mass split, finite data), the cross-deck neutral
    axis inside the hull's height, and, given ``sea_states``, that each sea
    state has wave energy on the frequency grid.

    :func:`analyse` starts with it and :func:`swath_fe.pipeline.check_inputs`
    (``swath-fe validate`` and ``run`` before anything is computed) calls it,
    so ``validate`` refuses exactly what the analysis would refuse, seconds
    earlier, with the same message.

    Raises
    ------
    ValueError
        Naming ``source``, the key and the value.
    """
    z_g = float(mass_cfg.z_g)
    hydro = hull.hydrostatics(z_g=z_g, rho=settings.rho)
    if hydro.gm_t is not None and hydro.gm_t <= 0:
        raise ValueError(
            f"{source}: the transverse metacentric height GM_T = {hydro.gm_t:.4g} m is not positive "
            f"(z_B = {hydro.vcb:.4g} m, BM_T = {hydro.bm_t:.4g} m, mass.z_g = {z_g:.4g} m): the hull is unstable; "
            "lower mass.z_g or check the hull's placement (hull.draft, hull.translate)"
        )
    h = float(settings.neutral_axis_height)
    z_top = float(np.max(hull.vertices[:, 2]))
    z_bottom = float(np.min(hull.vertices[:, 2]))
    height = z_top - z_bottom
    if not math.isfinite(h) or h > z_top + height or h < z_bottom:
        # Far outside the hull (1000 m for a deck at 8.3 m gave a cross-deck
        # moment 100 times too large): an input error, not a design.  Up to
        # one hull height above the mesh is allowed: the deck of a catamaran
        # mesh is often not modelled (examples/catamaran: axis 5 m, mesh top 4 m).
        raise ValueError(
            f"{source}: crossdeck.neutral_axis_height = {h!r} m lies outside the hull, whose mesh spans "
            f"z = {z_bottom:.4g} to {z_top:.4g} m (at most one hull height above its top is accepted); give the "
            "cross-deck's neutral axis height above the waterline in m"
        )
    all_st = tuple(hull.stations(n=settings.n_stations))
    stations = tuple(s for s in all_st if s.kind != KIND_DRY)
    if not stations:
        raise ValueError(f"{source}: no wet station: the hull does not reach below the waterline")
    ship = _ship_mass(stations, settings, mass_cfg, hydro, source)
    b_m = overall_beam(stations)
    omega = np.sort(np.asarray(settings.omega, dtype=float)) if settings.omega is not None else \
        np.sort(base_grid(b_m, settings))
    for i, ss in enumerate(sea_states):
        spectrum = getattr(ss, "spectrum", ss)
        outside = float(spectrum.energy_fraction_outside(omega[0], omega[-1]))
        if not outside < 0.99:
            name = getattr(ss, "name", f"sea_states[{i}]")
            raise ValueError(
                f"{source}: sea_states[{i}] ({name!r}, tp = {float(spectrum.tp):.4g} s): "
                f"{min(outside, 1.0):.1%} of its wave energy lies outside the frequency grid "
                f"[{omega[0]:.4g}, {omega[-1]:.4g}] rad/s, so its statistics would be empty; check "
                f"sea_states[{i}].tp (s) or widen frequencies.lambda_over_bm")
    return PreAnalysis(hydrostatics=hydro, all_stations=all_st, stations=stations, ship=ship, omega=omega, b_m=b_m)


def gap_resonances(sections, x, kinds, rep: int, omega_min: float, omega_max: float, *, keys=None, **res_kw):
    """(resonances, bands): the representative section's gap resonances
    (:func:`swath_fe.hydro.resonance.find_resonances` between the two
    frequencies, rad/s) and each followed along the hull
    (:func:`swath_fe.gap_bands.find_gap_bands`); one pool task."""
    res = find_resonances(sections[rep], omega_min, omega_max, **res_kw)
    bands = find_gap_bands(sections, x, kinds, rep, res, g=res_kw.get("g", 9.81),
                           gap_damping=res_kw.get("gap_damping", 0.0), keys=keys)
    return tuple(res), bands


def analyse(hull: Hull, settings: AnalysisSettings, mass_cfg: MassConfig, *, source: str = "hull",
            callback=None, checked: PreAnalysis | None = None) -> Analysis:
    """Run the strip-model analysis of a hull.

    Parameters
    ----------
    hull : Hull
    settings : AnalysisSettings
    mass_cfg : MassConfig
    source : str
        Name used in error messages (the config file).
    callback : callable, optional
        ``callback(done, total)`` progress in section-frequency solutions.
    checked : PreAnalysis, optional
        What :func:`check_before_analysis` returned for these same hull,
        settings and mass (swath_fe.pipeline.check_inputs ran it); default:
        run it here (slicing SWATH 4's 40 stations twice cost 0.9 s).

    Returns
    -------
    Analysis
    """
    notes = []
    pre = checked if checked is not None else check_before_analysis(hull, settings, mass_cfg, source=source)
    hydro, all_st, stations = pre.hydrostatics, pre.all_stations, pre.stations
    for s in all_st:
        if s.note:
            notes.append(f"station x = {s.x:.4g} m: {s.note}")
    b_m = overall_beam(stations)
    sections = _sections(stations, settings.n_panels)
    # the largest section: the resonance search and the junction line; the
    # midship section: the report's 2D model
    rep = int(np.argmax([s.area for s in stations]))
    mid = midship_index(stations, hydro.lcf if hydro.lcf is not None and math.isfinite(hydro.lcf) else 0.0)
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
    bands: tuple = ()
    search = settings.adapt and settings.omega is None
    band_args = (sections, [s.x for s in stations], [s.kind for s in stations], rep, omega.min(), omega.max())
    res_kw = dict(n_scan=48, g=settings.g, gap_damping=settings.gap_damping)
    band_kw = dict(keys=[section_key(sec) for sec in sections], **res_kw)
    # One process pool for every solve of the adaptive grid (the first grid
    # and each batch of added frequencies): starting one per batch cost
    # about a second each, a quarter of the SWATH 4 analysis.  Sized on the
    # base grid plus the five points per gap resonance.
    n_distinct = len({section_key(sec) for sec in sections})
    n_workers = default_workers(n_distinct, omega.size + (15 if search else 0), settings.workers)
    with process_pool(min(n_workers, n_distinct)) if n_workers > 1 and n_distinct > 1 else \
            contextlib.nullcontext() as pool:
        # The gap-resonance search (about 1,200 small eigenvalue problems on
        # the largest section) runs in a pool worker while the others solve
        # the base grid: a worker's BLAS is single-threaded, and this
        # process's threaded BLAS made each 70 x 70 eigenvalue problem 12
        # times slower when the machine was busy (33 s against 2.7 s).
        found = pool.submit(gap_resonances, *band_args, **band_kw) if (search and pool is not None) else None
        strips = _solve(stations, sections, omega, settings, callback, pool=pool)
        if search:
            res, bands = found.result() if found is not None else gap_resonances(*band_args, **band_kw)
            resonances = tuple(res)
            extra = [r.omega + np.array([-2.0, -1.0, 0.0, 1.0, 2.0]) * r.half_width for r in res
                     if omega.min() < r.omega < omega.max()]
            if extra:
                new = np.setdiff1d(np.unique(np.concatenate(extra)), omega)
                if new.size:
                    strips = strips.merged(_solve(stations, sections, new, settings, callback, pool=pool))
        ship, mot, loads = _downstream(stations, strips, settings, mass_cfg, hydro, source)
        mot2, loads2 = _model_2d(stations, strips, ship, hydro, mid, settings)
        state = {"strips": strips, "ship": ship, "mot": mot, "loads": loads, "mot2": mot2, "loads2": loads2}

        def add(new) -> bool:
            """Solve the new frequencies (those not on the grid yet) and redo the
            downstream stages; False when there is nothing new."""
            om = state["strips"].omega
            new = np.unique(np.asarray(new, dtype=float))
            new = new[(new > 0) & ~np.isin(np.round(new, 12), np.round(om, 12))]
            if new.size == 0:
                return False
            st = state["strips"].merged(_solve(stations, sections, new, settings, callback, pool=pool))
            sh, m, ld = _downstream(stations, st, settings, mass_cfg, hydro, source, ship=state["ship"])
            m2, ld2 = _model_2d(stations, st, sh, hydro, mid, settings)
            state.update(strips=st, ship=sh, mot=m, loads=ld, mot2=m2, loads2=ld2)
            return True

        def all_motion_resonances():
            return motion_resonances(state["mot"]) + motion_resonances(state["mot2"])

        if settings.adapt and settings.omega is None:
            # 1. The resonances of the equations of motion of both models (heave,
            # roll, pitch; roll is a nearly undamped pole in potential flow): the
            # complex pole from the coefficients on the grid, and points across
            # its width.
            add(np.concatenate([[0.0]] + [r.omega + MOTION_RESONANCE_POINTS * r.half_width
                                          for r in all_motion_resonances()]))
            # 2. Every reported response (loads at every cut and component, every
            # motion, both models): points where one changes fast or peaks
            # sharply, the largest changes (relative to each response's maximum)
            # first, at most MAX_NEW_PER_PASS per pass.  The gap resonances
            # already have their points.
            for _ in range(REFINE_PASSES):
                om = state["strips"].omega
                cand = []
                for resp in _responses(state["mot"], state["loads"], state["mot2"], state["loads2"], settings.cuts):
                    cand += _scored_candidates(om, resp)
                cand.sort(key=lambda t: -t[0])
                new = []
                for _, w in cand:
                    if len(new) >= MAX_NEW_PER_PASS:
                        break
                    if any(abs(w - r.omega) < 10 * r.half_width for r in resonances) or w in new:
                        continue
                    if band_mask([w], bands)[0]:
                        continue  # another station's gap pole: screened, not refined
                    new.append(w)
                if not add(new):
                    break
            # 3. The peaks at their tops: for every reported response, its
            # largest maximum and its maxima within four half-widths of a motion
            # resonance get the vertex of the parabola in 1/|H|^2 through the
            # samples around them, until none is more than PEAK_GAIN below its
            # predicted top.  This takes the motion resonances' own peaks and the
            # loads' maxima beside them (where a heave-driven load meets the
            # diffraction part, its maximum sits a few half-widths off the pole),
            # which step 2 leaves when they change by less than its 20 % between
            # neighbours.  (Every maximum of every response would add about 150
            # frequencies to SWATH 4's 197, most of them on short-wave ripples.)
            gaps = [(r.omega, r.half_width) for r in resonances]
            # the bands as (centre, half-width / 10): peak_vertices leaves ten half-widths alone
            gaps += [(0.5 * (b.omega_min + b.omega_max), (b.omega_max - b.omega_min) / 20.0) for b in bands]
            for _ in range(PEAK_PASSES):
                om = state["strips"].omega
                uq = np.flatnonzero(np.diff(om, prepend=-np.inf) > 1e-9 * om)  # near-duplicate frequencies out
                verts = []
                poles = [(r.omega, r.half_width) for r in all_motion_resonances()]
                for resp in _responses(state["mot"], state["loads"], state["mot2"], state["loads2"], settings.cuts):
                    for v in peak_vertices(om[uq], np.abs(resp)[uq], gain=PEAK_GAIN, exclude=gaps, near=poles):
                        if np.min(np.abs(om - v)) > 1e-6 * v and all(abs(v - u) > 1e-4 * v for u in verts):
                            verts.append(v)
                if not add(verts):
                    break
    strips, ship, mot, loads, mot2, loads2 = (state[k] for k in ("strips", "ship", "mot", "loads", "mot2", "loads2"))
    omega = strips.omega
    motion_res = tuple(all_motion_resonances())
    mot, loads, mot2, loads2 = discretisation_errors(
        strips, ship, mot, loads, mot2, loads2, rep=mid, length_2d=hydro.volume / stations[mid].area,
        cuts=settings.cuts, volume_zb=hydro.volume * hydro.vcb, stations=stations, hydro=hydro, settings=settings)
    if strips.extrapolated:
        acc = estimated_accuracy(omega, stations, resonances, mot, loads)
        over = [f"{name} {d['worst']:.1%} at {d['wavelength_worst']:.4g} m" for name, d in acc.items()
                if d["worst"] > settings.tolerance]
        if over:
            notes.append(f"warning: estimated discretisation error above the tolerance {settings.tolerance:.1%} "
                         f"(of max(|H|, 0.1 max|H|), wavelengths above {JUDGED_OVERALL_BEAMS} overall beams): "
                         + "; ".join(over) + " (the extrapolated result's estimated error, above the actual one at 99 % "
                         "of the points measured against 4x panels; raise stations.n_panels to lower it; "
                         "at a potential-flow motion resonance the levels' poles are farther apart than its width)")
    # the damped sections (what the loads and the load cases use) and the
    # regular-wave linearisations of both models
    damped, _, lin = damp_strip(strips, ship, settings.roll_damping, volume_zb=hydro.volume * hydro.vcb)
    _, _, lin2, kappa = model_2d(stations, strips, ship, hydro, mid, settings)
    notes.append(f"2D model: midship section at x = {stations[mid].x:.4g} m, L_2d = V / A_mid = "
                 f"{mot2.length:.4g} m, waterline breadth scaled by {kappa:.3f} to the ship's A_wp / L_2d")
    for b in bands:
        q_lo, q_hi = b.q_range
        l_lo, l_hi = b.wavelengths(settings.g)
        notes.append(f"gap resonance ({b.symmetry}) followed over {len(b.x)} stations: poles at "
                     f"{b.omega_min:.4g}-{b.omega_max:.4g} rad/s (lambda / B_m {l_lo / b_m:.3g}-{l_hi / b_m:.3g}, "
                     f"Q {q_lo:.3g}-{q_hi:.3g}); strip-model maxima there are screened out of the peak searches")
    narrow = narrow_peaks(omega, loads.total("crossdeck_midpoint", "M"), resonances)
    for pk in narrow:
        notes.append(f"narrow peak of the midpoint M at {pk['omega']:.5g} rad/s (Q ~ {pk['q_factor']:.3g}), not "
                     "resolved by the grid: a near-trapped 2D gap resonance of another station")
    notes.extend(ship.notes)
    notes.extend(mot.notes)
    rd = settings.roll_damping
    if rd.enabled:
        notes.append(f"viscous roll damping: linear {rd.linear_fraction:g} of critical, cross-flow drag "
                     f"C_D = {rd.drag_coefficient:g} (B2 = {lin.b2:.4g} N m s^2), linearised at wave amplitude "
                     f"{rd.reference_amplitude:g} m; sea states use the stochastic linearisation")
    else:
        notes.append("viscous roll damping: none (linear_fraction = drag_coefficient = 0): potential-flow roll only")
    if rd.vertical_enabled and lin is not None and lin.vertical is not None:
        notes.append(f"viscous heave and pitch damping: vertical cross-flow drag C_D = "
                     f"{rd.heave_pitch_drag_coefficient:g} on every station's contour, linearised on each station's "
                     f"vertical velocity at wave amplitude {rd.reference_amplitude:g} m "
                     f"(at most {lin.vertical.velocity.max():.3g} m/s); sea states use the stochastic linearisation")
    elif not rd.vertical_enabled:
        notes.append("viscous heave and pitch damping: none (heave_pitch_drag_coefficient = 0): potential-flow "
                     "heave and pitch only")
    return Analysis(hull=hull, hydrostatics=hydro, stations=stations, strips=damped, mass=ship, motions=mot,
                    motions_2d=mot2, loads=loads, loads_2d=loads2, resonances=resonances, b_m=b_m, omega=omega,
                    settings=settings, representative=rep, notes=tuple(notes),
                    b_demihull=demihull_max_beam(stations), motion_resonances=motion_res, strips_undamped=strips,
                    roll_linearisation=lin, roll_linearisation_2d=lin2, midship=mid, gap_bands=tuple(bands))
