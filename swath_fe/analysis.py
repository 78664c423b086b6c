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
from .procpool import process_pool, release_free_memory
from .conventions import COMPONENTS, DEFAULT_HEADINGS, frequency_of_wavelength, wavelength
from .validators import headings as check_headings
from .cut_loads import Cut, CutLoads, cut_loads
from .mass import MassConfig, ShipMass, build_ship_mass, section_layout
from .motions import Motions, solve_2d, solve_strip
from .accuracy import (EXPECTED_RATIO, EXPECTED_RATIO_MOMENT_MODES, JUDGED_OVERALL_BEAMS, discretisation_errors,
                       estimated_accuracy, tolerance_messages)
from .frequency_grid import base_grid, narrow_peaks, peak_vertices, scored_candidates
from .model2d import midship_index, model_2d
from .motion_resonances import motion_resonances
from .roll_damping import RollDampingConfig, damp_2d, damp_strip

LOG = logging.getLogger(__name__)

DEFAULT_STRIP_PANELS = 60  # per demihull: ~2 % on demihull loads, see README

#: The strip model's choices for the oblique headings' incident and diffraction problems
#: (:attr:`AnalysisSettings.oblique_model`, :func:`swath_fe.headings.oblique_model`).
OBLIQUE_MODELS = ("exact", "strip")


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
    headings : tuple of float, deg
        Wave headings (:data:`swath_fe.conventions.HEADING_CONVENTION`;
        ``[frequencies] headings``).  The analysis' own transfer functions
        (``motions``, ``loads``) are the beam sea's; every heading gets its
        own in :attr:`Analysis.heading_responses` (:mod:`swath_fe.headings`).
        Default ``(90,)``: beam seas only, the results of before headings existed.
    oblique_model : {'exact', 'strip'}
        How the strip model solves the incident and diffraction problems of
        the oblique headings (``[frequencies] oblique_model``):
        ``'exact'`` (default): the long cylinder in oblique waves (Ursell's
        oblique source), the Salvesen-Tuck-Faltinsen strip approximation only
        within 1.15 deg of head and following seas, where that problem is
        singular; ``'strip'``: the strip approximation at every heading, whose
        headings all share the 2D matrices at K (cheaper; it neglects the
        kx^2 term, 3-17 % off the 3D backend on a long twin at 8 overall
        beams where 'exact' is 0.7-2.4 %: docs/theory/oblique.md).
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
    headings: tuple = DEFAULT_HEADINGS
    oblique_model: str = "exact"

    def __post_init__(self):
        object.__setattr__(self, "headings", check_headings(self.headings, name="headings"))
        if self.oblique_model not in OBLIQUE_MODELS:
            raise ValueError(f"[frequencies] oblique_model = {self.oblique_model!r}: expected one of "
                             f"{', '.join(repr(m) for m in OBLIQUE_MODELS)}")
        if self.backend not in ("strip", "capytaine"):
            raise ValueError(f"[hydro] backend = {self.backend!r}: expected 'strip' or 'capytaine'")


#: The widening, either side in frequency, of the beam sea's gap bands moved to an oblique heading
#: (:meth:`Analysis.gap_spike_mask`).
OBLIQUE_BAND_MARGIN = 0.05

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


def _at_frequencies(omega) -> np.ndarray:
    """(n,) float: :meth:`Analysis.at`'s frequencies, checked (finite, > 0, 1-D, not empty)."""
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ValueError(f"omega must be a non-empty 1-D array of finite frequencies > 0 rad/s, got {omega!r}")
    return w


def _at_key(model: str, w: np.ndarray, beta: float) -> tuple:
    """The cache key of :meth:`Analysis.at`: the model, the exact bits of ``w`` and an oblique heading."""
    return (model, w.tobytes()) if beta == 90.0 else (model, w.tobytes(), beta)


