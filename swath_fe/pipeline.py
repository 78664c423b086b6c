"""The run orchestrator: one config through every stage to the output directory.

:func:`run` is what ``swath-fe run`` does, as a library call: every input
checked before anything is computed (:func:`check_inputs`), then hull ->
stations -> section hydrodynamics -> motions -> cut loads
(:func:`swath_fe.analysis.analyse`), the optional 3D backend
(:func:`run_3d`), the load-case stage (:func:`load_case_stage`; its design
wave and load cases come from the 3D backend with ``[hydro] backend =
"capytaine"``, from the strip model otherwise, also under ``compare``), the
short-term statistics of the loads (:func:`summary_statistics`) and the
summary document (:func:`build_summary`, ``schemas/summary.schema.json``),
written with ``results.h5`` and ``report.html`` into the output directory as
one unit (:func:`swath_fe.files.staged_directory`).  It returns a
:class:`RunResult`.

This module holds the run's stages above the analysis and the summary
document; it never prints (progress goes to the caller's callbacks, notes to
logging).  It may import every stage module of the package (config,
analysis, statistics, spectra, curphey_lee_scales, conventions, loadcases,
exporters, report, results_file, hydro3d, files), never :mod:`swath_fe.cli`,
which imports it.
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime as _dt
import json
import logging
import math
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from swath_fe import __version__
from swath_fe import files as _files
from swath_fe.files import schema_path, sha256_file
from swath_fe.conventions import COMPONENTS, HEADING_CONVENTION
from swath_fe.procpool import release_free_memory
from swath_fe.conventions import STANDARD_CUTS as LOCATIONS
from swath_fe.response_models import response_model

LOG = logging.getLogger(__name__)

SOFTWARE_NAME = "swath-fe"
SUMMARY_NAME = "summary.json"
SUMMARY_VERSION = 1
SUMMARY_SCHEMA_PATH = schema_path("summary.schema.json")


class InputError(ValueError):
    """An input of the run (config, hull file, target mesh, output directory,
    an optional dependency it asks for) is wrong or missing; raised before the
    analysis starts, one line naming the file, the key and the value."""


@dataclass(frozen=True)
class LoadCaseStageResult:
    """What the load-case stage hands to the summary.

    Attributes
    ----------
    computed : bool
        Whether load cases were built (and exported).
    equilibrium_residuals : tuple of dict
        One per case: ``{"case": name, **Equilibrium.to_dict()}``.
    manifest : pathlib.Path or None
        The exporters' manifest.json.
    design_picture : tuple or None
        (TargetMesh, (n_faces,) pressure, label) of the design case, pictured
        in the HTML report.
    design : dict or None
        The design wave: ``omega`` (rad/s), ``model`` ('strip', '2d', '3d'),
        ``cut`` and ``component`` (the summary's modelling-error block).
    """

    computed: bool = False
    equilibrium_residuals: tuple = ()
    manifest: Path | None = None
    design_picture: tuple | None = None  # (TargetMesh, face pressures, label) for the report
    # the design wave: its definition (as in the manifest) with omega (rad/s), model, cut, component
    design: dict | None = None
    spectral_manifest: Path | None = None  # manifest.json of DIR/loadcases/spectral ([load_cases] spectral = true)
    notes: tuple = ()  # warnings of the mapping onto the target mesh, also in the summary's notes
    # [[load_cases.design_waves]]: every design wave's definition (as in the manifest), in the entries' order
    design_waves: tuple = ()


def read_load_case_target(config):
    """The user FE mesh of ``load_cases.target_mesh``, scaled to m (None: the
    hull mesh is the target).  Read before the analysis, so a bad mesh fails
    at once.

    Raises
    ------
    ValueError
        Naming the config, the key and the file.
    """
    from swath_fe.loadcases import read_target_mesh

    lc = config.data.get("load_cases", {})
    if not lc.get("enabled", True) or not lc.get("target_mesh"):
        return None
    try:
        target = read_target_mesh(config.path.parent / lc["target_mesh"])
    except (ValueError, OSError) as exc:
        raise ValueError(f"{config.path}: load_cases.target_mesh = {lc['target_mesh']!r}: {exc}") from None
    from swath_fe.conventions import LENGTH_UNITS

    scale = LENGTH_UNITS[lc.get("target_units", "m")]  # the units hull.units accepts (the schema's enum)
    if scale != 1.0:
        # lengths in the mesh's unit: coordinates and shell thickness (sets, masses, density kept)
        target = dataclasses.replace(target, points=target.points * scale,
                                     thickness=None if target.thickness is None else target.thickness * scale)
    return target


def load_case_stage(analysis, config, out_dir: Path, sea_states=(), *, target=None,
                    analysis_3d=None, long_term=None) -> LoadCaseStageResult:
    """The load-case stage: design wave -> phase set -> load cases -> exporters.

    From ``config.data["load_cases"]``: the design wave of the target response
    (:func:`swath_fe.loadcases.design_wave`: its peak frequency, the amplitude
    that gives ``level`` or the most probable maximum in the first sea state,
    and the phase of the maximum), then the same wave at phases 0, step, ...,
    mapped onto the target mesh (the hull mesh's wetted faces, or a user FE
    mesh) with inertia loads (:func:`swath_fe.loadcases.build_load_cases`),
    and written with every exporter of ``output.formats`` to ``DIR/loadcases``
    with a manifest.

    Parameters
    ----------
    analysis : swath_fe.analysis.Analysis
    config : swath_fe.config.Config
    out_dir : pathlib.Path
    sea_states : sequence of swath_fe.config.SeaState
    target : swath_fe.loadcases.TargetMesh, optional
        The FE mesh already read by :func:`read_load_case_target` (default:
        read it here, or take the hull mesh).
    analysis_3d : swath_fe.hydro3d.analysis3d.Analysis3D, optional
        Given (``[hydro] backend = "capytaine"``): the design wave and the
        load cases come from the 3D backend (model ``'3d'``) unless
        ``load_cases.model`` asks for the report's 2D model.

    Returns
    -------
    LoadCaseStageResult
    """
    from swath_fe.config import export_basename
    from swath_fe.exporters import export
    from swath_fe.loadcases import TargetMesh, build_load_cases, design_wave, phase_set

    lc = dict(config.data.get("load_cases", {}))
    if not lc.get("enabled", True):
        return LoadCaseStageResult()
    formats = list(config.data.get("output", {}).get("formats", ["hdf5"]))
    if target is None and lc.get("target_mesh"):
        target = read_load_case_target(config)
    if target is None:
        # The hull mesh itself: the faces that reach below the waterline.
        v, f = analysis.hull.vertices, analysis.hull.faces
        wet = v[f][:, :, 2].min(axis=1) < 0.0
        used, inv = np.unique(f[wet], return_inverse=True)
        target = TargetMesh(points=v[used], cells=[("tri", inv.reshape(-1, 3))])
    cut, comp = lc.get("response", ["crossdeck_midpoint", "M"])
    level = lc.get("level")
    ss = sea_states[0] if level is None and sea_states else None
    import warnings

    model = lc.get("model", "strip")
    if analysis_3d is not None and model == "strip":
        model = "3d"
    multi = lc.get("design_waves")
    if multi is not None:
        # [[load_cases.design_waves]]: one design wave and phase set per entry, at its heading
        from swath_fe.loadcases.design_sets import design_wave_groups

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # grid-energy notes are reported by the statistics already
            groups, designs = design_wave_groups(analysis, multi, sea_state=sea_states[0] if sea_states else None,
                                                 model=model, analysis_3d=analysis_3d,
                                                 step_deg=lc.get("phase_step_deg", 30),
                                                 source=f"{config.path}: load_cases.design_waves",
                                                 long_term=long_term)
        # the summary's design wave (its 3D modelling-error check is of beam seas): the first at 90 deg
        design = next((d for d in designs if d.definition["heading_deg"] == 90.0), designs[0])
        cut, comp = design.definition["target"]["cut"], design.definition["target"]["component"]
        cases = None
    elif level == "long_term":
        # the equivalent design wave of the long-term value (its steepness
        # warning goes to the summary's notes, from the case definition)
        from swath_fe.loadcases import long_term_design_wave

        if long_term is None:
            raise ValueError(f"{config.path}: load_cases.level = 'long_term' needs the [long_term] climate")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            design = long_term_design_wave(analysis, long_term, cut=cut, component=comp, model=model,
                                           analysis_3d=analysis_3d)
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # grid-energy notes are reported by the statistics already
            design = design_wave(analysis, cut=cut, component=comp, level=level, sea_state=ss, model=model,
                                 analysis_3d=analysis_3d)
    if multi is None:
        cases = [design] + phase_set(omega=design.omega, amplitude=design.amplitude,
                                     step_deg=lc.get("phase_step_deg", 30), g=analysis.settings.g, name="design_phase")
    # The mapping's warnings (normals opposite to the hull's, points off the
    # contours) also go into the summary's notes: printed with the summary
    # table, before its last lines, not only as they happen.
    caught: list[str] = []

    class _Keep(logging.Handler):
        def emit(self, record):
            caught.append(" ".join(record.getMessage().split()))

    keep = _Keep(level=logging.WARNING)
    mapping_log = logging.getLogger("swath_fe.loadcases")
    mapping_log.addHandler(keep)
    try:
        if multi is None:
            case_set = build_load_cases(analysis, target, cases, model=model, masses=lc.get("masses", "hydro"),
                                        balance=bool(lc.get("balance", True)), analysis_3d=analysis_3d)
        else:
            from swath_fe.loadcases.design_sets import build_design_wave_sets

            case_set = build_design_wave_sets(analysis, target, groups, model=model, masses=lc.get("masses", "hydro"),
                                              balance=bool(lc.get("balance", True)), analysis_3d=analysis_3d)
    finally:
        mapping_log.removeHandler(keep)
    # The load cases travel to yards and class societies: their metadata names
    # the inputs relative to the config, with their sha256, not by the
    # absolute path of this machine.
    meta = dict(case_set.metadata)
    inputs = dict(meta.get("inputs", {}))
    inputs["hull"] = relative_input_path(config.hull_file, config.path.parent)
    inputs["hull_sha256"] = sha256_file(config.hull_file)
    inputs["config"] = config.path.name
    inputs["config_sha256"] = config.sha256
    if lc.get("target_mesh"):
        inputs["target_mesh"] = relative_input_path(config.path.parent / lc["target_mesh"], config.path.parent)
        inputs["target_mesh_sha256"] = sha256_file(config.path.parent / lc["target_mesh"])
    meta["inputs"] = inputs
    case_set = dataclasses.replace(case_set, metadata=meta)
    from swath_fe.config import exporter_options

    report = export(case_set, out_dir / "loadcases", formats=formats, basename=export_basename(config),
                    options=exporter_options(config))
    residuals = tuple({"case": c.name, **c.equilibrium.to_dict(), "balanced": bool(c.definition["balance"]["applied"]),
                       "pre_balance": dict(c.definition["balance"]["pre_balance"])} for c in case_set.cases)
    spectral_manifest = None
    if lc.get("spectral", False):
        spectral_manifest = spectral_case_stage(analysis, lc, target, out_dir / "loadcases" / "spectral",
                                                formats=formats, basename=export_basename(config), model=model,
                                                analysis_3d=analysis_3d, metadata={"inputs": inputs},
                                                options=exporter_options(config))
    picture = (case_set.mesh, case_set[design.name].face_pressure,
               f"design wave for {comp} at {cut}: omega {design.omega:.4g} rad/s, A {design.amplitude:.3g} m, "
               f"phase {design.phase_deg:.0f} deg" + (" (3D backend)" if model == "3d" else ""))
    return LoadCaseStageResult(computed=True, equilibrium_residuals=residuals, manifest=report.manifest,
                               design_picture=picture,
                               design={**dict(design.definition), "omega": float(design.omega), "model": model,
                                       "cut": cut, "component": comp},
                               spectral_manifest=spectral_manifest,
                               notes=tuple(dict.fromkeys(f"warning: load cases: {m}" for m in caught)),
                               design_waves=() if multi is None else tuple(dict(d.definition) for d in designs))


def long_term_stage(analysis, config):
    """The long-term statistics of ``[long_term]`` (None without a scatter diagram).

    Every global load at the standard cuts and every motion of the strip
    model (:func:`swath_fe.statistics.long_term`).

    Returns
    -------
    swath_fe.statistics.LongTermResult or None
    """
    from swath_fe.statistics import long_term

    climate = config.long_term_climate()
    if climate is None:
        return None
    lt = config.section("long_term")
    return long_term(analysis, climate, roll_linearisation=lt.get("roll_linearisation", "regular"))


def long_term_summary(analysis, config, result, load_cases: LoadCaseStageResult | None = None) -> dict:
    """The summary's ``long_term`` block (:meth:`LongTermResult.to_dict`, the missing loads,
    the equivalent design wave) and ``class_rules`` table."""
    from swath_fe.class_rules import rule_comparison

    out = {}
    if result is not None:
        d = result.to_dict()
        d["missing_loads"] = [] if len(analysis.headings) > 1 or tuple(analysis.headings) != (90.0,) else \
            ["the pitch connecting moment at oblique headings (the analysis has beam seas only: its Mpitch comes "
             "from fore-aft asymmetry alone; give [frequencies] headings)", "loads at headings other than 90 deg"]
        design = (load_cases.design if load_cases is not None else None) or {}
        waves = [w for w in (load_cases.design_waves if load_cases is not None else ()) if
                 w.get("level_source") == "long_term"]
        if waves:
            d["design_waves"] = [{"case": w.get("series_prefix"), "heading_deg": w["heading_deg"],
                                  "wavelength": w["wavelength"], "amplitude": w["amplitude"],
                                  "steepness": w["steepness"], "steeper_than_limit": w["steeper_than_limit"],
                                  **w["long_term"]} for w in waves]
            for w in waves:
                if w["steeper_than_limit"]:
                    d["notes"].append(f"the equivalent design wave of {w['long_term']['response']} at "
                                      f"{w['heading_deg']:g} deg has steepness H/lambda = {w['steepness']:.3g} > 1/7: "
                                      "no regular wave is that steep")
        if design.get("level_source") == "long_term" and not waves:  # one design wave ([load_cases] level)
            case = load_cases.equilibrium_residuals[0]["case"] if load_cases.equilibrium_residuals else None
            d["design_wave"] = {"case": case, "omega": design["omega"], "wavelength": design["wavelength"],
                                "amplitude": design["amplitude"], "phase_deg": design["phase_deg"],
                                "heading_deg": design["heading_deg"], "steepness": design["steepness"],
                                "steeper_than_limit": design["steeper_than_limit"], **design["long_term"]}
            if design["steeper_than_limit"]:
                d["notes"].append(f"the equivalent design wave of {design['long_term']['response']} has steepness "
                                  f"H/lambda = {design['steepness']:.3g} > 1/7: no regular wave is that steep")
        out["long_term"] = d
    rules = config.rules()
    if result is not None or rules is not None:
        out["class_rules"] = rule_comparison(analysis.hydrostatics.displacement, rules, result)
    return out


def spectral_case_stage(analysis, lc: dict, target, out_dir: Path, *, formats, basename: str, model: str = "strip",
                        analysis_3d=None, metadata: dict | None = None, options: dict | None = None) -> Path:
    """The spectral load cases of ``[load_cases] spectral = true``, exported to ``out_dir``.

    The grid is ``spectral_frequencies`` (rad/s), else ``spectral_n_frequencies``
    equally spaced over ``spectral_omega_range`` (default: the transfer functions'
    range); the headings ``spectral_headings_deg``
    (:func:`swath_fe.loadcases.spectral.spectral_load_cases`).  Every format of
    ``output.formats`` writes them, with the basename ``<basename>_spectral``;
    ``metadata`` (the inputs named relative to the config) is merged into the set's;
    ``options`` are the exporters' (``{format: {option: value}}``, from
    :func:`swath_fe.config.exporter_options`).

    Returns
    -------
    pathlib.Path
        The manifest of ``out_dir``.
    """
    from swath_fe.exporters import export
    from swath_fe.loadcases.spectral import DEFAULT_N_FREQUENCIES, spectral_load_cases

    cs = spectral_load_cases(analysis, target, omegas=lc.get("spectral_frequencies"),
                             n_frequencies=int(lc.get("spectral_n_frequencies", DEFAULT_N_FREQUENCIES)),
                             omega_range=lc.get("spectral_omega_range"),
                             headings_deg=lc.get("spectral_headings_deg", [90.0]), model=model,
                             masses=lc.get("masses", "hydro"), analysis_3d=analysis_3d, metadata=metadata)
    return export(cs, out_dir, formats=formats, basename=f"{basename}_spectral", options=options).manifest


def _finite_or_none(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


@dataclass(frozen=True)
class SummaryStatistics:
    """The loads' peaks and short-term statistics as the summary reports them
    (what :func:`summary_statistics` returns).

    Attributes
    ----------
    loads : dict
        ``loads[location][component]`` as in ``schemas/summary.schema.json``:
        peak (N or N m per m of wave amplitude), its frequency (rad/s) and
        wavelength (m), and per sea state the significant amplitude, the most
        probable maximum (N or N m) and the mean zero-crossing period (s).
    sea_states : list of dict
        The sea states with their wave Tz (s) and the energy fraction outside the grid.
    notes : list of str
    failures : list of dict
        Statistics that could not be computed (recorded, not raised).
    """

    loads: dict
    sea_states: list
    notes: list
    failures: list
    #: {component: [per sea state {sea_state, significant_amplitude, mpm, tz}]} of the global loads
    #: (Mpitch, Myaw) at the centreplane cut (:func:`swath_fe.statistics.global_load_statistics`)
    global_loads: dict = None


def summary_statistics(analysis, sea_states) -> SummaryStatistics:
    """Peaks of the integrated loads and their short-term statistics.

    The gap resonances of the analysis enter the statistics as pole terms
    fitted to the adaptive grid's samples (:func:`swath_fe.statistics.fit_pole_terms`),
    integrated in closed form by :func:`swath_fe.statistics.response_statistics`.
    Each sea state uses its own transfer functions: the quadratic roll
    damping linearised on that sea state's roll-velocity standard deviation
    (:meth:`swath_fe.analysis.Analysis.sea_state_model`).  The peaks are of
    the regular-wave transfer functions, away from the near-trapped gap
    resonances and isolated spikes (:func:`swath_fe.curphey_lee_scales.diffraction_peak`).

    Parameters
    ----------
    analysis : swath_fe.analysis.Analysis
    sea_states : sequence of swath_fe.config.SeaState

    Returns
    -------
    SummaryStatistics
    """
    from swath_fe.statistics import ENERGY_OUTSIDE_TOLERANCE, SpectralGridWarning

    omega = np.asarray(analysis.omega, dtype=float)
    lob = np.asarray(analysis.lambda_over_bm, dtype=float)
    wavelength = np.asarray(analysis.wavelength, dtype=float)
    notes: list[str] = []
    failures: list[dict] = []
    rows = []
    for ss in sea_states:
        outside = float(ss.spectrum.energy_fraction_outside(omega[0], omega[-1]))
        if outside > ENERGY_OUTSIDE_TOLERANCE:
            notes.append(
                f"sea state {ss.name!r}: {outside:.1%} of the wave energy lies outside the frequency grid "
                f"[{omega[0]:.4g}, {omega[-1]:.4g}] rad/s; its response statistics are truncated to the grid"
            )
        row = {"name": ss.name, "spectrum": ss.parameters["spectrum"], "hs": float(ss.spectrum.hs),
               "tp": float(ss.spectrum.tp), "tz": float(ss.spectrum.tz),
               "duration_hours": float(ss.parameters["duration_hours"]), "energy_outside_grid": min(1.0, outside)}
        if "gamma" in ss.parameters:
            row["gamma"] = float(ss.parameters["gamma"])
        row.update(_sea_state_direction_entry(analysis, ss))
        rows.append(row)
    from swath_fe.curphey_lee_scales import diffraction_peak
    from swath_fe.statistics.cut_load_statistics import (global_load_statistics, sea_state_statistics,
                                                         symmetric_response)

    # each sea state's models per computed heading it uses (its mean heading first: the row's roll damping)
    per_heading = [{} for _ in sea_states]
    ss_models = [_mean_heading_model(analysis, ss, m) for ss, m in zip(sea_states, per_heading)]
    notes.extend(_sea_state_direction_notes(analysis, sea_states))
    for row, (_, _, lin) in zip(rows, ss_models):
        if lin is not None:
            row["roll_velocity_std"] = float(lin.amplitude[0])
            row["roll_damping_equivalent"] = float(lin.b_eq[0])
            if lin.b_crit > 0:
                row["roll_damping_fraction_of_critical"] = float(lin.b_eq[0] / lin.b_crit)
    loads: dict = {}
    # every station's gap-resonance bands (Analysis.gap_spike_mask): a peak there is a 2D spike
    screened = analysis.gap_spike_mask(omega) if hasattr(analysis, "gap_spike_mask") else None
    for loc in LOCATIONS:
        loads[loc] = {}
        for comp in COMPONENTS:
            H = np.asarray(analysis.loads.total(loc, comp))
            mag = np.abs(H)
            try:
                k = diffraction_peak(omega, H, analysis.resonances, 5.0, 0.03, exclude=screened)
            except ValueError:  # every sample near a resonance: the plain maximum
                k = int(np.argmax(mag))
            if screened is not None:
                # The 3 % window round each resonance can cut a broad maximum
                # that lies just outside its bands (the catamaran's M and V2
                # at 0.44 B_m, 3 % from its Q = 929 gap resonance): the
                # window's edge is then the peak's flank.  The maximum off the
                # bands alone replaces it when it is larger and broad.
                k2 = int(np.argmax(np.where(screened, -np.inf, mag))) if (~screened).any() else k
                if mag[k2] > mag[k] and broad_maximum(omega, mag, k2):
                    k = k2
            stats = []
            for ss, models in zip(sea_states, per_heading):
                entry = {"sea_state": ss.name, "significant_amplitude": None, "mpm": None, "tz": None}
                try:
                    with warnings.catch_warnings():
                        # Reported once per sea state above, with its fraction.
                        warnings.simplefilter("ignore", SpectralGridWarning)
                        # at the sea state's heading, or over its spreading (a long-crested
                        # beam sea is exactly response_statistics of the beam-sea model)
                        st = sea_state_statistics(analysis, ss, lambda mot, L, loc=loc, comp=comp: L.total(loc, comp),
                                                  symmetric=symmetric_response(analysis, loc), models=models)
                    entry.update(significant_amplitude=_finite_or_none(st.significant_amplitude),
                                 mpm=None if st.mpm is None else _finite_or_none(st.mpm),
                                 tz=_finite_or_none(st.tz))
                except ValueError as exc:
                    failures.append({"stage": "statistics", "what": f"{loc}.{comp} in {ss.name!r}", "error": str(exc)})
                stats.append(entry)
            try:
                peak_err = _finite_or_none(float(analysis.loads.error(loc, comp)[k]))
            except ValueError:
                peak_err = None  # single-level solutions carry no estimate
            loads[loc][comp] = {
                "peak": float(mag[k]),
                "peak_error": peak_err,
                "omega_peak": float(omega[k]),
                "lambda_over_bm_peak": float(lob[k]),
                "wavelength_peak": float(wavelength[k]),
                "statistics": stats,
            }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SpectralGridWarning)
        glob = global_load_statistics(analysis, sea_states,
                                      models={ss.name or ss.label: m for ss, m in zip(sea_states, per_heading)})
    for comp, entries in glob.items():
        for e in entries:
            if "error" in e:
                failures.append({"stage": "statistics", "what": f"global load {comp} in {e['sea_state']!r}",
                                 "error": e.pop("error")})
                e.update(significant_amplitude=None, mpm=None, tz=None)
            else:
                e.update({k: None if e[k] is None else _finite_or_none(e[k]) for k in ("significant_amplitude", "mpm",
                                                                                       "tz")})
    return SummaryStatistics(loads=loads, sea_states=rows, notes=notes, failures=failures, global_loads=glob)


def _sea_state_direction_entry(analysis, ss) -> dict:
    """The summary row's heading and spreading of a sea state (and the directions used)."""
    from swath_fe.statistics.cut_load_statistics import sea_state_spreading

    sp = sea_state_spreading(ss)
    entry = {"heading": float(ss.heading), "spreading": None}
    if sp is not None:
        th, _ = sp.directions()
        entry["spreading"] = {"form": "cos-2s", "s": float(sp.s), "n_directions": int(sp.n_directions),
                              "direction_step_deg": 360.0 / sp.n_directions,
                              "headings_used": [float(b) for b in analysis.headings],
                              "mirrored": bool(analysis.hull.twin)}
    return entry


