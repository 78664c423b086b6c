"""The ``swath-fe`` command line.

Subcommands::

    swath-fe run CONFIG [--out DIR] [--workers N] [--no-adapt] [--quiet]
    swath-fe validate CONFIG
    swath-fe sections HULL [--n N] [--out PNG] [--units U] [--scale S] [--translate X Y Z] [--draft T]
    swath-fe plugins

``run`` drives the pipeline of one config: hull -> stations -> section
hydrodynamics -> motions -> cut loads -> short-term statistics, then the
load-case stage (:func:`load_case_stage`), and writes ``DIR/summary.json``
(schema: ``schemas/summary.schema.json``; built by :func:`build_summary`).

Errors are one line ``swath-fe: error: <message>`` on stderr.  Exit status:
0 success; 2 the command line or an input (config, hull file) is wrong;
1 the run failed once its inputs were accepted (including ValueError raised by
the library about the hull's physics, e.g. an unstable hull); 130 interrupted
(Ctrl-C); 143 terminated (SIGTERM; 129 for SIGHUP).  Every input is checked
before the analysis starts (:func:`check_inputs`, also run by ``validate``),
and ``run`` writes its output directory as one unit
(:func:`swath_fe.files.staged_directory`).  Warnings are one line
``warning: <message>`` on stderr.
``--verbose`` logs at INFO level and re-raises errors with their traceback.

Only this module prints; the library reports through exceptions and logging.
Everything runs under :func:`main`, so the ``spawn`` workers of the section
solver can import this module safely.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime as _dt
import json
import logging
import math
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from swath_fe.conventions import COMPONENTS, STANDARD_CUTS
from swath_fe.files import schema_path, sha256_file

from swath_fe import __version__

LOG = logging.getLogger(__name__)

PROG = "swath-fe"
SUMMARY_NAME = "summary.json"
SUMMARY_VERSION = 1
SUMMARY_SCHEMA_PATH = schema_path("summary.schema.json")
LOCATIONS = STANDARD_CUTS
EXIT_OK, EXIT_RUNTIME, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class UsageError(Exception):
    """The command line or an input file is wrong (exit status 2)."""


# --------------------------------------------------------------------------
# Pipeline pieces (no printing)
# --------------------------------------------------------------------------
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
    """

    computed: bool = False
    equilibrium_residuals: tuple = ()
    manifest: Path | None = None
    design_picture: tuple | None = None  # (TargetMesh, face pressures, label) for the report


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
    scale = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "ft": 0.3048, "in": 0.0254}[lc.get("target_units", "m")]
    if scale != 1.0:
        # lengths in the mesh's unit: coordinates and shell thickness (sets, masses, density kept)
        import dataclasses

        target = dataclasses.replace(target, points=target.points * scale,
                                     thickness=None if target.thickness is None else target.thickness * scale)
    return target


def load_case_stage(analysis, config, out_dir: Path, sea_states=(), *, target=None) -> LoadCaseStageResult:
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

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # grid-energy notes are reported by the statistics already
        design = design_wave(analysis, cut=cut, component=comp, level=level, sea_state=ss, model=lc.get("model", "strip"))
    cases = [design] + phase_set(omega=design.omega, amplitude=design.amplitude, step_deg=lc.get("phase_step_deg", 30),
                                 g=analysis.settings.g, name="design_phase")
    case_set = build_load_cases(analysis, target, cases, model=lc.get("model", "strip"), masses=lc.get("masses", "hydro"),
                                balance=bool(lc.get("balance", True)))
    report = export(case_set, out_dir / "loadcases", formats=formats, basename=export_basename(config))
    residuals = tuple({"case": c.name, **c.equilibrium.to_dict(), "balanced": bool(c.definition["balance"]["applied"]),
                       "pre_balance": dict(c.definition["balance"]["pre_balance"])} for c in case_set.cases)
    picture = (case_set.mesh, case_set.cases[0].face_pressure,
               f"design wave for {comp} at {cut}: omega {design.omega:.4g} rad/s, A {design.amplitude:.3g} m, "
               f"phase {design.phase_deg:.0f} deg")
    return LoadCaseStageResult(computed=True, equilibrium_residuals=residuals, manifest=report.manifest,
                               design_picture=picture)


