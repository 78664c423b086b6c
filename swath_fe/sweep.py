"""Design spirals: many hull variants, evaluated in parallel, locally or on Dask.

A sweep file (TOML) names a base ship of the parametric generator
(:mod:`swath_fe.generator`) and ranges of its parameters, and/or a list of
hull files::

    [sweep]
    base = "swath4"              # a Table-4 ship fitted by the generator
    mode = "grid"                # "grid": every combination; "zip": element-wise
    z_g = 0.97536                # m above the waterline (mass model)
    neutral_axis_height = 6.4008 # m
    [sweep.parameters]           # any SwathParams field, m
    separation = [20.0, 22.86, 26.0]
    strut_beam = [2.0, 2.4384]
    [[sweep.hulls]]              # optional: hull files (placement as in a config)
    file = "other.stl"
    draft = 8.5
    [sweep.settings]             # AnalysisSettings fields that a config key sets
    n_stations = 24
    [[sweep.sea_states]]
    spectrum = "pierson-moskowitz"
    hs = 4.0

Each variant is evaluated by :func:`evaluate_variant` (a pure function of a
JSON-able dict, so it runs in a process pool or on a Dask worker).  Finished
variants are cached under ``<out>/cache/<hash>.json`` by a content hash of
their inputs and the software version, so a rerun skips them; a failed
variant is recorded with its error and does not stop the sweep.

A variant is built by the config's builders, as a run is: its hull by the
hull-table builder (:func:`swath_fe.config.hull_from_table`), its analysis
settings and mass model from the config tables it maps to
(:func:`variant_tables`, :func:`swath_fe.config.settings_from_tables`,
:func:`swath_fe.config.mass_from_table`).

Imports: numpy, :mod:`swath_fe.files`, :mod:`swath_fe.procpool`, and inside
the functions config, generator, geometry, analysis, mass and statistics;
never pipeline or cli.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import itertools
import json
import logging
import math
import traceback
import warnings
from concurrent.futures import as_completed
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from . import __version__
from .files import atomic_path, write_text_atomic
from .procpool import single_thread_blas
from .procpool import local_workers, process_pool

LOG = logging.getLogger(__name__)

RESULT_KEYS = (
    "peak_M", "lambda_peak_M", "peak_V2", "lambda_peak_V2", "peak_V3", "lambda_peak_V3",
    "heave_period", "roll_period", "displacement",
)


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep definition.

    Attributes
    ----------
    variants : tuple of dict
        JSON-able inputs of each variant (see :func:`evaluate_variant`).
    source : str
        The sweep file.
    """

    variants: tuple
    source: str = ""
    varied: tuple = field(default_factory=tuple)


_ALLOWED = {"base", "mode", "z_g", "neutral_axis_height", "parameters", "hulls", "settings", "sea_states", "mass"}