def _mean_heading_model(analysis, ss, models: dict):
    """The sea-state model at a sea state's mean heading (its roll damping for the row), or
    (None, None, None) when that heading was not computed (a short-crested sea about a mirror heading)."""
    b = float(ss.heading)
    if b not in analysis.headings:
        return None, None, None
    models[b] = analysis.sea_state_model(ss.spectrum, "strip", heading=b)
    return models[b]


def _sea_state_direction_notes(analysis, sea_states) -> list:
    """Notes on the short-crested sea states: how the damping is linearised, and the port-side cuts."""
    out = []
    if any(ss.spreading is not None for ss in sea_states):
        out.append("short-crested sea states: the response moments are the cos-2s-weighted means of the computed "
                   "headings' moments, interpolated in heading (periodic cubic spline; mirrored about y = 0 for a twin "
                   "hull's centreplane loads, global loads and motions); each heading's viscous damping is linearised "
                   "for the whole sea arriving from that heading, not on the short-crested sea's roll velocity")
        if analysis.hull.twin:
            out.append("short-crested sea states: the port-side cuts (crossdeck_strut_junction, strut_waterline) are not "
                       "symmetric under y -> -y; their statistics need computed headings over the whole circle "
                       "(failures name the directions not covered)")
    return out


def broad_maximum(omega, mag, k: int, *, rel: float = 0.01, drop: float = 0.5) -> bool:
    """True when every sample within ``rel`` (relative, in omega) of sample k
    is at least ``drop`` times mag[k]: a broad maximum, not a gap spike (a
    Q >= 1e3 pole falls below 5 % within 1 %; a Q = 30 roll resonance stays
    above 0.85).  False when the grid has no sample within ``rel`` on either
    side of k: a coarse grid cannot tell."""
    omega = np.asarray(omega, dtype=float)
    mag = np.asarray(mag, dtype=float)
    d = omega / omega[k] - 1.0
    near = np.abs(d) <= rel
    if not ((near & (d < 0)).any() and (near & (d > 0)).any()):
        return False
    return bool(np.all(mag[near] >= drop * mag[k]))