def _grid_points(grid: np.ndarray, w: np.ndarray):
    """(indices of the nearest grid points, whether all of w are on the grid)."""
    idx = np.searchsorted(grid, w).clip(0, grid.size - 1)
    idx_lo = (idx - 1).clip(0, grid.size - 1)
    pick = np.where(np.abs(grid[idx_lo] - w) < np.abs(grid[idx] - w), idx_lo, idx)
    return pick, bool(np.all(np.abs(grid[pick] - w) <= ON_GRID_RTOL * w))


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
    # the strip model at every heading of settings.headings (swath_fe.headings.HeadingResponses),
    # None when the settings ask for the beam sea alone
    heading_responses: object = None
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

    def at(self, omega, model: str = "strip", heading: float = 90.0) -> FrequencyResponse:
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
        heading : float, deg
            One of the analysis' headings (:attr:`headings`; the 2D model is a
            beam-sea model: 90 only).  Off the grid the incident and
            diffraction problems of the heading are solved at ``omega`` too
            (:mod:`swath_fe.headings`).

        Returns
        -------
        FrequencyResponse
            Shared by equal requests: do not modify its arrays.
        """
        check_model(model)
        w = _at_frequencies(omega)
        beta = float(heading)
        if beta != 90.0:
            if model != "strip":
                raise ValueError(f"the {model!r} model is a beam-sea model (heading 90 deg), asked for {heading!r} deg")
            self.heading(beta)  # a heading of the analysis, or ValueError naming them
        key = _at_key(model, w, beta)
        hit = self._at_cache.get(key)
        if hit is not None:
            return hit
        if beta != 90.0:
            return self._at_cache.put(key, self._at_heading(w, beta))
        return self._at_cache.put(key, self._at_beam(w, model))

    def _at_beam(self, w, model: str, undamped=None) -> FrequencyResponse:
        """:meth:`at` in beam seas; ``undamped``: the stations' solutions at ``w`` when solved already."""
        pick, on_grid = _grid_points(np.asarray(self.omega, dtype=float), w)
        if on_grid:
            mot = self.motions if model == "strip" else self.motions_2d
            loads = self.loads if model == "strip" else self.loads_2d
            return FrequencyResponse(w.copy(), model, self.strips.take(pick), mot.take(pick, w),
                                     loads.take(pick, w), True)
        st, hydro, ship = self.settings, self.hydrostatics, self.mass
        if undamped is None:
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
        return FrequencyResponse(w.copy(), model, damped, mot, loads, False)

    def at_headings(self, omega, headings) -> dict:
        """:meth:`at` of the strip model at several headings and the same frequencies, solved together.

        Off the grid, :meth:`at` at each heading solves the stations' radiation
        problems at ``omega`` again and each heading's section problems on their
        own.  Here the radiation problems are solved once and the headings'
        section problems together (:func:`swath_fe.headings.solve_oblique_problems`:
        the headings that share a section's matrices, one |cos beta| of the exact
        problem or every heading of the strip approximation, in one solve), so
        five headings cost about what two did.  Each answer equals :meth:`at` at
        its heading bitwise, and goes into the same cache.

        Parameters
        ----------
        omega : float or (n,) float, rad/s
            Finite, > 0.
        headings : sequence of float, deg
            Headings of the analysis (:attr:`headings`).

        Returns
        -------
        dict {heading (float, deg): FrequencyResponse}, in the order of ``headings``
        """
        w = _at_frequencies(omega)
        bs = [float(b) for b in headings]
        todo = []
        for b in bs:
            grid = self.omega if b == 90.0 else self.heading(b).motions.omega  # heading(): ValueError naming them
            on_grid = _grid_points(np.asarray(grid, dtype=float), w)[1]
            if not on_grid and self._at_cache.get(_at_key("strip", w, b)) is None and b not in todo:
                todo.append(b)
        if len(todo) > 1:
            from .headings import solve_oblique_problems

            st = self.settings
            LOG.info("re-solving %d stations at %d frequencies off the analysis grid, headings %s deg",
                     len(self.stations), w.size, ", ".join(f"{b:g}" for b in todo))
            sections = _sections(self.stations, st.n_panels)
            undamped = _solve(self.stations, sections, w, st, None)
            shared = solve_oblique_problems(sections, w, [b for b in todo if b != 90.0], st)
            for b in todo:
                out = self._at_beam(w, "strip", undamped) if b == 90.0 else \
                    self._at_heading(w, b, solved=(sections, undamped, shared))
                self._at_cache.put(_at_key("strip", w, b), out)
        return {b: self.at(w, heading=b) for b in bs}

    def _at_heading(self, w, beta, solved=None) -> FrequencyResponse:
        """:meth:`at` of the strip model at an oblique heading ``beta`` (deg); ``solved``: (sections,
        the stations' solutions at ``w``, solve_oblique_problems' dict) when solved already."""
        from .headings import heading_strips, solve_oblique_sections

        r = self.heading(beta)
        pick, on_grid = _grid_points(np.asarray(r.motions.omega, dtype=float), w)
        if on_grid:
            return FrequencyResponse(w.copy(), "strip", r.strips.take(pick), r.motions.take(pick, w),
                                     r.loads.take(pick, w), True)
        st = self.settings
        if solved is None:
            LOG.info("re-solving %d stations at %d frequencies off the analysis grid, heading %g deg",
                     len(self.stations), w.size, beta)
            sections = _sections(self.stations, st.n_panels)
            solved = (sections, _solve(self.stations, sections, w, st, None), None)
        sections, undamped, shared = solved
        sb = heading_strips(undamped, sections, solve_oblique_sections(sections, w, beta, st, shared=shared))
        damped, mot, loads = _strip_response(sb, self.mass, st, self.hydrostatics)
        return FrequencyResponse(w.copy(), "strip", damped, mot, loads, False)

    def cut_sections(self, xs, omega, heading: float = 90.0):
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
        At a ``heading`` (deg) other than 90 the cuts' incident and diffraction
        problems are that heading's (:func:`swath_fe.headings.heading_strips`:
        the long cylinder in oblique waves, with the cut's x phase).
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
        strips = _solve(cuts, sections, np.asarray(omega, dtype=float), self.settings, None, workers=1)
        if float(heading) != 90.0:
            from .headings import heading_strips, solve_oblique_sections

            obl = solve_oblique_sections(sections, np.asarray(omega, dtype=float), float(heading), self.settings)
            strips = heading_strips(strips, sections, obl)
        return x, strips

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

    def sea_state_model(self, spectrum, model: str = "strip", heading: float = 90.0):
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
        beta = float(heading)
        if beta != 90.0:
            if model != "strip":
                raise ValueError(f"the {model!r} model is a beam-sea model (heading 90 deg), asked for {heading!r} deg")
            r = self.heading(beta)
            if not cfg.enabled or not cfg.depends_on_sea_state:
                return r.motions, r.loads, r.roll_linearisation
            S = np.asarray(spectrum(r.motions.omega), dtype=float)  # the headings' grid
            key = (model, S.shape, S.tobytes(), beta)
            hit = self._sea_state_cache.get(key)
            if hit is None:
                hit = self._sea_state_cache.put(key, self._strip_sea_state(r.strips_undamped, S))
            return hit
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
        base = self.strips_undamped if self.strips_undamped is not None else self.strips
        if model == "strip":
            hydro = self.hydrostatics
            vzb = hydro.volume * hydro.vcb
            if "strip" not in self._sea_state_terms:
                from .roll_damping import strip_terms

                self._sea_state_terms["strip"] = strip_terms(base, self.mass, volume_zb=vzb)
            return self._strip_sea_state(base, S, terms=self._sea_state_terms["strip"])
        mid = self.midship if self.midship >= 0 else self.representative
        mot2, loads2, lin, _ = model_2d(self.stations, base, self.mass, self.hydrostatics, mid,
                                        self.settings, spectrum_values=S)
        return mot2, loads2, lin

    def _strip_sea_state(self, strips, S, terms=None):
        """(Motions, CutLoads, Linearisation) of the undamped ``strips`` with the
        viscous damping linearised in the spectrum values ``S`` (on their grid)."""
        hydro = self.hydrostatics
        # lazy: cut_loads takes the damped sections one at a time (the sea state's
        # damped pressures are never all held: 170 MB on SWATH 4)
        damped, mot, lin = damp_strip(strips, self.mass, self.settings.roll_damping,
                                      volume_zb=hydro.volume * hydro.vcb, spectrum_values=S, terms=terms, lazy=True)
        loads = cut_loads(damped.solutions, self.mass.sections, mot, x=np.asarray(strips.x),
                          dx=np.asarray(strips.dx), cuts=self.settings.cuts)
        return mot, loads, lin

    def gap_spike_mask(self, omega=None, model: str = "strip", heading: float = 90.0) -> np.ndarray:
        """(n,) bool: True where a frequency lies on a gap resonance, not on the broad response.

        For the strip model: inside a band of :attr:`gap_bands` (some
        station's near-trapped pole, :mod:`swath_fe.gap_bands`) or within ten
        half-widths of a resonance of the representative section; for the 2D
        model (one section) only the latter.  ``omega`` (rad/s) defaults to
        the grid.  A peak search over the frequencies left is a search over
        the broad response (the peak summary, the design wave, the sweep).

        At an oblique ``heading`` solved as the exact long-cylinder problem the
        gap's sloshing mode keeps its transverse wavenumber q and decays with
        sqrt(q^2 + kx^2), so its free-surface condition K = sqrt(q^2 + K^2 cos^2 b)
        moves it to K / |sin b|: the beam sea's bands and resonances are taken
        at omega sqrt(|sin b|), widened by :data:`OBLIQUE_BAND_MARGIN` either
        side (the mode's q shifts a little with kx: on SWATH 4 at 135 deg the
        odd spike sat 0.4 % below the scaled band).  Head and following seas
        (the strip approximation, scattered waves at K) keep the beam sea's.
        """
        check_model(model)
        w = np.asarray(self.omega if omega is None else omega, dtype=float)
        b = float(heading) % 360.0
        if b % 180.0 != 90.0:
            from .headings import oblique_model

            if oblique_model(b, self.settings.oblique_model) == "exact":
                s = abs(math.sin(math.radians(b)))
                return np.any([self.gap_spike_mask(w * math.sqrt(s) * f, model) for f in
                               (1.0 - OBLIQUE_BAND_MARGIN, 1.0 - OBLIQUE_BAND_MARGIN / 2, 1.0,
                                1.0 + OBLIQUE_BAND_MARGIN / 2, 1.0 + OBLIQUE_BAND_MARGIN)], axis=0)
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
    def headings(self) -> tuple:
        """The wave headings of the analysis, deg (``settings.headings``)."""
        return tuple(self.settings.headings)

    def heading(self, beta):
        """The strip model at heading ``beta`` (deg): a :class:`swath_fe.headings.HeadingResponse`
        (motions, cut loads, global loads and their error estimates on the grid).

        Heading 90 is the analysis' own response; other headings must be in
        ``settings.headings`` (ValueError naming them otherwise).
        """
        from .headings import BEAM_SEA, HeadingResponse

        if self.heading_responses is not None:
            return self.heading_responses.heading(beta)
        if float(beta) == BEAM_SEA:
            return HeadingResponse(heading=BEAM_SEA, strips=self.strips, strips_undamped=self.strips_undamped,
                                   motions=self.motions, loads=self.loads, roll_linearisation=self.roll_linearisation,
                                   model="beam")
        raise ValueError(f"heading {beta!r} deg was not computed; the analysis' headings are {list(self.headings)} "
                         "([frequencies] headings)")

    @property
    def headings_omega(self) -> np.ndarray:
        """(k,) float, rad/s: the grid every heading's response is on (:attr:`heading_responses`' base
        grid), or :attr:`omega` when the analysis has the beam sea alone."""
        return np.asarray(self.omega if self.heading_responses is None else self.heading_responses.omega, dtype=float)

    def heading_spike_masks(self) -> np.ndarray:
        """(n_h, k) bool: :meth:`gap_spike_mask` of every heading of :attr:`heading_responses` on
        :attr:`headings_omega` (rows in the order of the headings)."""
        w = self.headings_omega
        return np.stack([self.gap_spike_mask(w, heading=b) for b in self.headings])

    def screen_gap_spikes(self, values, heading: float, omega=None) -> np.ndarray:
        """Transfer functions with an oblique heading's gap-resonance spikes screened out.

        At an oblique heading the gap's sloshing mode moves to K / |sin beta|
        (:meth:`gap_spike_mask`) and the headings' grid, which does not adapt
        to it, samples its spike at arbitrary points: a statistic would
        depend on where they fall (on SWATH 4 one point at 30 and 150 deg
        carried 92 % of the long-term exceedance of Mpitch).  The points that
        :meth:`gap_spike_mask` marks are replaced by the linear interpolation,
        in omega, of the nearest unmarked points (real and imaginary parts), as
        the design waves' peak search and the report's maps leave them out.
        At 90 and 270 deg (the beam sea's resonances, resolved by the adaptive
        grid and fitted as poles by the short-term statistics) ``values`` is
        returned as it is.

        Parameters
        ----------
        values : (..., n_omega) complex
        heading : float, deg
        omega : (n_omega,) float, rad/s, default :attr:`headings_omega`

        Returns
        -------
        (..., n_omega) complex array (a copy where points were screened)
        """
        v = np.asarray(values)
        if float(heading) % 180.0 == 90.0:
            return v
        w = np.asarray(self.headings_omega if omega is None else omega, dtype=float)
        if v.shape[-1] != w.size:
            raise ValueError(f"screen_gap_spikes: values have {v.shape[-1]} frequencies, the grid {w.size}")
        m = np.asarray(self.gap_spike_mask(w, heading=heading), dtype=bool)
        keep = ~m
        if not m.any() or keep.sum() < 2:
            return v
        out = np.array(v, dtype=complex)
        flat = out.reshape(-1, w.size)
        for r in range(flat.shape[0]):
            flat[r, m] = np.interp(w[m], w[keep], flat[r, keep].real) + 1j * np.interp(w[m], w[keep], flat[r, keep].imag)
        return out

    def heading_sea_state_model(self, spectrum, heading: float):
        """:meth:`sea_state_model` of the strip model at ``heading`` on :attr:`headings_omega` (the beam
        sea's taken at those points), so that the headings' transfer functions stack on one grid."""
        mot, loads, lin = self.sea_state_model(spectrum, "strip", heading=heading)
        w = self.headings_omega
        if mot.omega.size == w.size:
            return mot, loads, lin
        pick = np.flatnonzero(np.isin(np.asarray(self.omega, dtype=float), w))
        return mot.take(pick), loads.take(pick), lin

    @property
    def wavelength(self) -> np.ndarray:
        """(n_omega,) float, m."""
        return wavelength(self.omega, self.settings.g)

    @property
    def lambda_over_bm(self) -> np.ndarray:
        """(n_omega,) float: wavelength / B_m, B_m the maximum overall beam."""
        return self.wavelength / self.b_m


