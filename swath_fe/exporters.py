"""Exporter plugins: discovery, the :class:`Exporter` interface, and :func:`export`.

Exporters are found through the entry-point group ``swath_fe.exporters``; the
first-party ones (``hdf5``, ``meshio``, ``calculix``, ``nastran``, ``abaqus``, ``ansys``,
``code_aster``, the package
``swath_fe_plugins`` under ``plugins/``) are installed by the core distribution and
registered there by its ``pyproject.toml`` exactly like a third-party plugin.  A third party adds a format with, in its
``pyproject.toml``::

    [project.entry-points."swath_fe.exporters"]
    myformat = "my_package.my_module:MyExporter"

where ``MyExporter`` subclasses :class:`Exporter`.

Discovery follows xarray's backends: :func:`list_exporters` is cached and can be
refreshed, a plugin that fails to load (or is not an :class:`Exporter`) gives a
warning naming it and its entry point instead of a crash, and an unknown format name
gives an error listing the installed ones.  Setting the environment variable
``SWATH_FE_DISABLE_PLUGIN_AUTOLOAD=1`` restricts discovery to first-party plugins,
for reproducible runs.

:func:`export` runs the requested exporters on a
:class:`~swath_fe.loadcases.container.LoadCaseSet` and writes ``manifest.json``
(schema: ``schemas/manifest.schema.json``) listing every case, its definition, its
equilibrium residuals and every file written.

May import the ground floor and :mod:`swath_fe.loadcases.container` only: an exporter
sees the load-case container and nothing of the hydrodynamics.
"""

from __future__ import annotations

import abc
import datetime as _dt
import inspect
import json
import logging
import os
import re
import warnings
from dataclasses import dataclass, field
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path
from typing import Any, ClassVar, Iterable, Mapping, Sequence

from swath_fe.files import remove_temp_debris, sha256_file, write_text_atomic
from swath_fe.loadcases.container import LoadCaseSet

LOG = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "swath_fe.exporters"
#: Environment switch: "1"/"true"/"yes" loads only first-party exporters.
DISABLE_AUTOLOAD_ENV = "SWATH_FE_DISABLE_PLUGIN_AUTOLOAD"
#: Distributions and module prefixes that count as first party.
FIRST_PARTY_DISTRIBUTIONS = frozenset({"swath-fe", "swath_fe", "swath-fe-plugins", "swath_fe_plugins"})
FIRST_PARTY_MODULES = ("swath_fe.", "swath_fe_plugins.")
MANIFEST_NAME = "manifest.json"
MANIFEST_VERSION = 1

_BASENAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")


class ExportError(RuntimeError):
    """One or more exporters failed; ``failures`` maps format name -> error text.

    ``targets`` (optional) maps format name -> what it was writing (the plugin's
    class and the files' stem and extensions), so the one-line message names the
    plugin and the file.
    """

    def __init__(self, failures: Mapping[str, str], manifest: Path | None, *,
                 targets: Mapping[str, str] | None = None) -> None:
        self.failures = dict(failures)
        self.manifest = manifest
        self.targets = dict(targets or {})
        lines = "; ".join(f"{k!r} {self.targets[k]}: {v}" if k in self.targets else f"{k}: {v}"
                          for k, v in self.failures.items())
        # no manifest: the run removed it with its staging directory (the previous output is kept)
        where = (f"; the other formats were written; manifest: {manifest}" if manifest is not None
                 else "; nothing written, the previous output is kept")
        super().__init__(f"{len(self.failures)} exporter(s) failed ({lines}){where}")