def _motion_resonance_entry(analysis, r) -> dict:
    m = response_model(analysis, r.model).motions
    near = np.abs(m.omega - r.omega) <= 2 * abs(r.half_width)
    peak = float(np.max(np.abs(m[r.mode])[near])) if near.any() else None
    return {"mode": r.mode, "model": r.model, "omega": float(r.omega),
            "q_factor": _finite_or_none(r.q_factor), "period": float(r.period), "peak": peak}


def build_summary(analysis, config, *, sea_states, load_cases: LoadCaseStageResult, out_dir: Path,
                  overrides: dict | None = None, statistics: SummaryStatistics | None = None) -> dict:
    """The ``summary.json`` document (see ``schemas/summary.schema.json``).

    Parameters
    ----------
    analysis : swath_fe.analysis.Analysis
    config : swath_fe.config.Config
    sea_states : sequence of swath_fe.config.SeaState
    load_cases : LoadCaseStageResult
    out_dir : pathlib.Path
        Directory of the summary (the manifest path is made relative to it).
    overrides : dict, optional
        Command-line options that changed the settings.
    statistics : SummaryStatistics, optional
        Of :func:`summary_statistics` (default: computed here).

    Returns
    -------
    dict
        Plain JSON values (no NaN).
    """
    from swath_fe.conventions import PHASE_REFERENCE, TIME_CONVENTION

    if statistics is None:
        statistics = summary_statistics(analysis, sea_states)
    loads, rows, stat_notes, failures = statistics.loads, statistics.sea_states, statistics.notes, statistics.failures
    hydro, ship = analysis.hydrostatics, analysis.mass
    nat = analysis.motions.natural_periods
    omega = np.asarray(analysis.omega)
    lob = np.asarray(analysis.lambda_over_bm)
    manifest = None
    if load_cases.manifest is not None:
        manifest = Path(load_cases.manifest).resolve().relative_to(Path(out_dir).resolve()).as_posix()
    doc = {
        "summary_version": SUMMARY_VERSION,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "software": {"name": SOFTWARE_NAME, "version": __version__},
        "inputs": {
            # relative, never an absolute path of the user's machine (the
            # summary is sent to yards and class societies); the sha256 pins the file
            "config": relative_input_path(config.path, out_dir),
            "config_sha256": config.sha256,
            "hull_file": relative_input_path(config.hull_file, config.path.parent),
            "hull_sha256": sha256_file(config.hull_file),
            "overrides": dict(overrides or {}),
            "reference": config.section("reference"),
            "generator": config.section("generator"),
        },
        "conventions": {
            "time": TIME_CONVENTION,
            "phase_reference": PHASE_REFERENCE,
            "axes": "x forward, y to port, z up; origin on the calm waterline at the centreplane",
            "heading": ("beam seas, deep water" if analysis.heading_responses is None else
                        f"deep water; {HEADING_CONVENTION}; the loads' peaks and the design wave are the beam "
                        "sea's, the headings block gives every heading; each sea state's statistics are at its "
                        "own heading and spreading (sea_states[].heading, .spreading)"),
            "loads": "strip model, integrated over the length, per unit wave amplitude; force and moment that the "
                     "starboard part exerts on the port part, averaged over the two free bodies",
            "significant_amplitude": "2 sqrt(m0) of the response spectrum |H|^2 S(omega)",
        },
        "units": {"V2": "N", "V3": "N", "M": "N m", "peak": "per m of wave amplitude", "omega": "rad/s",
                  "period": "s", "wavelength": "m", "hs": "m", "mass": "kg", "length": "m"},
        "hull": {
            "twin": bool(analysis.hull.twin),
            "displacement": float(hydro.displacement),
            "volume": float(hydro.volume),
            "b_m": float(analysis.b_m),
            "b_demihull": float(analysis.b_demihull),
            "n_wet_stations": len(analysis.stations),
            "gm_t": None if hydro.gm_t is None else _finite_or_none(hydro.gm_t),
            "total_mass": float(ship.total_mass),
            "z_g": float(ship.z_g),
        },
        "frequencies": {
            "n": int(omega.size),
            "omega_min": float(omega.min()),
            "omega_max": float(omega.max()),
            "lambda_over_bm_min": float(lob.min()),
            "lambda_over_bm_max": float(lob.max()),
            "adapted": bool(analysis.settings.adapt and analysis.settings.omega is None),
        },
        "natural_periods": {k: _finite_or_none(v) for k, v in nat.items() if k in ("heave", "roll", "pitch")},
        "natural_periods_coupled": {k: _finite_or_none(v) for k, v in analysis.motions.coupled_natural_periods.items()
                                    if k in ("heave", "roll", "pitch")},
        "roll_damping": _roll_damping_summary(analysis),
        "heave_pitch_damping": heave_pitch_damping_summary(analysis),
        "resonances": [
            {"omega": float(r.omega), "q_factor": float(r.q_factor), "wavelength": float(r.wavelength),
             "lambda_over_bm": float(r.wavelength / analysis.b_m), "symmetry": str(r.symmetry),
             "omega_extrapolated": float(r.location),
             "omega_error": None if r.omega_error is None else _finite_or_none(r.omega_error)}
            for r in analysis.resonances
        ],
        "motion_resonances": [_motion_resonance_entry(analysis, r) for r in analysis.motion_resonances],
        "sea_states": rows,
        "loads": loads,
        "equilibrium_residuals": [dict(r) for r in load_cases.equilibrium_residuals],
        "load_cases": {
            "computed": bool(load_cases.computed),
            "formats": list(config.data["output"]["formats"]),
            "manifest": manifest,
        },
        "notes": list(analysis.notes) + stat_notes + list(load_cases.notes),
        "failures": failures,
    }
    doc["natural_periods"].setdefault("heave", None)
    doc["natural_periods"].setdefault("roll", None)
    if load_cases.design_waves:
        # [[load_cases.design_waves]]: each wave's load, heading and size
        doc["load_cases"]["design_waves"] = [
            {"case": f"design_{d['series_prefix']}", "cut": d["target"]["cut"], "load": d["target"]["component"],
             "heading_deg": d["heading_deg"], "heading_source": d["heading_source"], "omega": d["omega"],
             "wavelength": d["wavelength"], "amplitude": d["amplitude"], "phase_deg": d["phase_deg"],
             "level": d["level"], "level_unit": d["level_unit"], "level_source": d["level_source"]}
            for d in load_cases.design_waves]
    if statistics.global_loads:
        from swath_fe.conventions import GLOBAL_LOAD_REFERENCE

        ref = analysis.loads.global_reference
        doc["sea_state_global_loads"] = {"cut": [c.name for c in analysis.loads.cuts if c.kind == "midpoint"][0],
                                         "units": "N m", "global_load_reference": GLOBAL_LOAD_REFERENCE,
                                         "reference_point": None if ref is None else [float(v) for v in ref],
                                         "loads": statistics.global_loads}
    if analysis.heading_responses is not None:
        doc["headings"] = headings_summary(analysis)
    return doc