def load_sweep(path) -> SweepSpec:
    """Read a sweep file (see the module docstring) into its variants.

    Raises
    ------
    ValueError
        Unknown keys, bad parameter names or values, naming the key path.
    """
    import tomllib

    from .generator import SwathParams

    path = Path(path)
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ValueError(f"{path}: cannot read the sweep file: {exc}") from None
    if set(raw) != {"sweep"}:
        raise ValueError(f"{path}: expected a single [sweep] table, got {sorted(raw)}")
    sw = raw["sweep"]
    unknown = set(sw) - _ALLOWED
    if unknown:
        raise ValueError(f"{path}: unknown key sweep.{sorted(unknown)[0]} (allowed: {sorted(_ALLOWED)})")
    base = sw.get("base")
    params = sw.get("parameters", {})
    if not isinstance(params, dict):
        raise ValueError(f"{path}: sweep.parameters must be a table, got {params!r}")
    valid = {f.name for f in fields(SwathParams)}
    for k, v in params.items():
        if k not in valid:
            raise ValueError(f"{path}: sweep.parameters.{k} is not a generator parameter (choose from {sorted(valid)})")
        if not isinstance(v, list) or not v or not all(_is_number(x) for x in v):
            raise ValueError(f"{path}: sweep.parameters.{k} must be a non-empty list of numbers, got {v!r}")
        bad = [x for x in v if not (math.isfinite(x) and x >= 0)]
        if bad:
            raise ValueError(f"{path}: sweep.parameters.{k} = {v!r}: {bad[0]!r} is not a finite length >= 0 m")
    settings = sw.get("settings", {})
    if not isinstance(settings, dict):
        raise ValueError(f"{path}: sweep.settings must be a table, got {settings!r}")
    _check_settings(settings, path)
    if "z_g" not in sw or "neutral_axis_height" not in sw:
        raise ValueError(f"{path}: sweep.z_g and sweep.neutral_axis_height are required (m above the waterline)")
    for k in ("z_g", "neutral_axis_height"):
        if not _is_number(sw[k]) or not math.isfinite(sw[k]):
            raise ValueError(f"{path}: sweep.{k} = {sw[k]!r}: expected a finite number (m above the waterline)")
    sea_states = sw.get("sea_states", [{"spectrum": "pierson-moskowitz", "hs": 4.0}])
    _check_sea_states(sea_states, path)
    mass = sw.get("mass", {})
    _check_mass(mass, float(sw["z_g"]), path)
    common = {"z_g": float(sw["z_g"]), "neutral_axis_height": float(sw["neutral_axis_height"]),
              "settings": settings, "sea_states": sea_states, "mass": mass}
    variants = []
    if params:
        if base is None:
            raise ValueError(f"{path}: sweep.base (a generator ship: swath_cva, swath1, swath4) is needed with sweep.parameters")
        names = list(params)
        mode = sw.get("mode", "grid")
        if mode == "grid":
            combos = list(itertools.product(*(params[n] for n in names)))
        elif mode == "zip":
            lens = {len(params[n]) for n in names}
            if len(lens) != 1:
                raise ValueError(f"{path}: sweep.mode = 'zip' needs equally long parameter lists, got lengths {sorted(lens)}")
            combos = list(zip(*(params[n] for n in names)))
        else:
            raise ValueError(f"{path}: sweep.mode must be 'grid' or 'zip', got {mode!r}")
        try:
            from .generator import fit_swath

            fit_swath(base)
        except Exception as exc:  # unknown ship key or a generator that cannot fit it
            raise ValueError(f"{path}: sweep.base = {base!r}: not a generator ship ({type(exc).__name__}: {exc}); "
                             "choose swath_cva, swath1 or swath4") from None
        for combo in combos:
            over = dict(zip(names, (float(x) for x in combo)))
            name = base + "_" + "_".join(f"{k}={v:g}" for k, v in over.items())
            variants.append({"name": name, "base": base, "parameters": over, **common})
    for k, h in enumerate(sw.get("hulls", [])):
        if not isinstance(h, dict) or "file" not in h:
            raise ValueError(f"{path}: sweep.hulls[{k}].file is missing")
        unknown = set(h) - _HULL_KEYS
        if unknown:
            raise ValueError(f"{path}: unknown key sweep.hulls[{k}].{sorted(unknown)[0]} (allowed: {sorted(_HULL_KEYS)})")
        hh = dict(h)
        hh["file"] = str((path.parent / h["file"]).resolve())
        _check_hull(hh, f"sweep.hulls[{k}]", path, mass, shown=h["file"])
        variants.append({"name": Path(h["file"]).stem, "hull": hh, **common})
    if not variants:
        raise ValueError(f"{path}: the sweep has no variants (give sweep.parameters and/or sweep.hulls)")
    return SweepSpec(variants=tuple(variants), source=str(path), varied=tuple(params))


_HULL_KEYS = {"file", "units", "scale", "translate", "draft", "twin"}

_SEA_STATE_KEYS = {"spectrum", "hs", "tp", "gamma", "duration"}


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _check_settings(settings: dict, path: Path) -> None:
    """sweep.settings as strictly as a config: each key is an analysis-settings
    field that a config key sets (:data:`swath_fe.config.SETTING_KEYS`), checked
    against that key's schema (range, type)."""
    from .config import SETTING_KEYS, check_value

    allowed = set(SETTING_KEYS) - {"omega", "neutral_axis_height"}
    for k, v in settings.items():
        if k == "workers":
            raise ValueError(f"{path}: sweep.settings.workers = {v!r}: each variant runs in one process; give the "
                             "number of parallel variants with `swath-fe sweep --workers N`")
        if k not in allowed:
            raise ValueError(f"{path}: unknown key sweep.settings.{k} (allowed: {sorted(allowed)})")
        check_value(v, SETTING_KEYS[k][0], display=f"sweep.settings.{k}", source=str(path))
    lob = settings.get("lambda_over_bm")
    if lob is not None and not lob[0] < lob[1]:
        raise ValueError(f"{path}: sweep.settings.lambda_over_bm = {lob!r}: the minimum must be below the maximum")