class Exporter(abc.ABC):
    """Interface of an exporter plugin.

    Subclass it, set the class attributes, implement :meth:`export`, and register
    the class under the entry-point group ``swath_fe.exporters``.  Exporters are
    instantiated without arguments; per-call settings come in ``**options``.

    Attributes
    ----------
    name : str
        Format name users pass to :func:`export` (conventionally the entry-point name).
    extensions : tuple of str
        File extensions the exporter writes, e.g. ``('.inp',)``.
    description : str
        One line for listings.
    """

    name: ClassVar[str]
    extensions: ClassVar[tuple[str, ...]]
    description: ClassVar[str]
    #: The options a user may set in the config's ``[output.<name>]`` table
    #: (:class:`ExporterOption`); empty: the exporter takes none from the config.
    #: Checked by :func:`check_config_options`, passed to :meth:`export` as keywords.
    config_options: ClassVar[tuple["ExporterOption", ...]] = ()

    @abc.abstractmethod
    def export(self, case_set: LoadCaseSet, out_dir: Path, *, basename: str, **options: Any) -> list[Path]:
        """Write ``case_set`` under ``out_dir`` and return the paths written.

        Contract: every file is written atomically (``swath_fe.files.atomic_path``),
        so a failure leaves no partial file at any returned path; file names start
        with ``basename``; all files lie inside ``out_dir``; unknown ``options``
        raise ``TypeError``.

        Parameters
        ----------
        case_set : LoadCaseSet
        out_dir : pathlib.Path
            Existing output directory.
        basename : str
            Stem of every file name.
        **options
            Format-specific settings, documented by each exporter.

        Returns
        -------
        list of pathlib.Path
            Files written, in a stable order.
        """


@dataclass(frozen=True)
class ExporterOption:
    """One option of an exporter that the config may set, in ``[output.<format>]``.

    An exporter declares them in :attr:`Exporter.config_options`; a third-party
    plugin declares its own the same way.  ``swath-fe validate`` refuses a key the
    exporter does not declare and a value outside ``choices`` or of another type,
    before any analysis runs (:func:`check_config_options`).

    Attributes
    ----------
    name : str
        The key, also the keyword of :meth:`Exporter.export`.
    description : str
        One sentence for listings and the manual.
    choices : tuple, optional
        The allowed values (None: any value of ``types``).
    types : tuple of type
        Accepted Python types of the TOML value (default ``(str,)``).
    default : object
        The value the exporter uses when the key is not given (for listings).
    """

    name: str
    description: str
    choices: tuple[Any, ...] | None = None
    types: tuple[type, ...] = (str,)
    default: Any = None

    def check(self, value: Any, *, where: str) -> Any:
        """Return ``value`` if allowed, else raise ``ValueError`` naming ``where`` and the value."""
        # bool is an int in Python; a TOML true must not pass as a number
        if not isinstance(value, self.types) or (isinstance(value, bool) and bool not in self.types):
            names = " or ".join(t.__name__ for t in self.types)
            raise ValueError(f"{where} = {value!r}: expected {names}, got {type(value).__name__}")
        if self.choices is not None and value not in self.choices:
            raise ValueError(f"{where} = {value!r}: must be one of {', '.join(map(repr, self.choices))}")
        return value


def check_config_options(fmt: str, table: Mapping[str, Any], *, source: str = "config") -> dict[str, Any]:
    """Check the config's ``[output.<fmt>]`` table against the options exporter ``fmt`` declares.

    Parameters
    ----------
    fmt : str
        An installed exporter's name (:func:`get_exporter`).
    table : mapping
        The table's keys and values, as read from TOML.
    source : str
        The config file, for messages.

    Returns
    -------
    dict
        The options, to pass to :func:`export` as ``options={fmt: ...}``.

    Raises
    ------
    ValueError
        ``"<source>: output.<fmt>.<key> = <value>: <problem>"`` for a key the exporter
        does not declare (listing the ones it does) or a value it does not accept.
    """
    cls = get_exporter(fmt)
    declared = {o.name: o for o in cls.config_options}
    out: dict[str, Any] = {}
    for key, value in table.items():
        where = f"output.{fmt}.{key}"
        if key not in declared:
            takes = (f"it takes {', '.join(sorted(declared))}" if declared
                     else "it takes no options from the config")
            raise ValueError(f"{source}: {where} = {value!r}: exporter {fmt!r} has no option {key!r}; {takes}")
        try:
            out[key] = declared[key].check(value, where=where)
        except ValueError as exc:
            raise ValueError(f"{source}: {exc}") from None
    return out


@dataclass(frozen=True)
class PluginFailure:
    """A plugin that could not be loaded: entry-point name, value and reason."""

    name: str
    value: str
    reason: str


# Cache of the last discovery: {name: class}, {name: failure}; None = not yet run.
_CACHE: dict[str, Any] = {"exporters": None, "failures": {}, "autoload": None}