def _finite_or_none(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def load_statistics(analysis, sea_states) -> tuple[dict, list[dict], list[str], list[dict]]:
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
    loads : dict
        ``loads[location][component]`` as in ``schemas/summary.schema.json``.
    sea_state_rows : list of dict
        The sea states with their wave Tz and the energy fraction outside the grid.
    notes : list of str
    failures : list of dict
        Statistics that could not be computed (recorded, not raised).
    """
    from swath_fe.statistics import ENERGY_OUTSIDE_TOLERANCE, SpectralGridWarning, fit_pole_terms, response_statistics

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
        rows.append(row)
    from swath_fe.curphey_lee_scales import diffraction_peak

    ss_models = [analysis.sea_state_model(ss.spectrum) for ss in sea_states]
    for row, (_, _, lin) in zip(rows, ss_models):
        if lin is not None:
            row["roll_velocity_std"] = float(lin.amplitude[0])
            row["roll_damping_equivalent"] = float(lin.b_eq[0])
            if lin.b_crit > 0:
                row["roll_damping_fraction_of_critical"] = float(lin.b_eq[0] / lin.b_crit)
    loads: dict = {}
    for loc in LOCATIONS:
        loads[loc] = {}
        for comp in COMPONENTS:
            H = np.asarray(analysis.loads.total(loc, comp))
            mag = np.abs(H)
            try:
                k = diffraction_peak(omega, H, analysis.resonances, 5.0, 0.03)
            except ValueError:  # every sample near a resonance: the plain maximum
                k = int(np.argmax(mag))
            stats = []
            for ss, (_, ss_loads, _) in zip(sea_states, ss_models):
                Hs = np.asarray(ss_loads.total(loc, comp))
                poles = fit_pole_terms(omega, Hs, analysis.resonances)
                entry = {"sea_state": ss.name, "significant_amplitude": None, "mpm": None, "tz": None}
                try:
                    with warnings.catch_warnings():
                        # Reported once per sea state above, with its fraction.
                        warnings.simplefilter("ignore", SpectralGridWarning)
                        st = response_statistics(omega, Hs, ss.spectrum, resonances=poles, duration=ss.duration)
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
    return loads, rows, notes, failures


def _motion_resonance_entry(analysis, r) -> dict:
    m = analysis.motions if r.model == "strip" else analysis.motions_2d
    near = np.abs(m.omega - r.omega) <= 2 * abs(r.half_width)
    peak = float(np.max(np.abs(m[r.mode])[near])) if near.any() else None
    return {"mode": r.mode, "model": r.model, "omega": float(r.omega),
            "q_factor": _finite_or_none(r.q_factor), "period": float(r.period), "peak": peak}


def build_summary(analysis, config, *, sea_states, load_cases: LoadCaseStageResult, out_dir: Path,
                  overrides: dict | None = None) -> dict:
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

    Returns
    -------
    dict
        Plain JSON values (no NaN).
    """
    from swath_fe.conventions import PHASE_REFERENCE, TIME_CONVENTION

    loads, rows, stat_notes, failures = load_statistics(analysis, sea_states)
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
        "software": {"name": PROG, "version": __version__},
        "inputs": {
            "config": str(config.path),
            "config_sha256": config.sha256,
            "hull_file": str(config.hull_file),
            "hull_sha256": sha256_file(config.hull_file),
            "overrides": dict(overrides or {}),
            "reference": config.section("reference"),
            "generator": config.section("generator"),
        },
        "conventions": {
            "time": TIME_CONVENTION,
            "phase_reference": PHASE_REFERENCE,
            "axes": "x forward, y to port, z up; origin on the calm waterline at the centreplane",
            "heading": "beam seas, deep water",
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
        "notes": list(analysis.notes) + stat_notes,
        "failures": failures,
    }
    doc["natural_periods"].setdefault("heave", None)
    doc["natural_periods"].setdefault("roll", None)
    return doc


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


# --------------------------------------------------------------------------
# Output helpers (printing lives here only)
# --------------------------------------------------------------------------
class _Progress:
    """A tqdm bar over the section solutions (distinct stations x frequencies),
    one per solver pass."""

    def __init__(self, enabled: bool):
        self.enabled = enabled
        self.bar = None
        self.last = 0
        self.passes = 0

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        from tqdm import tqdm

        if self.bar is None or done <= self.last or total != self.bar.total:
            self.close()
            self.passes += 1
            desc = "stations x frequencies" if self.passes == 1 else f"refinement {self.passes - 1}"
            self.bar = tqdm(total=total, desc=desc, unit="solve", unit_scale=False, file=sys.stderr,
                            dynamic_ncols=True)
        self.bar.update(done - self.bar.n)
        self.last = done

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
            self.last = 0


def _fmt(v, spec: str = ".4g") -> str:
    return "-" if v is None else format(v, spec)


def format_summary_table(doc: dict) -> str:
    """Plain-text table of a summary: loads, peaks and significant amplitudes."""
    names = [s["name"] for s in doc["sea_states"]]
    head = ["location", "comp", "peak /m", "+-", "omega rad/s", "lambda/B_m"] + [f"sig.amp {n}" for n in names]
    rows = []
    for loc, comps in doc["loads"].items():
        for comp, d in comps.items():
            unit = doc["units"].get(comp, "")
            rows.append([loc, f"{comp} [{unit}]", _fmt(d["peak"], ".4e"), _fmt(d.get("peak_error"), ".2e"),
                         _fmt(d["omega_peak"], ".4f"),
                         _fmt(d["lambda_over_bm_peak"], ".3f")]
                        + [_fmt(s["significant_amplitude"], ".4e") for s in d["statistics"]])
    widths = [max(len(r[i]) for r in [head] + rows) for i in range(len(head))]
    line = lambda r: "  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths)))
    out = [line(head), "  ".join("-" * w for w in widths)] + [line(r) for r in rows]
    nat = doc["natural_periods"]
    out.append("")
    out.append("natural periods (uncoupled): " + ", ".join(f"{k} {_fmt(v, '.3f')} s" for k, v in nat.items()))
    if doc.get("natural_periods_coupled"):
        out.append("natural periods (coupled roots): " + ", ".join(
            f"{k} {_fmt(v, '.3f')} s" for k, v in doc["natural_periods_coupled"].items()))
    if doc["resonances"]:
        out.append("gap resonances: " + ", ".join(
            f"omega {r['omega']:.4f} rad/s (Q {r['q_factor']:.3g}, lambda/B_m {r['lambda_over_bm']:.3f}, {r['symmetry']})"
            for r in doc["resonances"]))
    if doc.get("motion_resonances"):
        out.append("motion resonances: " + ", ".join(
            f"{r['model']} {r['mode']} {r['period']:.3f} s (Q {_fmt(r['q_factor'], '.3g')})"
            for r in doc["motion_resonances"]))
    f = doc["frequencies"]
    out.append(f"frequencies: {f['n']} over {f['omega_min']:.4g}-{f['omega_max']:.4g} rad/s"
               f"{' (adapted)' if f['adapted'] else ''}; B_m = {doc['hull']['b_m']:.4g} m (maximum overall beam)")
    if not doc["load_cases"]["computed"]:
        out.append("load cases and exports: not computed (load_cases.enabled = false)")
    else:
        res = doc["equilibrium_residuals"]
        worst = max((r["relative_residual"] for r in res), default=float("nan"))
        out.append(f"load cases: {len(res)} written as {', '.join(doc['load_cases']['formats'])} "
                   f"({doc['load_cases']['manifest']}); largest equilibrium residual {worst:.2e} of the load scale")
        pre = [r["pre_balance"] for r in res if "pre_balance" in r]
        if pre:
            bal = all(r.get("balanced", False) for r in res)
            out.append(f"load cases {'balanced by inertia relief; ' if bal else 'NOT balanced; '}pre-balance residual "
                       f"(pressure + motion inertia) up to {100 * max(q['force_relative'] for q in pre):.2g} % of the "
                       f"pressure resultant in force ({100 * max(q['surge_relative'] for q in pre):.2g} % surge, which "
                       f"strip theory does not model) and {100 * max(q['moment_relative'] for q in pre):.2g} % in moment")
    for n in doc["notes"]:
        # a note that is already a warning keeps its one "warning:" prefix
        out.append(n if n.startswith("warning:") else f"note: {n}")
    for fl in doc["failures"]:
        out.append(f"failed: {fl['stage']} {fl.get('what', '')}: {fl['error']}")
    return "\n".join(out)


# --------------------------------------------------------------------------
# Commands
# --------------------------------------------------------------------------
def _load_config(path):
    from swath_fe.config import load_config

    try:
        return load_config(path)
    except (ValueError, OSError) as exc:
        raise UsageError(str(exc)) from exc


#: What ``swath-fe run`` writes into its output directory (and nothing else).
RUN_OUTPUTS = frozenset({SUMMARY_NAME, "results.h5", "report.html", "loadcases"})


@dataclass(frozen=True)
class RunInputs:
    """Every input of a run, built and checked before the analysis starts."""

    hull: Any
    settings: Any
    mass: Any
    sea_states: tuple
    target: Any  # TargetMesh or None (the hull mesh)


def check_inputs(cfg, overrides: dict | None = None, *, out_dir: Path | None = None) -> RunInputs:
    """Check everything a run needs before computing anything: the output
    directory, the hull file and its placement (:func:`swath_fe.geometry.check_placement`),
    the settings, the mass data, the sea states and the FE target mesh.

    Raises
    ------
    UsageError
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
    except (ValueError, OSError) as exc:
        raise UsageError(str(exc)) from exc
    return RunInputs(hull=hull, settings=settings, mass=mass, sea_states=sea_states, target=target)


def cmd_validate(args) -> int:
    cfg = _load_config(args.config)
    check_inputs(cfg, out_dir=Path(args.out) if args.out is not None else None)
    print(f"{cfg.path}: OK")
    return EXIT_OK


def cmd_run(args) -> int:
    from swath_fe.files import staged_directory, write_text_atomic
    from swath_fe.analysis import analyse

    cfg = _load_config(args.config)
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers must be >= 1, got {args.workers}")
    overrides: dict[str, Any] = {}
    if args.workers is not None:
        overrides["workers"] = args.workers
    if args.no_adapt:
        overrides["adapt"] = False
    if args.compare:
        overrides["compare"] = True
    out_dir = Path(args.out) if args.out is not None else Path("out") / cfg.path.stem
    if getattr(args, "dask_workers", None) is not None and args.dask_workers < 1:
        raise UsageError(f"--dask-workers must be >= 1, got {args.dask_workers}")
    inputs = check_inputs(cfg, overrides, out_dir=out_dir)
    progress = _Progress(enabled=not args.quiet)
    try:
        analysis = analyse(inputs.hull, inputs.settings, inputs.mass, source=str(cfg.path), callback=progress)
    finally:
        progress.close()
    a3 = None
    if inputs.settings.compare or inputs.settings.backend == "capytaine":
        # The 3D backend next to the strip analysis (swath_fe.hydro3d), before
        # anything is written.
        a3 = _run_3d(args, cfg, analysis, inputs.mass)
    from swath_fe.report import write_report
    from swath_fe.results_file import write_results_hdf5

    # Every output is written into a staging directory beside DIR, which then
    # replaces DIR in one rename: a run that fails or is killed on the way
    # leaves the previous output whole, never a mix of two runs.
    with staged_directory(out_dir) as stage:
        load_cases = load_case_stage(analysis, cfg, stage, inputs.sea_states, target=inputs.target)
        doc = build_summary(analysis, cfg, sea_states=inputs.sea_states, load_cases=load_cases, out_dir=stage,
                            overrides=overrides)
        extra_sections = []
        if a3 is not None:
            from swath_fe.hydro3d.compare import report_sections, summary_block

            doc["hydro3d"] = summary_block(analysis, a3)
            extra_sections = report_sections(analysis, a3)
        validate_summary(doc)
        write_results_hdf5(analysis, stage / "results.h5", source=str(cfg.path))
        write_report(analysis, stage / "report.html", summary=doc, design_case=load_cases.design_picture,
                     title=f"swath-fe: {cfg.path.name}", extra_sections=extra_sections)
        write_text_atomic(stage / SUMMARY_NAME, json.dumps(doc, indent=2, allow_nan=False) + "\n")
    print(format_summary_table(doc))
    print(f"summary: {out_dir / SUMMARY_NAME}")
    print(f"results: {out_dir / 'results.h5'}")
    print(f"report:  {out_dir / 'report.html'}")
    return EXIT_OK


def _run_3d(args, cfg, analysis, mass):
    """The 3D frequencies on the local pool (``--workers``) or on Dask
    (``--scheduler``, ``--dask-workers``), with progress per frequency."""
    import contextlib
    import os

    from swath_fe.hydro3d.compare import run_compare

    n = int(cfg.section("hydro").get("n_frequencies", 24))
    if args.dask_workers is not None and args.dask_workers < 1:
        raise UsageError(f"--dask-workers must be >= 1, got {args.dask_workers}")
    progress = _Progress(enabled=not args.quiet)
    try:
        with contextlib.ExitStack() as stack:
            client = None
            if args.scheduler or args.dask_workers:
                from distributed import Client, LocalCluster

                if args.scheduler:
                    client = stack.enter_context(Client(args.scheduler))
                else:
                    cluster = stack.enter_context(LocalCluster(n_workers=int(args.dask_workers), threads_per_worker=1,
                                                               processes=True, dashboard_address=None))
                    client = stack.enter_context(Client(cluster))
            workers = analysis.settings.workers if analysis.settings.workers is not None else (os.cpu_count() or 1)
            from swath_fe.hydro3d.capytaine_backend import CapytaineBackend

            hy = cfg.section("hydro")
            st = analysis.settings
            backend = CapytaineBackend(analysis.hull, panels=st.panels_3d, rho=st.rho, g=st.g,
                                       lid=bool(hy.get("lid", True)), method=str(hy.get("method", "direct")))
            return run_compare(analysis, mass, n_frequencies=n, workers=workers, scheduler=client, callback=progress,
                               backend=backend)
    except ImportError as exc:
        raise UsageError(str(exc)) from exc
    finally:
        progress.close()


def cmd_sections(args) -> int:
    from swath_fe.files import atomic_path
    from swath_fe.geometry import KIND_DRY, Hull, slice_mesh

    if args.n < 1:
        raise UsageError(f"--n must be >= 1, got {args.n}")
    try:
        hull = Hull.from_file(args.hull, units=args.units, scale=args.scale, translate=tuple(args.translate),
                              draft=args.draft)
        stations = hull.stations(n=args.n)
    except (ValueError, OSError) as exc:
        raise UsageError(str(exc)) from exc
    out = Path(args.out) if args.out is not None else Path(Path(args.hull).stem + "_sections.png")
    xs = np.array([s.x for s in stations])
    loops = slice_mesh(hull.vertices, hull.faces, xs, axis=0)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import cm, colors

    norm = colors.Normalize(vmin=float(xs.min()), vmax=float(xs.max()) if xs.max() > xs.min() else float(xs.min()) + 1)
    cmap = matplotlib.colormaps["viridis"]
    fig, ax = plt.subplots(figsize=(9, 5), dpi=120)
    try:
        for st, plane in zip(stations, loops):
            c = cmap(norm(st.x))
            for pts, closed in plane:
                p = np.vstack([pts, pts[:1]]) if closed else pts
                ax.plot(p[:, 0], p[:, 1], color=c, lw=0.6, alpha=0.5)
            for wet in st.all_contours:
                w = np.asarray(wet)
                ax.plot(w[:, 0], w[:, 1], color=c, lw=1.2)
        ax.axhline(0.0, color="tab:blue", lw=0.8, ls="--", label="waterline z = 0")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("y, m (to port)")
        ax.set_ylabel("z, m (up)")
        n_wet = sum(s.kind != KIND_DRY for s in stations)
        ax.set_title(f"{Path(args.hull).name}: {len(stations)} stations ({n_wet} wet); wetted contours bold")
        sm = cm.ScalarMappable(norm=norm, cmap=cmap)
        fig.colorbar(sm, ax=ax, label="x, m (forward)")
        ax.legend(loc="lower right", fontsize="small")
        fig.tight_layout()
        with atomic_path(out, suffix=".png") as tmp:
            fig.savefig(tmp, format="png")
    finally:
        plt.close(fig)
    print(f"{'x m':>10} {'dx m':>8} {'kind':<17} {'area m^2':>10} {'wl breadth m':>12}")
    for s in stations:
        print(f"{s.x:10.4g} {s.dx:8.4g} {s.kind:<17} {s.area:10.4g} {s.waterline_breadth:12.4g}")
    print(f"sections: {out}")
    return EXIT_OK


def cmd_plugins(args) -> int:
    from swath_fe.exporters import list_exporters, plugin_failures

    exporters = list_exporters(refresh=True)
    if not exporters:
        print("no exporter installed")
    width = max([len(n) for n in exporters] + [4])
    for name, cls in sorted(exporters.items()):
        print(f"{name:<{width}}  {' '.join(cls.extensions):<12}  {cls.description}")
    for name, fail in sorted(plugin_failures().items()):
        print(f"{name:<{width}}  (failed to load {fail.value}: {fail.reason})")
    return EXIT_OK


def _sweep_status(r: dict) -> str:
    if "error" in r:
        how = " (cached; rerun without --keep-failed to retry)" if r.get("cached") else \
            " (retried)" if r.get("retried") else ""
        return f"failed{how}: {r['error']}"
    return "cached" if r.get("cached") else "ok"


def cmd_sweep(args) -> int:
    from swath_fe.files import check_output_dir
    from swath_fe.sweep import load_sweep, run_sweep

    for opt, v in (("--workers", args.workers), ("--dask-workers", args.dask_workers)):
        if v is not None and v < 1:
            raise UsageError(f"{opt} must be >= 1, got {v}")
    out = Path(args.out) if args.out else Path("out") / (Path(args.sweep).stem + "_sweep")
    try:
        spec = load_sweep(args.sweep)
        check_output_dir(out, own_names=None)
    except (ValueError, OSError) as exc:
        raise UsageError(str(exc)) from exc
    progress = _Progress(not args.quiet)
    try:
        rows = run_sweep(spec, out, workers=args.workers, scheduler=args.scheduler, dask_workers=args.dask_workers,
                         callback=progress, retry_failed=not args.keep_failed)
    finally:
        progress.close()
    ok = [r for r in rows if "error" not in r]
    print(f"{'variant':<40} {'peak M [N m]':>14} {'peak V2 [N]':>13} {'T heave [s]':>11} {'T roll [s]':>10}  status")
    for r in rows:
        res = r.get("results", {})
        status = _sweep_status(r)
        print(f"{str(r.get('name'))[:40]:<40} {_fmt(res.get('peak_M')):>14} {_fmt(res.get('peak_V2')):>13} "
              f"{_fmt(res.get('heave_period')):>11} {_fmt(res.get('roll_period')):>10}  {status}")
    print(f"{len(ok)} of {len(rows)} variants evaluated; table in {out / 'sweep.csv'} and {out / 'sweep.h5'}, "
          f"trade-off plots in {out / 'tradeoff.png'}")
    return EXIT_OK if ok else EXIT_RUNTIME


# --------------------------------------------------------------------------
# Argument parsing and error display
# --------------------------------------------------------------------------
class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, handled by :func:`main`."""

    def error(self, message):  # noqa: D401 - argparse API
        sub = self.prog[len(PROG):].strip()
        raise UsageError(f"{sub + ': ' if sub else ''}{message} (see '{self.prog} --help')")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``swath-fe`` (its help is the usage text)."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS,
                        help="log progress details and show the traceback of an error")
    p = _Parser(
        prog=PROG,
        description="Twin-hull (SWATH, catamaran) wave loads by 2D strip theory, from a CAD hull to FE load cases.",
        epilog="Exit status: 0 success, 2 bad command line or input (config, hull file), 1 the run failed.",
    )
    p.add_argument("-v", "--verbose", action="store_true", default=False,
                   help="log progress details and show the traceback of an error")
    p.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    r = sub.add_parser("run", parents=[common], help="analyse the hull of a config and write DIR/summary.json",
                       description="Hull -> stations -> section hydrodynamics -> motions -> cut loads -> "
                                   "statistics in the configured sea states; prints a summary table and writes "
                                   "DIR/summary.json (schemas/summary.schema.json).")
    r.add_argument("config", metavar="CONFIG", help="TOML config file (schemas/config.schema.json)")
    r.add_argument("--out", metavar="DIR", help="output directory (default: out/<config name>)")
    r.add_argument("--workers", metavar="N", type=int, help="processes for the section solutions (default: automatic)")
    r.add_argument("--no-adapt", action="store_true", help="keep the base frequency grid (frequencies.adapt = false)")
    r.add_argument("--compare", action="store_true",
                   help="also run the 3D backend (Capytaine) and set strip against 3D (hydro.compare = true)")
    r.add_argument("--scheduler", metavar="ADDRESS", help="dask.distributed scheduler for the 3D frequencies")
    r.add_argument("--dask-workers", metavar="N", type=int,
                   help="start a dask LocalCluster with N workers for the 3D frequencies")
    r.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    r.set_defaults(func=cmd_run)

    v = sub.add_parser("validate", parents=[common], help="check a config against the schema",
                       description="Check CONFIG as `run` does before its analysis (schema, hull file and placement, "
                                   "sea states, load cases, target mesh, exporters); print one line.")
    v.add_argument("config", metavar="CONFIG")
    v.add_argument("--out", metavar="DIR", help="also check that `run --out DIR` could write there")
    v.set_defaults(func=cmd_validate)

    s = sub.add_parser("sections", parents=[common], help="slice a hull into stations and plot them",
                       description="Cut HULL at N stations and plot the contours in the y-z plane, coloured by x "
                                   "(wetted contours bold), to a PNG; print the stations.")
    s.add_argument("hull", metavar="HULL", help="mesh file (STL, OBJ, PLY, ...)")
    s.add_argument("--n", type=int, default=40, help="number of stations (default: 40)")
    s.add_argument("--out", metavar="PNG", help="image file (default: <hull name>_sections.png)")
    s.add_argument("--units", default="m", help="length unit of the file (default: m)")
    s.add_argument("--scale", type=float, default=1.0, help="extra scale factor (default: 1)")
    s.add_argument("--translate", type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=("X", "Y", "Z"),
                   help="translation in m after scaling (default: 0 0 0)")
    s.add_argument("--draft", type=float, help="waterline height above the mesh's z = 0, m (default: as meshed)")
    s.set_defaults(func=cmd_sections)

    sw = sub.add_parser("sweep", parents=[common], help="evaluate the hull variants of a design spiral",
                        description="Evaluate every variant of SWEEP (generator parameters and/or hull files; see "
                                    "swath_fe.sweep), in a local process pool or on Dask; finished variants are "
                                    "cached by content hash; failures are recorded; writes DIR/sweep.csv, "
                                    "DIR/sweep.h5 and DIR/tradeoff.png.")
    sw.add_argument("sweep", metavar="SWEEP", help="sweep file (TOML)")
    sw.add_argument("--out", metavar="DIR", help="output directory (default: out/<sweep name>_sweep)")
    sw.add_argument("--workers", metavar="N", type=int, help="local processes (default: the CPU count)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="address of a dask.distributed scheduler")
    sw.add_argument("--dask-workers", metavar="N", type=int, help="start a dask LocalCluster with N workers")
    sw.add_argument("--keep-failed", action="store_true",
                    help="show the cached failures instead of evaluating the failed variants again")
    sw.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    sw.set_defaults(func=cmd_sweep)

    pl = sub.add_parser("plugins", parents=[common], help="list the installed exporters",
                        description="List the exporter plugins (entry-point group swath_fe.exporters).")
    pl.set_defaults(func=cmd_plugins)
    return p


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP (``timeout``, a batch scheduler, a closed terminal):
    handled like Ctrl-C, so the run cleans up (pool workers ended, staging
    directory removed) and exits with status 128 + the signal number."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = int(signum)


def _on_terminate(signum, frame):
    import signal

    # Later signals are ignored so that the clean-up itself is not cut short
    # (SIGKILL still ends the process, and the pool workers follow it).
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, signal.SIG_IGN)
    raise Terminated(signum)


