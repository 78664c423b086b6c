"""The ``swath-fe`` command line.

Subcommands::

    swath-fe run CONFIG [--out DIR] [--workers N] [--no-adapt] [--quiet]
    swath-fe validate CONFIG
    swath-fe sections HULL [--n N] [--out PNG] [--units U] [--scale S] [--translate X Y Z] [--draft T]
    swath-fe plugins

``run`` parses its options and calls :func:`swath_fe.pipeline.run` (hull ->
stations -> section hydrodynamics -> motions -> cut loads -> short-term
statistics -> load cases -> ``DIR/summary.json``, schema
``schemas/summary.schema.json``), then prints the summary table; ``sections``
plots with :func:`swath_fe.report.plot_stations`.  This module only parses,
calls and prints: it imports :mod:`swath_fe.pipeline` (light at import) and
the other entry points (config, geometry, report, exporters, sweep, files)
inside its commands.

Errors are one line ``swath-fe: error: <message>`` on stderr.  Exit status:
0 success; 2 the command line or an input (config, hull file) is wrong,
including what the analysis refuses before solving (an unstable hull, mass
against displacement: :func:`swath_fe.analysis.check_before_analysis`), which
``validate`` refuses alike; 1 the run failed once its inputs were accepted
(a later ValueError of the library, a full disk, an exporter); 130 interrupted
(Ctrl-C); 143 terminated (SIGTERM; 129 for SIGHUP), also when the signal
arrives inside a library callback that drops exceptions (it is raised again
before the next file is written) or inside an import (raised when the import
is done), or a library turns it into another error; a second signal ends the
process at once.  Every input is checked
before the analysis starts (:func:`swath_fe.pipeline.check_inputs`, also run by ``validate``),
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
import logging
import sys
import warnings
from pathlib import Path
from typing import Any, Sequence

from swath_fe import __version__
from swath_fe.signals import Terminated, handled_signals

#: The software's name, the same as ``swath_fe.pipeline.SOFTWARE_NAME``, which is
#: not imported from there: the pipeline imports numpy, and a command that fails on
#: its arguments (a bad --out) should answer in a fraction of a second.
SOFTWARE_NAME = "swath-fe"

LOG = logging.getLogger(__name__)

PROG = SOFTWARE_NAME
EXIT_OK, EXIT_RUNTIME, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class UsageError(Exception):
    """The command line or an input file is wrong (exit status 2)."""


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
    if doc.get("modelling_error"):
        from swath_fe.hydro3d.compare import modelling_error_lines

        out.extend(modelling_error_lines(doc["modelling_error"]))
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


def _check_inputs(cfg, overrides=None, *, out_dir=None):
    from swath_fe.pipeline import InputError, check_inputs

    try:
        return check_inputs(cfg, overrides, out_dir=out_dir)
    except InputError as exc:
        raise UsageError(str(exc)) from exc


def _check_out_first(out) -> None:
    """Refuse a bad ``--out`` before the config (and the stack it imports) is
    read: a fraction of a second instead of the 1.6-4 s of a full start."""
    from swath_fe.files import RUN_OUTPUT_NAMES, check_output_dir

    try:
        check_output_dir(out, own_names=RUN_OUTPUT_NAMES)
    except (ValueError, OSError) as exc:
        raise UsageError(str(exc)) from exc


def cmd_validate(args) -> int:
    if args.out is not None:
        _check_out_first(Path(args.out))
    cfg = _load_config(args.config)
    _check_inputs(cfg, out_dir=Path(args.out) if args.out is not None else None)
    print(f"{cfg.path}: OK")
    return EXIT_OK


def cmd_run(args) -> int:
    from swath_fe.pipeline import SUMMARY_NAME, InputError, run

    if args.out is not None:
        _check_out_first(Path(args.out))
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
    inputs = _check_inputs(cfg, overrides, out_dir=out_dir)
    try:
        result = run(cfg, out_dir, overrides=overrides, inputs=inputs, progress=lambda: _Progress(not args.quiet),
                     scheduler=args.scheduler, dask_workers=args.dask_workers)
    except InputError as exc:  # an optional dependency of the 3D backend is missing
        raise UsageError(str(exc)) from exc
    sys.stderr.flush()  # the run's warnings first, then the table (its notes repeat the load-case warnings)
    print(format_summary_table(result.summary))
    print(f"summary: {out_dir / SUMMARY_NAME}")
    print(f"results: {out_dir / 'results.h5'}")
    print(f"hydrodynamic database: {out_dir / 'hydrodynamics.nc'}")
    print(f"report:  {out_dir / 'report.html'}")
    return EXIT_OK


def cmd_sections(args) -> int:
    from swath_fe.geometry import Hull
    from swath_fe.report import plot_stations

    if args.n < 1:
        raise UsageError(f"--n must be >= 1, got {args.n}")
    try:
        hull = Hull.from_file(args.hull, units=args.units, scale=args.scale, translate=tuple(args.translate),
                              draft=args.draft)
        stations = hull.stations(n=args.n)
    except (ValueError, OSError) as exc:
        raise UsageError(str(exc)) from exc
    # default: beside the hull file (not the current directory, which may be
    # anywhere, e.g. a read-only checkout); --out a directory: a named file in it
    hull_path = Path(args.hull)
    default_name = hull_path.stem + "_sections.png"
    if args.out is None:
        out = hull_path.with_name(default_name)
    elif Path(args.out).is_dir() or str(args.out).endswith(("/", "\\")):
        out = Path(args.out) / default_name
    else:
        out = Path(args.out)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"--out {str(args.out)!r}: cannot create {str(out.parent)!r} "
                         f"({exc.strerror or exc})") from None
    plot_stations(hull, stations, out, name=hull_path.name)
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
        for opt in cls.config_options:  # what [output.<name>] accepts
            allowed = " | ".join(map(repr, opt.choices)) if opt.choices else "/".join(t.__name__ for t in opt.types)
            print(f"{'':<{width}}  [output.{name}] {opt.name} = {allowed} (default {opt.default!r}): {opt.description}")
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
    for r in rows:  # a variant whose largest grid value is a gap spike (issue 25)
        for w in r.get("results", {}).get("gap_resonance_warnings", []):
            print(w)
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
    s.add_argument("--out", metavar="PNG", help="image file, or a directory for <hull name>_sections.png "
                                                "(default: <hull name>_sections.png beside HULL)")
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
    into :class:`Terminated` in the main thread (:func:`swath_fe.signals.handled_signals`)."""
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
    try:
        with handled_signals(PROG):
            yield
    finally:
        warnings.showwarning = saved_show
        for lg, lvl in zip(loggers, saved_levels):
            lg.removeHandler(handler)
            lg.setLevel(lvl)


