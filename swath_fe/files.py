"""Small file helpers shared by every stage that writes output.

Ground floor: imports nothing of swath_fe; every stage that writes a file imports it.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Iterator


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, *, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    A writer that fails half-way leaves no partial file at ``path``: the
    temporary file is removed and the exception propagates.  The temporary
    file lives in the same directory so the final ``os.replace`` is atomic.

    Parameters
    ----------
    path : path-like
        Final destination.  Its parent directory is created if missing.
    suffix : str, optional
        Suffix of the temporary file (some writers pick the format from it).
        Defaults to the suffix of ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=suffix if suffix is not None else path.suffix, dir=path.parent
    )
    os.close(fd)
    tmp_path = Path(tmp)
    # mkstemp creates 0600; give the file the permissions a plain open() would.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp_path, 0o666 & ~umask)
    try:
        yield tmp_path
        os.replace(tmp_path, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        raise


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (temporary file, then rename)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def schema_path(name: str) -> Path:
    """Path of one of the project's JSON Schemas (``schemas/<name>``).

    The schemas live in the source tree's top-level ``schemas/`` folder (an
    editable install, or a run from the repository); a regular install puts
    them in ``<prefix>/share/swath-fe/schemas`` (pyproject data-files).
    """
    import sys

    here = Path(__file__).resolve().parent.parent / "schemas" / name
    if here.exists():
        return here
    shared = Path(sys.prefix) / "share" / "swath-fe" / "schemas" / name
    if shared.exists():
        return shared
    raise FileNotFoundError(f"JSON Schema {name!r} not found in {here.parent} or {shared.parent}")


def sha256_file(path: str | os.PathLike) -> str:
    """Hex SHA-256 of a file's bytes, read in 1 MiB chunks."""
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


# --------------------------------------------------------------------------
# Output directories written as one unit
# --------------------------------------------------------------------------
_STAGING_TAG = ".staging-"
_RETIRED_TAG = ".retired-"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _debris(final: Path) -> list[Path]:
    """Staging and retired directories of ``final`` left by runs that died
    (their process id, in the name, is no longer alive)."""
    import glob

    out = []
    for tag in (_STAGING_TAG, _RETIRED_TAG):
        for p in final.parent.glob(f".{glob.escape(final.name)}{tag}*"):
            try:
                pid = int(p.name[len(final.name) + 1 + len(tag):].split("-")[0])
            except ValueError:
                continue
            if not _pid_alive(pid) or pid == os.getpid():
                out.append(p)
    return out


def check_output_dir(path: str | os.PathLike, *, own_names=None, what: str = "--out") -> Path:
    """Check that a run can write the output directory ``path`` as one unit.

    The run is staged in a sibling directory and swapped into place
    (:func:`staged_directory`), so ``path`` must be a directory or not exist,
    its parent must be (or become) a writable directory on the same file
    system, and an existing ``path`` may only hold files the run itself writes
    (``own_names``, plus hidden temporary files): the swap replaces the whole
    directory, and files of the user's must not go with it.  ``own_names =
    None`` skips that check (a directory written in place, file by file).

    Returns
    -------
    pathlib.Path
        ``path``, absolute.

    Raises
    ------
    ValueError
        One line naming ``what``, the path and the problem.
    """
    final = Path(path).expanduser().absolute()
    if final.is_symlink():
        final = final.resolve()
    if final.exists() and not final.is_dir():
        raise ValueError(f"{what} {str(path)!r}: is a file, not a directory")
    if final.is_dir() and own_names is not None:
        foreign = sorted(p.name for p in final.iterdir() if p.name not in own_names and not p.name.startswith("."))
        if foreign:
            raise ValueError(
                f"{what} {str(path)!r}: the directory holds files that are not this run's outputs (e.g. "
                f"{foreign[0]!r}); it is replaced as a whole, so choose a new or empty directory"
            )
    anc = final.parent if own_names is not None else final
    while not anc.exists():
        anc = anc.parent
    if not anc.is_dir():
        raise ValueError(f"{what} {str(path)!r}: {str(anc)!r} is a file, not a directory")
    try:
        fd, probe = tempfile.mkstemp(prefix=".swath-fe-write-test.", dir=anc)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ValueError(f"{what} {str(path)!r}: cannot write in {str(anc)!r} ({exc.strerror or exc})") from None
    return final


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux renameat2 RENAME_EXCHANGE); False where
    the system call is not available."""
    import ctypes
    import ctypes.util

    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    AT_FDCWD, RENAME_EXCHANGE = -100, 2
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if fn(AT_FDCWD, os.fsencode(a), AT_FDCWD, os.fsencode(b), RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    import errno

    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False  # file system without exchange: fall back to two renames
    raise OSError(err, os.strerror(err), str(b))


@contextlib.contextmanager
def staged_directory(path: str | os.PathLike) -> Iterator[Path]:
    """Write a directory as one unit: yield an empty staging directory beside
    ``path``; on success it takes ``path``'s place in one rename.

    * A reader sees either the previous complete directory or the new complete
      one, never a mix: on Linux the two are exchanged atomically
      (renameat2 RENAME_EXCHANGE); elsewhere the old one is renamed away first,
      so for an instant ``path`` is missing, never partial.
    * A writer that fails (or is interrupted) leaves ``path`` as it was and
      removes the staging directory.
    * Staging and retired directories left by a killed run (``kill -9``; their
      names carry the dead process id) are removed by the next run.

    Stale files of the previous run (exports of a format no longer requested,
    temporary files) go with the old directory.
    """
    import shutil

    final = Path(path).expanduser().absolute()
    if final.is_symlink():  # replace the directory it points to, not the link
        final = final.resolve()
    final.parent.mkdir(parents=True, exist_ok=True)
    for d in _debris(final):
        shutil.rmtree(d, ignore_errors=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{final.name}{_STAGING_TAG}{os.getpid()}-", dir=final.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(stage, 0o777 & ~umask)  # mkdtemp makes 0700; a plain mkdir would not
    try:
        yield stage
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    if final.exists() and _exchange(stage, final):
        shutil.rmtree(stage, ignore_errors=True)  # now holds the previous run
        return
    retired = None
    if final.exists():
        retired = Path(tempfile.mkdtemp(prefix=f".{final.name}{_RETIRED_TAG}{os.getpid()}-", dir=final.parent))
        os.replace(final, retired)
    os.replace(stage, final)
    if retired is not None:
        shutil.rmtree(retired, ignore_errors=True)


def remove_temp_debris(directory: str | os.PathLike, names) -> list[Path]:
    """Remove the temporary files :func:`atomic_path` leaves when a writer is
    killed (``.<name>.<random>[suffix]``) for the given final file names."""
    import re

    directory = Path(directory)
    removed = []
    import glob

    for name in set(names):
        pat = re.compile(r"^\." + re.escape(name) + r"\.[A-Za-z0-9_]{8}.*$")
        for p in directory.glob(f".{glob.escape(name)}.*"):
            if pat.match(p.name) and p.is_file():
                with contextlib.suppress(OSError):
                    p.unlink()
                    removed.append(p)
    return removed