class _OneLineFormatter(logging.Formatter):
    """``warning: <message>`` (and ``error:``); with --verbose also
    ``info: <logger>: <message>``.  Always one line."""

    def format(self, record: logging.LogRecord) -> str:
        msg = " ".join(record.getMessage().split())
        if record.levelno >= logging.WARNING:
            return f"{record.levelname.lower()}: {msg}"
        return f"{record.levelname.lower()}: {record.name}: {msg}"


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"warning: {' '.join(str(message).split())}", file=sys.stderr)


@contextlib.contextmanager
def _cli_environment(verbose: bool):
    """What the command line adds around a command, undone afterwards (main()
    also runs inside test processes): warnings and log records of the library
    as one-line ``warning: ...`` messages on stderr, and SIGTERM/SIGHUP turned
    into :class:`Terminated` in the main thread."""
    import signal
    import threading

    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(_OneLineFormatter())
    handler.setLevel(logging.INFO if verbose else logging.WARNING)
    loggers = [logging.getLogger(n) for n in ("swath_fe", "swath_fe_plugins")]
    saved_levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.addHandler(handler)
        if verbose:
            lg.setLevel(logging.INFO)
    saved_show = warnings.showwarning
    warnings.showwarning = _show_warning
    saved_signals = {}
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGTERM, signal.SIGHUP):
            saved_signals[sig] = signal.signal(sig, _on_terminate)
    try:
        yield
    finally:
        for sig, old in saved_signals.items():
            signal.signal(sig, old)
        warnings.showwarning = saved_show
        for lg, lvl in zip(loggers, saved_levels):
            lg.removeHandler(handler)
            lg.setLevel(lvl)