def _sections(stations, n_panels):
    """Sections of the stations with the strip panel rule
    (:func:`swath_fe.geometry.station_sections`: nested, one layout per topology)."""
    return station_sections(stations, n_panels)


def _solve(stations, sections, omega, settings, callback, *, workers=None, pool=None, with_headings=False):
    """The one path from frequencies to the section solver (and its Green
    function): every solve of the analysis, of :meth:`Analysis.at` and of
    :meth:`Analysis.cut_sections` comes here.  ``workers`` overrides
    ``settings.workers``; ``pool`` is a running process pool to use.

    ``with_headings``: also solve, on each section's beam-sea matrices, the
    oblique headings of ``settings.headings`` that the strip approximation
    solves (:func:`swath_fe.hydro.oblique.solve_strip_headings`); returns
    (StripSolution, {(section_key, canonical heading, omega bytes):
    ObliqueSolution}), the latter for :func:`swath_fe.headings.solve_headings`.
    """
    x = np.array([s.x for s in stations])
    dx = np.array([s.dx for s in stations])
    kw = dict(workers=settings.workers if workers is None else workers, callback=callback, pool=pool,
              rho=settings.rho, g=settings.g, gap_damping=settings.gap_damping, richardson=settings.richardson)
    if not with_headings:
        return solve_stations(sections, x, dx, omega, **kw)
    from functools import partial

    from .headings import section_model
    from .hydro.oblique import solve_strip_headings

    task = partial(solve_strip_headings, headings=tuple(settings.headings),
                   model=section_model(settings.oblique_model))
    strips, extras = solve_stations(sections, x, dx, omega, task=task, **kw)
    w = np.asarray(omega, dtype=float).tobytes()
    return strips, {(k, b, w): sol for k, sols in extras.items() for b, sol in sols.items()}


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