def headings_summary(analysis) -> dict:
    """The summary's ``headings`` block: per load at the centreplane cut (V2, V3, M and the global loads
    Mpitch, Myaw), the peak at every heading with its wavelength and error estimate, and the worst heading
    (:func:`swath_fe.headings.heading_peaks`; the gap resonances' spikes screened as in the beam sea)."""
    from swath_fe.conventions import GLOBAL_LOAD_REFERENCE, PHASE_REFERENCE_OBLIQUE
    from swath_fe.headings import heading_peaks

    hr = analysis.heading_responses
    mid = [c.name for c in analysis.loads.cuts if c.kind == "midpoint"][0]
    peaks = heading_peaks(hr, mid, screened=analysis.heading_spike_masks(), g=analysis.settings.g, b_m=analysis.b_m)
    ref = analysis.loads.global_reference
    return {"headings": [float(b) for b in hr.headings], "convention": HEADING_CONVENTION,
            "phase_reference": PHASE_REFERENCE_OBLIQUE, "cut": mid,
            "global_load_reference": GLOBAL_LOAD_REFERENCE,
            "reference_point": None if ref is None else [float(v) for v in ref],
            "models": {f"{r.heading:g}": r.model for r in hr.responses},
            "n_frequencies": int(np.size(hr.omega)), "peaks": _json_safe(peaks), "notes": list(hr.notes)}