def _error(message: str) -> None:
    text = " ".join(str(message).split())  # one line, whatever the exception held
    print(f"{PROG}: error: {text}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swath-fe`` console script.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status (0, 1, 2 or 130).
    """
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    verbose = "-v" in argv or "--verbose" in argv
    try:
        args = parser.parse_args(argv)
    except UsageError as exc:
        if verbose:
            raise
        _error(exc)
        return EXIT_USAGE
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0) if not isinstance(exc.code, str) else EXIT_USAGE
    verbose = bool(getattr(args, "verbose", False))
    try:
        with _cli_environment(verbose):
            return args.func(args)
    except UsageError as exc:
        if verbose:
            raise
        _error(exc)
        return EXIT_USAGE
    except KeyboardInterrupt as exc:
        if verbose:
            raise
        if isinstance(exc, Terminated):
            import signal

            _error(f"terminated by {signal.Signals(exc.signum).name}")
            return 128 + exc.signum
        _error("interrupted")
        return EXIT_INTERRUPTED
    except (ValueError, OSError) as exc:
        if verbose:
            raise
        _error(exc)
        return EXIT_RUNTIME
    except Exception as exc:  # a bug: still one line, the traceback with --verbose
        if verbose:
            raise
        _error(f"internal error: {type(exc).__name__}: {exc} (rerun with --verbose for the traceback)")
        return EXIT_RUNTIME


if __name__ == "__main__":
    sys.exit(main())