def _error(message: str) -> None:
    text = " ".join(str(message).split())  # one line, whatever the exception held
    print(f"{PROG}: error: {text}", file=sys.stderr)


def _os_error_text(exc: OSError) -> str:
    """One line for an OSError: what could not be written and why, never a
    bare "[Errno 28] No space left on device"."""
    import errno

    if exc.filename is None:
        return str(exc)
    text = f"{exc.filename}: {exc.strerror or exc}"
    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        text += " (free some space or choose another --out; the previous output, if any, is kept)"
    return text


def single_thread_blas_by_default() -> None:
    """Single-threaded BLAS in this process unless the environment says otherwise:
    its linear algebra is small while single-threaded pool workers use the cores
    (:mod:`swath_fe.procpool`); threaded BLAS only oversubscribes them (SWATH 4's
    ``damp_strip``, loaded 2-core machine: 0.72 s against 1.3-3.1 s); before numpy's import."""
    import os

    for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(k, "1")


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
    single_thread_blas_by_default()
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
    except OSError as exc:
        if verbose:
            raise
        _error(_os_error_text(exc))
        return EXIT_RUNTIME
    except ValueError as exc:
        if verbose:
            raise
        _error(exc)
        return EXIT_RUNTIME
    except Exception as exc:  # a bug: still one line, the traceback with --verbose
        if verbose:
            raise
        from swath_fe.exporters import ExportError

        if isinstance(exc, ExportError):  # an exporter failed: its one line names the plugin and its files
            _error(exc)
            return EXIT_RUNTIME
        _error(f"internal error: {type(exc).__name__}: {exc} (rerun with --verbose for the traceback)")
        return EXIT_RUNTIME


if __name__ == "__main__":
    sys.exit(main())