def _json_safe(v):
    """Floats that are not finite become None (the summary is strict JSON)."""
    if isinstance(v, dict):
        return {k: _json_safe(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_json_safe(x) for x in v]
    return _finite_or_none(v) if isinstance(v, float) else v


def _roll_damping_summary(analysis) -> dict:
    """The viscous roll damping inputs and its regular-wave linearisation (strip model)."""
    cfg = analysis.settings.roll_damping
    out = {"linear_fraction": float(cfg.linear_fraction), "drag_coefficient": float(cfg.drag_coefficient),
           "reference_amplitude": float(cfg.reference_amplitude), "enabled": bool(cfg.enabled)}
    lin = analysis.roll_linearisation
    if lin is not None:
        k = int(np.argmax(lin.amplitude))
        out.update(b1=float(lin.b1), b2=float(lin.b2), critical=_finite_or_none(lin.b_crit),
                   peak_roll_amplitude=float(lin.amplitude[k]), omega_peak_roll=float(analysis.omega[k]),
                   equivalent_at_peak=float(lin.b_eq[k]),
                   fraction_of_critical_at_peak=_finite_or_none(lin.b_eq[k] / lin.b_crit) if lin.b_crit > 0 else None,
                   residual=float(lin.residual), iterations=int(lin.iterations))
    return out


def heave_pitch_damping_summary(analysis) -> dict:
    """The viscous heave and pitch damping (the vertical cross-flow drag of
    :mod:`swath_fe.roll_damping`): its input and, per mode, the strip model's
    RAO peak and the Q of its pole (None when the grid holds no such pole)."""
    cfg = analysis.settings.roll_damping
    out = {"drag_coefficient": float(cfg.heave_pitch_drag_coefficient), "enabled": bool(cfg.vertical_enabled),
           "reference_amplitude": float(cfg.reference_amplitude)}
    for mode in ("heave", "pitch"):
        mag = np.abs(np.asarray(analysis.motions[mode]))
        k = int(np.argmax(mag))
        poles = analysis.poles("strip", mode)
        out[mode] = {"peak": float(mag[k]), "omega_peak": float(analysis.omega[k]),
                     "lambda_over_bm_peak": float(analysis.lambda_over_bm[k]),
                     "q_factor": _finite_or_none(poles[0].q_factor) if poles else None,
                     "omega_pole": float(poles[0].omega) if poles else None}
    lin = analysis.roll_linearisation
    vert = None if lin is None else lin.vertical
    if vert is not None:
        out.update(max_vertical_velocity=float(np.max(vert.velocity)), iterations=int(vert.iterations),
                   residual=float(vert.residual))
    return out


def validate_summary(doc: dict) -> None:
    """Check a summary against ``schemas/summary.schema.json``.

    Raises
    ------
    RuntimeError
        The document breaks the schema (a bug of the writer, not of the inputs).
    """
    import jsonschema

    with open(SUMMARY_SCHEMA_PATH, encoding="utf-8") as fh:
        schema = json.load(fh)
    err = jsonschema.exceptions.best_match(jsonschema.Draft202012Validator(schema).iter_errors(doc))
    if err is not None:
        where = "/".join(str(p) for p in err.absolute_path) or "(top level)"
        raise RuntimeError(f"summary.json does not match its schema at {where}: {err.message}")


#: What ``swath-fe run`` writes into its output directory (and nothing else).
#: {summary.json, results.h5, report.html, loadcases}: the ground floor's set, which the CLI checks --out with.
RUN_OUTPUTS = _files.RUN_OUTPUT_NAMES


@dataclass(frozen=True)
class RunInputs:
    """Every input of a run, built and checked before the analysis starts."""

    hull: Any
    settings: Any
    mass: Any
    sea_states: tuple
    target: Any  # TargetMesh or None (the hull mesh)
    checked: Any = None  # swath_fe.analysis.PreAnalysis of hull, settings and mass (reused by the analysis)


def check_inputs(cfg, overrides: dict | None = None, *, out_dir: Path | None = None) -> RunInputs:
    """Check everything a run needs before computing anything: the output
    directory, the hull file and its placement (:func:`swath_fe.geometry.check_placement`),
    the settings, the mass data, the sea states and the FE target mesh.

    Raises
    ------
    InputError
        The first problem, one line naming the file, the key and the value.
    """
    from swath_fe.files import check_output_dir

    try:
        if out_dir is not None:
            check_output_dir(out_dir, own_names=RUN_OUTPUTS)
        hull = cfg.hull()
        settings = cfg.settings(**(overrides or {}))
        mass = cfg.mass()
        sea_states = cfg.sea_states()
        target = read_load_case_target(cfg)
        # the analysis' own checks that need no section solution (GM, mass,
        # roll-gyration split, neutral axis, sea states on the grid): the
        # one function analyse() starts with, so validate = run
        from swath_fe.analysis import check_before_analysis

        checked = check_before_analysis(hull, settings, mass, source=str(cfg.path), sea_states=sea_states)
        # the sea states' and the climate's headings against the computed ones (issue 22 point 5, issue 23)
        from swath_fe.statistics.cut_load_statistics import check_sea_states
        from swath_fe.statistics.long_term_statistics import check_climate_headings

        check_sea_states(sea_states, settings.headings, symmetric=bool(hull.twin), source=str(cfg.path))
        check_climate_headings(cfg.long_term_climate(), settings.headings, symmetric=bool(hull.twin),
                               source=str(cfg.path))
    except (ValueError, OSError) as exc:
        raise InputError(str(exc)) from exc
    return RunInputs(hull=hull, settings=settings, mass=mass, sea_states=sea_states, target=target, checked=checked)


def relative_input_path(path, start) -> str:
    """``path`` relative to the directory ``start`` (POSIX separators): what
    the outputs record instead of an absolute path of the user's machine."""
    import os

    return Path(os.path.relpath(Path(path).absolute(), Path(start).absolute())).as_posix()


def _stage_progress(progress):
    """A fresh ``callback(done, total)`` for one solver stage, or None."""
    return progress() if progress is not None else None


def _close(callback) -> None:
    close = getattr(callback, "close", None)
    if close is not None:
        close()


def design_frequencies(analysis, config, *, backend_3d: bool) -> list:
    """The frequency (rad/s) of the run's design wave when the strip analysis
    decides it (``[load_cases] model`` strip or 2D, the 3D backend only checking
    it): the 3D check then solves it in its first batch (:func:`run_3d`'s
    ``prefetch``) instead of alone afterwards for the modelling error at the
    design wave.  Empty when the 3D model makes the design wave or there are no
    load cases."""
    from swath_fe.loadcases import design_frequency

    lc = config.data.get("load_cases", {})
    if backend_3d or not lc.get("enabled", True):
        return []
    cut, comp = lc.get("response", ["crossdeck_midpoint", "M"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return [design_frequency(analysis, cut=cut, component=comp, model=lc.get("model", "strip")).omega]


def run_3d(config, analysis, mass, *, scheduler: str | None = None, dask_workers: int | None = None,
           progress: Callable | None = None, prefetch=None):
    """The 3D backend (:mod:`swath_fe.hydro3d`) beside the strip analysis: its
    frequencies on the local pool (``analysis.settings.workers``, else ``SWATH_FE_WORKERS``, else the
    CPU count) or on Dask (a scheduler address, or a LocalCluster of
    ``dask_workers`` processes).

    ``prefetch``: frequencies (rad/s) solved in the same batch for later
    ``Analysis3D.at`` calls (:func:`design_frequencies`).

    Returns
    -------
    swath_fe.hydro3d.analysis3d.Analysis3D

    Raises
    ------
    InputError
        An optional dependency (capytaine, distributed) is missing.
    """
    from swath_fe.hydro3d.compare import run_compare
    from swath_fe.procpool import local_workers

    n = int(config.section("hydro").get("n_frequencies", 24))
    callback = _stage_progress(progress)
    try:
        with contextlib.ExitStack() as stack:
            client = None
            if scheduler or dask_workers:
                from distributed import Client, LocalCluster

                if scheduler:
                    client = stack.enter_context(Client(scheduler))
                else:
                    cluster = stack.enter_context(LocalCluster(n_workers=int(dask_workers), threads_per_worker=1,
                                                               processes=True, dashboard_address=None))
                    client = stack.enter_context(Client(cluster))
            workers = local_workers(analysis.settings.workers)
            from swath_fe.hydro3d.capytaine_backend import CapytaineBackend

            hy = config.section("hydro")
            st = analysis.settings
            backend = CapytaineBackend(analysis.hull, panels=st.panels_3d, rho=st.rho, g=st.g,
                                       lid=bool(hy.get("lid", True)), method=str(hy.get("method", "direct")))
            omega = None
            if str(hy.get("compare_frequencies", "spread")) == "peak":
                # a cheap check of the strip peak: n frequencies around it (issue 25)
                from swath_fe.hydro3d.compare import peak_frequencies

                omega = peak_frequencies(analysis, n)
            return run_compare(analysis, mass, n_frequencies=n, workers=workers, scheduler=client, callback=callback,
                               backend=backend, omega=omega, prefetch=prefetch)
    except ImportError as exc:
        raise InputError(str(exc)) from exc
    finally:
        _close(callback)


def write_databases(analysis, analysis_3d, out_dir: Path, *, source: str = "") -> list:
    """The hydrodynamic databases of a run (:mod:`swath_fe.hydro_database`,
    Capytaine's NetCDF layout): ``hydrodynamics.nc`` of the strip model and,
    when the 3D backend ran, ``hydrodynamics_3d.nc``.  Returns their paths."""
    from swath_fe.hydro3d.backend import strip_result
    from swath_fe.hydro_database import write_analysis_database

    hr = analysis.heading_responses
    motions, strips = analysis.motions, analysis.strips_undamped
    if hr is not None and np.size(hr.omega) != np.size(analysis.omega):
        # the headings' grid: the database holds one frequency axis for every heading
        pick = np.flatnonzero(np.isin(analysis.omega, hr.omega))
        motions, strips = motions.take(pick), strips.take(pick)
    paths = [write_analysis_database(motions, strip_result(strips), out_dir / "hydrodynamics.nc",
                                     attrs={"source": source, "model": "strip"}, headings=hr)]
    if analysis_3d is not None:
        paths.append(write_analysis_database(analysis_3d.motions, analysis_3d.hydro, out_dir / "hydrodynamics_3d.nc",
                                             attrs={"source": source, "model": "3d"}))
    return paths


@dataclass(frozen=True)
class RunResult:
    """Everything one run produced (what :func:`run` returns).

    Attributes
    ----------
    analysis : swath_fe.analysis.Analysis
        The strip-model analysis (frequencies rad/s, transfer functions per
        m of wave amplitude).
    statistics : SummaryStatistics
        Peaks and short-term statistics of the loads in the sea states.
    load_cases : LoadCaseStageResult
        The load-case stage (computed or not, equilibrium residuals, the
        exporters' manifest, the design case's picture).
    summary : dict
        The ``summary.json`` document as written (plain JSON values).
    analysis_3d : Analysis3D or None
        The 3D backend's analysis when ``[hydro] compare`` or backend =
        'capytaine'.
    out_dir : pathlib.Path
        Where the outputs are: summary.json, results.h5, report.html, loadcases/.
    """

    analysis: Any
    statistics: SummaryStatistics
    load_cases: LoadCaseStageResult
    summary: dict
    analysis_3d: Any = None
    out_dir: Path | None = None


def run(config, out_dir, *, overrides: dict | None = None, inputs: RunInputs | None = None,
        progress: Callable | None = None, scheduler: str | None = None, dask_workers: int | None = None) -> RunResult:
    """Run one config through every stage and write its output directory.

    Parameters
    ----------
    config : swath_fe.config.Config
    out_dir : path-like
        Written as one unit: a staging directory beside it replaces it in one
        rename, so a failed or killed run leaves the previous output whole.
    overrides : dict, optional
        :class:`~swath_fe.analysis.AnalysisSettings` fields replacing the
        config's (e.g. ``workers=2``, ``adapt=False``); recorded in the summary.
    inputs : RunInputs, optional
        Already checked by :func:`check_inputs` (default: checked here).
    progress : callable, optional
        ``progress()`` returns the ``callback(done, total)`` of one solver
        stage (the strip sections, then the 3D frequencies); a callback with
        a ``close()`` method is closed when its stage ends.
    scheduler, dask_workers
        Where the 3D frequencies run (see :func:`run_3d`).

    Returns
    -------
    RunResult

    Raises
    ------
    InputError
        An input is wrong (before anything is computed).
    ValueError, OSError, RuntimeError
        The run failed once its inputs were accepted.
    """
    out_dir = Path(out_dir)
    if inputs is None:
        inputs = check_inputs(config, overrides, out_dir=out_dir)
    from swath_fe.files import output_lock

    try:
        lock = output_lock(out_dir)
        lock.__enter__()
    except ValueError as exc:  # a second run into the same directory
        raise InputError(str(exc)) from None
    try:
        return _run_locked(config, out_dir, overrides=overrides, inputs=inputs, progress=progress,
                           scheduler=scheduler, dask_workers=dask_workers)
    finally:
        lock.__exit__(None, None, None)


def _relative_text(text: str, config) -> str:
    """``text`` with the config's directory (absolute) dropped from the paths
    it names: notes and failures recorded in the outputs."""
    base = str(config.path.parent)
    return text.replace(base + "/", "").replace(base, ".")


def _output_error(exc: OSError, stage: Path, out_dir: Path) -> OSError:
    """An OSError of a writer in the staging directory, re-worded for the
    user: the path where the file was going (not the removed staging
    directory) and that the previous output is kept."""
    name = exc.filename
    if name is not None:
        try:
            name = str(out_dir / Path(name).absolute().relative_to(stage.absolute()))
        except ValueError:
            pass
    else:
        name = str(out_dir)
    return OSError(exc.errno, f"{exc.strerror or exc}", name)


def _run_locked(config, out_dir, *, overrides, inputs, progress, scheduler, dask_workers) -> RunResult:
    from swath_fe import analysis as analysis_stage
    from swath_fe import report, results_file
    from swath_fe.exporters import ExportError
    from swath_fe.files import check_interrupt, staged_directory, write_text_atomic

    callback = _stage_progress(progress)
    oblique = tuple(inputs.settings.headings) != (90.0,)
    heading_callback = _stage_progress(progress) if oblique else None
    try:
        analysis = analysis_stage.analyse(inputs.hull, inputs.settings, inputs.mass, source=str(config.path),
                                          callback=callback, checked=inputs.checked, heading_callback=heading_callback)
    finally:
        _close(callback)
        _close(heading_callback)
    release_free_memory()
    a3 = None
    if inputs.settings.compare or inputs.settings.backend == "capytaine":
        # The 3D backend next to the strip analysis, before anything is written.
        a3 = run_3d(config, analysis, inputs.mass, scheduler=scheduler, dask_workers=dask_workers, progress=progress,
                    prefetch=design_frequencies(analysis, config, backend_3d=inputs.settings.backend == "capytaine"))
        release_free_memory()
    # Every output is written into a staging directory beside DIR, which then
    # replaces DIR in one rename: a run that fails or is killed on the way
    # leaves the previous output whole, never a mix of two runs.
    long_term_result = long_term_stage(analysis, config)
    check_interrupt()
    with staged_directory(out_dir) as stage:
        try:
            # backend = "capytaine": the design wave and the FE load cases are the 3D backend's
            load_cases = load_case_stage(analysis, config, stage, inputs.sea_states, target=inputs.target,
                                         analysis_3d=a3 if inputs.settings.backend == "capytaine" else None,
                                         long_term=long_term_result)
            release_free_memory()  # the stage's sea-state linearisations and the mapping's temporaries
            check_interrupt()
            statistics = summary_statistics(analysis, inputs.sea_states)
            release_free_memory()
            # out_dir=stage: the manifest and the config are named relative to the
            # summary's directory (the stage is out_dir's sibling: the same relative paths)
            doc = build_summary(analysis, config, sea_states=inputs.sea_states, load_cases=load_cases,
                                out_dir=stage, overrides=overrides, statistics=statistics)
            doc["notes"] = [_relative_text(n, config) for n in doc["notes"]]
            for fl in doc["failures"]:
                fl["error"] = _relative_text(str(fl["error"]), config)
            extra_sections = []
            if a3 is not None:
                from swath_fe.hydro3d.compare import report_sections, summary_block

                doc["hydro3d"] = summary_block(analysis, a3)
                extra_sections = report_sections(analysis, a3)
            # the modelling error (strip against 3D, or "unknown"), beside the discretisation error
            from swath_fe.hydro3d.compare import modelling_error_block, modelling_error_section

            doc["modelling_error"] = modelling_error_block(analysis, a3, load_cases.design)
            extra_sections = [modelling_error_section(doc["modelling_error"])] + list(extra_sections)
            from swath_fe.heading_report import heading_sections

            extra_sections = heading_sections(analysis, doc.get("headings")) + list(extra_sections)
            lt_doc = long_term_summary(analysis, config, long_term_result, load_cases)
            doc.update(lt_doc)
            if lt_doc:
                extra_sections = list(extra_sections) + report.long_term_sections(long_term_result,
                                                                                  lt_doc.get("class_rules"))
            validate_summary(doc)
            check_interrupt()
            results_file.write_results_hdf5(analysis, stage / "results.h5",
                                            source=relative_input_path(config.path, out_dir),
                                            long_term=long_term_result)
            release_free_memory()  # the summary's and the report sections' temporaries, before the databases'
            check_interrupt()
            write_databases(analysis, a3, stage, source=relative_input_path(config.path, out_dir))
            release_free_memory()  # the databases' panel pressures, before the report's figures
            check_interrupt()
            report.write_report(analysis, stage / "report.html", summary=doc, design_case=load_cases.design_picture,
                                title=f"swath-fe: {config.path.name}", extra_sections=extra_sections)
            check_interrupt()
            write_text_atomic(stage / SUMMARY_NAME, json.dumps(doc, indent=2, allow_nan=False) + "\n")
        except OSError as exc:
            raise _output_error(exc, stage, out_dir) from exc
        except ExportError as exc:
            # an exporter failed (its message may name the staging directory, which is removed)
            raise ExportError({k: v.replace(str(stage), str(out_dir)) for k, v in exc.failures.items()},
                              None, targets={k: v.replace(str(stage), str(out_dir))
                                             for k, v in getattr(exc, "targets", {}).items()}) from exc
    if load_cases.manifest is not None:
        # the staging directory is now out_dir: point at the file where it is
        load_cases = dataclasses.replace(load_cases, manifest=out_dir / Path(load_cases.manifest).relative_to(stage))
    if load_cases.spectral_manifest is not None:
        load_cases = dataclasses.replace(load_cases, spectral_manifest=out_dir / Path(
            load_cases.spectral_manifest).relative_to(stage))
    return RunResult(analysis=analysis, statistics=statistics, load_cases=load_cases, summary=doc, analysis_3d=a3,
                     out_dir=out_dir)