def _autoload_disabled() -> bool:
    return os.environ.get(DISABLE_AUTOLOAD_ENV, "").strip().lower() in {"1", "true", "yes", "on"}


def _is_first_party(ep: EntryPoint) -> bool:
    dist = getattr(ep, "dist", None)  # None for hand-built entry points
    dist_name = getattr(dist, "name", None) if dist is not None else None
    if dist_name and dist_name.replace("_", "-").lower() in FIRST_PARTY_DISTRIBUTIONS:
        return True
    return ep.value.startswith(FIRST_PARTY_MODULES)


def _check_exporter_class(obj: Any) -> str | None:
    """Return why ``obj`` is not a usable exporter class, or None if it is."""
    if not (inspect.isclass(obj) and issubclass(obj, Exporter)):
        return f"it is {obj!r}, not a subclass of swath_fe.exporters.Exporter"
    if inspect.isabstract(obj):
        return f"{obj.__qualname__} is abstract (missing {sorted(obj.__abstractmethods__)})"
    for attr, kind in (("name", str), ("extensions", tuple), ("description", str)):
        if not isinstance(getattr(obj, attr, None), kind):
            return f"{obj.__qualname__}.{attr} must be a {kind.__name__}"
    params = inspect.signature(obj.export).parameters
    if "basename" not in params or params["basename"].kind is not inspect.Parameter.KEYWORD_ONLY:
        return f"{obj.__qualname__}.export must take keyword-only 'basename' (signature {inspect.signature(obj.export)})"
    return None


def list_exporters(*, refresh: bool = False) -> dict[str, type[Exporter]]:
    """Installed exporters, ``{name: Exporter subclass}``, cached.

    Parameters
    ----------
    refresh : bool
        Re-read the entry points (after installing a plugin, or in tests).

    Returns
    -------
    dict of str -> type
        Sorted by name.  Plugins that failed to load are left out, with a
        ``UserWarning`` naming the plugin and its entry-point value (see
        :func:`plugin_failures`).
    """
    autoload = not _autoload_disabled()
    if _CACHE["exporters"] is not None and not refresh and _CACHE["autoload"] == autoload:
        return dict(_CACHE["exporters"])
    found: dict[str, type[Exporter]] = {}
    first_party: dict[str, bool] = {}
    failures: dict[str, PluginFailure] = {}
    eps = sorted(entry_points(group=ENTRY_POINT_GROUP), key=lambda ep: (not _is_first_party(ep), ep.name))
    for ep in eps:
        fp = _is_first_party(ep)
        if not autoload and not fp:
            LOG.debug("plugin autoload disabled: skipping %s = %s", ep.name, ep.value)
            continue
        try:
            obj = ep.load()
        except Exception as exc:  # a broken plugin must not take the others down
            reason = f"{type(exc).__name__}: {exc}"
        else:
            reason = _check_exporter_class(obj)
        if reason is not None:
            failures[ep.name] = PluginFailure(ep.name, ep.value, reason)
            warnings.warn(f"swath_fe exporter plugin {ep.name!r} ({ep.value}) failed to load: {reason}",
                          UserWarning, stacklevel=2)
            continue
        if ep.name in found:
            kept = found[ep.name]
            warnings.warn(
                f"swath_fe exporter plugin {ep.name!r} ({ep.value}) duplicates an already loaded one "
                f"({kept.__module__}:{kept.__qualname__}); keeping the "
                f"{'first-party' if first_party[ep.name] else 'first'} one", UserWarning, stacklevel=2)
            continue
        if getattr(obj, "name", ep.name) != ep.name:
            LOG.debug("exporter %s registered as %r but names itself %r", ep.value, ep.name, obj.name)
        found[ep.name] = obj
        first_party[ep.name] = fp
    _CACHE.update(exporters=dict(sorted(found.items())), failures=failures, autoload=autoload)
    return dict(_CACHE["exporters"])


def plugin_failures() -> dict[str, PluginFailure]:
    """Plugins that failed to load in the last discovery, ``{name: PluginFailure}``."""
    if _CACHE["exporters"] is None:
        list_exporters()
    return dict(_CACHE["failures"])