def _check_sea_states(sea_states, path: Path) -> None:
    """Every sea state's keys and values, before any variant runs."""
    from .statistics import SPECTRUM_KINDS, SeaState

    if not isinstance(sea_states, list):
        raise ValueError(f"{path}: sweep.sea_states must be an array of tables ([[sweep.sea_states]]), got {sea_states!r}")
    spectra_ = tuple(SPECTRUM_KINDS)
    for i, s in enumerate(sea_states):
        where = f"sweep.sea_states[{i}]"
        if not isinstance(s, dict):
            raise ValueError(f"{path}: {where} must be a table, got {s!r}")
        unknown = set(s) - _SEA_STATE_KEYS
        if unknown:
            raise ValueError(f"{path}: unknown key {where}.{sorted(unknown)[0]} (allowed: {sorted(_SEA_STATE_KEYS)}; "
                             "duration in s)")
        if s.get("spectrum") not in spectra_:
            raise ValueError(f"{path}: {where}.spectrum = {s.get('spectrum')!r}: must be one of "
                             f"{', '.join(map(repr, spectra_))}")
        for k, lo in (("hs", 0.0), ("tp", 0.0), ("duration", 0.0), ("gamma", 1.0)):
            if k not in s:
                continue
            v = s[k]
            if not _is_number(v) or not math.isfinite(v) or not (v >= lo if k == "gamma" else v > lo):
                raise ValueError(f"{path}: {where}.{k} = {v!r}: must be a finite number {'>=' if k == 'gamma' else '>'} {lo:g}")
        if "hs" not in s:
            raise ValueError(f"{path}: missing required key {where}.hs")
        spec = s["spectrum"]
        if spec == "pierson-moskowitz" and ("tp" in s or "gamma" in s):
            k = "tp" if "tp" in s else "gamma"
            raise ValueError(f"{path}: {where}.{k} = {s[k]!r} is not allowed for spectrum {spec!r}")
        if spec != "pierson-moskowitz" and "tp" not in s:
            raise ValueError(f"{path}: missing required key {where}.tp for spectrum {spec!r}")
        if spec == "bretschneider" and "gamma" in s:
            raise ValueError(f"{path}: {where}.gamma = {s['gamma']!r} is not allowed for spectrum {spec!r}")
        try:
            SeaState.from_parameters(s)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{path}: {where}: {exc}") from None


def _check_mass(mass, z_g: float, path: Path) -> None:
    from .config import mass_from_table, tables_with_defaults
    from .mass import MassConfig

    if not isinstance(mass, dict):
        raise ValueError(f"{path}: sweep.mass must be a table, got {mass!r}")
    allowed = {f.name for f in fields(MassConfig)} - {"z_g"}
    for k in mass:
        if k not in allowed:
            raise ValueError(f"{path}: unknown key sweep.mass.{k} (allowed: {sorted(allowed)}; z_g is sweep.z_g)")
    try:
        mass_from_table(tables_with_defaults({"mass": {"z_g": z_g, **mass}})["mass"])
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{path}: sweep.{exc}" if str(exc).startswith("mass.") else f"{path}: sweep.mass: {exc}") from None


def variant_tables(variant: dict) -> dict:
    """The config tables of one sweep variant, defaults filled in.

    ``z_g``, ``mass``, ``neutral_axis_height`` and ``settings`` go where a
    config would hold them (:data:`swath_fe.config.SETTING_KEYS`), so a
    variant's analysis settings and mass model are built by the same
    builders as a run's (:func:`swath_fe.config.settings_from_tables`,
    :func:`swath_fe.config.mass_from_table`).
    """
    from .config import SETTING_KEYS, tables_with_defaults

    t = {"crossdeck": {"neutral_axis_height": variant["neutral_axis_height"]},
         "mass": {"z_g": variant["z_g"], **variant.get("mass", {})}}
    for k, v in variant.get("settings", {}).items():
        key = SETTING_KEYS[k][0]
        node = t
        for part in key[:-1]:
            node = node.setdefault(part, {})
        node[key[-1]] = v
    return tables_with_defaults(t)