def _model_2d(stations, strips, ship, hydro, rep, settings):
    mot2, loads2, _, _ = model_2d(stations, strips, ship, hydro, rep, settings)
    return mot2, loads2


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
            callback=None, checked: PreAnalysis | None = None, heading_callback=None) -> Analysis:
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
    heading_callback : callable, optional
        ``callback(done, total)`` progress of the oblique headings' section
        solutions (one count over every heading), when ``settings.headings``
        holds more than the beam sea.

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
        # oblique headings by the strip approximation share the beam sea's matrices: solved with them
        # on the base grid (the headings' frequencies, swath_fe.headings.heading_frequencies)
        oblique = tuple(settings.headings) != DEFAULT_HEADINGS
        strips = _solve(stations, sections, omega, settings, callback, pool=pool, with_headings=oblique)
        strips, presolved = strips if oblique else (strips, {})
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
        del strips  # state holds the grid's solutions: each pass of the adaptive grid replaces them

        def add(new) -> bool:
            """Solve the new frequencies (those not on the grid yet) and redo the
            downstream stages; False when there is nothing new."""
            om = state["strips"].omega
            new = np.unique(np.asarray(new, dtype=float))
            new = new[(new > 0) & ~np.isin(np.round(new, 12), np.round(om, 12))]
            if new.size == 0:
                return False
            st = state["strips"].merged(_solve(stations, sections, new, settings, callback, pool=pool))
            # the previous grid's solutions go now, before the downstream stage builds its damped copy of
            # these: the merge, the copy and the old grid together had made the analysis' peak memory
            state["strips"] = st
            release_free_memory()
            sh, m, ld = _downstream(stations, st, settings, mass_cfg, hydro, source, ship=state["ship"])
            m2, ld2 = _model_2d(stations, st, sh, hydro, mid, settings)
            state.update(strips=st, ship=sh, mot=m, loads=ld, mot2=m2, loads2=ld2)
            release_free_memory()  # the downstream stage's damped copy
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
                    cand += scored_candidates(om, resp)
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
        over, bound = tolerance_messages(acc, settings.tolerance, mot, float(mot.length))
        where = (f"(of max(|H|, 0.1 max|H|), wavelengths above {JUDGED_OVERALL_BEAMS} overall beams)")
        if over:
            notes.append(f"warning: estimated discretisation error above the tolerance {settings.tolerance:.1%} "
                         f"{where}: " + "; ".join(over) + " (the extrapolated result's error bound, above the actual "
                         "error at 99 % of the points measured against 4x panels; here the expected error, the bound "
                         f"over {EXPECTED_RATIO:g} ({EXPECTED_RATIO_MOMENT_MODES:g} for pitch and yaw), exceeds the "
                         "tolerance too; raise stations.n_panels to lower it; at a potential-flow motion resonance the "
                         "levels' poles are farther apart than its width)")
        if bound:
            notes.append(f"the discretisation error bound exceeds the tolerance {settings.tolerance:.1%} {where} "
                         "for " + "; ".join(bound) + f", but the expected error (the bound over {EXPECTED_RATIO:g}, "
                         f"{EXPECTED_RATIO_MOMENT_MODES:g} for pitch and yaw: its median ratio to the actual error "
                         "where the ratio is smallest) is below it; raise stations.n_panels to tighten the bound")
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
    a = Analysis(hull=hull, hydrostatics=hydro, stations=stations, strips=damped, mass=ship, motions=mot,
                 motions_2d=mot2, loads=loads, loads_2d=loads2, resonances=resonances, b_m=b_m, omega=omega,
                 settings=settings, representative=rep, notes=tuple(notes),
                 b_demihull=demihull_max_beam(stations), motion_resonances=motion_res, strips_undamped=strips,
                 roll_linearisation=lin, roll_linearisation_2d=lin2, midship=mid, gap_bands=tuple(bands))
    if tuple(settings.headings) == DEFAULT_HEADINGS:
        return a
    # the oblique headings: the radiation problems are the analysis' own, the incident and diffraction
    # problems are solved per heading on every distinct section (swath_fe.headings)
    from dataclasses import replace as _replace

    from .headings import oblique_model, solve_headings

    # a pool only for section problems left to solve (the strip approximation's were solved with the beam
    # sea): starting one costs about a second and each worker's imports
    left = any(oblique_model(b, settings.oblique_model) == "exact" for b in settings.headings)
    n_workers = default_workers(n_distinct, omega.size, settings.workers) if left else 1
    with process_pool(min(n_workers, n_distinct)) if n_workers > 1 and n_distinct > 1 else \
            contextlib.nullcontext() as pool:
        hr = solve_headings(a, pool=pool, callback=heading_callback, sections=sections, shared=presolved)
    return _replace(a, heading_responses=hr, notes=a.notes + tuple(hr.notes))