def get_exporter(name: str) -> type[Exporter]:
    """Return the exporter class registered as ``name``.

    Raises
    ------
    ValueError
        For an unknown name; the message lists the installed exporters (and any
        that failed to load).
    """
    exporters = list_exporters()
    if name in exporters:
        return exporters[name]
    msg = f"unknown export format {name!r}; installed exporters: {', '.join(exporters) or '(none)'}"
    failed = plugin_failures()
    if name in failed:
        msg += f". Plugin {name!r} is registered but failed to load: {failed[name].reason}"
    elif failed:
        msg += f" (failed to load: {', '.join(failed)})"
    if _autoload_disabled():
        msg += f"; third-party plugins are disabled by {DISABLE_AUTOLOAD_ENV}"
    raise ValueError(msg)


def _json_safe(value: Any) -> Any:
    # Options may hold paths or numpy values; the manifest must stay valid JSON.
    return json.loads(json.dumps(value, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o)))


@dataclass(frozen=True)
class ExportReport:
    """What :func:`export` wrote.

    Attributes
    ----------
    manifest : pathlib.Path
        The manifest file.
    files : dict of str -> list of pathlib.Path
        Files written per format.
    """

    manifest: Path
    files: dict[str, list[Path]] = field(default_factory=dict)


def build_manifest(case_set: LoadCaseSet, *, out_dir: Path, basename: str,
                   exports: Sequence[Mapping[str, Any]], failures: Mapping[str, str]) -> dict[str, Any]:
    """The manifest document (see ``schemas/manifest.schema.json``).

    Parameters
    ----------
    case_set : LoadCaseSet
    out_dir : pathlib.Path
    basename : str
    exports : sequence of dict
        ``{'format', 'exporter', 'options', 'files': [Path, ...]}`` per exporter run.
    failures : dict of str -> str
        Format name -> error text of exporters that failed.
    """
    mesh = case_set.mesh
    counts: dict[str, int] = {}
    for cell_type, conn, _ in mesh.iter_blocks():
        counts[cell_type] = counts.get(cell_type, 0) + len(conn)
    return {
        "manifest_version": MANIFEST_VERSION,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "software": {"name": "swath-fe", "version": str(case_set.metadata.get("software_version", ""))},
        "basename": basename,
        "metadata": dict(case_set.metadata),
        "mesh": {
            "n_nodes": mesh.n_nodes,
            "n_faces": mesh.n_faces,
            "cell_types": counts,
            "cell_sets": sorted(mesh.cell_sets),
        },
        "reference_point": case_set.reference_point.tolist(),
        "cases": [
            {"name": c.name, "definition": dict(c.definition), "equilibrium": c.equilibrium.to_dict()}
            for c in case_set.cases
        ],
        "exports": [
            {
                "format": e["format"],
                "exporter": e["exporter"],
                "options": _json_safe(dict(e.get("options", {}))),
                "files": [
                    {"path": p.relative_to(out_dir).as_posix(), "bytes": p.stat().st_size, "sha256": sha256_file(p)}
                    for p in e["files"]
                ],
            }
            for e in exports
        ],
        "failures": [{"format": k, "error": v} for k, v in failures.items()],
    }


def _manifest_files(path: Path) -> set[str]:
    """Relative paths of the files an existing manifest lists (empty if none or unreadable)."""
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        return {str(f["path"]) for e in doc.get("exports", []) for f in e.get("files", [])}
    except (OSError, ValueError, TypeError, KeyError, AttributeError):
        return set()