def _hull_of(h: dict, *, key: str = "hull", mass: dict | None = None):
    from .config import hull_from_table

    return hull_from_table(h, key=key, mass=mass)


def _check_hull(h: dict, where: str, path: Path, mass: dict, *, shown: str) -> None:
    """A hull variant is read and its placement checked when the sweep is loaded."""
    f = Path(h["file"])
    if not f.is_file():
        raise ValueError(f"{path}: {where}.file = {shown!r}: no such file {str(f)!r}")
    if f.stat().st_size == 0:
        raise ValueError(f"{path}: {where}.file = {shown!r}: the file is empty (0 bytes)")
    try:
        _hull_of(h, key=where, mass=mass)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{path}: {where}: {exc}") from None


def variant_hash(variant: dict) -> str:
    """Content hash of a variant's inputs (and the hull file's bytes)."""
    h = hashlib.sha256()
    h.update(json.dumps(variant, sort_keys=True).encode())
    h.update(__version__.encode())
    if "hull" in variant:
        with contextlib.suppress(OSError):
            h.update(Path(variant["hull"]["file"]).read_bytes())
    return h.hexdigest()[:20]


def evaluate_variant(variant: dict) -> dict:
    """Evaluate one variant: build or load the hull, analyse it, summarise.

    Returns a JSON-able dict with the inputs, the key results
    (:data:`RESULT_KEYS`, SI units per unit wave amplitude, lambda in m) and
    the significant amplitudes per sea state; or the error (``error`` key)
    when the variant failed.  Never raises.
    """
    out = {"name": variant.get("name"), "inputs": variant}
    try:
        from dataclasses import replace

        from .analysis import analyse
        from .config import mass_from_table, settings_from_tables
        from .geometry import Hull
        from .statistics import SeaState, load_statistics

        if "hull" in variant:
            hull = _hull_of(variant["hull"], mass=variant.get("mass"))
        else:
            from .generator import build_swath, fit_swath

            p = replace(fit_swath(variant["base"]), **variant["parameters"])
            v, f = build_swath(p)
            hull = Hull.from_mesh(v, f, source=variant["name"])
        tables = variant_tables(variant)
        st = settings_from_tables(tables, workers=1)
        mc = mass_from_table(tables["mass"])
        a = analyse(hull, st, mc, source=variant["name"])
        res = {}
        lam = a.wavelength
        spikes = a.gap_spike_mask()
        gap_warnings = []
        for comp in ("M", "V2", "V3"):
            H = np.abs(a.loads.total("crossdeck_midpoint", comp))
            # the broad maximum: not inside a gap resonance's band (any
            # station's near-trapped pole, Analysis.gap_spike_mask)
            i = int(np.argmax(np.where(spikes, -np.inf, H))) if (~spikes).any() else int(np.argmax(H))
            top = int(np.argmax(H))
            if spikes[top] and H[top] > H[i]:
                gap_warnings.append(
                    f"warning: {variant['name']}: the largest midpoint {comp} on the grid, {H[top]:.3g} at "
                    f"lambda = {lam[top]:.4g} m, lies within a gap resonance's band (a 2D near-trapped mode of "
                    f"the sections); the peak reported is the broad maximum, {H[i]:.3g} at lambda = {lam[i]:.4g} m")
            res[f"peak_{comp}"] = float(H[i])
            res[f"lambda_peak_{comp}"] = float(lam[i])
        res["heave_period"] = float(a.motions.natural_periods.get("heave", float("nan")))
        res["roll_period"] = float(a.motions.natural_periods.get("roll", float("nan")))
        res["displacement"] = float(a.hydrostatics.displacement)
        seas = [SeaState.from_parameters(s) for s in variant.get("sea_states", [])]
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            stats = load_statistics(a, seas) if seas else {}
        notes = sorted({str(w.message) for w in caught})
        res["significant"] = {lbl: {c: float(per["crossdeck_midpoint"][c].significant_amplitude) for c in ("M", "V2", "V3")}
                              for lbl, per in stats.items()}
        res["resonances"] = [{"omega": r.omega, "q_factor": r.q_factor} for r in a.resonances]
        res["notes"] = list(a.notes) + notes + gap_warnings
        res["gap_resonance_warnings"] = gap_warnings
        out["results"] = res
    except Exception as exc:  # a failed variant is a recorded result, not a crash
        out["error"] = f"{type(exc).__name__}: {exc}"
        out["traceback"] = traceback.format_exc(limit=6)
    return out


#: Keys of a cache entry that are not part of its digest (the digest itself,
#: and the flags run_sweep adds to the rows it returns).
_UNDIGESTED = ("digest", "cached", "retried")


def entry_digest(entry: dict) -> str:
    """SHA-256 of a cache entry's content (canonical JSON, without
    :data:`_UNDIGESTED`): stored in the entry, so an edited or corrupted
    result is evaluated again instead of being shown as cached."""
    body = {k: v for k, v in entry.items() if k not in _UNDIGESTED}
    return hashlib.sha256(json.dumps(body, sort_keys=True, allow_nan=True).encode()).hexdigest()


def cache_entry_problem(entry, key: str, variant: dict) -> str | None:
    """Why a cache entry is not the finished result of ``variant`` (None: it is).

    An entry is trusted only if it records this variant's hash, its content
    matches its own digest (:func:`entry_digest`), it holds exactly the
    variant's inputs, and either an error text or every result of :data:`RESULT_KEYS` as
    a number; anything else (a truncated, edited or foreign file) is evaluated
    again.
    """
    if not isinstance(entry, dict):
        return f"not a JSON object ({type(entry).__name__})"
    if entry.get("hash") != key:
        return f"hash {entry.get('hash')!r} is not {key!r}"
    if entry.get("digest") != entry_digest(entry):
        return ("no content digest (written by an older version)" if "digest" not in entry else
                "its content does not match its digest (edited or corrupted)")
    if entry.get("inputs") != json.loads(json.dumps(variant)):
        return "its inputs differ from the variant's"
    if "error" in entry:
        return None if isinstance(entry["error"], str) and entry["error"] else "empty error"
    res = entry.get("results")
    if not isinstance(res, dict):
        return "no results"
    missing = [k for k in RESULT_KEYS if not _is_number(res.get(k))]
    if missing:
        return f"results lack {missing[0]}"
    return None