def export(case_set: LoadCaseSet, out_dir: str | os.PathLike, *, formats: Iterable[str], basename: str = "loads",
           options: Mapping[str, Mapping[str, Any]] | None = None, manifest_name: str = MANIFEST_NAME) -> ExportReport:
    """Run the exporters named in ``formats`` and write the manifest.

    Every format is checked before anything is written.  An exporter that fails is
    recorded (in the manifest's ``failures``) and the others still run; after the
    manifest is written, :class:`ExportError` is raised if any failed.

    Parameters
    ----------
    case_set : LoadCaseSet
    out_dir : path-like
        Created if missing.
    formats : iterable of str
        Exporter names, see :func:`list_exporters`.
    basename : str
        Stem of every file name (letters, digits, ``_.+-``).
    options : dict of str -> dict, optional
        Per-format keyword options, ``{'calculix': {'thickness': 0.012}}``.
    manifest_name : str
        File name of the manifest inside ``out_dir``.

    Returns
    -------
    ExportReport

    Raises
    ------
    ValueError
        Unknown format (listing the installed ones), bad basename, or options for a
        format not requested.
    ExportError
        One or more exporters failed (after the manifest was written).
    """
    if not isinstance(case_set, LoadCaseSet):
        raise TypeError(f"case_set must be a LoadCaseSet, got {type(case_set).__name__}")
    if not isinstance(basename, str) or not _BASENAME_RE.match(basename):
        raise ValueError(f"basename {basename!r} must be letters, digits and '_.+-', starting with a letter or digit")
    formats = list(dict.fromkeys([formats] if isinstance(formats, str) else formats))
    if not formats:
        raise ValueError("no export formats requested")
    classes = {fmt: get_exporter(fmt) for fmt in formats}  # fail before writing anything
    options = dict(options or {})
    extra = set(options) - set(formats)
    if extra:
        raise ValueError(f"options given for formats not requested: {sorted(extra)} (requested: {formats})")
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    previous = _manifest_files(out / manifest_name)

    exports: list[dict[str, Any]] = []
    failures: dict[str, str] = {}
    targets: dict[str, str] = {}
    written: dict[str, list[Path]] = {}
    for fmt, cls in classes.items():
        opts = dict(options.get(fmt, {}))
        LOG.info("exporting %d case(s) as %s to %s", len(case_set), fmt, out)
        try:
            files = [Path(p).resolve() for p in cls().export(case_set, out, basename=basename, **opts)]
            for p in files:
                if not p.is_file():
                    raise RuntimeError(f"exporter returned {p}, which does not exist")
                if out not in p.parents:
                    raise RuntimeError(f"exporter wrote {p} outside the output directory {out}")
        except OSError as exc:
            import errno

            if exc.errno in (errno.ENOSPC, errno.EDQUOT):
                raise  # a full disk: every other writer would fail too; stop with the file's name
            LOG.info("exporter %s failed: %s", fmt, exc)
            failures[fmt] = f"{type(exc).__name__}: {exc}"
            targets[fmt] = (f"({cls.__module__}:{cls.__qualname__}) writing {out / basename}* "
                            f"({' '.join(cls.extensions)})")
            continue
        except Exception as exc:  # recorded, reported together at the end (one line, by ExportError)
            LOG.info("exporter %s failed: %s", fmt, exc)
            failures[fmt] = f"{type(exc).__name__}: {exc}"
            targets[fmt] = (f"({cls.__module__}:{cls.__qualname__}) writing {out / basename}* "
                            f"({' '.join(cls.extensions)})")
            continue
        written[fmt] = files
        exports.append({"format": fmt, "exporter": f"{cls.__module__}:{cls.__qualname__}", "options": opts, "files": files})

    manifest = build_manifest(case_set, out_dir=out, basename=basename, exports=exports, failures=failures)
    manifest_path = write_text_atomic(out / manifest_name, json.dumps(manifest, indent=2, allow_nan=False) + "\n")
    # An analyst must not pick up a deck of an earlier export: files the
    # previous manifest listed and this one does not are removed, and so are
    # the temporary files of writers that were killed.
    current = {f["path"] for e in manifest["exports"] for f in e["files"]}
    for rel in sorted(previous - current):
        stale = (out / rel).resolve()
        if out in stale.parents and stale.is_file():
            LOG.info("removing %s: not in the new manifest", stale)
            stale.unlink()
    remove_temp_debris(out, [Path(r).name for r in current] + [manifest_name])
    if failures:
        raise ExportError(failures, manifest_path, targets=targets)
    return ExportReport(manifest=manifest_path, files=written)


__all__ = [
    "DISABLE_AUTOLOAD_ENV",
    "ENTRY_POINT_GROUP",
    "ExportError",
    "ExportReport",
    "Exporter",
    "ExporterOption",
    "PluginFailure",
    "build_manifest",
    "check_config_options",
    "export",
    "get_exporter",
    "list_exporters",
    "plugin_failures",
]