def run_sweep(spec: SweepSpec, out_dir, *, workers: int | None = None, scheduler: str | None = None,
              dask_workers: int | None = None, callback=None, retry_failed: bool = True) -> list:
    """Evaluate every variant (cached ones are read back) and write the table.

    Parameters
    ----------
    spec : SweepSpec
    out_dir : path-like
        Receives ``cache/``, ``sweep.csv``, ``sweep.h5`` and ``tradeoff.png``.
    workers : int, optional
        Local processes (default: the CPU count).
    scheduler : str, optional
        Address of a running dask.distributed scheduler.
    dask_workers : int, optional
        Start a dask LocalCluster with this many single-threaded workers.
    callback : callable, optional
        ``callback(done, total)``.
    retry_failed : bool
        Evaluate the variants whose cached entry is a failure again (they are
        marked ``retried``); False keeps the recorded failure (marked ``cached``).

    Returns
    -------
    list of dict, one per variant, in the spec's order.  Read from the cache:
    ``cached = True``.  Cache entries that fail :func:`cache_entry_problem`
    are evaluated again and logged.
    """
    out_dir = Path(out_dir)
    cache = out_dir / "cache"
    cache.mkdir(parents=True, exist_ok=True)
    keys = [variant_hash(v) for v in spec.variants]
    results: dict[str, dict] = {}
    todo = []
    retried: set[str] = set()
    for k, v in zip(keys, spec.variants):
        f = cache / f"{k}.json"
        if f.exists():
            try:
                entry = json.loads(f.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                LOG.warning("cache entry %s is unreadable (%s): evaluating the variant again", f, exc)
            else:
                problem = cache_entry_problem(entry, k, v)
                if problem is not None:
                    LOG.warning("cache entry %s is not a result of variant %r (%s): evaluating it again", f,
                                v.get("name"), problem)
                elif "error" in entry and retry_failed:
                    retried.add(k)
                else:
                    entry["cached"] = True
                    results[k] = entry
                    continue
        todo.append((k, v))
    done = len(results)
    total = len(keys)
    if callback:
        callback(done, total)

    def store(k, res):
        nonlocal done
        res["hash"] = k
        res["digest"] = entry_digest(res)
        write_text_atomic(cache / f"{k}.json", json.dumps(res, indent=1))
        if k in retried:
            res["retried"] = True
        results[k] = res
        done += 1
        if callback:
            callback(done, total)

    if todo:
        if scheduler or dask_workers:
            from distributed import Client, LocalCluster

            with contextlib.ExitStack() as stack:
                if scheduler:
                    client = stack.enter_context(Client(scheduler))
                else:
                    stack.enter_context(single_thread_blas())
                    cluster = stack.enter_context(LocalCluster(n_workers=int(dask_workers), threads_per_worker=1,
                                                               processes=True, dashboard_address=None))
                    client = stack.enter_context(Client(cluster))
                futs = {client.submit(evaluate_variant, v, key=f"variant-{k}", pure=False): k for k, v in todo}
                from distributed import as_completed as das_completed

                for fut in das_completed(futs):
                    store(futs[fut], fut.result())
        else:
            n = local_workers(workers)
            if n == 1 or len(todo) == 1:
                for k, v in todo:
                    store(k, evaluate_variant(v))
            else:
                with process_pool(min(n, len(todo))) as pool:
                    futs = {pool.submit(evaluate_variant, v): k for k, v in todo}
                    for fut in as_completed(futs):
                        store(futs[fut], fut.result())
    rows = [results[k] for k in keys]
    write_table(rows, out_dir, varied=spec.varied)
    return rows


def _flat(row: dict, varied) -> dict:
    d = {"name": row.get("name"), "hash": row.get("hash"), "status": "failed" if "error" in row else "ok"}
    for p in varied:
        d[p] = row.get("inputs", {}).get("parameters", {}).get(p)
    res = row.get("results", {})
    for k in RESULT_KEYS:
        d[k] = res.get(k)
    for lbl, per in (res.get("significant") or {}).items():
        for c, v in per.items():
            d[f"sig_{c} [{lbl}]"] = v
    d["error"] = row.get("error", "")
    return d


def write_table(rows, out_dir, *, varied=()) -> dict:
    """Write the sweep table as CSV and HDF5, and the trade-off plots (atomic)."""
    import h5py

    out_dir = Path(out_dir)
    flat = [_flat(r, varied) for r in rows]
    cols = []
    for d in flat:
        for k in d:
            if k not in cols:
                cols.append(k)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols)
    w.writeheader()
    for d in flat:
        w.writerow({k: ("" if d.get(k) is None else d.get(k)) for k in cols})
    csv_path = write_text_atomic(out_dir / "sweep.csv", buf.getvalue())
    h5_path = out_dir / "sweep.h5"
    with atomic_path(h5_path) as tmp, h5py.File(tmp, "w") as f:
        f.attrs["software"] = f"swath-fe {__version__}"
        f.attrs["units"] = "SI, per unit wave amplitude: N (V2, V3), N m (M), m (lambda), s (periods), kg"
        for k in cols:
            vals = [d.get(k) for d in flat]
            if all(isinstance(v, (int, float)) or v is None for v in vals):
                f[k] = np.array([np.nan if v is None else v for v in vals], dtype=float)
            else:
                f[k] = np.array(["" if v is None else str(v) for v in vals], dtype=h5py.string_dtype())
    plot = _tradeoff_plot(flat, varied, out_dir / "tradeoff.png")
    return {"csv": csv_path, "hdf5": h5_path, "plot": plot}


def _tradeoff_plot(flat, varied, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [d for d in flat if d["status"] == "ok"]
    if not ok:
        return None
    xs = list(varied) or ["displacement"]
    ys = ["peak_M", "peak_V2", "heave_period", "roll_period"]
    fig, axes = plt.subplots(len(ys), len(xs), figsize=(4 * len(xs), 2.6 * len(ys)), squeeze=False)
    for j, xk in enumerate(xs):
        for i, yk in enumerate(ys):
            ax = axes[i, j]
            x = np.array([d.get(xk) for d in ok], dtype=float)
            y = np.array([d.get(yk) for d in ok], dtype=float)
            ax.plot(x, y, "o")
            ax.set_xlabel(f"{xk} [m]" if xk != "displacement" else "displacement [kg]")
            ax.set_ylabel(yk + (" [s]" if "period" in yk else " [N m]" if yk == "peak_M" else " [N]"))
            ax.grid(alpha=0.3)
    fig.suptitle("Design spiral: midpoint load peaks and natural periods per unit wave amplitude")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100)
    plt.close(fig)
    return path
